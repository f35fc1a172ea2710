//! One rejection test per validation rule of `hearth scene check`, plus inputs that must not panic.

mod common;

use common::{load, problems, room, room_with_agent};

#[test]
fn a_minimal_room_loads() {
    let scene = common::scene(&room("", ""));
    assert_eq!(scene.name, "test");
    assert_eq!(scene.walls.len(), 4);
}

#[test]
fn syntax_errors_name_the_line_and_column() {
    let text = "Scene(\n    version: 1,\n    room_type: Kitchen\n    rooms: [],\n)";
    let p = problems(text);
    assert!(p.starts_with("test.ron:4:"), "{p}");
}

#[test]
fn unknown_fields_are_refused() {
    let text = room("", "").replace("version: 1,", "version: 1, colour_scheme: 3,");
    let p = problems(&text);
    assert!(p.contains("colour_scheme"), "{p}");
    assert!(p.starts_with("test.ron:"), "{p}");
}

#[test]
fn unknown_types_suggest_the_nearest_name() {
    let p = problems(&room("", r#"(type: "Mugg", position: (1.0, 0.0, 1.0))"#));
    assert!(
        p.contains(r#"test.ron: objects[0] "Mugg": unknown type (did you mean "Mug"?)"#),
        "{p}"
    );
}

#[test]
fn other_versions_are_refused() {
    let p = problems(&room("", "").replace("version: 1", "version: 2"));
    assert!(p.contains("unsupported scene version 2"), "{p}");
}

#[test]
fn nan_and_huge_coordinates_are_refused() {
    let p = problems(&room("", r#"(type: "Apple", position: (NaN, 0.0, 1.0))"#));
    assert!(p.contains("finite"), "{p}");
    let p = problems(&room(
        r#"(type: "SideTable", position: (1e300, 0.0, 1.0))"#,
        "",
    ));
    assert!(p.contains("SideTable_1"), "{p}");
    let p = problems(&room_with_agent("", "", "(position: (1e30, 1.0))"));
    assert!(p.contains("agent"), "{p}");
}

#[test]
fn every_problem_in_a_file_is_reported() {
    let p = problems(&room(
        r#"(type: "Fridgee", position: (1.0, 0.0, 1.0)), (type: "Apple", position: (2.0, 0.0, 2.0))"#,
        r#"(type: "CounterTop", position: (1.0, 0.0, 1.0))"#,
    ));
    assert_eq!(p.lines().count(), 3, "{p}");
    assert!(
        p.contains("Apple is pickupable: list it under objects"),
        "{p}"
    );
    assert!(
        p.contains("CounterTop is not pickupable: list it under furniture"),
        "{p}"
    );
}

#[test]
fn objects_inside_walls_are_refused() {
    let p = problems(&room(
        r#"(type: "SideTable", position: (0.1, 0.0, 1.5))"#,
        "",
    ));
    assert!(
        p.contains(r#"furniture[0] "SideTable_1": is inside a wall of room "test""#),
        "{p}"
    );
}

#[test]
fn objects_inside_each_other_are_refused() {
    let p = problems(&room(
        r#"(type: "SideTable", position: (0.5, 0.0, 0.5))"#,
        r#"(type: "Apple", position: (0.5, 0.3, 0.5))"#,
    ));
    assert!(
        p.contains(r#"objects[0] "Apple_1": is inside SideTable_1"#)
            || p.contains("SideTable_1\": is inside Apple_1"),
        "{p}"
    );
}

#[test]
fn floating_objects_do_not_come_to_rest() {
    let p = problems(&room(
        r#"(type: "SideTable", position: (0.5, 0.0, 0.5))"#,
        r#"(type: "Apple", position: (2.5, 0.8, 2.5))"#,
    ));
    assert!(
        p.contains(r#"objects[0] "Apple_1": does not rest on a surface: it fell 0.80 m"#),
        "{p}"
    );
}

#[test]
fn objects_resting_on_surfaces_pass_and_settle_in_place() {
    let scene = common::scene(&room(
        r#"(type: "SideTable", position: (0.5, 0.0, 0.5))"#,
        r#"(type: "Apple", position: (0.5, 0.6, 0.5)), (type: "Mug", position: (2.5, 0.0, 2.5))"#,
    ));
    let apple = &scene.entities[scene.entity_index("Apple_1").unwrap()];
    assert!(
        (apple.pose.position.y - 0.6).abs() < 0.01,
        "{:?}",
        apple.pose
    );
}

#[test]
fn an_agent_start_inside_furniture_is_refused() {
    let p = problems(&room(
        r#"(type: "DiningTable", position: (1.5, 0.0, 1.5))"#,
        "",
    ));
    assert!(
        p.contains("agent: start is not free floor: the agent's body overlaps DiningTable_1"),
        "{p}"
    );
}

#[test]
fn an_agent_start_off_the_floor_is_refused() {
    let p = problems(&room_with_agent("", "", "(position: (5.0, 5.0))"));
    assert!(
        p.contains("agent: start (5.0, 5.0) is not on the floor of any room"),
        "{p}"
    );
}

#[test]
fn horizons_outside_the_limits_are_refused() {
    let p = problems(&room_with_agent(
        "",
        "",
        "(position: (1.5, 1.5), horizon_deg: 75.0)",
    ));
    assert!(p.contains("horizon_deg 75 outside [-30, 60]"), "{p}");
}

#[test]
fn unreachable_receptacles_are_refused() {
    // A second room with no doorway: its table cannot be reached from the first.
    let text = r#"Scene(
        version: 1,
        room_type: Kitchen,
        rooms: [
            (name: "a", outline: [(0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (0.0, 3.0)]),
            (name: "b", outline: [(3.0, 0.0), (8.0, 0.0), (8.0, 3.0), (3.0, 3.0)]),
        ],
        furniture: [(type: "SideTable", position: (7.0, 0.0, 1.5))],
        agent: (position: (1.5, 1.5)),
    )"#;
    let p = problems(text);
    assert!(
        p.contains(r#"furniture[0] "SideTable_1": receptacle cannot be reached"#),
        "{p}"
    );
    // Enough digits to see how far beyond the limit it is.
    assert!(p.contains("m away (limit 1.500 m)"), "{p}");
    // The same two rooms with a doorway between them pass.
    let open = text.replace(
        "furniture:",
        "doorways: [(at: (3.0, 1.5))],\n        furniture:",
    );
    common::scene(&open);
}

#[test]
fn states_a_type_cannot_have_are_refused() {
    let p = problems(&room(
        "",
        r#"(type: "Apple", position: (1.0, 0.0, 1.0), dirty: true, on: true)"#,
    ));
    assert!(
        p.contains("'dirty' is set but Apple cannot be dirty"),
        "{p}"
    );
    assert!(p.contains("'on' is set but Apple cannot be on"), "{p}");
}

#[test]
fn duplicate_ids_are_refused() {
    let p = problems(&room(
        "",
        r#"(type: "Apple", id: "Fruit", position: (1.0, 0.0, 1.0)), (type: "Tomato", id: "Fruit", position: (2.0, 0.0, 1.0))"#,
    ));
    assert!(p.contains(r#"id "Fruit" is used twice"#), "{p}");
}

#[test]
fn ids_count_per_type_and_skip_explicit_ones() {
    let scene = common::scene(&room(
        "",
        r#"(type: "Apple", position: (1.0, 0.0, 1.0)), (type: "Apple", id: "Apple_2", position: (2.0, 0.0, 1.0)),
           (type: "Apple", position: (2.5, 0.0, 2.5))"#,
    ));
    let ids: Vec<&str> = scene.entities.iter().map(|e| e.id.as_str()).collect();
    assert_eq!(ids, ["Apple_1", "Apple_2", "Apple_3"]);
}

#[test]
fn asset_paths_must_stay_in_the_assets_folder() {
    for (asset, expected) in [
        ("../secrets.urdf", "must stay inside the assets folder"),
        ("/etc/passwd", "must be a path relative"),
        ("urdf/missing.urdf", "not found"),
        ("catalogue.ron", "not a .urdf file"),
    ] {
        let p = problems(&room(
            &format!(r#"(type: "SideTable", position: (0.5, 0.0, 0.5), asset: "{asset}")"#),
            "",
        ));
        assert!(p.contains(expected), "{asset}: {p}");
    }
}

#[test]
fn doorways_must_lie_on_a_wall() {
    let p = problems(&room("", "").replace(
        "furniture:",
        "doorways: [(at: (1.5, 1.5))],\n    furniture:",
    ));
    assert!(p.contains("doorways[0]: does not lie on any wall"), "{p}");
}

#[test]
fn self_intersecting_outlines_are_refused() {
    let text = room("", "").replace(
        "(0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (0.0, 3.0)",
        "(0.0, 0.0), (3.0, 3.0), (3.0, 0.0), (0.0, 3.0)",
    );
    let p = problems(&text);
    assert!(
        p.contains(r#"rooms[0] "test": outline crosses itself"#),
        "{p}"
    );
}

#[test]
fn empty_truncated_binary_and_deeply_nested_inputs_are_errors_not_panics() {
    assert!(problems("").contains("empty file"));
    let valid = room(
        r#"(type: "SideTable", position: (0.5, 0.0, 0.5))"#,
        r#"(type: "Apple", position: (0.5, 0.6, 0.5))"#,
    );
    for cut in (0..valid.len()).step_by(7) {
        assert!(
            load(&valid[..cut]).is_err(),
            "truncated at {cut} should fail"
        );
    }
    let nested = format!(
        "Scene(version: 1, room_type: Kitchen, rooms: {}{}",
        "[".repeat(10_000),
        "]".repeat(10_000)
    );
    assert!(load(&nested).is_err());
    let dir = std::env::temp_dir().join(format!("hearth-binary-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bin = dir.join("binary.ron");
    std::fs::write(&bin, [0xff, 0xfe, 0x00, 0x81, 0x9f]).unwrap();
    let err = sim::load_scene(&bin, &sim::LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("not a text file"), "{err}");
}

#[test]
fn random_byte_mutations_never_panic() {
    let valid = room(
        r#"(type: "CounterTop", position: (1.5, 0.85, 2.7), size_m: (2.0, 0.05, 0.6))"#,
        r#"(type: "Mug", position: (1.5, 0.9, 2.7))"#,
    );
    let mut rng = sim::rng::Rng::new(42);
    let alphabet = b"()[]{},:.-+0123456789eE\"aZ_ \n/NaNinf";
    for _ in 0..2000 {
        let mut bytes = valid.clone().into_bytes();
        for _ in 0..1 + rng.below(4) {
            let at = rng.below(bytes.len());
            match rng.below(3) {
                0 => bytes[at] = alphabet[rng.below(alphabet.len())],
                1 => {
                    bytes.remove(at);
                }
                _ => bytes.insert(at, alphabet[rng.below(alphabet.len())]),
            }
        }
        if let Ok(text) = String::from_utf8(bytes) {
            let _ = load(&text);
        }
    }
}

#[test]
fn regression_an_object_sunk_into_a_counter_was_reported_backwards_without_the_depth() {
    let p = problems(&room(
        r#"(type: "CounterTop", position: (1.5, 0.85, 2.6), size_m: (1.2, 0.05, 0.6))"#,
        r#"(type: "Candle", position: (1.5, 0.885, 2.6))"#,
    ));
    assert!(
        p.contains(r#"objects[0] "Candle_1": sinks 1.5 cm into CounterTop_1"#)
            && p.contains("set its y to 0.900"),
        "{p}"
    );
}

#[test]
fn regression_an_angle_out_of_range_was_called_a_coordinate() {
    let p = problems(&room(
        r#"(type: "SideTable", position: (0.5, 0.0, 0.5), rotation_deg: 900.0)"#,
        "",
    ));
    assert!(
        p.contains("rotation_deg 900° is outside [-360°, 360°]") && !p.contains("coordinates"),
        "{p}"
    );
}

#[test]
fn regression_a_truncated_file_was_reported_as_an_unknown_field() {
    let text = room("", r#"(type: "Apple", position: (1.0, 0.0, 1.0))"#);
    let cut = &text[..text.find("agent").unwrap() + 1];
    let p = problems(cut);
    assert!(
        p.contains("the file ends before the scene does") && p.contains("truncated"),
        "{p}"
    );
}

#[test]
fn regression_a_quoted_room_type_said_only_expected_identifier() {
    let p = problems(&room("", "").replace("room_type: Kitchen", r#"room_type: "Bathroom""#));
    assert!(
        p.contains("room_type must be one of Kitchen, LivingRoom, Bedroom, Bathroom"),
        "{p}"
    );
}

#[test]
fn regression_a_missing_field_named_a_rust_struct_instead_of_the_item() {
    let p = problems(&room(
        "",
        r#"(type: "Apple", position: (1.0, 0.0, 1.0)), (type: "Mug")"#,
    ));
    assert!(p.contains("objects[1]: missing field `position`"), "{p}");
    assert!(!p.contains("ItemDesc"), "{p}");
}

/// The section of scenes/README.md under `heading`, up to the next `## `.
fn readme_section(heading: &str) -> String {
    let text = std::fs::read_to_string(common::repo().join("scenes/README.md")).unwrap();
    let start = text
        .find(heading)
        .unwrap_or_else(|| panic!("{heading} not in the README"));
    let rest = &text[start + heading.len()..];
    rest[..rest.find("\n## ").unwrap_or(rest.len())].to_string()
}

#[test]
fn the_readme_furniture_heights_are_the_models_inner_floors_and_shelves() {
    let table = readme_section("## Where things rest: furniture heights");
    let rows: Vec<&str> = table
        .lines()
        .filter(|l| l.starts_with("| ") && l.contains("urdf/"))
        .collect();
    assert_eq!(rows.len(), 5, "{table}");
    // Each type alone against the north wall of the test room, at its catalogue size.
    for row in rows {
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let type_name = cells[1];
        let scene = common::load(&common::room(
            &format!("(type: \"{type_name}\", position: (1.5, 0.0, 2.6), rotation_deg: 180.0)"),
            "",
        ))
        .unwrap_or_else(|e| panic!("{type_name}: {e}"));
        let e = &scene.entities[0];
        let mut tops: Vec<f32> = e
            .surfaces_at(&e.pose, 0.0)
            .iter()
            .map(|b| b.top())
            .collect();
        tops.sort_by(f32::total_cmp);
        let documented: Vec<f32> = cells[6]
            .trim_end_matches(" m")
            .split([';', ','])
            .map(|v| v.trim().parse().unwrap())
            .collect();
        assert_eq!(tops.len(), documented.len(), "{type_name}: {tops:?}");
        for (t, d) in tops.iter().zip(&documented) {
            assert!(
                (t - d).abs() < 0.006,
                "{type_name}: surfaces {tops:?}, README {documented:?}"
            );
        }
    }
}

#[test]
fn the_readme_worked_example_passes_scene_check_tasks_as_written() {
    let section = readme_section("## A new room from nothing to `check --tasks`");
    let ron = section
        .split("```ron\n")
        .nth(1)
        .and_then(|r| r.split("```").next())
        .unwrap();
    let dir = common::temp_dir("worked-example");
    std::fs::create_dir_all(dir.join("my_scenes")).unwrap();
    std::fs::write(dir.join("my_scenes/small_bath.ron"), ron).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hearth"))
        .current_dir(&dir)
        .args(["scene", "check", "--tasks", "my_scenes"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(
        stdout.contains("ok    my_scenes/small_bath.ron  (1 rooms, 16 objects)")
            && !stdout.contains("warning"),
        "{stdout}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
