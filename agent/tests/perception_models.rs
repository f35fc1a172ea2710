//! The perception networks learn: a tiny mask model and a tiny encoder, trained for seconds on a
//! two-class toy scene, beat their random-weight selves on held-out frames; model folders that
//! are corrupt or of the wrong kind, and frames of the wrong size, are refused with the file or
//! the size named.

use agent::backend::seeded;
use agent::perception::frames::{LabelledFrames, Targets, presence_and_depth};
use agent::perception::image::CellLabels;
use agent::perception::training::{
    PerceptionKind, PerceptionTrainConfig, encoder_loss, mask_loss, train_perception,
};
use agent::perception::{
    EncoderTrainer, FeatureEncoder, MaskClass, MaskModelConfig, MaskPredictor, VisualEncoderConfig,
};
use burn::tensor::Device;

const SIDE: usize = 32;

/// A toy frame: a shaded floor with an apple (red square) and a mug (blue square) at places
/// drawn from `seed`; its colour (`side × side × 3`, row-major), classes and depth in mm.
fn toy_frame(seed: u64) -> (Vec<u8>, Vec<u8>, Vec<u16>) {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = |n: usize| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s % n as u64) as usize
    };
    let mut rgb = vec![0u8; SIDE * SIDE * 3];
    let mut classes = vec![0u8; SIDE * SIDE];
    let mut depth = vec![0u16; SIDE * SIDE];
    for y in 0..SIDE {
        for x in 0..SIDE {
            let v = (90 + y * 3 + next(20)) as u8;
            rgb[(y * SIDE + x) * 3..][..3].copy_from_slice(&[v, v, v / 2]);
            depth[y * SIDE + x] = (3000 - y * 60) as u16;
        }
    }
    let apple = MaskClass::from_name("Apple").unwrap().index() as u8;
    let mug = MaskClass::from_name("Mug").unwrap().index() as u8;
    for (class, colour) in [(apple, [220, 30, 30]), (mug, [30, 60, 220])] {
        let size = 6 + next(6);
        let (x0, y0) = (next(SIDE - size), next(SIDE - size));
        for y in y0..y0 + size {
            for x in x0..x0 + size {
                rgb[(y * SIDE + x) * 3..][..3].copy_from_slice(&colour);
                classes[y * SIDE + x] = class;
                depth[y * SIDE + x] = 1200;
            }
        }
    }
    (rgb, classes, depth)
}

/// Toy frames labelled for `targets`, at the networks' input size of `SIDE`.
fn toy_set(first_seed: u64, n: usize, targets: Targets) -> LabelledFrames {
    let mut set = LabelledFrames {
        input_px: SIDE,
        targets: Some(targets),
        frame_size: (SIDE, SIDE),
        ..LabelledFrames::default()
    };
    for k in 0..n {
        let (rgb, classes, depth) = toy_frame(first_seed + k as u64);
        for c in 0..3 {
            set.rgb.extend((0..SIDE * SIDE).map(|p| rgb[p * 3 + c]));
        }
        match targets {
            Targets::ClassGrid { side, rule } => {
                set.labels.extend(rule.resize(&classes, SIDE, SIDE, side))
            }
            Targets::Presence { cells } => {
                let (p, d) = presence_and_depth(&classes, &depth, SIDE, SIDE, cells);
                set.labels.extend(p);
                set.depth_m.extend(d);
            }
        }
        set.len += 1;
    }
    set
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hearth-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn tiny_masks() -> MaskModelConfig {
    MaskModelConfig::new()
        .with_input_px(SIDE)
        .with_channels(vec![8, 12, 16])
        .with_decoder(vec![12, 8])
}

/// Object cells of `valid` that a tiny mask model with seeded random weights labels right,
/// percent.
fn random_mask_accuracy(valid: &LabelledFrames) -> f64 {
    let device = Device::flex();
    let model = seeded(&device, 0, || tiny_masks().init(&device));
    let ids: Vec<usize> = (0..valid.len).collect();
    let random = mask_loss(&model, valid, &ids, true, &device);
    100.0 * random.right as f64 / random.counted as f64
}

/// Trains `config` into `dir`; the held-out accuracy after its last epoch.
fn trained_accuracy(
    train: &LabelledFrames,
    valid: &LabelledFrames,
    config: &PerceptionTrainConfig,
    dir: &std::path::Path,
) -> f64 {
    let report = train_perception(train, valid, config, dir, &mut |_, _| {}).unwrap();
    report.epochs.last().unwrap().valid_accuracy.unwrap()
}

fn tiny_encoder() -> VisualEncoderConfig {
    // 32 px through two stride-2 stages: 8 × 8 cells.
    VisualEncoderConfig::new()
        .with_input_px(SIDE)
        .with_channels(vec![8, 16])
}

#[test]
fn a_tiny_mask_model_learns_the_toy_scene_and_beats_its_random_self() {
    let targets = Targets::ClassGrid {
        side: SIDE / 2,
        rule: CellLabels::SmallFirst { min_share: 0.25 },
    };
    let (train, valid) = (toy_set(0, 96, targets), toy_set(10_000, 32, targets));
    let config = PerceptionTrainConfig {
        epochs: 12,
        batch_size: 8,
        learning_rate: 0.01,
        masks: tiny_masks(),
        ..PerceptionTrainConfig::new(PerceptionKind::Masks)
    };
    let random_accuracy = random_mask_accuracy(&valid);
    let dir = temp_dir("toy-masks");
    let trained = trained_accuracy(&train, &valid, &config, &dir);
    assert!(
        trained > 80.0 && trained > random_accuracy + 40.0,
        "object cells labelled right: trained {trained:.1}%, random {random_accuracy:.1}%"
    );
    // Loaded back from its folder, it finds both objects in a held-out frame as the likeliest
    // class of their cells (weak instances off: they would find any class it half believes).
    let predictor = MaskPredictor::load(&dir).unwrap().with_weak_threshold(None);
    let (rgb, _, _) = toy_frame(20_000);
    let view = hearth_api::RgbView {
        width: SIDE as u32,
        height: SIDE as u32,
        data: &rgb,
    };
    let found = predictor.instances(&view).unwrap();
    for name in ["Apple", "Mug"] {
        let class = MaskClass::from_name(name).unwrap();
        assert!(
            found.iter().any(|i| i.class == class),
            "{name} not found: {found:?}"
        );
    }
    // A frame of another size is refused, naming both sizes.
    let small = hearth_api::RgbView {
        width: 16,
        height: 16,
        data: &rgb[..16 * 16 * 3],
    };
    let err = predictor.instances(&small).unwrap_err().to_string();
    assert!(err.contains("16x16") && err.contains("32x32"), "{err}");
    // Fine-tuning starts from the folder's weights: one epoch at a vanishing learning rate
    // scores what the trained model scored, far above fresh weights.
    let tuned_dir = temp_dir("toy-masks-tuned");
    let tuned = PerceptionTrainConfig {
        epochs: 1,
        learning_rate: 1e-12,
        init: Some(dir.clone()),
        ..config.clone()
    };
    let kept = trained_accuracy(&train, &valid, &tuned, &tuned_dir);
    assert!(
        (kept - trained).abs() < 1.0,
        "fine-tuned from the trained weights: {kept:.1}%, trained {trained:.1}%"
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&tuned_dir);
}

#[test]
fn a_tiny_mask_model_trained_on_crops_labels_whole_frames() {
    // Trained on 16-pixel quarters of the 32-pixel toy frames, scored on whole frames.
    let targets = Targets::ClassGrid {
        side: SIDE / 2,
        rule: CellLabels::Centre,
    };
    let (train, valid) = (toy_set(0, 96, targets), toy_set(10_000, 32, targets));
    let config = PerceptionTrainConfig {
        epochs: 12,
        batch_size: 8,
        learning_rate: 0.01,
        masks: tiny_masks(),
        crop_px: Some(16),
        ..PerceptionTrainConfig::new(PerceptionKind::Masks)
    };
    let random_accuracy = random_mask_accuracy(&valid);
    let dir = temp_dir("toy-masks-crops");
    let trained = trained_accuracy(&train, &valid, &config, &dir);
    assert!(
        trained > 70.0 && trained > random_accuracy + 30.0,
        "object cells labelled right: trained on crops {trained:.1}%, random {random_accuracy:.1}%"
    );
    // Crops that are not a multiple of 8 are refused before training.
    let odd = PerceptionTrainConfig {
        crop_px: Some(12),
        ..config
    };
    let err = train_perception(&train, &valid, &odd, &temp_dir("toy-odd"), &mut |_, _| {})
        .unwrap_err()
        .to_string();
    assert!(err.contains("crops of 12 px"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_tiny_encoder_learns_the_toy_scene_and_beats_its_random_self() {
    let targets = Targets::Presence { cells: 8 };
    let (train, valid) = (toy_set(0, 96, targets), toy_set(10_000, 32, targets));
    let config = PerceptionTrainConfig {
        epochs: 10,
        batch_size: 8,
        learning_rate: 0.01,
        encoder: tiny_encoder(),
        ..PerceptionTrainConfig::new(PerceptionKind::Encoder)
    };
    let device = Device::flex();
    let model = seeded(&device, 0, || {
        EncoderTrainer::init(&tiny_encoder(), &device)
    });
    let ids: Vec<usize> = (0..valid.len).collect();
    let random = encoder_loss(&model, &valid, &ids, true, &device);
    let random_loss = random.loss.into_scalar::<f32>() as f64;
    let dir = temp_dir("toy-encoder");
    let report = train_perception(&train, &valid, &config, &dir, &mut |_, _| {}).unwrap();
    let trained = report.epochs.last().unwrap().valid_loss.unwrap();
    assert!(
        trained < 0.5 * random_loss,
        "held-out loss: trained {trained:.4}, random {random_loss:.4}"
    );
    let encoder = FeatureEncoder::load(&dir).unwrap();
    assert_eq!(encoder.shape(), (16, 8));
    let (rgb, _, _) = toy_frame(1);
    let view = hearth_api::RgbView {
        width: SIDE as u32,
        height: SIDE as u32,
        data: &rgb,
    };
    assert_eq!(encoder.encode(&[view, view]).unwrap().len(), 2 * 16 * 8 * 8);
    // A mask run refuses to start from an encoder's weights, naming the folder.
    let masks = PerceptionTrainConfig {
        init: Some(dir.clone()),
        masks: tiny_masks(),
        ..PerceptionTrainConfig::new(PerceptionKind::Masks)
    };
    let mask_set = toy_set(
        0,
        8,
        Targets::ClassGrid {
            side: SIDE / 2,
            rule: CellLabels::Centre,
        },
    );
    let err = train_perception(
        &mask_set,
        &mask_set,
        &masks,
        &temp_dir("toy-init"),
        &mut |_, _| {},
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("not a masks one") && err.contains("toy-encoder"),
        "{err}"
    );
    // The mask model refuses an encoder's folder, and a corrupt weight file names itself.
    let err = MaskPredictor::load(&dir).unwrap_err().to_string();
    assert!(
        err.contains("config.json") && err.contains("encoder"),
        "{err}"
    );
    std::fs::write(dir.join("model.bpk"), b"not a model").unwrap();
    let err = FeatureEncoder::load(&dir).unwrap_err().to_string();
    assert!(err.contains("model.bpk"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_empty_dataset_folder_says_how_to_make_frames() {
    let dir = temp_dir("empty-frames");
    std::fs::create_dir_all(&dir).unwrap();
    let err = agent::perception::frames::labelled_episodes(&dir, "train")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("--frames --labels") && err.contains(&dir.display().to_string()),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
