//! Plain 2-D and 3-D geometry on the floor plane and on oriented boxes.

use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

/// A box rotated about the vertical axis: what every wall, piece of furniture and object is to
/// physics, navigation and containment.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrientedBox {
    /// Centre in metres.
    pub center: Vec3,
    /// Half the size along the box's own x, y, z axes, metres.
    pub half_extents: Vec3,
    /// Rotation about +y in degrees (AI2-THOR's convention: local +z faces (sin, 0, cos)).
    pub yaw_deg: f32,
}

impl OrientedBox {
    /// The box's point nearest to `p` (p itself when inside).
    pub fn closest_point(&self, p: Vec3) -> Vec3 {
        let local = self.to_local(p);
        let clamped = local.clamp(-self.half_extents, self.half_extents);
        self.to_world(clamped)
    }

    /// Distance from `p` to the box, 0 inside.
    pub fn distance(&self, p: Vec3) -> f32 {
        (self.closest_point(p) - p).length()
    }

    /// Whether the vertical line through `p` (x, z) crosses the box's footprint.
    pub fn footprint_contains(&self, p: Vec2) -> bool {
        let local = self.to_local(Vec3::new(p.x, self.center.y, p.y));
        local.x.abs() <= self.half_extents.x && local.z.abs() <= self.half_extents.z
    }

    /// Height of the top face.
    pub fn top(&self) -> f32 {
        self.center.y + self.half_extents.y
    }

    /// Height of the bottom face.
    pub fn bottom(&self) -> f32 {
        self.center.y - self.half_extents.y
    }

    /// The four footprint corners on the floor plane.
    pub fn footprint(&self) -> [Vec2; 4] {
        let h = self.half_extents;
        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(sx, sz)| {
            let w = self.to_world(Vec3::new(sx * h.x, 0.0, sz * h.z));
            Vec2::new(w.x, w.z)
        })
    }

    fn frame(&self) -> crate::types::Pose {
        crate::types::Pose {
            position: self.center,
            yaw_deg: self.yaw_deg,
        }
    }

    fn to_local(&self, p: Vec3) -> Vec3 {
        self.frame().inverse_transform_point(p)
    }

    fn to_world(&self, l: Vec3) -> Vec3 {
        self.frame().transform_point(l)
    }
}

/// Whether `p` lies inside the polygon (even-odd rule); points on an edge count as inside.
pub fn point_in_polygon(p: Vec2, polygon: &[Vec2]) -> bool {
    if polygon.len() < 3 {
        return false;
    }
    let mut inside = false;
    for i in 0..polygon.len() {
        let a = polygon[i];
        let b = polygon[(i + 1) % polygon.len()];
        if distance_to_segment(p, a, b) < 1e-4 {
            return true;
        }
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Signed area of a polygon: positive when its corners run counter-clockwise in the (x, z) plane.
pub fn signed_area(polygon: &[Vec2]) -> f32 {
    let n = polygon.len();
    (0..n)
        .map(|i| polygon[i].perp_dot(polygon[(i + 1) % n]))
        .sum::<f32>()
        * 0.5
}

/// Distance from `p` to the segment `a`–`b`.
pub fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).length()
}

/// Whether two segments cross at a point interior to both (shared endpoints do not count).
pub fn segments_cross(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let o = |p: Vec2, q: Vec2, r: Vec2| (q - p).perp_dot(r - p);
    let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
    const E: f32 = 1e-6;
    ((d1 > E && d2 < -E) || (d1 < -E && d2 > E)) && ((d3 > E && d4 < -E) || (d3 < -E && d4 > E))
}

/// Whether any two non-adjacent edges of the polygon cross.
pub fn is_self_intersecting(polygon: &[Vec2]) -> bool {
    let n = polygon.len();
    for i in 0..n {
        for j in i + 1..n {
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            let (a, b) = (polygon[i], polygon[(i + 1) % n]);
            let (c, d) = (polygon[j], polygon[(j + 1) % n]);
            if segments_cross(a, b, c, d) {
                return true;
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<Vec2> {
        vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(0.0, 2.0),
        ]
    }

    #[test]
    fn polygons() {
        let sq = square();
        assert!(point_in_polygon(Vec2::new(1.0, 1.0), &sq));
        assert!(
            point_in_polygon(Vec2::new(2.0, 1.0), &sq),
            "edges count as inside"
        );
        assert!(!point_in_polygon(Vec2::new(3.0, 1.0), &sq));
        assert_eq!(signed_area(&sq), 4.0);
        assert!(!is_self_intersecting(&sq));
        let bow = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(0.0, 2.0),
        ];
        assert!(is_self_intersecting(&bow));
    }

    #[test]
    fn oriented_boxes() {
        let b = OrientedBox {
            center: Vec3::new(0.0, 0.5, 0.0),
            half_extents: Vec3::new(1.0, 0.5, 0.1),
            yaw_deg: 90.0,
        };
        // Rotated 90°: the long axis now runs along z.
        assert!(b.footprint_contains(Vec2::new(0.05, 0.9)));
        assert!(!b.footprint_contains(Vec2::new(0.9, 0.05)));
        assert!((b.distance(Vec3::new(0.0, 0.5, 3.0)) - 2.0).abs() < 1e-5);
        assert_eq!(b.top(), 1.0);
    }
}
