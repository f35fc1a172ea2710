//! Evaluating many episodes on worker threads, each with one environment and one agent made
//! once (from an [`AgentFactory`]) and reset for every episode.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use serde::{Deserialize, Serialize};

use super::{EvalLimits, SeenFrame, run_episode, run_subgoal};
use crate::agent::{Agent, AgentFactory};
use crate::dataset::TrajData;
use crate::env::{Env, EnvConfig};
use crate::error::SimError;
use crate::metrics::{EpisodeOutcome, SubgoalOutcome};
use crate::scene::Scene;
use hearth_api::SceneRef;

/// One episode's result: the whole episode, then each subgoal with the expert leading up to it
/// (its type, whether the agent completed it, its path length and the expert's).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeResult {
    pub outcome: EpisodeOutcome,
    pub subgoals: Vec<SubgoalOutcome>,
}

/// How to evaluate.
#[derive(Clone, Debug, Default)]
pub struct EvalOptions {
    /// Worker threads (at least one is used).
    pub jobs: usize,
    /// ALFRED's episode limits.
    pub limits: EvalLimits,
    /// Also evaluate every subgoal, the expert leading up to it.
    pub subgoals: bool,
}

/// What the caller does around each episode: resume finished ones, keep frames, record results.
pub trait EvalHooks: Sync {
    /// The result of `traj` kept by an interrupted run, if any; the episode is then not run.
    fn resumed(&self, _traj: &TrajData) -> Option<EpisodeResult> {
        None
    }
    /// Whether to collect the frames the agent saw (and the last one) for [`EvalHooks::finished`].
    fn keeps_frames(&self) -> bool {
        false
    }
    /// `traj` was evaluated (or resumed: `frames` is then empty).
    fn finished(
        &self,
        _traj: &TrajData,
        _result: &EpisodeResult,
        _frames: &[SeenFrame],
    ) -> Result<(), SimError> {
        Ok(())
    }
}

/// No hooks: run everything, keep nothing.
pub struct NoHooks;

impl EvalHooks for NoHooks {}

/// What one worker thread owns: made on its first episode, reused for the rest.
struct Worker {
    env: Env,
    agent: Box<dyn Agent>,
}

/// Evaluates the agents `factory` makes on `trajs` (whose scenes `scenes` holds), on
/// `options.jobs` worker threads; results come back in `trajs`' order. Every worker makes one
/// agent and one environment and resets both for each episode, so an agent loads its model once
/// per worker. The first error stops the evaluation.
pub fn evaluate_episodes(
    trajs: &[TrajData],
    scenes: &HashMap<SceneRef, Arc<Scene>>,
    config: &EnvConfig,
    factory: &dyn AgentFactory,
    options: &EvalOptions,
    hooks: &dyn EvalHooks,
) -> Result<Vec<EpisodeResult>, SimError> {
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let slots: Vec<Mutex<Option<Result<EpisodeResult, SimError>>>> =
        trajs.iter().map(|_| Mutex::new(None)).collect();
    let work = || {
        let mut worker: Option<Worker> = None;
        while !failed.load(Ordering::Relaxed) {
            let k = next.fetch_add(1, Ordering::Relaxed);
            let Some(traj) = trajs.get(k) else { break };
            let result = evaluate_one(traj, scenes, config, factory, options, hooks, &mut worker);
            if result.is_err() {
                failed.store(true, Ordering::Relaxed);
            }
            *slots[k].lock().unwrap_or_else(|e| e.into_inner()) = Some(result);
        }
    };
    std::thread::scope(|s| {
        for _ in 0..options.jobs.max(1) {
            s.spawn(&work);
        }
    });
    let mut out = Vec::with_capacity(trajs.len());
    for slot in slots {
        match slot.into_inner().unwrap_or_else(|e| e.into_inner()) {
            Some(r) => out.push(r?),
            // Not reached because an earlier episode failed; that error is returned above.
            None => continue,
        }
    }
    Ok(out)
}

/// One episode on `worker` (made first if this is the worker's first episode).
fn evaluate_one(
    traj: &TrajData,
    scenes: &HashMap<SceneRef, Arc<Scene>>,
    config: &EnvConfig,
    factory: &dyn AgentFactory,
    options: &EvalOptions,
    hooks: &dyn EvalHooks,
    worker: &mut Option<Worker>,
) -> Result<EpisodeResult, SimError> {
    if let Some(r) = hooks.resumed(traj) {
        hooks.finished(traj, &r, &[])?;
        return Ok(r);
    }
    let scene = scenes
        .get(&traj.scene.hearth_scene)
        .ok_or_else(|| SimError::Dataset {
            path: traj.task_id.clone(),
            message: format!("scene {} is not loaded", traj.scene.hearth_scene.name()),
        })?
        .clone();
    let w = match worker {
        Some(w) => w,
        None => worker.insert(Worker {
            env: Env::new(config.clone(), scene.clone(), 0)?,
            agent: factory.make(),
        }),
    };
    let demo = traj.demonstration()?;
    let mut frames = Vec::new();
    let keep = hooks.keeps_frames().then_some(&mut frames);
    let outcome = run_episode(
        &mut w.env,
        scene.clone(),
        traj,
        &demo,
        w.agent.as_mut(),
        &options.limits,
        keep,
    )?;
    let mut subgoals = Vec::new();
    if options.subgoals {
        for k in 0..demo.subgoals.len() {
            let (success, steps) = run_subgoal(
                &mut w.env,
                scene.clone(),
                traj,
                &demo,
                k,
                w.agent.as_mut(),
                &options.limits,
            )?;
            subgoals.push(SubgoalOutcome {
                kind: demo.subgoals[k].kind.name().to_string(),
                success,
                expert_actions: demo.actions_of(k).count(),
                steps,
            });
        }
    }
    let result = EpisodeResult { outcome, subgoals };
    hooks.finished(traj, &result, &frames)?;
    Ok(result)
}
