//! `hearth run`: the main job on the bundled scenes. At this stage: load and validate every
//! scene, then walk the agent from its start to face every receptacle in turn, along shortest
//! paths on the reachable grid, and report what happened.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use clap::Args;
use glam::{Vec2, Vec3};
use serde::Serialize;
use sim::{Action, Env, EnvConfig, LoadOptions, load_scene};

#[derive(Args)]
pub struct RunArgs {
    /// Scene files or folders. Default: the bundled `scenes/` folder.
    pub paths: Vec<PathBuf>,
    /// Also write the results as JSON to this file.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// One scene's tour.
#[derive(Serialize)]
struct TourResult {
    scene: String,
    objects: usize,
    reachable_positions: usize,
    receptacles: usize,
    receptacles_visited: usize,
    actions: usize,
    failed_actions: usize,
    walked_m: f32,
    steps_per_s: f64,
}

pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let paths = if args.paths.is_empty() {
        vec![super::bundled_scenes_dir()]
    } else {
        args.paths
    };
    let files = super::scene_files(&paths)?;
    if files.is_empty() {
        anyhow::bail!("no scene files found in {paths:?}");
    }
    let options = LoadOptions::default();
    let mut results = Vec::new();
    for file in &files {
        let scene = Arc::new(load_scene(file, &options)?);
        results.push(tour(scene)?);
    }
    print_table(&results);
    if let Some(out) = &args.out {
        let text = serde_json::to_string_pretty(&results)?;
        let tmp = out.with_extension("json.tmp");
        std::fs::write(&tmp, text).map_err(|e| anyhow::anyhow!("{}: {e}", tmp.display()))?;
        std::fs::rename(&tmp, out).map_err(|e| anyhow::anyhow!("{}: {e}", out.display()))?;
        println!("wrote {}", out.display());
    }
    let all_visited = results
        .iter()
        .all(|r| r.receptacles_visited == r.receptacles && r.failed_actions == 0);
    Ok(if all_visited {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

fn tour(scene: Arc<sim::Scene>) -> anyhow::Result<TourResult> {
    let config = EnvConfig::default();
    let reach = config.agent.visibility_distance_m;
    let camera_y = config.agent.camera_height_m;
    let mut env = Env::new(config, scene.clone(), 0)?;
    let targets: Vec<usize> = (0..scene.entities.len())
        .filter(|&i| scene.object_type(i).is_receptacle() && !scene.object_type(i).pickupable)
        .collect();
    let graph = env.nav_graph().clone();
    let mut result = TourResult {
        scene: scene.name.clone(),
        objects: scene.entities.len(),
        reachable_positions: graph.len(),
        receptacles: targets.len(),
        receptacles_visited: 0,
        actions: 0,
        failed_actions: 0,
        walked_m: 0.0,
        steps_per_s: 0.0,
    };
    let started = Instant::now();
    for &t in &targets {
        let bounds = scene.entities[t].bounds();
        let facing = |cell: usize, heading: usize| {
            let p = graph.position(cell);
            let camera = Vec3::new(p.x, camera_y, p.y);
            let nearest = bounds.closest_point(camera);
            if nearest.distance(camera) > reach {
                return false;
            }
            let to = Vec2::new(nearest.x - p.x, nearest.z - p.y);
            let r = (heading as f32 * 90.0).to_radians();
            to.length() < 1e-3
                || Vec2::new(r.sin(), r.cos()).dot(to.normalize())
                    >= std::f32::consts::FRAC_1_SQRT_2
        };
        let Some(plan) = graph.plan(env.agent(), facing) else {
            continue;
        };
        for action in &plan {
            let before = env.agent().position;
            let r = env.step(action);
            result.actions += 1;
            if !r.success {
                result.failed_actions += 1;
                eprintln!(
                    "{}: step {} {action} at {:?} failed: {}",
                    scene.name,
                    result.actions,
                    before,
                    r.error.unwrap_or_default()
                );
            }
            if *action == Action::MoveAhead {
                result.walked_m += (env.agent().position - before).length();
            }
        }
        result.receptacles_visited += 1;
    }
    let secs = started.elapsed().as_secs_f64();
    result.steps_per_s = if secs > 0.0 {
        result.actions as f64 / secs
    } else {
        0.0
    };
    Ok(result)
}

fn print_table(results: &[TourResult]) {
    println!(
        "{:<18} {:>7} {:>9} {:>12} {:>7} {:>6} {:>8} {:>10}",
        "scene", "objects", "reachable", "receptacles", "actions", "failed", "walked_m", "steps/s"
    );
    for r in results {
        println!(
            "{:<18} {:>7} {:>9} {:>12} {:>7} {:>6} {:>8.2} {:>10.0}",
            r.scene,
            r.objects,
            r.reachable_positions,
            format!("{}/{}", r.receptacles_visited, r.receptacles),
            r.actions,
            r.failed_actions,
            r.walked_m,
            r.steps_per_s
        );
    }
}
