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
    let path = path
        .map(Path::to_path_buf)
        .unwrap_or_else(|| super::bundled_scenes_dir().join("splits.ron"));
    if path.is_dir() {
        if path.join("splits.ron").is_file() {
            return Ok(Splits::load(&path.join("splits.ron"))?);
        }
        let files = super::scene_files(std::slice::from_ref(&path))?;
        anyhow::ensure!(
            !files.is_empty(),
            "{}: no scene files (*.ron) and no splits.ron",
            path.display()
        );
        return Ok(Splits::of_files(&path, &files));
    }
    Ok(Splits::load(&path)?)
}

/// The splits a dataset folder holds: its sub-folders with an `index/` of markers, by name.
pub fn dataset_splits(root: &Path) -> Vec<String> {
    let data = sim::dataset::DatasetDir::new(root);
    let mut names: Vec<String> = std::fs::read_dir(root)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| sim::splits::is_split_name(n) && data.index_dir(n).is_dir())
        .collect();
    names.sort();
    names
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
