//! `hearth eval`: run an agent closed-loop on a dataset split and score it with ALFRED's metrics.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context;
use clap::{Args, ValueEnum};
use rayon::prelude::*;
use sim::agent::{AgentFactory, ExpertFactory, RandomFactory};
use sim::dataset::{DatasetDir, TrajData};
use sim::evaluation::{
    EpisodeResult, EvalHooks, EvalLimits, EvalOptions, SeenFrame, evaluate_episodes,
};
use sim::metrics::SplitMetrics;
use sim::output::{encode_gif, rgb_image, write_atomic, write_png};
use sim::{Scene, SimError};

use super::dataset_dir::{load_dataset_scenes, progress};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AgentKind {
    /// Replays the expert's demonstration (privileged: masks from the instance buffer).
    Expert,
    /// Uniformly random actions and masks.
    Random,
    /// The expert's actions, each interaction with the mask perception gives for the class of
    /// its target, chosen as MOCA chooses (with the ground truth's instances: marked oracle).
    ExpertOracleMasks,
    /// As expert-oracle-masks, with the instances of the mask model `--masks` names.
    ExpertModelMasks,
    /// MCR-Agent (`--mcr` policies, `--encoder` features, the shipped PCC and OEM; masks from
    /// `--perception`), from the colour views alone. A `--mcr` folder of an ablation row runs
    /// that row's agent (the flat agent for rows with a `flat/` policy).
    Mcr,
    /// The Seq2Seq baseline of a `hearth train seq2seq` folder (`--mcr`).
    Seq2seq,
    /// The MOCA baseline of a `hearth train moca` folder (`--mcr`).
    Moca,
}

/// Where MCR-Agent's masks come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Perception {
    /// The mask model `--masks` names, on the colour frame.
    Learned,
    /// The ground truth's instances (the upper bound; results are named `mcr+oracle-masks`).
    Oracle,
}

/// Which annotations an evaluation gives the agent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Annotations {
    First,
    All,
}

/// Which results files `hearth eval` writes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum ResultsFormat {
    /// Hearth's results.json only.
    #[default]
    Hearth,
    /// Hearth's and ALFRED's.
    Alfred,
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
    /// With `alfred`, also write ALFRED's results file (`eval_task.py`'s: per-episode entries
    /// under successes/failures, fractions under its nested keys) beside `--out`, as
    /// `<out stem>_alfred.json`.
    #[arg(long, value_enum, default_value = "hearth")]
    pub format: ResultsFormat,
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
    /// Evaluate only the runs k with k mod N = I (of the split's runs, in order), as `I/N`,
    /// for Slurm or Kubernetes job arrays over one folder: each shard keeps its runs in
    /// `<out>.parts/`, and whichever run finds every run there (the last shard, or a rerun
    /// without --shard) writes `--out` for the whole split. Sharded runs leave `<out>.parts/`
    /// in place (shards finishing together may both write the same results).
    #[arg(long, requires = "out")]
    pub shard: Option<super::generate::Shard>,
    /// Seed of the random agent.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub env: super::EpisodeArgs,
    /// Which annotations of each episode the agent is given: `all` runs every (episode,
    /// annotation) pair as ALFRED does (task ids get `_ann<k>`), `first` only the first.
    /// Default: all for MCR-Agent (it reads the language), first for the others.
    #[arg(long)]
    pub annotations: Option<Annotations>,
    /// Most actions per episode (ALFRED: 1000).
    #[arg(long, default_value_t = 1000)]
    pub max_steps: usize,
    /// Exit with status 1 when the success rate (percent) is below this (for CI gates).
    #[arg(long)]
    pub min_sr: Option<f64>,
    /// The mask model of `--agent expert-model-masks` and `mcr` (a `hearth perception train
    /// masks` folder). Default: the shipped `models/masks` of the assets folder.
    #[arg(long)]
    pub masks: Option<PathBuf>,
    /// MCR-Agent's policies (a `hearth train mcr` folder). Default: the shipped `models/mcr`.
    #[arg(long)]
    pub mcr: Option<PathBuf>,
    /// The visual encoder MCR-Agent's policies were trained on. Default: `models/encoder`.
    #[arg(long)]
    pub encoder: Option<PathBuf>,
    /// The policy composition controller (a `hearth lang train` folder). Default:
    /// `models/pcc-hearth`, trained on Hearth's instructions (`models/pcc` was trained on
    /// ALFRED's).
    #[arg(long)]
    pub pcc: Option<PathBuf>,
    /// The object encoding module. Default: `models/oem-hearth` (ALFRED's: `models/oem`).
    #[arg(long)]
    pub oem: Option<PathBuf>,
    /// MCR-Agent's perception.
    #[arg(long, value_enum, default_value = "learned")]
    pub perception: Perception,
    /// MCR-Agent without its loop escape module (the w/o LEM ablation).
    #[arg(long)]
    pub no_loop_escape: bool,
    /// MCR-Agent without obstruction evasion.
    #[arg(long)]
    pub no_obstruction_evasion: bool,
    /// MCR-Agent's obstruction evasion also remembers the front views a MoveAhead failed from
    /// and never steps ahead from one again (Hearth's addition; off: the paper's evasion,
    /// which retries a blocked step after turning away and back).
    #[arg(long)]
    pub remember_blocked: bool,
    /// MCR-Agent hands over to the interaction policies whenever the master policy predicts
    /// `Manipulate`, without first checking that perception sees the OEM's target.
    #[arg(long)]
    pub no_handover_check: bool,
}

impl EvalArgs {
    /// The arguments of a run of `agent` on `split` with every option at its default (for
    /// commands that evaluate as part of their work).
    pub fn defaults(
        agent: AgentKind,
        data: PathBuf,
        split: String,
        env: super::EpisodeArgs,
    ) -> EvalArgs {
        EvalArgs {
            agent,
            data,
            split,
            out: None,
            format: ResultsFormat::Hearth,
            save_frames: None,
            limit: None,
            no_subgoals: false,
            jobs: None,
            shard: None,
            seed: 0,
            env,
            min_sr: None,
            max_steps: EvalLimits::default().max_steps,
            annotations: None,
            masks: None,
            mcr: None,
            encoder: None,
            pcc: None,
            oem: None,
            perception: Perception::Learned,
            no_loop_escape: false,
            remember_blocked: false,
            no_obstruction_evasion: false,
            no_handover_check: false,
        }
    }
}

/// A model folder: the one given, else `models/<name>` of the assets folder (see
/// `sim::install_dirs`).
pub fn model_dir(given: &Option<PathBuf>, name: &str) -> PathBuf {
    given.clone().unwrap_or_else(|| {
        sim::install_dirs::default_assets_dir()
            .join("models")
            .join(name)
    })
}

/// `--agent`'s factory: agents are made once per worker and reset for every episode.
pub fn factory(args: &EvalArgs) -> anyhow::Result<Box<dyn AgentFactory>> {
    use agent::perception::{MaskPredictor, MaskSource, PerceivedExpertFactory};
    Ok(match args.agent {
        AgentKind::Expert => Box::new(ExpertFactory),
        AgentKind::Random => Box::new(RandomFactory { seed: args.seed }),
        AgentKind::ExpertOracleMasks => Box::new(PerceivedExpertFactory::new(MaskSource::Oracle)),
        AgentKind::ExpertModelMasks => {
            let model = MaskPredictor::load(&model_dir(&args.masks, "masks"))?;
            Box::new(PerceivedExpertFactory::new(MaskSource::Model(Arc::new(
                model,
            ))))
        }
        AgentKind::Mcr => {
            let dir = model_dir(&args.mcr, "mcr");
            if agent::mcr::FlatPolicies::in_folder(&dir) {
                Box::new(flat_factory(args, &dir, None)?)
            } else {
                Box::new(mcr_factory(args)?)
            }
        }
        AgentKind::Seq2seq | AgentKind::Moca => {
            let name = if args.agent == AgentKind::Seq2seq {
                "seq2seq"
            } else {
                "moca"
            };
            let dir = args.mcr.clone().with_context(|| {
                format!("--agent {name} needs --mcr DIR (a `hearth train {name}` folder)")
            })?;
            Box::new(flat_factory(args, &dir, Some(name))?)
        }
    })
}

/// The flat agent of the policies in `dir`; `expect`: the baseline they must be.
fn flat_factory(
    args: &EvalArgs,
    dir: &Path,
    expect: Option<&str>,
) -> anyhow::Result<agent::mcr::FlatFactory> {
    let policies = agent::mcr::FlatPolicies::load(dir)?;
    if let Some(name) = expect {
        anyhow::ensure!(
            policies.name() == name,
            "{}: holds the {} agent, not {name} (train it with `hearth train {name}`)",
            dir.display(),
            policies.name()
        );
    }
    Ok(agent::mcr::FlatFactory::new(
        mcr_models(args, policies)?,
        mcr_config(args),
    ))
}

/// The networks every MCR agent shares beside its `policies`, as `args` names them.
fn mcr_models<P>(args: &EvalArgs, policies: P) -> anyhow::Result<agent::mcr::McrModels<P>> {
    use agent::perception::{FeatureEncoder, MaskPredictor, MaskSource};
    let masks = match args.perception {
        Perception::Oracle => MaskSource::Oracle,
        Perception::Learned => MaskSource::Model(Arc::new(MaskPredictor::load(&model_dir(
            &args.masks,
            "masks",
        ))?)),
    };
    Ok(agent::mcr::McrModels {
        policies,
        encoder: FeatureEncoder::load(&model_dir(&args.encoder, "encoder"))?
            .with_threads(super::inner_threads(args.jobs)),
        masks,
        pcc: agent::LanguageModel::load(&model_dir(&args.pcc, "pcc-hearth"))?,
        oem: agent::LanguageModel::load(&model_dir(&args.oem, "oem-hearth"))?,
    })
}

/// The evaluation switches of MCR agents.
fn mcr_config(args: &EvalArgs) -> agent::mcr::McrAgentConfig {
    agent::mcr::McrAgentConfig {
        loop_window: if args.no_loop_escape { 0 } else { 10 },
        obstruction_evasion: !args.no_obstruction_evasion,
        handover_check: !args.no_handover_check,
        remember_blocked: args.remember_blocked,
        seed: args.seed,
        ..agent::mcr::McrAgentConfig::default()
    }
}

/// MCR-Agent (the hierarchy's policies, the ablation rows' included), as `args` names it.
pub fn mcr_factory(args: &EvalArgs) -> anyhow::Result<agent::mcr::McrFactory> {
    let policies = agent::mcr::McrPolicies::load(&model_dir(&args.mcr, "mcr"))?;
    let missing = policies.missing();
    if !missing.is_empty() {
        let names: Vec<&str> = missing.iter().map(|m| m.name()).collect();
        eprintln!(
            "note: no {} policy in the policies' folder: those subgoals fail",
            names.join(", ")
        );
    }
    Ok(agent::mcr::McrFactory::new(
        mcr_models(args, policies)?,
        mcr_config(args),
    ))
}

pub fn run(args: EvalArgs) -> anyhow::Result<ExitCode> {
    let factory = factory(&args)?;
    let metrics = evaluate(&args, factory.as_ref())?;
    if let Some(min) = args.min_sr
        && metrics.sr < min
    {
        eprintln!("SR {:.2} is below the required {min:.2}", metrics.sr);
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

/// Runs `factory`'s agents on the split `args` names: prints the table, writes `--out`, and
/// returns the metrics.
pub fn evaluate(args: &EvalArgs, factory: &dyn AgentFactory) -> anyhow::Result<SplitMetrics> {
    let (jobs, pool) = super::worker_pool(args.jobs)?;
    let trajs = load_episodes(args, &pool)?;
    let mut refs: Vec<_> = trajs.iter().map(|t| t.scene.hearth_scene.clone()).collect();
    refs.sort();
    refs.dedup();
    let scenes: HashMap<_, Arc<Scene>> = pool
        .install(|| {
            load_dataset_scenes(
                Some(&args.data),
                &args.split,
                args.env.scenes.as_deref(),
                &refs,
            )
        })?
        .into_iter()
        .collect();
    let config = args.env.worker_config()?;
    if let Some(dir) = &args.save_frames {
        std::fs::create_dir_all(dir).with_context(|| dir.display().to_string())?;
    }
    eprintln!(
        "eval {} agent on {} episodes of {} ({jobs} jobs)",
        factory.name(),
        trajs.len(),
        args.split
    );
    let hooks = Hooks::new(args, factory.name(), trajs.len())?;
    let done = trajs
        .iter()
        .filter(|t| hooks.part_of(t).is_some_and(|p| p.exists()))
        .count();
    if done > 0 {
        eprintln!("resuming: {done} episodes already evaluated");
    }
    let started = Instant::now();
    let options = EvalOptions {
        jobs,
        limits: EvalLimits {
            max_steps: args.max_steps,
            ..EvalLimits::default()
        },
        subgoals: !args.no_subgoals,
    };
    let mut results = match args.shard {
        Some(shard) => {
            let mine = shard_of(&trajs, shard);
            hooks.bar.set_length(mine.len() as u64);
            evaluate_episodes(&mine, &scenes, &config, factory, &options, &hooks)?
        }
        None => evaluate_episodes(&trajs, &scenes, &config, factory, &options, &hooks)?,
    };
    if let Some(shard) = args.shard {
        let missing = trajs
            .iter()
            .filter(|t| hooks.part_of(t).is_some_and(|p| !p.exists()))
            .count();
        if missing > 0 {
            hooks.bar.finish_and_clear();
            println!(
                "shard {}/{}: {} runs evaluated; {missing} of the split's {} runs have no result \
                 in {} yet, so {} is written by the shard that finishes last (or a rerun \
                 without --shard)",
                shard.index,
                shard.count,
                results.len(),
                trajs.len(),
                hooks
                    .parts
                    .as_ref()
                    .map(|d| d.display().to_string())
                    .unwrap_or_default(),
                args.out
                    .as_ref()
                    .map(|o| o.display().to_string())
                    .unwrap_or_default(),
            );
            let outcomes = results.into_iter().map(|r| r.outcome).collect();
            return Ok(SplitMetrics::new(
                &args.split,
                factory.name(),
                outcomes,
                &[],
            ));
        }
        // Every run has its result: read them all back, in the split's order.
        hooks.bar.set_length(trajs.len() as u64);
        results = evaluate_episodes(&trajs, &scenes, &config, factory, &options, &hooks)?;
    }
    hooks.bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    let subgoals: Vec<sim::metrics::SubgoalOutcome> = results
        .iter()
        .flat_map(|r| r.subgoals.iter().cloned())
        .collect();
    let metrics = SplitMetrics::new(
        &args.split,
        factory.name(),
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
        if args.format == ResultsFormat::Alfred {
            let goals: std::collections::BTreeMap<String, String> = trajs
                .iter()
                .map(|t| {
                    let goal = t.turk_annotations.anns.first().map(|a| a.task_desc.clone());
                    (t.task_id.clone(), goal.unwrap_or_default())
                })
                .collect();
            let alfred = sim::metrics::alfred_results(&metrics, &goals);
            let stem = out.file_stem().unwrap_or_default().to_string_lossy();
            let path = out.with_file_name(format!("{stem}_alfred.json"));
            write_atomic(&path, serde_json::to_string_pretty(&alfred)?.as_bytes())?;
            println!("wrote {} (ALFRED's format)", path.display());
        }
        // Shards finishing together may both merge: they keep the parts (the same results
        // either way), so that neither reads a folder the other removed.
        if let Some(d) = hooks.parts.as_ref().filter(|_| args.shard.is_none()) {
            std::fs::remove_dir_all(d).with_context(|| d.display().to_string())?;
        }
    }
    Ok(metrics)
}

/// The runs of `shard`: every `count`-th of `trajs` from the `index`-th.
fn shard_of(trajs: &[TrajData], shard: super::generate::Shard) -> Vec<TrajData> {
    trajs
        .iter()
        .enumerate()
        .filter(|(k, _)| *k as u64 % shard.count == shard.index)
        .map(|(_, t)| t.clone())
        .collect()
}

/// The split's episodes (the first `--limit`), read in parallel.
fn load_episodes(args: &EvalArgs, pool: &rayon::ThreadPool) -> anyhow::Result<Vec<TrajData>> {
    let mut paths = DatasetDir::new(&args.data).episodes(&args.split)?;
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
    let trajs: Vec<TrajData> = pool.install(|| {
        paths
            .par_iter()
            .map(|p| TrajData::load(p))
            .collect::<Result<_, _>>()
    })?;
    let reads_language = matches!(
        args.agent,
        AgentKind::Mcr | AgentKind::Seq2seq | AgentKind::Moca
    );
    let all = args.annotations.unwrap_or(if reads_language {
        Annotations::All
    } else {
        Annotations::First
    }) == Annotations::All;
    Ok(if all { per_annotation(trajs) } else { trajs })
}

/// Every (episode, annotation) pair as an episode of its own, with that annotation alone and
/// the task id `<task_id>_ann<k>`.
fn per_annotation(trajs: Vec<TrajData>) -> Vec<TrajData> {
    trajs.iter().flat_map(TrajData::per_annotation).collect()
}

/// Around each episode: resume from `<out>.parts/`, save frames, keep results, the progress bar.
struct Hooks {
    /// Results of episodes an interrupted run finished, written one file each, atomically.
    parts: Option<PathBuf>,
    agent: String,
    save_frames: Option<PathBuf>,
    bar: indicatif::ProgressBar,
}

impl Hooks {
    fn new(args: &EvalArgs, agent: &str, episodes: usize) -> anyhow::Result<Hooks> {
        let parts = args.out.as_ref().map(|o| o.with_extension("parts"));
        if let Some(d) = &parts {
            std::fs::create_dir_all(d).with_context(|| d.display().to_string())?;
        }
        let hooks = Hooks {
            parts,
            agent: agent.to_string(),
            save_frames: args.save_frames.clone(),
            bar: progress(episodes as u64, "episodes"),
        };
        Ok(hooks)
    }

    fn part_of(&self, traj: &TrajData) -> Option<PathBuf> {
        self.parts
            .as_ref()
            .map(|d| d.join(format!("{}-{}.json", self.agent, traj.task_id)))
    }
}

impl EvalHooks for Hooks {
    fn resumed(&self, traj: &TrajData) -> Option<EpisodeResult> {
        let text = std::fs::read_to_string(self.part_of(traj)?).ok()?;
        serde_json::from_str(&text).ok()
    }

    fn keeps_frames(&self) -> bool {
        self.save_frames.is_some()
    }

    fn finished(
        &self,
        traj: &TrajData,
        result: &EpisodeResult,
        frames: &[SeenFrame],
    ) -> Result<(), SimError> {
        if let Some(dir) = self.save_frames.as_ref().filter(|_| !frames.is_empty()) {
            save_frames(dir, &traj.task_id, frames)?;
        }
        if let Some(p) = self.part_of(traj).filter(|p| !p.exists()) {
            let json = serde_json::to_string(result).map_err(|e| SimError::Io {
                path: p.display().to_string(),
                message: e.to_string(),
            })?;
            write_atomic(&p, json.as_bytes())?;
        }
        self.bar.inc(1);
        Ok(())
    }
}

/// Each frame as PNG and the episode as a GIF; the mask an interaction was sent with is drawn
/// over the frame it was sent from (what perception chose for a learned agent).
/// The frame with the mask of the interaction taken from it tinted and outlined in red.
fn with_mask(seen: &SeenFrame) -> sim::output::RgbImage {
    let mut image = rgb_image(&seen.frame);
    let Some(hearth_api::Target::Mask(mask)) = seen.action.as_ref().and_then(|a| a.target()) else {
        return image;
    };
    let (w, h) = (image.width as usize, image.height as usize);
    if (mask.width as usize, mask.height as usize) != (w, h) {
        return image;
    }
    let bits = mask.to_bitmap();
    let on = |x: usize, y: usize| bits[y * w + x] != 0;
    for y in 0..h {
        for x in 0..w {
            if !on(x, y) {
                continue;
            }
            let edge = x == 0
                || y == 0
                || x + 1 == w
                || y + 1 == h
                || !on(x - 1, y)
                || !on(x + 1, y)
                || !on(x, y - 1)
                || !on(x, y + 1);
            let i = (y * w + x) * 3;
            let p = &mut image.pixels[i..i + 3];
            if edge {
                p.copy_from_slice(&[255, 0, 0]);
            } else {
                p[0] = ((p[0] as u16 + 255) / 2) as u8;
                p[1] /= 2;
                p[2] /= 2;
            }
        }
    }
    image
}

fn save_frames(dir: &std::path::Path, task_id: &str, frames: &[SeenFrame]) -> Result<(), SimError> {
    let folder = dir.join(task_id);
    std::fs::create_dir_all(&folder).map_err(|e| SimError::Io {
        path: folder.display().to_string(),
        message: e.to_string(),
    })?;
    let images: Vec<_> = frames.iter().map(with_mask).collect();
    for (k, im) in images.iter().enumerate() {
        write_png(&folder.join(format!("{k:04}.png")), im)?;
    }
    write_atomic(
        &dir.join(format!("{task_id}.gif")),
        &encode_gif(&images, 25)?,
    )?;
    Ok(())
}
