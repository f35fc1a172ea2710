//! Training a perception network on a dataset's frames: seeded batches, Adam, a checkpoint per
//! epoch (weights, optimizer, progress; written atomically), resumable from the last epoch.

use std::path::Path;
use std::time::Instant;

use burn::module::Module;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::Device;

use super::config::{PerceptionEpoch, PerceptionKind, PerceptionReport, PerceptionTrainConfig};
use super::losses::{BatchLoss, Crops, class_weights, encoder_loss, weighted_mask_loss};
use crate::backend::{Backend, seeded};
use crate::error::AgentError;
use crate::optimizer::FusedAdamConfig;
use crate::perception::frames::LabelledFrames;
use crate::perception::{EncoderTrainer, MaskModel};
use crate::rng::SplitMix;
use crate::training::checkpoint::{self, checkpoint};
use crate::training::model_dir::write_atomic;

/// The files of a perception model folder.
pub use crate::training::checkpoint::RunFiles as PerceptionFiles;

/// Trains the network `config.kind` names on `train` (scoring `valid` after each epoch) into
/// `out`, resuming a run `out` holds. `progress(done, total)` counts batches.
pub fn train_perception(
    train: &LabelledFrames,
    valid: &LabelledFrames,
    config: &PerceptionTrainConfig,
    out: &Path,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<PerceptionReport, AgentError> {
    if train.len == 0 {
        return Err(AgentError::Invalid("no training frames".into()));
    }
    if let Some(c) = config.crop_px {
        let side = config.masks.input_px;
        if config.kind != PerceptionKind::Masks || c % 8 != 0 || c == 0 || c > side {
            return Err(AgentError::Invalid(format!(
                "crops of {c} px: the mask model trains on crops that are a multiple of 8 \
                 pixels and at most its {side}-pixel input"
            )));
        }
    }
    crate::training::train::keep_freed_memory();
    std::fs::create_dir_all(out).map_err(|e| AgentError::io(out, e))?;
    let device = Backend::from_env()?.device()?.autodiff();
    let report = PerceptionReport {
        frames: train.len,
        frame_size: train.frame_size,
        epochs: Vec::new(),
    };
    match config.kind {
        PerceptionKind::Masks => {
            let mut model = seeded(&device, config.seed, || config.masks.init(&device));
            if let Some(dir) = &config.init {
                model = initial_weights(model, &config.masks, dir)?;
            }
            let weights = class_weights(train, config.class_weight_power);
            let (seed, crop_px) = (config.seed, config.crop_px);
            let loss =
                move |m: &MaskModel, f: &LabelledFrames, ids: &[usize], score: bool, d: &Device| {
                    // Held-out frames are scored whole, as the model sees frames at inference.
                    let crops = crop_px
                        .filter(|_| !score)
                        .map(|c| Crops::draw(seed, ids, f.input_px, c));
                    weighted_mask_loss(m, f, ids, score, d, Some(&weights), crops.as_ref())
                };
            fit(
                model, report, train, valid, config, out, &device, progress, &loss,
            )
        }
        PerceptionKind::Encoder => {
            let model = seeded(&device, config.seed, || {
                EncoderTrainer::init(&config.encoder, &device)
            });
            fit(
                model,
                report,
                train,
                valid,
                config,
                out,
                &device,
                progress,
                &encoder_loss,
            )
        }
    }
}

/// `model` with the weights of the mask model in `dir`, refused when its shape differs.
fn initial_weights(
    model: MaskModel,
    shape: &crate::perception::MaskModelConfig,
    dir: &Path,
) -> Result<MaskModel, AgentError> {
    let saved = std::fs::read_to_string(PerceptionFiles::of(dir).config)
        .map_err(|e| AgentError::io(dir, e))?;
    let saved: PerceptionTrainConfig =
        serde_json::from_str(&saved).map_err(|e| AgentError::Model {
            path: dir.display().to_string(),
            message: format!("config.json line {}: {e}", e.line()),
        })?;
    if saved.kind != PerceptionKind::Masks {
        return Err(AgentError::Model {
            path: dir.display().to_string(),
            message: format!("holds a {} model, not a masks one", saved.kind.name()),
        });
    }
    let json = |c: &crate::perception::MaskModelConfig| serde_json::to_value(c).ok();
    if json(&saved.masks) != json(shape) {
        return Err(AgentError::Model {
            path: dir.display().to_string(),
            message: format!(
                "holds a mask model of another shape ({:?}) than this run's ({:?})",
                json(&saved.masks),
                json(shape)
            ),
        });
    }
    checkpoint::load_weights(model, dir)
}

type LossFn<M> = dyn Fn(&M, &LabelledFrames, &[usize], bool, &Device) -> BatchLoss;

/// The epochs left of a run, checkpointing after each.
#[allow(clippy::too_many_arguments)]
fn fit<M: Module>(
    mut model: M,
    mut report: PerceptionReport,
    train: &LabelledFrames,
    valid: &LabelledFrames,
    config: &PerceptionTrainConfig,
    out: &Path,
    device: &Device,
    progress: &mut dyn FnMut(usize, usize),
    loss_fn: &LossFn<M>,
) -> Result<PerceptionReport, AgentError> {
    let files = PerceptionFiles::of(out);
    let mut optim = FusedAdamConfig::new().init();
    resume(&mut model, &mut optim, &mut report, config, out)?;
    write_atomic(&files.config, config.to_json().as_bytes())?;
    let batches = train.len.div_ceil(config.batch_size);
    for epoch in report.epochs.len()..config.epochs {
        let mut order: Vec<usize> = (0..train.len).collect();
        SplitMix(config.seed ^ (epoch as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15))
            .shuffle(&mut order);
        let started = Instant::now();
        let mut loss_sum = 0.0f64;
        for (n, ids) in order.chunks(config.batch_size).enumerate() {
            let batch = loss_fn(&model, train, ids, false, device);
            loss_sum += batch.loss.clone().into_scalar::<f32>() as f64 * ids.len() as f64;
            let grads = GradientsParams::from_grads(batch.loss.backward(), &model);
            let lr = config.learning_rate_at(epoch * batches + n, config.epochs * batches);
            model = optim.step(lr, model, grads);
            progress(epoch * batches + n + 1, config.epochs * batches);
        }
        let seconds = started.elapsed().as_secs_f64();
        let (valid_loss, valid_accuracy) = score(&model.valid(), valid, config, loss_fn);
        report.epochs.push(PerceptionEpoch {
            epoch: epoch + 1,
            train_loss: loss_sum / train.len as f64,
            valid_loss,
            valid_accuracy,
            frames_per_s: train.len as f64 / seconds.max(1e-9),
        });
        checkpoint(&model, &optim, &report, out)?;
    }
    Ok(report)
}

/// Mean loss and accuracy over the held-out frames (none when there are none).
fn score<M: Module>(
    model: &M,
    valid: &LabelledFrames,
    config: &PerceptionTrainConfig,
    loss_fn: &LossFn<M>,
) -> (Option<f64>, Option<f64>) {
    if valid.len == 0 {
        return (None, None);
    }
    let device = Backend::from_env()
        .and_then(|b| b.device())
        .unwrap_or_else(|_| Device::flex());
    let ids: Vec<usize> = (0..valid.len).collect();
    let (mut loss, mut right, mut counted) = (0.0f64, 0usize, 0usize);
    for chunk in ids.chunks(config.batch_size) {
        let b = loss_fn(model, valid, chunk, true, &device);
        loss += b.loss.into_scalar::<f32>() as f64 * chunk.len() as f64;
        right += b.right;
        counted += b.counted;
    }
    (
        Some(loss / valid.len as f64),
        Some(100.0 * right as f64 / counted.max(1) as f64),
    )
}

/// Resumes a run `out` holds, if it holds one with this configuration and a finished epoch
/// on the same frames.
fn resume<M: Module>(
    model: &mut M,
    optim: &mut ModuleOptimizer,
    report: &mut PerceptionReport,
    config: &PerceptionTrainConfig,
    out: &Path,
) -> Result<(), AgentError> {
    let Some(saved) = checkpoint::resume::<M, PerceptionReport>(
        model,
        optim,
        &|saved| saved == config.to_json(),
        out,
    )?
    else {
        return Ok(());
    };
    if saved.frames != report.frames || saved.frame_size != report.frame_size {
        return Err(AgentError::Model {
            path: out.display().to_string(),
            message: format!(
                "was trained on {} frames of {:?}, now {} of {:?}; use a new folder",
                saved.frames, saved.frame_size, report.frames, report.frame_size
            ),
        });
    }
    *report = saved;
    Ok(())
}
