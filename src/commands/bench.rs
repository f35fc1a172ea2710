//! `hearth bench`: navigation steps per second with physics and rendering, as one JSON object.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use clap::Args;
use sim::{Action, Env, LoadOptions, load_scene};

#[derive(Args)]
pub struct BenchArgs {
    /// The scene file.
    #[arg(long)]
    pub scene: PathBuf,
    /// Navigation steps to time.
    #[arg(long, default_value_t = 1000)]
    pub steps: usize,
    /// Views rendered per step: 1 (egocentric) or 5 (plus MCR-Agent's four surround views).
    #[arg(long, default_value_t = 1)]
    pub views: usize,
    /// Backend: auto, gpu or cpu.
    #[arg(long, default_value = "auto")]
    pub renderer: sim::render::RendererKind,
    /// CPU rasterizer threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Frame width and height in pixels.
    #[arg(long, default_value_t = 300)]
    pub size: u32,
    /// Environment configuration (agent, physics, render), RON or JSON; the flags above override it.
    #[arg(long)]
    pub config: Option<PathBuf>,
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

pub fn run(args: BenchArgs) -> anyhow::Result<ExitCode> {
    if args.views != 1 && args.views != 5 {
        anyhow::bail!("--views must be 1 or 5, got {}", args.views);
    }
    let scene = Arc::new(load_scene(&args.scene, &LoadOptions::default())?);
    let mut config = super::env_config(args.config.as_deref())?;
    config.render.renderer = args.renderer;
    config.render.threads = args.threads;
    config.render.width = args.size;
    config.render.height = args.size;
    let mut env = Env::new(config, scene.clone(), 0)?;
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
    let mut times = Vec::with_capacity(args.steps);
    let mut succeeded = 0;
    let started = Instant::now();
    for i in 0..args.steps {
        let t0 = Instant::now();
        if env.step(&cycle[i % cycle.len()]).success {
            succeeded += 1;
        }
        if args.views == 5 {
            let _ = env.surround_views();
        }
        times.push(t0.elapsed().as_secs_f64() * 1000.0);
    }
    let total = started.elapsed().as_secs_f64();
    times.sort_by(f64::total_cmp);
    let out = serde_json::json!({
        "scene": scene.name,
        "steps": args.steps,
        "succeeded": succeeded,
        "views": args.views,
        "width": args.size,
        "height": args.size,
        "renderer": env.renderer_name(),
        "triangles": env.triangles_drawn(),
        "steps_per_s": args.steps as f64 / total,
        "frames_per_s": (args.steps * args.views) as f64 / total,
        "step_ms": {"p50": percentile(&times, 0.5), "p90": percentile(&times, 0.9), "p99": percentile(&times, 0.99)},
    });
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(ExitCode::SUCCESS)
}
