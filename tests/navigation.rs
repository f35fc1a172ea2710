//! Navigation as AI2-THOR defines it: 0.25 m all-or-nothing moves, 90° turns, 15° looks within
//! [-30°, 60°], teleports, and the reachable grid.

mod common;

use common::{env, room, room_with_agent};
use glam::Vec2;
use sim::Action;

fn pos(e: &sim::Env) -> (f32, f32) {
    let p = e.agent().position;
    (p.x, p.y)
}

#[test]
fn moves_are_quarter_metre_steps_relative_to_the_heading() {
    let mut e = env(&room("", ""));
    assert!(e.step(&Action::MoveAhead).success);
    assert_eq!(pos(&e), (1.5, 1.75));
    assert!(e.step(&Action::MoveRight).success);
    assert_eq!(pos(&e), (1.75, 1.75), "at 0° the agent's right is +x");
    assert!(e.step(&Action::MoveBack).success);
    assert!(e.step(&Action::MoveLeft).success);
    assert_eq!(pos(&e), (1.5, 1.5));
    e.step(&Action::RotateRight);
    assert!(e.step(&Action::MoveAhead).success);
    assert_eq!(pos(&e), (1.75, 1.5), "at 90° the agent faces +x");
}

#[test]
fn a_counter_in_the_way_blocks_the_whole_move() {
    // Counter front edge at z = 2.2: standing at z = 1.75 leaves 0.25 m, a step would leave 0.
    let mut e = env(&room(
        r#"(type: "CounterTop", position: (1.5, 0.85, 2.6), size_m: (3.0, 0.05, 0.8))"#,
        "",
    ));
    assert!(e.step(&Action::MoveAhead).success);
    let before = e.agent();
    let r = e.step(&Action::MoveAhead);
    assert!(!r.success);
    assert_eq!(
        r.error.as_deref(),
        Some("MoveAhead blocked by CounterTop_1")
    );
    assert_eq!(e.agent(), before, "a blocked move changes nothing");
}

#[test]
fn walls_block_and_say_so() {
    let mut e = env(&room_with_agent(
        "",
        "",
        "(position: (1.5, 2.75), rotation_deg: 0.0)",
    ));
    let r = e.step(&Action::MoveAhead);
    assert!(!r.success);
    assert_eq!(
        r.error.as_deref(),
        Some(r#"MoveAhead blocked by a wall of room "test""#)
    );
}

#[test]
fn rotations_wrap_and_horizon_stays_within_limits() {
    let mut e = env(&room("", ""));
    e.step(&Action::RotateLeft);
    assert_eq!(e.agent().rotation_deg, 270.0);
    for _ in 0..4 {
        e.step(&Action::RotateRight);
    }
    assert_eq!(e.agent().rotation_deg, 270.0);
    // Start at 30°: two looks down reach 60°, a third fails.
    assert!(e.step(&Action::LookDown).success);
    assert!(e.step(&Action::LookDown).success);
    let r = e.step(&Action::LookDown);
    assert!(!r.success, "{r:?}");
    assert_eq!(e.agent().horizon_deg, 60.0);
    for _ in 0..6 {
        assert!(e.step(&Action::LookUp).success);
    }
    assert_eq!(e.agent().horizon_deg, -30.0);
    assert!(!e.step(&Action::LookUp).success);
}

#[test]
fn teleport_checks_floor_and_furniture() {
    let mut e = env(&room(
        r#"(type: "SideTable", position: (0.5, 0.0, 0.5))"#,
        "",
    ));
    let ok = e.step(&Action::Teleport {
        x: 2.0,
        z: 2.25,
        rotation_deg: Some(180.0),
        horizon_deg: Some(0.0),
    });
    assert!(ok.success);
    assert_eq!(
        (pos(&e), e.agent().rotation_deg, e.agent().horizon_deg),
        ((2.0, 2.25), 180.0, 0.0)
    );
    let inside = e.step(&Action::Teleport {
        x: 0.5,
        z: 0.5,
        rotation_deg: None,
        horizon_deg: None,
    });
    assert_eq!(
        inside.error.as_deref(),
        Some("Teleport blocked by SideTable_1")
    );
    let outside = e.step(&Action::Teleport {
        x: 9.0,
        z: 9.0,
        rotation_deg: None,
        horizon_deg: None,
    });
    assert_eq!(
        outside.error.as_deref(),
        Some("Teleport failed: there is no floor there")
    );
    let nan = e.step(&Action::Teleport {
        x: f32::NAN,
        z: 1.0,
        rotation_deg: None,
        horizon_deg: None,
    });
    assert!(!nan.success);
    assert_eq!(pos(&e), (2.0, 2.25));
}

#[test]
fn the_reachable_grid_of_an_empty_room() {
    // 3 x 3 m room, body radius 0.2 m: centres from 0.25 to 2.75 on the 0.25 m grid = 11 x 11.
    let mut e = env(&room("", ""));
    let grid = e.reachable_positions();
    assert_eq!(grid.len(), 121);
    assert_eq!(grid[0], Vec2::new(0.25, 0.25));
    assert_eq!(*grid.last().unwrap(), Vec2::new(2.75, 2.75));
}

#[test]
fn reachable_grid_sees_obstacles_before_any_step() {
    // Regression: the grid was built before the broad phase held any collider, so it went
    // straight through furniture.
    let mut e = env(&room(
        r#"(type: "DiningTable", position: (1.5, 0.0, 0.55))"#,
        "",
    ));
    let grid = e.reachable_positions();
    assert!(grid.len() < 121, "{}", grid.len());
    assert!(!grid.contains(&Vec2::new(1.5, 0.5)));
}

#[test]
fn random_starts_are_reachable_and_follow_the_seed() {
    let text = room("", "");
    let scene = common::scene(&text);
    let config = sim::EnvConfig {
        random_start: true,
        ..Default::default()
    };
    let a = sim::Env::new(config.clone(), scene.clone(), 7)
        .unwrap()
        .agent();
    let b = sim::Env::new(config.clone(), scene.clone(), 7)
        .unwrap()
        .agent();
    assert_eq!(a, b);
    let starts: std::collections::HashSet<_> = (0..20)
        .map(|s| {
            sim::Env::new(config.clone(), scene.clone(), s)
                .unwrap()
                .agent()
                .position
                .to_array()
                .map(f32::to_bits)
        })
        .collect();
    assert!(
        starts.len() > 5,
        "seeds should spread starts: {}",
        starts.len()
    );
}

#[test]
fn metadata_lists_objects_with_their_receptacles() {
    let mut e = env(&room(
        r#"(type: "SideTable", position: (0.5, 0.0, 0.5))"#,
        r#"(type: "Plate", position: (0.5, 0.6, 0.5)), (type: "Apple", position: (0.5, 0.62, 0.5))"#,
    ));
    let m = e.step(&Action::Done).metadata;
    let by_id = |id: &str| m.objects.iter().find(|o| o.id.as_str() == id).unwrap();
    assert_eq!(
        by_id("Apple_1")
            .parent_receptacles
            .iter()
            .map(|i| i.as_str())
            .collect::<Vec<_>>(),
        ["Plate_1", "SideTable_1"]
    );
    assert_eq!(
        by_id("SideTable_1")
            .receptacle_object_ids
            .iter()
            .map(|i| i.as_str())
            .collect::<Vec<_>>(),
        ["Plate_1"]
    );
    assert_eq!(m.step, 1);
    assert_eq!(m.agent.position.y, 0.9);
}

#[test]
fn walls_do_not_poke_into_the_inside_corner_of_an_l_shaped_room() {
    // Regression: exterior walls were extended past every corner, so at the reflex corner of an
    // L the wall reached 0.1 m into the room and blocked the passage beside it.
    let text = r#"Scene(
        version: 1,
        room_type: Kitchen,
        rooms: [(outline: [(0.0, 0.0), (4.0, 0.0), (4.0, 2.0), (2.0, 2.0), (2.0, 4.0), (0.0, 4.0)])],
        agent: (position: (1.75, 1.0), rotation_deg: 0.0),
    )"#;
    let mut e = common::env(text);
    // Straight north past the inner corner at (2, 2), 0.25 m from it.
    for _ in 0..8 {
        assert!(e.step(&Action::MoveAhead).success, "at {:?}", e.agent());
    }
    assert_eq!(e.agent().position, Vec2::new(1.75, 3.0));
}
