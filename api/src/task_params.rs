//! A task's parameters, as ALFRED's `pddl_params` holds them.

use serde::{Deserialize, Serialize};

use crate::task_type::TaskType;

/// What a task asks for. Type names are AI2-THOR's; empty strings mean "not used", as in ALFRED.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct TaskParams {
    pub task_type: TaskType,
    /// The object to move, e.g. `Apple` (the unsliced type even when `object_sliced`).
    pub object_target: String,
    /// Where it must end up, e.g. `CounterTop`; empty for the look-at task.
    pub parent_target: String,
    /// The movable receptacle of the movable-receptacle task, e.g. `Plate`; else empty.
    pub mrecep_target: String,
    /// The lamp of the look-at task (`DeskLamp`, `FloorLamp`); else empty.
    pub toggle_target: String,
    /// Whether the object must be sliced first (the goal is then about its slices).
    pub object_sliced: bool,
}

impl TaskParams {
    /// The type the goal conditions are about: `object_target`, or its sliced type.
    pub fn goal_object(&self) -> String {
        if self.object_sliced {
            format!("{}Sliced", self.object_target)
        } else {
            self.object_target.clone()
        }
    }

    /// ALFRED's task folder name, e.g. `pick_heat_then_place_in_recep-Apple-None-CounterTop-kitchen_1`.
    pub fn folder_name(&self, scene: &str) -> String {
        let or_none = |s: &str| {
            if s.is_empty() {
                "None".to_string()
            } else {
                s.to_string()
            }
        };
        let object = if self.object_sliced {
            format!("{}Sliced", self.object_target)
        } else {
            self.object_target.clone()
        };
        let last = if self.task_type == TaskType::LookAtObjInLight {
            or_none(&self.toggle_target)
        } else {
            or_none(&self.parent_target)
        };
        format!(
            "{}-{}-{}-{}-{}",
            self.task_type.name(),
            object,
            or_none(&self.mrecep_target),
            last,
            scene
        )
    }

    /// Goal conditions this task counts.
    pub fn conditions(&self) -> u32 {
        self.task_type.conditions(self.object_sliced)
    }
}
