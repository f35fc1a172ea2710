//! Hearth's simulator: AI2-THOR-style household scenes on rapier physics, with ALFRED's
//! object semantics and a step API for agents.
//!
//! Data flows one way: a RON [`scene`] file is parsed and validated against the
//! [`catalogue`], [`physics`] builds a rapier world from it, and [`Env::step`] validates an
//! [`Action`], applies it, advances physics and returns a [`StepResult`] with metadata.

// One file per concept, as in rapier: `agent/agent.rs` beside `agent/random_agent.rs`, with the
// folder's `mod.rs` holding re-exports.
#![allow(clippy::module_inception)]

pub mod action;
pub mod agent;
pub mod articulation;
pub mod catalogue;
pub mod containment;
pub mod dataset;
pub mod env;
pub mod error;
pub mod evaluation;
pub mod expert;
pub mod generate;
pub mod geometry;
pub mod language;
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
pub use scene::{LoadOptions, Scene, load_scene};
pub use types::{AgentPose, ObjectId, Pose};
