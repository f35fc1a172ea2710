//! One LSTM step of burn operations: the decoders' recurrence, which attention makes depend on
//! the previous hidden state, so it cannot run as one fused layer over time.

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::{sigmoid, tanh};
use burn::tensor::{Device, Tensor};

/// Sizes of the cell.
#[derive(Config, Debug)]
pub struct LstmCellConfig {
    pub input: usize,
    pub hidden: usize,
}

/// Input and hidden projections to the four gates.
#[derive(Module, Debug)]
pub struct LstmCell {
    input: Linear,
    recurrent: Linear,
}

/// The cell's hidden and memory states.
#[derive(Clone, Debug)]
pub struct CellState {
    /// `[batch, hidden]`
    pub h: Tensor<2>,
    /// `[batch, hidden]`
    pub c: Tensor<2>,
}

impl CellState {
    /// All zeros, as a sequence starts.
    pub fn zeros(batch: usize, hidden: usize, device: &Device) -> CellState {
        CellState {
            h: Tensor::zeros([batch, hidden], device),
            c: Tensor::zeros([batch, hidden], device),
        }
    }
}

impl LstmCellConfig {
    /// A fresh cell on `device`.
    pub fn init(&self, device: &Device) -> LstmCell {
        LstmCell {
            input: LinearConfig::new(self.input, 4 * self.hidden).init(device),
            recurrent: LinearConfig::new(self.hidden, 4 * self.hidden)
                .with_bias(false)
                .init(device),
        }
    }
}

impl LstmCell {
    /// One step.
    ///
    /// # Shapes
    ///
    /// - x: `[batch, input]`
    /// - state, output: `[batch, hidden]` each
    pub fn forward(&self, x: Tensor<2>, state: CellState) -> CellState {
        let gates = self.input.forward(x) + self.recurrent.forward(state.h);
        let [i, f, g, o]: [Tensor<2>; 4] = gates
            .chunk(4, 1)
            .try_into()
            .expect("four gates");
        let c = sigmoid(f) * state.c + sigmoid(i) * tanh(g);
        let h = sigmoid(o) * tanh(c.clone());
        CellState { h, c }
    }
}
