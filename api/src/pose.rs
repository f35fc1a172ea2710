//! The agent's pose and the angle helpers its grid moves need.

use glam::Vec2;
use serde::{Deserialize, Serialize};

/// The agent's pose: where it stands on the floor, where it faces and how far it looks down.
/// Coordinates follow AI2-THOR's: metres, y up, headings in degrees clockwise seen from above,
/// 0° facing +z and 90° facing +x.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AgentPose {
    /// Position on the floor plane (x, z), metres.
    pub position: Vec2,
    /// Heading, degrees clockwise from +z seen from above, in [0, 360).
    pub rotation_deg: f32,
    /// Camera pitch in degrees, positive looking down (AI2-THOR's horizon).
    pub horizon_deg: f32,
}

impl AgentPose {
    /// The floor-plane unit vector the agent faces; exact at multiples of 90°.
    pub fn forward(&self) -> Vec2 {
        let (s, c) = sin_cos_deg(self.rotation_deg);
        Vec2::new(s, c)
    }

    /// The floor-plane unit vector to the agent's right; exact at multiples of 90°.
    pub fn right(&self) -> Vec2 {
        let (s, c) = sin_cos_deg(self.rotation_deg);
        Vec2::new(c, -s)
    }
}

/// Sine and cosine of an angle in degrees, exact (0, ±1) at multiples of 90° so that grid
/// moves land exactly on grid points.
pub fn sin_cos_deg(deg: f32) -> (f32, f32) {
    let quarter = deg / 90.0;
    if (quarter - quarter.round()).abs() < 1e-6 {
        match (quarter.round() as i64).rem_euclid(4) {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (0.0, -1.0),
            _ => (-1.0, 0.0),
        }
    } else {
        deg.to_radians().sin_cos()
    }
}

/// Normalises an angle in degrees to [0, 360).
pub fn wrap_deg(deg: f32) -> f32 {
    let w = deg.rem_euclid(360.0);
    if w >= 360.0 { 0.0 } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heading_follows_ai2thor_conventions() {
        let a = AgentPose {
            position: Vec2::ZERO,
            rotation_deg: 0.0,
            horizon_deg: 0.0,
        };
        assert!((a.forward() - Vec2::Y).length() < 1e-6);
        assert!(
            (a.right() - Vec2::X).length() < 1e-6,
            "at 0° the agent's right is +x"
        );
        assert_eq!(wrap_deg(-90.0), 270.0);
        assert_eq!(wrap_deg(360.0), 0.0);
    }
}
