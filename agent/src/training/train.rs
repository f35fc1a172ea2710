//! Training a language module: length-bucketed batches, Adam, a checkpoint per epoch (model,
//! optimizer, vocabulary, classes and the full configuration, written atomically), resumable,
//! seeded and deterministic.

use std::path::Path;
use std::time::Instant;

use burn::module::Module;
use burn::nn::loss::CrossEntropyLossConfig;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::{Int, Tensor, TensorData};

use super::batches::buckets;
use super::config::{EpochStats, TrainConfig, TrainReport};
use super::model::{batch_tensor, encode, predict_ids};
use super::model_dir::{classifier_config, files, read_json, write_atomic};
use crate::backend::{Backend, seeded};
use crate::classifier::Classifier;
use crate::error::AgentError;
use crate::examples::{Example, Module as LangModule};
use crate::optimizer::FusedAdamConfig;
use crate::tokenizer::Tokenizer;

/// Keeps freed memory in the process for reuse instead of handing blocks of a few megabytes back
/// to the kernel and faulting them in again on the next batch (glibc's default adapts its
/// threshold, but it still trims). Measured on the `lang_train` bench: 10–20% faster training.
/// The `hearth` binary sets it at start for every command. No-op off glibc.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets allocator parameters; it is safe to call at any time.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 256 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 1 << 30);
    }
}

/// Trains a module on `train` (validating on `valid` after each epoch) into `out`: after every
/// epoch the model, the optimizer state and the progress are saved, so a rerun resumes from the
/// last finished epoch. `progress(done, total)` reports batches.
pub fn train(
    train: &[Example],
    valid: &[Example],
    config: &TrainConfig,
    out: &Path,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<TrainReport, AgentError> {
    keep_freed_memory();
    std::fs::create_dir_all(out).map_err(|e| AgentError::io(out, e))?;
    let (tokenizer, classes) = vocabulary_and_classes(train, config);
    let class_of = |label: &str| classes.iter().position(|c| c == label);
    let data = Encoded {
        ids: train.iter().map(|e| encode(&tokenizer, &e.text)).collect(),
        labels: train
            .iter()
            .map(|e| class_of(&e.label).unwrap_or(0))
            .collect(),
    };
    let device = Backend::from_env()?.device()?.autodiff();
    let model = seeded(&device, config.seed, || {
        classifier_config(config, tokenizer.len(), classes.len()).init(&device)
    });
    let mut run = Run {
        model,
        optim: FusedAdamConfig::new().init(),
        report: TrainReport {
            examples: train.len(),
            epochs: Vec::new(),
        },
    };
    resume(&mut run, config, out)?;
    write_run_files(config, &tokenizer, &classes, out)?;
    let valid_ids: Vec<Vec<usize>> = valid.iter().map(|e| encode(&tokenizer, &e.text)).collect();
    for epoch in run.report.epochs.len()..config.epochs {
        let (model, mut stats) = train_epoch(
            run.model,
            &mut run.optim,
            &data,
            config,
            epoch,
            &device,
            progress,
        );
        run.model = model;
        stats.valid_accuracy = (!valid.is_empty()).then(|| {
            let predicted = predict_ids(&run.model.valid(), &valid_ids, &device);
            let right = predicted
                .iter()
                .zip(valid)
                .filter(|(k, e)| classes.get(**k) == Some(&e.label))
                .count();
            100.0 * right as f64 / valid.len() as f64
        });
        run.report.epochs.push(stats);
        checkpoint(&run, out)?;
    }
    Ok(run.report)
}

/// A run in progress: the model, the optimizer and the epochs finished.
struct Run {
    model: Classifier,
    optim: ModuleOptimizer,
    report: TrainReport,
}

/// The training examples as token ids and class indices.
struct Encoded {
    ids: Vec<Vec<usize>>,
    labels: Vec<usize>,
}

/// The vocabulary and the classes, from the training examples alone: the PCC's eight subgoal
/// types, or the OEM's object classes in sorted order.
fn vocabulary_and_classes(train: &[Example], config: &TrainConfig) -> (Tokenizer, Vec<String>) {
    let tokenizer = Tokenizer::build(train.iter().map(|e| e.text.as_str()), config.min_count);
    let mut classes: Vec<String> = match config.module {
        LangModule::Pcc => crate::examples::subgoal_classes(),
        LangModule::Oem => train
            .iter()
            .map(|e| e.label.clone())
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect(),
    };
    classes.dedup();
    (tokenizer, classes)
}

/// Resumes a run `out` holds, if it holds one with this configuration and a finished epoch.
fn resume(run: &mut Run, config: &TrainConfig, out: &Path) -> Result<(), AgentError> {
    let (config_path, _, _, model_path, progress_path) = files(out);
    let optim_path = out.join("optimizer.bpk");
    if !progress_path.exists() {
        return Ok(());
    }
    let saved: TrainConfig = read_json(&config_path, out)?;
    if saved != *config {
        return Err(AgentError::Model {
            path: out.display().to_string(),
            message: "holds a run with another configuration; use a new folder".into(),
        });
    }
    run.report = read_json(&progress_path, out)?;
    run.model = run
        .model
        .clone()
        .try_load_file(&model_path)
        .map_err(|e| AgentError::Model {
            path: out.display().to_string(),
            message: format!("{}: {e:?}", model_path.display()),
        })?;
    run.optim = run
        .optim
        .clone()
        .load(&optim_path)
        .map_err(|e| AgentError::Model {
            path: out.display().to_string(),
            message: format!("{}: {e:?}", optim_path.display()),
        })?;
    Ok(())
}

/// The configuration, vocabulary and classes beside the model.
fn write_run_files(
    config: &TrainConfig,
    tokenizer: &Tokenizer,
    classes: &[String],
    out: &Path,
) -> Result<(), AgentError> {
    let (config_path, vocab_path, classes_path, _, _) = files(out);
    write_atomic(
        &config_path,
        serde_json::to_string_pretty(config)
            .expect("config serialises")
            .as_bytes(),
    )?;
    write_atomic(
        &vocab_path,
        serde_json::to_string(&tokenizer.words)
            .expect("vocabulary serialises")
            .as_bytes(),
    )?;
    write_atomic(
        &classes_path,
        serde_json::to_string(&classes)
            .expect("classes serialise")
            .as_bytes(),
    )
}

/// One pass over the training examples in seeded length buckets; validation is the caller's.
fn train_epoch(
    mut model: Classifier,
    optim: &mut ModuleOptimizer,
    data: &Encoded,
    config: &TrainConfig,
    epoch: usize,
    device: &burn::tensor::Device,
    progress: &mut dyn FnMut(usize, usize),
) -> (Classifier, EpochStats) {
    let loss_fn = CrossEntropyLossConfig::new().init(device);
    let batches = buckets(
        &data.ids,
        config.batch_size,
        config.seed.wrapping_add(epoch as u64 * 0x9E37_79B9),
    );
    let started = Instant::now();
    let (mut loss_sum, mut correct, mut seen) = (0.0f64, 0usize, 0usize);
    for (n, batch) in batches.iter().enumerate() {
        let seqs: Vec<&Vec<usize>> = batch.iter().map(|&i| &data.ids[i]).collect();
        let targets: Vec<i64> = batch.iter().map(|&i| data.labels[i] as i64).collect();
        let targets = Tensor::<1, Int>::from_data(TensorData::new(targets, [batch.len()]), device);
        let logits = model.forward(batch_tensor(&seqs, device));
        let loss = loss_fn.forward(logits.clone(), targets.clone());
        let predicted = logits.argmax(1).reshape([batch.len()]);
        correct += predicted.equal(targets).int().sum().into_scalar::<i64>() as usize;
        seen += batch.len();
        loss_sum += loss.clone().into_scalar::<f32>() as f64 * batch.len() as f64;
        let grads = GradientsParams::from_grads(loss.backward(), &model);
        model = optim.step(config.learning_rate, model, grads);
        progress(epoch * batches.len() + n + 1, config.epochs * batches.len());
    }
    let seconds = started.elapsed().as_secs_f64();
    let stats = EpochStats {
        epoch: epoch + 1,
        train_loss: loss_sum / seen.max(1) as f64,
        train_accuracy: 100.0 * correct as f64 / seen.max(1) as f64,
        valid_accuracy: None,
        examples_per_s: seen as f64 / seconds.max(1e-9),
    };
    (model, stats)
}

/// Checkpoint: weights and optimizer first, progress last (it marks the epoch done).
fn checkpoint(run: &Run, out: &Path) -> Result<(), AgentError> {
    let (_, _, _, model_path, progress_path) = files(out);
    let optim_path = out.join("optimizer.bpk");
    let tmp = model_path.with_extension("bpk.tmp");
    run.model
        .clone()
        .valid()
        .save_file(&tmp)
        .map_err(|e| AgentError::Model {
            path: out.display().to_string(),
            message: format!("saving: {e:?}"),
        })?;
    std::fs::rename(&tmp, &model_path).map_err(|e| AgentError::io(&model_path, e))?;
    let otmp = optim_path.with_extension("bpk.tmp");
    run.optim.save(&otmp).map_err(|e| AgentError::Model {
        path: out.display().to_string(),
        message: format!("saving the optimizer: {e:?}"),
    })?;
    std::fs::rename(&otmp, &optim_path).map_err(|e| AgentError::io(&optim_path, e))?;
    write_atomic(
        &progress_path,
        serde_json::to_string_pretty(&run.report)
            .expect("report serialises")
            .as_bytes(),
    )
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;
    use crate::training::{LanguageModel, evaluate};

    /// A toy split the project writes itself: three phrasings per subgoal type over a few objects.
    fn toy(offset: usize) -> Vec<Example> {
        let objects = [
            "apple", "mug", "knife", "towel", "book", "pan", "lamp", "egg",
        ];
        let phrasings: [(&str, &[&str]); 4] = [
            (
                "GotoLocation",
                &[
                    "walk to the {o}",
                    "turn left and go to the {o}",
                    "head over to the {o}",
                ],
            ),
            (
                "PickupObject",
                &[
                    "pick up the {o}",
                    "grab the {o}",
                    "take the {o} from the table",
                ],
            ),
            (
                "PutObject",
                &[
                    "put the {o} in the sink",
                    "place the {o} on the counter",
                    "set the {o} down",
                ],
            ),
            (
                "HeatObject",
                &[
                    "heat the {o} in the microwave",
                    "warm the {o} up",
                    "microwave the {o}",
                ],
            ),
        ];
        let mut out = Vec::new();
        for (k, o) in objects.iter().enumerate() {
            for (label, ps) in phrasings {
                let p = ps[(k + offset) % ps.len()];
                out.push(Example {
                    text: p.replace("{o}", o),
                    label: label.into(),
                    group: k,
                });
            }
        }
        out
    }

    fn temp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("hearth-agent-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    fn small() -> TrainConfig {
        TrainConfig {
            epochs: 12,
            batch_size: 8,
            learning_rate: 0.01,
            embed_dim: 16,
            hidden: 16,
            min_count: 1,
            ..TrainConfig::new(LangModule::Pcc)
        }
    }

    #[test]
    fn a_tiny_pcc_learns_a_toy_split_and_reloads_to_the_same_predictions() {
        let dir = temp("toy");
        let (train_set, valid_set) = (toy(0).into_iter().chain(toy(1)).collect::<Vec<_>>(), toy(2));
        let report = train(&train_set, &valid_set, &small(), &dir, &mut |_, _| {}).unwrap();
        let last = report.epochs.last().unwrap();
        assert!(last.train_accuracy > 90.0, "{report:?}");
        let model = LanguageModel::load(&dir).unwrap();
        let r = evaluate(&model, &valid_set, "toy");
        assert!(r.accuracy >= 75.0, "{r:?}");
        assert_eq!(
            Some(r.accuracy),
            last.valid_accuracy,
            "a reloaded model predicts what the trained one did"
        );
        // Resuming a finished run trains nothing more and keeps the numbers.
        let again = train(&train_set, &valid_set, &small(), &dir, &mut |_, _| {
            panic!("no batches left")
        })
        .unwrap();
        let accuracies = |r: &TrainReport| {
            r.epochs
                .iter()
                .map(|e| (e.train_accuracy, e.valid_accuracy))
                .collect::<Vec<_>>()
        };
        assert_eq!(accuracies(&again), accuracies(&report));
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_corrupt_checkpoint_is_refused_naming_the_file() {
        let dir = temp("corrupt");
        let config = TrainConfig {
            epochs: 1,
            ..small()
        };
        train(&toy(0), &[], &config, &dir, &mut |_, _| {}).unwrap();
        std::fs::write(dir.join("model.bpk"), b"not a model").unwrap();
        let e = LanguageModel::load(&dir)
            .err()
            .expect("a corrupt model must not load")
            .to_string();
        assert!(e.contains("model.bpk"), "{e}");
        std::fs::remove_file(dir.join("vocab.json")).unwrap();
        let e = LanguageModel::load(&dir).err().unwrap().to_string();
        assert!(e.contains("vocab.json"), "{e}");
        std::fs::remove_dir_all(dir).unwrap();
    }
}
