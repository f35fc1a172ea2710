//! Loading a scene file: parse and resolve it ([`crate::scene`]), then the checks that need
//! physics and the reachable grid (overlaps, settling, a free start, reachable receptacles).

mod loader;
mod parse_hints;

pub use crate::install_dirs::{
    ASSETS_ENV, SCENES_ENV, bundled_scenes_dir, default_assets_dir, search_path, where_looked,
};

pub use loader::{
    LoadOptions, MAX_NESTING, MAX_SCENE_BYTES, OVERLAP_TOLERANCE_M, SETTLE_DRIFT_M, load_scene,
    load_scene_as_authored, load_scene_str, parse_scene_file_str,
};
