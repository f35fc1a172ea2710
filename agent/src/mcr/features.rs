//! Cached view features in memory: each episode's `features.npy` (f16, `[steps, 5, C, 7, 7]`,
//! MCR-Agent's view order left, up, front, down, right) kept as f16 and read out per step with
//! the channels last, as the dynamic filters take them.

use std::path::Path;

use hearth_api::npy::{NpyDtype, read_npy};

use crate::error::AgentError;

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
            AgentError::io(path, format!("{e} (run `hearth perception features` on the dataset)"))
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
    pub fn insert(&mut self, steps: usize, channels: usize, cells: usize, values: &[f32]) -> Result<usize, AgentError> {
        let npy = hearth_api::npy::write_npy_f16(&[steps, 5, channels, cells, 1], values);
        let array = read_npy(&npy, "features in memory").map_err(|e| AgentError::Invalid(e.to_string()))?;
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
    /// rows of `channels` values.
    pub fn append_cells(&self, e: usize, row: usize, views: &[usize], out: &mut Vec<f32>) {
        let (c, n) = (self.channels, self.cells);
        let ep = &self.episodes[e];
        let at = |v: usize, ch: usize, p: usize| {
            let i = 2 * (((row * 5 + v) * c + ch) * n + p);
            half_to_f32(u16::from_le_bytes([ep.bytes[i], ep.bytes[i + 1]]))
        };
        for &v in views {
            for p in 0..n {
                out.extend((0..c).map(|ch| at(v, ch, p)));
            }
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

/// IEEE half → f32 (the features' storage type).
fn half_to_f32(bits: u16) -> f32 {
    let sign = if bits & 0x8000 != 0 { -1.0f32 } else { 1.0 };
    let exp = ((bits >> 10) & 0x1f) as i32;
    let frac = (bits & 0x3ff) as f32;
    match exp {
        0 => sign * frac * 2f32.powi(-24),
        31 => {
            if frac == 0.0 {
                sign * f32::INFINITY
            } else {
                f32::NAN
            }
        }
        _ => sign * (1.0 + frac / 1024.0) * 2f32.powi(exp - 15),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halves_decode_and_views_go_channels_last() {
        assert_eq!(half_to_f32(0x3c00), 1.0);
        assert_eq!(half_to_f32(0xc000), -2.0);
        assert_eq!(half_to_f32(0x3555), 0.33325195);
        assert_eq!(half_to_f32(0x0001), 2f32.powi(-24));
        // 2 views x 2 channels x 3 cells.
        let f: Vec<f32> = (0..12).map(|x| x as f32).collect();
        assert_eq!(
            channels_last(&f, 2, 2, 3),
            [0., 3., 1., 4., 2., 5., 6., 9., 7., 10., 8., 11.]
        );
    }
}
