//! The step API: `Env::reset`, `Env::step` and the metadata each step returns.

#[allow(clippy::module_inception)]
mod env;
mod env_config;
mod interaction;
mod state_rules;
mod view;
mod world;

pub use env::{Env, Probe};
pub use env_config::EnvConfig;
pub use hearth_api::{AgentMetadata, Metadata, ObjectMetadata, StepResult};
pub use view::Sight;
pub use world::World;
