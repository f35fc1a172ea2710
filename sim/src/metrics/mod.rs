//! ALFRED's metrics: success, goal conditions and their path-length-weighted forms.

mod alfred_results;
mod episode_outcome;
mod split_metrics;

pub use alfred_results::alfred_results;
pub use episode_outcome::{EpisodeOutcome, StopReason, path_weight};
pub use split_metrics::{MetricSet, SplitMetrics, SubgoalOutcome, SubgoalRate};
