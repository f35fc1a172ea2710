//! ALFRED's seven task types: parameters, goal conditions and a sampler of solvable tasks.

mod goal_conditions;
mod sampler;
mod task_params;
mod task_type;

pub use goal_conditions::{evaluate, GoalReport};
pub use sampler::{candidates, sample_task, TaskCandidate};
pub use task_params::TaskParams;
pub use task_type::TaskType;
