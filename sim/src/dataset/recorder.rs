//! Making one episode: draw a scene, a start pose and a task from the episode's seed, let the
//! expert solve it, write instructions, and (optionally) replay it to capture its frames.

use std::sync::Arc;

use crate::env::{Env, EnvConfig};
use crate::error::SimError;
use crate::expert::{ExpertConfig, SOLVABILITY_TRIES, solvability_draws, solve};
use crate::language::annotate;
use crate::navigation::random_pose;
use crate::render::Frame;
use crate::rng::Rng;
use crate::scene::{RoomType, Scene};
use crate::task::{AlfredTasks, Inventory, TaskParams, TaskType, sample_like, sample_task};
use crate::types::AgentPose;
use hearth_api::dataset::{
    HearthInfo, InitAction, ObjectPose, ObjectToggle, TrajData, TrajScene, Xyz,
};
use hearth_api::{MaskClass, SceneRef};

/// What to make.
#[derive(Clone, Debug)]
pub struct EpisodeRequest<'a> {
    /// The split's name (it is part of the seed).
    pub split: &'a str,
    /// The episode's index in the split.
    pub index: u64,
    /// The dataset's seed.
    pub seed: u64,
    /// The split's scenes, loaded, with the references they came from.
    pub scenes: &'a [(SceneRef, Arc<Scene>)],
    /// Capture the frame before every action and after the last.
    pub frames: bool,
    /// With `frames`, also capture the four surround views (left, right, up, down) at each of
    /// those poses.
    pub surround: bool,
    /// Annotations per episode (ALFRED has about three).
    pub annotations: usize,
    pub expert: &'a ExpertConfig,
    /// Tasks drawn before giving up on this index.
    pub max_attempts: usize,
}

/// A finished episode.
pub struct Recording {
    pub traj: TrajData,
    /// The frames, when asked for: one before each action, then the last.
    pub frames: Vec<Frame>,
    /// The surround views (left, right, up, down) at each frame's pose, when asked for.
    pub surround: Vec<Vec<Frame>>,
    /// Tasks drawn until one was solved.
    pub attempts: usize,
    /// The tasks the expert failed on before, in the order they were drawn.
    pub failed_draws: Vec<TaskParams>,
    /// The mask class of each of the scene's entities, by entity index (background for types
    /// outside the 119): what a frame's instance ids mean as classes.
    pub entity_classes: Vec<MaskClass>,
}

/// The mask class of every entity of `scene`, by entity index.
pub fn entity_classes(scene: &Scene) -> Vec<MaskClass> {
    (0..scene.entities.len())
        .map(|i| MaskClass::from_name(&scene.object_type(i).name).unwrap_or(MaskClass::BACKGROUND))
        .collect()
}

/// A frame's instance buffer as mask class ids per pixel (0 where no object is).
pub fn class_map(frame: &Frame, classes: &[MaskClass]) -> Vec<u8> {
    frame
        .instance
        .iter()
        .map(|id| {
            id.entity_index()
                .and_then(|i| classes.get(i))
                .map_or(0, |c| c.index() as u8)
        })
        .collect()
}

/// A frame's depth in whole millimetres (0 where nothing was drawn; at most 65.535 m).
pub fn depth_mm(frame: &Frame) -> Vec<u16> {
    frame
        .depth_m
        .iter()
        .map(|&d| (d * 1000.0).round().clamp(0.0, u16::MAX as f32) as u16)
        .collect()
}

/// The task type of episode `index` of a split: the seven in turn, so splits are balanced.
pub fn task_type_of(index: u64) -> TaskType {
    TaskType::ALL[(index % TaskType::ALL.len() as u64) as usize]
}

/// Which of the scenes that fit its task type (their room types `rooms`, in split order) episode
/// `index` uses on attempt `attempt`. A room type is chosen by its share of ALFRED's training
/// tasks of that type (among the room types the split has scenes of), then one of its scenes;
/// both are read off one low-discrepancy sequence (the golden ratio's) over the episodes' rounds
/// of the seven task types, so that a split follows ALFRED's room shares and spreads its
/// episodes evenly over each room type's scenes. A retry moves along the sequence.
pub fn scene_slot(task_type: TaskType, index: u64, attempt: u64, rooms: &[RoomType]) -> usize {
    const GOLDEN: f64 = 0.618_033_988_749_894_8;
    let alfred = AlfredTasks::bundled();
    let present: Vec<RoomType> = RoomType::ALL
        .into_iter()
        .filter(|r| rooms.contains(r))
        .collect();
    // One task more in every room type: a split's room type ALFRED lacks still gets a few.
    let weights: Vec<f64> = present
        .iter()
        .map(|&r| alfred.room_count(task_type, r) as f64 + 1.0)
        .collect();
    let total: f64 = weights.iter().sum();
    let round = index / TaskType::ALL.len() as u64 + attempt * 7_919;
    let offset = task_type as u64 as f64 / TaskType::ALL.len() as f64;
    let u = (round as f64 * GOLDEN + offset).fract();
    let mut from = 0.0;
    for (&room, w) in present.iter().zip(&weights) {
        let share = w / total;
        if u < from + share || room == *present.last().expect("a room type fits") {
            let within = ((u - from) / share).clamp(0.0, 1.0 - 1e-12);
            let scenes: Vec<usize> = (0..rooms.len()).filter(|&i| rooms[i] == room).collect();
            return scenes[(within * scenes.len() as f64) as usize];
        }
        from += share;
    }
    0
}

/// How many of the following attempts draw a task the expert failed on again (in the next
/// scenes, from new starts) before drawing afresh: without them, what the expert fails on more
/// often would be drawn less often than ALFRED has it.
pub const RETRIES_OF_A_FAILED_DRAW: usize = 3;

/// The seed of attempt `attempt` of episode `index` of `split`.
pub fn episode_seed(seed: u64, split: &str, index: u64, attempt: u64) -> u64 {
    let mut h = seed ^ 0xA076_1D64_78BD_642F;
    for b in split
        .bytes()
        .chain(index.to_le_bytes())
        .chain(attempt.to_le_bytes())
    {
        h = (h ^ b as u64).wrapping_mul(0x1000_0000_01B3);
    }
    Rng::new(h).next_u64()
}

/// Makes episode `req.index`: the task type and the scene come from the index (the seven types
/// in turn, and the scenes fitting the type in turn, so splits are balanced), the rest from the
/// episode's seed. `env` must be configured with
/// rendering on; it is reset to the chosen scenes.
pub fn record_episode(
    env: &mut Option<Env>,
    config: &EnvConfig,
    req: &EpisodeRequest<'_>,
) -> Result<Recording, SimError> {
    let task_type = task_type_of(req.index);
    let fitting: Vec<&(SceneRef, Arc<Scene>)> = req
        .scenes
        .iter()
        .filter(|(_, s)| task_type.rooms().contains(&s.room_type))
        .collect();
    if fitting.is_empty() {
        return Err(SimError::Expert(format!(
            "split {} has no scene for {task_type}",
            req.split
        )));
    }
    let rooms: Vec<RoomType> = fitting.iter().map(|(_, s)| s.room_type).collect();
    let inventory = Inventory::of(fitting.iter().map(|(_, s)| s.as_ref()));
    let mut last_error = String::new();
    // The last draw the expert failed: what, where, and how many more attempts draw it again.
    let mut retry: Option<Retry> = None;
    let mut failed_draws = Vec::new();
    for attempt in 0..req.max_attempts as u64 {
        let seed = episode_seed(req.seed, req.split, req.index, attempt);
        let mut rng = Rng::new(seed);
        let again = retry.take().filter(|r| r.left > 0);
        let slot = match &again {
            Some(r) => r.next_slot(&rooms),
            None => scene_slot(task_type, req.index, attempt, &rooms),
        };
        let (scene_ref, scene) = fitting[slot];
        let env = start(env, config, scene.clone(), seed)?;
        let Some(pose) = draw_start(env, &mut rng) else {
            last_error = format!("{}: nowhere to start", scene.name);
            retry = again.map(Retry::used);
            continue;
        };
        let start_metadata = env.metadata();
        let drawn = again
            .as_ref()
            .and_then(|r| sample_like(scene, &inventory, &start_metadata, &r.task, &mut rng))
            .or_else(|| sample_task(scene, &inventory, &start_metadata, task_type, &mut rng));
        let Some(task) = drawn else {
            last_error = format!("{}: no {task_type} task", scene.name);
            retry = again.map(Retry::used);
            continue;
        };
        match solve(env, &task, req.expert) {
            Ok(demo) => {
                let solved = Solved {
                    scene_ref,
                    scene,
                    seed,
                    pose,
                    start_metadata,
                    task,
                    demo,
                    attempts: attempt as usize + 1,
                };
                return finish(env, config, req, solved).map(|r| Recording { failed_draws, ..r });
            }
            Err(e) => {
                last_error = format!("{}: {e}", scene.name);
                failed_draws.push(task.clone());
                retry = Some(match again {
                    Some(r) if r.task == task => r.used(),
                    _ => Retry {
                        task,
                        slot,
                        done: 0,
                        left: RETRIES_OF_A_FAILED_DRAW,
                    },
                });
            }
        }
    }
    // `scene check --tasks`'s draws last, scene by scene from the first attempt's: a split
    // whose scenes pass that check never fails an index, and when this fails too, the reason
    // is the one the check gives.
    let first = scene_slot(task_type, req.index, 0, &rooms);
    let mut reasons = Vec::new();
    for k in 0..fitting.len() {
        let (scene_ref, scene) = fitting[(first + k) % fitting.len()];
        let env = start(env, config, scene.clone(), 0)?;
        match solvability_draws(env, scene, task_type, SOLVABILITY_TRIES) {
            Ok(draw) => {
                let solved = Solved {
                    scene_ref,
                    scene,
                    seed: draw.seed,
                    pose: draw.start,
                    start_metadata: draw.start_metadata,
                    task: draw.task,
                    demo: draw.demo,
                    attempts: req.max_attempts + draw.tries,
                };
                return finish(env, config, req, solved).map(|r| Recording { failed_draws, ..r });
            }
            Err(why) => reasons.push(format!("{}: {why}", scene.name)),
        }
    }
    Err(SimError::Expert(format!(
        "episode {} of {}: no solvable {task_type} task in {} attempts (last: {last_error}), nor \
         in scene check --tasks's draws of each scene ({})",
        req.index,
        req.split,
        req.max_attempts,
        reasons.join("; ")
    )))
}

/// A draw the expert failed, to be drawn again in the following scenes of its room type.
struct Retry {
    task: TaskParams,
    /// The scene (among those fitting the task type) it failed in.
    slot: usize,
    /// Attempts made at it since.
    done: usize,
    /// Attempts still to make at it.
    left: usize,
}

impl Retry {
    /// The scene of the next attempt: the one after the last tried among the scenes of the
    /// failed scene's room type, in split order (the same scene when it is the only one).
    fn next_slot(&self, rooms: &[RoomType]) -> usize {
        let same: Vec<usize> = (0..rooms.len())
            .filter(|&i| rooms[i] == rooms[self.slot])
            .collect();
        let at = same.iter().position(|&i| i == self.slot).unwrap_or(0);
        same[(at + self.done + 1) % same.len()]
    }

    /// After one more attempt at it.
    fn used(self) -> Retry {
        Retry {
            done: self.done + 1,
            left: self.left.saturating_sub(1),
            ..self
        }
    }
}

/// A task drawn in a scene and the expert's demonstration of it, from the start it was drawn at.
struct Solved<'a> {
    scene_ref: &'a SceneRef,
    scene: &'a Arc<Scene>,
    seed: u64,
    pose: AgentPose,
    start_metadata: hearth_api::Metadata,
    task: hearth_api::TaskParams,
    demo: crate::expert::Demonstration,
    attempts: usize,
}

/// The episode of a solved draw: its `traj_data.json`, instructions and (when asked) frames.
fn finish(
    env: &mut Env,
    config: &EnvConfig,
    req: &EpisodeRequest<'_>,
    solved: Solved<'_>,
) -> Result<Recording, SimError> {
    let Solved {
        scene_ref,
        scene,
        seed,
        pose,
        start_metadata,
        task,
        demo,
        attempts,
    } = solved;
    let scene_info = TrajScene {
        floor_plan: scene.name.clone(),
        // Numbered by the manifest, which the writer knows (`output::write_episode`).
        scene_num: None,
        random_seed: seed,
        init_action: InitAction {
            action: "TeleportFull".into(),
            x: pose.position.x,
            y: config.agent.body_y_m,
            z: pose.position.y,
            rotation: pose.rotation_deg,
            horizon: pose.horizon_deg,
            rotate_on_teleport: true,
        },
        object_poses: start_metadata
            .objects
            .iter()
            .filter(|o| o.pickupable)
            .map(|o| ObjectPose {
                object_name: o.id.to_string(),
                position: Xyz {
                    x: o.position.x,
                    y: o.position.y,
                    z: o.position.z,
                },
                rotation: Xyz {
                    x: 0.0,
                    y: o.rotation_deg,
                    z: 0.0,
                },
            })
            .collect(),
        object_toggles: start_metadata
            .objects
            .iter()
            .filter(|o| o.toggleable && o.state.is_on)
            .map(|o| ObjectToggle {
                object_type: o.object_type.clone(),
                is_on: true,
            })
            .collect(),
        dirty_and_empty: false,
        hearth_scene: scene_ref.clone(),
    };
    let info = HearthInfo {
        version: env!("CARGO_PKG_VERSION").into(),
        split: req.split.into(),
        index: req.index,
        frame_width: config.render.width,
        frame_height: config.render.height,
        goal_conditions: task.conditions(),
        subgoal_contexts: demo.subgoals.iter().map(|s| s.context.clone()).collect(),
        final_state_digest: Some(super::state_digest(&env.metadata())),
    };
    let annotations = annotate(&demo, seed, req.annotations);
    let traj = TrajData::from_demonstration(&demo, info, scene_info, annotations);
    let (frames, surround) = if req.frames {
        replay_views(env, scene.clone(), &traj, req.surround)?
    } else {
        (Vec::new(), Vec::new())
    };
    Ok(Recording {
        traj,
        frames,
        surround,
        attempts,
        failed_draws: Vec::new(),
        entity_classes: entity_classes(scene),
    })
}

/// Resets (or makes) the environment on `scene`.
fn start<'e>(
    env: &'e mut Option<Env>,
    config: &EnvConfig,
    scene: Arc<Scene>,
    seed: u64,
) -> Result<&'e mut Env, SimError> {
    match env {
        Some(e) => {
            e.reset(scene, seed);
        }
        None => *env = Some(Env::new(config.clone(), scene, seed)?),
    }
    Ok(env.as_mut().expect("just set"))
}

/// A random reachable cell and heading, at the configured start horizon; places the agent there.
fn draw_start(env: &mut Env, rng: &mut Rng) -> Option<AgentPose> {
    let cells = env.reachable_positions();
    let pose = random_pose(&cells, &env.config().agent, env.agent().horizon_deg, rng)?;
    env.place_agent(pose).ok()?;
    Some(pose)
}

/// Replays a recorded episode from its start, collecting the frame before each action and the
/// last; fails if any action does not succeed as it did for the expert.
pub fn replay_frames(
    env: &mut Env,
    scene: Arc<Scene>,
    traj: &TrajData,
) -> Result<Vec<Frame>, SimError> {
    replay_views(env, scene, traj, false).map(|(frames, _)| frames)
}

/// [`replay_frames`], with `surround` also the four surround views (left, right, up, down) at
/// each of those poses.
pub fn replay_views(
    env: &mut Env,
    scene: Arc<Scene>,
    traj: &TrajData,
    surround: bool,
) -> Result<(Vec<Frame>, Vec<Vec<Frame>>), SimError> {
    let demo = traj.demonstration()?;
    env.start_episode(scene, traj)?;
    let mut frames = Vec::with_capacity(demo.actions.len() + 1);
    let mut views = Vec::new();
    for (k, a) in demo.actions.iter().enumerate() {
        frames.push(
            env.frame()
                .cloned()
                .ok_or_else(|| SimError::Expert("replay needs rendering".into()))?,
        );
        if surround {
            views.push(env.surround_views());
        }
        let r = env.step(&a.action);
        if !r.success {
            return Err(SimError::Expert(format!(
                "replay diverged at action {k} ({}): {}",
                a.action.name(),
                r.error.unwrap_or_default()
            )));
        }
    }
    frames.extend(env.frame().cloned());
    if surround {
        views.push(env.surround_views());
    }
    Ok((frames, views))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regression_episodes_were_spread_unevenly_over_a_splits_scenes() {
        // Three kitchens and two bathrooms: pick-and-place goes to each room type by ALFRED's
        // share (141 kitchen, 350 bathroom training tasks), and evenly over each type's scenes.
        use RoomType::{Bathroom, Kitchen};
        let rooms = [Kitchen, Bathroom, Kitchen, Bathroom, Kitchen];
        let mut per_scene = [0usize; 5];
        let rounds = 700u64;
        for round in 0..rounds {
            let index = round * TaskType::ALL.len() as u64;
            per_scene[scene_slot(TaskType::PickAndPlaceSimple, index, 0, &rooms)] += 1;
        }
        let kitchens = per_scene[0] + per_scene[2] + per_scene[4];
        let share = kitchens as f64 / rounds as f64;
        assert!(
            (share - 142.0 / 493.0).abs() < 0.01,
            "kitchen share {share}"
        );
        for (a, b) in [(0, 2), (2, 4), (1, 3)] {
            assert!(per_scene[a].abs_diff(per_scene[b]) <= 4, "{per_scene:?}");
        }
        // A room type ALFRED never has for a task type gets next to none.
        let heat = (0..rounds)
            .map(|r| scene_slot(TaskType::PickHeatThenPlaceInRecep, r * 7, 0, &rooms))
            .filter(|&s| rooms[s] == Bathroom)
            .count();
        assert!(heat < 5, "{heat}");
    }
}
