//! The layout of a dataset folder `hearth gen` writes and agents train from:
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

use serde::{Deserialize, Serialize};

use super::TrajData;
use crate::annotation::Annotation;
use crate::error::ApiError;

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
    pub anns: Vec<Annotation>,
}

/// A dataset folder: where each of its files lives.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DatasetDir {
    root: PathBuf,
}

impl DatasetDir {
    /// The dataset folder at `root`.
    pub fn new(root: impl Into<PathBuf>) -> DatasetDir {
        DatasetDir { root: root.into() }
    }

    /// The folder itself.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// `manifest.json`.
    pub fn manifest(&self) -> PathBuf {
        self.root.join("manifest.json")
    }

    /// The folder of `split`'s markers.
    pub fn index_dir(&self, split: &str) -> PathBuf {
        self.root.join(split).join("index")
    }

    /// The marker of episode `index` of `split`.
    pub fn marker(&self, split: &str, index: u64) -> PathBuf {
        self.index_dir(split).join(format!("{index:06}.json"))
    }

    /// An episode's folder relative to the root: `<split>/<task folder>/<task_id>`.
    pub fn episode_rel(split: &str, traj: &TrajData) -> PathBuf {
        Path::new(split)
            .join(traj.pddl_params_folder())
            .join(&traj.task_id)
    }

    /// The episode folder a marker names.
    pub fn episode(&self, marker: &Marker) -> PathBuf {
        self.root.join(&marker.path)
    }

    /// `traj_data.json` in an episode folder.
    pub fn traj_data(episode: &Path) -> PathBuf {
        episode.join("traj_data.json")
    }

    /// The PNG frames' folder in an episode folder.
    pub fn raw_images(episode: &Path) -> PathBuf {
        episode.join("raw_images")
    }

    /// The frames as one `.npy` array in an episode folder.
    pub fn frames_npy(episode: &Path) -> PathBuf {
        episode.join("frames.npy")
    }

    /// The five views of every frame (`gen --surround`), uint8 `[T, 5, H, W, 3]` in MCR-Agent's
    /// order: left, up, front, down, right.
    pub fn surround_npy(episode: &Path) -> PathBuf {
        episode.join("surround.npy")
    }

    /// The episode's per-pixel mask classes (`gen --labels`): `(frames, height, width)` u8,
    /// [`MaskClass`](crate::MaskClass) ids, 0 where no object is.
    pub fn classes_npy(episode: &Path) -> PathBuf {
        episode.join("classes.npy")
    }

    /// The episode's depth (`gen --labels`): `(frames, height, width)` u16, millimetres, 0 where
    /// nothing was drawn.
    pub fn depth_npy(episode: &Path) -> PathBuf {
        episode.join("depth_mm.npy")
    }

    /// Every marker of `split`, by index (none when the split was never generated).
    pub fn markers(&self, split: &str) -> Result<BTreeMap<u64, Marker>, ApiError> {
        let folder = self.index_dir(split);
        let mut out = BTreeMap::new();
        let Ok(entries) = std::fs::read_dir(&folder) else {
            return Ok(out);
        };
        let io = |path: &Path, e: std::io::Error| ApiError::Dataset {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        for e in entries {
            let path = e.map_err(|e| io(&folder, e))?.path();
            if path.extension().is_none_or(|x| x != "json")
                || path
                    .file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with('.'))
            {
                continue;
            }
            let text = std::fs::read_to_string(&path).map_err(|e| io(&path, e))?;
            let m: Marker = serde_json::from_str(&text).map_err(|e| ApiError::Dataset {
                path: format!("{}:{}:{}", path.display(), e.line(), e.column()),
                message: e.to_string(),
            })?;
            out.insert(m.index, m);
        }
        Ok(out)
    }

    /// The `traj_data.json` of every episode of `split` that was made, in index order.
    pub fn episodes(&self, split: &str) -> Result<Vec<PathBuf>, ApiError> {
        Ok(self
            .markers(split)?
            .values()
            .filter(|m| m.failure.is_none())
            .map(|m| Self::traj_data(&self.episode(m)))
            .collect())
    }
}
