//! Scenes: the RON file format, its validation, and the resolved scene the simulator runs.

mod diagnostic;
mod loader;
mod resolve;
#[allow(clippy::module_inception)]
mod scene;
mod scene_file;

pub use diagnostic::Diagnostic;
pub use loader::{
    LoadOptions, MAX_NESTING, MAX_SCENE_BYTES, OVERLAP_TOLERANCE_M, SETTLE_DRIFT_M,
    default_assets_dir, load_scene, load_scene_str, parse_scene_file_str,
};
pub use resolve::{HORIZON_RANGE_DEG, MAX_COORD_M, MAX_ENTITIES};
pub use scene::{Entity, EntityKind, Light, Room, Scene, WALL_THICKNESS_M, Wall};
pub use scene_file::{
    AgentStartDesc, DoorwayDesc, ItemDesc, LightDesc, RoomDesc, RoomType, SceneFile,
};
