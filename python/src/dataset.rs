//! `Dataset`: one split of a `hearth gen` folder, its episodes read on demand and their scenes
//! loaded once and shared by every simulator that runs them.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use hearth_api::SceneRef;
use hearth_api::dataset::{DatasetDir, TrajData};
use pyo3::prelude::*;
use sim::splits::Splits;
use sim::{LoadOptions, Scene};

use crate::errors::{api_error, sim_error, value_error};

/// One split of a dataset folder.
#[pyclass(module = "hearth._hearth", frozen)]
pub struct Dataset {
    root: PathBuf,
    split: String,
    episodes: Vec<PathBuf>,
    /// The scenes manifest or folder the split was made from (`None`: the bundled scenes).
    scenes_path: Option<PathBuf>,
    splits: Splits,
    scenes: Mutex<HashMap<SceneRef, Arc<Scene>>>,
}

impl Dataset {
    /// Episode `index`'s `traj_data.json`.
    pub fn episode_path(&self, index: usize) -> PyResult<PathBuf> {
        self.episodes.get(index).cloned().ok_or_else(|| {
            pyo3::exceptions::PyIndexError::new_err(format!(
                "episode {index} of {} (split {:?} has {})",
                self.root.display(),
                self.split,
                self.episodes.len()
            ))
        })
    }

    /// Episode `index`, with its scene (loaded on first use).
    pub fn episode(&self, index: usize) -> PyResult<(TrajData, Arc<Scene>)> {
        let traj = TrajData::load(&self.episode_path(index)?).map_err(api_error)?;
        let scene = self.scene(&traj.scene.hearth_scene)?;
        Ok((traj, scene))
    }

    /// The split's name.
    pub fn split_name(&self) -> String {
        self.split.clone()
    }

    /// Every episode of the split, read from disk.
    pub fn episodes(&self) -> PyResult<Vec<TrajData>> {
        self.episodes
            .iter()
            .map(|p| TrajData::load(p).map_err(api_error))
            .collect()
    }

    /// The scene `r` names, loaded once and shared.
    pub fn scene(&self, r: &SceneRef) -> PyResult<Arc<Scene>> {
        let mut cache = self.scenes.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(s) = cache.get(r) {
            return Ok(s.clone());
        }
        let scene = Arc::new(
            self.splits
                .load_scene(r, &LoadOptions::default())
                .map_err(sim_error)?,
        );
        cache.insert(r.clone(), scene.clone());
        Ok(scene)
    }
}

/// The scenes a split was made from, as the dataset's `manifest.json` records them (`None`:
/// the bundled scenes).
fn recorded_scenes(root: &Path, split: &str) -> Option<PathBuf> {
    let text = std::fs::read_to_string(DatasetDir::new(root).manifest()).ok()?;
    let json: serde_json::Value = serde_json::from_str(&text).ok()?;
    json.get("scenes")?.get(split)?.as_str().map(PathBuf::from)
}

#[pymethods]
impl Dataset {
    /// Split `split` of the dataset folder `root`. `scenes`: the manifest or folder of scenes it
    /// was made from (default: what the dataset records, else the bundled scenes).
    #[new]
    #[pyo3(signature = (root, split, scenes=None))]
    fn new(root: PathBuf, split: String, scenes: Option<PathBuf>) -> PyResult<Dataset> {
        let episodes = DatasetDir::new(&root).episodes(&split).map_err(api_error)?;
        if episodes.is_empty() {
            return Err(value_error(format!(
                "{}: no episodes of split {split:?} (run `hearth gen --split {split} --out {}` first)",
                root.display(),
                root.display()
            )));
        }
        let scenes = scenes.or_else(|| recorded_scenes(&root, &split));
        let splits = crate::scenes::manifest(scenes.as_deref())?;
        Ok(Dataset {
            root,
            split,
            episodes,
            scenes_path: scenes,
            splits,
            scenes: Mutex::new(HashMap::new()),
        })
    }

    fn __len__(&self) -> usize {
        self.episodes.len()
    }

    /// The split's name.
    #[getter]
    fn split(&self) -> String {
        self.split.clone()
    }

    /// The dataset folder.
    #[getter]
    fn root(&self) -> PathBuf {
        self.root.clone()
    }

    /// The scenes manifest or folder the split was made from, as given or as the dataset
    /// records it (`None`: the bundled scenes).
    #[getter]
    fn scenes(&self) -> Option<PathBuf> {
        self.scenes_path.clone()
    }

    /// Episode `index`'s `traj_data.json` path.
    fn path(&self, index: usize) -> PyResult<PathBuf> {
        self.episode_path(index)
    }
}
