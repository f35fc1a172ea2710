//! The low-level actions MCR-Agent's policies choose among, as one vocabulary: the five
//! navigation actions ALFRED's expert uses, the seven interactions, the master policy's
//! hand-over token, the interaction policies' stop token, and the start token fed as the
//! "previous action" of a sequence's first step.

use hearth_api::{Action, Target, Verb};

/// One entry of the policies' action vocabulary.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PolicyAction {
    MoveAhead,
    RotateLeft,
    RotateRight,
    LookUp,
    LookDown,
    /// An interaction; its target comes from the object-class head and the mask model.
    Interact(Verb),
    /// The master policy hands over to the interaction policies (MCR-Agent's `Manipulate`).
    Manipulate,
    /// An interaction policy's subgoal is done (`<<stop>>`).
    Stop,
    /// No previous action: the first step of a sequence.
    Start,
}

/// The navigation actions in vocabulary order.
const NAVIGATION: [PolicyAction; 5] = [
    PolicyAction::MoveAhead,
    PolicyAction::RotateLeft,
    PolicyAction::RotateRight,
    PolicyAction::LookUp,
    PolicyAction::LookDown,
];

impl PolicyAction {
    /// Size of the vocabulary: 5 navigation + 7 interactions + Manipulate, Stop, Start.
    pub const COUNT: usize = 15;

    /// The five navigation actions.
    pub fn navigation() -> &'static [PolicyAction] {
        &NAVIGATION
    }

    /// Every entry, in index order.
    pub fn all() -> impl Iterator<Item = PolicyAction> {
        (0..Self::COUNT).map(PolicyAction::from_index)
    }

    /// The entry's place in the vocabulary (its row of the action embedding).
    pub fn index(self) -> usize {
        match self {
            PolicyAction::MoveAhead => 0,
            PolicyAction::RotateLeft => 1,
            PolicyAction::RotateRight => 2,
            PolicyAction::LookUp => 3,
            PolicyAction::LookDown => 4,
            PolicyAction::Interact(v) => 5 + v.index(),
            PolicyAction::Manipulate => 12,
            PolicyAction::Stop => 13,
            PolicyAction::Start => 14,
        }
    }

    /// The entry at `index`; indices past the end are `Start`.
    pub fn from_index(index: usize) -> PolicyAction {
        match index {
            0..5 => NAVIGATION[index],
            5..12 => PolicyAction::Interact(Verb::ALL[index - 5]),
            12 => PolicyAction::Manipulate,
            13 => PolicyAction::Stop,
            _ => PolicyAction::Start,
        }
    }

    /// The entry for an action of a demonstration; `None` for actions the policies never take
    /// (strafing, stepping back, teleports, `Done`).
    pub fn of_action(action: &Action) -> Option<PolicyAction> {
        if let Some(v) = action.verb() {
            return Some(PolicyAction::Interact(v));
        }
        Some(match action {
            Action::MoveAhead => PolicyAction::MoveAhead,
            Action::RotateLeft => PolicyAction::RotateLeft,
            Action::RotateRight => PolicyAction::RotateRight,
            Action::LookUp => PolicyAction::LookUp,
            Action::LookDown => PolicyAction::LookDown,
            _ => return None,
        })
    }

    /// Whether this is one of the five navigation actions.
    pub fn is_navigation(self) -> bool {
        self.index() < 5
    }

    /// The simulator action: navigation as it is, interactions on `target`; `None` for the
    /// three tokens.
    pub fn to_action(self, target: Target) -> Option<Action> {
        Some(match self {
            PolicyAction::MoveAhead => Action::MoveAhead,
            PolicyAction::RotateLeft => Action::RotateLeft,
            PolicyAction::RotateRight => Action::RotateRight,
            PolicyAction::LookUp => Action::LookUp,
            PolicyAction::LookDown => Action::LookDown,
            PolicyAction::Interact(v) => Action::interaction(v, target),
            _ => return None,
        })
    }

    /// A short name for logs and tables.
    pub fn name(self) -> &'static str {
        match self {
            PolicyAction::Interact(v) => v.name(),
            PolicyAction::MoveAhead => "MoveAhead",
            PolicyAction::RotateLeft => "RotateLeft",
            PolicyAction::RotateRight => "RotateRight",
            PolicyAction::LookUp => "LookUp",
            PolicyAction::LookDown => "LookDown",
            PolicyAction::Manipulate => "Manipulate",
            PolicyAction::Stop => "<<stop>>",
            PolicyAction::Start => "<<start>>",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_round_trip_and_cover_the_vocabulary() {
        let all: Vec<_> = PolicyAction::all().collect();
        assert_eq!(all.len(), PolicyAction::COUNT);
        for (k, a) in all.iter().enumerate() {
            assert_eq!(a.index(), k, "{a:?}");
        }
        assert_eq!(
            PolicyAction::of_action(&Action::RotateLeft),
            Some(PolicyAction::RotateLeft)
        );
        assert_eq!(PolicyAction::of_action(&Action::MoveBack), None);
        let pick = Action::interaction(Verb::PickupObject, Target::ObjectId("Mug_1".into()));
        assert_eq!(
            PolicyAction::of_action(&pick),
            Some(PolicyAction::Interact(Verb::PickupObject))
        );
        assert!(PolicyAction::Stop.to_action(Target::ObjectId("x".into())).is_none());
    }
}
