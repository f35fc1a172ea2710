//! What `gen`, `eval`, `run` and `replay` share around a dataset folder (whose layout is
//! `sim::dataset::DatasetDir`'s): the splits manifest, scene loading, progress bars.

use std::path::Path;
use std::sync::Arc;

use rayon::prelude::*;
use sim::splits::{SceneRef, Splits};
use sim::{LoadOptions, Scene};

/// The splits manifest: `--scenes` (a manifest file, a folder with a `splits.ron`, or a folder
/// of scene files, which make one split named `all`) or the bundled one.
pub fn splits_manifest(path: Option<&Path>) -> anyhow::Result<Splits> {
    Ok(Splits::locate(path)?)
}

/// The splits a dataset folder holds: its sub-folders with an `index/` of markers, by name.
pub fn dataset_splits(root: &Path) -> Vec<String> {
    sim::output::dataset_splits(root)
}

/// How a dataset's `manifest.json` names the scenes a split was made from: `--scenes` as an
/// absolute path, or `null` for the bundled scenes.
pub fn scenes_source(scenes: Option<&Path>) -> serde_json::Value {
    sim::splits::scenes_source(scenes)
}

/// The dataset folder holding `file` (a `traj_data.json`): the nearest folder above it with a
/// `manifest.json`.
pub fn dataset_root_of(file: &Path) -> Option<std::path::PathBuf> {
    let file = std::path::absolute(file).ok()?;
    file.ancestors()
        .skip(1)
        .take(6)
        .find(|d| sim::dataset::DatasetDir::new(*d).manifest().is_file())
        .map(Path::to_path_buf)
}

/// [`load_scenes`] for a split of the dataset at `root`; when a scene does not load and the
/// dataset records that the split was made from other scenes than `scenes`, the error says so
/// and which `--scenes` to pass.
pub fn load_dataset_scenes(
    root: Option<&Path>,
    split: &str,
    scenes: Option<&Path>,
    refs: &[SceneRef],
) -> anyhow::Result<Vec<(SceneRef, Arc<Scene>)>> {
    let splits = splits_manifest(scenes)
        .map_err(|e| anyhow::anyhow!("{e:#}{}", hint(root, split, scenes)))?;
    load_scenes(&splits, refs).map_err(|e| anyhow::anyhow!("{e:#}{}", hint(root, split, scenes)))
}

/// What the dataset at `root` says about the scenes of `split`, when they are not `scenes`.
fn hint(root: Option<&Path>, split: &str, scenes: Option<&Path>) -> String {
    let Some(root) = root else {
        return String::new();
    };
    let manifest = sim::dataset::DatasetDir::new(root).manifest();
    let Some(recorded) = std::fs::read_to_string(&manifest)
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|m| m.get("scenes")?.get(split).cloned())
    else {
        return String::new();
    };
    if recorded == scenes_source(scenes) {
        return String::new();
    }
    match recorded.as_str() {
        Some(path) => format!(
            "\n  the dataset's split {split:?} was made from the scenes in {path} ({}); pass \
             --scenes {path}",
            manifest.display()
        ),
        None => format!(
            "\n  the dataset's split {split:?} was made from the bundled scenes ({}); leave out \
             --scenes",
            manifest.display()
        ),
    }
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
