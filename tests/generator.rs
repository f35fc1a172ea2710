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

/// Stove knobs stood 1 cm inside the front burners, so a pot (wider than a burner) could never
/// be put on either front burner: the expert failed every "put the pot on the stove" task there.
#[test]
fn regression_stove_knobs_blocked_a_pot_on_the_front_burners() {
    let options = LoadOptions::default();
    let pot_overhang_m = 0.015;
    // A footprint's [min x, min z, max x, max z], metres.
    let extent = |corners: [glam::Vec2; 4]| {
        corners.iter().fold(
            [f32::MAX, f32::MAX, f32::MIN, f32::MIN],
            |[x0, z0, x1, z1], c| [x0.min(c.x), z0.min(c.y), x1.max(c.x), z1.max(c.y)],
        )
    };
    for seed in 0..60 {
        let (_, scene) = generate(RoomType::Kitchen, seed, &options).unwrap();
        let of = |name: &str| -> Vec<[f32; 4]> {
            (0..scene.entities.len())
                .filter(|&i| scene.object_type(i).name == name)
                .map(|i| extent(scene.entities[i].bounds().footprint()))
                .collect()
        };
        for b in of("StoveBurner") {
            let g = pot_overhang_m;
            for k in of("StoveKnob") {
                let apart =
                    k[0] >= b[2] + g || k[2] <= b[0] - g || k[1] >= b[3] + g || k[3] <= b[1] - g;
                assert!(
                    apart,
                    "kitchen seed {seed}: knob {k:?} within {g} m of burner {b:?}"
                );
            }
        }
    }
}
