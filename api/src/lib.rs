//! Hearth's interface between the simulator and its agents: what an agent sends ([`Action`]),
//! what it is told ([`EpisodeInfo`], [`Observation`], ground truth only through
//! [`Privileged`]), the [`Agent`] trait, the benchmark's vocabulary (task types, subgoal kinds,
//! verbs) and the dataset agents learn from (`traj_data.json`, the folder layout).
//!
//! Plain types on serde and glam: no physics, no rendering, so that an agent crate depends on
//! this and never on the simulator.

mod action;
mod annotation;
pub mod dataset;
mod demonstration;
mod error;
mod files;
mod ids;
mod image;
mod mask_class;
mod metadata;
pub mod npy;
mod observation;
mod percent;
mod pose;
mod room;
mod scene_ref;
mod state;
mod subgoal;
mod suggest;
mod task_params;
mod task_type;
mod verb;

pub use action::{Action, Mask, Target};
pub use annotation::Annotation;
pub use demonstration::{Demonstration, LowAction};
pub use error::ApiError;
pub use files::write_atomic;
pub use ids::{InstanceId, ObjectId, thor_object_id};
pub use image::{Frame, RgbView};
pub use mask_class::{MASK_CLASS_NAMES, MaskClass};
pub use metadata::{AgentMetadata, Metadata, ObjectMetadata, StepResult};
pub use observation::{Agent, AgentFactory, EpisodeInfo, Observation, Privileged};
pub use percent::percent;
pub use pose::{AgentPose, sin_cos_deg, wrap_deg};
pub use room::RoomType;
pub use scene_ref::SceneRef;
pub use state::{ObjectState, Temperature};
pub use subgoal::{Subgoal, SubgoalContext, SubgoalKind};
pub use suggest::suggest;
pub use task_params::TaskParams;
pub use task_type::TaskType;
pub use verb::Verb;
