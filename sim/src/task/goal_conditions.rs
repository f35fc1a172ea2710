//! Goal conditions, counted as ALFRED counts them but with exact type matches.
//!
//! ALFRED matches objects by substring of their id, so a `Pot` goal is met by a `Potato`;
//! Hearth compares type names exactly. ALFRED's PDDL also asks that every receptacle be closed
//! at the end but never checks it; Hearth reports it as a separate rule, outside GC and SR.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use super::{TaskParams, TaskType};
use crate::state::ObjectState;
use hearth_api::{Metadata, ObjectMetadata};

/// How far an episode's final state is from its goal.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct GoalReport {
    /// Conditions met.
    pub met: u32,
    /// Conditions counted.
    pub total: u32,
    /// Every condition met.
    pub success: bool,
    /// Every openable receptacle is closed (the rule ALFRED states but does not check).
    pub all_closed: bool,
}

/// Counts the goal conditions of `task` in the world `m` describes. Visibility (for the lamp of
/// the look-at task) is read from the metadata; unknown visibility counts as not visible.
pub fn evaluate(task: &TaskParams, m: &Metadata) -> GoalReport {
    let by_id: HashMap<&str, &ObjectMetadata> =
        m.objects.iter().map(|o| (o.id.as_str(), o)).collect();
    let of_type = |t: &str| -> Vec<&ObjectMetadata> {
        m.objects.iter().filter(|o| o.object_type == t).collect()
    };
    // Whether `o` rests, directly or through others, in a receptacle of type `t`.
    let inside = |o: &ObjectMetadata, t: &str| {
        o.parent_receptacles
            .iter()
            .any(|p| by_id.get(p.as_str()).is_some_and(|r| r.object_type == t))
    };
    let target_type = task.goal_object();
    let targets = of_type(&target_type);
    let parent = task.parent_target.as_str();
    let at_least = |n: usize, k: usize| n.min(k) as u32;
    let (mut met, total) = (0u32, task.conditions());
    match task.task_type {
        TaskType::PickAndPlaceSimple => {
            met += at_least(targets.iter().filter(|o| inside(o, parent)).count(), 1)
        }
        TaskType::PickTwoObjAndPlace => {
            // The most targets inside any one receptacle of the parent type.
            let best = of_type(parent)
                .iter()
                .map(|r| {
                    targets
                        .iter()
                        .filter(|o| o.parent_receptacles.contains(&r.id))
                        .count()
                })
                .max()
                .unwrap_or(0);
            met += at_least(best, 2);
        }
        TaskType::LookAtObjInLight => {
            met += at_least(targets.iter().filter(|o| o.state.is_picked_up).count(), 1);
            let lamps = of_type(&task.toggle_target)
                .into_iter()
                .filter(|l| l.state.is_on && l.visible == Some(true))
                .count();
            met += at_least(lamps, 1);
        }
        TaskType::PickCleanThenPlaceInRecep
        | TaskType::PickHeatThenPlaceInRecep
        | TaskType::PickCoolThenPlaceInRecep => {
            let done = |s: &ObjectState| match task.task_type {
                TaskType::PickCleanThenPlaceInRecep => s.was_cleaned,
                TaskType::PickHeatThenPlaceInRecep => s.was_heated,
                _ => s.was_cooled,
            };
            met += at_least(targets.iter().filter(|o| inside(o, parent)).count(), 1);
            met += at_least(targets.iter().filter(|o| done(&o.state)).count(), 1);
            met += at_least(
                targets
                    .iter()
                    .filter(|o| inside(o, parent) && done(&o.state))
                    .count(),
                1,
            );
        }
        TaskType::PickAndPlaceWithMovableRecep => {
            let mrecep = task.mrecep_target.as_str();
            let movables = of_type(mrecep);
            met += at_least(targets.iter().filter(|o| inside(o, mrecep)).count(), 1);
            met += at_least(movables.iter().filter(|r| inside(r, parent)).count(), 1);
            let pair = movables
                .iter()
                .filter(|r| inside(r, parent))
                .any(|r| targets.iter().any(|o| o.parent_receptacles.contains(&r.id)));
            met += u32::from(pair);
        }
    }
    if task.object_sliced {
        let k = if task.task_type == TaskType::PickTwoObjAndPlace {
            2
        } else {
            1
        };
        met += at_least(targets.len(), k);
    }
    let all_closed = m
        .objects
        .iter()
        .all(|o| !(o.openable && o.receptacle && o.state.is_open));
    GoalReport {
        met,
        total,
        success: met == total,
        all_closed,
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::types::ObjectId;
    use hearth_api::AgentMetadata;

    fn obj(id: &str, ty: &str, parents: &[&str]) -> ObjectMetadata {
        ObjectMetadata {
            id: ObjectId(id.into()),
            object_type: ty.into(),
            position: Vec3::ZERO,
            rotation_deg: 0.0,
            size_m: Vec3::ONE,
            distance_m: 1.0,
            visible: Some(true),
            pickupable: true,
            receptacle: false,
            openable: false,
            toggleable: false,
            sliceable: false,
            state: ObjectState::default(),
            parent_receptacles: parents.iter().map(|p| ObjectId(p.to_string())).collect(),
            receptacle_object_ids: Vec::new(),
        }
    }

    fn world(objects: Vec<ObjectMetadata>) -> Metadata {
        let agent = AgentMetadata {
            position: Vec3::ZERO,
            rotation_deg: 0.0,
            horizon_deg: 30.0,
            camera_position: Vec3::ZERO,
        };
        Metadata {
            scene: "t".into(),
            step: 0,
            agent,
            held_object: None,
            objects,
        }
    }

    fn task(t: TaskType, object: &str, parent: &str) -> TaskParams {
        TaskParams {
            task_type: t,
            object_target: object.into(),
            parent_target: parent.into(),
            mrecep_target: String::new(),
            toggle_target: String::new(),
            object_sliced: false,
        }
    }

    fn score(t: &TaskParams, objects: Vec<ObjectMetadata>) -> (u32, u32) {
        let r = evaluate(t, &world(objects));
        assert_eq!(r.success, r.met == r.total);
        (r.met, r.total)
    }

    #[test]
    fn pick_and_place_counts_an_object_in_the_parent_through_its_chain() {
        let t = task(TaskType::PickAndPlaceSimple, "Apple", "CounterTop");
        assert_eq!(
            score(
                &t,
                vec![obj("C", "CounterTop", &[]), obj("A", "Apple", &[])]
            ),
            (0, 1)
        );
        assert_eq!(
            score(
                &t,
                vec![
                    obj("C", "CounterTop", &[]),
                    obj("P", "Plate", &["C"]),
                    obj("A", "Apple", &["P", "C"])
                ]
            ),
            (1, 1)
        );
    }

    #[test]
    fn types_match_exactly_so_a_potato_is_not_a_pot() {
        let t = task(TaskType::PickAndPlaceSimple, "Pot", "CounterTop");
        assert_eq!(
            score(
                &t,
                vec![
                    obj("C", "CounterTop", &[]),
                    obj("Potato_1", "Potato", &["C"])
                ]
            ),
            (0, 1)
        );
    }

    #[test]
    fn two_objects_must_share_one_receptacle() {
        let t = task(TaskType::PickTwoObjAndPlace, "Pen", "Desk");
        let apart = vec![
            obj("D1", "Desk", &[]),
            obj("D2", "Desk", &[]),
            obj("P1", "Pen", &["D1"]),
            obj("P2", "Pen", &["D2"]),
        ];
        assert_eq!(score(&t, apart), (1, 2));
        let together = vec![
            obj("D1", "Desk", &[]),
            obj("P1", "Pen", &["D1"]),
            obj("P2", "Pen", &["D1"]),
            obj("P3", "Pen", &["D1"]),
        ];
        assert_eq!(score(&t, together), (2, 2));
    }

    #[test]
    fn look_at_needs_the_object_in_hand_and_a_visible_lamp_on() {
        let mut t = task(TaskType::LookAtObjInLight, "Book", "");
        t.toggle_target = "DeskLamp".into();
        let mut book = obj("B", "Book", &[]);
        let mut lamp = obj("L", "DeskLamp", &[]);
        assert_eq!(score(&t, vec![book.clone(), lamp.clone()]), (0, 2));
        book.state.is_picked_up = true;
        lamp.state.is_on = true;
        lamp.visible = Some(false);
        assert_eq!(score(&t, vec![book.clone(), lamp.clone()]), (1, 2));
        lamp.visible = Some(true);
        assert_eq!(score(&t, vec![book, lamp]), (2, 2));
    }

    #[test]
    fn clean_heat_and_cool_need_one_object_that_is_both_changed_and_placed() {
        for (t, set) in [
            (
                TaskType::PickCleanThenPlaceInRecep,
                (|s: &mut ObjectState| s.was_cleaned = true) as fn(&mut ObjectState),
            ),
            (TaskType::PickHeatThenPlaceInRecep, |s: &mut ObjectState| {
                s.was_heated = true
            }),
            (TaskType::PickCoolThenPlaceInRecep, |s: &mut ObjectState| {
                s.was_cooled = true
            }),
        ] {
            let task = task(t, "Mug", "Shelf");
            let mut changed = obj("M1", "Mug", &[]);
            set(&mut changed.state);
            let placed = obj("M2", "Mug", &["S"]);
            // One mug changed, another placed: two of three.
            assert_eq!(
                score(&task, vec![obj("S", "Shelf", &[]), changed.clone(), placed]),
                (2, 3),
                "{t}"
            );
            let mut both = changed;
            both.parent_receptacles = vec![ObjectId("S".into())];
            assert_eq!(
                score(&task, vec![obj("S", "Shelf", &[]), both]),
                (3, 3),
                "{t}"
            );
        }
    }

    #[test]
    fn movable_receptacle_needs_the_pair_in_the_parent() {
        let mut t = task(TaskType::PickAndPlaceWithMovableRecep, "Pen", "Desk");
        t.mrecep_target = "Mug".into();
        let split = vec![
            obj("D", "Desk", &[]),
            obj("M1", "Mug", &["D"]),
            obj("M2", "Mug", &[]),
            obj("P", "Pen", &["M2"]),
        ];
        assert_eq!(score(&t, split), (2, 3));
        let pair = vec![
            obj("D", "Desk", &[]),
            obj("M1", "Mug", &["D"]),
            obj("P", "Pen", &["M1", "D"]),
        ];
        assert_eq!(score(&t, pair), (3, 3));
    }

    #[test]
    fn sliced_variants_count_slices_and_closed_receptacles_are_reported_apart() {
        let mut t = task(TaskType::PickTwoObjAndPlace, "Apple", "CounterTop");
        t.object_sliced = true;
        let one_slice = vec![
            obj("C", "CounterTop", &[]),
            obj("S1", "AppleSliced", &["C"]),
        ];
        assert_eq!(score(&t, one_slice), (2, 4));
        let mut fridge = obj("F", "Fridge", &[]);
        fridge.openable = true;
        fridge.receptacle = true;
        fridge.state.is_open = true;
        let world_ = vec![
            obj("C", "CounterTop", &[]),
            obj("S1", "AppleSliced", &["C"]),
            obj("S2", "AppleSliced", &["C"]),
            fridge,
        ];
        let r = evaluate(&t, &world(world_));
        assert_eq!(
            (r.met, r.total, r.success, r.all_closed),
            (4, 4, true, false)
        );
    }
}
