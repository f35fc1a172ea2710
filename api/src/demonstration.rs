//! What the expert produces: the plan and the actions that carried it out.

use serde::{Deserialize, Serialize};

use crate::action::Action;
use crate::ids::ObjectId;
use crate::pose::AgentPose;
use crate::subgoal::Subgoal;
use crate::task_params::TaskParams;

/// One low-level action of a demonstration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LowAction {
    /// Index of the subgoal it belongs to.
    pub high_idx: usize,
    /// The action as the agent sent it; interactions carry the mask taken from the instance
    /// buffer of the frame the agent saw.
    pub action: Action,
    /// The object the interaction resolved to (ALFRED's `api_action.objectId`).
    pub object_id: Option<ObjectId>,
}

/// An expert's solution of a task from a start pose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Demonstration {
    pub task: TaskParams,
    /// Where the episode starts.
    pub start: AgentPose,
    pub subgoals: Vec<Subgoal>,
    pub actions: Vec<LowAction>,
}

impl Demonstration {
    /// The actions of subgoal `k`.
    pub fn actions_of(&self, k: usize) -> impl Iterator<Item = &LowAction> {
        self.actions.iter().filter(move |a| a.high_idx == k)
    }

    /// Index of the first action of subgoal `k` (the number of actions before it).
    pub fn first_action_of(&self, k: usize) -> usize {
        self.actions
            .iter()
            .position(|a| a.high_idx >= k)
            .unwrap_or(self.actions.len())
    }
}
