//! Loading a scene file: parse and resolve it ([`crate::scene`]), then the checks that need
//! physics and the reachable grid (overlaps, settling, a free start, reachable receptacles).

mod loader;

pub use loader::{
    LoadOptions, MAX_NESTING, MAX_SCENE_BYTES, OVERLAP_TOLERANCE_M, SETTLE_DRIFT_M,
    default_assets_dir, load_scene, load_scene_str, parse_scene_file_str,
};
