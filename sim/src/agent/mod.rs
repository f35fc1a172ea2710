//! The agent interface of closed-loop evaluation, and two reference agents.

mod agent;
mod expert_agent;
mod random_agent;

pub use agent::{Agent, EpisodeInfo, Observation, Privileged};
pub use expert_agent::ExpertAgent;
pub use random_agent::RandomAgent;
