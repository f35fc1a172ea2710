//! The expert planner: a task's subgoals, expanded into low-level actions through masks.

mod expert;
mod solvability;
mod viewpoint;

pub use expert::{ExpertConfig, pick_up, solve, solve_from_any_state};
pub use hearth_api::{Demonstration, LowAction, Subgoal, SubgoalContext, SubgoalKind};
pub use solvability::{
    SOLVABILITY_TRIES, SolvedDraw, solvability_config, solvability_draws, solve_some,
    solve_some_or_why, unreachable_objects, unsolvable_task_types, unsolvable_tasks_and_why,
};
pub use viewpoint::{View, find_view};
