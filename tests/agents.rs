//! What agents are given and how evaluation makes them: colour only unless privileged, one
//! agent per worker, reset for every episode.

mod common;

use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use sim::agent::{Agent, AgentFactory, EpisodeInfo, ExpertFactory, Observation};
use sim::dataset::{DatasetDir, TrajData};
use sim::evaluation::{EvalLimits, EvalOptions, NoHooks, evaluate_episodes, run_episode};
use sim::splits::{SceneRef, Splits};
use sim::{Action, Env, LoadOptions, Scene};

/// `n` expert episodes of valid_unseen, generated once per test, with their scenes.
fn episodes(name: &str, n: usize) -> (Vec<TrajData>, HashMap<SceneRef, Arc<Scene>>) {
    let dir = common::temp_dir(name);
    common::hearth_ok(&[
        "gen",
        "--split",
        "valid_unseen",
        "--episodes",
        &n.to_string(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    let trajs: Vec<TrajData> = DatasetDir::new(&dir)
        .episodes("valid_unseen")
        .unwrap()
        .iter()
        .map(|p| TrajData::load(p).unwrap())
        .collect();
    let splits = Splits::load(&common::repo().join("scenes/splits.ron")).unwrap();
    let scenes = trajs
        .iter()
        .map(|t| {
            let r = t.scene.hearth_scene.clone();
            let scene = splits.load_scene(&r, &LoadOptions::default()).unwrap();
            (r, Arc::new(scene))
        })
        .collect();
    std::fs::remove_dir_all(dir).unwrap();
    (trajs, scenes)
}

/// What an agent was shown at each step.
#[derive(Default, Debug)]
struct Seen {
    rgb_bytes: Vec<usize>,
    surround_bytes: Vec<Vec<usize>>,
    privileged_surround: Vec<Vec<(usize, usize)>>,
    privileged: Vec<bool>,
}

/// Walks a few steps asking for the surround views, and records what it was shown.
struct Looker {
    privileged: bool,
    seen: Seen,
}

impl Agent for Looker {
    fn name(&self) -> &str {
        "looker"
    }
    fn privileged(&self) -> bool {
        self.privileged
    }
    fn wants_surround(&self) -> bool {
        true
    }
    fn reset(&mut self, _episode: &EpisodeInfo<'_>) {}
    fn act(&mut self, obs: &Observation<'_>) -> Action {
        let s = &mut self.seen;
        s.rgb_bytes.push(obs.rgb.data.len());
        s.surround_bytes
            .push(obs.surround.iter().map(|v| v.data.len()).collect());
        s.privileged.push(obs.privileged.is_some());
        if let Some(p) = &obs.privileged {
            s.privileged_surround.push(
                p.surround
                    .iter()
                    .map(|f| (f.depth_m.len(), f.instance.len()))
                    .collect(),
            );
        }
        if obs.step < 3 {
            Action::RotateLeft
        } else {
            Action::Done
        }
    }
}

fn look(privileged: bool, traj: &TrajData, scene: Arc<Scene>) -> Seen {
    let mut env = Env::new(sim::expert::solvability_config(), scene.clone(), 0).unwrap();
    let mut agent = Looker {
        privileged,
        seen: Seen::default(),
    };
    let demo = traj.demonstration().unwrap();
    run_episode(
        &mut env,
        scene,
        traj,
        &demo,
        &mut agent,
        &EvalLimits::default(),
        None,
    )
    .unwrap();
    agent.seen
}

/// The bug: `Observation::surround` held whole frames, so every agent, learned ones included,
/// received the depth and instance ids of the four surround views. Now an unprivileged agent
/// gets the colour of each view (`RgbView`, which has no other buffer) and no ground truth; the
/// depth and instances of the surround views come only through `Privileged`.
#[test]
fn regression_unprivileged_agents_received_surround_depth_and_instances() {
    let (trajs, scenes) = episodes("agents-privilege", 1);
    let traj = &trajs[0];
    let scene = &scenes[&traj.scene.hearth_scene];
    let (w, h) = (
        traj.hearth.frame_width as usize,
        traj.hearth.frame_height as usize,
    );

    let plain = look(false, traj, scene.clone());
    assert_eq!(
        plain.privileged,
        vec![false; 4],
        "no ground truth for a learned agent"
    );
    assert!(plain.privileged_surround.is_empty());
    for (rgb, views) in plain.rgb_bytes.iter().zip(&plain.surround_bytes) {
        assert_eq!(*rgb, w * h * 3);
        assert_eq!(views, &vec![w * h * 3; 4], "four colour views, colour only");
    }

    let oracle = look(true, traj, scene.clone());
    assert_eq!(oracle.privileged, vec![true; 4]);
    for views in &oracle.privileged_surround {
        assert_eq!(
            views,
            &vec![(w * h, w * h); 4],
            "depth and instances of each view"
        );
    }
}

/// Tries to pick up an object that does not exist, every step.
struct Fumbler;

impl Agent for Fumbler {
    fn name(&self) -> &str {
        "fumbler"
    }
    fn reset(&mut self, _episode: &EpisodeInfo<'_>) {}
    fn act(&mut self, _obs: &Observation<'_>) -> Action {
        Action::PickupObject {
            target: sim::action::Target::ObjectId("NoSuchObject|0|0|0".into()),
        }
    }
}

#[test]
fn an_episode_stopped_at_the_failure_limit_names_the_actions_that_failed() {
    let (trajs, scenes) = episodes("agents-fumbler", 1);
    let scene = scenes[&trajs[0].scene.hearth_scene].clone();
    let mut env = Env::new(sim::expert::solvability_config(), scene.clone(), 0).unwrap();
    let demo = trajs[0].demonstration().unwrap();
    let limits = EvalLimits::default();
    let outcome = run_episode(
        &mut env,
        scene,
        &trajs[0],
        &demo,
        &mut Fumbler,
        &limits,
        None,
    )
    .unwrap();
    assert_eq!(outcome.stop, sim::metrics::StopReason::MaxFailures);
    assert_eq!(outcome.failures, limits.max_failures);
    let want = [("PickupObject".to_string(), limits.max_failures)];
    assert_eq!(outcome.failed_actions, want.into_iter().collect());
}

/// Counts the agents it makes and the episodes they are told.
struct Counting {
    made: AtomicUsize,
    resets: Arc<AtomicUsize>,
}

struct Counted {
    resets: Arc<AtomicUsize>,
}

impl Agent for Counted {
    fn name(&self) -> &str {
        "counted"
    }
    fn reset(&mut self, _episode: &EpisodeInfo<'_>) {
        self.resets.fetch_add(1, Ordering::Relaxed);
    }
    fn act(&mut self, _obs: &Observation<'_>) -> Action {
        Action::Done
    }
}

impl AgentFactory for Counting {
    fn name(&self) -> &str {
        "counted"
    }
    fn make(&self) -> Box<dyn Agent> {
        self.made.fetch_add(1, Ordering::Relaxed);
        Box::new(Counted {
            resets: self.resets.clone(),
        })
    }
}

#[test]
fn evaluation_makes_one_agent_per_worker_and_resets_it_for_every_episode() {
    let (trajs, scenes) = episodes("agents-factory", 6);
    let factory = Counting {
        made: AtomicUsize::new(0),
        resets: Arc::new(AtomicUsize::new(0)),
    };
    let options = EvalOptions {
        jobs: 2,
        limits: EvalLimits::default(),
        subgoals: false,
    };
    let config = sim::expert::solvability_config();
    let results =
        evaluate_episodes(&trajs, &scenes, &config, &factory, &options, &NoHooks).unwrap();
    assert_eq!(results.len(), 6);
    let made = factory.made.load(Ordering::Relaxed);
    assert!((1..=2).contains(&made), "{made} agents for 2 workers");
    assert_eq!(factory.resets.load(Ordering::Relaxed), 6);
    // The expert through the same path scores every episode, in the input's order.
    let expert =
        evaluate_episodes(&trajs, &scenes, &config, &ExpertFactory, &options, &NoHooks).unwrap();
    let ids: Vec<&str> = expert.iter().map(|r| r.outcome.task_id.as_str()).collect();
    let want: Vec<&str> = trajs.iter().map(|t| t.task_id.as_str()).collect();
    assert_eq!(ids, want);
    assert!(expert.iter().all(|r| r.outcome.success));
}
