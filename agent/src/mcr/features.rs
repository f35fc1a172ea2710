//! Cached view features in memory: each episode's `features.npy` (f16, `[steps, 5, C, 7, 7]`,
//! MCR-Agent's view order left, up, front, down, right) kept as f16 and read out per step with
//! the channels last, as the dynamic filters take them.

use std::path::Path;

use half::slice::HalfFloatSliceExt;
use hearth_api::npy::{NpyDtype, read_npy};

use crate::error::AgentError;
use crate::matmul::transpose;

/// The view of the five that the interaction policies see: the front.
pub const FRONT_VIEW: usize = 2;

/// One episode's features.
#[derive(Clone)]
struct EpisodeFeatures {
    steps: usize,
    /// Little-endian f16 values, C-ordered `[steps, 5, channels, cells]`.
    bytes: Vec<u8>,
}

/// Every loaded episode's features.
#[derive(Clone, Default)]
pub struct FeatureStore {
    channels: usize,
    cells: usize,
    episodes: Vec<EpisodeFeatures>,
}

impl FeatureStore {
    pub fn new() -> FeatureStore {
        FeatureStore::default()
    }

    /// Channels and cells per view (0, 0 before the first episode).
    pub fn shape(&self) -> (usize, usize) {
        (self.channels, self.cells)
    }

    pub fn len(&self) -> usize {
        self.episodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.episodes.is_empty()
    }

    /// Steps (feature rows) of episode `e`.
    pub fn steps(&self, e: usize) -> usize {
        self.episodes[e].steps
    }

    /// Reads one episode's `features.npy`; returns its index.
    pub fn load(&mut self, path: &Path) -> Result<usize, AgentError> {
        let origin = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| {
            AgentError::io(
                path,
                format!("{e} (run `hearth perception features` on the dataset)"),
            )
        })?;
        let array = read_npy(&bytes, &origin).map_err(|e| AgentError::Data {
            path: origin.clone(),
            line: None,
            message: e.to_string(),
        })?;
        let bad = |message: String| AgentError::Data {
            path: origin.clone(),
            line: None,
            message,
        };
        if array.dtype != NpyDtype::F16 || array.shape.len() != 5 || array.shape[1] != 5 {
            return Err(bad(format!(
                "expected f16 features of shape [steps, 5, C, H, W], found {:?} {:?}",
                array.dtype, array.shape
            )));
        }
        let (channels, cells) = (array.shape[2], array.shape[3] * array.shape[4]);
        if !self.episodes.is_empty() && (channels, cells) != (self.channels, self.cells) {
            return Err(bad(format!(
                "features of {channels} channels x {cells} cells, but earlier episodes have {} x {}",
                self.channels, self.cells
            )));
        }
        self.channels = channels;
        self.cells = cells;
        self.episodes.push(EpisodeFeatures {
            steps: array.shape[0],
            bytes: array.bytes,
        });
        Ok(self.episodes.len() - 1)
    }

    /// Adds an episode's features from memory: `steps` rows of 5 views x `channels` x
    /// `cells`, C-ordered (stored as f16, as a file would hold them); returns its index.
    pub fn insert(
        &mut self,
        steps: usize,
        channels: usize,
        cells: usize,
        values: &[f32],
    ) -> Result<usize, AgentError> {
        let npy = hearth_api::npy::write_npy_f16(&[steps, 5, channels, cells, 1], values);
        let array =
            read_npy(&npy, "features in memory").map_err(|e| AgentError::Invalid(e.to_string()))?;
        if !self.episodes.is_empty() && (channels, cells) != (self.channels, self.cells) {
            return Err(AgentError::Invalid(format!(
                "features of {channels} channels x {cells} cells, but earlier episodes have {} x {}",
                self.channels, self.cells
            )));
        }
        self.channels = channels;
        self.cells = cells;
        self.episodes.push(EpisodeFeatures {
            steps,
            bytes: array.bytes,
        });
        Ok(self.episodes.len() - 1)
    }

    /// Appends row `row` of episode `e`, views `views`, channels last: `views.len() * cells`
    /// rows of `channels` values. Each view's `[channels, cells]` block is decoded in one pass
    /// and transposed in tiles.
    pub fn append_cells(&self, e: usize, row: usize, views: &[usize], out: &mut Vec<f32>) {
        let block = self.channels * self.cells;
        let ep = &self.episodes[e];
        let mut bits = vec![half::f16::ZERO; block];
        let mut values = vec![0.0f32; block];
        for &v in views {
            let start = 2 * (row * 5 + v) * block;
            let bytes = &ep.bytes[start..start + 2 * block];
            for (b, pair) in bits.iter_mut().zip(bytes.chunks_exact(2)) {
                *b = half::f16::from_bits(u16::from_le_bytes([pair[0], pair[1]]));
            }
            bits.convert_to_f32_slice(&mut values);
            out.extend_from_slice(&transpose(&values, self.channels, self.cells));
        }
    }
}

/// Views `[views, channels, cells]` (an encoder's output) rearranged channels last, `[views *
/// cells, channels]`.
pub fn channels_last(features: &[f32], views: usize, channels: usize, cells: usize) -> Vec<f32> {
    let mut out = Vec::with_capacity(features.len());
    for v in 0..views {
        for p in 0..cells {
            out.extend((0..channels).map(|ch| features[(v * channels + ch) * cells + p]));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halves_decode_and_views_go_channels_last() {
        // 2 views x 2 channels x 3 cells.
        let f: Vec<f32> = (0..12).map(|x| x as f32).collect();
        assert_eq!(
            channels_last(&f, 2, 2, 3),
            [0., 3., 1., 4., 2., 5., 6., 9., 7., 10., 8., 11.]
        );
        // 2 steps of 5 views x 2 channels x 3 cells, values exact in f16 except the thirds.
        let values: Vec<f32> = (0..60)
            .map(|x| {
                if x % 7 == 0 {
                    x as f32 / 3.0
                } else {
                    x as f32 - 30.0
                }
            })
            .collect();
        let mut store = FeatureStore::new();
        let e = store.insert(2, 2, 3, &values).unwrap();
        let mut out = Vec::new();
        store.append_cells(e, 1, &[0, 4], &mut out);
        let halve = |x: f32| half::f16::from_f32(x).to_f32();
        let mut expected = channels_last(&values[30..36], 1, 2, 3);
        expected.extend(channels_last(&values[54..60], 1, 2, 3));
        let expected: Vec<f32> = expected.into_iter().map(halve).collect();
        assert_eq!(out, expected);
        assert_eq!(halve(1.0 / 3.0), 0.33325195);
    }
}
