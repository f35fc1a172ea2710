//! Closed-loop evaluation: an agent acts in a dataset's episodes under ALFRED's limits.

mod runner;
mod subgoal_check;

pub use runner::{EvalLimits, run_episode, run_subgoal};
pub use subgoal_check::subgoal_done;
