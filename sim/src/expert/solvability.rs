//! Which task types a scene supports: the sampler draws a task and the expert must solve it.

use std::sync::Arc;

use crate::env::{Env, EnvConfig};
use crate::expert::{Demonstration, ExpertConfig, solve};
use crate::rng::Rng;
use crate::scene::Scene;
use crate::task::{TaskType, sample_task};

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

/// One solved task of `task_type` in `scene`, trying up to `tries` seeded draws (reset seed,
/// sampler seed): the first demonstration the expert completes, or `None`.
pub fn solve_some(
    env: &mut Env,
    scene: &Arc<Scene>,
    task_type: TaskType,
    tries: u64,
) -> Option<Demonstration> {
    (0..tries).find_map(|k| {
        let mut rng = Rng::new(k * 131 + task_type as u64);
        env.reset(scene.clone(), k);
        let task = sample_task(
            scene,
            &crate::task::Inventory::of([scene.as_ref()]),
            &env.metadata(),
            task_type,
            &mut rng,
        )?;
        solve(env, &task, &ExpertConfig::default()).ok()
    })
}

/// The task types `scene`'s room type allows that no draw of [`SOLVABILITY_TRIES`] could solve;
/// empty when the scene supports every task its room type should.
pub fn unsolvable_task_types(env: &mut Env, scene: &Arc<Scene>) -> Vec<TaskType> {
    TaskType::ALL
        .into_iter()
        .filter(|t| t.rooms().contains(&scene.room_type))
        .filter(|&t| solve_some(env, scene, t, SOLVABILITY_TRIES).is_none())
        .collect()
}
