//! `hearth lang`: train and evaluate MCR-Agent's language modules on ALFRED's human instructions.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use agent::alfred_data::read_split;
use agent::{
    Example, LangModule, LanguageModel, TrainConfig, evaluate, oem_examples, pcc_examples, train,
};
use anyhow::Context;
use clap::{Args, Subcommand};
use sim::output::{RgbImage, Series, line_chart, stacked, write_atomic, write_png};

#[derive(Subcommand)]
pub enum LangCommand {
    /// Train a module (pcc or oem) on a split; resumable: rerun with the same arguments.
    Train(TrainArgs),
    /// Score a trained module on a split: accuracy, exact match and a per-class summary.
    Eval(EvalArgs),
    /// Copy a model folder with its weights in half precision (f16): half the size, and
    /// `lang eval` and the agent load it as they load the f32 original.
    Compact(CompactArgs),
}

#[derive(Args)]
pub struct CompactArgs {
    /// The model folder `hearth lang train` wrote.
    #[arg(long)]
    pub model: PathBuf,
    /// Where to write the f16 copy (may be the same folder, to compact in place).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct TrainArgs {
    /// pcc (instruction → subgoal type) or oem (subtask language → object class).
    pub module: LangModule,
    /// ALFRED data: a folder with `<split>.jsonl.gz`, a `.jsonl.gz` file, or a release tree.
    #[arg(long)]
    pub data: PathBuf,
    /// The split to train on.
    #[arg(long, default_value = "train")]
    pub split: String,
    /// A split to report accuracy on after each epoch (empty for none).
    #[arg(long, default_value = "valid_seen")]
    pub valid_split: String,
    /// The model folder (checkpoints, vocabulary, classes, configuration, learning curve).
    #[arg(long)]
    pub out: PathBuf,
    /// Passes over the training data.
    #[arg(long, default_value_t = 3)]
    pub epochs: usize,
    /// Seed of the weights and the batch order.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// LSTM hidden units per direction (the paper: 512).
    #[arg(long, default_value_t = 128)]
    pub hidden: usize,
    /// Examples per batch.
    #[arg(long, default_value_t = 64)]
    pub batch_size: usize,
    /// Adam's learning rate.
    #[arg(long, default_value_t = 0.002)]
    pub lr: f64,
}

#[derive(Args)]
pub struct EvalArgs {
    /// pcc or oem.
    pub module: LangModule,
    /// The model folder `hearth lang train` wrote.
    #[arg(long)]
    pub model: PathBuf,
    /// ALFRED data, as for training.
    #[arg(long)]
    pub data: PathBuf,
    /// The split to score.
    #[arg(long, default_value = "valid_seen")]
    pub split: String,
    /// Write the results (JSON) here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn run(cmd: LangCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        LangCommand::Train(a) => run_train(a),
        LangCommand::Eval(a) => run_eval(a),
        LangCommand::Compact(a) => {
            let (before, after) = agent::compact(&a.model, &a.out)?;
            println!(
                "wrote {} (model.bpk: {before} bytes f32 -> {after} bytes f16)",
                a.out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn examples(module: LangModule, data: &Path, split: &str) -> anyhow::Result<Vec<Example>> {
    let trajs = read_split(data, split)?;
    Ok(match module {
        LangModule::Pcc => pcc_examples(&trajs),
        LangModule::Oem => oem_examples(&trajs),
    })
}

fn run_train(a: TrainArgs) -> anyhow::Result<ExitCode> {
    let train_set = examples(a.module, &a.data, &a.split)?;
    let valid_set = if a.valid_split.is_empty() {
        Vec::new()
    } else {
        examples(a.module, &a.data, &a.valid_split)?
    };
    let config = TrainConfig {
        epochs: a.epochs,
        seed: a.seed,
        hidden: a.hidden,
        batch_size: a.batch_size,
        learning_rate: a.lr,
        ..TrainConfig::new(a.module)
    };
    eprintln!(
        "training {:?} on {} examples of {} ({} held out from {})",
        a.module,
        train_set.len(),
        a.split,
        valid_set.len(),
        a.valid_split
    );
    let bar = super::dataset_dir::progress(1, "batches");
    let report = train(
        &train_set,
        &valid_set,
        &config,
        &a.out,
        &mut |done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        },
    )?;
    bar.finish_and_clear();
    println!(
        "{:>5} {:>10} {:>10} {:>10} {:>12}",
        "epoch", "loss", "train %", "valid %", "examples/s"
    );
    for e in &report.epochs {
        let v = e
            .valid_accuracy
            .map(|v| format!("{v:.2}"))
            .unwrap_or_else(|| "-".into());
        println!(
            "{:>5} {:>10.4} {:>10.2} {:>10} {:>12.0}",
            e.epoch, e.train_loss, e.train_accuracy, v, e.examples_per_s
        );
    }
    write_png(&a.out.join("learning_curve.png"), &learning_curve(&report, a.module))
        .context("learning curve")?;
    println!(
        "wrote {} (model.bpk, vocab.json, classes.json, config.json, progress.json, learning_curve.png)",
        a.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn run_eval(a: EvalArgs) -> anyhow::Result<ExitCode> {
    let model = LanguageModel::load(&a.model)?;
    anyhow::ensure!(
        model.config.module == a.module,
        "{} holds a {:?} model, not {:?}",
        a.model.display(),
        model.config.module,
        a.module
    );
    let set = examples(a.module, &a.data, &a.split)?;
    let r = evaluate(&model, &set, &a.split);
    println!(
        "{:?} on {}: {} examples, accuracy {:.2}%, exact match per annotation {:.2}%",
        r.module, r.split, r.examples, r.accuracy, r.exact_match
    );
    println!(
        "{:<24} {:>8} {:>9} most often taken for",
        "class", "examples", "accuracy"
    );
    let mut rows: Vec<_> = r.confusion.iter().collect();
    rows.sort_by(|x, y| y.1.examples.cmp(&x.1.examples).then(x.0.cmp(y.0)));
    for (class, s) in rows.iter().take(25) {
        println!(
            "{:<24} {:>8} {:>8.1}% {}",
            class,
            s.examples,
            100.0 * s.correct as f64 / s.examples.max(1) as f64,
            s.most_confused_with.as_deref().unwrap_or("-")
        );
    }
    if let Some(out) = &a.out {
        write_atomic(out, serde_json::to_string_pretty(&r)?.as_bytes())?;
        println!("wrote {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// Loss per epoch above; train and held-out accuracy below.
fn learning_curve(report: &agent::TrainReport, module: LangModule) -> RgbImage {
    let loss = vec![Series {
        name: "train loss".into(),
        colour: [220, 40, 40],
        values: report.epochs.iter().map(|e| Some(e.train_loss)).collect(),
    }];
    let accuracy = vec![
        Series {
            name: "train".into(),
            colour: [40, 80, 220],
            values: report.epochs.iter().map(|e| Some(e.train_accuracy)).collect(),
        },
        Series {
            name: "held out".into(),
            colour: [30, 160, 60],
            values: report.epochs.iter().map(|e| e.valid_accuracy).collect(),
        },
    ];
    let title = format!("hearth lang train {module:?}").to_lowercase();
    stacked(&[
        line_chart(&title, "epoch", "loss", &loss),
        line_chart(&title, "epoch", "accuracy %", &accuracy),
    ])
}
