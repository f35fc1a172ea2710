//! ALFRED's seven task types: parameters, goal conditions and a sampler of solvable tasks.

mod alfred_tasks;
mod coverage;
mod goal_conditions;
mod sampler;

pub use alfred_tasks::AlfredTasks;
pub use coverage::{Coverage, TypeCoverage, TypeShare, coverage};

pub use goal_conditions::{GoalReport, evaluate};
pub use hearth_api::{TaskParams, TaskType};
pub use sampler::{Inventory, TaskCandidate, candidates, sample_like, sample_task};
