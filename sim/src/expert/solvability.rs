//! Which task types a scene supports: the sampler draws a task and the expert must solve it.

use std::sync::Arc;

use crate::env::{Env, EnvConfig};
use crate::expert::{Demonstration, ExpertConfig, pick_up, solve};
use crate::rng::Rng;
use crate::scene::Scene;
use crate::task::{Inventory, TaskType, candidates, sample_task};
use crate::types::AgentPose;
use hearth_api::Metadata;
use hearth_api::TaskParams;

/// Draws of one task type tried before it counts as unsolvable in a scene.
pub const SOLVABILITY_TRIES: u64 = 12;

/// The environment configuration the check runs under: the CPU renderer on the caller's thread,
/// drawing only when a frame is needed (the check reads masks, never looks at frames).
pub fn solvability_config() -> EnvConfig {
    let mut config = EnvConfig::default();
    config.render.renderer = crate::render::RendererKind::Cpu;
    config.render.threads = 1;
    config.render.on_demand = true;
    config
}

/// Up to `tries` draws of a `task_type` task in `scene`, each solved by the expert (draw k uses
/// sampler seed): the first demonstration the expert completes, or `None`.
pub fn solve_some(
    env: &mut Env,
    scene: &Arc<Scene>,
    task_type: TaskType,
    tries: u64,
) -> Option<Demonstration> {
    solve_some_or_why(env, scene, task_type, tries).ok()
}

/// [`solve_some`], or why not: what the scene lacks for the task type, or why the expert
/// failed on the last draw.
pub fn solve_some_or_why(
    env: &mut Env,
    scene: &Arc<Scene>,
    task_type: TaskType,
    tries: u64,
) -> Result<Demonstration, String> {
    solvability_draws(env, scene, task_type, tries).map(|d| d.demo)
}

/// A draw of [`solvability_draws`] the expert solved.
pub struct SolvedDraw {
    /// The environment's seed at reset (the draw's index).
    pub seed: u64,
    /// The scene's authored start, where the draw began.
    pub start: AgentPose,
    /// The world at the start.
    pub start_metadata: Metadata,
    pub task: TaskParams,
    pub demo: Demonstration,
    /// Draws made, this one included.
    pub tries: usize,
}

/// The draws `scene check --tasks` makes: draw k resets `env` to `scene` with seed k at the
/// scene's start and samples with seed `k * 131 + task type`, weighted by this scene's inventory;
/// the first the expert solves, or why none was.
pub fn solvability_draws(
    env: &mut Env,
    scene: &Arc<Scene>,
    task_type: TaskType,
    tries: u64,
) -> Result<SolvedDraw, String> {
    if candidates(scene, task_type).is_empty() {
        return Err(format!(
            "the scene lacks what it needs: {}",
            needs(task_type)
        ));
    }
    let inventory = Inventory::of([scene.as_ref()]);
    let mut last = String::from("every task it allows is already done at the start");
    for k in 0..tries {
        let mut rng = Rng::new(k * 131 + task_type as u64);
        let start_metadata = env.reset(scene.clone(), k);
        let env_start = env.agent();
        let Some(task) = sample_task(scene, &inventory, &start_metadata, task_type, &mut rng)
        else {
            continue;
        };
        match solve(env, &task, &ExpertConfig::default()) {
            Ok(demo) => {
                return Ok(SolvedDraw {
                    seed: k,
                    start: env_start,
                    start_metadata,
                    task,
                    demo,
                    tries: k as usize + 1,
                });
            }
            Err(e) => {
                last = format!(
                    "{} {} → {}: {e}",
                    task.task_type, task.object_target, task.parent_target
                )
            }
        }
    }
    Err(format!(
        "the expert solved none of {tries} draws (last: {last})"
    ))
}

/// What a scene must hold for a task type, in words.
fn needs(task_type: TaskType) -> &'static str {
    match task_type {
        TaskType::PickAndPlaceSimple => {
            "a pickupable object and a fixed receptacle that accepts it"
        }
        TaskType::PickTwoObjAndPlace => {
            "two objects of one pickupable type (or a sliceable one and a knife) and a fixed \
             receptacle that accepts them"
        }
        TaskType::LookAtObjInLight => {
            "a pickupable object and a DeskLamp or FloorLamp that starts off"
        }
        TaskType::PickCleanThenPlaceInRecep => {
            "a SinkBasin, a Faucet, a cleanable object and another receptacle that accepts it"
        }
        TaskType::PickHeatThenPlaceInRecep => {
            "a Microwave, a heatable object and another receptacle that accepts it"
        }
        TaskType::PickCoolThenPlaceInRecep => {
            "a Fridge, a coolable object and another receptacle that accepts it"
        }
        TaskType::PickAndPlaceWithMovableRecep => {
            "a pickupable object, a movable receptacle that holds it (bowl, plate, mug, ...) and a \
             fixed receptacle that accepts that"
        }
    }
}

/// The task types `scene`'s room type allows that no draw of [`SOLVABILITY_TRIES`] could solve;
/// empty when the scene supports every task its room type should.
pub fn unsolvable_task_types(env: &mut Env, scene: &Arc<Scene>) -> Vec<TaskType> {
    unsolvable_tasks_and_why(env, scene)
        .into_iter()
        .map(|(t, _)| t)
        .collect()
}

/// [`unsolvable_task_types`], each with why.
pub fn unsolvable_tasks_and_why(env: &mut Env, scene: &Arc<Scene>) -> Vec<(TaskType, String)> {
    TaskType::ALL
        .into_iter()
        .filter(|t| t.rooms().contains(&scene.room_type))
        .filter_map(|t| {
            solve_some_or_why(env, scene, t, SOLVABILITY_TRIES)
                .err()
                .map(|why| (t, why))
        })
        .collect()
}

/// The pickupable objects of `scene` the agent can never pick up from its start: no reachable
/// pose (opening what they are shut in) brings them within reach and sight. Each with why.
pub fn unreachable_objects(env: &mut Env, scene: &Arc<Scene>) -> Vec<(usize, String)> {
    let config = ExpertConfig::default();
    (0..scene.entities.len())
        .filter(|&i| scene.object_type(i).pickupable)
        .filter_map(|i| {
            env.reset(scene.clone(), 0);
            pick_up(env, i, &config).err().map(|e| (i, e.to_string()))
        })
        .collect()
}
