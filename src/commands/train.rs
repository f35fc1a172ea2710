//! `hearth train mcr`: MCR-Agent's policies by imitation on a dataset's demonstrations, with
//! the five views' features cached by `hearth perception features`.

use std::path::PathBuf;
use std::process::ExitCode;

use agent::mcr::{Ablation, McrReport, McrTrainConfig, PolicyData, PolicyModule, train_policy};
use anyhow::Context;
use clap::{Args, Subcommand};
use sim::output::{RgbImage, Series, line_chart, stacked, write_png};

#[derive(Subcommand)]
pub enum TrainCommand {
    /// Train MCR-Agent's master (navigation) policy and its seven interaction policies on a
    /// split's demonstrations (every annotation, as ALFRED); each policy goes to OUT/<module>/.
    /// Seeded and resumable: rerun with the same arguments to continue.
    Mcr(McrArgs),
    /// The Seq2Seq baseline (ALFRED's): `train mcr --ablation seq2seq`, the flat policy on the
    /// egocentric view, one decoder for the action and the target class.
    Seq2seq(McrArgs),
    /// The MOCA baseline: `train mcr --ablation moca`, as Seq2Seq with a perception stream of
    /// its own for the target class.
    Moca(McrArgs),
    /// Copy a `train mcr` folder with every policy's weights in half precision (f16), as
    /// shipped in assets/models/mcr; the agent loads it as it loads the f32 original.
    Compact(CompactArgs),
}

#[derive(Args)]
pub struct CompactArgs {
    /// The policies' folder `hearth train mcr` wrote.
    #[arg(long)]
    pub model: PathBuf,
    /// Where the copy goes.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct McrArgs {
    /// The dataset folder (`hearth gen`, then `hearth perception features`).
    #[arg(long)]
    pub data: PathBuf,
    /// The policies' folder: one subfolder per policy.
    #[arg(long)]
    pub out: PathBuf,
    /// Which policy: nav, pickup, put, heat, cool, clean, slice, toggle, interact (the single
    /// interaction policy of `--ablation wo-mip`), or all (every policy of the ablation row).
    #[arg(long, default_value = "all")]
    pub module: String,
    /// The ablation table's row to train: full (MCR-Agent, row a), wo-oem (the master policy
    /// without the object encoding module and its subgoal monitor, b), wo-nih (the flat policy
    /// over the whole instruction, classes from the modular interaction policies, c), wo-mip
    /// (one interaction policy for every interaction subgoal, d), oem-only (the flat policy
    /// alone, e), nih-only (the hierarchy without the OEM, one interaction policy, f).
    #[arg(long, default_value = "full")]
    pub ablation: Ablation,
    /// Finished runs of other rows (same data, seed and recipe) whose policies this row
    /// shares: each policy configured alike there is copied instead of trained. Repeatable.
    #[arg(long)]
    pub reuse: Vec<PathBuf>,
    /// The training split (never an unseen one).
    #[arg(long, default_value = "train")]
    pub split: String,
    /// The split held out for the per-epoch scores (empty: none).
    #[arg(long, default_value = "valid_seen")]
    pub valid_split: String,
    /// Only the first N episodes of each split.
    #[arg(long)]
    pub limit: Option<usize>,
    /// Passes over the data.
    #[arg(long, default_value_t = 12)]
    pub epochs: usize,
    /// Sequences per batch.
    #[arg(long, default_value_t = 16)]
    pub batch_size: usize,
    /// Adam's initial learning rate.
    #[arg(long, default_value_t = 0.001)]
    pub lr: f64,
    /// The learning rate is multiplied by 0.1 every this many epochs (MCR-Agent: 10).
    #[arg(long, default_value_t = 10)]
    pub decay_epochs: usize,
    /// Seed of the weights, dropout and batch order.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Split each batch into this many shards whose gradients are computed side by side, one
    /// thread each up to the machine's cores, and added (dropout masks from a stream per
    /// shard). Results depend on this number, not on the cores; 1: one pass with burn's
    /// dropout.
    #[arg(long, default_value_t = 2)]
    pub grad_shards: usize,
    /// With `--module all`: score the whole agent closed-loop every this many epochs (and
    /// after the last) on `--eval-episodes` of `--eval-split`, into OUT/closed_loop.png and
    /// OUT/closed_loop/epoch_N.json; 0: never.
    #[arg(long, default_value_t = 2)]
    pub eval_every: usize,
    /// Episodes of the closed-loop scores.
    #[arg(long, default_value_t = 20)]
    pub eval_episodes: usize,
    /// The split of the closed-loop scores.
    #[arg(long, default_value = "valid_seen")]
    pub eval_split: String,
    /// The PCC the closed-loop scores and the DAgger rollouts read the instructions with.
    /// Default: the shipped `models/pcc-hearth`.
    #[arg(long)]
    pub pcc: Option<PathBuf>,
    /// The OEM the closed-loop scores and the DAgger rollouts read the instructions with.
    /// Default: the shipped `models/oem-hearth`.
    #[arg(long)]
    pub oem: Option<PathBuf>,
    #[command(flatten)]
    pub dagger: super::dagger::DaggerArgs,
    #[command(flatten)]
    pub env: super::EpisodeArgs,
}

pub fn run(cmd: TrainCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        TrainCommand::Mcr(a) => run_mcr(a),
        TrainCommand::Seq2seq(a) => run_mcr(baseline(a, Ablation::Seq2Seq)?),
        TrainCommand::Moca(a) => run_mcr(baseline(a, Ablation::Moca)?),
        TrainCommand::Compact(a) => {
            let (before, after) = agent::mcr::McrPolicies::compact(&a.model, &a.out)?;
            println!(
                "wrote {} (the policies' model.bpk: {before} bytes f32 -> {after} bytes f16)",
                a.out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// The arguments of a baseline's training: its row.
fn baseline(mut a: McrArgs, row: Ablation) -> anyhow::Result<McrArgs> {
    anyhow::ensure!(
        a.ablation == Ablation::Full,
        "--ablation is for `train mcr`; `train {row}` trains the {row} baseline"
    );
    a.ablation = row;
    Ok(a)
}

fn run_mcr(a: McrArgs) -> anyhow::Result<ExitCode> {
    anyhow::ensure!(
        !a.split.contains("unseen"),
        "--split {}: unseen scenes never enter training",
        a.split
    );
    anyhow::ensure!(
        a.dagger.shard.is_none() || a.dagger.dagger > 0,
        "--shard splits DAgger's rollouts: it needs --dagger ROUNDS"
    );
    let row = a.ablation.modules();
    let modules: Vec<PolicyModule> = if a.module == "all" {
        row.clone()
    } else {
        let m: PolicyModule = a.module.parse()?;
        anyhow::ensure!(
            row.contains(&m),
            "--module {m}: the {} row trains {}",
            a.ablation,
            row.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ")
        );
        vec![m]
    };
    let scored = a.eval_every > 0 && modules.len() == row.len();
    if scored {
        let episodes = sim::dataset::DatasetDir::new(&a.data).episodes(&a.eval_split)?;
        anyhow::ensure!(
            !episodes.is_empty(),
            "{}: no episodes of split {:?} for the closed-loop scores (make some with `hearth gen \
             --split {} --out {}`, or pass --eval-every 0)",
            a.data.display(),
            a.eval_split,
            a.eval_split,
            a.data.display()
        );
    }
    let train = PolicyData::load_all(&a.data, &a.split, &modules, a.limit)?;
    let valid = if a.valid_split.is_empty() {
        vec![PolicyData::empty(); modules.len()]
    } else {
        PolicyData::load_all(&a.data, &a.valid_split, &modules, a.limit)?
    };
    for (m, d) in modules.iter().zip(&train) {
        eprintln!(
            "{m}: {} training sequences of {}",
            d.sequences.len(),
            a.split
        );
    }
    // With --module all, a policy whose subgoals the data never has is left out (the agent
    // fails those subgoals); asked for by name, it is an error.
    let keep: Vec<bool> = modules
        .iter()
        .zip(&train)
        .map(|(m, d)| {
            let empty = d.sequences.is_empty() && modules.len() > 1 && m.interacts();
            if empty {
                eprintln!("{m}: no such subgoals in {}: not trained", a.split);
            }
            !empty
        })
        .collect();
    if a.dagger.shard.is_some() {
        anyhow::ensure!(
            super::dagger::trained_epochs(&a.out) >= a.epochs,
            "--shard: {} has no finished imitation run of {} epochs; train it first without \
             --shard",
            a.out.display(),
            a.epochs
        );
        dagger(&a, &modules, &train, &valid)?;
        return Ok(ExitCode::SUCCESS);
    }
    for ((&module, t), _) in modules.iter().zip(&train).zip(&keep).filter(|(_, k)| **k) {
        for from in &a.reuse {
            if reuse_module(&a, module, t, from)? {
                eprintln!(
                    "{module}: copied from {} (configured alike)",
                    from.display()
                );
                break;
            }
        }
    }
    // Round by round, every policy one epoch further, so that the whole agent can be scored
    // closed-loop as it learns.
    for epoch in 1..=a.epochs {
        for (((&module, t), v), _) in modules
            .iter()
            .zip(&train)
            .zip(&valid)
            .zip(&keep)
            .filter(|(_, k)| **k)
        {
            let report = train_module(&a, module, t, v, epoch, &a.out)
                .with_context(|| format!("the {module} policy"))?;
            if epoch == a.epochs {
                println!("{module}:");
                print_epochs(&report);
            }
        }
        if scored && (epoch % a.eval_every == 0 || epoch == a.epochs) {
            closed_loop(&a, epoch)?;
        }
    }
    println!("wrote {} (one folder per policy)", a.out.display());
    if a.dagger.dagger > 0 {
        dagger(&a, &modules, &train, &valid)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// DAgger's rounds over the master policy's data among `modules`' `train` and `valid`.
fn dagger(
    a: &McrArgs,
    modules: &[PolicyModule],
    train: &[PolicyData],
    valid: &[PolicyData],
) -> anyhow::Result<()> {
    let nav = modules
        .iter()
        .position(|m| *m == PolicyModule::Nav)
        .context("--dagger retrains the nav policy: train it (--module nav or all)")?;
    super::dagger::run_rounds(a, (&train[nav], &valid[nav]))
}

/// Trains one policy up to `epochs` into `root/<module>` (resuming what that folder holds).
pub fn train_module(
    a: &McrArgs,
    module: PolicyModule,
    train: &PolicyData,
    valid: &PolicyData,
    epochs: usize,
    root: &std::path::Path,
) -> anyhow::Result<McrReport> {
    let config = module_config(a, module, epochs);
    let out = root.join(module.name());
    let bar = super::dataset_dir::progress(1, module.name());
    let report = train_policy(train, valid, &config, &out, &mut |done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    })?;
    bar.finish_and_clear();
    write_png(&out.join("learning_curve.png"), &learning_curve(&report))
        .context("learning curve")?;
    Ok(report)
}

/// The training run of `module` up to `epochs` as the arguments and the ablation row define it.
fn module_config(a: &McrArgs, module: PolicyModule, epochs: usize) -> McrTrainConfig {
    a.ablation.configure(McrTrainConfig {
        epochs,
        batch_size: a.batch_size,
        learning_rate: a.lr,
        decay_epochs: a.decay_epochs,
        seed: a.seed,
        grad_shards: a.grad_shards,
        ..McrTrainConfig::for_module(module)
    })
}

/// Copies `from/<module>` into the output when it is this run's policy finished: the same
/// configuration, all `--epochs` done, on as many sequences and steps as `train` has. Whether
/// it copied (a folder the output already has is left to resume).
fn reuse_module(
    a: &McrArgs,
    module: PolicyModule,
    train: &PolicyData,
    from: &std::path::Path,
) -> anyhow::Result<bool> {
    let (src, dst) = (from.join(module.name()), a.out.join(module.name()));
    if dst.join("progress.json").exists() {
        return Ok(false);
    }
    let read = |name: &str| std::fs::read_to_string(src.join(name)).ok();
    let same_config = read("config.json")
        .and_then(|t| serde_json::from_str::<McrTrainConfig>(&t).ok())
        .is_some_and(|c| c == module_config(a, module, a.epochs));
    let report = read("progress.json").and_then(|t| serde_json::from_str::<McrReport>(&t).ok());
    let steps: usize = train.sequences.iter().map(|s| s.len()).sum();
    let finished = report.is_some_and(|r| {
        r.epochs.len() == a.epochs && r.sequences == train.sequences.len() && r.steps == steps
    });
    if !(same_config && finished) {
        return Ok(false);
    }
    let partial = a.out.join(format!(".{}.copying", module.name()));
    let _ = std::fs::remove_dir_all(&partial);
    std::fs::create_dir_all(&partial).with_context(|| partial.display().to_string())?;
    for entry in std::fs::read_dir(&src).with_context(|| src.display().to_string())? {
        let path = entry?.path();
        if path.is_file() {
            std::fs::copy(&path, partial.join(path.file_name().expect("a file name")))
                .with_context(|| path.display().to_string())?;
        }
    }
    std::fs::rename(&partial, &dst).with_context(|| dst.display().to_string())?;
    Ok(true)
}

/// Scores the agent of the policies as they stand after `epoch` (kept, so a rerun skips it) and
/// redraws the closed-loop curve.
fn closed_loop(a: &McrArgs, epoch: usize) -> anyhow::Result<()> {
    let dir = a.out.join("closed_loop");
    std::fs::create_dir_all(&dir).with_context(|| dir.display().to_string())?;
    let results = dir.join(format!("epoch_{epoch}.json"));
    if !results.exists() {
        let args = super::eval::EvalArgs {
            out: Some(results.clone()),
            limit: Some(a.eval_episodes),
            no_subgoals: true,
            mcr: Some(a.out.clone()),
            pcc: a.pcc.clone(),
            oem: a.oem.clone(),
            ..super::eval::EvalArgs::defaults(
                super::eval::AgentKind::Mcr,
                a.data.clone(),
                a.eval_split.clone(),
                a.env.clone(),
            )
        };
        let factory = super::eval::factory(&args)?;
        super::eval::evaluate(&args, factory.as_ref())?;
    }
    let mut points: Vec<(usize, f64, f64)> = Vec::new();
    for e in 1..=epoch {
        let path = dir.join(format!("epoch_{e}.json"));
        if let Ok(text) = std::fs::read_to_string(&path) {
            let m: sim::metrics::SplitMetrics =
                serde_json::from_str(&text).with_context(|| path.display().to_string())?;
            points.push((e, m.sr, m.gc));
        }
    }
    let at = |f: fn(&(usize, f64, f64)) -> f64| -> Vec<Option<f64>> {
        (1..=epoch)
            .map(|e| points.iter().find(|p| p.0 == e).map(f))
            .collect()
    };
    let series = vec![
        Series {
            name: "SR".into(),
            colour: [220, 40, 40],
            values: at(|p| p.1),
        },
        Series {
            name: "GC".into(),
            colour: [30, 90, 200],
            values: at(|p| p.2),
        },
    ];
    let title = format!(
        "MCR-Agent closed-loop: {} {} episodes x every annotation",
        a.eval_episodes, a.eval_split
    );
    write_png(
        &a.out.join("closed_loop.png"),
        &line_chart(&title, "epoch", "percent", &series),
    )
    .context("closed-loop curve")
}

fn print_epochs(report: &McrReport) {
    println!(
        "{:>5} {:>10} {:>10} {:>9} {:>9} {:>8}",
        "epoch", "loss", "valid", "action %", "class %", "seq/s"
    );
    let opt = |v: Option<f64>, p: usize| v.map_or("-".into(), |v| format!("{v:.p$}"));
    for e in &report.epochs {
        println!(
            "{:>5} {:>10.4} {:>10} {:>9} {:>9} {:>8.1}",
            e.epoch,
            e.train_loss,
            opt(e.valid_loss, 4),
            opt(e.valid_action_accuracy, 2),
            opt(e.valid_class_accuracy, 2),
            e.sequences_per_s
        );
    }
}

/// Loss per epoch above; held-out accuracy of the heads below.
fn learning_curve(report: &McrReport) -> RgbImage {
    let loss = vec![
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
    let accuracy = vec![
        Series {
            name: "action".into(),
            colour: [40, 80, 220],
            values: report
                .epochs
                .iter()
                .map(|e| e.valid_action_accuracy)
                .collect(),
        },
        Series {
            name: "class".into(),
            colour: [200, 120, 0],
            values: report
                .epochs
                .iter()
                .map(|e| e.valid_class_accuracy)
                .collect(),
        },
    ];
    let title = format!("hearth train mcr --module {}", report.module);
    stacked(&[
        line_chart(&title, "epoch", "loss", &loss),
        line_chart(&title, "epoch", "held-out accuracy %", &accuracy),
    ])
}
