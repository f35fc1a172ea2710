//! What the master and interaction policies share: language-guided views, attended
//! instruction and previous action into an LSTM decoder, and tied action logits (the actor's
//! output dotted with the action embeddings, as MOCA and MCR-Agent do).

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Dropout, DropoutConfig, Embedding, EmbeddingConfig, Linear, LinearConfig};
use burn::tensor::{Device, Int, Tensor};

use super::actions::PolicyAction;
use super::attention::{TokenAttention, TokenAttentionConfig};
use super::dynamic_filters::{DynamicFilters, DynamicFiltersConfig};
use super::language::{LanguageMemory, encode_instructions};
use super::lstm_cell::{CellState, LstmCell, LstmCellConfig};
use crate::dropout;
use crate::encoder::{LanguageEncoder, LanguageEncoderConfig};
use crate::linear::linear;

/// Sizes of a policy's decoder. The paper's are larger (512-d ResNet maps, 1024 hidden); these
/// fit Hearth's 64-channel features and two CPU cores.
#[derive(Config, Debug)]
pub struct PolicyCoreConfig {
    /// Instruction vocabulary size, special tokens included.
    pub vocab_size: usize,
    /// Views read per step: 5 for the master policy (left, up, front, down, right), 1 for an
    /// interaction policy. Default: 5.
    #[config(default = 5)]
    pub views: usize,
    /// Feature-map channels (the encoder's C). Default: 64.
    #[config(default = 64)]
    pub channels: usize,
    /// Cells per feature map (7 × 7). Default: 49.
    #[config(default = 49)]
    pub cells: usize,
    /// Width of extra per-step input (the master policy's object embedding). Default: 0.
    #[config(default = 0)]
    pub extra_dim: usize,
    /// Word embedding width. Default: 100.
    #[config(default = 100)]
    pub embed_dim: usize,
    /// Language LSTM units per direction. Default: 128.
    #[config(default = 128)]
    pub lang_hidden: usize,
    /// Decoder LSTM units. Default: 256.
    #[config(default = 256)]
    pub hidden: usize,
    /// Action embedding width. Default: 64.
    #[config(default = 64)]
    pub action_dim: usize,
    /// Dropout on the views' responses during training. Default: 0.3.
    #[config(default = 0.3)]
    pub vis_dropout: f64,
    /// Dropout on the hidden state during training. Default: 0.3.
    #[config(default = 0.3)]
    pub hstate_dropout: f64,
}

impl PolicyCoreConfig {
    /// Width of the decoder's input: views, attended language, previous action, extra.
    pub fn input_dim(&self) -> usize {
        self.views * self.cells * 3 + 2 * self.lang_hidden + self.action_dim + self.extra_dim
    }

    /// Width of what the heads read: the hidden state and the input.
    pub fn context_dim(&self) -> usize {
        self.hidden + self.input_dim()
    }

    /// A fresh core on `device`.
    pub fn init(&self, device: &Device) -> PolicyCore {
        let lang = 2 * self.lang_hidden;
        PolicyCore {
            language: LanguageEncoderConfig::new(self.vocab_size)
                .with_embed_dim(self.embed_dim)
                .with_hidden(self.lang_hidden)
                .init(device),
            attention: TokenAttentionConfig::new(lang, self.hidden).init(device),
            filters: DynamicFiltersConfig::new(lang, self.channels).init(device),
            action_embed: EmbeddingConfig::new(PolicyAction::COUNT, self.action_dim).init(device),
            cell: LstmCellConfig::new(self.input_dim(), self.hidden).init(device),
            actor: LinearConfig::new(self.context_dim(), self.action_dim).init(device),
            vis_dropout: DropoutConfig::new(self.vis_dropout).init(),
            hstate_dropout: DropoutConfig::new(self.hstate_dropout).init(),
            hidden: self.hidden,
        }
    }
}

/// The shared decoder.
#[derive(Module, Debug)]
pub struct PolicyCore {
    language: LanguageEncoder,
    attention: TokenAttention,
    filters: DynamicFilters,
    action_embed: Embedding,
    cell: LstmCell,
    actor: Linear,
    vis_dropout: Dropout,
    hstate_dropout: Dropout,
    hidden: usize,
}

/// One decoder step's outputs.
#[derive(Clone, Debug)]
pub struct CoreStep {
    /// Scores of every vocabulary entry: `[batch, PolicyAction::COUNT]`.
    pub logits: Tensor<2>,
    /// The hidden state and the input, for further heads: `[batch, context_dim]`.
    pub context: Tensor<2>,
    pub state: CellState,
}

impl PolicyCore {
    /// Encodes a batch of instructions (token ids of any lengths).
    pub fn read(&self, tokens: &[Vec<usize>], device: &Device) -> LanguageMemory {
        encode_instructions(&self.language, &self.attention, tokens, device)
    }

    /// A zero state for `batch` sequences.
    pub fn start(&self, batch: usize, device: &Device) -> CellState {
        CellState::zeros(batch, self.hidden, device)
    }

    /// One step.
    ///
    /// # Shapes
    ///
    /// - cells: `[batch, views * cells, channels]`
    /// - previous: `[batch]` (vocabulary indices)
    /// - extra: `[batch, extra_dim]` when the config has any
    /// - output: see [`CoreStep`]
    pub fn step(
        &self,
        memory: &LanguageMemory,
        state: CellState,
        cells: Tensor<3>,
        previous: Tensor<1, Int>,
        extra: Option<Tensor<2>>,
    ) -> CoreStep {
        let [batch] = previous.dims();
        let lang = self.attention.forward(memory, state.h.clone());
        let views = dropout::apply(&self.vis_dropout, self.filters.forward(lang.clone(), cells));
        let action = self
            .action_embed
            .forward(previous.reshape([batch, 1]))
            .reshape([batch, self.action_embed.weight.dims()[1]]);
        let mut parts = vec![views, lang, action];
        parts.extend(extra);
        let input = Tensor::cat(parts, 1);
        let state = self.cell.forward(input.clone(), state);
        let h = dropout::apply(&self.hstate_dropout, state.h.clone());
        let context = Tensor::cat(vec![h, input], 1);
        let logits =
            linear(&self.actor, context.clone()).matmul(self.action_embed.weight.val().transpose());
        CoreStep {
            logits,
            context,
            state,
        }
    }
}
