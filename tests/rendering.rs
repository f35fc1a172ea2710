//! Rendering: golden images per backend, the CPU and GPU backends agreeing, instance masks where
//! objects stand, surround views equal to really turning, visibility, and frame/GIF output.

mod common;

use std::path::Path;
use std::sync::Arc;

use sim::render::{Frame, InstanceId, RendererKind};
use sim::{Action, Env, EnvConfig};

fn env_on(path: &Path, renderer: RendererKind) -> Option<Env> {
    let scene = Arc::new(sim::load_scene(path, &sim::LoadOptions::default()).unwrap());
    let mut config = EnvConfig::default();
    config.render.renderer = renderer;
    Env::new(config, scene, 0).ok()
}

/// The GPU backend, or `None` when this machine has no adapter. CI sets `HEARTH_REQUIRE_GPU=1`
/// (after installing lavapipe), so there a missing adapter fails instead.
fn gpu_env(path: &Path) -> Option<Env> {
    let env = env_on(path, RendererKind::Gpu);
    if env.is_none() {
        assert!(
            std::env::var("HEARTH_REQUIRE_GPU").is_err(),
            "HEARTH_REQUIRE_GPU is set but no GPU adapter opened"
        );
        eprintln!("no GPU adapter here: skipping the GPU half of this test");
    }
    env
}

const POSES: [(&str, Action); 2] = [
    (
        "kitchen_1",
        Action::Teleport {
            x: 2.5,
            z: 2.5,
            rotation_deg: Some(0.0),
            horizon_deg: Some(30.0),
        },
    ),
    (
        "living_room_1",
        Action::Teleport {
            x: 2.5,
            z: 2.0,
            rotation_deg: Some(270.0),
            horizon_deg: Some(15.0),
        },
    ),
];

fn frame_at(env: &mut Env, pose: &Action) -> Frame {
    assert!(env.step(pose).success);
    env.frame().expect("rendering is on").clone()
}

fn mean_rgb_error(a: &[u8], b: &[u8]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (*x as f64 - *y as f64).abs())
        .sum::<f64>()
        / a.len() as f64
}

/// Golden images live in tests/golden/<scene>_<backend>.png. Tolerance: mean absolute RGB error
/// ≤ 1.0 (of 255) against the stored image. Source machine: a 2-core Intel Xeon CI VM, Debian 12;
/// the GPU goldens from Mesa lavapipe (llvmpipe, LLVM 15) through Vulkan (GL on llvmpipe, Mesa
/// 22.3.6, passes against them too). `UPDATE_GOLDEN=1`
/// rewrites them.
fn check_golden(name: &str, frame: &Frame) {
    let path = common::repo()
        .join("tests/golden")
        .join(format!("{name}.png"));
    let image = sim::output::rgb_image(frame);
    if std::env::var("UPDATE_GOLDEN").is_ok_and(|v| v == "1") {
        sim::output::write_png(&path, &image).unwrap();
        return;
    }
    let golden = sim::output::read_png(&path)
        .unwrap_or_else(|e| panic!("{e}: run with UPDATE_GOLDEN=1 to create it"));
    assert_eq!((golden.width, golden.height), (image.width, image.height));
    let err = mean_rgb_error(&golden.pixels, &image.pixels);
    assert!(
        err <= 1.0,
        "{name}: mean RGB error {err:.3} against the golden image"
    );
}

#[test]
fn cpu_frames_match_their_golden_images() {
    for (scene, pose) in &POSES {
        let mut env = env_on(
            &common::repo().join(format!("scenes/{scene}.ron")),
            RendererKind::Cpu,
        )
        .unwrap();
        check_golden(&format!("{scene}_cpu"), &frame_at(&mut env, pose));
    }
}

#[test]
fn gpu_frames_match_their_golden_images() {
    for (scene, pose) in &POSES {
        let Some(mut env) = gpu_env(&common::repo().join(format!("scenes/{scene}.ron"))) else {
            return;
        };
        check_golden(&format!("{scene}_gpu"), &frame_at(&mut env, pose));
    }
}

#[test]
fn cpu_and_gpu_backends_agree() {
    for (scene, pose) in &POSES {
        let path = common::repo().join(format!("scenes/{scene}.ron"));
        let Some(mut gpu) = gpu_env(&path) else {
            return;
        };
        let mut cpu = env_on(&path, RendererKind::Cpu).unwrap();
        let (a, b) = (frame_at(&mut cpu, pose), frame_at(&mut gpu, pose));
        let n = a.instance.len() as f64;
        let ids = a
            .instance
            .iter()
            .zip(&b.instance)
            .filter(|(x, y)| x == y)
            .count() as f64
            / n;
        let depth_ok = a
            .depth_m
            .iter()
            .zip(&b.depth_m)
            .zip(a.instance.iter().zip(&b.instance))
            .filter(|((da, db), (ia, ib))| ia == ib && (*da - *db).abs() > 0.01)
            .count();
        let rgb = mean_rgb_error(&a.rgb, &b.rgb);
        eprintln!(
            "{scene}: ids agree on {:.3}% of pixels, {depth_ok} depth outliers, RGB mean error {rgb:.3}",
            ids * 100.0
        );
        assert!(
            ids >= 0.995,
            "{scene}: instance ids agree on only {:.2}% of pixels",
            ids * 100.0
        );
        assert_eq!(
            depth_ok, 0,
            "{scene}: depth differs by more than 1 cm where ids agree"
        );
        assert!(rgb <= 2.0, "{scene}: RGB mean error {rgb:.2}");
    }
}

#[test]
fn a_table_in_front_of_the_agent_fills_the_middle_of_the_instance_mask() {
    // Agent at (1.5, 0.75) facing +z, looking down 30°; a side table 1 m ahead.
    let text = common::room_with_agent(
        r#"(type: "SideTable", position: (1.5, 0.0, 1.75))"#,
        r#"(type: "Apple", position: (1.5, 0.6, 1.75))"#,
        "(position: (1.5, 0.75), rotation_deg: 0.0, horizon_deg: 30.0)",
    );
    let mut env = Env::new(EnvConfig::default(), common::scene(&text), 0).unwrap();
    let m = env.step(&Action::Done).metadata;
    let frame = env.frame().unwrap();
    let at = |x: u32, y: u32| frame.instance[(y * frame.width + x) as usize];
    let table = InstanceId::entity(0);
    let apple = InstanceId::entity(1);
    assert_eq!(at(150, 200), table, "the table's top below the centre");
    assert!(
        (165..195).any(|y| at(150, y) == apple),
        "the apple on it, just below the centre"
    );
    assert_eq!(
        at(150, 5),
        InstanceId::structure(1 + 2),
        "the far wall at the top"
    );
    let visible: Vec<_> = m
        .objects
        .iter()
        .filter(|o| o.visible == Some(true))
        .map(|o| o.id.as_str())
        .collect();
    assert_eq!(visible, ["SideTable_1", "Apple_1"]);
    // Turned around, neither is in view.
    env.step(&Action::RotateLeft);
    let m = env.step(&Action::RotateLeft).metadata;
    assert!(m.objects.iter().all(|o| o.visible == Some(false)));
}

#[test]
fn objects_beyond_the_visibility_distance_are_not_visible() {
    let text = common::room_with_agent(
        r#"(type: "SideTable", position: (1.5, 0.0, 2.6))"#,
        "",
        "(position: (1.5, 0.25), rotation_deg: 0.0, horizon_deg: 0.0)",
    );
    let mut env = Env::new(EnvConfig::default(), common::scene(&text), 0).unwrap();
    let m = env.step(&Action::Done).metadata;
    let frame = env.frame().unwrap();
    assert!(frame.entity_pixel_counts(1)[0] >= 10, "in the picture");
    assert_eq!(m.objects[0].visible, Some(false), "but 2 m away");
}

#[test]
fn surround_views_equal_frames_taken_after_really_turning() {
    let path = common::repo().join("scenes/kitchen_1.ron");
    let mut env = env_on(&path, RendererKind::Cpu).unwrap();
    env.step(&Action::Teleport {
        x: 2.5,
        z: 2.0,
        rotation_deg: Some(90.0),
        horizon_deg: Some(15.0),
    });
    let before = env.metadata();
    let views = env.surround_views();
    assert_eq!(views.len(), 4);
    assert_eq!(env.metadata(), before, "surround views change no state");
    for (i, turn) in [
        Action::RotateLeft,
        Action::RotateRight,
        Action::LookUp,
        Action::LookDown,
    ]
    .into_iter()
    .enumerate()
    {
        let mut other = env_on(&path, RendererKind::Cpu).unwrap();
        other.step(&Action::Teleport {
            x: 2.5,
            z: 2.0,
            rotation_deg: Some(90.0),
            horizon_deg: Some(15.0),
        });
        other.step(&turn);
        let real = other.frame().unwrap();
        assert_eq!(real.instance, views[i].instance, "{turn:?}");
        assert_eq!(real.rgb, views[i].rgb, "{turn:?}");
    }
}

#[test]
fn cpu_frames_do_not_depend_on_the_thread_count() {
    let path = common::repo().join("scenes/living_room_1.ron");
    let frames: Vec<Frame> = [1, 2, 3]
        .into_iter()
        .map(|threads| {
            let scene = Arc::new(sim::load_scene(&path, &sim::LoadOptions::default()).unwrap());
            let mut config = EnvConfig::default();
            config.render.renderer = RendererKind::Cpu;
            config.render.threads = threads;
            let mut env = Env::new(config, scene, 0).unwrap();
            env.step(&Action::MoveAhead);
            env.frame().unwrap().clone()
        })
        .collect();
    assert_eq!(frames[0], frames[1]);
    assert_eq!(frames[0], frames[2]);
    assert_eq!(
        frames[0]
            .depth_m
            .iter()
            .map(|d| d.to_bits())
            .collect::<Vec<_>>(),
        frames[2]
            .depth_m
            .iter()
            .map(|d| d.to_bits())
            .collect::<Vec<_>>()
    );
}

#[test]
fn an_open_fridge_and_a_lit_lamp_look_different() {
    let base = |fridge: &str, lamp: &str| {
        common::room_with_agent(
            &format!(
                r#"(type: "Fridge", position: (1.0, 0.0, 2.6), rotation_deg: 180.0{fridge}), (type: "FloorLamp", position: (2.5, 0.0, 2.6){lamp})"#
            ),
            "",
            "(position: (1.5, 1.0), rotation_deg: 0.0, horizon_deg: 0.0)",
        )
    };
    let render = |text: String| {
        let mut env = Env::new(EnvConfig::default(), common::scene(&text), 0).unwrap();
        env.step(&Action::Done);
        env.frame().unwrap().clone()
    };
    let closed = render(base("", ""));
    let open = render(base(", open: true", ""));
    let lit = render(base("", ", on: true"));
    assert!(
        mean_rgb_error(&closed.rgb, &open.rgb) > 0.5,
        "the open door shows"
    );
    let brightness = |f: &Frame| f.rgb.iter().map(|&v| v as u64).sum::<u64>();
    assert!(
        brightness(&lit) > brightness(&closed),
        "a lamp that is on brightens the room"
    );
}

#[test]
fn scene_render_and_play_write_pictures() {
    let out = std::env::temp_dir().join(format!("hearth-render-{}", std::process::id()));
    let scene = common::repo().join("scenes/kitchen_1.ron");
    let status = common::hearth()
        .args(["scene", "render"])
        .arg(&scene)
        .args([
            "--renderer",
            "cpu",
            "--map",
            "--pose",
            "2.5,2.5,0,30",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    for name in ["rgb.png", "depth.png", "instances.png", "map.png"] {
        let img = sim::output::read_png(&out.join(name)).unwrap();
        assert!(img.width >= 300, "{name}");
    }
    let gif = out.join("episode.gif");
    let frames = out.join("frames");
    let status = common::hearth()
        .arg("play")
        .arg(&scene)
        .args([
            "--renderer",
            "cpu",
            "--actions",
            "MoveAhead,RotateLeft,MoveAhead",
            "--frames",
        ])
        .arg(&frames)
        .arg("--gif")
        .arg(&gif)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    assert!(frames.join("frame_0003.png").is_file());
    let bytes = std::fs::read(&gif).unwrap();
    assert!(bytes.starts_with(b"GIF89a"), "an animated GIF");
}
