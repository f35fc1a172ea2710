//! Closed-loop evaluation: an agent acts in a dataset's episodes under ALFRED's limits.

mod runner;
mod subgoal_check;
mod workers;

pub use runner::{EvalLimits, SeenFrame, run_episode, run_subgoal};
pub use subgoal_check::subgoal_done;
pub use workers::{EpisodeResult, EvalHooks, EvalOptions, NoHooks, evaluate_episodes};
