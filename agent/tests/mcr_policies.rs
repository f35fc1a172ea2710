//! MCR-Agent's policies learn: a tiny master policy, interaction policy and flat policy (one
//! stream or MOCA's two), trained for seconds on toy sequences whose right action depends on
//! the instruction and the views, beat their untrained selves on held-out sequences; a run
//! resumes from its checkpoint; a batch's gradients computed in shards on several threads are
//! the whole batch's, the same bits on any number of threads.

use agent::backend::seeded;
use agent::mcr::{
    InteractionPolicyConfig, MasterPolicy, MasterPolicyConfig, McrReport, McrTrainConfig,
    PolicyAction, PolicyData, PolicyModule, PolicySizes, Sequence, Shard, Sharding,
    batch_gradients, flat_loss, interaction_loss, master_loss, tokenize, train_policy,
};
use agent::perception::MaskClass;
use agent::tokenizer::Tokenizer;
use burn::module::{Module, ModuleVisitor, Param};
use burn::optim::GradientsParams;
use burn::tensor::{Device, Tensor};
use hearth_api::Verb;

const CHANNELS: usize = 4;
const CELLS: usize = 4;

fn tiny_sizes() -> PolicySizes {
    PolicySizes {
        embed_dim: 8,
        lang_hidden: 8,
        hidden: 24,
        action_dim: 8,
        object_dim: 8,
        vis_dropout: 0.0,
        hstate_dropout: 0.0,
        ..PolicySizes::default()
    }
}

/// Toy navigation: "turn left/right to the X" says which way to rotate until the front view's
/// channel 0 lights up, where the target is `Manipulate`.
fn nav_toy(first: u64, n: usize) -> PolicyData {
    let mut data = PolicyData::empty();
    for k in 0..n as u64 {
        let seed = first + k;
        let left = seed % 2 == 0;
        let steps = 2 + (seed % 3) as usize;
        let mut values = vec![0.0f32; (steps + 1) * 5 * CHANNELS * CELLS];
        // The target appears in the front view (view 2) at the last step.
        for p in 0..CELLS {
            values[((steps * 5 + 2) * CHANNELS) * CELLS + p] = 1.0;
        }
        let e = data
            .insert_features(steps + 1, CHANNELS, CELLS, &values)
            .unwrap();
        let turn = if left {
            PolicyAction::RotateLeft
        } else {
            PolicyAction::RotateRight
        };
        let mut actions = vec![turn; steps];
        actions.push(PolicyAction::Manipulate);
        let len = actions.len();
        data.sequences.push(Sequence {
            episode: e,
            frames: (0..len).collect(),
            classes: vec![None; len],
            text: format!("turn {} to the table", if left { "left" } else { "right" }),
            object: MaskClass::from_name("Mug").unwrap(),
            objects: Vec::new(),
            subgoal: vec![0.5; len],
            progress: (1..=len).map(|t| t as f32 / len as f32).collect(),
            actions,
            taken: None,
        });
    }
    data
}

/// Toy pickup: pick up what the front view shows (channel 1: an apple, channel 2: a mug), then
/// stop.
fn pickup_toy(first: u64, n: usize) -> PolicyData {
    let mut data = PolicyData::empty();
    for k in 0..n as u64 {
        let apple = (first + k) % 2 == 0;
        let mut values = vec![0.0f32; 2 * 5 * CHANNELS * CELLS];
        let ch = if apple { 1 } else { 2 };
        for row in 0..2 {
            for p in 0..CELLS {
                values[((row * 5 + 2) * CHANNELS + ch) * CELLS + p] = 1.0;
            }
        }
        let e = data.insert_features(2, CHANNELS, CELLS, &values).unwrap();
        let class = MaskClass::from_name(if apple { "Apple" } else { "Mug" }).unwrap();
        data.sequences.push(Sequence {
            episode: e,
            frames: vec![0, 1],
            actions: vec![
                PolicyAction::Interact(Verb::PickupObject),
                PolicyAction::Stop,
            ],
            taken: None,
            classes: vec![Some(class), None],
            text: "pick up the thing in front of you".into(),
            object: MaskClass::BACKGROUND,
            objects: Vec::new(),
            subgoal: vec![0.0; 2],
            progress: vec![0.5, 1.0],
        });
    }
    data
}

fn config(module: PolicyModule) -> McrTrainConfig {
    McrTrainConfig {
        epochs: 25,
        batch_size: 8,
        learning_rate: 0.01,
        min_count: 1,
        sizes: tiny_sizes(),
        ..McrTrainConfig::for_module(module)
    }
}

fn vocab(data: &PolicyData) -> Tokenizer {
    Tokenizer::build(data.sequences.iter().map(|s| s.text.as_str()), 1)
}

#[test]
fn a_tiny_master_policy_learns_which_way_to_turn_and_when_to_hand_over() {
    let (train, valid) = (nav_toy(0, 48), nav_toy(1000, 16));
    let config = config(PolicyModule::Nav);
    let device = Device::flex();
    let tokenizer = vocab(&train);
    let core = config
        .sizes
        .core(PolicyModule::Nav, tokenizer.len(), CHANNELS, CELLS);
    // Every draw goes through `seeded`, so no test shifts another's weights.
    let untrained = seeded(&device, 1, || MasterPolicyConfig::new(core).init(&device));
    let ids: Vec<usize> = (0..valid.sequences.len()).collect();
    let tokens = tokenize(&tokenizer, &valid, 80);
    let before = master_loss(
        &untrained,
        &valid,
        Shard::whole(&ids),
        &tokens,
        (0.2, 0.2),
        true,
        true,
        &device,
    );
    let before = 100.0 * before.actions.0 as f64 / before.actions.1 as f64;
    let dir = tempdir("nav");
    let report = train_policy(&train, &valid, &config, &dir, &mut |_, _| {}).unwrap();
    let after = report.epochs.last().unwrap().valid_action_accuracy.unwrap();
    assert!(
        after >= 95.0 && after > before + 30.0,
        "untrained {before:.1}%, trained {after:.1}%"
    );

    // The finished run resumes as done: no epoch is trained again.
    let again = train_policy(&train, &valid, &config, &dir, &mut |_, _| {
        panic!("retrained")
    })
    .unwrap();
    assert_eq!(again.epochs.len(), config.epochs);
    let saved: McrReport =
        serde_json::from_str(&std::fs::read_to_string(dir.join("progress.json")).unwrap()).unwrap();
    assert_eq!(saved.channels, CHANNELS);
    // Another configuration in the same folder is refused.
    let other = McrTrainConfig { seed: 9, ..config };
    let e = train_policy(&train, &valid, &other, &dir, &mut |_, _| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("another configuration"), "{e}");
}

#[test]
fn a_tiny_interaction_policy_learns_the_class_it_sees_and_to_stop() {
    let (train, valid) = (pickup_toy(0, 32), pickup_toy(500, 16));
    let config = config(PolicyModule::Pickup);
    let device = Device::flex();
    let tokenizer = vocab(&train);
    let core = config
        .sizes
        .core(PolicyModule::Pickup, tokenizer.len(), CHANNELS, CELLS);
    let untrained = seeded(&device, 1, || {
        InteractionPolicyConfig::new(core).init(&device)
    });
    let ids: Vec<usize> = (0..valid.sequences.len()).collect();
    let tokens = tokenize(&tokenizer, &valid, 80);
    let before = interaction_loss(
        &untrained,
        &valid,
        Shard::whole(&ids),
        &tokens,
        true,
        &device,
    );
    let pct = |(r, c): (usize, usize)| 100.0 * r as f64 / c as f64;
    let (actions_before, classes_before) = (pct(before.actions), pct(before.classes));
    let report = train_policy(&train, &valid, &config, &tempdir("pickup"), &mut |_, _| {}).unwrap();
    let last = report.epochs.last().unwrap();
    let (actions, classes) = (
        last.valid_action_accuracy.unwrap(),
        last.valid_class_accuracy.unwrap(),
    );
    assert!(
        actions >= 95.0 && actions > actions_before,
        "actions: untrained {actions_before:.1}%, trained {actions:.1}%"
    );
    assert!(
        classes >= 95.0 && classes > classes_before + 40.0,
        "classes: untrained {classes_before:.1}%, trained {classes:.1}%"
    );
}

/// Toy episode for the flat policy: turn the way the instruction says until the front view
/// shows the object (channel 1: an apple, 2: a mug), pick it up, stop.
fn flat_toy(first: u64, n: usize) -> PolicyData {
    let mut data = PolicyData::empty();
    for k in 0..n as u64 {
        let seed = first + k;
        let (left, apple) = (seed % 2 == 0, (seed / 2) % 2 == 0);
        let turns = 1 + (seed % 3) as usize;
        let len = turns + 2;
        let mut values = vec![0.0f32; len * 5 * CHANNELS * CELLS];
        let ch = if apple { 1 } else { 2 };
        for row in turns..len {
            for p in 0..CELLS {
                values[((row * 5 + 2) * CHANNELS + ch) * CELLS + p] = 1.0;
            }
        }
        let e = data.insert_features(len, CHANNELS, CELLS, &values).unwrap();
        let turn = if left {
            PolicyAction::RotateLeft
        } else {
            PolicyAction::RotateRight
        };
        let mut actions = vec![turn; turns];
        actions.extend([
            PolicyAction::Interact(Verb::PickupObject),
            PolicyAction::Stop,
        ]);
        let class = MaskClass::from_name(if apple { "Apple" } else { "Mug" }).unwrap();
        let mut classes = vec![None; len];
        classes[turns] = Some(class);
        data.sequences.push(Sequence {
            episode: e,
            frames: (0..len).collect(),
            actions,
            taken: None,
            classes,
            text: format!(
                "turn {} and pick it up",
                if left { "left" } else { "right" }
            ),
            object: class,
            objects: vec![class; len],
            subgoal: (1..=len).map(|t| t as f32 / len as f32).collect(),
            progress: (1..=len).map(|t| t as f32 / len as f32).collect(),
        });
    }
    data
}

#[test]
fn a_tiny_flat_policy_learns_to_navigate_interact_and_stop_with_one_stream_or_two() {
    let (train, valid) = (flat_toy(0, 48), flat_toy(1000, 16));
    let device = Device::flex();
    let tokenizer = vocab(&train);
    let ids: Vec<usize> = (0..valid.sequences.len()).collect();
    let tokens = tokenize(&tokenizer, &valid, 80);
    let pct = |(r, c): (usize, usize)| 100.0 * r as f64 / c as f64;
    // Five views with the OEM's class (the ablations' flat policy), and MOCA's factorised
    // streams on the egocentric view.
    for (views, factorized) in [(5, false), (1, true)] {
        let mut config = config(PolicyModule::Flat);
        config.sizes.flat_views = views;
        config.sizes.flat_factorized = factorized;
        let core = config
            .sizes
            .core(PolicyModule::Flat, tokenizer.len(), CHANNELS, CELLS);
        let untrained = seeded(&device, 1, || {
            agent::mcr::FlatPolicyConfig::new(core)
                .with_factorized(factorized)
                .init(&device)
        });
        let before = flat_loss(
            &untrained,
            &valid,
            Shard::whole(&ids),
            &tokens,
            (0.2, 0.2),
            true,
            views == 1,
            true,
            &device,
        );
        let dir = tempdir(&format!("flat-{views}"));
        let report = train_policy(&train, &valid, &config, &dir, &mut |_, _| {}).unwrap();
        let last = report.epochs.last().unwrap();
        let (actions, classes) = (
            last.valid_action_accuracy.unwrap(),
            last.valid_class_accuracy.unwrap(),
        );
        assert!(
            actions >= 90.0 && actions > pct(before.actions) + 30.0,
            "{views} views: actions untrained {:.1}%, trained {actions:.1}%",
            pct(before.actions)
        );
        assert!(
            classes >= 90.0 && classes > pct(before.classes) + 30.0,
            "{views} views: classes untrained {:.1}%, trained {classes:.1}%",
            pct(before.classes)
        );
    }
}

fn tempdir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hearth-mcr-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The largest difference between two gradients of `model`'s parameters, relative to the
/// largest value of the first.
struct GradientGap<'a> {
    a: &'a GradientsParams,
    b: &'a GradientsParams,
    largest: f32,
    gap: f32,
    params: usize,
}

impl ModuleVisitor for GradientGap<'_> {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let values = |g: &GradientsParams| -> Option<Vec<f32>> {
            let grad = g.get::<D>(param.id)?;
            Some(grad.into_data().try_to_vec::<f32>().expect("f32"))
        };
        // A parameter the loss does not reach has a gradient in neither.
        let (a, b) = match (values(self.a), values(self.b)) {
            (Some(a), Some(b)) => (a, b),
            (None, None) => return,
            _ => panic!("a gradient in one of the two only"),
        };
        for (x, y) in a.iter().zip(&b) {
            self.largest = self.largest.max(x.abs());
            self.gap = self.gap.max((x - y).abs());
        }
        self.params += 1;
    }
}

fn gradient_gap(model: &MasterPolicy, a: &GradientsParams, b: &GradientsParams) -> f32 {
    let mut v = GradientGap {
        a,
        b,
        largest: 0.0,
        gap: 0.0,
        params: 0,
    };
    model.visit(&mut v);
    assert!(v.params > 10 && v.largest > 0.0);
    v.gap / v.largest
}

#[test]
fn sharded_gradients_add_up_to_the_batch_and_do_not_depend_on_the_threads() {
    let train = nav_toy(0, 12);
    let tokenizer = vocab(&train);
    let tokens = tokenize(&tokenizer, &train, 80);
    let ids: Vec<usize> = (0..train.sequences.len()).collect();
    let device = Device::flex().autodiff();
    let loss =
        |m: &MasterPolicy, d: &PolicyData, s: Shard<'_>, t: &[Vec<usize>], score, dev: &Device| {
            master_loss(m, d, s, t, (0.2, 0.2), true, score, dev)
        };
    let init = |sizes: &PolicySizes| {
        let core = sizes.core(PolicyModule::Nav, tokenizer.len(), CHANNELS, CELLS);
        seeded(&device, 3, || MasterPolicyConfig::new(core).init(&device))
    };
    let gradients = |model: &MasterPolicy, shards, threads, stream| {
        let sharding = Sharding {
            shards,
            threads,
            stream,
        };
        batch_gradients(model, (&train, &ids, &tokens), sharding, &device, &loss)
    };
    // Without dropout, three shards' gradients are the whole batch's, to float rounding.
    let model = init(&tiny_sizes());
    let (whole_loss, whole) = gradients(&model, 1, 1, 0);
    let (split_loss, split) = gradients(&model, 3, 2, 0);
    assert!(
        (whole_loss - split_loss).abs() < 1e-5 * whole_loss.abs(),
        "{whole_loss} {split_loss}"
    );
    let gap = gradient_gap(&model, &whole, &split);
    assert!(gap < 1e-5, "relative gap {gap}");
    // With dropout, the shards' streams give the same bits on one thread or two, and another
    // stream other masks.
    let model = init(&PolicySizes {
        vis_dropout: 0.3,
        hstate_dropout: 0.3,
        ..tiny_sizes()
    });
    let (one_loss, one) = gradients(&model, 3, 1, 7);
    let (two_loss, two) = gradients(&model, 3, 2, 7);
    assert_eq!(one_loss.to_bits(), two_loss.to_bits());
    assert_eq!(gradient_gap(&model, &one, &two), 0.0);
    let (_, other) = gradients(&model, 3, 2, 8);
    assert!(gradient_gap(&model, &one, &other) > 1e-3);
}

#[test]
fn a_sharded_run_learns_and_repeats_bit_for_bit() {
    let (train, valid) = (nav_toy(0, 48), nav_toy(1000, 16));
    let config = McrTrainConfig {
        grad_shards: 2,
        sizes: PolicySizes {
            vis_dropout: 0.1,
            hstate_dropout: 0.1,
            ..tiny_sizes()
        },
        ..config(PolicyModule::Nav)
    };
    let run =
        |name: &str| train_policy(&train, &valid, &config, &tempdir(name), &mut |_, _| {}).unwrap();
    let report = run("sharded-a");
    let after = report.epochs.last().unwrap().valid_action_accuracy.unwrap();
    assert!(after >= 95.0, "trained {after:.1}%");
    // Every epoch's training and held-out loss, to the bit.
    let losses = |r: &McrReport| {
        let bits =
            |e: &agent::mcr::McrEpoch| (e.train_loss.to_bits(), e.valid_loss.map(f64::to_bits));
        r.epochs.iter().map(bits).collect::<Vec<_>>()
    };
    assert_eq!(losses(&report), losses(&run("sharded-b")));
}
