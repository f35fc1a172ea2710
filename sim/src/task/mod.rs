//! ALFRED's seven task types: parameters, goal conditions and a sampler of solvable tasks.

mod goal_conditions;
mod sampler;
mod task_params;
mod task_type;

pub use goal_conditions::{GoalReport, evaluate};
pub use sampler::{TaskCandidate, candidates, sample_task};
pub use task_params::TaskParams;
pub use task_type::TaskType;
