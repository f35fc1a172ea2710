//! ALFRED's seven task types: parameters, goal conditions and a sampler of solvable tasks.

mod goal_conditions;
mod sampler;

pub use goal_conditions::{GoalReport, evaluate};
pub use hearth_api::{TaskParams, TaskType};
pub use sampler::{TaskCandidate, candidates, sample_task};
