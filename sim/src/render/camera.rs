//! A pinhole camera with AI2-THOR's conventions: yaw clockwise from +z, horizon positive down.

use glam::{Mat4, Vec3, Vec4};
use serde::{Deserialize, Serialize};

/// Where the camera is and how it sees.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    /// Eye position, metres.
    pub position: Vec3,
    /// Heading, degrees clockwise from +z seen from above.
    pub yaw_deg: f32,
    /// Pitch, degrees, positive looking down (AI2-THOR's horizon).
    pub horizon_deg: f32,
    /// Vertical field of view, degrees.
    pub fov_deg: f32,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
}

/// Nearest distance drawn, metres.
pub const NEAR_M: f32 = 0.05;
/// Farthest distance drawn, metres.
pub const FAR_M: f32 = 100.0;

impl Camera {
    /// The camera's right, up and forward unit vectors in world space. At yaw 0 and horizon 0
    /// they are +x, +y, +z: the image shows +x on the right, as AI2-THOR's does.
    pub fn basis(&self) -> (Vec3, Vec3, Vec3) {
        let (sy, cy) = crate::types::sin_cos_deg(self.yaw_deg);
        let (sh, ch) = self.horizon_deg.to_radians().sin_cos();
        let forward = Vec3::new(sy * ch, -sh, cy * ch);
        let right = Vec3::new(cy, 0.0, -sy);
        let up = forward.cross(right);
        (right, up, forward)
    }

    /// World → view: x right, y up, z the distance along the viewing direction.
    pub fn view(&self) -> Mat4 {
        let (r, u, f) = self.basis();
        let e = self.position;
        Mat4::from_cols(
            Vec4::new(r.x, u.x, f.x, 0.0),
            Vec4::new(r.y, u.y, f.y, 0.0),
            Vec4::new(r.z, u.z, f.z, 0.0),
            Vec4::new(-r.dot(e), -u.dot(e), -f.dot(e), 1.0),
        )
    }

    /// View → clip, with depth in [0, 1] and w the view distance.
    pub fn projection(&self) -> Mat4 {
        let s = 1.0 / (self.fov_deg.to_radians() * 0.5).tan();
        let aspect = self.width as f32 / self.height as f32;
        let a = FAR_M / (FAR_M - NEAR_M);
        Mat4::from_cols(
            Vec4::new(s / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, s, 0.0, 0.0),
            Vec4::new(0.0, 0.0, a, 1.0),
            Vec4::new(0.0, 0.0, -a * NEAR_M, 0.0),
        )
    }

    /// The same camera turned by `yaw_deg` and tilted by `horizon_deg` more, for surround views.
    pub fn turned(&self, yaw_deg: f32, horizon_deg: f32) -> Camera {
        Camera {
            yaw_deg: crate::types::wrap_deg(self.yaw_deg + yaw_deg),
            horizon_deg: self.horizon_deg + horizon_deg,
            ..*self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> Camera {
        Camera {
            position: Vec3::new(0.0, 1.5, 0.0),
            yaw_deg: 0.0,
            horizon_deg: 0.0,
            fov_deg: 90.0,
            width: 300,
            height: 300,
        }
    }

    #[test]
    fn points_project_where_ai2thor_would_show_them() {
        let c = cam();
        let clip = c.projection() * c.view() * Vec4::new(1.0, 1.5, 2.0, 1.0);
        let ndc = clip / clip.w;
        assert!(ndc.x > 0.0, "+x is on the right at yaw 0");
        assert!((clip.w - 2.0).abs() < 1e-5, "w is the view distance");
        let down = Camera {
            horizon_deg: 30.0,
            ..c
        };
        let (_, _, f) = down.basis();
        assert!(f.y < 0.0, "a positive horizon looks down");
    }
}
