//! The agent interface of closed-loop evaluation (defined in the interface crate), and two
//! reference agents with their factories.

mod expert_agent;
mod random_agent;

pub use expert_agent::{ExpertAgent, ExpertFactory};
pub use hearth_api::{Agent, AgentFactory, EpisodeInfo, Observation, Privileged};
pub use random_agent::{RandomAgent, RandomFactory};
