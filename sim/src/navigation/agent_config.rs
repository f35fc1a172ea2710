//! The agent's body, camera and step sizes.

use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::physics::AgentShape;

/// The agent's constants. Defaults are AI2-THOR's as ALFRED uses them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AgentConfig {
    /// Length of one MoveAhead/MoveBack/MoveLeft/MoveRight and the reachable grid's spacing, metres. Default: 0.25.
    pub step_m: f32,
    /// RotateLeft/RotateRight angle, degrees. Default: 90.
    pub rotate_step_deg: f32,
    /// LookUp/LookDown angle, degrees. Default: 15.
    pub horizon_step_deg: f32,
    /// Lowest horizon (looking up), degrees. Default: -30.
    pub min_horizon_deg: f32,
    /// Highest horizon (looking down), degrees. Default: 60.
    pub max_horizon_deg: f32,
    /// Body capsule radius, metres. Default: 0.2.
    pub radius_m: f32,
    /// Body height, metres. Default: 1.8.
    pub height_m: f32,
    /// Gap under the body capsule, metres: objects lower than this do not block. Default: 0.02.
    pub clearance_m: f32,
    /// Camera height above the floor, metres. Default: 1.5.
    pub camera_height_m: f32,
    /// Height reported as the agent's y (its body centre, as ALFRED's poses give it), metres. Default: 0.9.
    pub body_y_m: f32,
    /// Interaction and visibility distance from the camera, metres. Default: 1.5.
    pub visibility_distance_m: f32,
}

impl Default for AgentConfig {
    fn default() -> Self {
        AgentConfig {
            step_m: 0.25,
            rotate_step_deg: 90.0,
            horizon_step_deg: 15.0,
            min_horizon_deg: -30.0,
            max_horizon_deg: 60.0,
            radius_m: 0.2,
            height_m: 1.8,
            clearance_m: 0.02,
            camera_height_m: 1.5,
            body_y_m: 0.9,
            visibility_distance_m: 1.5,
        }
    }
}

impl AgentConfig {
    /// The body's collision shape.
    pub fn shape(&self) -> AgentShape {
        AgentShape {
            radius_m: self.radius_m,
            height_m: self.height_m,
            clearance_m: self.clearance_m,
        }
    }

    /// Checks the values make sense, so that stepping never meets a nonsensical config.
    pub fn validate(&self) -> Result<(), SimError> {
        let positive = [
            ("step_m", self.step_m),
            ("rotate_step_deg", self.rotate_step_deg),
            ("horizon_step_deg", self.horizon_step_deg),
            ("radius_m", self.radius_m),
            ("height_m", self.height_m),
            ("camera_height_m", self.camera_height_m),
            ("visibility_distance_m", self.visibility_distance_m),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(SimError::Config(format!(
                    "agent.{name} must be a positive number, got {v}"
                )));
            }
        }
        // Written so that a NaN bound fails too.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(self.min_horizon_deg <= self.max_horizon_deg)
            || self.height_m <= 2.0 * self.radius_m + self.clearance_m
        {
            return Err(SimError::Config(
                "agent: horizon range or body size is inconsistent".into(),
            ));
        }
        Ok(())
    }
}
