//! The extract step: from the simulation's snapshot (scene + metadata) to plain draw data.
//! Rendering reads this and never writes simulation state.

use std::collections::HashMap;

use glam::{Mat3, Mat4, Quat, Vec3};

use super::mesh::Mesh;
use crate::catalogue::Shape;
use crate::scene::Scene;
use crate::types::InstanceId;
use hearth_api::Metadata;

/// One mesh instance to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawItem {
    /// Index into [`MeshLibrary::meshes`].
    pub mesh: u32,
    /// Mesh space → world.
    pub model: Mat4,
    /// Normal transform (inverse transpose of the model's linear part).
    pub normal: Mat3,
    /// Base colour, linear RGB.
    pub albedo: Vec3,
    /// Instance id written to the instance buffer.
    pub instance: InstanceId,
    /// 1 when the object is switched on: its glowing parts light up.
    pub glow: f32,
}

/// A point light, colour already scaled by intensity (linear RGB).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    pub position: Vec3,
    pub colour: Vec3,
}

/// Everything one frame draws.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameScene {
    pub items: Vec<DrawItem>,
    pub lights: Vec<PointLight>,
}

impl FrameScene {
    /// Triangles submitted for drawing.
    pub fn triangles(&self, meshes: &MeshLibrary) -> usize {
        self.items
            .iter()
            .map(|i| meshes.meshes[i.mesh as usize].triangles())
            .sum()
    }
}

/// The meshes of one scene: one per shape, plus each room's floor and ceiling. Built once per
/// scene and shared by every frame (and uploaded once by the GPU backend).
#[derive(Clone, Debug)]
pub struct MeshLibrary {
    /// Unique per library made, so uploads can be cached without trusting memory addresses.
    id: u64,
    pub meshes: Vec<Mesh>,
    /// Bounding sphere (centre, radius) of each mesh, in mesh space.
    spheres: Vec<(Vec3, f32)>,
    shapes: HashMap<Shape, u32>,
    /// (floor, ceiling) mesh per room.
    rooms: Vec<(u32, u32)>,
}

impl MeshLibrary {
    /// The meshes `scene` needs.
    pub fn new(scene: &Scene) -> MeshLibrary {
        let mut meshes = Vec::new();
        let mut shapes = HashMap::new();
        for s in Shape::ALL {
            shapes.insert(s, meshes.len() as u32);
            meshes.push(Mesh::for_shape(s));
        }
        let mut rooms = Vec::new();
        for r in &scene.rooms {
            let floor = meshes.len() as u32;
            meshes.push(Mesh::polygon(&r.outline, 0.0, true));
            meshes.push(Mesh::polygon(&r.outline, r.wall_height_m, false));
            rooms.push((floor, floor + 1));
        }
        let spheres = meshes
            .iter()
            .map(|m: &Mesh| {
                let (lo, hi) = m.vertices.iter().fold(
                    (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
                    |(lo, hi), v| {
                        let p = Vec3::from(v.position);
                        (lo.min(p), hi.max(p))
                    },
                );
                let centre = (lo + hi) * 0.5;
                let radius = m
                    .vertices
                    .iter()
                    .map(|v| Vec3::from(v.position).distance(centre))
                    .fold(0.0, f32::max);
                (centre, radius)
            })
            .collect();
        static NEXT_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
        let id = NEXT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        MeshLibrary {
            id,
            meshes,
            spheres,
            shapes,
            rooms,
        }
    }

    /// This library's identity: distinct for every library made in the process.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// Bounding sphere (centre, radius) of mesh `i` in mesh space.
    pub fn bounding_sphere(&self, i: u32) -> (Vec3, f32) {
        self.spheres[i as usize]
    }

    fn shape(&self, s: Shape) -> u32 {
        self.shapes[&s]
    }
}

/// sRGB byte colour → linear.
pub fn linear(c: (u8, u8, u8)) -> Vec3 {
    let f = |v: u8| (v as f32 / 255.0).powf(2.2);
    Vec3::new(f(c.0), f(c.1), f(c.2))
}

fn item(mesh: u32, model: Mat4, albedo: Vec3, instance: InstanceId, glow: f32) -> DrawItem {
    let normal = Mat3::from_mat4(model).inverse().transpose();
    DrawItem {
        mesh,
        model,
        normal,
        albedo,
        instance,
        glow,
    }
}

/// Colour of a dirty object: darkened and browned.
fn dirtied(c: Vec3) -> Vec3 {
    c * Vec3::new(0.45, 0.36, 0.25) + Vec3::new(0.03, 0.02, 0.0)
}

/// Builds the draw list for the world as `metadata` describes it.
pub fn extract(
    scene: &Scene,
    entities: &[crate::scene::Entity],
    meshes: &MeshLibrary,
    metadata: &Metadata,
) -> FrameScene {
    let mut out = FrameScene::default();
    let unit_box = meshes.shape(Shape::Box);
    for (r, room) in scene.rooms.iter().enumerate() {
        let (floor, ceiling) = meshes.rooms[r];
        out.items.push(item(
            floor,
            Mat4::IDENTITY,
            linear(room.floor_colour),
            InstanceId::STRUCTURE,
            0.0,
        ));
        out.items.push(item(
            ceiling,
            Mat4::IDENTITY,
            linear(room.wall_colour) * 0.9,
            InstanceId::STRUCTURE,
            0.0,
        ));
    }
    for (w, wall) in scene.walls.iter().enumerate() {
        let b = &wall.bounds;
        let model = Mat4::from_scale_rotation_translation(
            b.half_extents * 2.0,
            Quat::from_rotation_y(b.yaw_deg.to_radians()),
            b.center - Vec3::new(0.0, b.half_extents.y, 0.0),
        );
        out.items.push(item(
            unit_box,
            model,
            linear(wall.colour),
            InstanceId::structure(1 + w as u32),
            0.0,
        ));
    }
    for l in &scene.lights {
        out.lights.push(PointLight {
            position: l.position,
            colour: linear(l.colour) * l.intensity,
        });
    }
    for (i, (e, o)) in entities.iter().zip(&metadata.objects).enumerate() {
        if o.state.is_sliced {
            // Cut into pieces: the pieces are drawn instead.
            continue;
        }
        let t = scene.catalogue.get(e.type_index);
        let rot = Quat::from_rotation_y(o.rotation_deg.to_radians());
        let base = Mat4::from_rotation_translation(rot, o.position);
        let size = e.size_m;
        let mut albedo = linear(e.colour);
        if o.state.is_dirty {
            albedo = dirtied(albedo);
        }
        let glow = if o.state.is_on { 1.0 } else { 0.0 };
        let id = InstanceId::entity(i);
        if e.model.is_some() {
            // Articulated furniture is drawn as its boxes, doors and drawers where the joints put them.
            let pose = crate::types::Pose {
                position: o.position,
                yaw_deg: o.rotation_deg,
            };
            let openness = if o.state.is_open { 1.0 } else { 0.0 };
            for (link, b, rotation) in e.parts_at(&pose, openness) {
                // The unit box's origin is its bottom centre: offset it down from the box centre.
                let model = Mat4::from_translation(b.center)
                    * Mat4::from_quat(rotation)
                    * Mat4::from_translation(Vec3::new(0.0, -b.half_extents.y, 0.0))
                    * Mat4::from_scale(b.half_extents * 2.0);
                let shade = if link == 0 { 1.0 } else { 0.88 };
                out.items
                    .push(item(unit_box, model, albedo * shade, id, 0.0));
            }
        } else {
            out.items.push(item(
                meshes.shape(t.shape),
                base * Mat4::from_scale(size),
                albedo,
                id,
                glow,
            ));
        }
        if o.state.is_on && matches!(t.shape, Shape::Lamp) {
            let top = o.position + Vec3::new(0.0, size.y * 0.85, 0.0);
            out.lights.push(PointLight {
                position: top,
                colour: Vec3::new(1.0, 0.85, 0.6) * 1.6,
            });
        }
    }
    out
}
