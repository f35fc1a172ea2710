//! Perception on rendered frames: the oracle's instances are the objects in view with their
//! classes, and MOCA's selection follows the same object as the agent moves.

mod common;

use agent::perception::{InstanceSelector, MaskClass, oracle_instances};
use sim::Action;

/// Two mugs and a cup on a table in front of the agent.
fn two_mugs() -> sim::Env {
    common::env(&common::room(
        r#"(type: "DiningTable", position: (1.5, 0.0, 2.4))"#,
        r#"(type: "Mug", position: (1.25, 0.76, 2.3)),
           (type: "Mug", position: (1.75, 0.76, 2.3)),
           (type: "Cup", position: (1.5, 0.76, 2.5))"#,
    ))
}

#[test]
fn the_oracle_reports_each_object_in_view_with_its_class_and_exact_pixels() {
    let mut env = two_mugs();
    let metadata = env.metadata();
    let frame = env.frame().unwrap().clone();
    let instances = oracle_instances(&frame, &metadata);
    let mug = MaskClass::from_name("Mug").unwrap();
    let mugs: Vec<_> = instances.iter().filter(|i| i.class == mug).collect();
    assert_eq!(mugs.len(), 2, "{instances:?}");
    let cup = MaskClass::from_name("Cup").unwrap();
    assert_eq!(instances.iter().filter(|i| i.class == cup).count(), 1);
    for (k, id) in ["Mug_1", "Mug_2"].into_iter().enumerate() {
        let i = env.entity_index(id).unwrap();
        assert_eq!(mugs[k].mask, frame.entity_mask(i), "{id}'s pixels");
    }
}

#[test]
fn selection_takes_the_best_score_then_follows_the_same_mug_as_the_agent_moves() {
    let mut env = two_mugs();
    let mug = MaskClass::from_name("Mug").unwrap();
    let mug_2 = env.entity_index("Mug_2").unwrap();
    let scored = |env: &mut sim::Env, scores: [f32; 2]| {
        let metadata = env.metadata();
        let frame = env.frame().unwrap().clone();
        let mut instances = oracle_instances(&frame, &metadata);
        let mut k = 0;
        for i in instances.iter_mut().filter(|i| i.class == mug) {
            i.score = scores[k];
            k += 1;
        }
        (instances, frame)
    };
    let mut selector = InstanceSelector::new();
    // Mug_2 scores best at first.
    let (instances, frame) = scored(&mut env, [0.8, 0.9]);
    assert_eq!(
        selector.select(&instances, mug).unwrap().mask,
        frame.entity_mask(mug_2)
    );
    // A step to the left: both mugs moved in the picture and Mug_1 now scores best, but the
    // selector keeps to the mug nearest the one it chose.
    assert!(env.step(&Action::MoveLeft).success);
    let (instances, frame) = scored(&mut env, [0.95, 0.5]);
    assert_eq!(
        selector.select(&instances, mug).unwrap().mask,
        frame.entity_mask(mug_2)
    );
    selector.new_subgoal();
    let mug_1 = env.entity_index("Mug_1").unwrap();
    assert_eq!(
        selector.select(&instances, mug).unwrap().mask,
        frame.entity_mask(mug_1)
    );
}

#[test]
fn the_expert_acting_through_oracle_masks_chosen_by_class_still_solves_most_episodes() {
    // The expert's demonstration with every interaction's mask replaced by the largest
    // ground-truth instance of its target's class (MOCA's rule): choosing by class loses the
    // episodes where another instance of the class is picked (measured: 91% SR on 140
    // valid_unseen episodes), never all of them.
    use agent::perception::{MaskSource, PerceivedExpertFactory};
    use sim::agent::AgentFactory;
    let dir = common::temp_dir("perceived-expert");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_hearth"))
        .args([
            "gen",
            "--split",
            "valid_unseen",
            "--episodes",
            "14",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(status.status.success());
    let splits = sim::splits::Splits::load(&common::repo().join("scenes/splits.ron")).unwrap();
    let factory = PerceivedExpertFactory::new(MaskSource::Oracle);
    assert!(
        factory.name().contains("oracle"),
        "results say the masks are the oracle's"
    );
    let mut solved = 0;
    let paths = sim::dataset::DatasetDir::new(&dir)
        .episodes("valid_unseen")
        .unwrap();
    for p in &paths {
        let traj = sim::dataset::TrajData::load(p).unwrap();
        let demo = traj.demonstration().unwrap();
        let scene = std::sync::Arc::new(
            splits
                .load_scene(&traj.scene.hearth_scene, &sim::LoadOptions::default())
                .unwrap(),
        );
        let mut env = sim::Env::new(sim::expert::solvability_config(), scene.clone(), 0).unwrap();
        let mut agent = factory.make();
        let outcome = sim::evaluation::run_episode(
            &mut env,
            scene,
            &traj,
            &demo,
            agent.as_mut(),
            &sim::evaluation::EvalLimits::default(),
            None,
        )
        .unwrap();
        solved += usize::from(outcome.success);
    }
    assert_eq!(paths.len(), 14);
    assert!(solved >= 10, "{solved} of 14 solved");
    // Every refused interaction is listed with what was in view, and only those.
    let (sent, succeeded) = factory.tally.counts();
    let failures = factory.tally.failures();
    assert_eq!(failures.len() as u64, sent - succeeded);
    for f in &failures {
        assert!(!f.target.is_empty() && !f.goal.is_empty(), "{f:?}");
        let seen = &f.in_view;
        assert_eq!(f.chosen_score.is_some(), seen.chosen_pixels > 0, "{f:?}");
        assert!(seen.candidates.iter().all(|c| c.overlap_pixels <= seen.target_pixels), "{f:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A 112-px encoder (the default shape) trained for one epoch on two toy frames labelled as
/// coming from 300 × 300 frames: enough to have a model folder.
fn quick_encoder(dir: &std::path::Path) {
    use agent::perception::frames::{LabelledFrames, Targets};
    use agent::perception::training::{PerceptionKind, PerceptionTrainConfig, train_perception};
    let side = 112;
    let cells = 7;
    let frames = LabelledFrames {
        input_px: side,
        rgb: (0..2 * 3 * side * side).map(|i| (i % 251) as u8).collect(),
        labels: vec![0; 2 * agent::perception::MASK_CLASS_NAMES.len() * cells * cells],
        depth_m: vec![1.0; 2 * cells * cells],
        targets: Some(Targets::Presence { cells }),
        frame_size: (300, 300),
        len: 2,
    };
    let config = PerceptionTrainConfig {
        epochs: 1,
        batch_size: 2,
        ..PerceptionTrainConfig::new(PerceptionKind::Encoder)
    };
    train_perception(
        &frames,
        &LabelledFrames::default(),
        &config,
        dir,
        &mut |_, _| {},
    )
    .unwrap();
}

#[test]
fn cached_features_are_the_encoders_five_views_per_step_in_mcr_order_and_resume() {
    use hearth_api::npy::{read_npy_f16, read_npy_u8};
    let dir = common::temp_dir("features");
    let (model, data) = (dir.join("encoder"), dir.join("data"));
    quick_encoder(&model);
    let d = data.to_str().unwrap();
    common::hearth_ok(&[
        "gen",
        "--split",
        "train",
        "--episodes",
        "2",
        "--out",
        d,
        "--frames",
    ]);
    let m = model.to_str().unwrap();
    let (out, _) = common::hearth_ok(&[
        "perception",
        "features",
        "--model",
        m,
        "--data",
        d,
        "--split",
        "train",
    ]);
    assert!(out.contains("2 episodes"), "{out}");
    let episodes = sim::dataset::DatasetDir::new(&data)
        .episodes("train")
        .unwrap();
    let encoder = agent::perception::FeatureEncoder::load(&model).unwrap();
    for traj in &episodes {
        let path = traj.with_file_name("features.npy");
        let (shape, features) = read_npy_f16(&std::fs::read(&path).unwrap(), "f").unwrap();
        let (_, frames) = read_npy_u8(
            &std::fs::read(traj.with_file_name("frames.npy")).unwrap(),
            "r",
        )
        .unwrap();
        let steps = frames.len() / (300 * 300 * 3);
        assert_eq!(shape, vec![steps, 5, 64, 7, 7], "{}", path.display());
        // The third view of each step is the egocentric frame the dataset holds.
        let per_view = 64 * 49;
        for t in [0, steps - 1] {
            let view = hearth_api::RgbView {
                width: 300,
                height: 300,
                data: &frames[t * 270_000..(t + 1) * 270_000],
            };
            let expected = encoder.encode(&[view]).unwrap();
            let front = &features[(t * 5 + 2) * per_view..(t * 5 + 3) * per_view];
            for (a, e) in front.iter().zip(&expected) {
                assert!(
                    (a - e).abs() <= 1e-2 * e.abs().max(1.0),
                    "step {t}: {a} vs {e}"
                );
            }
        }
    }
    let (again, _) = common::hearth_ok(&[
        "perception",
        "features",
        "--model",
        m,
        "--data",
        d,
        "--split",
        "train",
    ]);
    assert!(
        again.contains("0 episodes"),
        "a rerun skips what is done: {again}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_shipped_models_load_and_the_mask_model_finds_the_mugs_on_a_rendered_table() {
    let repo = common::repo();
    // Weak instances off: the mugs must be the likeliest class of their cells.
    let masks = agent::perception::MaskPredictor::load(&repo.join("assets/models/masks"))
        .unwrap()
        .with_weak_threshold(None);
    let encoder =
        agent::perception::FeatureEncoder::load(&repo.join("assets/models/encoder")).unwrap();
    let mut env = two_mugs();
    let frame = env.frame().unwrap().clone();
    assert_eq!(
        encoder.encode(&[frame.rgb_view()]).unwrap().len(),
        64 * 7 * 7
    );
    let found = masks.instances(&frame.rgb_view()).unwrap();
    let mug = MaskClass::from_name("Mug").unwrap();
    let truth: Vec<u8> = ["Mug_1", "Mug_2"]
        .iter()
        .map(|id| env.entity_index(id).unwrap())
        .fold(vec![0u8; frame.instance.len()], |mut bits, i| {
            let m = frame.entity_mask(i).to_bitmap();
            bits.iter_mut().zip(m).for_each(|(b, v)| *b |= v);
            bits
        });
    let hit = found.iter().filter(|i| i.class == mug).any(|i| {
        let bits = i.mask.to_bitmap();
        bits.iter().zip(&truth).any(|(a, b)| *a != 0 && *b != 0)
    });
    assert!(
        hit,
        "no Mug instance on the mugs: {:?}",
        found
            .iter()
            .map(|i| (i.class.name(), i.pixels()))
            .collect::<Vec<_>>()
    );
}
