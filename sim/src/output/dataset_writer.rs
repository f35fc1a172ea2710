//! Writing a dataset folder as `hearth gen` does (the layout is `DatasetDir`'s): each episode's
//! files, its marker, the merged `manifest.json`; and [`generate_split`], the generation loop
//! the command line and the Python package both run.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;
use std::sync::Mutex;

use rayon::prelude::*;
use serde::Serialize;

use super::{encode_png, rgb_image, write_atomic};
use crate::dataset::{
    DatasetDir, EpisodeRequest, ImageRef, Marker, Recording, class_map, depth_mm, record_episode,
    task_type_of, write_npy_u8, write_npy_u16,
};
use crate::env::{Env, EnvConfig};
use crate::error::SimError;
use crate::expert::ExpertConfig;
use crate::language::LanguageStats;
use crate::render::Frame;
use crate::scene::Scene;
use hearth_api::{MaskClass, SceneRef};

/// Attempts at an index before it is reported as having no solvable task.
pub const MAX_ATTEMPTS: usize = 40;

fn io(path: &Path, e: impl std::fmt::Display) -> SimError {
    SimError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

fn json<T: Serialize>(value: &T, path: &Path) -> Result<Vec<u8>, SimError> {
    serde_json::to_vec_pretty(value).map_err(|e| io(path, e))
}

/// One split's summary in `manifest.json`.
#[derive(Clone, Debug, Serialize)]
pub struct SplitSummary {
    pub episodes: usize,
    pub failed_indices: usize,
    pub expert_actions_mean: f64,
    pub by_task_type: BTreeMap<String, usize>,
    pub language: LanguageStats,
}

/// What to generate: indices `0..episodes` of `split` (those of shard `shard.0` of `shard.1`).
pub struct GenSpec<'a> {
    pub out: &'a Path,
    pub split: &'a str,
    pub episodes: u64,
    pub seed: u64,
    /// (index, count): make the indices `i` with `i mod count = index`.
    pub shard: (u64, u64),
    pub scenes: &'a [(SceneRef, Arc<Scene>)],
    /// ALFRED's floor plan numbers (`Splits::floor_plan_numbers`), written as `scene_num`.
    pub scene_nums: &'a BTreeMap<SceneRef, u32>,
    pub config: &'a EnvConfig,
    pub frames: bool,
    /// With `frames`, also the five surround views per frame (`surround.npy`).
    pub surround: bool,
    pub labels: bool,
    pub annotations: usize,
}

/// What [`generate_split`] did.
#[derive(Clone, Debug, Default)]
pub struct GenReport {
    /// Indices of this shard already made by an earlier run (skipped).
    pub already_done: usize,
    /// Indices made now.
    pub made: usize,
    /// Indices with no solvable task, sorted (each one's reason is kept in its marker).
    pub failed: Vec<u64>,
}

/// The indices of `spec`'s shard not made yet, and how many of the shard's are done.
pub fn pending(spec: &GenSpec<'_>) -> Result<(Vec<u64>, usize), SimError> {
    let dataset = DatasetDir::new(spec.out);
    let index_dir = dataset.index_dir(spec.split);
    std::fs::create_dir_all(&index_dir).map_err(|e| io(&index_dir, e))?;
    remove_stale_temporaries(&index_dir)?;
    let done = dataset.markers(spec.split)?;
    let (i, n) = spec.shard;
    let mine: Vec<u64> = (0..spec.episodes).filter(|k| k % n == i).collect();
    let todo: Vec<u64> = mine
        .iter()
        .copied()
        .filter(|k| !done.contains_key(k))
        .collect();
    Ok((todo.clone(), mine.len() - todo.len()))
}

/// Makes the pending indices of `spec` on the current rayon pool, each written with its marker
/// as soon as it is done (so a killed run resumes where it stopped); `on_episode(index, error)`
/// is called after each one. Then rewrites `manifest.json`, recording `scenes` as the split's
/// source. A failed index is not an error (it is in the report); failing to write is.
pub fn generate_split(
    spec: &GenSpec<'_>,
    scenes: serde_json::Value,
    on_episode: &(dyn Fn(u64, Option<&SimError>) + Sync),
) -> Result<GenReport, SimError> {
    let (todo, already_done) = pending(spec)?;
    let dataset = DatasetDir::new(spec.out);
    let expert = ExpertConfig::default();
    let failed = Mutex::new(Vec::<u64>::new());
    todo.par_iter()
        .map_init(
            || None::<Env>,
            |env, &index| -> Result<(), SimError> {
                let req = EpisodeRequest {
                    split: spec.split,
                    index,
                    seed: spec.seed,
                    scenes: spec.scenes,
                    frames: spec.frames,
                    surround: spec.surround,
                    annotations: spec.annotations,
                    expert: &expert,
                    max_attempts: MAX_ATTEMPTS,
                };
                let recorded = record_episode(env, spec.config, &req);
                let marker = match &recorded {
                    Ok(_) => None,
                    Err(e) => {
                        failed.lock().unwrap_or_else(|p| p.into_inner()).push(index);
                        Some(Marker {
                            index,
                            path: String::new(),
                            task_type: task_type_of(index).name().into(),
                            scene: String::new(),
                            attempts: MAX_ATTEMPTS,
                            expert_actions: 0,
                            failure: Some(e.to_string()),
                            anns: Vec::new(),
                        })
                    }
                };
                let (marker, error) = match recorded {
                    Ok(mut rec) => {
                        let plan = rec.traj.scene.hearth_scene.floor_plan();
                        rec.traj.scene.scene_num = spec.scene_nums.get(&plan).copied();
                        (write_episode(spec.out, spec.split, rec, spec.labels)?, None)
                    }
                    Err(e) => (marker.expect("made above for a failure"), Some(e)),
                };
                let path = dataset.marker(spec.split, index);
                let line = serde_json::to_vec(&marker).map_err(|e| io(&path, e))?;
                write_atomic(&path, &line)?;
                on_episode(index, error.as_ref());
                Ok(())
            },
        )
        .collect::<Result<Vec<()>, SimError>>()?;
    write_manifest(spec.out, spec.seed, spec.split, scenes)?;
    let mut failed = failed.into_inner().unwrap_or_else(|p| p.into_inner());
    failed.sort_unstable();
    Ok(GenReport {
        already_done,
        made: todo.len() - failed.len(),
        failed,
    })
}

/// Writes an episode's files (frames first, `traj_data.json` last) and returns its marker.
pub fn write_episode(
    out: &Path,
    split: &str,
    rec: Recording,
    labels: bool,
) -> Result<Marker, SimError> {
    let mut traj = rec.traj;
    let rel = DatasetDir::episode_rel(split, &traj);
    let dir = out.join(&rel);
    std::fs::create_dir_all(&dir).map_err(|e| io(&dir, e))?;
    // A killed run may have left temporary files here; the episode is rewritten whole.
    remove_stale_temporaries(&dir)?;
    remove_stale_temporaries(&DatasetDir::raw_images(&dir))?;
    if !rec.frames.is_empty() {
        let images = DatasetDir::raw_images(&dir);
        std::fs::create_dir_all(&images).map_err(|e| io(&images, e))?;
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
            traj.images.push(ImageRef {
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
        if !rec.surround.is_empty() {
            write_surround(&dir, &rec.frames, &rec.surround)?;
        }
    }
    let path = DatasetDir::traj_data(&dir);
    write_atomic(&path, &json(&traj, &path)?)?;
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

/// Writes an episode's `surround.npy`: per frame the five views in MCR-Agent's order (left, up,
/// front, down, right); `views` holds each frame's left, right, up and down.
fn write_surround(dir: &Path, frames: &[Frame], views: &[Vec<Frame>]) -> Result<(), SimError> {
    let (w, h) = (frames[0].width as usize, frames[0].height as usize);
    let mut all = Vec::with_capacity(frames.len() * 5 * w * h * 3);
    for (front, v) in frames.iter().zip(views) {
        let [left, right, up, down] = v.as_slice() else {
            return Err(SimError::Render(format!(
                "{} surround views at a pose (want 4)",
                v.len()
            )));
        };
        for view in [left, up, front, down, right] {
            all.extend_from_slice(&view.rgb);
        }
    }
    write_atomic(
        &DatasetDir::surround_npy(dir),
        &write_npy_u8(&[frames.len(), 5, h, w, 3], &all),
    )
}

/// Writes an episode's `classes.npy` and `depth_mm.npy` (see `DatasetDir::classes_npy`).
fn write_labels(dir: &Path, frames: &[Frame], classes: &[MaskClass]) -> Result<(), SimError> {
    let (w, h) = (frames[0].width as usize, frames[0].height as usize);
    let shape = [frames.len(), h, w];
    let class_ids: Vec<u8> = frames.iter().flat_map(|f| class_map(f, classes)).collect();
    write_atomic(
        &DatasetDir::classes_npy(dir),
        &write_npy_u8(&shape, &class_ids),
    )?;
    let depth: Vec<u16> = frames.iter().flat_map(depth_mm).collect();
    write_atomic(&DatasetDir::depth_npy(dir), &write_npy_u16(&shape, &depth))?;
    Ok(())
}

/// The splits a dataset folder holds: its sub-folders with an `index/` of markers, by name.
pub fn dataset_splits(root: &Path) -> Vec<String> {
    let data = DatasetDir::new(root);
    let mut names: Vec<String> = std::fs::read_dir(root)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| crate::splits::is_split_name(n) && data.index_dir(n).is_dir())
        .collect();
    names.sort();
    names
}

/// Rewrites `manifest.json` from every split's markers: what shards made, merged; `scenes`
/// records where `split`'s scenes came from (other splits keep what they recorded). Returns
/// each split's summary.
pub fn write_manifest(
    out: &Path,
    seed: u64,
    split: &str,
    scenes: serde_json::Value,
) -> Result<Vec<(String, SplitSummary)>, SimError> {
    let dataset = DatasetDir::new(out);
    let mut sources = std::fs::read_to_string(dataset.manifest())
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|m| m.get("scenes")?.as_object().cloned())
        .unwrap_or_default();
    sources.insert(split.into(), scenes);
    let mut splits = serde_json::Map::new();
    let mut summaries = Vec::new();
    for split in dataset_splits(out) {
        let m = dataset.markers(&split)?;
        if m.is_empty() {
            continue;
        }
        let ok: Vec<&Marker> = m.values().filter(|k| k.failure.is_none()).collect();
        let mut by_task_type = BTreeMap::new();
        for k in &ok {
            *by_task_type.entry(k.task_type.clone()).or_insert(0usize) += 1;
        }
        let summary = SplitSummary {
            episodes: ok.len(),
            failed_indices: m.len() - ok.len(),
            expert_actions_mean: ok.iter().map(|k| k.expert_actions as f64).sum::<f64>()
                / ok.len().max(1) as f64,
            by_task_type,
            language: LanguageStats::of(ok.iter().flat_map(|k| &k.anns)),
        };
        let paths: Vec<&String> = ok.iter().map(|k| &k.path).collect();
        splits.insert(split.clone(), serde_json::json!(paths));
        summaries.push((split, summary));
    }
    let summary_map: serde_json::Map<String, serde_json::Value> = summaries
        .iter()
        .map(|(k, s)| (k.clone(), serde_json::to_value(s).unwrap_or_default()))
        .collect();
    let manifest = serde_json::json!({
        "format": "hearth-alfred-1",
        "seed": seed,
        "scenes": sources,
        "splits": splits,
        "summary": summary_map,
    });
    let path = dataset.manifest();
    write_atomic(&path, &json(&manifest, &path)?)?;
    Ok(summaries)
}

/// Removes the temporary files (`.NAME.tmpPID`) that an atomic write killed midway leaves.
pub fn remove_stale_temporaries(dir: &Path) -> Result<(), SimError> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for e in entries {
        let p = e.map_err(|e| io(dir, e))?.path();
        let name = p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if name.starts_with('.') && name.contains(".tmp") {
            std::fs::remove_file(&p).map_err(|e| io(&p, e))?;
        }
    }
    Ok(())
}
