//! The layout of a dataset folder, shared by `gen` and `eval`.
//!
//! ```text
//! DIR/manifest.json                         every split's episodes and language statistics
//! DIR/<split>/index/<index>.json            one marker per finished episode (written last)
//! DIR/<split>/<task folder>/<task_id>/traj_data.json
//! DIR/<split>/<task folder>/<task_id>/raw_images/000000000.png ...   (with --frames)
//! DIR/<split>/<task folder>/<task_id>/frames.npy                     (with --frames)
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Context;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sim::splits::{SceneRef, Splits};
use sim::{LoadOptions, Scene};

/// What an episode's marker says.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Marker {
    pub index: u64,
    /// The episode folder relative to the dataset folder; empty when no task could be solved.
    pub path: String,
    pub task_type: String,
    pub scene: String,
    pub attempts: usize,
    pub expert_actions: usize,
    /// Why no episode was made, when `path` is empty.
    #[serde(default)]
    pub failure: Option<String>,
    /// The annotations, for language statistics without reading every episode.
    #[serde(default)]
    pub anns: Vec<sim::language::Annotation>,
}

pub fn marker_path(dir: &Path, split: &str, index: u64) -> PathBuf {
    dir.join(split)
        .join("index")
        .join(format!("{index:06}.json"))
}

/// Every marker of `split`, by index.
pub fn markers(dir: &Path, split: &str) -> anyhow::Result<BTreeMap<u64, Marker>> {
    let folder = dir.join(split).join("index");
    let mut out = BTreeMap::new();
    let Ok(entries) = std::fs::read_dir(&folder) else {
        return Ok(out);
    };
    for e in entries {
        let path = e?.path();
        if path.extension().is_none_or(|x| x != "json")
            || path
                .file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with('.'))
        {
            continue;
        }
        let text = std::fs::read_to_string(&path).with_context(|| path.display().to_string())?;
        let m: Marker = serde_json::from_str(&text)
            .map_err(|e| anyhow::anyhow!("{}:{}:{}: {e}", path.display(), e.line(), e.column()))?;
        out.insert(m.index, m);
    }
    Ok(out)
}

/// The splits manifest: `--scenes` or the bundled one.
pub fn splits_manifest(path: Option<&Path>) -> anyhow::Result<Splits> {
    let path = path
        .map(Path::to_path_buf)
        .unwrap_or_else(|| super::bundled_scenes_dir().join("splits.ron"));
    Ok(Splits::load(&path)?)
}

/// Loads (or generates) scenes, in parallel.
pub fn load_scenes(
    splits: &Splits,
    refs: &[SceneRef],
) -> anyhow::Result<Vec<(SceneRef, Arc<Scene>)>> {
    let options = LoadOptions::default();
    refs.par_iter()
        .map(|r| {
            splits
                .load_scene(r, &options)
                .map(|s| (r.clone(), Arc::new(s)))
                .map_err(|e| anyhow::anyhow!("scene {}: {e}", r.name()))
        })
        .collect()
}

/// A progress bar on stderr (hidden when stderr is not a terminal).
pub fn progress(len: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg:>10} [{bar:40}] {pos}/{len} ({per_sec}, {eta} left)",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    bar.set_message(what.to_string());
    bar
}
