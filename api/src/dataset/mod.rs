//! The dataset agents read: ALFRED's `traj_data.json` schema and the folder layout around it.

mod layout;
mod traj_data;

pub use layout::{DatasetDir, Marker};
pub use traj_data::*;
