//! Training and evaluating a language module: length-bucketed batches, Adam, a checkpoint per
//! epoch (model, optimizer, vocabulary, classes and the full configuration, written atomically),
//! resumable, seeded and deterministic.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use burn::module::{Module, ModuleMapper, Param};
use burn::nn::loss::CrossEntropyLossConfig;
use burn::optim::GradientsParams;
use burn::tensor::{DType, Device, Int, Tensor, TensorData};
use serde::{Deserialize, Serialize};

use crate::backend::Backend;
use crate::classifier::{Classifier, ClassifierConfig};
use crate::encoder::LanguageEncoderConfig;
use crate::error::AgentError;
use crate::examples::{Example, Module as LangModule};
use crate::optimizer::FusedAdamConfig;
use crate::tokenizer::Tokenizer;

/// Longest token sequence a module reads; longer texts are cut.
pub const MAX_TOKENS: usize = 80;

/// Everything a training run is defined by; saved beside the model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    /// Which module.
    pub module: LangModule,
    /// Passes over the training examples. Default: 3.
    pub epochs: usize,
    /// Examples per batch (of equal length). Default: 64.
    pub batch_size: usize,
    /// Adam's learning rate. Default: 0.002.
    pub learning_rate: f64,
    /// Seed of the initial weights and the batch order. Default: 0.
    pub seed: u64,
    /// Word embedding size. Default: 100.
    pub embed_dim: usize,
    /// LSTM hidden units per direction. Default: 128.
    pub hidden: usize,
    /// Words seen fewer times than this in training are `<unk>`. Default: 2.
    pub min_count: usize,
}

impl TrainConfig {
    /// The defaults for `module`.
    pub fn new(module: LangModule) -> TrainConfig {
        TrainConfig {
            module,
            epochs: 3,
            batch_size: 64,
            learning_rate: 0.002,
            seed: 0,
            embed_dim: 100,
            hidden: 128,
            min_count: 2,
        }
    }
}

/// One epoch's numbers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochStats {
    pub epoch: usize,
    pub train_loss: f64,
    /// Training accuracy over the epoch's batches, percent.
    pub train_accuracy: f64,
    /// Accuracy on the held-out examples, percent, when there are any.
    pub valid_accuracy: Option<f64>,
    /// Training throughput, examples per second.
    pub examples_per_s: f64,
}

/// What training did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainReport {
    pub examples: usize,
    pub epochs: Vec<EpochStats>,
}

/// A trained module with its vocabulary and classes.
pub struct LanguageModel {
    pub config: TrainConfig,
    pub tokenizer: Tokenizer,
    pub classes: Vec<String>,
    model: Classifier,
    device: Device,
}

/// Casts every float parameter of a module to one dtype.
struct CastFloats(DType);

impl ModuleMapper for CastFloats {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let dtype = self.0;
        param.map(|t| t.cast(dtype))
    }
}

/// Copies the model folder `dir` to `out` with its weights stored in half precision (f16), half
/// the size; [`LanguageModel::load`] reads either. Returns the weight file's bytes before and after.
pub fn compact(dir: &Path, out: &Path) -> Result<(u64, u64), AgentError> {
    let model = LanguageModel::load(dir)?;
    std::fs::create_dir_all(out).map_err(|e| AgentError::io(out, e))?;
    let (_, _, _, model_in, _) = files(dir);
    let (_, _, _, model_out, _) = files(out);
    for name in [
        "config.json",
        "vocab.json",
        "classes.json",
        "progress.json",
        "learning_curve.png",
    ] {
        let from = dir.join(name);
        if from.is_file() && dir != out {
            let bytes = std::fs::read(&from).map_err(|e| AgentError::io(&from, e))?;
            write_atomic(&out.join(name), &bytes)?;
        }
    }
    let tmp = model_out.with_extension("bpk.tmp");
    model
        .model
        .map(&mut CastFloats(DType::F16))
        .save_file(&tmp)
        .map_err(|e| AgentError::Model {
            path: out.display().to_string(),
            message: format!("saving: {e:?}"),
        })?;
    let size = |p: &Path| {
        std::fs::metadata(p)
            .map(|m| m.len())
            .map_err(|e| AgentError::io(p, e))
    };
    let before = size(&model_in)?;
    std::fs::rename(&tmp, &model_out).map_err(|e| AgentError::io(&model_out, e))?;
    Ok((before, size(&model_out)?))
}

/// The files of a model folder.
fn files(dir: &Path) -> (PathBuf, PathBuf, PathBuf, PathBuf, PathBuf) {
    (
        dir.join("config.json"),
        dir.join("vocab.json"),
        dir.join("classes.json"),
        dir.join("model.bpk"),
        dir.join("progress.json"),
    )
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), AgentError> {
    let tmp = path.with_extension(format!("tmp{}", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| AgentError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| AgentError::io(path, e))
}

fn read_json<T: for<'de> Deserialize<'de>>(path: &Path, dir: &Path) -> Result<T, AgentError> {
    let text = std::fs::read_to_string(path).map_err(|e| AgentError::Model {
        path: dir.display().to_string(),
        message: format!("{}: {e}", path.display()),
    })?;
    serde_json::from_str(&text).map_err(|e| AgentError::Model {
        path: dir.display().to_string(),
        message: format!("{}:{}: {e}", path.display(), e.line()),
    })
}

fn classifier_config(config: &TrainConfig, vocab: usize, classes: usize) -> ClassifierConfig {
    ClassifierConfig::new(
        LanguageEncoderConfig::new(vocab)
            .with_embed_dim(config.embed_dim)
            .with_hidden(config.hidden),
        classes,
    )
}

impl LanguageModel {
    /// Loads a model folder written by [`train`]. A missing or corrupt file is refused, naming it.
    pub fn load(dir: &Path) -> Result<LanguageModel, AgentError> {
        let (config_path, vocab_path, classes_path, model_path, _) = files(dir);
        let config: TrainConfig = read_json(&config_path, dir)?;
        let words: Vec<String> = read_json(&vocab_path, dir)?;
        let classes: Vec<String> = read_json(&classes_path, dir)?;
        let device = Backend::from_env()?.device()?;
        let tokenizer = Tokenizer::from_words(words);
        // Weights saved as f32 or f16 (see [`compact`]) both load, cast to the module's f32.
        let model_error = |e: burn::store::RecordError| AgentError::Model {
            path: dir.display().to_string(),
            message: format!("{}: {e:?}", model_path.display()),
        };
        let record = burn::store::ModuleRecord::load(&model_path).map_err(model_error)?;
        let model = classifier_config(&config, tokenizer.len(), classes.len())
            .init(&device)
            .try_load_record(record.cast_to_module_dtype())
            .map_err(model_error)?;
        Ok(LanguageModel {
            config,
            tokenizer,
            classes,
            model,
            device,
        })
    }

    /// The model shipped with Hearth in `assets/models/<pcc|oem>/`, trained on ALFRED's train split.
    pub fn bundled(module: LangModule) -> Result<LanguageModel, AgentError> {
        let name = match module {
            LangModule::Pcc => "pcc",
            LangModule::Oem => "oem",
        };
        LanguageModel::load(
            &Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../assets/models")
                .join(name),
        )
    }

    /// The predicted class of each text (subgoal types for the PCC, object classes for the OEM).
    pub fn predict(&self, texts: &[String]) -> Vec<String> {
        let ids: Vec<Vec<usize>> = texts.iter().map(|t| encode(&self.tokenizer, t)).collect();
        predict_ids(&self.model, &ids, &self.device)
            .into_iter()
            .map(|k| self.classes[k].clone())
            .collect()
    }
}

fn encode(tokenizer: &Tokenizer, text: &str) -> Vec<usize> {
    let mut ids = tokenizer.encode(text);
    ids.truncate(MAX_TOKENS);
    ids
}

/// A tensor of equal-length token sequences.
fn batch_tensor(seqs: &[&Vec<usize>], device: &Device) -> Tensor<2, Int> {
    let (b, t) = (seqs.len(), seqs[0].len());
    let flat: Vec<i64> = seqs
        .iter()
        .flat_map(|s| s.iter().map(|&i| i as i64))
        .collect();
    Tensor::<2, Int>::from_data(TensorData::new(flat, [b, t]), device)
}

/// Batches of indices with equal sequence lengths, at most `size` each, in a seeded order.
fn buckets(ids: &[Vec<usize>], size: usize, seed: u64) -> Vec<Vec<usize>> {
    let mut by_len: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (i, s) in ids.iter().enumerate() {
        by_len.entry(s.len()).or_default().push(i);
    }
    let mut rng = SplitMix(seed);
    let mut batches = Vec::new();
    for (_, mut members) in by_len {
        rng.shuffle(&mut members);
        batches.extend(members.chunks(size.max(1)).map(<[usize]>::to_vec));
    }
    rng.shuffle(&mut batches);
    batches
}

fn predict_ids(model: &Classifier, ids: &[Vec<usize>], device: &Device) -> Vec<usize> {
    let mut out = vec![0; ids.len()];
    for batch in buckets(ids, 256, 0) {
        let seqs: Vec<&Vec<usize>> = batch.iter().map(|&i| &ids[i]).collect();
        let logits = model.forward(batch_tensor(&seqs, device));
        let best: Vec<i64> = logits
            .argmax(1)
            .into_data()
            .convert::<i64>()
            .try_to_vec::<i64>()
            .expect("argmax gives integers");
        for (&i, &k) in batch.iter().zip(&best) {
            out[i] = k as usize;
        }
    }
    out
}

/// Keeps freed memory in the process for reuse instead of handing blocks of a few megabytes back
/// to the kernel and faulting them in again on the next batch (glibc's default adapts its
/// threshold, but it still trims). Measured on the `lang_train` bench: 10–20% faster training.
/// No-op off glibc.
fn keep_freed_memory() {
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
    let (config_path, vocab_path, classes_path, model_path, progress_path) = files(out);
    let optim_path = out.join("optimizer.bpk");
    // Vocabulary and classes from the training examples alone.
    let tokenizer = Tokenizer::build(train.iter().map(|e| e.text.as_str()), config.min_count);
    let mut classes: Vec<String> = match config.module {
        LangModule::Pcc => crate::examples::SUBGOAL_CLASSES
            .iter()
            .map(|s| s.to_string())
            .collect(),
        LangModule::Oem => train
            .iter()
            .map(|e| e.label.clone())
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect(),
    };
    classes.dedup();
    let class_of = |label: &str| classes.iter().position(|c| c == label);
    let ids: Vec<Vec<usize>> = train.iter().map(|e| encode(&tokenizer, &e.text)).collect();
    let labels: Vec<usize> = train
        .iter()
        .map(|e| class_of(&e.label).unwrap_or(0))
        .collect();
    let device = Backend::from_env()?.device()?.autodiff();
    device.seed(config.seed);
    let mut model = classifier_config(config, tokenizer.len(), classes.len()).init(&device);
    let mut optim = FusedAdamConfig::new().init();
    let mut report = TrainReport {
        examples: train.len(),
        epochs: Vec::new(),
    };
    // Resume: the same configuration and a finished epoch on disk.
    if progress_path.exists() {
        let saved: TrainConfig = read_json(&config_path, out)?;
        if saved != *config {
            return Err(AgentError::Model {
                path: out.display().to_string(),
                message: "holds a run with another configuration; use a new folder".into(),
            });
        }
        report = read_json(&progress_path, out)?;
        model = model
            .try_load_file(&model_path)
            .map_err(|e| AgentError::Model {
                path: out.display().to_string(),
                message: format!("{}: {e:?}", model_path.display()),
            })?;
        optim = optim.load(&optim_path).map_err(|e| AgentError::Model {
            path: out.display().to_string(),
            message: format!("{}: {e:?}", optim_path.display()),
        })?;
    }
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
    )?;
    let loss_fn = CrossEntropyLossConfig::new().init(&device);
    let valid_ids: Vec<Vec<usize>> = valid.iter().map(|e| encode(&tokenizer, &e.text)).collect();
    for epoch in report.epochs.len()..config.epochs {
        let batches = buckets(
            &ids,
            config.batch_size,
            config.seed.wrapping_add(epoch as u64 * 0x9E37_79B9),
        );
        let started = Instant::now();
        let (mut loss_sum, mut correct, mut seen) = (0.0f64, 0usize, 0usize);
        for (n, batch) in batches.iter().enumerate() {
            let seqs: Vec<&Vec<usize>> = batch.iter().map(|&i| &ids[i]).collect();
            let targets: Vec<i64> = batch.iter().map(|&i| labels[i] as i64).collect();
            let targets =
                Tensor::<1, Int>::from_data(TensorData::new(targets, [batch.len()]), &device);
            let logits = model.forward(batch_tensor(&seqs, &device));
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
        let valid_accuracy = (!valid.is_empty()).then(|| {
            let predicted = predict_ids(&model.valid(), &valid_ids, &device);
            let right = predicted
                .iter()
                .zip(valid)
                .filter(|(k, e)| classes.get(**k) == Some(&e.label))
                .count();
            100.0 * right as f64 / valid.len() as f64
        });
        report.epochs.push(EpochStats {
            epoch: epoch + 1,
            train_loss: loss_sum / seen.max(1) as f64,
            train_accuracy: 100.0 * correct as f64 / seen.max(1) as f64,
            valid_accuracy,
            examples_per_s: seen as f64 / seconds.max(1e-9),
        });
        // Checkpoint: weights and optimizer first, progress last (it marks the epoch done).
        let tmp = model_path.with_extension("bpk.tmp");
        model
            .clone()
            .valid()
            .save_file(&tmp)
            .map_err(|e| AgentError::Model {
                path: out.display().to_string(),
                message: format!("saving: {e:?}"),
            })?;
        std::fs::rename(&tmp, &model_path).map_err(|e| AgentError::io(&model_path, e))?;
        let otmp = optim_path.with_extension("bpk.tmp");
        optim.save(&otmp).map_err(|e| AgentError::Model {
            path: out.display().to_string(),
            message: format!("saving the optimizer: {e:?}"),
        })?;
        std::fs::rename(&otmp, &optim_path).map_err(|e| AgentError::io(&optim_path, e))?;
        write_atomic(
            &progress_path,
            serde_json::to_string_pretty(&report)
                .expect("report serialises")
                .as_bytes(),
        )?;
    }
    Ok(report)
}

/// Accuracy of a model on examples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalReport {
    pub module: LangModule,
    pub split: String,
    pub examples: usize,
    /// Share of examples classified right, percent.
    pub accuracy: f64,
    /// Share of annotations whose every example is right, percent.
    pub exact_match: f64,
    /// Per class: examples, right, and the class most often predicted instead.
    pub confusion: BTreeMap<String, ClassStats>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClassStats {
    pub examples: usize,
    pub correct: usize,
    pub most_confused_with: Option<String>,
}

/// Scores `model` on `examples` of `split`.
pub fn evaluate(model: &LanguageModel, examples: &[Example], split: &str) -> EvalReport {
    let texts: Vec<String> = examples.iter().map(|e| e.text.clone()).collect();
    let predicted = model.predict(&texts);
    let mut confusion: BTreeMap<String, ClassStats> = BTreeMap::new();
    let mut wrong_as: BTreeMap<(String, String), usize> = BTreeMap::new();
    let mut groups: BTreeMap<usize, bool> = BTreeMap::new();
    for (e, p) in examples.iter().zip(&predicted) {
        let s = confusion.entry(e.label.clone()).or_default();
        s.examples += 1;
        let ok = *p == e.label;
        s.correct += usize::from(ok);
        if !ok {
            *wrong_as.entry((e.label.clone(), p.clone())).or_default() += 1;
        }
        *groups.entry(e.group).or_insert(true) &= ok;
    }
    for (label, s) in confusion.iter_mut() {
        s.most_confused_with = wrong_as
            .iter()
            .filter(|((l, _), _)| l == label)
            .max_by_key(|(_, n)| **n)
            .map(|((_, p), _)| p.clone());
    }
    let right = examples
        .iter()
        .zip(&predicted)
        .filter(|(e, p)| **p == e.label)
        .count();
    let pct = |a: usize, b: usize| {
        if b == 0 {
            0.0
        } else {
            100.0 * a as f64 / b as f64
        }
    };
    EvalReport {
        module: model.config.module,
        split: split.into(),
        examples: examples.len(),
        accuracy: pct(right, examples.len()),
        exact_match: pct(groups.values().filter(|v| **v).count(), groups.len()),
        confusion,
    }
}

/// SplitMix64, for batch order.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn shuffle<T>(&mut self, v: &mut [T]) {
        for i in (1..v.len()).rev() {
            let j = (self.next() % (i as u64 + 1)) as usize;
            v.swap(i, j);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

#[cfg(test)]
mod compact_tests {
    use super::*;

    #[test]
    fn a_half_precision_copy_is_half_the_size_and_predicts_the_same() {
        let dir = std::env::temp_dir().join(format!("hearth-compact-{}", std::process::id()));
        let out = dir.join("f16");
        let _ = std::fs::remove_dir_all(&dir);
        let toy: Vec<Example> = (0..64)
            .map(|i| Example {
                text: [
                    "walk to the fridge",
                    "pick up the apple",
                    "heat the mug",
                    "put it down",
                ][i % 4]
                    .to_string(),
                label: ["GotoLocation", "PickupObject", "HeatObject", "PutObject"][i % 4]
                    .to_string(),
                group: i,
            })
            .collect();
        let config = TrainConfig {
            epochs: 4,
            min_count: 1,
            hidden: 16,
            embed_dim: 8,
            ..TrainConfig::new(LangModule::Pcc)
        };
        train(&toy, &[], &config, &dir, &mut |_, _| {}).unwrap();
        let (before, after) = compact(&dir, &out).unwrap();
        assert!(after * 10 < before * 6, "{before} -> {after} bytes");
        let texts: Vec<String> = toy.iter().take(4).map(|e| e.text.clone()).collect();
        let full = LanguageModel::load(&dir).unwrap().predict(&texts);
        let half = LanguageModel::load(&out).unwrap().predict(&texts);
        assert_eq!(full, half);
        std::fs::remove_dir_all(dir).unwrap();
    }
}

#[cfg(test)]
mod bundled_tests {
    use super::*;

    #[test]
    fn the_shipped_pcc_reads_human_instructions() {
        let pcc = LanguageModel::bundled(LangModule::Pcc).unwrap();
        let out = pcc.predict(&[
            "Turn around and walk to the garbage bin by the TV.".into(),
            "Pick up the blue credit card on the TV stand.".into(),
            "Put the apple in the microwave and heat it up, then take it out.".into(),
        ]);
        assert_eq!(out, ["GotoLocation", "PickupObject", "HeatObject"]);
        let oem = LanguageModel::bundled(LangModule::Oem).unwrap();
        assert_eq!(
            oem.predict(&["Walk to the fridge. Open the fridge and take out the tomato.".into()]),
            ["Fridge"]
        );
    }
}
