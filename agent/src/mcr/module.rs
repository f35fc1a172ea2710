//! MCR-Agent's trainable policies by name: the master policy (`nav`), the seven interaction
//! policies, and the single interaction policy of the ablation without modular interaction
//! policies (`interact`), and the flat policy of the ablations without the hierarchy (`flat`).

use std::fmt;
use std::str::FromStr;

use hearth_api::SubgoalKind;
use serde::{Deserialize, Serialize};

use crate::error::AgentError;

/// One of the eight policies, or the single interaction policy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PolicyModule {
    Nav,
    Pickup,
    Put,
    Cool,
    Heat,
    Clean,
    Slice,
    Toggle,
    /// One policy for every interaction subgoal (the paper's "w/o MIP"), reading only the
    /// subgoal's instruction to tell which it is.
    Interact,
    /// One policy for every action of an episode, navigation and interaction (the paper's
    /// "w/o NIH"), over the concatenated step-by-step instructions.
    Flat,
}

impl PolicyModule {
    /// All eight, the master policy first, then in [`SubgoalKind`] order.
    pub const ALL: [PolicyModule; 8] = [
        PolicyModule::Nav,
        PolicyModule::Pickup,
        PolicyModule::Put,
        PolicyModule::Cool,
        PolicyModule::Heat,
        PolicyModule::Clean,
        PolicyModule::Slice,
        PolicyModule::Toggle,
    ];

    /// The subgoal types it carries out (GotoLocation for the master policy; all seven
    /// interactions for `interact`).
    pub fn kinds(self) -> &'static [SubgoalKind] {
        match self {
            PolicyModule::Interact => SubgoalKind::interactions(),
            PolicyModule::Flat => &SubgoalKind::ALL,
            m => std::slice::from_ref(&SubgoalKind::ALL[m as usize]),
        }
    }

    /// Whether it is an interaction policy (one of the seven, or `interact`).
    pub fn interacts(self) -> bool {
        !matches!(self, PolicyModule::Nav | PolicyModule::Flat)
    }

    /// Whether it reads the five surround views and the OEM's class, as the master policy
    /// does (the flat policy too, by default).
    pub fn navigates(self) -> bool {
        matches!(self, PolicyModule::Nav | PolicyModule::Flat)
    }

    /// The policy of a subgoal type.
    pub fn of_kind(kind: SubgoalKind) -> PolicyModule {
        PolicyModule::ALL[kind.index()]
    }

    /// Its name on the command line and as a folder.
    pub fn name(self) -> &'static str {
        match self {
            PolicyModule::Nav => "nav",
            PolicyModule::Pickup => "pickup",
            PolicyModule::Put => "put",
            PolicyModule::Cool => "cool",
            PolicyModule::Heat => "heat",
            PolicyModule::Clean => "clean",
            PolicyModule::Slice => "slice",
            PolicyModule::Toggle => "toggle",
            PolicyModule::Interact => "interact",
            PolicyModule::Flat => "flat",
        }
    }
}

impl fmt::Display for PolicyModule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PolicyModule {
    type Err = AgentError;

    fn from_str(s: &str) -> Result<PolicyModule, AgentError> {
        PolicyModule::ALL
            .into_iter()
            .chain([PolicyModule::Interact, PolicyModule::Flat])
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                AgentError::Invalid(format!(
                    "unknown policy {s:?}: one of nav, pickup, put, cool, heat, clean, slice, \
                     toggle, interact, flat"
                ))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modules_follow_the_subgoal_order() {
        for m in PolicyModule::ALL {
            assert_eq!(m.kinds().len(), 1);
            assert_eq!(PolicyModule::of_kind(m.kinds()[0]), m);
            assert_eq!(m.name().parse::<PolicyModule>().unwrap(), m);
        }
        assert_eq!(PolicyModule::Nav.kinds(), [SubgoalKind::GotoLocation]);
        assert_eq!(PolicyModule::Interact.kinds(), SubgoalKind::interactions());
        assert_eq!("interact".parse::<PolicyModule>().unwrap(), PolicyModule::Interact);
        assert!("walk".parse::<PolicyModule>().is_err());
    }
}
