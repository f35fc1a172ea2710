//! Navigation steps per second, physics and metadata only (no rendering).
//!
//! `cargo bench --bench step`; criterion prints the time per step and, through its element
//! throughput, steps per second.

use std::path::Path;
use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sim::render::RenderConfig;
use sim::{Action, Env, EnvConfig, LoadOptions};

fn bench_navigation(c: &mut Criterion) {
    let mut group = c.benchmark_group("navigation");
    group.throughput(Throughput::Elements(1));
    for name in ["kitchen_1", "living_room_1"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/{name}.ron"));
        let scene =
            Arc::new(sim::load_scene(&path, &LoadOptions::default()).expect("bundled scene"));
        let physics_only = EnvConfig {
            render: RenderConfig {
                enabled: false,
                ..Default::default()
            },
            ..Default::default()
        };
        let mut env = Env::new(physics_only, scene.clone(), 0).expect("env");
        // A loop of moves and turns that keeps the agent inside the free floor: some moves
        // succeed, some are blocked, as in a real episode.
        let cycle = [
            Action::MoveAhead,
            Action::MoveAhead,
            Action::RotateRight,
            Action::MoveAhead,
            Action::LookDown,
            Action::LookUp,
            Action::RotateLeft,
            Action::MoveBack,
        ];
        let mut i = 0;
        group.bench_function(format!("step/{name}"), |b| {
            b.iter(|| {
                let r = env.step(&cycle[i % cycle.len()]);
                i += 1;
                r.success
            })
        });
        group.bench_function(format!("reset/{name}"), |b| {
            b.iter(|| env.reset(scene.clone(), 0).step)
        });
        group.bench_function(format!("load/{name}"), |b| {
            b.iter(|| {
                sim::load_scene(&path, &LoadOptions::default())
                    .unwrap()
                    .entities
                    .len()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_navigation);
criterion_main!(benches);
