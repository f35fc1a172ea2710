//! `hearth export alfred-layouts` writes ALFRED's three layout files per floor plan, numbered as
//! ALFRED's, and every pose in an openable file opens its object.

mod common;

use std::sync::Arc;

use hearth_api::npy::{NpyDtype, read_npy};
use sim::action::{Action, Target};
use sim::{AgentPose, Env, EnvConfig, LoadOptions};

#[test]
fn exported_layouts_are_numbered_as_alfreds_and_every_openable_pose_opens_its_object() {
    let scenes = common::temp_dir("alfred_layouts_scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    for f in ["kitchen_3.ron", "bathroom_1.ron"] {
        std::fs::copy(common::repo().join("scenes").join(f), scenes.join(f)).unwrap();
    }
    let out = common::temp_dir("alfred_layouts_out");
    let scenes_arg = scenes.display().to_string();
    let out_arg = out.display().to_string();
    common::hearth_ok(&[
        "export",
        "alfred-layouts",
        "--scenes",
        &scenes_arg,
        "--out",
        &out_arg,
    ]);
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "FloorPlan1-layout.npy",
            "FloorPlan1-objects.json",
            "FloorPlan1-openable.json",
            "FloorPlan401-layout.npy",
            "FloorPlan401-objects.json",
            "FloorPlan401-openable.json"
        ]
    );
    let scene =
        Arc::new(sim::load_scene(&scenes.join("kitchen_3.ron"), &LoadOptions::default()).unwrap());
    let mut env = Env::new(EnvConfig::default(), scene.clone(), 0).unwrap();
    let grid = read_npy(
        &std::fs::read(out.join("FloorPlan1-layout.npy")).unwrap(),
        "layout",
    )
    .unwrap();
    assert_eq!(grid.dtype, NpyDtype::F32);
    assert_eq!(grid.shape, [env.reachable_positions().len(), 2]);
    let objects: Vec<String> =
        serde_json::from_slice(&std::fs::read(out.join("FloorPlan1-objects.json")).unwrap())
            .unwrap();
    assert!(objects.iter().any(|t| t == "Drawer") && objects.iter().any(|t| t == "Fridge"));
    let openable: std::collections::BTreeMap<String, [f32; 4]> =
        serde_json::from_slice(&std::fs::read(out.join("FloorPlan1-openable.json")).unwrap())
            .unwrap();
    let start = env.metadata();
    let openables: Vec<_> = start.objects.iter().filter(|o| o.openable).collect();
    assert!(openable.len() >= openables.len() - 1 && !openable.is_empty());
    for o in openables {
        let id = hearth_api::thor_object_id(&o.object_type, o.position);
        let Some([x, z, rotation_deg, horizon_deg]) = openable.get(&id).copied() else {
            continue;
        };
        env.reset(scene.clone(), 0);
        env.place_agent(AgentPose {
            position: glam::Vec2::new(x, z),
            rotation_deg,
            horizon_deg,
        })
        .unwrap();
        let r = env.step(&Action::OpenObject {
            target: Target::ObjectId(o.id.to_string()),
        });
        assert!(r.success, "{id} from {x}, {z}: {:?}", r.error);
    }
}
