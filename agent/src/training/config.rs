//! What a training run is defined by, and what it reports.

use serde::{Deserialize, Serialize};

use crate::examples::Module as LangModule;

/// Longest token sequence a module reads; longer texts are cut.
pub const MAX_TOKENS: usize = 80;

/// Everything a training run is defined by; saved beside the model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    /// Which module.
    pub module: LangModule,
    /// Passes over the training examples. Default: 3.
    pub epochs: usize,
    /// Examples per batch (of equal length). Default: 64.
    pub batch_size: usize,
    /// Adam's learning rate. Default: 0.002.
    pub learning_rate: f64,
    /// Seed of the initial weights and the batch order. Default: 0.
    pub seed: u64,
    /// Word embedding size. Default: 100.
    pub embed_dim: usize,
    /// LSTM hidden units per direction. Default: 128.
    pub hidden: usize,
    /// Words seen fewer times than this in training are `<unk>`. Default: 2.
    pub min_count: usize,
}

impl TrainConfig {
    /// The defaults for `module`.
    pub fn new(module: LangModule) -> TrainConfig {
        TrainConfig {
            module,
            epochs: 3,
            batch_size: 64,
            learning_rate: 0.002,
            seed: 0,
            embed_dim: 100,
            hidden: 128,
            min_count: 2,
        }
    }
}

/// One epoch's numbers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochStats {
    pub epoch: usize,
    pub train_loss: f64,
    /// Training accuracy over the epoch's batches, percent.
    pub train_accuracy: f64,
    /// Accuracy on the held-out examples, percent, when there are any.
    pub valid_accuracy: Option<f64>,
    /// Training throughput, examples per second.
    pub examples_per_s: f64,
}

/// What training did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainReport {
    pub examples: usize,
    pub epochs: Vec<EpochStats>,
}
