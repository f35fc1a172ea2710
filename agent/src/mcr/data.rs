//! A dataset split read for one policy: its sequences and the features they read.

use std::path::Path;
use std::sync::Arc;

use hearth_api::dataset::{DatasetDir, TrajData};

use super::features::FeatureStore;
use super::module::PolicyModule;
use super::sequences::{Sequence, episode_sequences, flat_sequences};
use crate::error::AgentError;

/// The file beside each `traj_data.json` that `hearth perception features` writes.
pub const FEATURES_FILE: &str = "features.npy";

/// Sequences of one policy over a split, with their episodes' features (shared between the
/// policies of one split).
#[derive(Clone)]
pub struct PolicyData {
    pub sequences: Vec<Sequence>,
    pub features: Arc<FeatureStore>,
}

impl PolicyData {
    /// No sequences.
    pub fn empty() -> PolicyData {
        PolicyData {
            sequences: Vec::new(),
            features: Arc::new(FeatureStore::new()),
        }
    }

    /// Adds an episode's features from memory (see [`FeatureStore::insert`]).
    pub fn insert_features(
        &mut self,
        steps: usize,
        channels: usize,
        cells: usize,
        values: &[f32],
    ) -> Result<usize, AgentError> {
        Arc::make_mut(&mut self.features).insert(steps, channels, cells, values)
    }

    /// Reads the first `limit` episodes of `split` for every policy of `modules` at once, each
    /// episode's features loaded once.
    pub fn load_all(
        data: &Path,
        split: &str,
        modules: &[PolicyModule],
        limit: Option<usize>,
    ) -> Result<Vec<PolicyData>, AgentError> {
        let mut features = FeatureStore::new();
        let mut sequences: Vec<Vec<Sequence>> = vec![Vec::new(); modules.len()];
        for (traj, demo, npy) in episodes(data, split, limit)? {
            if !modules
                .iter()
                .any(|m| demo.subgoals.iter().any(|s| m.kinds().contains(&s.kind)))
            {
                continue;
            }
            let e = load_checked(&mut features, &npy, demo.actions.len())?;
            let anns = &traj.turk_annotations.anns;
            for (m, seqs) in modules.iter().zip(&mut sequences) {
                if *m == PolicyModule::Flat {
                    seqs.extend(flat_sequences(&demo, anns, e));
                    continue;
                }
                for &kind in m.kinds() {
                    seqs.extend(episode_sequences(&demo, anns, e, kind));
                }
            }
        }
        let features = Arc::new(features);
        Ok(sequences
            .into_iter()
            .map(|sequences| PolicyData {
                sequences,
                features: features.clone(),
            })
            .collect())
    }

    /// Reads the first `limit` episodes (all: `None`) of `split` for the policy of `kind`.
    pub fn load(
        data: &Path,
        split: &str,
        kind: hearth_api::SubgoalKind,
        limit: Option<usize>,
    ) -> Result<PolicyData, AgentError> {
        Ok(Self::load_all(data, split, &[PolicyModule::of_kind(kind)], limit)?.remove(0))
    }
}

/// The split's episodes (the first `limit`): each trajectory, its demonstration and the path of
/// its features.
fn episodes(
    data: &Path,
    split: &str,
    limit: Option<usize>,
) -> Result<Vec<(TrajData, hearth_api::Demonstration, std::path::PathBuf)>, AgentError> {
    let api = |e: hearth_api::ApiError| AgentError::Data {
        path: data.display().to_string(),
        line: None,
        message: e.to_string(),
    };
    let mut paths = DatasetDir::new(data).episodes(split).map_err(api)?;
    if paths.is_empty() {
        return Err(AgentError::Invalid(format!(
            "{}: no episodes of split {split:?}",
            data.display()
        )));
    }
    if let Some(n) = limit {
        paths.truncate(n);
    }
    paths
        .iter()
        .map(|path| {
            let traj = TrajData::load(path).map_err(api)?;
            let demo = traj.demonstration().map_err(api)?;
            Ok((traj, demo, path.with_file_name(FEATURES_FILE)))
        })
        .collect()
}

/// Loads one episode's features, checking it has a row per action and one more.
fn load_checked(features: &mut FeatureStore, npy: &Path, actions: usize) -> Result<usize, AgentError> {
    let e = features.load(npy)?;
    if features.steps(e) != actions + 1 {
        return Err(AgentError::Data {
            path: npy.display().to_string(),
            line: None,
            message: format!(
                "{} feature rows for {actions} actions (expected one more than actions)",
                features.steps(e)
            ),
        });
    }
    Ok(e)
}
