//! Hearth's simulator: AI2-THOR-style household scenes on rapier physics, with ALFRED's
//! object semantics and a step API for agents. Agents and the data they read are defined in the
//! interface crate (`hearth-api`), which this crate implements and re-exports where it belongs.
//!
//! Data flows one way, and modules import only from the layers below their own (the test
//! `tests/layers.rs` holds every `crate::` import to this order):
//!
//! 1. plain types: [`types`], [`geometry`], [`rng`], [`diagnostic`], [`install_dirs`] (where
//!    the bundled assets and scenes are), [`error`], [`state`],
//!    [`action`];
//! 2. data: the [`catalogue`], URDF [`articulation`], [`scene`]s (file format, resolution);
//! 3. the world's machinery: [`physics`] (the only module that names rapier), [`navigation`],
//!    [`containment`], [`render`] (the only module that names wgpu; it reads a metadata
//!    snapshot and writes nothing back);
//! 4. [`load`]: a scene file through parse, resolve and the physical checks;
//! 5. [`env`]: [`Env::step`] validates an [`Action`], applies it, advances physics, applies
//!    the state rules, snapshots, renders and observes;
//! 6. the benchmark on the step API: [`task`], [`expert`], [`language`], [`dataset`],
//!    [`agent`], [`evaluation`], [`metrics`];
//! 7. scene sources and output: [`generate`], [`splits`], [`output`].

// One file per concept, as in rapier: `agent/expert_agent.rs` beside `agent/random_agent.rs`,
// with the folder's `mod.rs` holding re-exports.
#![allow(clippy::module_inception)]

pub mod action;
pub mod agent;
pub mod articulation;
pub mod catalogue;
pub mod containment;
pub mod dataset;
pub mod diagnostic;
pub mod env;
pub mod error;
pub mod evaluation;
pub mod expert;
pub mod generate;
pub mod geometry;
pub mod install_dirs;
pub mod language;
pub mod load;
pub mod metrics;
pub mod navigation;
pub mod output;
pub mod physics;
pub mod render;
pub mod rng;
pub mod scene;
pub mod splits;
pub mod state;
pub mod task;
pub mod types;

pub use action::Action;
pub use catalogue::Catalogue;
pub use env::{Env, EnvConfig, Metadata, StepResult};
pub use error::SimError;
pub use load::{LoadOptions, load_scene};
pub use scene::Scene;
pub use types::{AgentPose, ObjectId, Pose};
