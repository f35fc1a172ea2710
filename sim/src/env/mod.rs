//! The step API: `Env::reset`, `Env::step` and the metadata each step returns.

#[allow(clippy::module_inception)]
mod env;
mod env_config;
mod interaction;
mod state_rules;
mod step_result;

pub use env::{Env, Probe};
pub use env_config::EnvConfig;
pub use step_result::{AgentMetadata, Metadata, ObjectMetadata, StepResult};
