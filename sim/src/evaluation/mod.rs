//! Closed-loop evaluation: an agent acts in a dataset's episodes under ALFRED's limits.

mod runner;
mod subgoal_check;

pub use runner::{run_episode, run_subgoal, EvalLimits};
pub use subgoal_check::subgoal_done;
