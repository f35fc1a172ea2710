//! Interaction and object states: every action's success and refusal paths, every state rule,
//! articulated doors, carried contents, and a heat-and-place episode driven only through masks.

mod common;

use std::sync::Arc;

use glam::{Vec2, Vec3};
use sim::action::{Mask, Target, Verb};
use sim::state::Temperature;
use sim::{Action, Env, EnvConfig};

/// A 4 x 3 m kitchen: counter with microwave, sink basin and faucet, a burner with its knob and
/// a pan on it, a fridge with a tomato inside, and a side table with fruit, a knife and a bowl.
fn kitchen() -> String {
    common::room_with_agent(
        r#"(type: "CounterTop", position: (1.2, 0.85, 2.7), size_m: (2.4, 0.05, 0.6)),
           (type: "Microwave", position: (0.4, 0.9, 2.75), rotation_deg: 180.0),
           (type: "SinkBasin", position: (1.2, 0.87, 2.7), size_m: (0.45, 0.04, 0.38)),
           (type: "Faucet", position: (1.2, 0.9, 2.95), size_m: (0.06, 0.25, 0.08)),
           (type: "StoveBurner", position: (2.0, 0.9, 2.7)),
           (type: "StoveBurner", position: (2.3, 0.9, 2.7)),
           (type: "StoveKnob", position: (2.0, 0.9, 2.45)),
           (type: "Fridge", position: (3.5, 0.0, 2.6), rotation_deg: 180.0),
           (type: "SideTable", position: (1.5, 0.0, 0.8)),
           (type: "Sofa", position: (3.4, 0.0, 0.5), size_m: (1.0, 0.5, 0.8))"#,
        r#"(type: "Apple", position: (1.4, 0.6, 0.8)),
           (type: "Knife", position: (1.6, 0.6, 0.8)),
           (type: "Egg", position: (1.35, 0.6, 0.95)),
           (type: "Bowl", position: (1.7, 0.6, 0.65)),
           (type: "Potato", position: (1.7, 0.67, 0.65)),
           (type: "Mug", position: (1.75, 0.9, 2.6), dirty: true),
           (type: "Pan", position: (2.0, 0.92, 2.7)),
           (type: "Tomato", position: (3.5, 0.63, 2.6))"#,
        "(position: (2.0, 1.5), rotation_deg: 0.0, horizon_deg: 30.0)",
    )
    .replace(
        "(0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (0.0, 3.0)",
        "(0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (0.0, 3.0)",
    )
}

fn env() -> Env {
    Env::new(EnvConfig::default(), common::scene(&kitchen()), 0).unwrap()
}

fn id(s: &str) -> Target {
    Target::ObjectId(s.to_string())
}

fn must(env: &mut Env, a: Action) -> sim::StepResult {
    let r = env.step(&a);
    assert!(r.success, "{a} failed: {:?}", r.error);
    r
}

fn refused(env: &mut Env, a: Action, expected: &str) {
    let before = env.metadata();
    let r = env.step(&a);
    assert!(!r.success, "{a} should fail");
    let msg = r.error.unwrap_or_default();
    assert!(
        msg.contains(expected),
        "{a}: {msg:?} should say {expected:?}"
    );
    let after = env.metadata();
    assert_eq!(
        before.held_object, after.held_object,
        "a refused action changes nothing"
    );
    assert_eq!(before.objects.len(), after.objects.len());
}

fn teleport(env: &mut Env, x: f32, z: f32, rot: f32, hor: f32) {
    must(
        env,
        Action::Teleport {
            x,
            z,
            rotation_deg: Some(rot),
            horizon_deg: Some(hor),
        },
    );
}

fn object<'a>(m: &'a sim::Metadata, id: &str) -> &'a sim::env::ObjectMetadata {
    m.objects
        .iter()
        .find(|o| o.id.as_str() == id)
        .unwrap_or_else(|| panic!("no {id}"))
}

/// In front of the side table, looking down at it.
fn at_table(env: &mut Env) {
    teleport(env, 1.5, 0.25, 0.0, 45.0);
}

/// In front of the counter, looking down at it.
fn at_counter(env: &mut Env, x: f32) {
    teleport(env, x, 1.75, 0.0, 45.0);
}

#[test]
fn pick_up_and_put_down_by_id() {
    let mut e = env();
    at_table(&mut e);
    let m = must(
        &mut e,
        Action::PickupObject {
            target: id("Apple_1"),
        },
    )
    .metadata;
    assert_eq!(m.held_object.as_ref().map(|i| i.as_str()), Some("Apple_1"));
    assert!(object(&m, "Apple_1").state.is_picked_up);
    assert!(object(&m, "Apple_1").parent_receptacles.is_empty());
    let m = must(
        &mut e,
        Action::PutObject {
            target: id("SideTable_1"),
        },
    )
    .metadata;
    assert_eq!(m.held_object, None);
    assert_eq!(
        object(&m, "Apple_1").parent_receptacles[0].as_str(),
        "SideTable_1"
    );
}

#[test]
fn refusals_say_what_is_wrong() {
    let mut e = env();
    at_table(&mut e);
    refused(
        &mut e,
        Action::PickupObject {
            target: id("Fridge_1"),
        },
        "too far",
    );
    refused(
        &mut e,
        Action::PickupObject {
            target: id("SideTable_1"),
        },
        "not pickupable",
    );
    refused(
        &mut e,
        Action::PickupObject {
            target: id("Nothing_9"),
        },
        "no object",
    );
    refused(
        &mut e,
        Action::PutObject {
            target: id("SideTable_1"),
        },
        "hand is empty",
    );
    refused(
        &mut e,
        Action::OpenObject {
            target: id("Apple_1"),
        },
        "cannot be opened",
    );
    refused(
        &mut e,
        Action::ToggleObjectOn {
            target: id("Apple_1"),
        },
        "cannot be switched",
    );
    refused(
        &mut e,
        Action::SliceObject {
            target: id("Apple_1"),
        },
        "no knife in hand",
    );
    refused(
        &mut e,
        Action::SliceObject {
            target: id("Knife_1"),
        },
        "cannot be sliced",
    );
    must(
        &mut e,
        Action::PickupObject {
            target: id("Apple_1"),
        },
    );
    refused(
        &mut e,
        Action::PickupObject {
            target: id("Egg_1"),
        },
        "hand is full (holding Apple_1)",
    );
    refused(
        &mut e,
        Action::PutObject {
            target: id("Egg_1"),
        },
        "not a receptacle",
    );
    refused(
        &mut e,
        Action::PutObject {
            target: id("Apple_1"),
        },
        "in the hand",
    );
    // Turned around, the table is out of view.
    must(&mut e, Action::RotateLeft);
    must(&mut e, Action::RotateLeft);
    refused(
        &mut e,
        Action::PutObject {
            target: id("SideTable_1"),
        },
        "not visible",
    );
    refused(
        &mut e,
        Action::PickupObject {
            target: Target::Mask(Mask {
                width: 300,
                height: 300,
                runs: vec![],
            }),
        },
        "bad interact mask",
    );
    refused(
        &mut e,
        Action::PickupObject {
            target: Target::Mask(Mask {
                width: 10,
                height: 10,
                runs: vec![[0, 100]],
            }),
        },
        "does not match",
    );
}

#[test]
fn receptacles_refuse_what_they_do_not_accept_and_closed_ones_refuse_everything() {
    let mut e = env();
    at_table(&mut e);
    must(
        &mut e,
        Action::PickupObject {
            target: id("Apple_1"),
        },
    );
    teleport(&mut e, 0.5, 1.75, 0.0, 30.0);
    refused(
        &mut e,
        Action::PutObject {
            target: id("Microwave_1"),
        },
        "Microwave_1 is closed",
    );
    teleport(&mut e, 2.0, 1.75, 0.0, 45.0);
    teleport(&mut e, 2.25, 1.75, 0.0, 45.0);
    refused(
        &mut e,
        Action::PutObject {
            target: id("StoveBurner_2"),
        },
        "StoveBurner_2 does not accept Apple",
    );
}

#[test]
fn a_full_surface_has_no_room() {
    // A plate fully covered by a book (not stacking): the apple finds no free spot.
    let text = common::room_with_agent(
        r#"(type: "SideTable", position: (1.5, 0.0, 1.0), size_m: (0.3, 0.6, 0.3))"#,
        r#"(type: "Box", position: (1.5, 0.6, 1.0), size_m: (0.3, 0.4, 0.3)), (type: "Apple", position: (1.0, 0.0, 0.6))"#,
        "(position: (1.0, 0.25), rotation_deg: 0.0, horizon_deg: 45.0)",
    );
    let mut e = Env::new(EnvConfig::default(), common::scene(&text), 0).unwrap();
    must(
        &mut e,
        Action::PickupObject {
            target: id("Apple_1"),
        },
    );
    must(
        &mut e,
        Action::Teleport {
            x: 1.5,
            z: 0.5,
            rotation_deg: Some(0.0),
            horizon_deg: Some(30.0),
        },
    );
    refused(
        &mut e,
        Action::PutObject {
            target: id("SideTable_1"),
        },
        "no room for Apple_1",
    );
}

#[test]
fn a_bowl_carries_its_contents() {
    let mut e = env();
    at_table(&mut e);
    let m = e.step(&Action::Done).metadata;
    assert_eq!(
        object(&m, "Potato_1").parent_receptacles[0].as_str(),
        "Bowl_1"
    );
    must(
        &mut e,
        Action::PickupObject {
            target: id("Bowl_1"),
        },
    );
    must(&mut e, Action::RotateRight);
    let m = e.step(&Action::Done).metadata;
    let (bowl, potato) = (
        object(&m, "Bowl_1").position,
        object(&m, "Potato_1").position,
    );
    assert!(
        (Vec2::new(bowl.x, bowl.z) - Vec2::new(potato.x, potato.z)).length() < 0.05,
        "the potato moves with the bowl"
    );
    at_counter(&mut e, 1.5);
    must(
        &mut e,
        Action::PutObject {
            target: id("CounterTop_1"),
        },
    );
    let m = e.step(&Action::Done).metadata;
    assert_eq!(
        object(&m, "Potato_1")
            .parent_receptacles
            .iter()
            .map(|p| p.as_str())
            .collect::<Vec<_>>(),
        ["Bowl_1", "CounterTop_1"]
    );
}

#[test]
fn a_running_microwave_heats_what_is_inside() {
    let mut e = env();
    at_table(&mut e);
    must(
        &mut e,
        Action::PickupObject {
            target: id("Apple_1"),
        },
    );
    teleport(&mut e, 0.5, 1.75, 0.0, 30.0);
    must(
        &mut e,
        Action::OpenObject {
            target: id("Microwave_1"),
        },
    );
    must(
        &mut e,
        Action::PutObject {
            target: id("Microwave_1"),
        },
    );
    assert_eq!(
        object(&e.metadata(), "Apple_1").parent_receptacles[0].as_str(),
        "Microwave_1"
    );
    must(
        &mut e,
        Action::CloseObject {
            target: id("Microwave_1"),
        },
    );
    assert_eq!(
        object(&e.metadata(), "Apple_1").state.temperature,
        Temperature::RoomTemp
    );
    let m = must(
        &mut e,
        Action::ToggleObjectOn {
            target: id("Microwave_1"),
        },
    )
    .metadata;
    assert_eq!(object(&m, "Apple_1").state.temperature, Temperature::Hot);
    assert!(object(&m, "Apple_1").state.was_heated);
    refused(
        &mut e,
        Action::ToggleObjectOn {
            target: id("Microwave_1"),
        },
        "already on",
    );
    must(
        &mut e,
        Action::ToggleObjectOff {
            target: id("Microwave_1"),
        },
    );
    must(
        &mut e,
        Action::OpenObject {
            target: id("Microwave_1"),
        },
    );
    refused(
        &mut e,
        Action::OpenObject {
            target: id("Microwave_1"),
        },
        "already open",
    );
    must(
        &mut e,
        Action::PickupObject {
            target: id("Apple_1"),
        },
    );
    assert_eq!(
        object(&e.metadata(), "Apple_1").state.temperature,
        Temperature::Hot,
        "stays hot"
    );
}

#[test]
fn the_knob_lights_its_burner_and_the_pan_heats_its_contents() {
    let mut e = env();
    at_table(&mut e);
    must(
        &mut e,
        Action::PickupObject {
            target: id("Egg_1"),
        },
    );
    at_counter(&mut e, 2.0);
    must(
        &mut e,
        Action::PutObject {
            target: id("Pan_1"),
        },
    );
    let m = must(
        &mut e,
        Action::ToggleObjectOn {
            target: id("StoveKnob_1"),
        },
    )
    .metadata;
    assert!(object(&m, "StoveBurner_1").state.is_on);
    assert_eq!(object(&m, "Egg_1").state.temperature, Temperature::Hot);
    let m = must(
        &mut e,
        Action::ToggleObjectOff {
            target: id("StoveKnob_1"),
        },
    )
    .metadata;
    assert!(!object(&m, "StoveBurner_1").state.is_on);
}

#[test]
fn a_closed_fridge_cools_its_contents_and_hides_them() {
    let mut e = env();
    teleport(&mut e, 3.25, 1.5, 0.0, 30.0);
    let m = e.step(&Action::Done).metadata;
    let tomato = object(&m, "Tomato_1");
    assert_eq!(tomato.parent_receptacles[0].as_str(), "Fridge_1");
    assert_eq!(tomato.state.temperature, Temperature::Cold);
    assert_eq!(tomato.visible, Some(false), "behind the closed door");
    refused(
        &mut e,
        Action::PickupObject {
            target: id("Tomato_1"),
        },
        "not visible",
    );
    must(
        &mut e,
        Action::OpenObject {
            target: id("Fridge_1"),
        },
    );
    let m = e.step(&Action::Done).metadata;
    assert_eq!(
        object(&m, "Tomato_1").visible,
        Some(true),
        "the open door shows it"
    );
    assert!(
        object(&m, "Tomato_1").position.distance(tomato.position) < 1e-3,
        "contents stay put while the door moves"
    );
    must(
        &mut e,
        Action::PickupObject {
            target: id("Tomato_1"),
        },
    );
}

#[test]
fn regression_fridge_contents_turned_cold_only_after_the_first_action() {
    let mut e = env();
    // Step 0, as reset and an episode's start report it, before any action.
    let reset = e.reset(e.scene().clone(), 0);
    assert_eq!(
        object(&reset, "Tomato_1").state.temperature,
        Temperature::Cold
    );
    assert_eq!(
        object(&e.metadata(), "Tomato_1").state.temperature,
        Temperature::Cold
    );
    let observed = e.observe();
    assert!(
        observed.objects.iter().all(|o| o.visible.is_some()),
        "every object's visibility is known at step 0"
    );
    assert_eq!(object(&observed, "Tomato_1").visible, Some(false));
}

#[test]
fn regression_an_object_in_a_microwave_on_a_counter_listed_both_as_parents() {
    let mut e = env();
    at_table(&mut e);
    must(
        &mut e,
        Action::PickupObject {
            target: id("Apple_1"),
        },
    );
    teleport(&mut e, 0.5, 1.75, 0.0, 30.0);
    must(
        &mut e,
        Action::OpenObject {
            target: id("Microwave_1"),
        },
    );
    let m = must(
        &mut e,
        Action::PutObject {
            target: id("Microwave_1"),
        },
    )
    .metadata;
    let names = |v: &[sim::ObjectId]| v.iter().map(|p| p.to_string()).collect::<Vec<_>>();
    assert_eq!(
        names(&object(&m, "Apple_1").parent_receptacles),
        ["Microwave_1"]
    );
    assert_eq!(
        names(&object(&m, "Microwave_1").parent_receptacles),
        ["CounterTop_1"]
    );
    // A movable receptacle passes containment on: the potato in the bowl on the table is in both.
    assert_eq!(
        names(&object(&m, "Potato_1").parent_receptacles),
        ["Bowl_1", "SideTable_1"]
    );
}

#[test]
fn an_open_fridge_door_blocks_the_way_and_must_not_hit_the_agent() {
    let mut e = env();
    // Right in front of the fridge the door would swing into the agent.
    teleport(&mut e, 3.5, 1.75, 0.0, 30.0);
    refused(
        &mut e,
        Action::OpenObject {
            target: id("Fridge_1"),
        },
        "would hit the agent",
    );
    // The door hangs on the fridge's right (+x) edge and swings out along the wall.
    teleport(&mut e, 3.25, 1.25, 0.0, 30.0);
    must(
        &mut e,
        Action::OpenObject {
            target: id("Fridge_1"),
        },
    );
    let r = e.step(&Action::Teleport {
        x: 3.75,
        z: 1.75,
        rotation_deg: None,
        horizon_deg: None,
    });
    assert_eq!(
        r.error.as_deref(),
        Some("Teleport blocked by Fridge_1"),
        "the open door stands where the agent could stand before"
    );
    must(
        &mut e,
        Action::CloseObject {
            target: id("Fridge_1"),
        },
    );
    must(
        &mut e,
        Action::Teleport {
            x: 3.75,
            z: 1.75,
            rotation_deg: None,
            horizon_deg: None,
        },
    );
}

#[test]
fn a_running_faucet_cleans_what_is_in_its_basin() {
    let mut e = env();
    at_counter(&mut e, 1.5);
    assert!(object(&e.metadata(), "Mug_1").state.is_dirty);
    must(
        &mut e,
        Action::PickupObject {
            target: id("Mug_1"),
        },
    );
    must(
        &mut e,
        Action::PutObject {
            target: id("SinkBasin_1"),
        },
    );
    let m = must(
        &mut e,
        Action::ToggleObjectOn {
            target: id("Faucet_1"),
        },
    )
    .metadata;
    let mug = object(&m, "Mug_1");
    assert!(!mug.state.is_dirty && mug.state.was_cleaned);
}

#[test]
fn slicing_with_a_knife_makes_pieces_and_an_egg_cracks() {
    let mut e = env();
    at_table(&mut e);
    let before = e.metadata().objects.len();
    must(
        &mut e,
        Action::PickupObject {
            target: id("Knife_1"),
        },
    );
    let m = must(
        &mut e,
        Action::SliceObject {
            target: id("Apple_1"),
        },
    )
    .metadata;
    assert!(object(&m, "Apple_1").state.is_sliced);
    let pieces: Vec<_> = m
        .objects
        .iter()
        .filter(|o| o.object_type == "AppleSliced")
        .collect();
    assert_eq!(pieces.len(), 3);
    assert!(
        pieces.iter().all(|p| p.pickupable
            && p.parent_receptacles.first().map(|x| x.as_str()) == Some("SideTable_1"))
    );
    refused(
        &mut e,
        Action::SliceObject {
            target: id("Apple_1"),
        },
        "no object",
    );
    let m = must(
        &mut e,
        Action::SliceObject {
            target: id("Egg_1"),
        },
    )
    .metadata;
    assert_eq!(
        m.objects
            .iter()
            .filter(|o| o.object_type == "EggCracked")
            .count(),
        1
    );
    assert_eq!(m.objects.len(), before + 4);
    must(
        &mut e,
        Action::PutObject {
            target: id("SideTable_1"),
        },
    );
    must(
        &mut e,
        Action::PickupObject {
            target: id("AppleSliced_2"),
        },
    );
}

/// Walks along the reachable grid to the nearest pose from which `target` shows in the frame
/// (at least 10 pixels) within reach, and tilts the camera to the horizon that shows it: the
/// way ALFRED's expert picks its interaction poses, checked by rendering candidate views.
fn go_to(env: &mut Env, target: &str) {
    let i = env.entity_index(target).unwrap();
    let graph = env.nav_graph().clone();
    let start = env.agent();
    let mut cells: Vec<usize> = (0..graph.len()).collect();
    cells.sort_by(|&a, &b| {
        graph
            .position(a)
            .distance(start.position)
            .total_cmp(&graph.position(b).distance(start.position))
    });
    for cell in cells {
        for heading in 0..4 {
            for horizon in [30.0, 45.0, 15.0, 60.0, 0.0] {
                let p = graph.position(cell);
                let mut camera = env.camera();
                camera.position = Vec3::new(p.x, camera.position.y, p.y);
                camera.yaw_deg = heading as f32 * 90.0;
                camera.horizon_deg = horizon;
                let bounds = env.entities()[i].bounds_at(&sim::Pose {
                    position: object(&env.metadata(), target).position,
                    yaw_deg: 0.0,
                });
                if bounds.distance(camera.position)
                    > env.config().agent.visibility_distance_m - 0.05
                {
                    break;
                }
                let frame = env.render_from(&[camera]).pop().unwrap();
                if frame.entity_pixel_counts(env.entities().len())[i] < 40 {
                    continue;
                }
                let plan = graph
                    .plan(env.agent(), |c, h| c == cell && h == heading)
                    .expect("a path on the grid");
                for a in plan {
                    must(env, a);
                }
                while env.agent().horizon_deg < horizon {
                    must(env, Action::LookDown);
                }
                while env.agent().horizon_deg > horizon {
                    must(env, Action::LookUp);
                }
                assert_eq!(
                    object(&env.observe(), target).visible,
                    Some(true),
                    "{target} should be in view"
                );
                return;
            }
        }
    }
    panic!("no pose shows {target}");
}

/// The instance mask of `target` in the current frame, as an agent's mask.
fn mask_of(env: &mut Env, target: &str) -> Target {
    let i = env.entity_index(target).unwrap();
    let agent = env.agent();
    let mask = env.frame().unwrap().entity_mask(i);
    assert!(
        !mask.runs.is_empty(),
        "{target} (entity {i}) is not in the frame; agent {agent:?}"
    );
    Target::Mask(mask)
}

#[test]
fn heat_an_apple_and_put_it_on_the_table_through_masks_only() {
    let mut e = env();
    go_to(&mut e, "Apple_1");
    let m = mask_of(&mut e, "Apple_1");
    must(&mut e, Action::PickupObject { target: m });
    go_to(&mut e, "Microwave_1");
    for verb in [
        Verb::OpenObject,
        Verb::PutObject,
        Verb::CloseObject,
        Verb::ToggleObjectOn,
        Verb::ToggleObjectOff,
        Verb::OpenObject,
    ] {
        let m = mask_of(&mut e, "Microwave_1");
        must(&mut e, Action::interaction(verb, m));
    }
    go_to(&mut e, "Apple_1");
    let m = mask_of(&mut e, "Apple_1");
    must(&mut e, Action::PickupObject { target: m });
    go_to(&mut e, "Microwave_1");
    let m = mask_of(&mut e, "Microwave_1");
    must(&mut e, Action::CloseObject { target: m });
    go_to(&mut e, "SideTable_1");
    let m = mask_of(&mut e, "SideTable_1");
    let end = must(&mut e, Action::PutObject { target: m }).metadata;
    let apple = object(&end, "Apple_1");
    assert_eq!(apple.state.temperature, Temperature::Hot);
    assert_eq!(apple.parent_receptacles[0].as_str(), "SideTable_1");
}

#[test]
fn random_actions_with_random_masks_never_panic_lose_objects_or_leave_them_astray() {
    let scene = common::scene(&kitchen());
    let mut config = EnvConfig::default();
    config.render.width = 64;
    config.render.height = 64;
    let mut rng = sim::rng::Rng::new(2026);
    let verbs = Verb::ALL;
    let moves = [
        Action::MoveAhead,
        Action::MoveBack,
        Action::MoveLeft,
        Action::MoveRight,
        Action::RotateLeft,
        Action::RotateRight,
        Action::LookUp,
        Action::LookDown,
    ];
    let mut steps = 0;
    for episode in 0..12 {
        let mut e = Env::new(config.clone(), Arc::clone(&scene), episode).unwrap();
        let mut count = e.metadata().objects.len();
        for _ in 0..250 {
            let frame = e.frame().unwrap();
            let (w, h) = (frame.width, frame.height);
            let action = match rng.below(3) {
                0 => moves[rng.below(moves.len())].clone(),
                1 => {
                    // The mask of a random visible instance, or a random rectangle.
                    let px = rng.below((w * h) as usize);
                    let id = frame.instance[px];
                    let bits: Vec<u8> = frame.instance.iter().map(|&p| u8::from(p == id)).collect();
                    Action::interaction(
                        verbs[rng.below(verbs.len())],
                        Target::Mask(Mask::from_bitmap(&bits, w, h)),
                    )
                }
                _ => {
                    let (x0, y0) = (rng.below(w as usize) as u32, rng.below(h as usize) as u32);
                    let mut bits = vec![0u8; (w * h) as usize];
                    for y in y0..(y0 + 1 + rng.below(20) as u32).min(h) {
                        for x in x0..(x0 + 1 + rng.below(20) as u32).min(w) {
                            bits[(y * w + x) as usize] = 1;
                        }
                    }
                    Action::interaction(
                        verbs[rng.below(verbs.len())],
                        Target::Mask(Mask::from_bitmap(&bits, w, h)),
                    )
                }
            };
            let r = e.step(&action);
            steps += 1;
            let m = &r.metadata;
            let sliced_now = r.success && matches!(action, Action::SliceObject { .. });
            if sliced_now {
                assert!(m.objects.len() > count, "slicing adds pieces");
                count = m.objects.len();
            }
            assert_eq!(
                m.objects.len(),
                count,
                "objects appear only by slicing ({action})"
            );
            for o in m
                .objects
                .iter()
                .filter(|o| o.pickupable && !o.state.is_sliced && !o.state.is_picked_up)
            {
                let p = o.position;
                assert!(p.is_finite(), "{} at {p:?}", o.id);
                assert!(p.y > -0.01, "{} under the floor at {p:?}", o.id);
                assert!(
                    p.x > -0.01 && p.x < 4.01 && p.z > -0.01 && p.z < 3.01,
                    "{} outside the walls at {p:?}",
                    o.id
                );
                let held = m.held_object.as_ref();
                let carried = held.is_some_and(|h| o.parent_receptacles.contains(h));
                if !carried {
                    assert!(
                        p.y < 0.02 || !o.parent_receptacles.is_empty() || rests_on_something(m, o),
                        "{} floats at {p:?} after {action}",
                        o.id
                    );
                }
            }
        }
    }
    assert_eq!(steps, 12 * 250);
}

/// Whether `o` rests on top of another object (not a receptacle, so not in parent_receptacles).
fn rests_on_something(m: &sim::Metadata, o: &sim::env::ObjectMetadata) -> bool {
    m.objects.iter().any(|other| {
        other.id != o.id
            && (other.position.y + other.size_m.y - o.position.y).abs() < 0.03
            && (Vec2::new(other.position.x, other.position.z)
                - Vec2::new(o.position.x, o.position.z))
            .length()
                < (other.size_m.x.max(other.size_m.z) + o.size_m.x.max(o.size_m.z)) * 0.5
    })
}

#[test]
fn every_articulated_type_has_a_urdf_model_whose_joints_move_its_parts() {
    let catalogue = sim::Catalogue::bundled();
    let assets = sim::load::default_assets_dir();
    let mut names = Vec::new();
    for t in catalogue.types().iter().filter(|t| t.asset.is_some()) {
        let model =
            sim::articulation::ArticulatedModel::load(&assets.join(t.asset.as_ref().unwrap()))
                .unwrap();
        assert!(!model.joints.is_empty(), "{}", t.name);
        let (closed, open) = (model.place(Vec3::ONE, 0.0), model.place(Vec3::ONE, 1.0));
        assert!(
            closed
                .iter()
                .zip(&open)
                .any(|(a, b)| a.centre.distance(b.centre) > 0.05),
            "{}: opening moves nothing",
            t.name
        );
        assert!(t.openable, "{}", t.name);
        names.push(t.name.as_str());
    }
    names.sort();
    assert_eq!(
        names,
        [
            "Box",
            "Cabinet",
            "Drawer",
            "Fridge",
            "Laptop",
            "Microwave",
            "Safe"
        ]
    );
}

#[test]
fn a_laptop_opens_and_shows_its_screen() {
    let path = common::repo().join("scenes/living_room_1.ron");
    let mut e = Env::new(
        EnvConfig::default(),
        Arc::new(sim::load_scene(&path, &sim::LoadOptions::default()).unwrap()),
        0,
    )
    .unwrap();
    teleport(&mut e, 2.25, 2.5, 270.0, 45.0);
    let closed = e.frame().unwrap().clone();
    must(
        &mut e,
        Action::OpenObject {
            target: id("Laptop_1"),
        },
    );
    let open = e.frame().unwrap().clone();
    let i = e.entity_index("Laptop_1").unwrap();
    let pixels = |f: &sim::render::Frame| f.entity_pixel_counts(e.entities().len())[i];
    assert!(
        pixels(&open) * 2 > pixels(&closed) * 3,
        "the raised screen covers more of the view: {} vs {}",
        pixels(&open),
        pixels(&closed)
    );
    must(
        &mut e,
        Action::PickupObject {
            target: id("Laptop_1"),
        },
    );
}
