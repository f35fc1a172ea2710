//! `hearth gen`: expert demonstrations of a split as an ALFRED-style dataset.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use sim::Env;
use sim::dataset::{EpisodeRequest, Recording, record_episode, write_npy_u8};
use sim::expert::ExpertConfig;
use sim::language::LanguageStats;
use sim::output::{encode_png, rgb_image, write_atomic};

use sim::dataset::{DatasetDir, Marker};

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

#[derive(Serialize)]
struct SplitSummary {
    episodes: usize,
    failed_indices: usize,
    expert_actions_mean: f64,
    by_task_type: std::collections::BTreeMap<String, usize>,
    language: LanguageStats,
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
    let dataset = DatasetDir::new(&args.out);
    std::fs::create_dir_all(dataset.index_dir(&args.split))
        .with_context(|| args.out.display().to_string())?;
    remove_stale_temporaries(&dataset.index_dir(&args.split))?;
    let done = dataset.markers(&args.split)?;
    let todo: Vec<u64> = (0..args.episodes)
        .filter(|i| i % args.shard.count == args.shard.index && !done.contains_key(i))
        .collect();
    let mine = (0..args.episodes)
        .filter(|i| i % args.shard.count == args.shard.index)
        .count();
    eprintln!(
        "gen {}: {} scenes, {} of this shard's {mine} episodes to make ({} already done), {jobs} jobs{}",
        args.split,
        scenes.len(),
        todo.len(),
        mine - todo.len(),
        if args.frames { ", with frames" } else { "" }
    );
    let expert = ExpertConfig::default();
    let bar = progress(todo.len() as u64, "episodes");
    let failures = AtomicUsize::new(0);
    let failed = std::sync::Mutex::new(Vec::<u64>::new());
    let started = Instant::now();
    let written: anyhow::Result<Vec<()>> = pool.install(|| {
        todo.par_iter()
            .map_init(
                || None::<Env>,
                |env, &index| {
                    let req = EpisodeRequest {
                        split: &args.split,
                        index,
                        seed: args.seed,
                        scenes: &scenes,
                        frames: args.frames,
                        annotations: args.annotations,
                        expert: &expert,
                        max_attempts: 40,
                    };
                    let marker = match record_episode(env, &config, &req) {
                        Ok(rec) => write_episode(&args.out, &args.split, rec, args.labels)?,
                        Err(e) => {
                            failures.fetch_add(1, Ordering::Relaxed);
                            failed.lock().expect("not poisoned").push(index);
                            bar.suspend(|| eprintln!("warning: {e}"));
                            Marker {
                                index,
                                path: String::new(),
                                task_type: sim::dataset::task_type_of(index).name().into(),
                                scene: String::new(),
                                attempts: 40,
                                expert_actions: 0,
                                failure: Some(e.to_string()),
                                anns: Vec::new(),
                            }
                        }
                    };
                    write_atomic(
                        &dataset.marker(&args.split, index),
                        serde_json::to_string(&marker)?.as_bytes(),
                    )?;
                    bar.inc(1);
                    Ok(())
                },
            )
            .collect()
    });
    bar.finish_and_clear();
    written?;
    let seconds = started.elapsed().as_secs_f64();
    let made = todo.len() - failures.load(Ordering::Relaxed);
    eprintln!(
        "made {made} episodes in {seconds:.1} s ({:.1} episodes/s){}",
        made as f64 / seconds.max(1e-9),
        if failures.load(Ordering::Relaxed) > 0 {
            format!(
                "; {} indices had no solvable task",
                failures.load(Ordering::Relaxed)
            )
        } else {
            String::new()
        }
    );
    write_manifest(
        &args.out,
        args.seed,
        &args.split,
        super::dataset_dir::scenes_source(args.env.scenes.as_deref()),
    )?;
    let mut failed = failed.into_inner().expect("not poisoned");
    if failed.is_empty() {
        return Ok(ExitCode::SUCCESS);
    }
    failed.sort_unstable();
    let list: Vec<String> = failed.iter().map(u64::to_string).collect();
    eprintln!(
        "{} of {} episodes made; no solvable task for indices {} (each one's reason is printed \
         above and kept in {}/<index>.json){}",
        made,
        todo.len(),
        list.join(", "),
        dataset.index_dir(&args.split).display(),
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

/// Writes an episode's files (frames first, `traj_data.json` last) and returns its marker.
fn write_episode(out: &Path, split: &str, rec: Recording, labels: bool) -> anyhow::Result<Marker> {
    let mut traj = rec.traj;
    let rel = DatasetDir::episode_rel(split, &traj);
    let dir = out.join(&rel);
    std::fs::create_dir_all(&dir).with_context(|| dir.display().to_string())?;
    // A killed run may have left temporary files here; the episode is rewritten whole.
    remove_stale_temporaries(&dir)?;
    remove_stale_temporaries(&DatasetDir::raw_images(&dir))?;
    if !rec.frames.is_empty() {
        let images = DatasetDir::raw_images(&dir);
        std::fs::create_dir_all(&images).with_context(|| images.display().to_string())?;
        let (w, h) = (rec.frames[0].width as usize, rec.frames[0].height as usize);
        let mut all = Vec::with_capacity(rec.frames.len() * w * h * 3);
        let last_high = traj.plan.high_pddl.len().saturating_sub(2);
        for (k, f) in rec.frames.iter().enumerate() {
            let name = format!("{k:09}.png");
            write_atomic(&images.join(&name), &encode_png(&rgb_image(f))?)?;
            all.extend_from_slice(&f.rgb);
            let high_idx = traj
                .plan
                .low_actions
                .get(k)
                .map(|a| a.high_idx)
                .unwrap_or(last_high);
            traj.images.push(sim::dataset::ImageRef {
                low_idx: k,
                high_idx,
                image_name: name,
            });
        }
        write_atomic(
            &DatasetDir::frames_npy(&dir),
            &write_npy_u8(&[rec.frames.len(), h, w, 3], &all),
        )?;
        if labels {
            write_labels(&dir, &rec.frames, &rec.entity_classes)?;
        }
    }
    write_atomic(
        &DatasetDir::traj_data(&dir),
        serde_json::to_string_pretty(&traj)?.as_bytes(),
    )?;
    Ok(Marker {
        index: traj.hearth.index,
        path: rel.to_string_lossy().into_owned(),
        task_type: traj.task_type.name().into(),
        scene: traj.scene.floor_plan.clone(),
        attempts: rec.attempts,
        expert_actions: traj.plan.low_actions.len(),
        failure: None,
        anns: traj.turk_annotations.anns.clone(),
    })
}

/// Writes an episode's `classes.npy` and `depth_mm.npy` (see `DatasetDir::classes_npy`).
fn write_labels(
    dir: &Path,
    frames: &[sim::render::Frame],
    classes: &[hearth_api::MaskClass],
) -> anyhow::Result<()> {
    let (w, h) = (frames[0].width as usize, frames[0].height as usize);
    let shape = [frames.len(), h, w];
    let class_ids: Vec<u8> = frames
        .iter()
        .flat_map(|f| sim::dataset::class_map(f, classes))
        .collect();
    write_atomic(
        &DatasetDir::classes_npy(dir),
        &write_npy_u8(&shape, &class_ids),
    )?;
    let depth: Vec<u16> = frames.iter().flat_map(sim::dataset::depth_mm).collect();
    write_atomic(
        &DatasetDir::depth_npy(dir),
        &sim::dataset::write_npy_u16(&shape, &depth),
    )?;
    Ok(())
}

/// Rewrites `manifest.json` from every split's markers: what shards made, merged; `scenes`
/// records where `split`'s scenes came from (other splits keep what they recorded).
pub fn write_manifest(
    out: &Path,
    seed: u64,
    split: &str,
    scenes: serde_json::Value,
) -> anyhow::Result<()> {
    let mut sources = std::fs::read_to_string(DatasetDir::new(out).manifest())
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|m| m.get("scenes")?.as_object().cloned())
        .unwrap_or_default();
    sources.insert(split.into(), scenes);
    let mut splits = serde_json::Map::new();
    let mut summaries = serde_json::Map::new();
    for split in super::dataset_dir::dataset_splits(out) {
        let split = split.as_str();
        let m = DatasetDir::new(out).markers(split)?;
        if m.is_empty() {
            continue;
        }
        let ok: Vec<&Marker> = m.values().filter(|k| k.failure.is_none()).collect();
        let mut by_type = std::collections::BTreeMap::new();
        for k in &ok {
            *by_type.entry(k.task_type.clone()).or_insert(0usize) += 1;
        }
        let summary = SplitSummary {
            episodes: ok.len(),
            failed_indices: m.len() - ok.len(),
            expert_actions_mean: ok.iter().map(|k| k.expert_actions as f64).sum::<f64>()
                / ok.len().max(1) as f64,
            by_task_type: by_type,
            language: LanguageStats::of(ok.iter().flat_map(|k| &k.anns)),
        };
        splits.insert(
            split.into(),
            serde_json::to_value(ok.iter().map(|k| &k.path).collect::<Vec<_>>())?,
        );
        summaries.insert(split.into(), serde_json::to_value(summary)?);
    }
    let manifest = serde_json::json!({
        "format": "hearth-alfred-1",
        "seed": seed,
        "scenes": sources,
        "splits": splits,
        "summary": summaries,
    });
    write_atomic(
        &DatasetDir::new(out).manifest(),
        serde_json::to_string_pretty(&manifest)?.as_bytes(),
    )?;
    for (split, s) in &summaries {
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

/// Removes the temporary files (`.NAME.tmpPID`) that an atomic write killed midway leaves.
fn remove_stale_temporaries(dir: &Path) -> anyhow::Result<()> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for e in entries {
        let p = e?.path();
        let name = p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if name.starts_with('.') && name.contains(".tmp") {
            std::fs::remove_file(&p).with_context(|| p.display().to_string())?;
        }
    }
    Ok(())
}
