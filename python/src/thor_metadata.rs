//! AI2-THOR's metadata, written here as JSON so that Python only parses it: the same keys and
//! shapes as ai2thor 2.1's `event.metadata`, with AI2-THOR-form object ids (`Type|+x|+y|+z`,
//! from where each object was when the episode began; a piece that appears later, such as a
//! slice, takes where it first appeared).

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use glam::Vec3;
use hearth_api::{Metadata, ObjectMetadata, Temperature};
use serde::Serialize;

/// The AI2-THOR ids of one episode's entities (index = entity index), fixed once given.
#[derive(Default)]
pub struct ThorIds {
    ids: Arc<Vec<String>>,
    taken: HashSet<String>,
}

impl ThorIds {
    /// Gives ids to the entities `m` lists beyond those already named.
    pub fn update(&mut self, m: &Metadata) {
        let start = self.ids.len().min(m.objects.len());
        if start == m.objects.len() {
            return;
        }
        let ids = Arc::make_mut(&mut self.ids);
        for o in &m.objects[start..] {
            let p = o.position;
            let mut id = format!(
                "{}|{:+06.2}|{:+06.2}|{:+06.2}",
                o.object_type, p.x, p.y, p.z
            );
            while self.taken.contains(&id) {
                id.push('\'');
            }
            self.taken.insert(id.clone());
            ids.push(id);
        }
    }

    /// The ids, entity by entity.
    pub fn ids(&self) -> &[String] {
        &self.ids
    }

    /// The ids as they are now, shared (they only grow).
    pub fn snapshot(&self) -> Arc<Vec<String>> {
        self.ids.clone()
    }
}

#[derive(Serialize)]
struct Xyz {
    x: f32,
    y: f32,
    z: f32,
}

impl From<Vec3> for Xyz {
    fn from(v: Vec3) -> Xyz {
        Xyz {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

fn yaw(deg: f32) -> Xyz {
    Xyz {
        x: 0.0,
        y: deg,
        z: 0.0,
    }
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Aabb {
    corner_points: Vec<[f32; 3]>,
    center: Xyz,
    size: Xyz,
}

/// The world-axis box around Hearth's box (bottom-face centre, size in the object's frame,
/// turned by its yaw about the vertical).
fn aabb(o: &ObjectMetadata) -> Aabb {
    let (s, c) = o.rotation_deg.to_radians().sin_cos();
    let (s, c) = (s.abs(), c.abs());
    let half = Vec3::new(
        (o.size_m.x * c + o.size_m.z * s) / 2.0,
        o.size_m.y / 2.0,
        (o.size_m.x * s + o.size_m.z * c) / 2.0,
    );
    let center = o.position + Vec3::new(0.0, half.y, 0.0);
    let (lo, hi) = (center - half, center + half);
    let mut corner_points = Vec::with_capacity(8);
    for x in [hi.x, lo.x] {
        for y in [hi.y, lo.y] {
            for z in [hi.z, lo.z] {
                corner_points.push([x, y, z]);
            }
        }
    }
    Aabb {
        corner_points,
        center: center.into(),
        size: (hi - lo).into(),
    }
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct ThorObject<'a> {
    object_id: &'a str,
    object_type: &'a str,
    name: &'a str,
    position: Xyz,
    rotation: Xyz,
    visible: bool,
    distance: f32,
    pickupable: bool,
    receptacle: bool,
    openable: bool,
    toggleable: bool,
    sliceable: bool,
    moveable: bool,
    is_open: bool,
    is_toggled: bool,
    is_sliced: bool,
    is_dirty: bool,
    is_cooked: bool,
    is_picked_up: bool,
    temperature: Temperature,
    is_filled_with_liquid: bool,
    is_broken: bool,
    parent_receptacles: Option<Vec<String>>,
    receptacle_object_ids: Option<Vec<String>>,
    axis_aligned_bounding_box: Aabb,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct ThorAgent {
    name: &'static str,
    position: Xyz,
    rotation: Xyz,
    camera_horizon: f32,
    is_standing: bool,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct InventoryObject {
    object_id: String,
    object_type: String,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct ThorMetadata<'a> {
    scene_name: &'a str,
    last_action: &'a str,
    last_action_success: bool,
    error_message: &'a str,
    action_return: Option<()>,
    agent: ThorAgent,
    camera_position: Xyz,
    objects: Vec<ThorObject<'a>>,
    inventory_objects: Vec<InventoryObject>,
    screen_width: u32,
    screen_height: u32,
    fov: f32,
    hearth_step: u64,
}

/// How one step ended, for the metadata's first keys.
pub struct LastAction {
    pub name: String,
    pub success: bool,
    pub error: String,
}

/// The frame's size and field of view, for the metadata's screen keys.
#[derive(Clone, Copy)]
pub struct Screen {
    pub width: u32,
    pub height: u32,
    pub fov_deg: f32,
}

/// `m` as AI2-THOR's metadata JSON (`actionReturn` null). Entities that have left the world
/// (`removed[i]`: a sliced whole) stay listed, as AI2-THOR keeps them, never visible and in no
/// receptacle, so that `isSliced` can be read off them.
pub fn to_json(
    m: &Metadata,
    ids: &[String],
    removed: &[bool],
    last: &LastAction,
    screen: &Screen,
) -> String {
    let by_hearth: HashMap<&str, &str> = m
        .objects
        .iter()
        .zip(ids)
        .map(|(o, t)| (o.id.as_str(), t.as_str()))
        .collect();
    let thor = |h: &hearth_api::ObjectId| {
        by_hearth
            .get(h.as_str())
            .map_or_else(|| h.as_str().to_string(), |t| t.to_string())
    };
    let objects = m
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let s = &o.state;
            let gone = removed.get(i).copied().unwrap_or(false);
            let parents: Vec<String> = if gone {
                Vec::new()
            } else {
                o.parent_receptacles.iter().map(thor).collect()
            };
            ThorObject {
                object_id: ids.get(i).map(String::as_str).unwrap_or(o.id.as_str()),
                object_type: &o.object_type,
                name: o.id.as_str(),
                position: o.position.into(),
                rotation: yaw(o.rotation_deg),
                visible: !gone && o.visible.unwrap_or(false),
                distance: o.distance_m,
                pickupable: o.pickupable,
                receptacle: o.receptacle,
                openable: o.openable,
                toggleable: o.toggleable,
                sliceable: o.sliceable,
                moveable: o.pickupable,
                is_open: s.is_open,
                is_toggled: s.is_on,
                is_sliced: s.is_sliced,
                is_dirty: s.is_dirty,
                is_cooked: s.was_heated,
                is_picked_up: s.is_picked_up,
                temperature: s.temperature,
                is_filled_with_liquid: false,
                is_broken: false,
                parent_receptacles: (!parents.is_empty()).then_some(parents),
                receptacle_object_ids: o
                    .receptacle
                    .then(|| o.receptacle_object_ids.iter().map(thor).collect()),
                axis_aligned_bounding_box: aabb(o),
            }
        })
        .collect();
    let inventory_objects = m
        .held_object
        .iter()
        .map(|h| InventoryObject {
            object_id: thor(h),
            object_type: m
                .objects
                .iter()
                .find(|o| &o.id == h)
                .map(|o| o.object_type.clone())
                .unwrap_or_default(),
        })
        .collect();
    let a = &m.agent;
    let out = ThorMetadata {
        scene_name: &m.scene,
        last_action: &last.name,
        last_action_success: last.success,
        error_message: &last.error,
        action_return: None,
        agent: ThorAgent {
            name: "agent",
            position: a.position.into(),
            rotation: yaw(a.rotation_deg),
            camera_horizon: a.horizon_deg,
            is_standing: true,
        },
        camera_position: a.camera_position.into(),
        objects,
        inventory_objects,
        screen_width: screen.width,
        screen_height: screen.height,
        fov: screen.fov_deg,
        hearth_step: m.step,
    };
    serde_json::to_string(&out).unwrap_or_default()
}

/// One step's metadata, kept as the simulator made it and written as AI2-THOR's JSON only when
/// Python reads it (most loops read a flag or the frame, not every object).
#[pyo3::pyclass(module = "hearth._hearth", frozen)]
pub struct ThorSnapshot {
    pub metadata: Metadata,
    pub ids: Arc<Vec<String>>,
    pub removed: Vec<bool>,
    pub last: LastAction,
    pub screen: Screen,
}

#[pyo3::pymethods]
impl ThorSnapshot {
    /// AI2-THOR's metadata as JSON text (`actionReturn` null).
    fn json(&self) -> String {
        to_json(
            &self.metadata,
            &self.ids,
            &self.removed,
            &self.last,
            &self.screen,
        )
    }
}
