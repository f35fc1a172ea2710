//! The expert plans from any state a learner leaves behind (the expert DAgger labels with):
//! after a random agent has acted on what it sees (picked things up, opened receptacles,
//! sliced, moved objects), the expert still reaches the goal; the start-only expert does not.

mod common;

use std::sync::Arc;

use rayon::prelude::*;
use sim::action::{Action, Target, Verb};
use sim::expert::{
    ExpertConfig, solvability_config, solvability_draws, solve, solve_from_any_state,
};
use sim::splits::Splits;
use sim::task::{TaskParams, TaskType, evaluate};
use sim::{Env, LoadOptions, Scene};

/// Random actions a learner might take: one of the five moves or, half the time, a random verb
/// on a random object in view (by id), from a seeded generator.
fn act_randomly(env: &mut Env, seed: u64, steps: usize) {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = |n: usize| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % n as u64) as usize
    };
    for _ in 0..steps {
        let action = if next(2) == 0 {
            [
                Action::MoveAhead,
                Action::RotateLeft,
                Action::RotateRight,
                Action::LookUp,
                Action::LookDown,
            ][next(5)]
            .clone()
        } else {
            let seen: Vec<String> = env
                .observe()
                .objects
                .into_iter()
                .filter(|o| o.visible == Some(true))
                .map(|o| o.id.to_string())
                .collect();
            if seen.is_empty() {
                continue;
            }
            let id = seen[next(seen.len())].clone();
            Action::interaction(Verb::ALL[next(Verb::ALL.len())], Target::ObjectId(id))
        };
        env.step(&action);
    }
}

/// One solvable task per (scene, task type) the scene allows: its reset seed and the task.
fn cases(scenes: &[Arc<Scene>]) -> Vec<(Arc<Scene>, u64, TaskParams)> {
    scenes
        .par_iter()
        .flat_map_iter(|scene| {
            let mut env = Env::new(solvability_config(), scene.clone(), 0).unwrap();
            TaskType::ALL
                .iter()
                .filter_map(|&t| solvability_draws(&mut env, scene, t, 4).ok())
                .map(|d| (scene.clone(), d.seed, d.task))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// What became of one random state: did the agent hold something or change an object's state,
/// and did each expert reach the goal from it.
struct Outcome {
    disturbed: bool,
    recovered: bool,
    start_only: bool,
}

fn run(scene: &Arc<Scene>, seed: u64, task: &TaskParams, walk: u64) -> Option<Outcome> {
    let config = ExpertConfig::default();
    let mut env = Env::new(solvability_config(), scene.clone(), seed).unwrap();
    let fresh = env.observe();
    act_randomly(&mut env, walk, 40);
    let now = env.observe();
    if evaluate(task, &now).success {
        return None;
    }
    let disturbed = env.held().is_some()
        || now.objects.len() != fresh.objects.len()
        || now
            .objects
            .iter()
            .zip(&fresh.objects)
            .any(|(a, b)| a.state != b.state || a.parent_receptacles != b.parent_receptacles);
    let recovered = solve_from_any_state(&mut env, task, &config).is_ok()
        && evaluate(task, &env.observe()).success;
    let mut again = Env::new(solvability_config(), scene.clone(), seed).unwrap();
    act_randomly(&mut again, walk, 40);
    let start_only = solve(&mut again, task, &config).is_ok();
    Some(Outcome {
        disturbed,
        recovered,
        start_only,
    })
}

#[test]
fn the_expert_reaches_the_goal_from_states_a_random_agent_left_behind() {
    let splits = Splits::load(&common::repo().join("scenes/splits.ron")).unwrap();
    let refs = splits.scenes("train");
    // Two scenes of each room type: the split lists them room by room.
    let picked: Vec<_> = refs.iter().step_by(refs.len() / 8).take(8).collect();
    let scenes: Vec<Arc<Scene>> = picked
        .iter()
        .map(|r| Arc::new(splits.load_scene(r, &LoadOptions::default()).unwrap()))
        .collect();
    let cases = cases(&scenes);
    assert!(cases.len() >= 20, "only {} solvable cases", cases.len());
    let outcomes: Vec<Outcome> = cases
        .par_iter()
        .flat_map_iter(|(scene, seed, task)| {
            (0..3u64).filter_map(move |walk| run(scene, *seed, task, walk * 7919 + *seed))
        })
        .collect();
    let n = outcomes.len();
    let recovered = outcomes.iter().filter(|o| o.recovered).count();
    let disturbed: Vec<&Outcome> = outcomes.iter().filter(|o| o.disturbed).collect();
    let disturbed_recovered = disturbed.iter().filter(|o| o.recovered).count();
    let disturbed_start_only = disturbed.iter().filter(|o| o.start_only).count();
    let summary = format!(
        "{recovered} of {n} states recovered; of the {} disturbed ones, {disturbed_recovered} \
         from any state and {disturbed_start_only} by the start-only expert",
        disturbed.len()
    );
    eprintln!("{summary}");
    assert!(
        disturbed.len() * 4 >= n,
        "the random agent must disturb the world in a quarter of the runs: {summary}"
    );
    assert!(recovered * 100 >= n * 90, "{summary}");
    assert!(
        disturbed_recovered * 100 >= disturbed.len() * 85,
        "{summary}"
    );
    assert!(
        disturbed_recovered > disturbed_start_only,
        "planning from the state must do better than planning as from the start: {summary}"
    );
}
