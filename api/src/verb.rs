//! The seven interactions, as one enum with one index (the interaction policies' and the
//! action heads' order).

use std::fmt;

use serde::{Deserialize, Serialize};

/// An interaction verb: what an interaction action does to its target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Verb {
    PickupObject,
    PutObject,
    OpenObject,
    CloseObject,
    ToggleObjectOn,
    ToggleObjectOff,
    SliceObject,
}

impl Verb {
    /// All seven, in index order.
    pub const ALL: [Verb; 7] = [
        Verb::PickupObject,
        Verb::PutObject,
        Verb::OpenObject,
        Verb::CloseObject,
        Verb::ToggleObjectOn,
        Verb::ToggleObjectOff,
        Verb::SliceObject,
    ];

    /// The verb's place in [`Verb::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// AI2-THOR's action name, e.g. `PickupObject`.
    pub fn name(self) -> &'static str {
        match self {
            Verb::PickupObject => "PickupObject",
            Verb::PutObject => "PutObject",
            Verb::OpenObject => "OpenObject",
            Verb::CloseObject => "CloseObject",
            Verb::ToggleObjectOn => "ToggleObjectOn",
            Verb::ToggleObjectOff => "ToggleObjectOff",
            Verb::SliceObject => "SliceObject",
        }
    }

    /// Parses AI2-THOR's action name.
    pub fn from_name(name: &str) -> Option<Verb> {
        Verb::ALL.into_iter().find(|v| v.name() == name)
    }
}

impl fmt::Display for Verb {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_and_name_round_trip() {
        for (k, v) in Verb::ALL.into_iter().enumerate() {
            assert_eq!(v.index(), k);
            assert_eq!(Verb::from_name(v.name()), Some(v));
        }
        assert_eq!(Verb::from_name("Pickup"), None);
    }
}
