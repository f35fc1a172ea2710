//! The actions an agent can take, as data (defined in the interface crate, `hearth-api`).

pub use hearth_api::{Action, Mask, Target, Verb};
