//! Object states: open, on, dirty, sliced, temperature, held.

use serde::{Deserialize, Serialize};

/// An object's temperature as AI2-THOR reports it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Temperature {
    #[default]
    RoomTemp,
    Hot,
    Cold,
}

/// The mutable state of one object. Flags that a type does not afford stay false.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ObjectState {
    /// Door or lid open (openable types).
    pub is_open: bool,
    /// Switched on (toggleable types).
    pub is_on: bool,
    /// Dirty (dirtyable types).
    pub is_dirty: bool,
    /// Has been sliced (sliceable types).
    pub is_sliced: bool,
    /// Hot, cold or room temperature.
    pub temperature: Temperature,
    /// In the agent's hand.
    pub is_picked_up: bool,
    /// Washed under a running faucet since the episode began (ALFRED's "cleaned" condition).
    pub was_cleaned: bool,
    /// Heated since the episode began (ALFRED's "heated" condition).
    pub was_heated: bool,
    /// Cooled since the episode began (ALFRED's "cooled" condition).
    pub was_cooled: bool,
}
