//! Frames per second at 300 x 300 with all three buffers (RGB, depth, instances), for 1 view
//! (egocentric) and 5 views (plus MCR-Agent's surround views), on each backend available.
//!
//! `cargo bench --bench render`. The GPU rows need an adapter (a GPU, or lavapipe with
//! `WGPU_BACKEND=vulkan`); without one they are skipped with a note.

use std::path::Path;
use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sim::render::{Camera, MeshLibrary, RenderConfig, Renderer, RendererKind, extract};
use sim::{Env, EnvConfig, LoadOptions};

fn bench_render(c: &mut Criterion) {
    for name in ["kitchen_1", "living_room_1"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/{name}.ron"));
        let scene =
            Arc::new(sim::load_scene(&path, &LoadOptions::default()).expect("bundled scene"));
        let env = Env::new(
            EnvConfig {
                render: RenderConfig {
                    enabled: false,
                    ..Default::default()
                },
                ..Default::default()
            },
            scene.clone(),
            0,
        )
        .expect("env");
        let metadata = env.metadata();
        let meshes = MeshLibrary::new(&scene);
        let frame_scene = extract(&scene, &scene.entities, &meshes, &metadata);
        let camera = Camera {
            position: metadata.agent.camera_position,
            yaw_deg: metadata.agent.rotation_deg,
            horizon_deg: metadata.agent.horizon_deg,
            fov_deg: 90.0,
            width: 300,
            height: 300,
        };
        let five = [
            camera,
            camera.turned(-90.0, 0.0),
            camera.turned(90.0, 0.0),
            camera.turned(0.0, -15.0),
            camera.turned(0.0, 15.0),
        ];
        for kind in [RendererKind::Cpu, RendererKind::Gpu] {
            let config = RenderConfig {
                renderer: kind,
                ..Default::default()
            };
            let Ok(mut renderer) = Renderer::new(&config) else {
                eprintln!("no {kind:?} backend here: skipped");
                continue;
            };
            let mut group = c.benchmark_group(format!("render/{name}/{}", renderer.describe()));
            for views in [1usize, 5] {
                group.throughput(Throughput::Elements(views as u64));
                let mut frames = Vec::new();
                group.bench_function(format!("{views}_views"), |b| {
                    b.iter(|| {
                        frames = renderer
                            .render(
                                &frame_scene,
                                &meshes,
                                &five[..views],
                                std::mem::take(&mut frames),
                            )
                            .expect("render");
                        frames.len()
                    })
                });
            }
            group.finish();
        }
    }
}

criterion_group!(benches, bench_render);
criterion_main!(benches);
