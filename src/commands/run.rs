//! `hearth run`: the main job on the bundled scenes. Checks the scenes, generates a small
//! unseen split with the expert, evaluates the expert on it closed-loop, prints the table and
//! writes the results and one episode as a GIF.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Context;
use clap::Args;
use sim::dataset::{TrajData, replay_frames};
use sim::metrics::SplitMetrics;
use sim::output::{encode_gif, rgb_image, write_atomic};
use sim::{Env, LoadOptions, load_scene};

use sim::dataset::DatasetDir;

use super::dataset_dir::{load_scenes, splits_manifest};

#[derive(Args)]
pub struct RunArgs {
    /// Where the dataset, results.json and episode.gif go.
    #[arg(long, default_value = "hearth-run")]
    pub out: PathBuf,
    /// The split to generate and evaluate.
    #[arg(long, default_value = "valid_unseen")]
    pub split: String,
    /// Episodes to generate (the seven task types in turn).
    #[arg(long, default_value_t = 70)]
    pub episodes: u64,
    /// Worker threads. Default: one per core.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Your own scenes: a splits manifest, a folder with a splits.ron, or a folder of scene
    /// files (one split, `all`: pass `--split all`). Default: the bundled scenes.
    #[arg(long)]
    pub scenes: Option<PathBuf>,
}

pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    // 1. The scenes load and pass every check.
    let splits = splits_manifest(args.scenes.as_deref())?;
    let files = super::scene_files(&[splits.dir.clone()])?;
    for f in &files {
        load_scene(f, &LoadOptions::default())?;
    }
    println!(
        "checked {} scene files in {} and the splits manifest",
        files.len(),
        splits.dir.display()
    );
    let episode_args = || super::EpisodeArgs {
        scenes: args.scenes.clone(),
        ..super::EpisodeArgs::default()
    };
    // 2. Expert demonstrations of an unseen split.
    let data = args.out.join("data");
    let made = super::generate::run(super::generate::GenArgs {
        split: args.split.clone(),
        episodes: args.episodes,
        out: data.clone(),
        jobs: args.jobs,
        shard: "0/1".parse().map_err(anyhow::Error::msg)?,
        frames: false,
        labels: false,
        surround: false,
        seed: 0,
        annotations: 3,
        allow_fewer: false,
        env: episode_args(),
    })?;
    if made != ExitCode::SUCCESS {
        return Ok(made);
    }
    // 3. The expert, closed-loop, under ALFRED's limits.
    let results = args.out.join("results.json");
    super::eval::run(super::eval::EvalArgs {
        out: Some(results.clone()),
        jobs: args.jobs,
        ..super::eval::EvalArgs::defaults(
            super::eval::AgentKind::Expert,
            data.clone(),
            args.split.clone(),
            episode_args(),
        )
    })?;
    // 4. The random agent and the shipped MCR-Agent on the same episodes (whole episodes, the
    //    first annotation), and the three side by side.
    let expert: SplitMetrics = serde_json::from_str(&std::fs::read_to_string(&results)?)?;
    let mut rows = vec![expert];
    for (kind, file) in [
        (super::eval::AgentKind::Random, "results_random.json"),
        (super::eval::AgentKind::Mcr, "results_mcr.json"),
    ] {
        let eval_args = super::eval::EvalArgs {
            out: Some(args.out.join(file)),
            jobs: args.jobs,
            no_subgoals: true,
            annotations: Some(super::eval::Annotations::First),
            ..super::eval::EvalArgs::defaults(kind, data.clone(), args.split.clone(), episode_args())
        };
        let factory = super::eval::factory(&eval_args)?;
        rows.push(super::eval::evaluate(&eval_args, factory.as_ref())?);
    }
    print_agents(&rows);
    // 5. One episode to look at.
    let gif = args.out.join("episode.gif");
    let first = DatasetDir::new(&data)
        .episodes(&args.split)?
        .into_iter()
        .next()
        .context("no episode was generated")?;
    let traj = TrajData::load(&first)?;
    let (_, scene) =
        load_scenes(&splits, std::slice::from_ref(&traj.scene.hearth_scene))?.remove(0);
    let mut config = sim::EnvConfig::default();
    config.render.renderer = sim::render::RendererKind::Cpu;
    config.render.on_demand = true;
    let mut env = Env::new(config, Arc::clone(&scene), 0)?;
    let frames = replay_frames(&mut env, scene, &traj)?;
    let images: Vec<_> = frames.iter().map(rgb_image).collect();
    write_atomic(&gif, &encode_gif(&images, 30)?)?;
    let goal = traj
        .turk_annotations
        .anns
        .first()
        .map(|a| a.task_desc.as_str())
        .unwrap_or("");
    println!(
        "wrote {} ({} frames): \"{goal}\"",
        gif.display(),
        images.len()
    );
    Ok(if rows[0].sr == 100.0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// The agents' overall scores, one row each.
fn print_agents(rows: &[SplitMetrics]) {
    println!();
    println!(
        "{:<20} {:>8} {:>7} {:>7} {:>7} {:>7}",
        "agent", "episodes", "SR", "GC", "PLWSR", "PLWGC"
    );
    for m in rows {
        println!(
            "{:<20} {:>8} {:>7.2} {:>7.2} {:>7.2} {:>7.2}",
            m.agent, m.episodes, m.sr, m.gc, m.plwsr, m.plwgc
        );
    }
}
