//! What a perception training run is defined by, and what it reports.

use serde::{Deserialize, Serialize};

use std::path::PathBuf;

use crate::perception::image::CellLabels;
use crate::perception::{MaskModelConfig, VisualEncoderConfig};

/// Which network a run trains.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PerceptionKind {
    /// The visual encoder (features for the policies).
    Encoder,
    /// The instance-mask model.
    Masks,
}

impl PerceptionKind {
    pub fn name(self) -> &'static str {
        match self {
            PerceptionKind::Encoder => "encoder",
            PerceptionKind::Masks => "masks",
        }
    }
}

/// Everything a perception training run is defined by; saved beside the model as
/// `config.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PerceptionTrainConfig {
    /// Which network.
    pub kind: PerceptionKind,
    /// Passes over the training frames. Default: 6.
    pub epochs: usize,
    /// Frames per batch. Default: 16.
    pub batch_size: usize,
    /// Adam's learning rate at the start. Default: 0.002.
    pub learning_rate: f64,
    /// The learning rate falls along a half cosine, batch by batch, from `learning_rate` to
    /// `learning_rate × lr_decay_to` at the last batch; 1 keeps it constant. Default: 0.05.
    pub lr_decay_to: f64,
    /// Seed of the initial weights and the batch order. Default: 0.
    pub seed: u64,
    /// Every `every`-th frame of each episode is read. Default: 2.
    pub every: usize,
    /// At most this many training frames. Default: 12000.
    pub max_frames: usize,
    /// Masks: each class's pixels weigh `(median class frequency / its frequency)^power` in the
    /// loss (clamped to 0.1..10), so small objects count; 0 weighs every pixel alike.
    /// Default: 0.5.
    pub class_weight_power: f64,
    /// Masks: how each cell of the output grid is labelled from the frame's classes. Default:
    /// the class at the cell's centre (small objects first measured no better: see the
    /// README's perception section).
    pub cell_labels: CellLabels,
    /// Masks: train on random square crops of this many input pixels (a multiple of 8, at
    /// most the input; the labels cut alike) instead of whole frames, so a high-resolution
    /// model trains at the cost of a small one; held-out frames and inference see the whole
    /// frame. Default: none (whole frames).
    pub crop_px: Option<usize>,
    /// Masks: a model folder whose weights the run starts from (fine-tuning) instead of fresh
    /// ones; it must hold a mask model of the same shape. Default: none.
    pub init: Option<PathBuf>,
    /// The encoder's shape (kind `encoder`). Default: [`VisualEncoderConfig`]'s.
    pub encoder: VisualEncoderConfig,
    /// The mask model's shape (kind `masks`). Default: [`MaskModelConfig`]'s.
    pub masks: MaskModelConfig,
}

impl PerceptionTrainConfig {
    /// The defaults for `kind`.
    pub fn new(kind: PerceptionKind) -> PerceptionTrainConfig {
        PerceptionTrainConfig {
            kind,
            epochs: 6,
            batch_size: 16,
            learning_rate: 0.002,
            lr_decay_to: 0.05,
            seed: 0,
            every: 2,
            max_frames: 12_000,
            class_weight_power: 0.5,
            cell_labels: CellLabels::Centre,
            crop_px: None,
            init: None,
            encoder: VisualEncoderConfig::new(),
            masks: MaskModelConfig::new(),
        }
    }

    /// The learning rate of batch `step` of `steps` (see `lr_decay_to`).
    pub fn learning_rate_at(&self, step: usize, steps: usize) -> f64 {
        let t = step as f64 / steps.saturating_sub(1).max(1) as f64;
        let cosine = 0.5 * (1.0 + (std::f64::consts::PI * t.min(1.0)).cos());
        self.learning_rate * (self.lr_decay_to + (1.0 - self.lr_decay_to) * cosine)
    }

    /// The configuration as JSON, for saving and for comparing with a saved run.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("config serialises")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_learning_rate_falls_along_a_cosine_to_its_floor() {
        let c = PerceptionTrainConfig::default();
        assert_eq!(c.learning_rate_at(0, 101), c.learning_rate);
        let mid = c.learning_rate_at(50, 101);
        assert!(
            (mid - c.learning_rate * (0.05 + 0.95 * 0.5)).abs() < 1e-12,
            "{mid}"
        );
        assert!((c.learning_rate_at(100, 101) - c.learning_rate * 0.05).abs() < 1e-12);
        let constant = PerceptionTrainConfig {
            lr_decay_to: 1.0,
            ..c
        };
        assert_eq!(constant.learning_rate_at(77, 101), constant.learning_rate);
    }

    #[test]
    fn a_config_saved_before_cell_labels_reads_as_centre_labels() {
        let mut json: serde_json::Value =
            serde_json::from_str(&PerceptionTrainConfig::default().to_json()).unwrap();
        json.as_object_mut().unwrap().remove("cell_labels");
        let old: PerceptionTrainConfig = serde_json::from_value(json).unwrap();
        assert_eq!(old.cell_labels, CellLabels::Centre);
        assert_eq!(old.init, None);
    }
}

impl Default for PerceptionTrainConfig {
    fn default() -> Self {
        PerceptionTrainConfig::new(PerceptionKind::Masks)
    }
}

/// One epoch's numbers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PerceptionEpoch {
    pub epoch: usize,
    pub train_loss: f64,
    /// Loss on the held-out frames, when there are any.
    pub valid_loss: Option<f64>,
    /// Masks: share of held-out object pixels (class ≠ 0) labelled right, percent.
    /// Encoder: share of held-out (cell, class) presence bits predicted right, percent.
    pub valid_accuracy: Option<f64>,
    /// Training throughput, frames per second.
    pub frames_per_s: f64,
}

/// A run's progress: saved after every epoch as `progress.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PerceptionReport {
    /// Training frames.
    pub frames: usize,
    /// The frame size the model was trained on (width, height); it refuses others.
    pub frame_size: (usize, usize),
    pub epochs: Vec<PerceptionEpoch>,
}
