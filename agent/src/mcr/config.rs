//! What an MCR-Agent policy's training run is defined by (saved as `config.json`), and what it
//! reports (`progress.json`).

use serde::{Deserialize, Serialize};

use super::core::PolicyCoreConfig;
use super::module::PolicyModule;

/// The policies' sizes (the vocabulary and the features' shape come from the data).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PolicySizes {
    /// Word embedding width. Default: 100.
    pub embed_dim: usize,
    /// Language LSTM units per direction. Default: 128.
    pub lang_hidden: usize,
    /// Decoder LSTM units. Default: 256.
    pub hidden: usize,
    /// Action embedding width. Default: 64.
    pub action_dim: usize,
    /// The master policy's object-class embedding width. Default: 64.
    pub object_dim: usize,
    /// Dropout on the views' responses. Default: 0.3.
    pub vis_dropout: f64,
    /// Dropout on the decoder's hidden state. Default: 0.3.
    pub hstate_dropout: f64,
    /// Views the flat policy reads: 5 (left, up, front, down, right, as the master policy) or
    /// 1 (the egocentric view, as Seq2Seq and MOCA). Default: 5.
    pub flat_views: usize,
    /// The flat policy's class head reads a decoder of its own (MOCA's factorised perception
    /// stream). Default: false.
    pub flat_factorized: bool,
}

impl Default for PolicySizes {
    fn default() -> Self {
        PolicySizes {
            embed_dim: 100,
            lang_hidden: 128,
            hidden: 256,
            action_dim: 64,
            object_dim: 64,
            vis_dropout: 0.3,
            hstate_dropout: 0.3,
            flat_views: 5,
            flat_factorized: false,
        }
    }
}

impl PolicySizes {
    /// The decoder's configuration for `module`, a vocabulary and features of `channels` x
    /// `cells`.
    pub fn core(
        &self,
        module: PolicyModule,
        vocab_size: usize,
        channels: usize,
        cells: usize,
    ) -> PolicyCoreConfig {
        let views = match module {
            PolicyModule::Nav => 5,
            PolicyModule::Flat => self.flat_views,
            _ => 1,
        };
        PolicyCoreConfig::new(vocab_size)
            .with_views(views)
            .with_channels(channels)
            .with_cells(cells)
            .with_extra_dim(if module.navigates() {
                self.object_dim
            } else {
                0
            })
            .with_embed_dim(self.embed_dim)
            .with_lang_hidden(self.lang_hidden)
            .with_hidden(self.hidden)
            .with_action_dim(self.action_dim)
            .with_vis_dropout(self.vis_dropout)
            .with_hstate_dropout(self.hstate_dropout)
    }
}

/// Everything one policy's training run is defined by.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct McrTrainConfig {
    /// The policy trained. Default: nav.
    pub module: PolicyModule,
    /// Passes over the training sequences. Default: 12.
    pub epochs: usize,
    /// Sequences per batch. Default: 16 (as MCR-Agent).
    pub batch_size: usize,
    /// Adam's initial learning rate. Default: 0.001.
    pub learning_rate: f64,
    /// The learning rate is multiplied by 0.1 every this many epochs (MCR-Agent's
    /// `decay_epoch`). Default: 10.
    pub decay_epochs: usize,
    /// Seed of the initial weights, dropout and the batch order. Default: 0.
    pub seed: u64,
    /// Words seen fewer times in the training instructions are unknown. Default: 2.
    pub min_count: usize,
    /// Instructions are cut to this many tokens. Default: 80 (the flat policy, which reads
    /// every step-by-step instruction: 200; 28% of Hearth's exceed 80).
    pub max_tokens: usize,
    /// Weight of the subgoal monitor's loss (master policy). Default: 0.2.
    pub subgoal_aux: f64,
    /// Weight of the progress monitor's loss (master policy). Default: 0.2.
    pub progress_aux: f64,
    /// Each batch is split into this many shards of consecutive sequences, whose gradients are
    /// computed side by side (on as many threads as the machine has cores, up to this number)
    /// and added, with dropout masks from a stream per shard. The result depends on this
    /// number, not on the threads. 1: one pass over the batch with burn's dropout (the same
    /// bits only while no other thread of the process draws random numbers). Default: 2.
    pub grad_shards: usize,
    /// The policy's sizes.
    pub sizes: PolicySizes,
}

impl Default for McrTrainConfig {
    fn default() -> Self {
        McrTrainConfig {
            module: PolicyModule::Nav,
            epochs: 12,
            batch_size: 16,
            learning_rate: 0.001,
            decay_epochs: 10,
            seed: 0,
            min_count: 2,
            max_tokens: 80,
            subgoal_aux: 0.2,
            progress_aux: 0.2,
            grad_shards: 2,
            sizes: PolicySizes::default(),
        }
    }
}

impl McrTrainConfig {
    /// The defaults for `module`.
    pub fn for_module(module: PolicyModule) -> McrTrainConfig {
        McrTrainConfig {
            module,
            max_tokens: if module == PolicyModule::Flat {
                200
            } else {
                80
            },
            ..McrTrainConfig::default()
        }
    }

    /// The learning rate of epoch `epoch` (from 0).
    pub fn learning_rate_at(&self, epoch: usize) -> f64 {
        self.learning_rate * 0.1f64.powi((epoch / self.decay_epochs.max(1)) as i32)
    }

    /// The configuration as JSON, for saving and for comparing with a saved run.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("config serialises")
    }
}

/// One finished epoch.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct McrEpoch {
    pub epoch: usize,
    pub train_loss: f64,
    pub valid_loss: Option<f64>,
    /// Teacher-forced accuracy of the action head on the held-out steps, percent.
    pub valid_action_accuracy: Option<f64>,
    /// Accuracy of the class head on the held-out interactions, percent (interaction policies).
    pub valid_class_accuracy: Option<f64>,
    pub sequences_per_s: f64,
}

/// What a run reports, epoch by epoch.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct McrReport {
    pub module: PolicyModule,
    /// The features' channels and cells per view (what the policy reads).
    pub channels: usize,
    pub cells: usize,
    pub sequences: usize,
    pub steps: usize,
    pub epochs: Vec<McrEpoch>,
}
