//! Scenes as data: the RON file format, its resolution against the catalogue (types, ids,
//! sizes, walls from outlines) and the resolved scene the simulator runs. Loading a file with the
//! checks that need physics is the `load` module's.

mod resolve;
#[allow(clippy::module_inception)]
mod scene;
mod scene_file;

pub use crate::diagnostic::Diagnostic;
pub use resolve::{HORIZON_RANGE_DEG, MAX_COORD_M, MAX_ENTITIES};
pub(crate) use resolve::{Report, resolve};
pub use scene::{Entity, EntityKind, Light, Room, Scene, WALL_THICKNESS_M, Wall};
pub use scene_file::{
    AgentStartDesc, DoorwayDesc, ItemDesc, LightDesc, RoomDesc, RoomType, SceneFile,
};
