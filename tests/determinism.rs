//! Same inputs, same bits: within a process and across processes.

mod common;

use sim::{Action, Env, EnvConfig};

const ACTIONS: &str = "MoveAhead,RotateLeft,MoveAhead,MoveAhead,LookDown,RotateRight,MoveAhead,MoveLeft,Teleport:3.0:2.0:90:0,MoveAhead,Done";

fn run_once(path: &std::path::Path) -> String {
    let scene = std::sync::Arc::new(sim::load_scene(path, &sim::LoadOptions::default()).unwrap());
    let mut env = Env::new(EnvConfig::default(), scene, 3).unwrap();
    let mut out = serde_json::to_string(&env.metadata()).unwrap();
    for a in Action::parse_list(ACTIONS).unwrap() {
        out.push_str(&serde_json::to_string(&env.step(&a)).unwrap());
    }
    out
}

#[test]
fn two_runs_in_one_process_are_identical() {
    let path = common::repo().join("scenes/kitchen_1.ron");
    assert_eq!(run_once(&path), run_once(&path));
}

#[test]
fn two_processes_print_identical_bytes() {
    let scene = common::repo().join("scenes/kitchen_1.ron");
    let run = || {
        let out = common::hearth()
            .arg("play")
            .arg(&scene)
            .args(["--actions", ACTIONS, "--json"])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        out.stdout
    };
    let (a, b) = (run(), run());
    assert!(!a.is_empty());
    assert_eq!(a, b);
}

#[test]
fn settled_poses_do_not_depend_on_load_order() {
    let path = common::repo().join("scenes/living_room_1.ron");
    let options = sim::LoadOptions::default();
    let first = sim::load_scene(&path, &options).unwrap();
    let _other = sim::load_scene(&common::repo().join("scenes/kitchen_1.ron"), &options).unwrap();
    let second = sim::load_scene(&path, &options).unwrap();
    let bits = |s: &sim::Scene| -> Vec<u32> {
        s.entities
            .iter()
            .flat_map(|e| {
                e.pose
                    .position
                    .to_array()
                    .into_iter()
                    .chain([e.pose.yaw_deg])
            })
            .map(f32::to_bits)
            .collect()
    };
    assert_eq!(bits(&first), bits(&second));
}
