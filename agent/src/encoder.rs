//! The language encoder MCR-Agent's modules share: word embeddings → bidirectional LSTM →
//! self-attention pooling. On flex the whole BiLSTM layer, input projections and recurrence of
//! both directions, is one fused operation ([`crate::lstm`]); elsewhere a fused cell of burn
//! operations: one input projection for every step at once, then one hidden matrix product per
//! step and direction.

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Embedding, EmbeddingConfig, Linear, LinearConfig};
use burn::tensor::activation::{sigmoid, softmax, tanh};
use burn::tensor::{Device, Int, Tensor};

use crate::lstm::{fused_lstm, supports_fused};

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
        self.encode(tokens).1
    }

    /// The BiLSTM's state at every token and their attention-pooled summary (what the
    /// policies' attention reads, and what [`LanguageEncoder::forward`] returns).
    ///
    /// # Shapes
    ///
    /// - tokens: `[batch, time]`
    /// - output: (`[batch, time, 2 * hidden]`, `[batch, 2 * hidden]`)
    pub fn encode(&self, tokens: Tensor<2, Int>) -> (Tensor<3>, Tensor<2>) {
        let [batch, time] = tokens.dims();
        let fused = supports_fused(&tokens.device());
        let x = self.embed.forward(tokens);
        let states = if fused {
            self.states_fused(x)
        } else {
            self.states_per_step(x)
        };
        let weights = softmax(self.attention.forward(states.clone()), 1); // [batch, time, 1]
        debug_assert_eq!(weights.dims(), [batch, time, 1]);
        let pooled = (states.clone() * weights)
            .sum_dim(1)
            .reshape([batch, 2 * self.hidden]);
        (states, pooled)
    }

    /// Width of a token state: both directions' hidden units.
    pub fn output_dim(&self) -> usize {
        2 * self.hidden
    }

    /// The BiLSTM's states through [`fused_lstm`]: both directions' input projections and
    /// recurrences (the backward direction reading time backwards) as one operation.
    ///
    /// # Shapes
    ///
    /// - x: `[batch, time, embed]`
    /// - output: `[batch, time, 2 * hidden]`
    fn states_fused(&self, x: Tensor<3>) -> Tensor<3> {
        let dirs = [&self.forward_dir, &self.backward_dir];
        let w_in = Tensor::stack::<3>(dirs.map(|d| d.input.weight.val()).to_vec(), 0);
        let bias = dirs.map(|d| match &d.input.bias {
            Some(b) => b.val(),
            None => Tensor::zeros([4 * self.hidden], &x.device()),
        });
        let w_rec = Tensor::stack::<3>(dirs.map(|d| d.recurrent.weight.val()).to_vec(), 0);
        fused_lstm(x, w_in, Tensor::stack::<2>(bias.to_vec(), 0), w_rec)
    }

    /// The BiLSTM's states with burn's own operations, one step at a time (backends without
    /// the fused kernel).
    ///
    /// # Shapes
    ///
    /// - x: `[batch, time, embed]`
    /// - output: `[batch, time, 2 * hidden]`
    fn states_per_step(&self, x: Tensor<3>) -> Tensor<3> {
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
        Tensor::stack(states, 1) // [batch, time, 2h]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::{Distribution, TensorData};

    /// The fused layer and burn's per-step operations agree on the states and on the gradients
    /// of every weight, bias and input, with 5 hidden units and with 32.
    #[test]
    fn the_fused_lstm_matches_the_per_step_cell_forward_and_backward() {
        for hidden in [5, 32] {
            fused_matches_per_step(hidden);
        }
    }

    fn fused_matches_per_step(hidden: usize) {
        let device = Device::flex().autodiff();
        let encoder = LanguageEncoderConfig::new(20)
            .with_embed_dim(6)
            .with_hidden(hidden)
            .init(&device);
        let tokens = Tensor::<2, Int>::from_data(
            TensorData::from([
                [3i64, 7, 1, 19, 4, 4, 2],
                [0, 5, 9, 11, 13, 2, 8],
                [6, 6, 6, 1, 2, 3, 4],
            ]),
            &device,
        );
        let probe =
            Tensor::<3>::random([3, 7, 2 * hidden], Distribution::Normal(0.0, 1.0), &device);
        let run = |fused: bool| {
            let x = encoder.embed.forward(tokens.clone());
            let states = if fused {
                encoder.states_fused(x.clone())
            } else {
                encoder.states_per_step(x.clone())
            };
            let grads = (states.clone() * probe.clone()).sum().backward();
            let grad =
                |p: &burn::module::Param<Tensor<2>>| p.val().grad(&grads).unwrap().into_data();
            let bias_grad = |d: &LstmDirection| {
                let bias = d
                    .input
                    .bias
                    .as_ref()
                    .expect("the input projection has a bias");
                bias.val().grad(&grads).unwrap().into_data()
            };
            (
                states.into_data(),
                [
                    grad(&encoder.forward_dir.recurrent.weight),
                    grad(&encoder.backward_dir.recurrent.weight),
                    grad(&encoder.forward_dir.input.weight),
                    grad(&encoder.backward_dir.input.weight),
                    bias_grad(&encoder.forward_dir),
                    bias_grad(&encoder.backward_dir),
                    encoder.embed.weight.val().grad(&grads).unwrap().into_data(),
                ],
            )
        };
        let (fused_states, fused_grads) = run(true);
        let (step_states, step_grads) = run(false);
        let close = |a: &TensorData, b: &TensorData, what: &str| {
            let (a, b) = (
                a.try_to_vec::<f32>().unwrap(),
                b.try_to_vec::<f32>().unwrap(),
            );
            assert_eq!(a.len(), b.len(), "{what}, hidden {hidden}");
            let worst = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0f32, f32::max);
            let scale = b.iter().map(|y| y.abs()).fold(0.0f32, f32::max);
            assert!(scale > 1e-3, "{what}: all zero");
            assert!(
                worst <= 1e-5 * scale.max(1.0),
                "{what}, hidden {hidden}: differs by {worst} (scale {scale})"
            );
        };
        close(&fused_states, &step_states, "states");
        for (k, (f, s)) in fused_grads.iter().zip(&step_grads).enumerate() {
            close(f, s, &format!("gradient {k}"));
        }
    }
}
