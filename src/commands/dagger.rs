//! `hearth train mcr --dagger ROUNDS`: closed-loop DAgger for MCR-Agent's master policy. Each
//! round rolls the current agent out in training-split runs, labels every state it navigated
//! through with the from-any-state expert's next action (re-planned whenever the learner leaves
//! the expert's plan), adds those states to the demonstrations and retrains the master policy
//! on the whole. The interaction policies keep their imitation training. Round k's agent is a
//! complete policies folder, `OUT/dagger/round_k`, that `hearth eval --mcr` takes.

use std::collections::{HashMap, VecDeque};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use agent::mcr::{
    LearnerMode, McrAgent, McrFactory, PolicyData, PolicyModule, VisitedStep, master_label,
    master_sequences, master_taken, views_first,
};
use anyhow::Context;
use clap::Args;
use hearth_api::{Action, Agent, EpisodeInfo, Observation, write_atomic};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sim::dataset::{DatasetDir, TrajData};
use sim::evaluation::{EvalLimits, run_episode};
use sim::expert::{ExpertConfig, solve_from_any_state};
use sim::{Env, EnvConfig, Scene};

/// DAgger's options of `hearth train mcr`.
#[derive(Args, Clone, Debug)]
pub struct DaggerArgs {
    /// DAgger rounds after imitation: roll the agent out, label the states it visits with the
    /// expert's actions, retrain the master policy on demonstrations and labelled states
    /// (0: none).
    #[arg(long, default_value_t = 0)]
    pub dagger: usize,
    /// Runs (an episode with one of its annotations) of the training split rolled out per
    /// round; each round takes the next ones.
    #[arg(long, default_value_t = 200)]
    pub dagger_runs: usize,
    /// Epochs of each round's retraining of the master policy. Default: --epochs.
    #[arg(long)]
    pub dagger_epochs: Option<usize>,
    /// Most actions of one rollout.
    #[arg(long, default_value_t = 150)]
    pub dagger_max_steps: usize,
    /// `I/N`: roll out only every N-th run (from the I-th) of the first round not trained yet,
    /// then stop, for Slurm or Kubernetes job arrays over one folder; a run without --shard
    /// then rolls out whatever is missing and retrains. Needs the imitation run finished.
    #[arg(long)]
    pub shard: Option<super::generate::Shard>,
}

/// One labelled rollout, saved as `steps.json` beside its `features.npy`.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Rollout {
    /// The episode's folder, relative to the dataset.
    episode: String,
    /// Which of its annotations the learner read.
    annotation: usize,
    steps: Vec<VisitedStep>,
    /// Whether the learner met the goal.
    success: bool,
}

/// A run to roll out: the episode's trajectory with one annotation, and where it came from.
struct Run {
    traj: TrajData,
    episode: String,
    annotation: usize,
}

/// Where round `r`'s agent lives (round 0: the imitation-trained policies).
pub fn round_dir(out: &Path, r: usize) -> PathBuf {
    if r == 0 {
        out.to_path_buf()
    } else {
        out.join("dagger").join(format!("round_{r}"))
    }
}

/// Every DAgger round of `a` not finished yet; `nav` holds the master policy's demonstration
/// sequences (train, held out).
pub fn run_rounds(
    a: &super::train::McrArgs,
    nav: (&PolicyData, &PolicyData),
) -> anyhow::Result<()> {
    let runs = training_runs(a)?;
    anyhow::ensure!(!runs.is_empty(), "no training runs to roll out");
    let epochs = a.dagger.dagger_epochs.unwrap_or(a.epochs);
    for r in 1..=a.dagger.dagger {
        let dir = round_dir(&a.out, r);
        if a.dagger.shard.is_some() && trained_epochs(&dir) >= epochs {
            continue;
        }
        let mut mine = round_runs(&runs, r, a.dagger.dagger_runs);
        if let Some(shard) = a.dagger.shard {
            mine = mine
                .into_iter()
                .enumerate()
                .filter(|(k, _)| *k as u64 % shard.count == shard.index)
                .map(|(_, r)| r)
                .collect();
        }
        roll_out(a, &round_dir(&a.out, r - 1), &mine, &dir.join("rollouts"))
            .with_context(|| format!("DAgger round {r}: rollouts"))?;
        if let Some(shard) = a.dagger.shard {
            println!(
                "shard {}/{}: {} rollouts of DAgger round {r} in {}; rerun without --shard to \
                 roll out what is missing and retrain",
                shard.index,
                shard.count,
                mine.len(),
                dir.join("rollouts").display()
            );
            return Ok(());
        }
        let mut data = nav.0.clone();
        let (states, agreed) = aggregate(a, &runs, r, &mut data)?;
        eprintln!(
            "DAgger round {r}: {} demonstration + {} rollout sequences; {states} labelled states, \
             the learner agreed with the expert at {:.1}%",
            nav.0.sequences.len(),
            data.sequences.len() - nav.0.sequences.len(),
            hearth_api::percent(agreed as f64, states as f64)
        );
        // The interaction policies first: a round whose nav policy is trained is a whole agent
        // even when the run was killed right after training.
        copy_interaction_policies(&a.out, &dir)?;
        super::train::train_module(a, PolicyModule::Nav, &data, nav.1, epochs, &dir)
            .with_context(|| format!("DAgger round {r}: the nav policy"))?;
    }
    println!(
        "wrote {} (the agent after DAgger round {})",
        round_dir(&a.out, a.dagger.dagger).display(),
        a.dagger.dagger
    );
    Ok(())
}

/// The runs round `r` rolls out: the `per_round` after the earlier rounds', wrapping around.
fn round_runs(runs: &[Run], r: usize, per_round: usize) -> Vec<&Run> {
    let first = (r - 1) * per_round;
    (first..first + per_round.min(runs.len()))
        .map(|k| &runs[k % runs.len()])
        .collect()
}

/// Epochs the master policy in `dir/nav` has finished (0 when none).
pub fn trained_epochs(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("nav").join("progress.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<agent::mcr::McrReport>(&t).ok())
        .map_or(0, |r| r.epochs.len())
}

/// Every (episode, annotation) run of the training split (the first `--limit` episodes).
fn training_runs(a: &super::train::McrArgs) -> anyhow::Result<Vec<Run>> {
    let mut paths = DatasetDir::new(&a.data).episodes(&a.split)?;
    if let Some(n) = a.limit {
        paths.truncate(n);
    }
    let mut runs = Vec::new();
    for path in paths {
        let traj = TrajData::load(&path)?;
        let episode = path
            .parent()
            .and_then(|p| p.strip_prefix(&a.data).ok())
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        for (annotation, t) in traj.per_annotation().into_iter().enumerate() {
            runs.push(Run {
                traj: t,
                episode: episode.clone(),
                annotation,
            });
        }
    }
    Ok(runs)
}

/// Rolls the agent of `policies` out in `runs` and saves each labelled rollout under `dir`;
/// runs saved before are skipped, so a killed round resumes.
fn roll_out(
    a: &super::train::McrArgs,
    policies: &Path,
    runs: &[&Run],
    dir: &Path,
) -> anyhow::Result<()> {
    let todo: Vec<&Run> = runs
        .iter()
        .copied()
        .filter(|r| !rollout_dir(dir, r).join("steps.json").exists())
        .collect();
    if todo.is_empty() {
        return Ok(());
    }
    let args = super::eval::EvalArgs {
        mcr: Some(policies.to_path_buf()),
        pcc: a.pcc.clone(),
        oem: a.oem.clone(),
        ..super::eval::EvalArgs::defaults(
            super::eval::AgentKind::Mcr,
            a.data.clone(),
            a.split.clone(),
            a.env.clone(),
        )
    };
    let factory = super::eval::mcr_factory(&args)?;
    let mut refs: Vec<_> = todo
        .iter()
        .map(|r| r.traj.scene.hearth_scene.clone())
        .collect();
    refs.sort();
    refs.dedup();
    let scenes: HashMap<_, Arc<Scene>> = super::dataset_dir::load_dataset_scenes(
        Some(&a.data),
        &a.split,
        a.env.scenes.as_deref(),
        &refs,
    )?
    .into_iter()
    .collect();
    let config = a.env.worker_config()?;
    let (_, pool) = super::worker_pool(None)?;
    let bar = super::dataset_dir::progress(todo.len() as u64, "rollouts");
    let limits = EvalLimits {
        max_steps: a.dagger.dagger_max_steps,
        ..EvalLimits::default()
    };
    pool.install(|| {
        todo.par_iter().try_for_each(|run| -> anyhow::Result<()> {
            let scene = scenes[&run.traj.scene.hearth_scene].clone();
            let (rollout, features) = labelled_rollout(&factory, &config, scene, run, &limits)
                .with_context(|| run.traj.task_id.clone())?;
            save_rollout(&rollout_dir(dir, run), &rollout, &features)?;
            bar.inc(1);
            Ok(())
        })
    })?;
    bar.finish_and_clear();
    Ok(())
}

fn rollout_dir(dir: &Path, run: &Run) -> PathBuf {
    dir.join(&run.traj.task_id)
}

/// The learner's rollout of one run, every navigating state labelled; and the features of every
/// state (`[steps, 5, channels, cells]`, with the shape).
fn labelled_rollout(
    factory: &McrFactory,
    config: &EnvConfig,
    scene: Arc<Scene>,
    run: &Run,
    limits: &EvalLimits,
) -> anyhow::Result<(Rollout, (Vec<f32>, usize, usize))> {
    let demo = run.traj.demonstration()?;
    let mut env = Env::new(config.clone(), scene.clone(), 0)?;
    let mut learner = Recorder::new(factory.agent());
    let outcome = run_episode(
        &mut env,
        scene.clone(),
        &run.traj,
        &demo,
        &mut learner,
        limits,
        None,
    )?;
    let labels = expert_labels(config, scene, &run.traj, &demo.task, &learner)?;
    let steps = learner
        .modes
        .iter()
        .zip(&learner.actions)
        .zip(labels)
        .map(|((&mode, action), label)| VisitedStep {
            mode,
            taken: master_taken(mode, action).index(),
            label: label.map(|l| l.index()),
        })
        .collect();
    Ok((
        Rollout {
            episode: run.episode.clone(),
            annotation: run.annotation,
            steps,
            success: outcome.success,
        },
        (learner.views, learner.shape.0, learner.shape.1),
    ))
}

/// The expert's master-policy label at every step the learner navigated: the next action of a
/// plan made from that state by replaying the learner's actions in a second environment, kept
/// while the learner follows it and made again from the first state where it does not.
fn expert_labels(
    config: &EnvConfig,
    scene: Arc<Scene>,
    traj: &TrajData,
    task: &hearth_api::TaskParams,
    learner: &Recorder,
) -> anyhow::Result<Vec<Option<agent::mcr::PolicyAction>>> {
    let mut env = Env::new(config.clone(), scene.clone(), 0)?;
    let mut plan: Option<VecDeque<Action>> = None;
    let mut labels = Vec::with_capacity(learner.actions.len());
    for (t, (mode, taken)) in learner.modes.iter().zip(&learner.actions).enumerate() {
        if !matches!(mode, LearnerMode::Navigating { .. }) {
            plan = None;
            labels.push(None);
            continue;
        }
        let steps = match plan.as_mut() {
            Some(p) => p,
            None => plan.insert(plan_from(
                &mut env,
                scene.clone(),
                traj,
                task,
                &learner.actions[..t],
            )?),
        };
        let next = steps.front().cloned();
        labels.push(next.as_ref().and_then(master_label));
        match next {
            Some(e) if e.target().is_none() && e == *taken => {
                steps.pop_front();
            }
            _ => plan = None,
        }
    }
    Ok(labels)
}

/// The from-any-state expert's actions from the state `actions` lead to from the episode's
/// start (none when it finds no plan).
fn plan_from(
    env: &mut Env,
    scene: Arc<Scene>,
    traj: &TrajData,
    task: &hearth_api::TaskParams,
    actions: &[Action],
) -> anyhow::Result<VecDeque<Action>> {
    env.start_episode(scene, traj)?;
    for a in actions {
        env.step(a);
    }
    Ok(solve_from_any_state(env, task, &ExpertConfig::default())
        .map(|d| d.actions.into_iter().map(|l| l.action).collect())
        .unwrap_or_default())
}

fn save_rollout(
    dir: &Path,
    rollout: &Rollout,
    features: &(Vec<f32>, usize, usize),
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| dir.display().to_string())?;
    let (values, channels, cells) = features;
    let steps = values.len() / (5 * channels * cells).max(1);
    let npy = hearth_api::npy::write_npy_f16(&[steps, 5, *channels, *cells, 1], values);
    write_atomic(&dir.join(agent::mcr::FEATURES_FILE), &npy)?;
    // steps.json last: it marks the rollout done.
    write_atomic(
        &dir.join("steps.json"),
        serde_json::to_string(rollout)?.as_bytes(),
    )?;
    Ok(())
}

/// Adds the master-policy sequences of rounds 1..=`r`'s rollouts to `data`: (labelled states,
/// states where the learner did what the expert would have).
fn aggregate(
    a: &super::train::McrArgs,
    runs: &[Run],
    r: usize,
    data: &mut PolicyData,
) -> anyhow::Result<(usize, usize)> {
    let (mut states, mut agreed) = (0, 0);
    for round in 1..=r {
        let dir = round_dir(&a.out, round).join("rollouts");
        // Only the round's own runs, in their order: a folder may hold more (a run stopped and
        // restarted with fewer --dagger-runs).
        for path in round_runs(runs, round, a.dagger.dagger_runs)
            .into_iter()
            .map(|run| rollout_dir(&dir, run))
        {
            let file = path.join("steps.json");
            let rollout: Rollout = serde_json::from_str(
                &std::fs::read_to_string(&file).with_context(|| file.display().to_string())?,
            )
            .with_context(|| file.display().to_string())?;
            if rollout.steps.is_empty() {
                // The learner stopped before its first step: nothing to learn from.
                continue;
            }
            let traj = TrajData::load(&a.data.join(&rollout.episode).join("traj_data.json"))?;
            let demo = traj.demonstration()?;
            let instructions = traj
                .turk_annotations
                .anns
                .get(rollout.annotation)
                .map(|ann| ann.high_descs.clone())
                .unwrap_or_default();
            let e = load_features(
                data,
                &path.join(agent::mcr::FEATURES_FILE),
                rollout.steps.len(),
            )?;
            let seqs = master_sequences(&rollout.steps, &demo, &instructions, e);
            for s in &seqs {
                states += s.len();
                let taken = s.taken.as_deref().unwrap_or(&s.actions);
                agreed += s.actions.iter().zip(taken).filter(|(x, y)| x == y).count();
            }
            data.sequences.extend(seqs);
        }
    }
    Ok((states, agreed))
}

/// Reads a rollout's features into `data`'s store; its episode index.
fn load_features(data: &mut PolicyData, path: &Path, steps: usize) -> anyhow::Result<usize> {
    let bytes = std::fs::read(path).with_context(|| path.display().to_string())?;
    let (shape, values) = hearth_api::npy::read_npy_f16(&bytes, &path.display().to_string())?;
    anyhow::ensure!(
        shape.len() == 5 && shape[0] == steps && shape[1] == 5,
        "{}: shape {shape:?}, expected [{steps}, 5, channels, cells, 1]",
        path.display()
    );
    Ok(data.insert_features(steps, shape[2], shape[3], &values)?)
}

/// Copies the interaction policies of the imitation run into a round's folder (once), so the
/// round's folder is a whole agent.
fn copy_interaction_policies(out: &Path, dir: &Path) -> anyhow::Result<()> {
    for m in PolicyModule::ALL
        .iter()
        .chain([&PolicyModule::Interact])
        .filter(|m| m.interacts())
    {
        let (from, to) = (out.join(m.name()), dir.join(m.name()));
        if !from.exists() || to.exists() {
            continue;
        }
        std::fs::create_dir_all(&to).with_context(|| to.display().to_string())?;
        for entry in std::fs::read_dir(&from)? {
            let entry = entry?;
            if entry.file_type()?.is_file() {
                std::fs::copy(entry.path(), to.join(entry.file_name()))
                    .with_context(|| entry.path().display().to_string())?;
            }
        }
    }
    Ok(())
}

/// The learner, with what it did: its mode and action at every step and the five views'
/// features it acted on.
struct Recorder {
    inner: McrAgent,
    modes: Vec<LearnerMode>,
    actions: Vec<Action>,
    /// `[steps, 5, channels, cells]`, the encoder's order.
    views: Vec<f32>,
    shape: (usize, usize),
}

impl Recorder {
    fn new(inner: McrAgent) -> Recorder {
        Recorder {
            inner,
            modes: Vec::new(),
            actions: Vec::new(),
            views: Vec::new(),
            shape: (0, 0),
        }
    }
}

impl Agent for Recorder {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn privileged(&self) -> bool {
        self.inner.privileged()
    }

    fn wants_frame(&self) -> bool {
        self.inner.wants_frame()
    }

    fn wants_surround(&self) -> bool {
        true
    }

    fn reset(&mut self, episode: &EpisodeInfo<'_>) {
        self.inner.reset(episode);
        self.modes.clear();
        self.actions.clear();
        self.views.clear();
    }

    fn act(&mut self, obs: &Observation<'_>) -> Action {
        let action = self.inner.act(obs);
        if action != Action::Done
            && let Some((cells, (channels, n))) = self.inner.last_views()
        {
            self.views.extend(views_first(cells, 5, channels, n));
            self.shape = (channels, n);
            self.modes.push(self.inner.last_mode());
            self.actions.push(action.clone());
        }
        action
    }
}
