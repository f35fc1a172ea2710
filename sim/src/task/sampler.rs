//! Which tasks a scene allows, and drawing one.
//!
//! A candidate is a set of parameters whose objects and receptacles all exist in the scene and
//! fit each other (the receptacle accepts the object, the object can be heated, ...). Whether
//! the expert can actually carry it out is decided by running it: the dataset generator emits
//! a task only when the expert solves it.

use std::collections::{BTreeSet, HashMap};

use super::{AlfredTasks, TaskParams, TaskType, evaluate};
use crate::catalogue::ObjectType;
use crate::rng::Rng;
use crate::scene::{RoomType, Scene};
use hearth_api::Metadata;

/// A task the scene's contents allow.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TaskCandidate {
    pub params: TaskParams,
}

/// Types the look-at task's lamp can be.
const LAMPS: [&str; 2] = ["DeskLamp", "FloorLamp"];

/// Every candidate of `task_type` in `scene`, in a fixed order. Empty when the room type does
/// not have the task (ALFRED's `task_types_by_room`) or the scene lacks what it needs.
pub fn candidates(scene: &Scene, task_type: TaskType) -> Vec<TaskCandidate> {
    if !task_type.rooms().contains(&scene.room_type) {
        return Vec::new();
    }
    let cat = &scene.catalogue;
    let types: Vec<&ObjectType> = (0..scene.entities.len())
        .map(|i| scene.object_type(i))
        .collect();
    let count = |name: &str| types.iter().filter(|t| t.name == name).count();
    let present: BTreeSet<&str> = types.iter().map(|t| t.name.as_str()).collect();
    let pickupables: Vec<&str> = present
        .iter()
        .copied()
        .filter(|n| cat.by_name(n).is_some_and(|t| t.pickupable))
        .collect();
    // Fixed receptacles: movable ones (bowls, pans) are only ever the movable receptacle.
    let parents: Vec<&str> = present
        .iter()
        .copied()
        .filter(|n| {
            cat.by_name(n)
                .is_some_and(|t| t.is_receptacle() && !t.movable_receptacle && !t.pickupable)
        })
        .collect();
    let has_knife = present
        .iter()
        .any(|n| cat.by_name(n).is_some_and(|t| t.cuts));
    let accepts = |r: &str, o: &str| cat.by_name(r).is_some_and(|t| t.accepts(o));
    let ty = |n: &str| cat.by_name(n);
    let mut out = Vec::new();
    let mut push = |object: &str, parent: &str, mrecep: &str, toggle: &str, sliced: bool| {
        out.push(TaskCandidate {
            params: TaskParams {
                task_type,
                object_target: object.into(),
                parent_target: parent.into(),
                mrecep_target: mrecep.into(),
                toggle_target: toggle.into(),
                object_sliced: sliced,
            },
        })
    };
    for &o in &pickupables {
        let t = ty(o).expect("present types are in the catalogue");
        // The unsliced variant, and the sliced one when there is a knife to cut with.
        let sliced_type = format!("{o}Sliced");
        let variants: Vec<(bool, &str)> = std::iter::once((false, o))
            .chain(
                (t.sliceable && has_knife && ty(&sliced_type).is_some())
                    .then_some((true, sliced_type.as_str())),
            )
            .collect();
        for (sliced, goal) in variants {
            let g = ty(goal).expect("checked above");
            match task_type {
                TaskType::PickAndPlaceSimple => {
                    for &r in parents.iter().filter(|r| accepts(r, goal)) {
                        push(o, r, "", "", sliced);
                    }
                }
                // Two of the object, or one to slice into many.
                TaskType::PickTwoObjAndPlace if sliced || count(o) >= 2 => {
                    for &r in parents.iter().filter(|r| accepts(r, goal)) {
                        push(o, r, "", "", sliced);
                    }
                }
                TaskType::LookAtObjInLight => {
                    // As in ALFRED, the lamp must be switched on: one of its type starts off.
                    let off = |l: &str| {
                        (0..scene.entities.len())
                            .any(|i| types[i].name == l && !scene.entities[i].initial_state.is_on)
                    };
                    for lamp in LAMPS.iter().filter(|l| off(l)) {
                        push(o, "", "", lamp, sliced);
                    }
                }
                TaskType::PickCleanThenPlaceInRecep
                    if g.cleanable
                        && present.contains("SinkBasin")
                        && present.contains("Faucet") =>
                {
                    for &r in parents
                        .iter()
                        .filter(|r| accepts(r, goal) && **r != "SinkBasin")
                    {
                        push(o, r, "", "", sliced);
                    }
                }
                TaskType::PickHeatThenPlaceInRecep
                    if g.heatable && present.contains("Microwave") =>
                {
                    for &r in parents
                        .iter()
                        .filter(|r| accepts(r, goal) && **r != "Microwave")
                    {
                        push(o, r, "", "", sliced);
                    }
                }
                TaskType::PickCoolThenPlaceInRecep if g.coolable && present.contains("Fridge") => {
                    for &r in parents
                        .iter()
                        .filter(|r| accepts(r, goal) && **r != "Fridge")
                    {
                        push(o, r, "", "", sliced);
                    }
                }
                TaskType::PickAndPlaceWithMovableRecep => {
                    let movables = present.iter().copied().filter(|m| {
                        ty(m).is_some_and(|t| t.movable_receptacle && t.pickupable)
                            && accepts(m, goal)
                            && *m != o
                    });
                    for m in movables {
                        for &r in parents.iter().filter(|r| accepts(r, m)) {
                            push(o, r, m, "", sliced);
                        }
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// Which types the scenes of a split have, per room type: how a draw in one scene makes up for
/// what the split's other scenes lack.
#[derive(Clone, Debug, Default)]
pub struct Inventory {
    /// Per room type: how many scenes, and in how many of them each type is.
    rooms: HashMap<RoomType, (usize, HashMap<String, usize>)>,
}

impl Inventory {
    /// The inventory of `scenes`.
    pub fn of<'a>(scenes: impl IntoIterator<Item = &'a Scene>) -> Inventory {
        let mut inv = Inventory::default();
        for scene in scenes {
            let (n, types) = inv.rooms.entry(scene.room_type).or_default();
            *n += 1;
            let present: BTreeSet<&str> = (0..scene.entities.len())
                .map(|i| scene.object_type(i).name.as_str())
                .collect();
            for t in present {
                *types.entry(t.to_string()).or_insert(0) += 1;
            }
        }
        inv
    }

    /// The share of the room type's scenes that have type `name` (1 where it is not known).
    pub fn share(&self, room: RoomType, name: &str) -> f64 {
        match self.rooms.get(&room) {
            Some((n, types)) if *n > 0 => {
                (types.get(name).copied().unwrap_or(0).max(1) as f64 / *n as f64).min(1.0)
            }
            _ => 1.0,
        }
    }
}

/// Weight of a candidate ALFRED's training tasks never have (each that they have weighs its
/// number of tasks): such tasks stay possible, in scenes that allow nothing else, but rare.
pub const UNSEEN_WEIGHT: f64 = 0.5;

/// Draws a task of `task_type` from `scene`'s candidates with `rng`, towards ALFRED's training
/// distribution: first an object (sliced or not) weighted by how many of ALFRED's tasks of the
/// type in the scene's room type are about it, then the rest weighted by how many have exactly
/// those parameters (each plus [`UNSEEN_WEIGHT`]). Each weight is divided by the share of the split's scenes of this
/// room type that have the object (the receptacle): what only a few scenes have is drawn more
/// often where it is, so that the split as a whole comes near ALFRED's shares. Drawing the
/// object first keeps scenes with many receptacles from favouring their objects. Tasks whose
/// goal the world `start` describes already meets are left out.
pub fn sample_task(
    scene: &Scene,
    inventory: &Inventory,
    start: &Metadata,
    task_type: TaskType,
    rng: &mut Rng,
) -> Option<TaskParams> {
    let all = drawable(scene, start, task_type);
    let objects: BTreeSet<(&str, bool)> = all.iter().map(object_of).collect();
    let objects: Vec<_> = objects.into_iter().collect();
    if objects.is_empty() {
        return None;
    }
    let alfred = AlfredTasks::bundled();
    let room = scene.room_type;
    let weights: Vec<f64> = objects
        .iter()
        .map(|&(o, sliced)| {
            (alfred.object_count(room, task_type, o, sliced) as f64 + UNSEEN_WEIGHT)
                / inventory.share(room, o)
        })
        .collect();
    let pick = objects[rng.weighted(&weights)];
    Some(draw_rest(scene, inventory, &all, pick, rng))
}

/// Draws again what the expert could not do elsewhere: `failed` itself when `scene` allows it,
/// else a task about the same object (the rest drawn as [`sample_task`] does), else `None`.
/// Retrying a failed draw this way keeps the tasks the expert fails on more often from being
/// drawn less often than ALFRED has them.
pub fn sample_like(
    scene: &Scene,
    inventory: &Inventory,
    start: &Metadata,
    failed: &TaskParams,
    rng: &mut Rng,
) -> Option<TaskParams> {
    let all = drawable(scene, start, failed.task_type);
    if all.iter().any(|c| &c.params == failed) {
        return Some(failed.clone());
    }
    let object = (failed.object_target.as_str(), failed.object_sliced);
    all.iter()
        .any(|c| object_of(c) == object)
        .then(|| draw_rest(scene, inventory, &all, object, rng))
}

/// The candidates of `task_type` in `scene` whose goal the world `start` describes does not
/// already meet.
fn drawable(scene: &Scene, start: &Metadata, task_type: TaskType) -> Vec<TaskCandidate> {
    candidates(scene, task_type)
        .into_iter()
        .filter(|c| !evaluate(&c.params, start).success)
        .collect()
}

/// A candidate's object: its type and whether the task is about its slices.
fn object_of(c: &TaskCandidate) -> (&str, bool) {
    (c.params.object_target.as_str(), c.params.object_sliced)
}

/// Among `all`'s candidates about `object`, one drawn by how many of ALFRED's tasks have
/// exactly its parameters, divided by the share of the split's scenes with its receptacle.
fn draw_rest(
    scene: &Scene,
    inventory: &Inventory,
    all: &[TaskCandidate],
    object: (&str, bool),
    rng: &mut Rng,
) -> TaskParams {
    let alfred = AlfredTasks::bundled();
    let with: Vec<&TaskCandidate> = all.iter().filter(|c| object_of(c) == object).collect();
    let weights: Vec<f64> = with
        .iter()
        .map(|c| {
            (alfred.count(scene.room_type, &c.params) as f64 + UNSEEN_WEIGHT)
                / inventory.share(scene.room_type, &c.params.parent_target)
        })
        .collect();
    with[rng.weighted(&weights)].params.clone()
}
