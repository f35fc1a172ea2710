//! The expert planner solves sampled tasks of every type through masks alone.

mod common;

use std::sync::Arc;

use sim::expert::{ExpertConfig, solve};
use sim::rng::Rng;
use sim::task::{TaskType, candidates, sample_task};
use sim::{Env, EnvConfig, LoadOptions, load_scene};

#[test]
fn scratch_expert_over_bundled_scenes() {
    let dir = common::repo().join("scenes");
    let mut total = 0;
    let mut solved = 0;
    let t0 = std::time::Instant::now();
    let mut steps = 0;
    for name in [
        "kitchen_1",
        "kitchen_2",
        "living_room_1",
        "bedroom_1",
        "bathroom_1",
    ] {
        let scene = Arc::new(
            load_scene(&dir.join(format!("{name}.ron")), &LoadOptions::default()).unwrap(),
        );
        let mut config = EnvConfig::default();
        config.render.renderer = sim::render::RendererKind::Cpu;
        config.render.on_demand = true;
        config.random_start = true;
        let mut env = Env::new(config, scene.clone(), 0).unwrap();
        for t in TaskType::ALL {
            let n = candidates(&scene, t).len();
            for k in 0..3u64 {
                let mut rng = Rng::new(k * 7 + t as u64);
                let Some(task) = sample_task(&scene, t, &mut rng) else {
                    continue;
                };
                env.reset(scene.clone(), k);
                total += 1;
                match solve(&mut env, &task, &ExpertConfig::default()) {
                    Ok(d) => {
                        if k == 0 {
                            for a in sim::language::annotate(&d, 1, 2) {
                                eprintln!("{}\n   {}", a.task_desc, a.high_descs.join("\n   "));
                            }
                        }
                        solved += 1;
                        steps += d.actions.len();
                    }
                    Err(e) => eprintln!("{name} {t} ({n} cands) {:?}: {e}", task),
                }
            }
        }
    }
    eprintln!("solved {solved}/{total}, {steps} steps, {:?}", t0.elapsed());
}

#[test]
fn scratch_sink() {
    let dir = common::repo().join("scenes");
    let scene = Arc::new(load_scene(&dir.join("kitchen_1.ron"), &LoadOptions::default()).unwrap());
    let mut config = EnvConfig::default();
    config.render.renderer = sim::render::RendererKind::Cpu;
    let mut env = Env::new(config, scene.clone(), 0).unwrap();
    let task = sim::task::TaskParams {
        task_type: TaskType::PickAndPlaceSimple,
        object_target: "Apple".into(),
        parent_target: "SinkBasin".into(),
        mrecep_target: "".into(),
        toggle_target: "".into(),
        object_sliced: false,
    };
    let r = solve(
        &mut env,
        &task,
        &ExpertConfig {
            max_probes: 200,
            ..Default::default()
        },
    );
    eprintln!("{:?}", r.as_ref().err());
    let b = env.entity_index("SinkBasin_1").unwrap();
    let a = env.agent();
    eprintln!("agent {:?} held {:?}", a, env.held());
    let g = env.nav_graph().clone();
    for c in 0..g.len() {
        let p = g.position(c);
        if (p - glam::Vec2::new(1.5, 3.6)).length() < 1.2 {
            for h in [0.0f32, 30.0, 45.0, 60.0] {
                let pose = sim::AgentPose {
                    position: p,
                    rotation_deg: 0.0,
                    horizon_deg: h,
                };
                let pr = env.probe(
                    pose,
                    &sim::Action::PutObject {
                        target: sim::action::Target::ObjectId("SinkBasin_1".into()),
                    },
                );
                eprintln!("{p:?} h{h} {:?} px {}", pr.outcome, pr.pixels[b]);
            }
        }
    }
}
