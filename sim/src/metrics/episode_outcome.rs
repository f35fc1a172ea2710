//! How one episode ended.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::task::TaskType;

/// Why an episode ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The agent said it was done.
    Stop,
    /// It used up the step limit.
    MaxSteps,
    /// Too many actions failed.
    MaxFailures,
}

/// One evaluated episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeOutcome {
    pub task_id: String,
    pub task_type: TaskType,
    /// The scene it ran in (the dataset's floor plan name).
    #[serde(default)]
    pub scene: String,
    /// All goal conditions met at the end.
    pub success: bool,
    /// Goal conditions met.
    pub gc_met: u32,
    /// Goal conditions counted.
    pub gc_total: u32,
    /// The expert's number of low-level actions, L*.
    pub expert_actions: usize,
    /// The path length t as ALFRED counts it: actions taken, failed ones included, the stop
    /// action not, nor the action that caused the failure ending the episode at the limit.
    pub steps: usize,
    /// Actions that failed.
    pub failures: usize,
    /// The failed actions by AI2-THOR's action name (`MoveAhead`, `PickupObject`, ...): what
    /// an agent stopped at the failure limit kept trying. Empty in results written before it.
    #[serde(default)]
    pub failed_actions: BTreeMap<String, usize>,
    pub stop: StopReason,
    /// Every openable receptacle closed at the end (reported apart from GC).
    pub all_closed: bool,
}

/// ALFRED's path-length weight L* / max(L*, t): 1 for a path no longer than the expert's, less
/// for longer ones. With L* = t = 0 it is 1 (and the episode weighs nothing in a split's sums).
pub fn path_weight(expert_actions: usize, steps: usize) -> f64 {
    let longest = expert_actions.max(steps);
    if longest == 0 {
        1.0
    } else {
        expert_actions as f64 / longest as f64
    }
}

impl EpisodeOutcome {
    /// The goal-condition ratio of this episode.
    pub fn gc_ratio(&self) -> f64 {
        if self.gc_total == 0 {
            0.0
        } else {
            self.gc_met as f64 / self.gc_total as f64
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_weight_edge_cases() {
        assert_eq!(path_weight(0, 0), 1.0);
        assert_eq!(path_weight(40, 0), 1.0);
        assert_eq!(path_weight(40, 40), 1.0);
        assert_eq!(path_weight(40, 20), 1.0);
        assert_eq!(path_weight(40, 80), 0.5);
        assert_eq!(path_weight(50, 1000), 0.05);
        assert_eq!(path_weight(0, 10), 0.0);
    }
}
