//! `hearth gen`: expert demonstrations of a split as an ALFRED-style dataset.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use sim::dataset::DatasetDir;
use sim::output::{GenSpec, generate_split, pending};

use super::dataset_dir::{load_scenes, progress, splits_manifest};

#[derive(Args)]
pub struct GenArgs {
    /// The split: train, valid_seen, valid_unseen, test_unseen, or one that `--scenes` names
    /// (`all` for a folder of scene files without a splits.ron).
    #[arg(long)]
    pub split: String,
    /// Episodes in the split (indices 0..N; a shard makes its share of them).
    #[arg(long)]
    pub episodes: u64,
    /// The dataset folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads. Default: one per core.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Make only the indices i with i mod N = I, as `I/N` (for Slurm or Kubernetes job arrays;
    /// shards writing into one folder merge by themselves).
    #[arg(long, default_value = "0/1")]
    pub shard: Shard,
    /// Also write every step's frame (PNG files and one frames.npy array per episode).
    #[arg(long)]
    pub frames: bool,
    /// With --frames, also write each frame's labels: classes.npy (per-pixel mask class ids,
    /// u8, the 119 of MOCA) and depth_mm.npy (u16 millimetres), for training perception.
    #[arg(long, requires = "frames")]
    pub labels: bool,
    /// With --frames, also write the five surround views of every frame as surround.npy
    /// (uint8 [T, 5, H, W, 3], MCR-Agent's order: left, up, front, down, right), for panoramic
    /// models.
    #[arg(long, requires = "frames")]
    pub surround: bool,
    /// The dataset's seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Annotations per episode.
    #[arg(long, default_value_t = 3)]
    pub annotations: usize,
    /// Exit 0 even when some indices had no solvable task (they are listed either way).
    #[arg(long)]
    pub allow_fewer: bool,
    #[command(flatten)]
    pub env: super::EpisodeArgs,
}

/// `I/N`: this shard's index and the number of shards.
#[derive(Clone, Copy, Debug)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("shard {s:?}: expected I/N, e.g. 3/16"))?;
        let (index, count): (u64, u64) = (
            i.trim()
                .parse()
                .map_err(|_| format!("shard {s:?}: bad I"))?,
            n.trim()
                .parse()
                .map_err(|_| format!("shard {s:?}: bad N"))?,
        );
        if count == 0 || index >= count {
            return Err(format!("shard {s:?}: need 0 <= I < N"));
        }
        Ok(Shard { index, count })
    }
}

pub fn run(args: GenArgs) -> anyhow::Result<ExitCode> {
    let splits = splits_manifest(args.env.scenes.as_deref())?;
    let refs = splits.scenes(&args.split).to_vec();
    if refs.is_empty() {
        anyhow::bail!(
            "split {:?} has no scenes in the manifest (splits: {:?})",
            args.split,
            splits.splits.keys().collect::<Vec<_>>()
        );
    }
    let mut config = args.env.worker_config()?;
    // Without frames nobody looks at colour: masks need only instance ids.
    config.render.colour = args.frames;
    let (jobs, pool) = super::worker_pool(args.jobs)?;
    let scenes = pool.install(|| load_scenes(&splits, &refs))?;
    let scene_nums = splits.floor_plan_numbers();
    let spec = GenSpec {
        out: &args.out,
        split: &args.split,
        episodes: args.episodes,
        seed: args.seed,
        shard: (args.shard.index, args.shard.count),
        scenes: &scenes,
        scene_nums: &scene_nums,
        config: &config,
        frames: args.frames,
        surround: args.surround,
        labels: args.labels,
        annotations: args.annotations,
    };
    let (todo, done) = pending(&spec)?;
    eprintln!(
        "gen {}: {} scenes, {} of this shard's {} episodes to make ({done} already done), {jobs} jobs{}",
        args.split,
        scenes.len(),
        todo.len(),
        todo.len() + done,
        if args.frames { ", with frames" } else { "" }
    );
    let bar = progress(todo.len() as u64, "episodes");
    let started = Instant::now();
    let report = pool.install(|| {
        generate_split(
            &spec,
            super::dataset_dir::scenes_source(args.env.scenes.as_deref()),
            &|_, error| {
                if let Some(e) = error {
                    bar.suspend(|| eprintln!("warning: {e}"));
                }
                bar.inc(1);
            },
        )
    })?;
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    let made = report.made;
    eprintln!(
        "made {made} episodes in {seconds:.1} s ({:.1} episodes/s){}",
        made as f64 / seconds.max(1e-9),
        if report.failed.is_empty() {
            String::new()
        } else {
            format!("; {} indices had no solvable task", report.failed.len())
        }
    );
    print_summaries(&args.out)?;
    if report.failed.is_empty() {
        return Ok(ExitCode::SUCCESS);
    }
    let list: Vec<String> = report.failed.iter().map(u64::to_string).collect();
    eprintln!(
        "{} of {} episodes made; no solvable task for indices {} (each one's reason is printed \
         above and kept in {}/<index>.json){}",
        made,
        todo.len(),
        list.join(", "),
        DatasetDir::new(&args.out).index_dir(&args.split).display(),
        if args.allow_fewer {
            ""
        } else {
            "; pass --allow-fewer to accept fewer episodes"
        }
    );
    Ok(if args.allow_fewer {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Prints each split's line of the dataset's `manifest.json` summary.
fn print_summaries(out: &Path) -> anyhow::Result<()> {
    let path = DatasetDir::new(out).manifest();
    let text = std::fs::read_to_string(&path).with_context(|| path.display().to_string())?;
    let manifest: serde_json::Value = serde_json::from_str(&text)?;
    let Some(summaries) = manifest["summary"].as_object() else {
        return Ok(());
    };
    for (split, s) in summaries {
        eprintln!(
            "{split}: {} episodes, mean {:.1} expert actions; language: {} words, {:.1}% distinct instructions",
            s["episodes"],
            s["expert_actions_mean"].as_f64().unwrap_or(0.0),
            s["language"]["vocabulary"],
            s["language"]["distinct_instructions_pct"]
                .as_f64()
                .unwrap_or(0.0)
        );
    }
    Ok(())
}
