//! `hearth dataset`: questions about a generated dataset as a whole.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand};
use sim::dataset::{DatasetDir, TrajData};
use sim::task::{AlfredTasks, Coverage, TaskParams, TypeCoverage, coverage};

#[derive(Subcommand)]
pub enum DatasetCommand {
    /// Compare a dataset's tasks with ALFRED's training tasks: shares of object and parent
    /// receptacle types, their total-variation distances, the types either side never uses.
    Coverage(CoverageArgs),
}

#[derive(Args)]
pub struct CoverageArgs {
    /// Dataset folder written by `hearth gen`.
    #[arg(long)]
    pub data: PathBuf,
    /// Splits to report (default: every split the dataset has).
    #[arg(long)]
    pub split: Vec<String>,
    /// Also write the full report (every type's shares) as JSON here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print every type's shares, not only the summary.
    #[arg(long)]
    pub types: bool,
    /// Fail (exit 1) when a distance exceeds this.
    #[arg(long)]
    pub max_tv: Option<f64>,
}

pub fn run(cmd: DatasetCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        DatasetCommand::Coverage(args) => run_coverage(args),
    }
}

/// A split's tasks, read from its episodes' traj_data.json.
fn split_tasks(data: &DatasetDir, split: &str) -> anyhow::Result<Vec<TaskParams>> {
    data.episodes(split)?
        .iter()
        .map(|e| Ok(TrajData::load(e)?.task()))
        .collect()
}

fn list(names: &[String]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

fn print_types(what: &str, c: &TypeCoverage) {
    println!("  {what:<24} {:>8} {:>8}", "ALFRED %", "Hearth %");
    for s in &c.shares {
        println!(
            "  {:<24} {:>8.2} {:>8.2}",
            s.name, s.alfred_pct, s.hearth_pct
        );
    }
}

fn run_coverage(args: CoverageArgs) -> anyhow::Result<ExitCode> {
    let data = DatasetDir::new(&args.data);
    let splits: Vec<String> = if args.split.is_empty() {
        super::dataset_dir::dataset_splits(&args.data)
    } else {
        args.split.clone()
    };
    anyhow::ensure!(
        !splits.is_empty(),
        "{}: no split folders (is it a dataset written by `hearth gen`?)",
        args.data.display()
    );
    let alfred = AlfredTasks::bundled();
    let mut reports: Vec<Coverage> = Vec::new();
    for split in &splits {
        let tasks = split_tasks(&data, split)?;
        anyhow::ensure!(
            !tasks.is_empty(),
            "{}: split {split} has no episodes",
            args.data.display()
        );
        reports.push(coverage(split, &tasks, alfred));
    }
    println!(
        "against ALFRED's {} training tasks (total-variation distance: 0 same, 1 disjoint)",
        alfred.total()
    );
    println!(
        "| split | tasks | objects TV | parents TV | object types missing | parent types missing |"
    );
    println!("|---|---:|---:|---:|---|---|");
    for r in &reports {
        println!(
            "| {} | {} | {:.3} | {:.3} | {} | {} |",
            r.split,
            r.tasks,
            r.objects.tv_distance,
            r.parents.tv_distance,
            list(&r.objects.missing),
            list(&r.parents.missing)
        );
    }
    for r in &reports {
        if !r.objects.extra.is_empty() || !r.parents.extra.is_empty() {
            println!(
                "{}: types ALFRED's tasks never use: objects {}; parents {}",
                r.split,
                list(&r.objects.extra),
                list(&r.parents.extra)
            );
        }
        if args.types {
            println!("{}:", r.split);
            print_types("object", &r.objects);
            print_types("parent", &r.parents);
        }
    }
    if let Some(out) = &args.out {
        sim::output::write_atomic(out, serde_json::to_string_pretty(&reports)?.as_bytes())?;
        println!("wrote {}", out.display());
    }
    if let Some(max) = args.max_tv {
        let over: Vec<String> = reports
            .iter()
            .flat_map(|r| {
                [
                    ("objects", r.objects.tv_distance),
                    ("parents", r.parents.tv_distance),
                ]
                .into_iter()
                .filter(|(_, tv)| *tv > max)
                .map(|(what, tv)| format!("{} {what} {tv:.3}", r.split))
            })
            .collect();
        if !over.is_empty() {
            eprintln!("distance above {max}: {}", over.join(", "));
            return Ok(ExitCode::from(1));
        }
    }
    Ok(ExitCode::SUCCESS)
}
