//! The language encoder MCR-Agent's modules share: word embeddings → bidirectional LSTM →
//! self-attention pooling. The LSTM is a fused cell: one input projection for every step at
//! once, then one hidden matrix product per step and direction.

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Embedding, EmbeddingConfig, Linear, LinearConfig};
use burn::tensor::activation::{sigmoid, softmax, tanh};
use burn::tensor::{Device, Int, Tensor};

/// Sizes of the encoder. The paper uses 100-d embeddings and 512 hidden units per direction.
#[derive(Config, Debug)]
pub struct LanguageEncoderConfig {
    /// Vocabulary size, special tokens included.
    pub vocab_size: usize,
    /// Word embedding size. Default: 100.
    #[config(default = 100)]
    pub embed_dim: usize,
    /// LSTM hidden units per direction. Default: 128.
    #[config(default = 128)]
    pub hidden: usize,
}

/// One direction of the fused LSTM.
#[derive(Module, Debug)]
pub struct LstmDirection {
    /// Input → the four gates, for all steps at once.
    input: Linear,
    /// Hidden → the four gates, one step at a time (no bias: the input projection has it).
    recurrent: Linear,
}

/// Embeddings, a bidirectional LSTM and attention pooling.
#[derive(Module, Debug)]
pub struct LanguageEncoder {
    embed: Embedding,
    forward_dir: LstmDirection,
    backward_dir: LstmDirection,
    attention: Linear,
    hidden: usize,
}

impl LanguageEncoderConfig {
    /// A fresh encoder on `device`.
    pub fn init(&self, device: &Device) -> LanguageEncoder {
        let dir = || LstmDirection {
            input: LinearConfig::new(self.embed_dim, 4 * self.hidden).init(device),
            recurrent: LinearConfig::new(self.hidden, 4 * self.hidden)
                .with_bias(false)
                .init(device),
        };
        LanguageEncoder {
            embed: EmbeddingConfig::new(self.vocab_size, self.embed_dim).init(device),
            forward_dir: dir(),
            backward_dir: dir(),
            attention: LinearConfig::new(2 * self.hidden, 1).init(device),
            hidden: self.hidden,
        }
    }
}

impl LstmDirection {
    /// Runs the cell over `gates_in` (the input projection of every step) in the order of `steps`.
    ///
    /// # Shapes
    ///
    /// - gates_in: `[batch, time, 4 * hidden]`
    /// - output: `time` hidden states of `[batch, hidden]`, in time order
    fn run(&self, gates_in: &Tensor<3>, hidden: usize, reverse: bool) -> Vec<Tensor<2>> {
        let [batch, time, _] = gates_in.dims();
        let device = gates_in.device();
        let mut h = Tensor::<2>::zeros([batch, hidden], &device);
        let mut c = Tensor::<2>::zeros([batch, hidden], &device);
        let mut out = vec![None; time];
        for k in 0..time {
            let t = if reverse { time - 1 - k } else { k };
            let x = gates_in
                .clone()
                .slice([0..batch, t..t + 1, 0..4 * hidden])
                .reshape([batch, 4 * hidden]);
            let g = x + self.recurrent.forward(h);
            let mut parts = g.chunk(4, 1).into_iter();
            let (i, f, cell, o) = (
                parts.next().unwrap(),
                parts.next().unwrap(),
                parts.next().unwrap(),
                parts.next().unwrap(),
            );
            c = sigmoid(f) * c + sigmoid(i) * tanh(cell);
            h = sigmoid(o) * tanh(c.clone());
            out[t] = Some(h.clone());
        }
        out.into_iter()
            .map(|h| h.expect("every step ran"))
            .collect()
    }
}

impl LanguageEncoder {
    /// Encodes token sequences of one length (batches are bucketed by length, so no padding
    /// enters the LSTM).
    ///
    /// # Shapes
    ///
    /// - tokens: `[batch, time]`
    /// - output: `[batch, 2 * hidden]`
    pub fn forward(&self, tokens: Tensor<2, Int>) -> Tensor<2> {
        let [batch, time] = tokens.dims();
        let x = self.embed.forward(tokens);
        let fwd = self.forward_dir.run(
            &self.forward_dir.input.forward(x.clone()),
            self.hidden,
            false,
        );
        let bwd = self
            .backward_dir
            .run(&self.backward_dir.input.forward(x), self.hidden, true);
        let states: Vec<Tensor<2>> = fwd
            .into_iter()
            .zip(bwd)
            .map(|(f, b)| Tensor::cat(vec![f, b], 1))
            .collect();
        let states: Tensor<3> = Tensor::stack(states, 1); // [batch, time, 2h]
        let weights = softmax(self.attention.forward(states.clone()), 1); // [batch, time, 1]
        debug_assert_eq!(weights.dims(), [batch, time, 1]);
        (states * weights)
            .sum_dim(1)
            .reshape([batch, 2 * self.hidden])
    }
}
