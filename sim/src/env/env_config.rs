//! Settings of one environment.

use serde::{Deserialize, Serialize};

use crate::navigation::AgentConfig;
use crate::physics::PhysicsConfig;
use crate::render::RenderConfig;

/// Everything an [`Env`](crate::Env) is configured by. Read from RON or JSON; unknown fields are refused.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvConfig {
    /// The agent's body, camera and step sizes. Default: AI2-THOR's constants.
    pub agent: AgentConfig,
    /// Physics settings. Default: 1/60 s steps.
    pub physics: PhysicsConfig,
    /// Rendering: frame size, field of view, backend. Default: 300 x 300, 90°, auto.
    pub render: RenderConfig,
    /// Start each episode at a reachable grid position and heading drawn from the reset seed
    /// instead of the scene's start pose. Default: false.
    pub random_start: bool,
}
