//! The expert planner: a task's subgoals, expanded into low-level actions through masks.

mod demonstration;
mod expert;
mod solvability;
mod subgoal;
mod viewpoint;

pub use demonstration::{Demonstration, LowAction};
pub use expert::{ExpertConfig, solve};
pub use solvability::{SOLVABILITY_TRIES, solvability_config, solve_some, unsolvable_task_types};
pub use subgoal::{Subgoal, SubgoalContext, SubgoalKind};
pub use viewpoint::{View, find_view};
