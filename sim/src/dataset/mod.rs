//! Expert demonstrations as an ALFRED-style dataset: `traj_data.json` files, frames, a manifest.

mod recorder;
mod replay;

pub use hearth_api::dataset::*;
pub use hearth_api::npy::{read_npy_u8, write_npy_u8, write_npy_u16};
pub use recorder::{
    EpisodeRequest, Recording, class_map, depth_mm, entity_classes, episode_seed, record_episode,
    replay_frames, replay_views, task_type_of,
};
pub use replay::{Digest, ReplayReport, replay, state_digest};
