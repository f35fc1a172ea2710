//! Running an agent through one episode, or through one subgoal after the expert led up to it.

use std::collections::BTreeMap;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::subgoal_done;
use crate::action::Action;
use crate::agent::{Agent, EpisodeInfo, Observation, Privileged};
use crate::dataset::TrajData;
use crate::env::Env;
use crate::error::SimError;
use crate::expert::Demonstration;
use crate::metrics::{EpisodeOutcome, StopReason};
use crate::render::Frame;
use crate::scene::Scene;
use crate::task::evaluate;
use hearth_api::RgbView;

/// A frame the agent saw and the action it took from there (`None` for the last frame).
#[derive(Clone, Debug)]
pub struct SeenFrame {
    pub frame: Frame,
    pub action: Option<Action>,
}

/// ALFRED's episode limits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvalLimits {
    /// Most actions per episode. Default: 1000.
    pub max_steps: usize,
    /// Failed actions that end an episode. Default: 10.
    pub max_failures: usize,
}

impl Default for EvalLimits {
    fn default() -> Self {
        EvalLimits {
            max_steps: 1000,
            max_failures: 10,
        }
    }
}

/// Tells `agent` the episode (its first annotation), taking over at subgoal `start_subgoal`
/// (the demonstration's first action of it); privileged agents also get the demonstration.
fn reset_agent(agent: &mut dyn Agent, traj: &TrajData, demo: &Demonstration, start_subgoal: usize) {
    let start_action = demo.first_action_of(start_subgoal);
    let ann = traj.turk_annotations.anns.first();
    agent.reset(&EpisodeInfo {
        goal: ann.map(|a| a.task_desc.as_str()).unwrap_or(""),
        instructions: ann.map(|a| a.high_descs.as_slice()).unwrap_or(&[]),
        demonstration: agent.privileged().then_some(demo),
        start_action,
        start_subgoal,
    });
}

/// What happened while an agent was in control.
struct Control {
    steps: usize,
    failures: usize,
    /// The failed actions by name.
    failed: BTreeMap<String, usize>,
    stop: StopReason,
    done_early: bool,
}

/// Lets `agent` act until it stops, a limit is hit or `until` holds after a step.
fn control(
    env: &mut Env,
    agent: &mut dyn Agent,
    limits: &EvalLimits,
    mut frames: Option<&mut Vec<SeenFrame>>,
    until: &dyn Fn(&mut Env) -> bool,
) -> Control {
    let (mut steps, mut failures, mut last_success) = (0, 0, true);
    let mut failed = BTreeMap::new();
    loop {
        if steps >= limits.max_steps {
            return Control {
                steps,
                failures,
                failed,
                stop: StopReason::MaxSteps,
                done_early: false,
            };
        }
        let want_frame = agent.wants_frame() || frames.is_some();
        let privileged = agent.privileged();
        let surround = if agent.wants_surround() {
            env.surround_views()
        } else {
            Vec::new()
        };
        // An unprivileged agent sees the surround views' colour only.
        let surround_rgb: Vec<RgbView<'_>> = surround.iter().map(Frame::rgb_view).collect();
        let metadata = privileged.then(|| env.metadata());
        let (w, h) = (env.config().render.width, env.config().render.height);
        // Borrowed, not copied: the frame is only copied when the caller keeps frames.
        let frame = if want_frame { env.frame() } else { None };
        if let (Some(f), Some(store)) = (frame, frames.as_deref_mut()) {
            store.push(SeenFrame {
                frame: f.clone(),
                action: None,
            });
        }
        let obs = Observation {
            step: steps,
            last_success,
            rgb: RgbView {
                width: w,
                height: h,
                data: frame.map(|f| f.rgb.as_slice()).unwrap_or(&[]),
            },
            surround: &surround_rgb,
            privileged: match (frame, &metadata) {
                (Some(frame), Some(metadata)) => Some(Privileged {
                    frame,
                    surround: &surround,
                    metadata,
                }),
                _ => None,
            },
        };
        let action = agent.act(&obs);
        if let Some(seen) = frames.as_deref_mut().and_then(|s| s.last_mut()) {
            seen.action = Some(action.clone());
        }
        if action == Action::Done {
            return Control {
                steps,
                failures,
                failed,
                stop: StopReason::Stop,
                done_early: false,
            };
        }
        let r = env.step(&action);
        steps += 1;
        last_success = r.success;
        if !r.success {
            failures += 1;
            *failed.entry(action.name().to_string()).or_insert(0) += 1;
            if failures >= limits.max_failures {
                // ALFRED's evaluation loop stops before counting the action that caused the
                // last failure in the path length (its `t`); so does Hearth, for equal PLW.
                return Control {
                    steps: steps - 1,
                    failures,
                    failed,
                    stop: StopReason::MaxFailures,
                    done_early: false,
                };
            }
        }
        if until(env) {
            return Control {
                steps,
                failures,
                failed,
                stop: StopReason::Stop,
                done_early: true,
            };
        }
    }
}

/// Runs `agent` through the episode of `traj` from its start and scores the final state.
/// With `frames`, every frame the agent saw (with the action it took there) and the last one
/// are collected.
pub fn run_episode(
    env: &mut Env,
    scene: Arc<Scene>,
    traj: &TrajData,
    demo: &Demonstration,
    agent: &mut dyn Agent,
    limits: &EvalLimits,
    mut frames: Option<&mut Vec<SeenFrame>>,
) -> Result<EpisodeOutcome, SimError> {
    env.start_episode(scene, traj)?;
    reset_agent(agent, traj, demo, 0);
    let c = control(env, agent, limits, frames.as_deref_mut(), &|_| false);
    let end = env.observe();
    if let Some(store) = frames {
        store.extend(env.frame().cloned().map(|frame| SeenFrame {
            frame,
            action: None,
        }));
    }
    let report = evaluate(&demo.task, &end);
    Ok(EpisodeOutcome {
        task_id: traj.task_id.clone(),
        task_type: traj.task_type,
        scene: traj.scene.floor_plan.clone(),
        success: report.success,
        gc_met: report.met,
        gc_total: report.total,
        expert_actions: demo.actions.len(),
        steps: c.steps,
        failures: c.failures,
        failed_actions: c.failed,
        stop: c.stop,
        all_closed: report.all_closed,
    })
}

/// Leads with the expert's actions up to subgoal `k`, then lets `agent` act until the subgoal
/// is achieved (true) or it stops or hits a limit (false); with the agent's path length.
pub fn run_subgoal(
    env: &mut Env,
    scene: Arc<Scene>,
    traj: &TrajData,
    demo: &Demonstration,
    k: usize,
    agent: &mut dyn Agent,
    limits: &EvalLimits,
) -> Result<(bool, usize), SimError> {
    env.start_episode(scene, traj)?;
    let first = demo.first_action_of(k);
    for (i, a) in demo.actions[..first].iter().enumerate() {
        let r = env.step(&a.action);
        if !r.success {
            return Err(SimError::Dataset {
                path: traj.task_id.clone(),
                message: format!(
                    "the expert's action {i} ({}) failed on replay: {}",
                    a.action.name(),
                    r.error.unwrap_or_default()
                ),
            });
        }
    }
    reset_agent(agent, traj, demo, k);
    let subgoal = &demo.subgoals[k];
    let c = control(env, agent, limits, None, &|env: &mut Env| {
        subgoal_done(subgoal, &env.observe())
    });
    Ok((c.done_early, c.steps))
}
