//! `hearth perception`: train the visual encoder and the mask model on a dataset's frames, score
//! the mask model (mask IoU per class, interaction success in the loop), draw its masks.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use agent::perception::frames::{FrameSelection, LabelledFrames, Targets, load_frames};
use agent::perception::image::CellLabels;
use agent::perception::training::{
    PerceptionKind, PerceptionReport, PerceptionTrainConfig, train_perception,
};
use agent::perception::{
    MASK_CLASS_NAMES, MaskModelConfig, MaskPredictor, MaskSource, PerceivedExpertFactory,
};
use anyhow::Context;
use clap::{Args, Subcommand, ValueEnum};
use serde::Serialize;
use sim::output::{RgbImage, Series, line_chart, read_png, write_atomic, write_png};

#[derive(Subcommand)]
pub enum PerceptionCommand {
    /// Train the visual encoder or the mask model on a split's frames (made with
    /// `hearth gen --frames --labels`); resumable: rerun with the same arguments.
    Train(TrainArgs),
    /// Score a mask model on a split: mask IoU per class over its frames, and the expert's
    /// interactions and SR with the model's masks in the loop.
    Eval(EvalArgs),
    /// Draw a mask model's instances over a frame (PNG), one colour per class, and list them.
    Show(ShowArgs),
    /// Cache the frozen encoder's features of a split: per episode, `features.npy` (f16,
    /// `[steps + 1, 5, C, 7, 7]`: the five views (left, up, front, down, right) before each
    /// action and after the last); resumable: episodes that have it are skipped.
    Features(FeaturesArgs),
    /// Copy a model folder with its weights in half precision (f16), as shipped in
    /// assets/models; everything loads it as it loads the f32 original.
    Compact(CompactArgs),
    /// Linear probe of a frozen encoder: which classes a frame shows, from its features, trained
    /// on one split and scored on another, against the same network with random weights.
    Probe(ProbeArgs),
}

#[derive(Args)]
pub struct FeaturesArgs {
    /// The encoder folder. Default: the shipped `models/encoder` of the assets folder.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// The dataset folder `hearth gen` wrote.
    #[arg(long)]
    pub data: PathBuf,
    /// The split.
    #[arg(long)]
    pub split: String,
    /// Only the first N episodes.
    #[arg(long)]
    pub limit: Option<usize>,
    /// Worker threads. Default: one per core.
    #[arg(long)]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub env: super::EpisodeArgs,
}

#[derive(Args)]
pub struct CompactArgs {
    /// The model folder `hearth perception train` wrote.
    #[arg(long)]
    pub model: PathBuf,
    /// Where to write the f16 copy.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct ProbeArgs {
    /// The encoder folder. Default: the shipped `models/encoder` of the assets folder.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// The dataset folder (`hearth gen --frames --labels`).
    #[arg(long)]
    pub data: PathBuf,
    /// The split the probe is trained on.
    #[arg(long, default_value = "train")]
    pub train_split: String,
    /// The split it is scored on.
    #[arg(long, default_value = "valid_unseen")]
    pub split: String,
    /// At most this many frames of each split (every second frame of each episode).
    #[arg(long, default_value_t = 3000)]
    pub max_frames: usize,
    /// Passes of the probe's training.
    #[arg(long, default_value_t = 20)]
    pub epochs: usize,
    /// Write the results (JSON) here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Network {
    /// The visual encoder (C×7×7 features for the policies).
    Encoder,
    /// The instance-mask model.
    Masks,
}

#[derive(Args)]
pub struct TrainArgs {
    /// Which network.
    pub network: Network,
    /// The dataset folder (`hearth gen --frames --labels`).
    #[arg(long)]
    pub data: PathBuf,
    /// The split to train on (never an unseen one).
    #[arg(long, default_value = "train")]
    pub split: String,
    /// A split to score after each epoch (empty for none).
    #[arg(long, default_value = "valid_seen")]
    pub valid_split: String,
    /// The model folder (checkpoints, configuration, progress, learning curve).
    #[arg(long)]
    pub out: PathBuf,
    /// Passes over the training frames.
    #[arg(long, default_value_t = 6)]
    pub epochs: usize,
    /// Seed of the weights and the batch order.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Frames per batch.
    #[arg(long, default_value_t = 16)]
    pub batch_size: usize,
    /// Adam's learning rate at the start.
    #[arg(long, default_value_t = 0.002)]
    pub lr: f64,
    /// The learning rate falls along a half cosine to lr × this at the last batch (1:
    /// constant).
    #[arg(long, default_value_t = 0.05)]
    pub lr_decay_to: f64,
    /// Read every N-th frame of each episode.
    #[arg(long, default_value_t = 2)]
    pub every: usize,
    /// At most this many training frames.
    #[arg(long, default_value_t = 12_000)]
    pub max_frames: usize,
    /// Masks: weigh each class's pixels by (median class frequency / its frequency)^P, so
    /// small objects count (0: every pixel alike).
    #[arg(long, default_value_t = 0.5)]
    pub class_weight_power: f64,
    /// Masks: how each output cell is labelled: `centre` (the class at its centre, which
    /// misses some objects thinner than a cell) or `small-first` (the smallest object covering
    /// --small-share of the cell, else its most common class).
    #[arg(long, value_enum, default_value_t = CellLabelArg::Centre)]
    pub cell_labels: CellLabelArg,
    /// Masks, with `--cell-labels small-first`: the share of a cell an object must cover.
    #[arg(long, default_value_t = 0.25)]
    pub small_share: f32,
    /// Masks: start from this mask model folder's weights (fine-tuning) instead of fresh ones.
    #[arg(long)]
    pub init: Option<PathBuf>,
    /// Masks: the side of the network's input in pixels (frames are area-resized to it; the
    /// class grid is half of it). Default: 144.
    #[arg(long)]
    pub input_px: Option<usize>,
    /// Masks: train on random crops of this many input pixels instead of whole frames (a
    /// multiple of 8); held-out frames and inference see the whole frame.
    #[arg(long)]
    pub crop_px: Option<usize>,
}

/// `--cell-labels`.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum CellLabelArg {
    Centre,
    SmallFirst,
}

#[derive(Args)]
pub struct EvalArgs {
    /// The mask model folder. Default: the shipped `models/masks` of the assets folder.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// The dataset folder (frames and labels for the IoU; episodes for the loop).
    #[arg(long)]
    pub data: PathBuf,
    /// The split to score.
    #[arg(long, default_value = "valid_unseen")]
    pub split: String,
    /// Write the results (JSON) here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Episodes of the split run in the loop (all when unset).
    #[arg(long)]
    pub limit: Option<usize>,
    /// Worker threads for the loop. Default: one per core.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// The probability at which a class with no region of its own is reported as a weak
    /// instance, or `none`. Default: agent::perception::WEAK_THRESHOLD (0.1).
    #[arg(long, value_parser = parse_threshold)]
    pub weak_threshold: Option<Threshold>,
    #[command(flatten)]
    pub env: super::EpisodeArgs,
}

/// A probability threshold, or none.
#[derive(Clone, Copy, Debug)]
pub struct Threshold(pub Option<f32>);

/// `none` or a probability in [0, 1].
pub fn parse_threshold(s: &str) -> Result<Threshold, String> {
    if s == "none" {
        return Ok(Threshold(None));
    }
    match s.parse::<f32>() {
        Ok(p) if (0.0..=1.0).contains(&p) => Ok(Threshold(Some(p))),
        _ => Err(format!("{s:?} is neither `none` nor a probability in [0, 1]")),
    }
}

#[derive(Args)]
pub struct ShowArgs {
    /// The mask model folder. Default: the shipped `models/masks` of the assets folder.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// The frame (PNG, of the size the model was trained on).
    pub frame: PathBuf,
    /// Where to write the overlay (PNG).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(cmd: PerceptionCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        PerceptionCommand::Train(a) => run_train(a),
        PerceptionCommand::Eval(a) => run_eval(a),
        PerceptionCommand::Show(a) => run_show(a),
        PerceptionCommand::Probe(a) => run_probe(a),
        PerceptionCommand::Compact(a) => {
            let (before, after) = agent::perception::compact_perception(&a.model, &a.out)?;
            println!(
                "wrote {} (model.bpk: {before} bytes f32 -> {after} bytes f16)",
                a.out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        PerceptionCommand::Features(a) => super::features::run(a),
    }
}

fn targets_of(config: &PerceptionTrainConfig) -> (usize, Targets) {
    match config.kind {
        PerceptionKind::Masks => (
            config.masks.input_px,
            Targets::ClassGrid {
                side: config.masks.output_px(),
                rule: config.cell_labels,
            },
        ),
        PerceptionKind::Encoder => (
            config.encoder.input_px,
            Targets::Presence {
                cells: config.encoder.cells(),
            },
        ),
    }
}

fn load(
    data: &std::path::Path,
    split: &str,
    config: &PerceptionTrainConfig,
    selection: FrameSelection,
) -> anyhow::Result<LabelledFrames> {
    let (input_px, targets) = targets_of(config);
    let bar = super::dataset_dir::progress(1, "episodes");
    let frames = load_frames(
        data,
        split,
        input_px,
        targets,
        selection,
        &mut |done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        },
    )?;
    bar.finish_and_clear();
    Ok(frames)
}

fn run_train(a: TrainArgs) -> anyhow::Result<ExitCode> {
    let kind = match a.network {
        Network::Encoder => PerceptionKind::Encoder,
        Network::Masks => PerceptionKind::Masks,
    };
    anyhow::ensure!(
        !a.split.contains("unseen"),
        "--split {}: unseen scenes never enter training",
        a.split
    );
    anyhow::ensure!(
        a.small_share > 0.0 && a.small_share <= 1.0,
        "--small-share {}: a share of the cell in (0, 1]",
        a.small_share
    );
    anyhow::ensure!(
        a.input_px.is_none_or(|px| px % 8 == 0 && px > 0),
        "--input-px {:?}: the mask model's input is a multiple of 8 pixels",
        a.input_px
    );
    anyhow::ensure!(
        (a.init.is_none() && a.input_px.is_none() && a.crop_px.is_none())
            || kind == PerceptionKind::Masks,
        "--init, --input-px and --crop-px are the mask model's; the encoder's shape is fixed"
    );
    anyhow::ensure!(
        a.init.is_none() || kind == PerceptionKind::Masks,
        "--init fine-tunes a mask model; the encoder always starts fresh"
    );
    anyhow::ensure!(
        a.lr_decay_to > 0.0 && a.lr_decay_to <= 1.0,
        "--lr-decay-to {}: the final learning rate is a fraction in (0, 1] of the first",
        a.lr_decay_to
    );
    let config = PerceptionTrainConfig {
        epochs: a.epochs,
        seed: a.seed,
        batch_size: a.batch_size,
        learning_rate: a.lr,
        lr_decay_to: a.lr_decay_to,
        every: a.every,
        max_frames: a.max_frames,
        class_weight_power: a.class_weight_power,
        cell_labels: match a.cell_labels {
            CellLabelArg::Centre => CellLabels::Centre,
            CellLabelArg::SmallFirst => CellLabels::SmallFirst {
                min_share: a.small_share,
            },
        },
        init: a.init.clone(),
        crop_px: a.crop_px,
        masks: match a.input_px {
            Some(px) => MaskModelConfig::new().with_input_px(px),
            None => MaskModelConfig::new(),
        },
        ..PerceptionTrainConfig::new(kind)
    };
    let selection = FrameSelection {
        every: a.every,
        max_frames: a.max_frames,
    };
    let train = load(&a.data, &a.split, &config, selection)?;
    let valid = if a.valid_split.is_empty() {
        LabelledFrames::default()
    } else {
        let every = FrameSelection {
            every: a.every,
            max_frames: 2000,
        };
        load(&a.data, &a.valid_split, &config, every)?
    };
    eprintln!(
        "training the {} on {} frames of {} ({} held out from {})",
        kind.name(),
        train.len,
        a.split,
        valid.len,
        a.valid_split
    );
    let bar = super::dataset_dir::progress(1, "batches");
    let report = train_perception(&train, &valid, &config, &a.out, &mut |done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    })?;
    bar.finish_and_clear();
    print_epochs(&report);
    write_png(
        &a.out.join("learning_curve.png"),
        &learning_curve(kind, &report),
    )
    .context("learning curve")?;
    println!(
        "wrote {} (model.bpk, optimizer.bpk, config.json, progress.json, learning_curve.png)",
        a.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn print_epochs(report: &PerceptionReport) {
    println!(
        "{:>5} {:>10} {:>10} {:>10} {:>10}",
        "epoch", "loss", "valid", "valid %", "frames/s"
    );
    let opt = |v: Option<f64>, p: usize| v.map_or("-".into(), |v| format!("{v:.p$}"));
    for e in &report.epochs {
        println!(
            "{:>5} {:>10.4} {:>10} {:>10} {:>10.1}",
            e.epoch,
            e.train_loss,
            opt(e.valid_loss, 4),
            opt(e.valid_accuracy, 2),
            e.frames_per_s
        );
    }
}

fn learning_curve(kind: PerceptionKind, report: &PerceptionReport) -> RgbImage {
    let series = vec![
        Series {
            name: "train loss".into(),
            colour: [220, 40, 40],
            values: report.epochs.iter().map(|e| Some(e.train_loss)).collect(),
        },
        Series {
            name: "valid loss".into(),
            colour: [30, 160, 60],
            values: report.epochs.iter().map(|e| e.valid_loss).collect(),
        },
    ];
    let title = format!("hearth perception train {}", kind.name());
    line_chart(&title, "epoch", "loss", &series)
}

/// `perception eval`'s results.
#[derive(Serialize)]
struct PerceptionResults {
    split: String,
    frames: usize,
    /// Mean over classes of the per-pixel IoU of predicted and true class regions, percent.
    mask_iou: f64,
    /// Share of the expert's interactions that succeed with the model's masks, percent.
    interaction_success: f64,
    interactions: u64,
    /// Per action: (sent, succeeded).
    by_action: std::collections::BTreeMap<String, (u64, u64)>,
    /// Interactions for which nothing of the target's class was found.
    class_not_found: u64,
    /// The weak instances' probability threshold (`null`: none reported).
    weak_threshold: Option<f32>,
    /// The expert's success rate with the model's masks, percent.
    sr: f64,
    episodes: usize,
    by_class: std::collections::BTreeMap<String, ClassIou>,
    /// Every interaction the simulator refused, with what perception had chosen.
    failures: Vec<agent::perception::FailedInteraction>,
}

#[derive(Serialize)]
struct ClassIou {
    iou: f64,
    /// True pixels of the class over the frames.
    pixels: u64,
}

fn run_eval(a: EvalArgs) -> anyhow::Result<ExitCode> {
    let model = super::eval::model_dir(&a.model, "masks");
    let mut predictor = MaskPredictor::load(&model)?;
    if let Some(Threshold(t)) = a.weak_threshold {
        predictor = predictor.with_weak_threshold(t);
    }
    let weak_threshold = predictor.weak_threshold();
    let predictor = Arc::new(predictor);
    let (frames, inter, union, truth) = mask_iou(&a, &predictor)?;
    let mut by_class = std::collections::BTreeMap::new();
    for k in 1..MASK_CLASS_NAMES.len() {
        if truth[k] > 0 {
            by_class.insert(
                MASK_CLASS_NAMES[k].to_string(),
                ClassIou {
                    iou: 100.0 * inter[k] as f64 / union[k].max(1) as f64,
                    pixels: truth[k],
                },
            );
        }
    }
    let mask_iou = by_class.values().map(|c| c.iou).sum::<f64>() / by_class.len().max(1) as f64;
    let factory = PerceivedExpertFactory::new(MaskSource::Model(predictor));
    let eval_args = super::eval::EvalArgs {
        limit: a.limit,
        no_subgoals: true,
        jobs: a.jobs,
        masks: Some(model.clone()),
        ..super::eval::EvalArgs::defaults(
            super::eval::AgentKind::ExpertModelMasks,
            a.data.clone(),
            a.split.clone(),
            a.env.clone(),
        )
    };
    let metrics = super::eval::evaluate(&eval_args, &factory)?;
    let (sent, succeeded) = factory.tally.counts();
    let results = PerceptionResults {
        split: a.split.clone(),
        frames,
        mask_iou,
        interaction_success: hearth_api::percent(succeeded as f64, sent as f64),
        interactions: sent,
        by_action: factory.tally.by_action(),
        class_not_found: factory.tally.missing(),
        weak_threshold,
        sr: metrics.sr,
        episodes: metrics.episodes,
        by_class,
        failures: factory.tally.failures(),
    };
    println!(
        "{} frames of {}: mask IoU {:.2}% (mean of {} classes); {} interactions, {:.2}% succeed; SR {:.2}% on {} episodes",
        results.frames,
        results.split,
        results.mask_iou,
        results.by_class.len(),
        results.interactions,
        results.interaction_success,
        results.sr,
        results.episodes
    );
    for (action, (sent, ok)) in &results.by_action {
        println!(
            "{action:<20} {sent:>5} sent, {:>6.2}% succeed",
            hearth_api::percent(*ok as f64, *sent as f64)
        );
    }
    println!(
        "nothing of the target's class found: {} interactions",
        results.class_not_found
    );
    let mut rows: Vec<_> = results.by_class.iter().collect();
    rows.sort_by(|x, y| y.1.pixels.cmp(&x.1.pixels));
    println!("{:<20} {:>10} {:>8}", "class", "pixels", "IoU %");
    for (name, c) in rows.iter().take(30) {
        println!("{:<20} {:>10} {:>8.2}", name, c.pixels, c.iou);
    }
    if let Some(out) = &a.out {
        write_atomic(out, serde_json::to_string_pretty(&results)?.as_bytes())?;
        println!("wrote {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}

type Counts = (usize, Vec<u64>, Vec<u64>, Vec<u64>);

/// Per class over the split's frames: intersection and union of predicted and true pixels, and
/// true pixels.
fn mask_iou(a: &EvalArgs, predictor: &MaskPredictor) -> anyhow::Result<Counts> {
    use hearth_api::dataset::DatasetDir;
    use hearth_api::npy::read_npy_u8;
    let episodes = agent::perception::frames::labelled_episodes(&a.data, &a.split)?;
    let episodes = &episodes[..a.limit.unwrap_or(usize::MAX).min(episodes.len())];
    let k = MASK_CLASS_NAMES.len();
    let (mut inter, mut union, mut truth) = (vec![0u64; k], vec![0u64; k], vec![0u64; k]);
    let mut frames = 0;
    let bar = super::dataset_dir::progress(episodes.len() as u64, "episodes");
    for e in episodes {
        let read = |p: PathBuf| -> anyhow::Result<(Vec<usize>, Vec<u8>)> {
            let bytes = std::fs::read(&p).with_context(|| p.display().to_string())?;
            Ok(read_npy_u8(&bytes, &p.display().to_string())?)
        };
        let (shape, rgb) = read(DatasetDir::frames_npy(e))?;
        let (_, classes) = read(DatasetDir::classes_npy(e))?;
        let (n, h, w) = (shape[0], shape[1], shape[2]);
        for t in 0..n {
            let view = hearth_api::RgbView {
                width: w as u32,
                height: h as u32,
                data: &rgb[t * w * h * 3..(t + 1) * w * h * 3],
            };
            let (p, side) = predictor.probabilities(&view)?;
            let predicted = class_per_pixel(&p, side, w, h);
            for (&pr, &gt) in predicted.iter().zip(&classes[t * w * h..(t + 1) * w * h]) {
                let (pr, gt) = (pr as usize, gt as usize);
                truth[gt] += 1;
                if pr == gt {
                    inter[gt] += 1;
                    union[gt] += 1;
                } else {
                    union[gt] += 1;
                    union[pr] += 1;
                }
            }
            frames += 1;
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok((frames, inter, union, truth))
}

/// The most likely class of each frame pixel's grid cell.
fn class_per_pixel(probs: &[f32], side: usize, w: usize, h: usize) -> Vec<u8> {
    let cells = side * side;
    let classes = probs.len() / cells;
    let cell_class: Vec<u8> = (0..cells)
        .map(|c| {
            (0..classes)
                .max_by(|&a, &b| probs[a * cells + c].total_cmp(&probs[b * cells + c]))
                .unwrap_or(0) as u8
        })
        .collect();
    let mut out = vec![0u8; w * h];
    for y in 0..h {
        let row = (y * side / h).min(side - 1);
        for x in 0..w {
            out[y * w + x] = cell_class[row * side + (x * side / w).min(side - 1)];
        }
    }
    out
}

fn run_show(a: ShowArgs) -> anyhow::Result<ExitCode> {
    let predictor = MaskPredictor::load(&super::eval::model_dir(&a.model, "masks"))?;
    let image = read_png(&a.frame)?;
    let view = hearth_api::RgbView {
        width: image.width,
        height: image.height,
        data: &image.pixels,
    };
    let instances = predictor
        .instances(&view)
        .with_context(|| a.frame.display().to_string())?;
    let mut overlay = image.clone();
    println!("{:<20} {:>6} {:>8}", "class", "score", "pixels");
    for inst in &instances {
        let colour = class_colour(inst.class.index());
        for &[start, len] in &inst.mask.runs {
            for p in start as usize..(start + len) as usize {
                for c in 0..3 {
                    let v = &mut overlay.pixels[p * 3 + c];
                    *v = ((*v as u16 + colour[c] as u16) / 2) as u8;
                }
            }
        }
        println!(
            "{:<20} {:>6.2} {:>8}",
            inst.class.name(),
            inst.score,
            inst.pixels()
        );
    }
    write_png(&a.out, &overlay)?;
    println!("wrote {} ({} instances)", a.out.display(), instances.len());
    Ok(ExitCode::SUCCESS)
}

/// A distinct, stable colour per class.
fn class_colour(k: usize) -> [u8; 3] {
    let h = (k as u32).wrapping_mul(2_654_435_761);
    [
        (h >> 24) as u8 | 64,
        (h >> 16) as u8 | 64,
        (h >> 8) as u8 | 64,
    ]
}

fn run_probe(a: ProbeArgs) -> anyhow::Result<ExitCode> {
    use agent::perception::{FeatureEncoder, linear_probe};
    let model = super::eval::model_dir(&a.model, "encoder");
    let config = FeatureEncoder::config(&model)?;
    let trained = FeatureEncoder::load(&model)?;
    let selection = FrameSelection {
        every: 2,
        max_frames: a.max_frames,
    };
    let train = load(&a.data, &a.train_split, &config, selection)?;
    let test = load(&a.data, &a.split, &config, selection)?;
    let random = agent::perception::random_encoder(&config.encoder, config.seed);
    eprintln!(
        "probing on {} frames of {}, scoring on {} of {}",
        train.len, a.train_split, test.len, a.split
    );
    let t = linear_probe(trained.network(), &train, &test, a.epochs, 0)?;
    let r = linear_probe(&random, &train, &test, a.epochs, 0)?;
    println!(
        "{:<16} {:>10} {:>8} {:>8}",
        "features", "precision", "recall", "F1"
    );
    for (name, s) in [("trained", &t), ("random weights", &r)] {
        println!(
            "{:<16} {:>10.2} {:>8.2} {:>8.2}",
            name, s.precision, s.recall, s.f1
        );
    }
    if let Some(out) = &a.out {
        let json = serde_json::json!({
            "train_split": a.train_split, "split": a.split, "frames": t.frames,
            "trained": t, "random": r,
        });
        write_atomic(out, serde_json::to_string_pretty(&json)?.as_bytes())?;
        println!("wrote {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}
