//! One LSTM step of burn operations: the decoders' recurrence, which attention makes depend on
//! the previous hidden state, so it cannot run as one fused layer over time.

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::{sigmoid, tanh};
use burn::tensor::{Device, Tensor};

use crate::cell::fused_cell;
use crate::linear::linear;
use crate::lstm::supports_fused;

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
        let gates = linear(&self.input, x) + linear(&self.recurrent, state.h);
        if supports_fused(&gates.device()) {
            let (h, c) = fused_cell(gates, state.c);
            return CellState { h, c };
        }
        cell_of_burn_ops(gates, state.c)
    }
}

/// [`LstmCell::forward`]'s step after its products in burn's operations (devices other than
/// flex, and the fused step's reference).
fn cell_of_burn_ops(gates: Tensor<2>, c_prev: Tensor<2>) -> CellState {
    let [i, f, g, o]: [Tensor<2>; 4] = gates.chunk(4, 1).try_into().expect("four gates");
    let c = sigmoid(f) * c_prev + sigmoid(i) * tanh(g);
    let h = sigmoid(o) * tanh(c.clone());
    CellState { h, c }
}

#[cfg(test)]
mod tests {
    use burn::tensor::Distribution;

    use super::*;

    fn bits(t: Tensor<2>) -> Vec<u32> {
        t.into_data()
            .try_to_vec::<f32>()
            .unwrap()
            .iter()
            .map(|v| v.to_bits())
            .collect()
    }

    #[test]
    fn the_fused_step_gives_burns_bits_forward_and_its_gradients_backward() {
        let device = Device::flex().autodiff();
        device.seed(11);
        let random = |shape: [usize; 2]| {
            Tensor::<2>::random(shape, Distribution::Normal(0.0, 2.0), &device).require_grad()
        };
        let (gates, c_prev) = (random([3, 4 * 5]), random([3, 5]));
        let (w_h, w_c) = (random([3, 5]).detach(), random([3, 5]).detach());
        let burn = cell_of_burn_ops(gates.clone(), c_prev.clone());
        let (h, c) = fused_cell(gates.clone(), c_prev.clone());
        assert_eq!(bits(burn.h.clone()), bits(h.clone()));
        assert_eq!(bits(burn.c.clone()), bits(c.clone()));
        let loss = |h: Tensor<2>, c: Tensor<2>| (h * w_h.clone() + c * w_c.clone()).sum();
        let reference = loss(burn.h, burn.c).backward();
        let fused = loss(h, c).backward();
        for t in [gates, c_prev] {
            let (a, b) = (t.grad(&reference).unwrap(), t.grad(&fused).unwrap());
            assert!((a - b).abs().max().into_scalar::<f32>() < 1e-5);
        }
    }
}
