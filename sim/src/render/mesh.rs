//! Procedural indexed meshes, one per catalogue shape, in a unit box: x and z in [-0.5, 0.5],
//! y in [0, 1] (the bottom face at y = 0, matching bottom-centre poses).

use glam::{Vec2, Vec3};

use crate::catalogue::Shape;

/// One vertex: position, normal, a brightness factor for the part it belongs to, and whether the
/// part glows when the object is on (lamp shades, screens).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(C)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub shade: f32,
    pub glow: f32,
}

/// An indexed triangle mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
    /// Every face is flat (its vertex normals are its face normal) and either part of a closed
    /// convex piece or a one-sided plane seen from its front: faces turned away from the camera
    /// are hidden, so a renderer may skip them without changing the image.
    pub cull_back_faces: bool,
}

impl Mesh {
    /// Number of triangles.
    pub fn triangles(&self) -> usize {
        self.indices.len() / 3
    }

    fn vertex(&mut self, p: Vec3, n: Vec3, shade: f32, glow: f32) -> u32 {
        self.vertices.push(Vertex {
            position: p.to_array(),
            normal: n.normalize_or_zero().to_array(),
            shade,
            glow,
        });
        (self.vertices.len() - 1) as u32
    }

    fn quad(&mut self, corners: [Vec3; 4], n: Vec3, shade: f32, glow: f32) {
        let i: Vec<u32> = corners
            .iter()
            .map(|&c| self.vertex(c, n, shade, glow))
            .collect();
        self.indices
            .extend_from_slice(&[i[0], i[1], i[2], i[0], i[2], i[3]]);
    }

    /// An axis-aligned box from `lo` to `hi`.
    pub fn add_box(&mut self, lo: Vec3, hi: Vec3, shade: f32) {
        self.add_box_glow(lo, hi, shade, 0.0);
    }

    fn add_box_glow(&mut self, lo: Vec3, hi: Vec3, shade: f32, glow: f32) {
        let (a, b) = (lo, hi);
        let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
        self.quad(
            [
                v(b.x, a.y, a.z),
                v(b.x, b.y, a.z),
                v(b.x, b.y, b.z),
                v(b.x, a.y, b.z),
            ],
            Vec3::X,
            shade,
            glow,
        );
        self.quad(
            [
                v(a.x, a.y, b.z),
                v(a.x, b.y, b.z),
                v(a.x, b.y, a.z),
                v(a.x, a.y, a.z),
            ],
            Vec3::NEG_X,
            shade,
            glow,
        );
        self.quad(
            [
                v(a.x, b.y, a.z),
                v(a.x, b.y, b.z),
                v(b.x, b.y, b.z),
                v(b.x, b.y, a.z),
            ],
            Vec3::Y,
            shade,
            glow,
        );
        self.quad(
            [
                v(a.x, a.y, b.z),
                v(a.x, a.y, a.z),
                v(b.x, a.y, a.z),
                v(b.x, a.y, b.z),
            ],
            Vec3::NEG_Y,
            shade,
            glow,
        );
        self.quad(
            [
                v(a.x, a.y, b.z),
                v(b.x, a.y, b.z),
                v(b.x, b.y, b.z),
                v(a.x, b.y, b.z),
            ],
            Vec3::Z,
            shade,
            glow,
        );
        self.quad(
            [
                v(b.x, a.y, a.z),
                v(a.x, a.y, a.z),
                v(a.x, b.y, a.z),
                v(b.x, b.y, a.z),
            ],
            Vec3::NEG_Z,
            shade,
            glow,
        );
    }

    /// A vertical cylinder (elliptic when `radius` differs in x and z) with optional caps.
    #[allow(clippy::too_many_arguments)]
    pub fn add_cylinder(
        &mut self,
        centre: Vec2,
        radius: Vec2,
        y0: f32,
        y1: f32,
        segments: u32,
        caps: (bool, bool),
        shade: f32,
        glow: f32,
    ) {
        let ring = |k: u32| {
            let t = k as f32 / segments as f32 * std::f32::consts::TAU;
            (t.sin(), t.cos())
        };
        for k in 0..segments {
            let (s0, c0) = ring(k);
            let (s1, c1) = ring(k + 1);
            let p = |s: f32, c: f32, y: f32| {
                Vec3::new(centre.x + s * radius.x, y, centre.y + c * radius.y)
            };
            let n0 = Vec3::new(s0 / radius.x, 0.0, c0 / radius.y);
            let n1 = Vec3::new(s1 / radius.x, 0.0, c1 / radius.y);
            let i = [
                self.vertex(p(s0, c0, y0), n0, shade, glow),
                self.vertex(p(s1, c1, y0), n1, shade, glow),
                self.vertex(p(s1, c1, y1), n1, shade, glow),
                self.vertex(p(s0, c0, y1), n0, shade, glow),
            ];
            self.indices
                .extend_from_slice(&[i[0], i[1], i[2], i[0], i[2], i[3]]);
        }
        for (on, y, n) in [(caps.0, y0, Vec3::NEG_Y), (caps.1, y1, Vec3::Y)] {
            if !on {
                continue;
            }
            let c = self.vertex(Vec3::new(centre.x, y, centre.y), n, shade, glow);
            for k in 0..segments {
                let (s0, c0) = ring(k);
                let (s1, c1) = ring(k + 1);
                let a = self.vertex(
                    Vec3::new(centre.x + s0 * radius.x, y, centre.y + c0 * radius.y),
                    n,
                    shade,
                    glow,
                );
                let b = self.vertex(
                    Vec3::new(centre.x + s1 * radius.x, y, centre.y + c1 * radius.y),
                    n,
                    shade,
                    glow,
                );
                self.indices.extend_from_slice(&[c, a, b]);
            }
        }
    }

    /// An ellipsoid centred at `centre` with radii `radii`.
    pub fn add_sphere(&mut self, centre: Vec3, radii: Vec3, rings: u32, segments: u32, shade: f32) {
        let base = self.vertices.len() as u32;
        for r in 0..=rings {
            let phi = r as f32 / rings as f32 * std::f32::consts::PI;
            for s in 0..=segments {
                let theta = s as f32 / segments as f32 * std::f32::consts::TAU;
                let unit = Vec3::new(phi.sin() * theta.sin(), phi.cos(), phi.sin() * theta.cos());
                self.vertex(centre + unit * radii, unit / radii, shade, 0.0);
            }
        }
        let row = segments + 1;
        for r in 0..rings {
            for s in 0..segments {
                let a = base + r * row + s;
                let b = a + row;
                self.indices
                    .extend_from_slice(&[a, b, b + 1, a, b + 1, a + 1]);
            }
        }
    }

    /// An open-topped box: a floor and four walls of thickness `wall`, inside and out.
    fn add_open_box(&mut self, wall: f32, floor: f32, shade: f32) {
        let (lo, hi) = (-0.5, 0.5);
        self.add_box(Vec3::new(lo, 0.0, lo), Vec3::new(hi, floor, hi), shade);
        self.add_box(Vec3::new(lo, 0.0, lo), Vec3::new(hi, 1.0, lo + wall), shade);
        self.add_box(Vec3::new(lo, 0.0, hi - wall), Vec3::new(hi, 1.0, hi), shade);
        self.add_box(Vec3::new(lo, 0.0, lo), Vec3::new(lo + wall, 1.0, hi), shade);
        self.add_box(Vec3::new(hi - wall, 0.0, lo), Vec3::new(hi, 1.0, hi), shade);
    }

    /// The mesh for a catalogue shape.
    pub fn for_shape(shape: Shape) -> Mesh {
        let mut m = Mesh {
            cull_back_faces: matches!(
                shape,
                Shape::Box
                    | Shape::Utensil
                    | Shape::Basin
                    | Shape::Table
                    | Shape::Chair
                    | Shape::Sofa
                    | Shape::Bed
                    | Shape::Cabinet
                    | Shape::Shelf
                    | Shape::Laptop
            ),
            ..Mesh::default()
        };
        let v = Vec3::new;
        let half = Vec2::splat(0.5);
        match shape {
            Shape::Box => m.add_box(v(-0.5, 0.0, -0.5), v(0.5, 1.0, 0.5), 1.0),
            Shape::Sphere => m.add_sphere(v(0.0, 0.5, 0.0), Vec3::splat(0.5), 6, 10, 1.0),
            Shape::Cylinder => {
                m.add_cylinder(Vec2::ZERO, half, 0.0, 1.0, 12, (true, true), 1.0, 0.0)
            }
            Shape::Bottle => {
                m.add_cylinder(Vec2::ZERO, half, 0.0, 0.62, 12, (true, true), 1.0, 0.0);
                m.add_cylinder(
                    Vec2::ZERO,
                    Vec2::splat(0.32),
                    0.62,
                    0.75,
                    10,
                    (false, true),
                    1.0,
                    0.0,
                );
                m.add_cylinder(
                    Vec2::ZERO,
                    Vec2::splat(0.16),
                    0.75,
                    1.0,
                    8,
                    (false, true),
                    0.8,
                    0.0,
                );
            }
            Shape::Mug => {
                m.add_cylinder(
                    Vec2::new(-0.12, 0.0),
                    Vec2::new(0.38, 0.5),
                    0.0,
                    1.0,
                    12,
                    (true, true),
                    1.0,
                    0.0,
                );
                m.add_box(v(0.26, 0.25, -0.08), v(0.5, 0.35, 0.08), 0.9);
                m.add_box(v(0.26, 0.7, -0.08), v(0.5, 0.8, 0.08), 0.9);
                m.add_box(v(0.4, 0.25, -0.08), v(0.5, 0.8, 0.08), 0.9);
            }
            Shape::Bowl => {
                m.add_cylinder(
                    Vec2::ZERO,
                    Vec2::splat(0.3),
                    0.0,
                    0.25,
                    10,
                    (true, false),
                    0.9,
                    0.0,
                );
                m.add_cylinder(Vec2::ZERO, half, 0.25, 1.0, 12, (true, false), 1.0, 0.0);
                m.add_cylinder(
                    Vec2::ZERO,
                    Vec2::splat(0.42),
                    0.3,
                    1.0,
                    12,
                    (false, false),
                    0.75,
                    0.0,
                );
                m.add_cylinder(
                    Vec2::ZERO,
                    Vec2::splat(0.42),
                    0.28,
                    0.3,
                    12,
                    (false, true),
                    0.7,
                    0.0,
                );
            }
            Shape::Plate => m.add_cylinder(Vec2::ZERO, half, 0.0, 1.0, 16, (true, true), 1.0, 0.0),
            Shape::Utensil => {
                m.add_box(v(-0.2, 0.0, -0.5), v(0.2, 0.6, 0.1), 0.8);
                m.add_box(v(-0.5, 0.0, 0.1), v(0.5, 1.0, 0.5), 1.0);
            }
            Shape::Basin => m.add_open_box(0.08, 0.1, 1.0),
            Shape::Table => {
                m.add_box(v(-0.5, 0.92, -0.5), v(0.5, 1.0, 0.5), 1.0);
                for (x, z) in [(-0.45, -0.45), (0.45, -0.45), (0.45, 0.45), (-0.45, 0.45)] {
                    m.add_box(
                        v(x - 0.04, 0.0, z - 0.04),
                        v(x + 0.04, 0.92, z + 0.04),
                        0.75,
                    );
                }
            }
            Shape::Chair => {
                m.add_box(v(-0.5, 0.47, -0.5), v(0.5, 0.53, 0.5), 1.0);
                m.add_box(v(-0.5, 0.53, -0.5), v(0.5, 1.0, -0.4), 0.9);
                for (x, z) in [(-0.42, -0.42), (0.42, -0.42), (0.42, 0.42), (-0.42, 0.42)] {
                    m.add_box(v(x - 0.06, 0.0, z - 0.06), v(x + 0.06, 0.47, z + 0.06), 0.7);
                }
            }
            Shape::Sofa => {
                m.add_box(v(-0.5, 0.0, -0.5), v(0.5, 0.5, 0.5), 1.0);
                m.add_box(v(-0.5, 0.5, -0.5), v(0.5, 1.0, -0.22), 0.85);
                m.add_box(v(-0.5, 0.5, -0.22), v(-0.4, 0.72, 0.5), 0.9);
                m.add_box(v(0.4, 0.5, -0.22), v(0.5, 0.72, 0.5), 0.9);
            }
            Shape::Bed => {
                m.add_box(v(-0.5, 0.0, -0.5), v(0.5, 0.3, 0.5), 0.6);
                m.add_box(v(-0.48, 0.3, -0.45), v(0.48, 0.55, 0.5), 1.0);
                m.add_box(v(-0.5, 0.0, -0.5), v(0.5, 1.0, -0.45), 0.5);
            }
            Shape::Cabinet => {
                m.add_box(v(-0.5, 0.0, -0.5), v(0.5, 1.0, 0.48), 1.0);
                m.add_box(v(-0.45, 0.05, 0.48), v(0.45, 0.95, 0.5), 0.9);
            }
            Shape::Shelf => m.add_box(v(-0.5, 0.0, -0.5), v(0.5, 1.0, 0.5), 1.0),
            Shape::Lamp => {
                m.add_cylinder(
                    Vec2::ZERO,
                    Vec2::splat(0.3),
                    0.0,
                    0.05,
                    10,
                    (true, true),
                    0.7,
                    0.0,
                );
                m.add_cylinder(
                    Vec2::ZERO,
                    Vec2::splat(0.05),
                    0.05,
                    0.7,
                    6,
                    (false, false),
                    0.6,
                    0.0,
                );
                m.add_cylinder(Vec2::ZERO, half, 0.65, 1.0, 12, (true, true), 1.0, 1.0);
            }
            Shape::Laptop => {
                m.add_box(v(-0.5, 0.0, -0.5), v(0.5, 1.0, 0.45), 1.0);
                m.add_box_glow(v(-0.45, 0.05, 0.45), v(0.45, 0.95, 0.5), 0.5, 1.0);
            }
            Shape::Plant => {
                m.add_cylinder(
                    Vec2::ZERO,
                    Vec2::splat(0.3),
                    0.0,
                    0.35,
                    10,
                    (true, true),
                    0.55,
                    0.0,
                );
                m.add_sphere(v(0.0, 0.67, 0.0), v(0.5, 0.33, 0.5), 5, 10, 1.0);
            }
        }
        m
    }

    /// A flat polygon at height `y` facing up (or down), triangulated by ear clipping. `outline`
    /// runs counter-clockwise in (x, z).
    pub fn polygon(outline: &[Vec2], y: f32, facing_up: bool) -> Mesh {
        let mut m = Mesh {
            cull_back_faces: true,
            ..Mesh::default()
        };
        let n = if facing_up { Vec3::Y } else { Vec3::NEG_Y };
        let ids: Vec<u32> = outline
            .iter()
            .map(|p| m.vertex(Vec3::new(p.x, y, p.y), n, 1.0, 0.0))
            .collect();
        for [a, b, c] in ear_clip(outline) {
            m.indices.extend_from_slice(&[ids[a], ids[b], ids[c]]);
        }
        m
    }
}

/// Triangulates a simple counter-clockwise polygon.
fn ear_clip(poly: &[Vec2]) -> Vec<[usize; 3]> {
    let mut idx: Vec<usize> = (0..poly.len()).collect();
    let mut out = Vec::new();
    let cross = |a: Vec2, b: Vec2, c: Vec2| (b - a).perp_dot(c - a);
    let mut guard = 0;
    while idx.len() > 3 && guard < 10_000 {
        guard += 1;
        let n = idx.len();
        let mut clipped = false;
        for i in 0..n {
            let (ia, ib, ic) = (idx[(i + n - 1) % n], idx[i], idx[(i + 1) % n]);
            let (a, b, c) = (poly[ia], poly[ib], poly[ic]);
            if cross(a, b, c) <= 1e-9 {
                continue;
            }
            let inside = idx.iter().any(|&j| {
                j != ia && j != ib && j != ic && {
                    let p = poly[j];
                    cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
                }
            });
            if !inside {
                out.push([ia, ib, ic]);
                idx.remove(i);
                clipped = true;
                break;
            }
        }
        if !clipped {
            break;
        }
    }
    if idx.len() == 3 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shape_has_a_mesh_inside_the_unit_box() {
        for shape in Shape::ALL {
            let m = Mesh::for_shape(shape);
            assert!(m.triangles() >= 12, "{shape:?}");
            assert!(m.indices.iter().all(|&i| (i as usize) < m.vertices.len()));
            for v in &m.vertices {
                let [x, y, z] = v.position;
                assert!(
                    x.abs() <= 0.5001 && z.abs() <= 0.5001 && (-0.0001..=1.0001).contains(&y),
                    "{shape:?} {v:?}"
                );
            }
        }
    }

    #[test]
    fn an_l_shaped_floor_triangulates_fully() {
        let l = [
            (0.0, 0.0),
            (6.0, 0.0),
            (6.0, 3.0),
            (4.0, 3.0),
            (4.0, 5.0),
            (0.0, 5.0),
        ]
        .map(|(x, z)| Vec2::new(x, z));
        let m = Mesh::polygon(&l, 0.0, true);
        assert_eq!(m.triangles(), 4);
        let area: f32 = m
            .indices
            .chunks(3)
            .map(|t| {
                let p = |i: u32| {
                    Vec2::new(
                        m.vertices[i as usize].position[0],
                        m.vertices[i as usize].position[2],
                    )
                };
                (p(t[1]) - p(t[0])).perp_dot(p(t[2]) - p(t[0])) * 0.5
            })
            .sum();
        assert!((area - 26.0).abs() < 1e-4);
    }
}
