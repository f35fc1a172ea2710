//! The scene generator: every seed gives a scene that passes `scene check`, deterministically.

mod common;

use sim::LoadOptions;
use sim::generate::generate;
use sim::scene::RoomType;

const ROOMS: [RoomType; 4] = [
    RoomType::Kitchen,
    RoomType::LivingRoom,
    RoomType::Bedroom,
    RoomType::Bathroom,
];

#[test]
fn two_hundred_seeds_per_room_type_all_pass_scene_check() {
    let options = LoadOptions::default();
    for room in ROOMS {
        let mut objects = Vec::new();
        for seed in 0..200 {
            let (_, scene) = generate(room, seed, &options)
                .unwrap_or_else(|e| panic!("{room:?} seed {seed}:\n{e}"));
            assert_eq!(scene.room_type, room);
            objects.push(scene.entities.len());
        }
        let (lo, hi) = (objects.iter().min().unwrap(), objects.iter().max().unwrap());
        assert!(*lo >= 25 && *hi <= 90, "{room:?}: {lo}..{hi} objects");
    }
}

#[test]
fn the_same_seed_gives_the_same_bytes_and_others_differ() {
    let options = LoadOptions::default();
    for room in ROOMS {
        let (a, _) = generate(room, 7, &options).unwrap();
        let (b, _) = generate(room, 7, &options).unwrap();
        let (c, _) = generate(room, 8, &options).unwrap();
        assert_eq!(a, b, "{room:?}");
        assert_ne!(a, c, "{room:?}");
    }
}

#[test]
fn generated_scenes_hold_what_their_room_types_tasks_need() {
    let options = LoadOptions::default();
    let needs: [(RoomType, &[&str]); 4] = [
        (
            RoomType::Kitchen,
            &[
                "Fridge",
                "Microwave",
                "SinkBasin",
                "Faucet",
                "StoveBurner",
                "StoveKnob",
                "CounterTop",
                "Knife",
                "Apple",
                "Mug",
                "Pan",
            ],
        ),
        (
            RoomType::LivingRoom,
            &["Sofa", "CoffeeTable", "FloorLamp", "Box", "RemoteControl"],
        ),
        (
            RoomType::Bedroom,
            &["Bed", "Dresser", "SideTable", "Laptop", "CD"],
        ),
        (
            RoomType::Bathroom,
            &["Toilet", "SinkBasin", "Faucet", "SoapBar", "ToiletPaper"],
        ),
    ];
    for (room, types) in needs {
        for seed in 0..20 {
            let (_, scene) = generate(room, seed, &options).unwrap();
            for t in types {
                assert!(
                    scene
                        .entities
                        .iter()
                        .any(|e| scene.catalogue.get(e.type_index).name == *t),
                    "{room:?} seed {seed} lacks {t}"
                );
            }
        }
    }
}

#[test]
fn scene_generate_writes_a_file_that_scene_check_passes() {
    let out = std::env::temp_dir().join(format!("hearth-gen-{}.ron", std::process::id()));
    let made = common::hearth()
        .args([
            "scene", "generate", "--room", "bedroom", "--seed", "3", "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
    let check = common::hearth()
        .args(["scene", "check"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
    let bad = common::hearth()
        .args(["scene", "generate", "--room", "garage", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown room type"));
}

#[test]
fn about_a_third_of_kitchens_and_living_rooms_are_l_shaped_and_pass_scene_check() {
    let options = LoadOptions::default();
    for room in [RoomType::Kitchen, RoomType::LivingRoom, RoomType::Bedroom] {
        let mut l_shaped = 0;
        for seed in 0..60 {
            let (text, scene) = generate(room, seed, &options).unwrap();
            let file = sim::load::parse_scene_file_str(&text, "gen.ron").unwrap();
            if file.rooms[0].outline.len() == 6 {
                l_shaped += 1;
                assert!(text.contains("L-shaped"), "{room:?} {seed}");
                // Walls follow the inner corner too: more than the four of a rectangle.
                assert!(
                    scene.walls.len() >= 6,
                    "{room:?} {seed}: {} walls",
                    scene.walls.len()
                );
            }
        }
        assert!(
            (8..=35).contains(&l_shaped),
            "{room:?}: {l_shaped} of 60 L-shaped"
        );
    }
}
