//! Bounded memory: many episodes in one process do not grow it.

mod common;

use std::sync::Arc;

use sim::splits::Splits;
use sim::{Action, Env, EnvConfig, LoadOptions};

/// Resident set size of this process, bytes (Linux).
fn resident_bytes() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096)
}

#[test]
fn ten_thousand_reset_and_step_cycles_across_scenes_keep_resident_memory_flat() {
    if resident_bytes().is_none() {
        eprintln!("skipped: no /proc/self/statm on this system");
        return;
    }
    let splits = Splits::load(&common::repo().join("scenes/splits.ron")).unwrap();
    let scenes: Vec<_> = splits
        .scenes("valid_unseen")
        .iter()
        .map(|r| Arc::new(splits.load_scene(r, &LoadOptions::default()).unwrap()))
        .collect();
    let mut config = EnvConfig::default();
    config.render.renderer = sim::render::RendererKind::Cpu;
    config.render.threads = 1;
    config.render.on_demand = true;
    config.random_start = true;
    let mut env = Env::new(config, scenes[0].clone(), 0).unwrap();
    let actions = [
        Action::MoveAhead,
        Action::RotateRight,
        Action::LookDown,
        Action::MoveAhead,
        Action::PickupObject {
            target: sim::action::Target::ObjectId("Mug_1".into()),
        },
    ];
    let cycle = |i: usize, env: &mut Env| {
        env.reset(scenes[i % scenes.len()].clone(), i as u64);
        for a in &actions {
            env.step(a);
        }
        if i.is_multiple_of(20) {
            // Now and then a frame and the surround views, so the renderer's buffers count too.
            env.frame();
            env.surround_views();
        }
    };
    for i in 0..1_000 {
        cycle(i, &mut env);
    }
    let warm = resident_bytes().unwrap();
    for i in 1_000..10_000 {
        cycle(i, &mut env);
    }
    let end = resident_bytes().unwrap();
    let growth_mib = (end as f64 - warm as f64) / (1024.0 * 1024.0);
    eprintln!(
        "resident: {:.1} MiB after 1,000 cycles, {:.1} MiB after 10,000",
        warm as f64 / 1048576.0,
        end as f64 / 1048576.0
    );
    assert!(
        growth_mib < 8.0,
        "resident memory grew {growth_mib:.1} MiB over 9,000 reset-and-step cycles"
    );
}
