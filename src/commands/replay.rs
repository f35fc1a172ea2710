//! `hearth replay`: re-execute an episode's low-level actions from its initial state and check
//! that every action succeeds, the goal is met and the final state is bit for bit the recorded one.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use clap::Args;
use sim::Env;
use sim::dataset::{TrajData, replay};

use super::dataset_dir::{dataset_root_of, load_dataset_scenes};

#[derive(Args)]
pub struct ReplayArgs {
    /// The episode's traj_data.json.
    pub traj_data: PathBuf,
    /// Also draw every frame (RGB, depth, instances) and print their digest.
    #[arg(long)]
    pub frames: bool,
    /// CPU rasterizer threads (0: one per core); results do not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Renderer backend: auto, gpu or cpu.
    #[arg(long, default_value = "cpu")]
    pub renderer: sim::render::RendererKind,
    /// The scenes the dataset was made from: a splits manifest, a folder with a splits.ron, or a
    /// folder of scene files (one split, `all`). Default: the bundled scenes/splits.ron.
    #[arg(long)]
    pub scenes: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: ReplayArgs) -> anyhow::Result<ExitCode> {
    let traj = TrajData::load(&args.traj_data)?;
    let (_, scene) = load_dataset_scenes(
        dataset_root_of(&args.traj_data).as_deref(),
        &traj.hearth.split,
        args.scenes.as_deref(),
        std::slice::from_ref(&traj.scene.hearth_scene),
    )?
    .remove(0);
    let mut config = sim::EnvConfig::default();
    config.render.renderer = args.renderer;
    config.render.threads = args.threads;
    config.render.on_demand = true;
    let mut env = Env::new(config, Arc::clone(&scene), 0)?;
    let report = replay(&mut env, scene, &traj, args.frames)?;
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        println!("{}: {} actions replayed", report.task_id, report.actions);
        match &report.first_failure {
            None => println!("  every action succeeded"),
            Some((k, why)) => println!("  action {k} failed: {why}"),
        }
        println!(
            "  goal conditions {}/{}{}",
            report.goal.met,
            report.goal.total,
            if report.goal.success {
                " (success)"
            } else {
                ""
            }
        );
        match &report.recorded_digest {
            Some(d) if *d == report.state_digest => {
                println!("  final state {} = recorded", report.state_digest)
            }
            Some(d) => println!(
                "  final state {} differs from the recorded {d}",
                report.state_digest
            ),
            None => println!(
                "  final state {} (the file records none)",
                report.state_digest
            ),
        }
        if let Some(f) = &report.frames_digest {
            println!("  frames digest {f}");
        }
    }
    Ok(if report.verified() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
