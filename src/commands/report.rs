//! `hearth report ablations`: finished evaluations of the ablation table's rows, over seeds,
//! into the README's Markdown tables (mean and standard deviation, as the paper reports them)
//! and JSON; `hearth report curves`: runs' closed-loop scores per epoch as one figure (the
//! paper's learning-efficiency comparison of the hierarchical and the flat agent).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Subcommand};
use serde::Serialize;
use sim::metrics::SplitMetrics;

#[derive(Subcommand)]
pub enum ReportCommand {
    /// Collect `RUNS/<row>/seed<k>/<split>.json` (what `hearth eval --out` wrote for each row
    /// and seed) into OUT/ablations.md and OUT/ablations.json, and print the tables.
    Ablations(AblationArgs),
    /// The learning-efficiency figure: each run's closed-loop SR and GC per epoch (what `train
    /// mcr --eval-every K` scored into RUN/closed_loop/), as one PNG, and a table.
    Curves(CurvesArgs),
}

#[derive(Args)]
pub struct CurvesArgs {
    /// A run to draw, as LABEL=DIR (a `train mcr` folder with closed_loop/epoch_N.json).
    /// Repeat for each run.
    #[arg(long = "run", required = true)]
    pub runs: Vec<String>,
    /// The PNG to write.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct AblationArgs {
    /// The folder of rows: `<row>/seed<k>/valid_seen.json` and `valid_unseen.json`, rows named
    /// full, wo-oem, wo-nih, wo-mip, oem-only, nih-only, seq2seq, moca, wo-lem, oracle.
    #[arg(long)]
    pub runs: PathBuf,
    /// Where the tables go.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(cmd: ReportCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        ReportCommand::Curves(a) => curves(&a),
        ReportCommand::Ablations(a) => {
            let rows = collect(&a.runs, &a.out)?;
            anyhow::ensure!(
                !rows.is_empty(),
                "{}: no evaluations found (expected <row>/seed<k>/valid_unseen.json)",
                a.runs.display()
            );
            std::fs::create_dir_all(&a.out).with_context(|| a.out.display().to_string())?;
            let markdown = markdown(&rows);
            let md = a.out.join("ablations.md");
            std::fs::write(&md, &markdown).with_context(|| md.display().to_string())?;
            let json = a.out.join("ablations.json");
            std::fs::write(&json, serde_json::to_string_pretty(&rows)?)
                .with_context(|| json.display().to_string())?;
            print!("{markdown}");
            println!("wrote {} and {}", md.display(), json.display());
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// One run's closed-loop scores: (epoch, SR, GC), and the split and runs they were scored on.
fn closed_loop_scores(dir: &Path) -> anyhow::Result<(Vec<(usize, f64, f64)>, String, usize)> {
    let folder = dir.join("closed_loop");
    let mut points = Vec::new();
    let mut about = (String::new(), 0);
    for entry in std::fs::read_dir(&folder).with_context(|| {
        format!(
            "{}: no closed-loop scores (train with --eval-every K)",
            folder.display()
        )
    })? {
        let path = entry?.path();
        let Some(epoch) = path
            .file_stem()
            .and_then(|s| s.to_str())
            .and_then(|s| s.strip_prefix("epoch_"))
            .and_then(|s| s.parse::<usize>().ok())
        else {
            continue;
        };
        let text = std::fs::read_to_string(&path).with_context(|| path.display().to_string())?;
        let m: SplitMetrics = serde_json::from_str(&text)
            .with_context(|| format!("{}: not `hearth eval` results", path.display()))?;
        about = (m.split.clone(), m.episodes);
        points.push((epoch, m.sr, m.gc));
    }
    anyhow::ensure!(!points.is_empty(), "{}: no epoch_N.json", folder.display());
    points.sort_by_key(|p| p.0);
    Ok((points, about.0, about.1))
}

fn curves(a: &CurvesArgs) -> anyhow::Result<ExitCode> {
    use sim::output::{Series, line_chart, stacked, write_png};
    const COLOURS: [[u8; 3]; 6] = [
        [220, 40, 40],
        [30, 90, 200],
        [30, 150, 60],
        [200, 120, 0],
        [130, 50, 170],
        [90, 90, 90],
    ];
    let mut runs = Vec::new();
    for spec in &a.runs {
        let (label, dir) = spec
            .split_once('=')
            .with_context(|| format!("--run {spec:?}: expected LABEL=DIR"))?;
        let (points, split, episodes) = closed_loop_scores(Path::new(dir))?;
        runs.push((label.to_string(), points, split, episodes));
    }
    let last = runs
        .iter()
        .flat_map(|r| r.1.iter().map(|p| p.0))
        .max()
        .unwrap_or(0);
    let series = |pick: fn(&(usize, f64, f64)) -> f64| -> Vec<Series> {
        runs.iter()
            .enumerate()
            .map(|(k, (label, points, _, _))| Series {
                name: label.clone(),
                colour: COLOURS[k % COLOURS.len()],
                values: (1..=last)
                    .map(|e| points.iter().find(|p| p.0 == e).map(pick))
                    .collect(),
            })
            .collect()
    };
    let about: Vec<String> = runs
        .iter()
        .map(|r| format!("{} runs of {}", r.3, r.2))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let title = format!("Closed-loop learning efficiency ({})", about.join("; "));
    let image = stacked(&[
        line_chart(&title, "epoch", "success rate %", &series(|p| p.1)),
        line_chart(&title, "epoch", "goal conditions %", &series(|p| p.2)),
    ]);
    write_png(&a.out, &image).with_context(|| a.out.display().to_string())?;
    println!("| run | epoch | SR | GC |\n|---|---:|---:|---:|");
    for (label, points, _, _) in &runs {
        for (e, sr, gc) in points {
            println!("| {label} | {e} | {sr:.2} | {gc:.2} |");
        }
    }
    println!("wrote {}", a.out.display());
    Ok(ExitCode::SUCCESS)
}

/// A row of the paper's ablation table (or an evaluation switch of the full agent).
struct RowSpec {
    name: &'static str,
    label: &'static str,
    /// The paper's row letter, and its components (MIP, NIH, OEM).
    paper: Option<(char, [bool; 3])>,
    /// The paper's valid_unseen SR for the row (its Table of ablations, mean of 5 seeds).
    paper_unseen_sr: Option<f64>,
    /// What the evaluation's agent name must contain (rows that are evaluation switches).
    agent_has: Option<&'static str>,
}

const ROWS: [RowSpec; 10] = [
    RowSpec {
        name: "full",
        label: "MCR-Agent",
        paper: Some(('a', [true, true, true])),
        paper_unseen_sr: Some(20.08),
        agent_has: None,
    },
    RowSpec {
        name: "wo-oem",
        label: "w/o OEM",
        paper: Some(('b', [true, true, false])),
        paper_unseen_sr: Some(13.31),
        agent_has: None,
    },
    RowSpec {
        name: "wo-nih",
        label: "w/o NIH",
        paper: Some(('c', [true, false, true])),
        paper_unseen_sr: Some(12.43),
        agent_has: None,
    },
    RowSpec {
        name: "wo-mip",
        label: "w/o MIP",
        paper: Some(('d', [false, true, true])),
        paper_unseen_sr: Some(15.82),
        agent_has: None,
    },
    RowSpec {
        name: "oem-only",
        label: "OEM only",
        paper: Some(('e', [false, false, true])),
        paper_unseen_sr: Some(7.45),
        agent_has: None,
    },
    RowSpec {
        name: "nih-only",
        label: "NIH only",
        paper: Some(('f', [false, true, false])),
        paper_unseen_sr: Some(10.30),
        agent_has: None,
    },
    RowSpec {
        name: "seq2seq",
        label: "Seq2Seq",
        paper: None,
        paper_unseen_sr: None,
        agent_has: Some("seq2seq"),
    },
    RowSpec {
        name: "moca",
        label: "MOCA",
        paper: None,
        paper_unseen_sr: None,
        agent_has: Some("moca"),
    },
    RowSpec {
        name: "wo-lem",
        label: "w/o LEM",
        paper: None,
        paper_unseen_sr: None,
        agent_has: Some("-lem"),
    },
    RowSpec {
        name: "oracle",
        label: "oracle perception",
        paper: None,
        paper_unseen_sr: None,
        agent_has: Some("oracle"),
    },
];

const SPLITS: [&str; 2] = ["valid_seen", "valid_unseen"];

/// A mean over seeds and the seeds' sample standard deviation (none from one seed).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spread {
    pub mean: f64,
    pub sd: Option<f64>,
    pub n: usize,
}

impl Spread {
    pub fn of(values: &[f64]) -> Option<Spread> {
        let n = values.len();
        if n == 0 {
            return None;
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let sd = (n > 1).then(|| {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        });
        Some(Spread { mean, sd, n })
    }

    /// `34.39 (0.20)`, or `34.39` from one seed.
    fn cell(s: Option<&Spread>) -> String {
        match s {
            None => "–".into(),
            Some(Spread {
                mean, sd: Some(sd), ..
            }) => format!("{mean:.2} ({sd:.2})"),
            Some(Spread { mean, .. }) => format!("{mean:.2}"),
        }
    }
}

/// One split's scores of a row over its seeds.
#[derive(Clone, Debug, Serialize)]
pub struct SplitSpread {
    pub runs_per_seed: Vec<usize>,
    pub sr: Spread,
    pub gc: Spread,
    pub plwsr: Spread,
    pub plwgc: Spread,
    /// SR per task type.
    pub by_task_type: BTreeMap<String, Spread>,
}

/// A row's results.
#[derive(Clone, Debug, Serialize)]
pub struct RowResult {
    pub row: String,
    pub label: String,
    pub seeds: Vec<u64>,
    pub splits: BTreeMap<String, SplitSpread>,
}

/// Every row folder of `runs`, in the table's order (`out`, where the tables go, may be one of
/// its folders).
pub fn collect(runs: &Path, out: &Path) -> anyhow::Result<Vec<RowResult>> {
    let mut found = Vec::new();
    let out = out.canonicalize().ok();
    for entry in std::fs::read_dir(runs).with_context(|| runs.display().to_string())? {
        let path = entry?.path();
        if !path.is_dir() || path.canonicalize().ok() == out {
            continue;
        }
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default()
            .to_string();
        let Some(k) = ROWS.iter().position(|r| r.name == name) else {
            anyhow::bail!(
                "{}: no such row (one of {})",
                path.display(),
                ROWS.iter().map(|r| r.name).collect::<Vec<_>>().join(", ")
            );
        };
        if let Some(row) = row_result(&ROWS[k], &path)? {
            found.push((k, row));
        }
    }
    found.sort_by_key(|(k, _)| *k);
    Ok(found.into_iter().map(|(_, r)| r).collect())
}

/// The seeds' evaluations of one row; `None` when it has none yet.
fn row_result(spec: &RowSpec, dir: &Path) -> anyhow::Result<Option<RowResult>> {
    let mut seeds: Vec<(u64, PathBuf)> = Vec::new();
    for entry in std::fs::read_dir(dir).with_context(|| dir.display().to_string())? {
        let path = entry?.path();
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default();
        if let Some(seed) = name
            .strip_prefix("seed")
            .and_then(|s| s.parse::<u64>().ok())
            && path.is_dir()
        {
            seeds.push((seed, path));
        }
    }
    seeds.sort();
    let mut splits = BTreeMap::new();
    let mut used = Vec::new();
    for split in SPLITS {
        let mut results = Vec::new();
        for (seed, path) in &seeds {
            let file = path.join(format!("{split}.json"));
            if !file.is_file() {
                continue;
            }
            let text =
                std::fs::read_to_string(&file).with_context(|| file.display().to_string())?;
            let m: SplitMetrics = serde_json::from_str(&text)
                .with_context(|| format!("{}: not `hearth eval` results", file.display()))?;
            anyhow::ensure!(
                m.split == split,
                "{}: results of split {:?}, not {split}",
                file.display(),
                m.split
            );
            if let Some(part) = spec.agent_has {
                anyhow::ensure!(
                    m.agent.contains(part),
                    "{}: agent {:?} is not the {} row's (its name has {part:?})",
                    file.display(),
                    m.agent,
                    spec.name
                );
            }
            if !used.contains(seed) {
                used.push(*seed);
            }
            results.push(m);
        }
        if let Some(s) = split_spread(&results) {
            splits.insert(split.to_string(), s);
        }
    }
    used.sort();
    Ok((!splits.is_empty()).then(|| RowResult {
        row: spec.name.into(),
        label: spec.label.into(),
        seeds: used,
        splits,
    }))
}

fn split_spread(results: &[SplitMetrics]) -> Option<SplitSpread> {
    let of = |f: fn(&SplitMetrics) -> f64| Spread::of(&results.iter().map(f).collect::<Vec<_>>());
    let mut types: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for m in results {
        for (t, set) in &m.by_task_type {
            types.entry(t.clone()).or_default().push(set.sr);
        }
    }
    Some(SplitSpread {
        runs_per_seed: results.iter().map(|m| m.episodes).collect(),
        sr: of(|m| m.sr)?,
        gc: of(|m| m.gc)?,
        plwsr: of(|m| m.plwsr)?,
        plwgc: of(|m| m.plwgc)?,
        by_task_type: types
            .into_iter()
            .filter_map(|(t, v)| Some((t, Spread::of(&v)?)))
            .collect(),
    })
}

/// The ablation table and the per-task-type table.
pub fn markdown(rows: &[RowResult]) -> String {
    let mut s = String::from(
        "| # | row | MIP | NIH | OEM | seeds | seen SR | seen GC | unseen SR | unseen GC | unseen PLWSR | Δ unseen SR | paper unseen SR |\n\
         |---|---|:-:|:-:|:-:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let full_sr = rows
        .iter()
        .find(|r| r.row == "full")
        .and_then(|r| r.splits.get("valid_unseen"))
        .map(|s| s.sr.mean);
    for r in rows {
        let spec = ROWS.iter().find(|s| s.name == r.row).expect("a known row");
        let mark = |b: bool| if b { "✓" } else { "✗" };
        let (letter, parts) = match spec.paper {
            Some((c, p)) => (format!("{c})"), p.map(mark).map(String::from)),
            None => ("".into(), ["".into(), "".into(), "".into()]),
        };
        let seen = r.splits.get("valid_seen");
        let unseen = r.splits.get("valid_unseen");
        let delta = match (unseen, full_sr) {
            (Some(u), Some(f)) if r.row != "full" => format!("{:+.2}", u.sr.mean - f),
            _ => "".into(),
        };
        s.push_str(&format!(
            "| {letter} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {delta} | {} |\n",
            r.label,
            parts[0],
            parts[1],
            parts[2],
            r.seeds.len(),
            Spread::cell(seen.map(|s| &s.sr)),
            Spread::cell(seen.map(|s| &s.gc)),
            Spread::cell(unseen.map(|s| &s.sr)),
            Spread::cell(unseen.map(|s| &s.gc)),
            Spread::cell(unseen.map(|s| &s.plwsr)),
            spec.paper_unseen_sr
                .map_or(String::new(), |v| format!("{v:.2}")),
        ));
    }
    s.push_str("\nvalid_unseen SR per task type (mean over seeds):\n\n");
    let types: std::collections::BTreeSet<&String> = rows
        .iter()
        .filter_map(|r| r.splits.get("valid_unseen"))
        .flat_map(|s| s.by_task_type.keys())
        .collect();
    s.push_str("| task type |");
    for r in rows {
        s.push_str(&format!(" {} |", r.label));
    }
    s.push_str("\n|---|");
    s.push_str(&"---:|".repeat(rows.len()));
    s.push('\n');
    for t in types {
        s.push_str(&format!("| {t} |"));
        for r in rows {
            let v = r
                .splits
                .get("valid_unseen")
                .and_then(|u| u.by_task_type.get(t));
            s.push_str(&format!(
                " {} |",
                v.map_or("–".into(), |v| format!("{:.2}", v.mean))
            ));
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spreads_are_the_mean_and_the_sample_deviation_of_the_seeds() {
        let s = Spread::of(&[20.0, 22.0, 24.0]).unwrap();
        assert_eq!((s.mean, s.sd, s.n), (22.0, Some(2.0), 3));
        assert_eq!(Spread::cell(Some(&s)), "22.00 (2.00)");
        let one = Spread::of(&[20.0]).unwrap();
        assert_eq!(Spread::cell(Some(&one)), "20.00");
        assert!(Spread::of(&[]).is_none());
    }
}
