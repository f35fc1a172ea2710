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

/// Square crops of a batch's frames: the side in input pixels and each frame's top-left
/// corner (even, so the label grid, at half the input's resolution, is cut alike).
#[derive(Clone, Debug, PartialEq)]
pub struct Crops {
    pub side_px: usize,
    pub origins: Vec<(usize, usize)>,
}

impl Crops {
    /// Seeded crops of `side_px` for the frames `ids` of `input_px` inputs, drawn from the batch
    /// itself: the same batch is cut the same way, so a resumed run trains on what an
    /// uninterrupted one would.
    pub fn draw(seed: u64, ids: &[usize], input_px: usize, side_px: usize) -> Crops {
        let span = (input_px.saturating_sub(side_px)) / 2 + 1;
        let batch = ids.iter().fold(seed, |h, &i| {
            crate::rng::SplitMix(h ^ (i as u64).wrapping_mul(0xD6E8_FEB8_6659_FD93)).next()
        });
        let mut rng = crate::rng::SplitMix(batch);
        let origins = ids
            .iter()
            .map(|_| {
                let x = (rng.next() % span as u64) as usize * 2;
                let y = (rng.next() % span as u64) as usize * 2;
                (x, y)
            })
            .collect();
        Crops { side_px, origins }
    }
}

/// The inputs of frames `ids` cut by `crops`.
///
/// # Shapes
///
/// - output: `[ids.len(), 3, crops.side_px, crops.side_px]`
fn cropped_inputs(
    frames: &LabelledFrames,
    ids: &[usize],
    crops: &Crops,
    device: &Device,
) -> Tensor<4> {
    let (s, c) = (frames.input_px, crops.side_px);
    let n = frames.input_len();
    let mut bytes = Vec::with_capacity(ids.len() * 3 * c * c);
    for (&i, &(x0, y0)) in ids.iter().zip(&crops.origins) {
        let frame = &frames.rgb[i * n..(i + 1) * n];
        for ch in 0..3 {
            for y in y0..y0 + c {
                let row = (ch * s + y) * s;
                bytes.extend_from_slice(&frame[row + x0..row + x0 + c]);
            }
        }
    }
    Tensor::from_data(
        TensorData::new(normalise(&bytes), [ids.len(), 3, c, c]),
        device,
    )
}

/// The class grids of frames `ids`, cut by `crops` when given (halved: the grid is half the
/// input's resolution), row-major per frame.
fn grid_labels(frames: &LabelledFrames, ids: &[usize], crops: Option<&Crops>) -> Vec<i64> {
    let side = frames.input_px / 2;
    let cells = side * side;
    let mut labels = Vec::new();
    for (k, &i) in ids.iter().enumerate() {
        let grid = &frames.labels[i * cells..(i + 1) * cells];
        match crops {
            None => labels.extend(grid.iter().map(|&v| v as i64)),
            Some(c) => {
                let (x0, y0) = (c.origins[k].0 / 2, c.origins[k].1 / 2);
                let half = c.side_px / 2;
                for y in y0..y0 + half {
                    labels.extend(
                        grid[y * side + x0..y * side + x0 + half]
                            .iter()
                            .map(|&v| v as i64),
                    );
                }
            }
        }
    }
    labels
}

/// A loss and, for held-out batches, (right, counted) for the accuracy.
pub struct BatchLoss {
    pub loss: Tensor<1>,
    pub right: usize,
    pub counted: usize,
}

/// Per class, the weight of its pixels in [`mask_loss`]: `(median frequency / frequency)^power`
/// over the classes the frames' grids show (clamped to 0.1..10), 1 for the others.
pub fn class_weights(frames: &LabelledFrames, power: f64) -> Vec<f32> {
    let k = MASK_CLASS_NAMES.len();
    let mut counts = vec![0u64; k];
    for &l in &frames.labels {
        counts[(l as usize).min(k - 1)] += 1;
    }
    let mut seen: Vec<u64> = counts.iter().copied().filter(|&c| c > 0).collect();
    seen.sort_unstable();
    let Some(&median) = seen.get(seen.len() / 2) else {
        return vec![1.0; k];
    };
    counts
        .iter()
        .map(|&c| {
            if c == 0 || power == 0.0 {
                1.0
            } else {
                ((median as f64 / c as f64).powf(power)).clamp(0.1, 10.0) as f32
            }
        })
        .collect()
}

/// Pixel-wise cross-entropy of the mask model's class grid, each cell weighted by its class's
/// `weights` entry (none: alike); accuracy counts object cells.
pub fn mask_loss(
    model: &MaskModel,
    frames: &LabelledFrames,
    ids: &[usize],
    score: bool,
    device: &Device,
) -> BatchLoss {
    weighted_mask_loss(model, frames, ids, score, device, None, None)
}

/// [`mask_loss`] with class weights ([`class_weights`]), on crops of the frames when given.
pub fn weighted_mask_loss(
    model: &MaskModel,
    frames: &LabelledFrames,
    ids: &[usize],
    score: bool,
    device: &Device,
    weights: Option<&[f32]>,
    crops: Option<&Crops>,
) -> BatchLoss {
    let input = match crops {
        Some(c) => cropped_inputs(frames, ids, c, device),
        None => input_batch(frames, ids, device),
    };
    let logits = model.forward(input);
    let [b, _, s, _] = logits.dims();
    let labels = grid_labels(frames, ids, crops);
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
    let picked = log_p.gather(1, targets);
    let loss = match weights {
        None => picked.mean().neg(),
        Some(w) => {
            let per_cell: Vec<f32> = labels.iter().map(|&l| w[l as usize]).collect();
            let total: f32 = per_cell.iter().sum();
            let w = Tensor::<4>::from_data(TensorData::new(per_cell, [b, 1, s, s]), device);
            (picked * w).sum().neg() / total.max(1e-6)
        }
    };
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::frames::Targets;
    use crate::perception::image::CellLabels;

    #[test]
    fn crops_cut_inputs_and_labels_alike_and_are_drawn_from_the_batch() {
        // One 8-pixel frame whose every input byte is its column and whose 4 × 4 label grid
        // numbers its cells.
        let frames = LabelledFrames {
            input_px: 8,
            rgb: (0..3 * 64).map(|i| (i % 8) as u8).collect(),
            labels: (0..16).collect(),
            targets: Some(Targets::ClassGrid {
                side: 4,
                rule: CellLabels::Centre,
            }),
            len: 1,
            ..LabelledFrames::default()
        };
        let crops = Crops {
            side_px: 4,
            origins: vec![(4, 2)],
        };
        let input = cropped_inputs(&frames, &[0], &crops, &Device::flex());
        assert_eq!(input.dims(), [1, 3, 4, 4]);
        let columns: Vec<f32> = input.into_data().convert::<f32>().try_to_vec().unwrap();
        let first_row: Vec<f32> = columns[..4].to_vec();
        let expected: Vec<f32> = normalise(&[4, 5, 6, 7]);
        assert_eq!(first_row, expected, "columns 4..8");
        assert_eq!(grid_labels(&frames, &[0], Some(&crops)), vec![6, 7, 10, 11]);
        let a = Crops::draw(3, &[5, 9, 2], 288, 144);
        assert_eq!(
            a,
            Crops::draw(3, &[5, 9, 2], 288, 144),
            "seeded by the batch"
        );
        assert_ne!(a, Crops::draw(3, &[9, 5, 2], 288, 144));
        assert!(
            a.origins
                .iter()
                .all(|&(x, y)| x % 2 == 0 && y % 2 == 0 && x <= 144 && y <= 144)
        );
    }

    #[test]
    fn rare_classes_weigh_more_within_the_clamp_and_power_zero_weighs_alike() {
        // Class 0 on 90 cells, class 5 on 9, class 7 on 1.
        let mut labels = vec![0u8; 90];
        labels.extend([5u8; 9]);
        labels.push(7);
        let frames = LabelledFrames {
            labels,
            targets: Some(Targets::ClassGrid {
                side: 10,
                rule: CellLabels::Centre,
            }),
            len: 1,
            ..LabelledFrames::default()
        };
        let w = class_weights(&frames, 0.5);
        // The median of (1, 9, 90) is 9: class 5 weighs 1, class 0 (9/90)^0.5, class 7 3.
        assert!((w[5] - 1.0).abs() < 1e-6);
        assert!((w[0] - (0.1f32).sqrt()).abs() < 1e-6);
        assert!((w[7] - 3.0).abs() < 1e-6);
        assert_eq!(w[9], 1.0, "a class never seen keeps weight 1");
        assert!(
            class_weights(&frames, 4.0)
                .iter()
                .all(|&v| (0.1..=10.0).contains(&v))
        );
        assert!(class_weights(&frames, 0.0).iter().all(|&v| v == 1.0));
    }
}
