//! ALFRED's metrics: success, goal conditions and their path-length-weighted forms.

mod episode_outcome;
mod split_metrics;

pub use episode_outcome::{EpisodeOutcome, StopReason, path_weight};
pub use split_metrics::{MetricSet, SplitMetrics, SubgoalRate};
