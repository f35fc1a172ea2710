//! Plain types shared by every module: ids and poses.

use std::fmt;

use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

/// A stable, readable object id such as `Mug_3`: the type name and a per-type counter in
/// scene-file order (furniture first, then objects), unless the scene names the id itself.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct ObjectId(pub String);

impl fmt::Display for ObjectId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl ObjectId {
    /// The id as a string slice.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

/// Where an object stands: the centre of its bounding box's bottom face, and its rotation about
/// the vertical axis. Hearth's coordinates follow AI2-THOR's: metres, y up, yaw in degrees
/// clockwise seen from above, 0° facing +z and 90° facing +x.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Centre of the bottom face, metres.
    pub position: Vec3,
    /// Rotation about +y, degrees.
    pub yaw_deg: f32,
}

impl Pose {
    /// The unit vector the pose's local +z axis points along.
    pub fn forward(&self) -> Vec3 {
        let r = self.yaw_deg.to_radians();
        Vec3::new(r.sin(), 0.0, r.cos())
    }

    /// Maps a point given in the pose's frame (origin at the bottom centre) to world space.
    pub fn transform_point(&self, local: Vec3) -> Vec3 {
        let (s, c) = self.yaw_deg.to_radians().sin_cos();
        self.position
            + Vec3::new(
                c * local.x + s * local.z,
                local.y,
                -s * local.x + c * local.z,
            )
    }

    /// Maps a world-space point into the pose's frame.
    pub fn inverse_transform_point(&self, world: Vec3) -> Vec3 {
        let d = world - self.position;
        let (s, c) = self.yaw_deg.to_radians().sin_cos();
        Vec3::new(c * d.x - s * d.z, d.y, s * d.x + c * d.z)
    }
}

/// The agent's pose: where it stands on the floor, where it faces and how far it looks down.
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
    fn yaw_follows_ai2thor_conventions() {
        let p = Pose {
            position: Vec3::ZERO,
            yaw_deg: 90.0,
        };
        assert!((p.forward() - Vec3::X).length() < 1e-6);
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
    }

    #[test]
    fn transforms_round_trip() {
        let p = Pose {
            position: Vec3::new(1.0, 0.5, -2.0),
            yaw_deg: 33.0,
        };
        let w = p.transform_point(Vec3::new(0.3, 0.1, -0.7));
        let back = p.inverse_transform_point(w);
        assert!((back - Vec3::new(0.3, 0.1, -0.7)).length() < 1e-5);
        assert_eq!(wrap_deg(-90.0), 270.0);
        assert_eq!(wrap_deg(360.0), 0.0);
    }
}
