//! High-level subgoals, as ALFRED's `high_pddl` names them.

use serde::{Deserialize, Serialize};

use glam::Vec3;

use crate::ids::ObjectId;
use crate::pose::AgentPose;

/// The eight subgoal types (ALFRED's NoOp/End is implicit at the end of every plan), in the one
/// order Hearth uses for them: the policy composition controller's classes (MCR-Agent's
/// `action_high` order), the expert's plans and the metrics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum SubgoalKind {
    GotoLocation,
    PickupObject,
    PutObject,
    CoolObject,
    HeatObject,
    CleanObject,
    SliceObject,
    ToggleObject,
}

impl SubgoalKind {
    /// All eight, in index order: navigation first, then the seven interactions.
    pub const ALL: [SubgoalKind; 8] = [
        SubgoalKind::GotoLocation,
        SubgoalKind::PickupObject,
        SubgoalKind::PutObject,
        SubgoalKind::CoolObject,
        SubgoalKind::HeatObject,
        SubgoalKind::CleanObject,
        SubgoalKind::SliceObject,
        SubgoalKind::ToggleObject,
    ];

    /// The seven interaction subgoals, one interaction policy each, in index order.
    pub fn interactions() -> &'static [SubgoalKind] {
        &SubgoalKind::ALL[1..]
    }

    /// The kind's place in [`SubgoalKind::ALL`] (the PCC's class index).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The kind's place in [`SubgoalKind::interactions`]; `None` for navigation.
    pub fn interaction_index(self) -> Option<usize> {
        self.index().checked_sub(1)
    }

    /// ALFRED's name, e.g. `GotoLocation`.
    pub fn name(self) -> &'static str {
        match self {
            SubgoalKind::GotoLocation => "GotoLocation",
            SubgoalKind::PickupObject => "PickupObject",
            SubgoalKind::PutObject => "PutObject",
            SubgoalKind::CoolObject => "CoolObject",
            SubgoalKind::HeatObject => "HeatObject",
            SubgoalKind::CleanObject => "CleanObject",
            SubgoalKind::SliceObject => "SliceObject",
            SubgoalKind::ToggleObject => "ToggleObject",
        }
    }

    /// Parses ALFRED's name.
    pub fn from_name(name: &str) -> Option<SubgoalKind> {
        SubgoalKind::ALL.into_iter().find(|k| k.name() == name)
    }
}

impl std::fmt::Display for SubgoalKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One step of the high-level plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Subgoal {
    pub kind: SubgoalKind,
    /// Type arguments in AI2-THOR spelling: `[object]`, or `[object, receptacle]` for PutObject,
    /// or `[location]` for GotoLocation.
    pub args: Vec<String>,
    /// The instance the subgoal acts on or goes to (the receptacle for PutObject).
    pub object_id: ObjectId,
    /// For PutObject, CleanObject, HeatObject and CoolObject: the object in the hand.
    pub held_id: Option<ObjectId>,
    /// What a person describing the subgoal would see, captured when it began.
    pub context: SubgoalContext,
}

/// The scene around a subgoal's target when the subgoal began: what instructions refer to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SubgoalContext {
    /// The agent's pose.
    pub agent: AgentPose,
    /// The target's type.
    pub target_type: String,
    /// The target's bottom centre, metres.
    pub target_position: Vec3,
    /// The target's colour, sRGB.
    pub target_colour: (u8, u8, u8),
    /// The type of the receptacle the target rests on, if any.
    pub on: Option<String>,
    /// The nearest large piece of furniture to the target, other than itself and its receptacle.
    pub landmark: Option<String>,
    /// How many instances of the target's type the scene holds.
    pub same_type: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_follow_the_one_order() {
        for (k, s) in SubgoalKind::ALL.into_iter().enumerate() {
            assert_eq!(s.index(), k);
            assert_eq!(SubgoalKind::from_name(s.name()), Some(s));
        }
        assert_eq!(SubgoalKind::interactions().len(), 7);
        for (k, &s) in SubgoalKind::interactions().iter().enumerate() {
            assert_eq!(s.interaction_index(), Some(k));
        }
        assert_eq!(SubgoalKind::GotoLocation.interaction_index(), None);
    }
}
