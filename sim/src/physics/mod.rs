//! Rigid-body physics on rapier: the world built from a scene, settling and the agent's collision queries.

mod body_ref;
mod physics_world;

pub use body_ref::BodyRef;
pub use physics_world::{AgentShape, PhysicsConfig, PhysicsWorld, SettleOutcome};
