//! Adam with each parameter's update fused into one pass over its values. burn's `Adam` runs a
//! dozen tensor operations per parameter, each a pass over memory with its own allocation; this
//! one computes the same arithmetic in the same order and keeps burn's `AdamState` records, so
//! checkpoints written by either load in the other.

use burn::config::Config;
use burn::optim::{AdamState, AdaptiveMomentumState, LearningRate, ModuleOptimizer, Optimizer};
use burn::tensor::{Device, Tensor, TensorData};

/// Adam's constants (burn's `AdamConfig` defaults; no weight decay, no AMSGrad).
#[derive(Config, Debug)]
pub struct FusedAdamConfig {
    /// Decay of the first moment. Default: 0.9.
    #[config(default = 0.9)]
    pub beta_1: f32,
    /// Decay of the second moment. Default: 0.999.
    #[config(default = 0.999)]
    pub beta_2: f32,
    /// Added to the second moment's square root. Default: 1e-5.
    #[config(default = 1e-5)]
    pub epsilon: f32,
}

/// The optimizer; see the module documentation.
#[derive(Clone, Debug)]
pub struct FusedAdam {
    beta_1: f32,
    beta_2: f32,
    epsilon: f32,
}

impl FusedAdamConfig {
    /// The optimizer for a whole module.
    pub fn init(&self) -> ModuleOptimizer {
        ModuleOptimizer::from(FusedAdam {
            beta_1: self.beta_1,
            beta_2: self.beta_2,
            epsilon: self.epsilon,
        })
    }
}

fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data()
        .convert::<f32>()
        .try_into_vec::<f32>()
        .expect("converted to f32")
}

impl Optimizer for FusedAdam {
    type State<const D: usize> = AdamState<D>;

    fn step<const D: usize>(
        &self,
        lr: LearningRate,
        tensor: Tensor<D>,
        grad: Tensor<D>,
        state: Option<Self::State<D>>,
    ) -> (Tensor<D>, Option<Self::State<D>>) {
        let device = tensor.device();
        let shape = tensor.shape();
        let mut param = values(tensor);
        let grad = values(grad);
        let (b1, b2) = (self.beta_1, self.beta_2);
        let (time, mut m1, mut m2) = match state {
            Some(s) => (
                s.momentum.time + 1,
                values(s.momentum.moment_1),
                values(s.momentum.moment_2),
            ),
            None => (1, vec![0.0f32; grad.len()], vec![0.0f32; grad.len()]),
        };
        let bias_correction2_sqrt = (1.0 - b2.powi(time as i32)).sqrt();
        let combined = bias_correction2_sqrt / (1.0 - b1.powi(time as i32));
        let eps = self.epsilon * bias_correction2_sqrt;
        let lr = lr as f32;
        let first = time == 1;
        for (((p, &g), m), v) in param.iter_mut().zip(&grad).zip(&mut m1).zip(&mut m2) {
            // burn's order of operations; on the first step the moments start from the gradient.
            let (mg, vg) = (g * (1.0 - b1), g * g * (1.0 - b2));
            *m = if first { mg } else { *m * b1 + mg };
            *v = if first { vg } else { *v * b2 + vg };
            *p -= (*m * combined / (v.sqrt() + eps)) * lr;
        }
        let tensor =
            |v: Vec<f32>| Tensor::<D>::from_data(TensorData::new(v, shape.clone()), &device);
        let state = AdamState::new(AdaptiveMomentumState::new(time, tensor(m1), tensor(m2)));
        (tensor(param), Some(state))
    }

    fn to_device<const D: usize>(mut state: Self::State<D>, device: &Device) -> Self::State<D> {
        state.momentum = state.momentum.to_device(device);
        state
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::nn::{Linear, LinearConfig};
    use burn::optim::{AdamConfig, GradientsParams};

    fn run(
        mut optim: ModuleOptimizer,
        mut model: Linear,
        steps: usize,
    ) -> (Linear, ModuleOptimizer) {
        let device = model.weight.val().device();
        for k in 0..steps {
            let x: Vec<f32> = (0..24)
                .map(|i| ((i * 7 + k * 5) % 11) as f32 / 5.0 - 1.0)
                .collect();
            let x = Tensor::<2>::from_data(TensorData::new(x, [4, 6]), &device);
            let loss = (model.forward(x) * (k as f32 + 1.0)).powi_scalar(2).sum();
            let grads = GradientsParams::from_grads(loss.backward(), &model);
            model = optim.step(2e-3, model, grads);
        }
        (model, optim)
    }

    fn weights(m: &Linear) -> Vec<f32> {
        let mut w = m.weight.val().into_data().try_to_vec::<f32>().unwrap();
        w.extend(
            m.bias
                .as_ref()
                .unwrap()
                .val()
                .into_data()
                .try_to_vec::<f32>()
                .unwrap(),
        );
        w
    }

    fn largest_difference(a: &Linear, b: &Linear) -> f32 {
        weights(a)
            .iter()
            .zip(weights(b))
            .map(|(x, y)| (x - y).abs())
            .fold(0.0f32, f32::max)
    }

    /// Three steps of the fused update give burn's Adam's weights, and a state saved by one
    /// optimizer continues in the other.
    #[test]
    fn the_fused_adam_matches_burns_adam_and_shares_its_checkpoints() {
        let device = Device::flex().autodiff();
        device.seed(7);
        let model = LinearConfig::new(6, 3).init(&device);
        let (burns, burn_optim) = run(AdamConfig::new().init(), model.clone(), 3);
        let (fused, fused_optim) = run(FusedAdamConfig::new().init(), model.clone(), 3);
        assert_ne!(
            weights(&model),
            weights(&fused),
            "the steps moved the weights"
        );
        let worst = largest_difference(&burns, &fused);
        assert!(worst <= 1e-6, "fused Adam differs from burn's by {worst}");
        // A state written by burn's Adam resumes in the fused one, and the other way round.
        let resumed = FusedAdamConfig::new()
            .init()
            .from_bytes(burn_optim.into_bytes().unwrap())
            .unwrap();
        let back = AdamConfig::new()
            .init()
            .from_bytes(fused_optim.into_bytes().unwrap())
            .unwrap();
        let (a, _) = run(resumed, burns.clone(), 1);
        let (b, _) = run(back, burns.clone(), 1);
        let worst = largest_difference(&a, &b);
        assert!(worst <= 1e-5, "resumed steps differ by {worst}");
    }
}
