//! A linear probe of frozen visual features: a logistic regression from a frame's whole feature
//! map to the classes present anywhere in it, trained on one set of frames and scored on
//! another. It tells how much of what is in view the features keep, against the same network
//! with random weights.

use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::optim::GradientsParams;
use burn::tensor::{Device, Tensor, TensorData};
use serde::Serialize;

use super::VisualEncoder;
use super::frames::{LabelledFrames, Targets};
use super::training::input_batch;
use crate::backend::seeded;
use crate::error::AgentError;
use crate::optimizer::FusedAdamConfig;
use hearth_api::MASK_CLASS_NAMES;

/// The probe's score on the held-out frames: (frame, class) presence pairs, class 0 left out.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ProbeScore {
    pub frames: usize,
    /// Percent of predicted pairs that are present.
    pub precision: f64,
    /// Percent of present pairs predicted.
    pub recall: f64,
    /// Harmonic mean of the two, percent.
    pub f1: f64,
}

/// The encoder `config` describes with seeded random weights, on flex: the probe's baseline.
pub fn random_encoder(config: &super::VisualEncoderConfig, seed: u64) -> VisualEncoder {
    let device = Device::flex();
    seeded(&device, seed, || config.init(&device))
}

/// Features of every frame, flattened: `[frames, channels · cells²]`, and the frame-level class
/// presence `[frames, 119]` (0/1) of each.
fn features_and_presence(
    encoder: &VisualEncoder,
    frames: &LabelledFrames,
    device: &Device,
) -> Result<(Vec<f32>, Vec<f32>, usize), AgentError> {
    let Some(Targets::Presence { cells }) = frames.targets else {
        return Err(AgentError::Invalid(
            "a probe needs frames labelled with presence".into(),
        ));
    };
    let (k, grid) = (MASK_CLASS_NAMES.len(), cells * cells);
    let mut features = Vec::new();
    let ids: Vec<usize> = (0..frames.len).collect();
    for chunk in ids.chunks(32) {
        let f = encoder.forward(input_batch(frames, chunk, device));
        features.extend(
            f.into_data()
                .convert::<f32>()
                .try_into_vec::<f32>()
                .expect("f32 features"),
        );
    }
    let width = features.len() / frames.len.max(1);
    let mut presence = vec![0.0f32; frames.len * k];
    for i in 0..frames.len {
        let labels = &frames.labels[i * k * grid..(i + 1) * k * grid];
        for c in 1..k {
            presence[i * k + c] = f32::from(labels[c * grid..(c + 1) * grid].contains(&1));
        }
    }
    Ok((features, presence, width))
}

/// Trains a probe on `train`'s features of `encoder` and scores it on `test`'s (`epochs`
/// full passes in batches of 64, Adam, seeded).
pub fn linear_probe(
    encoder: &VisualEncoder,
    train: &LabelledFrames,
    test: &LabelledFrames,
    epochs: usize,
    seed: u64,
) -> Result<ProbeScore, AgentError> {
    let plain = Device::flex();
    let (xf, yf, width) = features_and_presence(encoder, train, &plain)?;
    let (xt, yt, _) = features_and_presence(encoder, test, &plain)?;
    let k = MASK_CLASS_NAMES.len();
    let device = plain.clone().autodiff();
    let mut probe: Linear = seeded(&device, seed, || LinearConfig::new(width, k).init(&device));
    let mut optim = FusedAdamConfig::new().init();
    let rows = |x: &[f32], y: &[f32], ids: &[usize], device: &Device| {
        let xs: Vec<f32> = ids
            .iter()
            .flat_map(|&i| &x[i * width..(i + 1) * width])
            .copied()
            .collect();
        let ys: Vec<f32> = ids
            .iter()
            .flat_map(|&i| &y[i * k..(i + 1) * k])
            .copied()
            .collect();
        (
            Tensor::<2>::from_data(TensorData::new(xs, [ids.len(), width]), device),
            Tensor::<2>::from_data(TensorData::new(ys, [ids.len(), k]), device),
        )
    };
    let mut order: Vec<usize> = (0..train.len).collect();
    for epoch in 0..epochs {
        crate::rng::SplitMix(seed ^ (epoch as u64 + 1)).shuffle(&mut order);
        for ids in order.chunks(64) {
            let (x, y) = rows(&xf, &yf, ids, &device);
            let logits = probe.forward(x);
            let loss = (logits.clone().clamp_min(0.0) - logits.clone() * y
                + (logits.abs().neg().exp() + 1.0).log())
            .mean();
            let grads = GradientsParams::from_grads(loss.backward(), &probe);
            probe = optim.step(0.001, probe, grads);
        }
    }
    let probe = probe.valid();
    let ids: Vec<usize> = (0..test.len).collect();
    let (x, _) = rows(&xt, &yt, &ids, &plain);
    let logits = probe
        .forward(x)
        .into_data()
        .convert::<f32>()
        .try_into_vec::<f32>()
        .expect("f32 logits");
    let (mut tp, mut fp, mut fn_) = (0u64, 0u64, 0u64);
    for i in 0..test.len {
        for c in 1..k {
            let (p, y) = (logits[i * k + c] > 0.0, yt[i * k + c] > 0.5);
            tp += u64::from(p && y);
            fp += u64::from(p && !y);
            fn_ += u64::from(!p && y);
        }
    }
    let precision = hearth_api::percent(tp as f64, (tp + fp) as f64);
    let recall = hearth_api::percent(tp as f64, (tp + fn_) as f64);
    let f1 = if precision + recall > 0.0 {
        2.0 * precision * recall / (precision + recall)
    } else {
        0.0
    };
    Ok(ProbeScore {
        frames: test.len,
        precision,
        recall,
        f1,
    })
}
