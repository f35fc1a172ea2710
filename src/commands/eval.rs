//! `hearth eval`: run an agent closed-loop on a dataset split and score it with ALFRED's metrics.

use std::collections::HashMap;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context;
use clap::{Args, ValueEnum};
use rayon::prelude::*;
use sim::agent::{Agent, ExpertAgent, RandomAgent};
use sim::dataset::TrajData;
use sim::evaluation::{EvalLimits, run_episode, run_subgoal};
use sim::metrics::{EpisodeOutcome, SplitMetrics};
use sim::output::{encode_gif, rgb_image, write_atomic, write_png};
use sim::{Env, Scene};

use super::dataset_dir::{load_scenes, markers, progress, splits_manifest};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum AgentKind {
    /// Replays the expert's demonstration (privileged: masks from the instance buffer).
    Expert,
    /// Uniformly random actions and masks.
    Random,
}

#[derive(Args)]
pub struct EvalArgs {
    /// Which agent to run.
    #[arg(long, value_enum)]
    pub agent: AgentKind,
    /// The dataset folder `hearth gen` wrote.
    #[arg(long)]
    pub data: PathBuf,
    /// The split to evaluate.
    #[arg(long)]
    pub split: String,
    /// Write the results (JSON) here. Finished episodes are kept in `<out>.parts/` until the
    /// results are written, so a killed run resumes where it stopped.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write each episode's frames as DIR/<task_id>/NNNN.png and DIR/<task_id>.gif.
    #[arg(long)]
    pub save_frames: Option<PathBuf>,
    /// Evaluate only the first N episodes.
    #[arg(long)]
    pub limit: Option<usize>,
    /// Skip the per-subgoal evaluation (one run per subgoal, the expert leading up to it).
    #[arg(long)]
    pub no_subgoals: bool,
    /// Worker threads. Default: one per core.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Seed of the random agent.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The splits manifest the dataset was made from. Default: the bundled scenes/splits.ron.
    #[arg(long)]
    pub scenes: Option<PathBuf>,
    /// Renderer backend: auto, gpu or cpu.
    #[arg(long, default_value = "cpu")]
    pub renderer: sim::render::RendererKind,
    /// Environment configuration (agent, physics, render), RON or JSON.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Exit with status 1 when the success rate (percent) is below this (for CI gates).
    #[arg(long)]
    pub min_sr: Option<f64>,
}

/// One episode's result; with `--out`, also kept in `<out>.parts/<task_id>.json` so that an
/// interrupted evaluation resumes without redoing finished episodes.
#[derive(serde::Serialize, serde::Deserialize)]
struct EpisodeResult {
    outcome: EpisodeOutcome,
    subgoals: Vec<(String, bool)>,
}

pub fn run(args: EvalArgs) -> anyhow::Result<ExitCode> {
    let all = markers(&args.data, &args.split)?;
    let mut paths: Vec<PathBuf> = all
        .values()
        .filter(|m| m.failure.is_none())
        .map(|m| args.data.join(&m.path).join("traj_data.json"))
        .collect();
    if paths.is_empty() {
        anyhow::bail!(
            "{}: no episodes of split {:?} (run `hearth gen --split {} --out {}` first)",
            args.data.display(),
            args.split,
            args.split,
            args.data.display()
        );
    }
    if let Some(n) = args.limit {
        paths.truncate(n);
    }
    let (jobs, pool) = super::worker_pool(args.jobs)?;
    let trajs: Vec<TrajData> = pool.install(|| {
        paths
            .par_iter()
            .map(|p| TrajData::load(p).map_err(anyhow::Error::from))
            .collect::<anyhow::Result<_>>()
    })?;
    let splits = splits_manifest(args.scenes.as_deref())?;
    let mut refs: Vec<_> = trajs.iter().map(|t| t.scene.hearth_scene.clone()).collect();
    refs.sort();
    refs.dedup();
    let scenes: HashMap<_, Arc<Scene>> = pool
        .install(|| load_scenes(&splits, &refs))?
        .into_iter()
        .collect();
    let config =
        super::episode_worker_config(super::env_config(args.config.as_deref())?, args.renderer);
    let limits = EvalLimits::default();
    if let Some(dir) = &args.save_frames {
        std::fs::create_dir_all(dir).with_context(|| dir.display().to_string())?;
    }
    let agent_name = match args.agent {
        AgentKind::Expert => "expert",
        AgentKind::Random => "random",
    };
    eprintln!(
        "eval {} agent on {} episodes of {} ({jobs} jobs)",
        agent_name,
        trajs.len(),
        args.split
    );
    // Results of episodes an interrupted run finished, written one file each, atomically.
    let parts = args.out.as_ref().map(|o| o.with_extension("parts"));
    let part_of = |traj: &TrajData| {
        parts
            .as_ref()
            .map(|d| d.join(format!("{}-{}.json", agent_name, traj.task_id)))
    };
    if let Some(d) = &parts {
        std::fs::create_dir_all(d).with_context(|| d.display().to_string())?;
    }
    let done = trajs
        .iter()
        .filter(|t| part_of(t).is_some_and(|p| p.exists()))
        .count();
    if done > 0 {
        eprintln!("resuming: {done} episodes already evaluated");
    }
    let bar = progress(trajs.len() as u64, "episodes");
    let started = Instant::now();
    let results: anyhow::Result<Vec<EpisodeResult>> = pool.install(|| {
        trajs
            .par_iter()
            .map_init(
                || None::<Env>,
                |env, traj| {
                    if let Some(p) = part_of(traj).filter(|p| p.exists())
                        && let Ok(r) = serde_json::from_str::<EpisodeResult>(
                            &std::fs::read_to_string(&p).unwrap_or_default(),
                        )
                    {
                        bar.inc(1);
                        return Ok(r);
                    }
                    let scene = scenes[&traj.scene.hearth_scene].clone();
                    let env = match env {
                        Some(e) => e,
                        None => env.insert(Env::new(config.clone(), scene.clone(), 0)?),
                    };
                    let demo = traj
                        .demonstration()
                        .map_err(|e| anyhow::anyhow!("{}: {e}", traj.task_id))?;
                    let mut agent: Box<dyn Agent> = match args.agent {
                        AgentKind::Expert => Box::new(ExpertAgent::default()),
                        AgentKind::Random => Box::new(RandomAgent::new(args.seed)),
                    };
                    let mut frames = Vec::new();
                    let keep = args.save_frames.is_some().then_some(&mut frames);
                    let outcome = run_episode(
                        env,
                        scene.clone(),
                        traj,
                        &demo,
                        agent.as_mut(),
                        &limits,
                        keep,
                    )?;
                    if let Some(dir) = &args.save_frames {
                        save_frames(dir, &traj.task_id, &frames)?;
                    }
                    let mut subgoals = Vec::new();
                    if !args.no_subgoals {
                        for k in 0..demo.subgoals.len() {
                            let ok = run_subgoal(
                                env,
                                scene.clone(),
                                traj,
                                &demo,
                                k,
                                agent.as_mut(),
                                &limits,
                            )?;
                            subgoals.push((demo.subgoals[k].kind.name().to_string(), ok));
                        }
                    }
                    let result = EpisodeResult { outcome, subgoals };
                    if let Some(p) = part_of(traj) {
                        write_atomic(&p, serde_json::to_string(&result)?.as_bytes())?;
                    }
                    bar.inc(1);
                    Ok(result)
                },
            )
            .collect()
    });
    bar.finish_and_clear();
    let results = results?;
    let seconds = started.elapsed().as_secs_f64();
    let subgoals: Vec<(String, bool)> = results
        .iter()
        .flat_map(|r| r.subgoals.iter().cloned())
        .collect();
    let metrics = SplitMetrics::new(
        &args.split,
        agent_name,
        results.into_iter().map(|r| r.outcome).collect(),
        &subgoals,
    );
    print!("{}", metrics.table());
    println!(
        "({:.1} s, {:.1} episodes/s)",
        seconds,
        metrics.episodes as f64 / seconds.max(1e-9)
    );
    if let Some(out) = &args.out {
        write_atomic(out, serde_json::to_string_pretty(&metrics)?.as_bytes())?;
        println!("wrote {}", out.display());
        if let Some(d) = &parts {
            std::fs::remove_dir_all(d).with_context(|| d.display().to_string())?;
        }
    }
    if let Some(min) = args.min_sr
        && metrics.sr < min
    {
        eprintln!("SR {:.2} is below the required {min:.2}", metrics.sr);
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

fn save_frames(
    dir: &std::path::Path,
    task_id: &str,
    frames: &[sim::render::Frame],
) -> anyhow::Result<()> {
    let folder = dir.join(task_id);
    std::fs::create_dir_all(&folder).with_context(|| folder.display().to_string())?;
    let images: Vec<_> = frames.iter().map(rgb_image).collect();
    for (k, im) in images.iter().enumerate() {
        write_png(&folder.join(format!("{k:04}.png")), im)?;
    }
    write_atomic(
        &dir.join(format!("{task_id}.gif")),
        &encode_gif(&images, 25)?,
    )?;
    Ok(())
}
