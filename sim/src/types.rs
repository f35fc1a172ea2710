//! Plain types shared by every module: ids and poses (the agent's pose and object ids come from
//! the interface crate).

use glam::Vec3;
pub use hearth_api::{AgentPose, InstanceId, ObjectId, sin_cos_deg, wrap_deg};
use serde::{Deserialize, Serialize};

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
    }
}
