//! A loaded, validated scene: rooms, walls and entities with ids, sizes and states resolved.

use std::sync::Arc;

use glam::{Vec2, Vec3};
use serde::Serialize;

use super::scene_file::RoomType;
use crate::articulation::ArticulatedModel;
use crate::catalogue::{Catalogue, ObjectType, TypeIndex};
use crate::geometry::{OrientedBox, point_in_polygon};
use crate::state::ObjectState;
use crate::types::{AgentPose, ObjectId, Pose};

/// Wall thickness in metres; exterior walls stand outside the room outline.
pub const WALL_THICKNESS_M: f32 = 0.1;

/// One floor polygon with its walls' height and colours.
#[derive(Clone, Debug, PartialEq)]
pub struct Room {
    pub name: String,
    /// Corners (x, z) in metres, counter-clockwise.
    pub outline: Vec<Vec2>,
    pub wall_height_m: f32,
    pub floor_colour: (u8, u8, u8),
    pub wall_colour: (u8, u8, u8),
}

/// One straight piece of wall, already split around doorways.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    /// Index of the room whose outline it bounds.
    pub room: usize,
    /// Index of the outline edge it lies on.
    pub edge: usize,
    /// Its solid box.
    pub bounds: OrientedBox,
    pub colour: (u8, u8, u8),
}

/// Whether an entity is fixed furniture or a small dynamic object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum EntityKind {
    /// Fixed in place (a static body).
    Furniture,
    /// Pickupable and simulated (a dynamic body).
    Object,
}

/// A piece of furniture or an object, resolved against the catalogue.
#[derive(Clone, Debug, PartialEq)]
pub struct Entity {
    pub id: ObjectId,
    pub type_index: TypeIndex,
    pub kind: EntityKind,
    /// How diagnostics name it, e.g. `objects[3] "Mug_2"`.
    pub label: String,
    /// Initial pose; for objects, the pose after settling at load.
    pub pose: Pose,
    /// Bounding-box size before rotation, metres.
    pub size_m: Vec3,
    pub colour: (u8, u8, u8),
    /// URDF model path relative to the assets folder, for articulated furniture.
    pub asset: Option<String>,
    /// The articulated model that path names, loaded and checked.
    pub model: Option<Arc<ArticulatedModel>>,
    pub initial_state: ObjectState,
}

impl Entity {
    /// The entity's box at pose `pose`.
    pub fn bounds_at(&self, pose: &Pose) -> OrientedBox {
        let half = self.size_m * 0.5;
        OrientedBox {
            center: pose.position + Vec3::new(0.0, half.y, 0.0),
            half_extents: half,
            yaw_deg: pose.yaw_deg,
        }
    }

    /// The entity's box at its initial pose.
    pub fn bounds(&self) -> OrientedBox {
        self.bounds_at(&self.pose)
    }

    /// The boxes an articulated entity is made of at `pose` with its joints at `openness`
    /// (0 closed, 1 open): each box's link, its box (turned only about +y) and its full rotation
    /// in the world (lids turn about a horizontal axis). A plain entity is its one box.
    pub fn parts_at(&self, pose: &Pose, openness: f32) -> Vec<(usize, OrientedBox, glam::Quat)> {
        let turn = glam::Quat::from_rotation_y(pose.yaw_deg.to_radians());
        let Some(model) = &self.model else {
            return vec![(0, self.bounds_at(pose), turn)];
        };
        model
            .place(model.scale_for(self.size_m), openness)
            .into_iter()
            .map(|p| {
                let b = OrientedBox {
                    center: pose.transform_point(p.centre),
                    half_extents: p.half_extents,
                    yaw_deg: pose.yaw_deg + p.yaw_deg(),
                };
                (p.link, b, turn * p.rotation)
            })
            .collect()
    }

    /// The surfaces objects can rest on in or on this entity at `pose` with its joints at
    /// `openness`: for articulated furniture its inner floors and shelves, those of the fixed
    /// body and those that slide out with a drawer's tray; for others its top.
    pub fn surfaces_at(&self, pose: &Pose, openness: f32) -> Vec<OrientedBox> {
        // Pickupable articulated objects are one solid box to physics: things rest on top.
        let Some(model) = self
            .model
            .as_ref()
            .filter(|_| self.kind == EntityKind::Furniture)
        else {
            return vec![self.bounds_at(pose)];
        };
        let top = pose.position.y + self.size_m.y - 0.01;
        let holds = |link: usize| link == 0 || model.slides(link);
        self.parts_at(pose, openness)
            .into_iter()
            // Thin, wide panels below the lid: floors and shelves, not the tops of side walls.
            .filter(|(link, b, _)| {
                holds(*link)
                    && b.top() < top
                    && b.half_extents.y < 0.05
                    && b.half_extents.x.min(b.half_extents.z) > 0.05
            })
            .map(|(_, b, _)| b)
            .collect()
    }

    /// How far each link's floor moves between `from` and `to` openness, metres, for the
    /// links that slide (a drawer's tray): what its contents move by.
    pub fn slide_between(&self, pose: &Pose, from: f32, to: f32) -> Vec<(usize, Vec3)> {
        let Some(model) = self
            .model
            .as_ref()
            .filter(|_| self.kind == EntityKind::Furniture)
        else {
            return Vec::new();
        };
        let scale = model.scale_for(self.size_m);
        model
            .joints
            .iter()
            .filter(|j| j.kind == crate::articulation::JointKind::Prismatic)
            .map(|j| {
                let (a, _) = j.frame(scale, from);
                let (b, _) = j.frame(scale, to);
                (j.child, pose.transform_point(b) - pose.transform_point(a))
            })
            .collect()
    }
}

/// A point light.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    pub position: Vec3,
    pub intensity: f32,
    pub colour: (u8, u8, u8),
}

/// A scene ready to simulate: everything resolved, validated and settled.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    /// The file it was loaded from, as the user named it.
    pub file: String,
    pub room_type: RoomType,
    pub description: String,
    pub rooms: Vec<Room>,
    pub walls: Vec<Wall>,
    pub entities: Vec<Entity>,
    pub agent_start: AgentPose,
    pub lights: Vec<Light>,
    pub catalogue: Arc<Catalogue>,
    /// The pickupable objects no reachable camera position comes within reach of (less a 5 cm
    /// margin), each with the nearest one's distance in metres: found by the load's checks.
    pub out_of_reach: Vec<(usize, f32)>,
}

impl Scene {
    /// The catalogue entry of entity `i`.
    pub fn object_type(&self, i: usize) -> &ObjectType {
        self.catalogue.get(self.entities[i].type_index)
    }

    /// Whether (x, z) lies on the floor of some room.
    pub fn on_floor(&self, p: Vec2) -> bool {
        self.rooms.iter().any(|r| point_in_polygon(p, &r.outline))
    }

    /// The entity with id `id`.
    pub fn entity_index(&self, id: &str) -> Option<usize> {
        self.entities.iter().position(|e| e.id.as_str() == id)
    }

    /// The rectangle (min, max) on the floor plane enclosing every room.
    pub fn floor_bounds(&self) -> (Vec2, Vec2) {
        let mut lo = Vec2::splat(f32::INFINITY);
        let mut hi = Vec2::splat(f32::NEG_INFINITY);
        for p in self.rooms.iter().flat_map(|r| r.outline.iter()) {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        (lo, hi)
    }
}
