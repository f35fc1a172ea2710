//! MCR-Agent's trainable policies by name: the master policy (`nav`) and the seven interaction
//! policies.

use std::fmt;
use std::str::FromStr;

use hearth_api::SubgoalKind;
use serde::{Deserialize, Serialize};

use crate::error::AgentError;

/// One of the eight policies.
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

    /// The subgoal type it carries out (GotoLocation for the master policy).
    pub fn kind(self) -> SubgoalKind {
        SubgoalKind::ALL[self as usize]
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
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                AgentError::Invalid(format!(
                    "unknown policy {s:?}: one of nav, pickup, put, cool, heat, clean, slice, toggle"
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
            assert_eq!(PolicyModule::of_kind(m.kind()), m);
            assert_eq!(m.name().parse::<PolicyModule>().unwrap(), m);
        }
        assert_eq!(PolicyModule::Nav.kind(), SubgoalKind::GotoLocation);
        assert!("walk".parse::<PolicyModule>().is_err());
    }
}
