//! The benchmark end to end: tasks are solvable, the expert's demonstrations replay, datasets
//! are deterministic, shard and resume, and evaluation scores the expert and a random agent.

mod common;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rayon::prelude::*;
use sim::agent::{ExpertAgent, RandomAgent};
use sim::dataset::{TrajData, read_npy_u8, replay_frames};
use sim::evaluation::{EvalLimits, run_episode};
use sim::expert::{solve_some, unsolvable_task_types};
use sim::splits::{SPLIT_NAMES, Splits};
use sim::task::TaskType;
use sim::{Env, EnvConfig, LoadOptions};

fn config() -> EnvConfig {
    sim::expert::solvability_config()
}

/// `hearth gen --split <split> --episodes <n> <flags…>` into a fresh folder `name`: the folder
/// and each episode's `traj_data.json` folder, from its manifest.
fn generated(name: &str, split: &str, episodes: usize, flags: &[&str]) -> (PathBuf, Vec<PathBuf>) {
    let dir = common::temp_dir(name);
    let n = episodes.to_string();
    let mut args = vec![
        "gen",
        "--split",
        split,
        "--episodes",
        &n,
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(flags);
    common::hearth_ok(&args);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    let episodes = manifest["splits"][split]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| dir.join(p.as_str().unwrap()))
        .collect();
    (dir, episodes)
}

#[test]
fn every_task_type_a_room_allows_is_solvable_in_every_scene_of_the_splits() {
    let splits = Splits::load(&common::repo().join("scenes/splits.ron")).unwrap();
    let mut refs: Vec<_> = SPLIT_NAMES
        .iter()
        .flat_map(|s| splits.scenes(s).to_vec())
        .collect();
    refs.sort();
    refs.dedup();
    let missing: Vec<String> = refs
        .par_iter()
        .flat_map_iter(|r| {
            let scene = Arc::new(splits.load_scene(r, &LoadOptions::default()).unwrap());
            let mut env = Env::new(config(), scene.clone(), 0).unwrap();
            unsolvable_task_types(&mut env, &scene)
                .into_iter()
                .map(|t| format!("{} {t}", r.name()))
                .collect::<Vec<_>>()
        })
        .collect();
    assert!(missing.is_empty(), "no solvable task for: {missing:?}");
}

#[test]
fn expert_demonstrations_succeed_when_replayed_closed_loop_through_masks() {
    let scene = Arc::new(
        sim::load_scene(
            &common::repo().join("scenes/kitchen_1.ron"),
            &LoadOptions::default(),
        )
        .unwrap(),
    );
    let mut env = Env::new(config(), scene.clone(), 0).unwrap();
    for t in TaskType::ALL
        .into_iter()
        .filter(|t| t.rooms().contains(&scene.room_type))
    {
        let demo = solve_some(&mut env, &scene, t, 12)
            .unwrap_or_else(|| panic!("no {t} task solved in kitchen_1"));
        // Every interaction names its target by a mask, as a learned agent must.
        for a in demo.actions.iter().filter(|a| a.action.target().is_some()) {
            assert!(
                matches!(a.action.target(), Some(sim::action::Target::Mask(_))),
                "{t}: {:?}",
                a.action.name()
            );
        }
        assert!(
            demo.subgoals
                .iter()
                .any(|s| s.kind == sim::expert::SubgoalKind::GotoLocation),
            "{t}"
        );
    }
}

/// Runs `hearth` and returns stderr; panics on failure.
use common::hearth_ok as hearth;

#[test]
fn datasets_are_deterministic_and_shards_and_resumed_runs_make_the_same_files() {
    let (a, b, c) = (
        common::temp_dir("bench-a"),
        common::temp_dir("bench-b"),
        common::temp_dir("bench-c"),
    );
    let make = |dir: &Path, extra: &[&str]| {
        let mut args = vec![
            "gen",
            "--split",
            "valid_unseen",
            "--episodes",
            "14",
            "--out",
            dir.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        hearth(&args).1
    };
    make(&a, &[]);
    make(&b, &["--shard", "0/2", "--jobs", "1"]);
    make(&b, &["--shard", "1/2"]);
    let whole = common::files(&a);
    assert_eq!(
        whole
            .keys()
            .filter(|k| k.ends_with("traj_data.json"))
            .count(),
        14
    );
    assert_eq!(
        common::files(&b),
        whole,
        "two shards in one folder make the unsharded dataset"
    );
    // Interrupted: some episodes finished, one half-written, the rest missing.
    make(&c, &[]);
    let markers: Vec<PathBuf> = std::fs::read_dir(c.join("valid_unseen/index"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    for m in markers.iter().take(5) {
        std::fs::remove_file(m).unwrap();
    }
    let some_traj = c.join(
        whole
            .keys()
            .find(|k| k.ends_with("traj_data.json"))
            .unwrap(),
    );
    std::fs::write(&some_traj, b"{\"task_id\": \"trunc").unwrap();
    let note = make(&c, &[]);
    assert!(
        note.contains("5 of this shard's 14 episodes to make"),
        "{note}"
    );
    let resumed = common::files(&c);
    // The truncated file belongs to a finished episode only if its marker survived; either way
    // a rerun without that marker rewrites it. Compare everything else byte for byte.
    for (k, v) in &whole {
        if c.join(k) != some_traj {
            assert_eq!(resumed.get(k), Some(v), "{k} differs after resuming");
        }
    }
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["summary"]["valid_unseen"]["episodes"], 14);
    assert!(
        manifest["summary"]["valid_unseen"]["language"]["vocabulary"]
            .as_u64()
            .unwrap()
            > 100,
        "{manifest}"
    );
    for d in [a, b, c] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn frames_and_their_labels_are_written_as_png_and_npy_and_match_a_replay() {
    let dir = common::temp_dir("bench-frames");
    hearth(&[
        "gen",
        "--split",
        "valid_unseen",
        "--episodes",
        "2",
        "--frames",
        "--labels",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    let episode = dir.join(manifest["splits"]["valid_unseen"][1].as_str().unwrap());
    let traj = TrajData::load(&episode.join("traj_data.json")).unwrap();
    // traj_data.json round-trips through the schema unchanged.
    let text = std::fs::read_to_string(episode.join("traj_data.json")).unwrap();
    assert_eq!(serde_json::to_string_pretty(&traj).unwrap(), text);
    let n = traj.plan.low_actions.len() + 1;
    assert_eq!(traj.images.len(), n);
    assert!(
        episode
            .join("raw_images")
            .join(&traj.images[n - 1].image_name)
            .exists()
    );
    let (shape, data) = read_npy_u8(
        &std::fs::read(episode.join("frames.npy")).unwrap(),
        "frames.npy",
    )
    .unwrap();
    assert_eq!(shape, vec![n, 300, 300, 3]);
    let splits = Splits::load(&common::repo().join("scenes/splits.ron")).unwrap();
    let scene = Arc::new(
        splits
            .load_scene(&traj.scene.hearth_scene, &LoadOptions::default())
            .unwrap(),
    );
    let mut env = Env::new(config(), scene.clone(), 0).unwrap();
    let frames = replay_frames(&mut env, scene, &traj).unwrap();
    let replayed: Vec<u8> = frames.iter().flat_map(|f| f.rgb.iter().copied()).collect();
    assert!(
        replayed == data,
        "a replay draws the frames the dataset holds"
    );
    // The labels: each pixel's mask class (from the instance buffer) and depth in millimetres.
    let (shape, classes) = read_npy_u8(
        &std::fs::read(episode.join("classes.npy")).unwrap(),
        "classes.npy",
    )
    .unwrap();
    assert_eq!(shape, vec![n, 300, 300]);
    let table = sim::dataset::entity_classes(env.scene());
    let expected: Vec<u8> = frames
        .iter()
        .flat_map(|f| sim::dataset::class_map(f, &table))
        .collect();
    assert!(
        classes == expected,
        "classes.npy is the replay's instance classes"
    );
    assert!(classes.iter().any(|&c| c > 0) && classes.iter().any(|&c| c == 0));
    let depth = std::fs::read(episode.join("depth_mm.npy")).unwrap();
    let header = u16::from_le_bytes([depth[8], depth[9]]) as usize + 10;
    assert!(
        std::str::from_utf8(&depth[10..header])
            .unwrap()
            .contains("'<u2'")
    );
    let depth_mm: Vec<u16> = depth[header..]
        .chunks(2)
        .map(|b| u16::from_le_bytes([b[0], b[1]]))
        .collect();
    let expected: Vec<u16> = frames.iter().flat_map(sim::dataset::depth_mm).collect();
    assert_eq!(depth_mm, expected);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn evaluation_scores_the_expert_at_100_and_a_random_agent_near_zero() {
    let dir = common::temp_dir("bench-eval");
    hearth(&[
        "gen",
        "--split",
        "valid_unseen",
        "--episodes",
        "21",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let results = dir.join("expert.json");
    hearth(&[
        "eval",
        "--agent",
        "expert",
        "--data",
        dir.to_str().unwrap(),
        "--split",
        "valid_unseen",
        "--out",
        results.to_str().unwrap(),
        "--min-sr",
        "100",
    ]);
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
    for key in ["sr", "gc", "plwsr", "plwgc"] {
        assert_eq!(r[key].as_f64(), Some(100.0), "{key}: {r}");
    }
    assert_eq!(r["by_task_type"].as_object().unwrap().len(), 7);
    // Per subgoal too, path-length weighted: the expert takes exactly its own path.
    for (kind, rate) in r["by_subgoal"].as_object().unwrap() {
        assert_eq!(rate["sr"].as_f64(), Some(100.0), "{kind}: {rate}");
        assert_eq!(rate["plwsr"].as_f64(), Some(100.0), "{kind}: {rate}");
    }
    // The random agent, in-process: it almost never finishes a task.
    let splits = Splits::load(&common::repo().join("scenes/splits.ron")).unwrap();
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    let mut outcomes = Vec::new();
    for p in manifest["splits"]["valid_unseen"].as_array().unwrap() {
        let traj = TrajData::load(&dir.join(p.as_str().unwrap()).join("traj_data.json")).unwrap();
        let demo = traj.demonstration().unwrap();
        let scene = Arc::new(
            splits
                .load_scene(&traj.scene.hearth_scene, &LoadOptions::default())
                .unwrap(),
        );
        let mut env = Env::new(config(), scene.clone(), 0).unwrap();
        let mut random = RandomAgent::new(7);
        outcomes.push(
            run_episode(
                &mut env,
                scene.clone(),
                &traj,
                &demo,
                &mut random,
                &EvalLimits::default(),
                None,
            )
            .unwrap(),
        );
        let expert = run_episode(
            &mut env,
            scene,
            &traj,
            &demo,
            &mut ExpertAgent::default(),
            &EvalLimits::default(),
            None,
        )
        .unwrap();
        assert!(
            expert.success && expert.steps == demo.actions.len(),
            "{}",
            traj.task_id
        );
    }
    let m = sim::metrics::MetricSet::of(&outcomes);
    assert!(m.sr < 5.0 && m.plwsr < 5.0, "random agent: {m:?}");
    assert!(
        outcomes
            .iter()
            .all(|o| o.stop != sim::metrics::StopReason::Stop),
        "the random agent never stops on its own"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn instructions_vary_between_annotators_and_describe_the_walk() {
    let scene = Arc::new(
        sim::load_scene(
            &common::repo().join("scenes/kitchen_2.ron"),
            &LoadOptions::default(),
        )
        .unwrap(),
    );
    let mut env = Env::new(config(), scene.clone(), 0).unwrap();
    let demo =
        solve_some(&mut env, &scene, TaskType::PickHeatThenPlaceInRecep, 12).expect("a heat task");
    let anns = sim::language::annotate(&demo, 3, 3);
    assert_eq!(anns.len(), 3);
    assert!(
        anns.iter()
            .all(|a| a.high_descs.len() == demo.subgoals.len())
    );
    assert!(
        anns[0] != anns[1] || anns[1] != anns[2],
        "three annotators wrote the same"
    );
    let heat = demo
        .subgoals
        .iter()
        .position(|s| s.kind == sim::expert::SubgoalKind::HeatObject)
        .unwrap();
    assert!(
        anns.iter()
            .any(|a| a.high_descs[heat].to_lowercase().contains("microwave")),
        "{anns:?}"
    );
    let stats = sim::language::LanguageStats::of(&anns);
    assert!(
        stats.vocabulary > 20 && stats.distinct_instructions_pct > 30.0,
        "{stats:?}"
    );
}

#[test]
fn regression_gen_could_fail_an_index_in_a_scene_that_scene_check_tasks_passed() {
    // gen draws its own starts and tasks; when none of its attempts is solved it now makes the
    // draws `scene check --tasks` makes, so a scene that passes the check gives every index of
    // every task type its room allows, even with no attempt of gen's own.
    let scene_ref = sim::splits::SceneRef::File("bathroom_2.ron".into());
    let splits = Splits::load(&common::repo().join("scenes/splits.ron")).unwrap();
    let scene = Arc::new(
        splits
            .load_scene(&scene_ref, &LoadOptions::default())
            .unwrap(),
    );
    let mut env = Env::new(config(), scene.clone(), 0).unwrap();
    assert!(unsolvable_task_types(&mut env, &scene).is_empty());
    let scenes = vec![(scene_ref, scene.clone())];
    let expert = sim::expert::ExpertConfig::default();
    let mut env = Some(env);
    for index in 0..TaskType::ALL.len() as u64 {
        let task_type = sim::dataset::task_type_of(index);
        if !task_type.rooms().contains(&scene.room_type) {
            continue;
        }
        let req = sim::dataset::EpisodeRequest {
            split: "mine",
            index,
            seed: 0,
            scenes: &scenes,
            frames: false,
            surround: false,
            annotations: 1,
            expert: &expert,
            max_attempts: 0,
        };
        let rec = sim::dataset::record_episode(&mut env, &config(), &req)
            .unwrap_or_else(|e| panic!("{task_type}: {e}"));
        assert_eq!(rec.traj.task_type, task_type);
        let mut replay = Env::new(config(), scene.clone(), 0).unwrap();
        let demo = rec.traj.demonstration().unwrap();
        let outcome = run_episode(
            &mut replay,
            scene.clone(),
            &rec.traj,
            &demo,
            &mut ExpertAgent::default(),
            &EvalLimits::default(),
            None,
        )
        .unwrap();
        assert!(
            outcome.success,
            "{task_type}: the check's draw replays to success"
        );
    }
}

#[test]
fn surround_views_are_written_in_mcr_order_and_match_the_environments() {
    let (dir, episodes) = generated(
        "bench-surround",
        "valid_unseen",
        1,
        &["--frames", "--surround"],
    );
    let episode = &episodes[0];
    let traj = TrajData::load(&episode.join("traj_data.json")).unwrap();
    let n = traj.plan.low_actions.len() + 1;
    let read = |name: &str| read_npy_u8(&std::fs::read(episode.join(name)).unwrap(), name).unwrap();
    let (shape, views) = read("surround.npy");
    assert_eq!(shape, vec![n, 5, 300, 300, 3]);
    let (_, frames) = read("frames.npy");
    let px = 300 * 300 * 3;
    let view = |t: usize, k: usize| &views[(t * 5 + k) * px..(t * 5 + k + 1) * px];
    for t in 0..n {
        assert!(
            view(t, 2) == &frames[t * px..(t + 1) * px],
            "the middle view is the frame"
        );
    }
    // At the start, left, up, down and right are the environment's surround views.
    let splits = Splits::load(&common::repo().join("scenes/splits.ron")).unwrap();
    let scene = Arc::new(
        splits
            .load_scene(&traj.scene.hearth_scene, &LoadOptions::default())
            .unwrap(),
    );
    let mut env = Env::new(config(), scene.clone(), 0).unwrap();
    env.start_episode(scene, &traj).unwrap();
    let around = env.surround_views(); // left, right, up, down
    for (k, f) in [
        (0, &around[0]),
        (1, &around[2]),
        (3, &around[3]),
        (4, &around[1]),
    ] {
        assert!(view(0, k) == f.rgb.as_slice(), "view {k}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn goto_locations_are_where_the_agent_stands_when_each_subgoal_ends() {
    let (dir, episodes) = generated("bench-locations", "valid_seen", 7, &[]);
    let splits = Splits::load(&common::repo().join("scenes/splits.ron")).unwrap();
    for episode in &episodes {
        let traj = TrajData::load(&episode.join("traj_data.json")).unwrap();
        let scene = Arc::new(
            splits
                .load_scene(&traj.scene.hearth_scene, &LoadOptions::default())
                .unwrap(),
        );
        let mut env = Env::new(config(), scene.clone(), 0).unwrap();
        env.start_episode(scene, &traj).unwrap();
        let demo = traj.demonstration().unwrap();
        let mut checked = 0;
        for (k, high) in traj.plan.high_pddl.iter().enumerate() {
            for a in demo.actions_of(k) {
                assert!(env.step(&a.action).success);
            }
            let Some(location) = &high.planner_action.location else {
                continue;
            };
            let a = env.agent();
            let want = format!(
                "loc|{}|{}|{}|{}",
                (a.position.x / 0.25).round() as i64,
                (a.position.y / 0.25).round() as i64,
                (a.rotation_deg / 90.0).round() as i64 % 4,
                a.horizon_deg.round() as i64
            );
            assert_eq!(location, &want, "{} subgoal {k}", traj.task_id);
            checked += 1;
        }
        assert!(checked >= 1, "{}: no GotoLocation", traj.task_id);
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn regression_instructions_used_words_alfreds_vocabulary_lacks() {
    // Digits, "meters", "click" and the plurals "keyses" and "potatos" were written before.
    let (dir, episodes) = generated("bench-vocabulary", "train", 140, &[]);
    let mut words = std::collections::BTreeSet::new();
    for episode in &episodes {
        let traj = TrajData::load(&episode.join("traj_data.json")).unwrap();
        for a in &traj.turk_annotations.anns {
            for text in std::iter::once(&a.task_desc).chain(&a.high_descs) {
                for w in text.split(|c: char| !c.is_alphanumeric()) {
                    words.insert(w.to_lowercase());
                }
            }
        }
    }
    assert!(words.contains("steps") && words.len() > 150, "{words:?}");
    for w in &words {
        assert!(!w.chars().any(|c| c.is_ascii_digit()), "a digit: {w}");
        assert!(
            !["meters", "click", "keyses", "potatos", "tomatos"].contains(&w.as_str()),
            "{w}"
        );
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// An index whose draw the expert failed used to draw a new task at its next attempt, so the
/// objects the expert fails on more often (pots, pans, ladles) came out rarer than ALFRED has
/// them. Now the next attempts draw the failed task again in the next scenes (or a task about
/// the same object where a scene lacks the receptacle) before drawing afresh.
#[test]
fn regression_tasks_the_expert_failed_on_were_drawn_less_often_than_alfred_has_them() {
    use sim::dataset::{EpisodeRequest, record_episode};
    let splits = Splits::load(&common::repo().join("scenes/splits.ron")).unwrap();
    let scenes: Vec<_> = splits
        .scenes("train")
        .par_iter()
        .map(|r| {
            let scene = splits.load_scene(r, &LoadOptions::default()).unwrap();
            (r.clone(), Arc::new(scene))
        })
        .collect();
    let config = config();
    let expert = sim::expert::ExpertConfig::default();
    let recordings: Vec<_> = (0..420u64)
        .into_par_iter()
        .map_init(
            || None,
            |env, index| {
                let req = EpisodeRequest {
                    split: "train",
                    index,
                    seed: 0,
                    scenes: &scenes,
                    frames: false,
                    surround: false,
                    annotations: 1,
                    expert: &expert,
                    max_attempts: 40,
                };
                record_episode(env, &config, &req).ok()
            },
        )
        .flatten()
        .collect();
    let retried: Vec<_> = recordings
        .iter()
        .filter(|r| !r.failed_draws.is_empty())
        .collect();
    let object = |t: &sim::task::TaskParams| (t.object_target.clone(), t.object_sliced);
    let kept = retried
        .iter()
        .filter(|r| object(&r.failed_draws[0]) == object(&r.traj.task()))
        .count();
    assert!(retried.len() >= 20, "only {} of 420 retried", retried.len());
    // A fresh draw keeps the object about one time in twenty.
    assert!(
        kept * 3 >= retried.len() * 2,
        "{kept} of {} retried episodes kept the object of their first failed draw",
        retried.len()
    );
}
