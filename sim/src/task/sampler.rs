//! Which tasks a scene allows, and drawing one.
//!
//! A candidate is a set of parameters whose objects and receptacles all exist in the scene and
//! fit each other (the receptacle accepts the object, the object can be heated, ...). Whether
//! the expert can actually carry it out is decided by running it: the dataset generator emits
//! a task only when the expert solves it.

use std::collections::BTreeSet;

use super::{TaskParams, TaskType, evaluate};
use crate::catalogue::ObjectType;
use crate::rng::Rng;
use crate::scene::Scene;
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

/// Draws a task of `task_type` from `scene`'s candidates with `rng`: first an object type, then
/// the rest, so that scenes with many receptacles do not favour their objects. Tasks whose goal
/// the world `start` describes already meets are left out.
pub fn sample_task(
    scene: &Scene,
    start: &Metadata,
    task_type: TaskType,
    rng: &mut Rng,
) -> Option<TaskParams> {
    let all: Vec<TaskCandidate> = candidates(scene, task_type)
        .into_iter()
        .filter(|c| !evaluate(&c.params, start).success)
        .collect();
    let objects: BTreeSet<(&str, bool)> = all
        .iter()
        .map(|c| (c.params.object_target.as_str(), c.params.object_sliced))
        .collect();
    let objects: Vec<_> = objects.into_iter().collect();
    if objects.is_empty() {
        return None;
    }
    let pick = objects[rng.below(objects.len())];
    let with: Vec<&TaskCandidate> = all
        .iter()
        .filter(|c| (c.params.object_target.as_str(), c.params.object_sliced) == pick)
        .collect();
    Some(with[rng.below(with.len())].params.clone())
}
