//! Dropout masks from a stream of the training run's own. burn's `Dropout` draws its masks from
//! one generator global to the process, so shards of a batch trained side by side on several
//! threads would draw them in whatever order the threads reach it. Inside [`with_stream`] a
//! thread draws from a seeded stream of its own instead, the same masks however the threads
//! are timed; outside it, [`apply`] is burn's `Dropout::forward` (the shipped policies were
//! trained so).

use std::cell::RefCell;

use burn::nn::Dropout;
use burn::tensor::{Tensor, TensorData};

use crate::rng::SplitMix;

thread_local! {
    static STREAM: RefCell<Option<SplitMix>> = const { RefCell::new(None) };
}

/// Restores the thread's previous stream when `with_stream` returns or unwinds.
struct Restore(Option<SplitMix>);

impl Drop for Restore {
    fn drop(&mut self) {
        let previous = self.0.take();
        STREAM.with(|s| *s.borrow_mut() = previous);
    }
}

/// Runs `f` with this thread's dropout masks drawn from a stream seeded by `seed`.
pub fn with_stream<T>(seed: u64, f: impl FnOnce() -> T) -> T {
    let previous = STREAM.with(|s| s.borrow_mut().replace(SplitMix(seed)));
    let _restore = Restore(previous);
    f()
}

/// `dropout` on `input`: during training (an autodiff device, the layer not frozen, a
/// probability above 0) each value is zeroed with the layer's probability and the others are
/// scaled by `1 / (1 - prob)`, the mask drawn from the thread's stream inside [`with_stream`]
/// and from burn's generator outside it; otherwise `input` unchanged.
///
/// # Shapes
///
/// - input: `[..., any]`
/// - output: the input's
pub fn apply<const D: usize>(dropout: &Dropout, input: Tensor<D>) -> Tensor<D> {
    let training =
        dropout.training.is_enabled() && input.device().is_autodiff() && dropout.prob > 0.0;
    if !training {
        return input;
    }
    let shape = input.shape();
    let keep = 1.0 - dropout.prob;
    let mask = STREAM.with(|s| {
        s.borrow_mut()
            .as_mut()
            .map(|rng| mask(rng, shape.num_elements(), keep))
    });
    match mask {
        Some(mask) => {
            let mask = Tensor::<D>::from_data(TensorData::new(mask, shape), &input.device());
            input * mask
        }
        None => dropout.forward(input),
    }
}

/// `n` values, each `1 / keep` with probability `keep` and 0 otherwise.
fn mask(rng: &mut SplitMix, n: usize, keep: f64) -> Vec<f32> {
    // A value is kept when its 53-bit uniform draw falls below `keep`.
    let threshold = (keep * (1u64 << 53) as f64) as u64;
    let scale = (1.0 / keep) as f32;
    (0..n)
        .map(|_| {
            if rng.next() >> 11 < threshold {
                scale
            } else {
                0.0
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use burn::nn::DropoutConfig;
    use burn::tensor::Device;

    use super::*;

    fn ones(device: &Device) -> Tensor<2> {
        Tensor::<2>::ones([64, 128], device)
    }

    #[test]
    fn a_stream_gives_the_same_masks_on_any_thread() {
        let device = Device::flex().autodiff();
        let dropout = DropoutConfig::new(0.3).init();
        let here = with_stream(7, || apply(&dropout, ones(&device)).into_data());
        let there = std::thread::spawn(move || {
            let device = Device::flex().autodiff();
            with_stream(7, || {
                apply(&DropoutConfig::new(0.3).init(), ones(&device)).into_data()
            })
        })
        .join()
        .expect("thread");
        assert_eq!(here, there);
        let other = with_stream(8, || apply(&dropout, ones(&device)).into_data());
        assert_ne!(here, other);
    }

    #[test]
    fn masks_keep_the_expected_share_and_scale() {
        let device = Device::flex().autodiff();
        let dropout = DropoutConfig::new(0.3).init();
        let values: Vec<f32> = with_stream(1, || apply(&dropout, ones(&device)))
            .into_data()
            .try_to_vec::<f32>()
            .expect("f32");
        let kept = values.iter().filter(|&&v| v > 0.0).count() as f64 / values.len() as f64;
        assert!((kept - 0.7).abs() < 0.02, "kept {kept}");
        assert!(
            values
                .iter()
                .all(|&v| v == 0.0 || (v - 1.0 / 0.7).abs() < 1e-6)
        );
    }

    #[test]
    fn without_autodiff_or_outside_training_it_is_the_identity() {
        let dropout = DropoutConfig::new(0.3).init();
        let plain = Device::flex();
        let x = with_stream(1, || apply(&dropout, ones(&plain)));
        assert_eq!(x.into_data(), ones(&plain).into_data());
    }

    #[test]
    fn the_stream_ends_with_with_stream() {
        with_stream(3, || {});
        assert!(STREAM.with(|s| s.borrow().is_none()));
    }
}
