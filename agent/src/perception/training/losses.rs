//! The perception networks' losses and held-out scores on one batch.

use burn::tensor::activation::log_softmax;
use burn::tensor::{Device, Int, Tensor, TensorData};

use crate::perception::frames::LabelledFrames;
use crate::perception::image::normalise;
use crate::perception::{DEPTH_SCALE_M, EncoderTrainer, MASK_CLASS_NAMES, MaskModel};

/// The inputs of frames `ids`.
///
/// # Shapes
///
/// - output: `[ids.len(), 3, input_px, input_px]`
pub fn input_batch(frames: &LabelledFrames, ids: &[usize], device: &Device) -> Tensor<4> {
    let n = frames.input_len();
    let mut bytes = Vec::with_capacity(ids.len() * n);
    for &i in ids {
        bytes.extend_from_slice(&frames.rgb[i * n..(i + 1) * n]);
    }
    let s = frames.input_px;
    Tensor::from_data(
        TensorData::new(normalise(&bytes), [ids.len(), 3, s, s]),
        device,
    )
}

/// A loss and, for held-out batches, (right, counted) for the accuracy.
pub struct BatchLoss {
    pub loss: Tensor<1>,
    pub right: usize,
    pub counted: usize,
}

/// Pixel-wise cross-entropy of the mask model's class grid; accuracy counts object cells.
pub fn mask_loss(
    model: &MaskModel,
    frames: &LabelledFrames,
    ids: &[usize],
    score: bool,
    device: &Device,
) -> BatchLoss {
    let logits = model.forward(input_batch(frames, ids, device));
    let [b, _, s, _] = logits.dims();
    let cells = s * s;
    let labels: Vec<i64> = ids
        .iter()
        .flat_map(|&i| {
            frames.labels[i * cells..(i + 1) * cells]
                .iter()
                .map(|&v| v as i64)
        })
        .collect();
    let targets =
        Tensor::<4, Int>::from_data(TensorData::new(labels.clone(), [b, 1, s, s]), device);
    let log_p = log_softmax(logits, 1);
    let (right, counted) = if score {
        let predicted = log_p
            .clone()
            .argmax(1)
            .into_data()
            .convert::<i64>()
            .try_into_vec::<i64>()
            .expect("argmax gives ints");
        labels
            .iter()
            .zip(&predicted)
            .filter(|(l, _)| **l != 0)
            .fold((0, 0), |(r, c), (l, p)| (r + usize::from(l == p), c + 1))
    } else {
        (0, 0)
    };
    let loss = log_p.gather(1, targets).mean().neg();
    BatchLoss {
        loss,
        right,
        counted,
    }
}

/// Binary cross-entropy of each cell's class presence plus the L1 error of its depth
/// (over [`DEPTH_SCALE_M`]); accuracy counts presence bits.
pub fn encoder_loss(
    model: &EncoderTrainer,
    frames: &LabelledFrames,
    ids: &[usize],
    score: bool,
    device: &Device,
) -> BatchLoss {
    let features = model.encoder.forward(input_batch(frames, ids, device));
    let (logits, depth) = model.heads.forward(features);
    let [b, k, c, _] = logits.dims();
    let per = k * c * c;
    let presence: Vec<f32> = ids
        .iter()
        .flat_map(|&i| {
            frames.labels[i * per..(i + 1) * per]
                .iter()
                .map(|&v| v as f32)
        })
        .collect();
    let cells = c * c;
    let depth_target: Vec<f32> = ids
        .iter()
        .flat_map(|&i| frames.depth_m[i * cells..(i + 1) * cells].iter())
        .map(|&d| (d / DEPTH_SCALE_M).clamp(0.0, 1.0))
        .collect();
    let y = Tensor::<4>::from_data(TensorData::new(presence.clone(), [b, k, c, c]), device);
    let (right, counted) = if score {
        let predicted = logits
            .clone()
            .into_data()
            .convert::<f32>()
            .try_into_vec::<f32>()
            .expect("f32 logits");
        let right = predicted
            .iter()
            .zip(&presence)
            .filter(|(p, y)| (**p > 0.0) == (**y > 0.5))
            .count();
        (right, predicted.len())
    } else {
        (0, 0)
    };
    debug_assert_eq!(k, MASK_CLASS_NAMES.len());
    // BCE with logits, stably: max(x, 0) − x·y + log(1 + e^−|x|).
    let bce =
        logits.clone().clamp_min(0.0) - logits.clone() * y + (logits.abs().neg().exp() + 1.0).log();
    let d = Tensor::<4>::from_data(TensorData::new(depth_target, [b, 1, c, c]), device);
    let l1 = (depth - d).abs().mean();
    BatchLoss {
        loss: bce.mean() + l1,
        right,
        counted,
    }
}
