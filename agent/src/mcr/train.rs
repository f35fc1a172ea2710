//! Training one policy by imitation: a vocabulary from the training instructions, seeded
//! batches of sequences, Adam with MCR-Agent's step decay, a checkpoint per epoch (weights,
//! optimizer, progress; atomic), resumable from the last finished epoch.

use std::path::Path;
use std::time::Instant;

use burn::module::{Module, ModuleMapper, Param};
use burn::optim::{GradientsAccumulator, GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor};

use super::config::{McrEpoch, McrReport, McrTrainConfig};
use super::data::PolicyData;
use super::flat::FlatPolicy;
use super::interaction::InteractionPolicyConfig;
use super::losses::{SequenceLoss, Shard, flat_loss, interaction_loss, master_loss};
use super::master::{MasterPolicy, MasterPolicyConfig};
use super::module::PolicyModule;
use crate::backend::{Backend, seeded};
use crate::error::AgentError;
use crate::optimizer::FusedAdamConfig;
use crate::rng::SplitMix;
use crate::tokenizer::Tokenizer;
use crate::training::checkpoint::{RunFiles, checkpoint, resume};
use crate::training::model_dir::{read_json, write_atomic};

/// The vocabulary file of a policy folder.
pub const VOCAB_FILE: &str = "vocab.json";

/// Token ids of every sequence's instruction, cut to `max_tokens`.
pub fn tokenize(tokenizer: &Tokenizer, data: &PolicyData, max_tokens: usize) -> Vec<Vec<usize>> {
    data.sequences
        .iter()
        .map(|s| {
            let mut ids = tokenizer.encode(&s.text);
            ids.truncate(max_tokens);
            ids
        })
        .collect()
}

/// The vocabulary of a run: the one `out` holds when resuming, else built from `train`.
fn vocabulary(
    train: &PolicyData,
    config: &McrTrainConfig,
    out: &Path,
) -> Result<Tokenizer, AgentError> {
    let built = Tokenizer::build(
        train.sequences.iter().map(|s| s.text.as_str()),
        config.min_count,
    );
    let path = out.join(VOCAB_FILE);
    if RunFiles::of(out).progress.exists() {
        let words: Vec<String> = read_json(&path, out)?;
        if words != built.decode(&(0..built.len()).collect::<Vec<_>>()) {
            return Err(AgentError::Model {
                path: out.display().to_string(),
                message:
                    "holds a run on other instructions (its vocabulary differs); use a new folder"
                        .into(),
            });
        }
    }
    let words: Vec<&str> = built.decode(&(0..built.len()).collect::<Vec<_>>());
    write_atomic(
        &path,
        serde_json::to_string(&words).expect("words").as_bytes(),
    )?;
    Ok(built)
}

/// Trains `config.module` on `train` (scoring `valid` after each epoch) into `out`, resuming a
/// run `out` holds. `progress(done, total)` counts batches.
pub fn train_policy(
    train: &PolicyData,
    valid: &PolicyData,
    config: &McrTrainConfig,
    out: &Path,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<McrReport, AgentError> {
    if train.sequences.is_empty() {
        return Err(AgentError::Invalid(format!(
            "no training sequences for the {} policy",
            config.module
        )));
    }
    crate::training::train::keep_freed_memory();
    std::fs::create_dir_all(out).map_err(|e| AgentError::io(out, e))?;
    let tokenizer = vocabulary(train, config, out)?;
    let tokens = (
        tokenize(&tokenizer, train, config.max_tokens),
        tokenize(&tokenizer, valid, config.max_tokens),
    );
    let device = Backend::from_env()?.device()?.autodiff();
    let (channels, cells) = train.features.shape();
    let report = McrReport {
        module: config.module,
        channels,
        cells,
        sequences: train.sequences.len(),
        steps: train.sequences.iter().map(|s| s.len()).sum(),
        epochs: Vec::new(),
    };
    let core = config
        .sizes
        .core(config.module, tokenizer.len(), channels, cells);
    let run = Run {
        train,
        valid,
        tokens: &tokens,
        config,
        out,
    };
    if config.module == PolicyModule::Nav {
        let model = seeded(&device, config.seed, || {
            MasterPolicyConfig::new(core).init(&device)
        });
        let aux = (config.subgoal_aux, config.progress_aux);
        let reads_object = config.sizes.object_dim > 0;
        let loss = move |m: &MasterPolicy,
                         d: &PolicyData,
                         s: Shard<'_>,
                         t: &[Vec<usize>],
                         score,
                         dev: &Device| {
            master_loss(m, d, s, t, aux, reads_object, score, dev)
        };
        run.fit(model, report, &device, progress, &loss)
    } else if config.module == PolicyModule::Flat {
        let model = seeded(&device, config.seed, || {
            super::policies::flat_config(core, config).init(&device)
        });
        let aux = (config.subgoal_aux, config.progress_aux);
        let reads_object = config.sizes.object_dim > 0;
        let egocentric = config.sizes.flat_views == 1;
        let loss = move |m: &FlatPolicy,
                         d: &PolicyData,
                         s: Shard<'_>,
                         t: &[Vec<usize>],
                         score,
                         dev: &Device| {
            flat_loss(m, d, s, t, aux, reads_object, egocentric, score, dev)
        };
        run.fit(model, report, &device, progress, &loss)
    } else {
        let model = seeded(&device, config.seed, || {
            InteractionPolicyConfig::new(core).init(&device)
        });
        run.fit(model, report, &device, progress, &interaction_loss)
    }
}

/// A policy's teacher-forced loss: (model, data, the sequences, every sequence's token ids,
/// score the heads, device).
pub type LossFn<M> =
    dyn Fn(&M, &PolicyData, Shard<'_>, &[Vec<usize>], bool, &Device) -> SequenceLoss + Sync;

/// How a batch's gradients are computed.
#[derive(Clone, Copy, Debug)]
pub struct Sharding {
    /// Shards of the batch (1: one pass, with burn's dropout).
    pub shards: usize,
    /// Threads the shards are spread over (the results do not depend on them).
    pub threads: usize,
    /// Seed of the shards' dropout streams.
    pub stream: u64,
}

/// The loss of batch `ids` of `data` (with every sequence's `tokens`) and its gradients: in
/// one pass, or with `sharding.shards` above 1 as the sum of its shards' (consecutive runs of
/// `ids`, each with dropout masks from a stream of its own), computed side by side on up to
/// `sharding.threads` threads. The shards are added in their order, so how the threads are
/// timed, or how many there are, never changes a bit.
pub fn batch_gradients<M: Module>(
    model: &M,
    (data, ids, tokens): (&PolicyData, &[usize], &[Vec<usize>]),
    sharding: Sharding,
    device: &Device,
    loss_fn: &LossFn<M>,
) -> (f64, GradientsParams) {
    let shard_loss = |shard: Shard<'_>, m: &M| {
        let b = loss_fn(m, data, shard, tokens, false, device);
        let loss = b.loss.clone().into_scalar::<f32>() as f64;
        (loss, GradientsParams::from_grads(b.loss.backward(), m))
    };
    if sharding.shards <= 1 {
        return shard_loss(Shard::whole(ids), model);
    }
    let parts: Vec<&[usize]> = ids
        .chunks(ids.len().div_ceil(sharding.shards).max(1))
        .collect();
    let jobs: Vec<(u64, &[usize])> = (0u64..).zip(parts).collect();
    let per_thread = jobs.len().div_ceil(sharding.threads.clamp(1, jobs.len()));
    let one = |(k, part): (u64, &[usize]), m: M| {
        let stream = SplitMix(sharding.stream ^ k).next();
        crate::dropout::with_stream(stream, || {
            shard_loss(
                Shard {
                    ids: part,
                    batch: ids,
                },
                &m,
            )
        })
    };
    let one = &one;
    // Each shard differentiates a copy of its own of the parameters (the same ids, leaves of a
    // graph of its own), so the threads' graphs share no node.
    let results: Vec<(f64, GradientsParams)> = std::thread::scope(|scope| {
        let handles: Vec<_> = jobs
            .chunks(per_thread)
            .map(|mine| {
                let copies: Vec<M> = mine.iter().map(|_| leaf_copy(model)).collect();
                scope.spawn(move || {
                    let done = mine.iter().zip(copies).map(|(&job, m)| one(job, m));
                    done.collect::<Vec<_>>()
                })
            })
            .collect();
        let joined = handles
            .into_iter()
            .map(|h| h.join().expect("a training shard panicked"));
        joined.flatten().collect()
    });
    let mut sum = GradientsAccumulator::<M>::new();
    let mut loss = 0.0;
    for (l, grads) in results {
        loss += l;
        sum.accumulate(model, grads);
    }
    (loss, sum.grads())
}

/// A copy of `model` whose float parameters are new leaves (the same ids and values, still
/// requiring gradients where they did) with no node in any graph.
///
/// Not `Module::fork`: on the autodiff backend it moves each parameter with a recorded
/// `to_device` before detaching it, and that node joins the graph of the parameter it copies.
/// The optimizer replaces every parameter it updates, and the old one's graph goes with it, but
/// a parameter that gets no gradient (the language encoder's pooling attention, which the
/// policies carry and never use) keeps its graph, which then grew by a node per shard per
/// batch. burn sweeps every graph's nodes after each backward pass, so a DAgger retraining
/// slowed from 81 to 16 sequences a second over eight epochs.
pub fn leaf_copy<M: Module>(model: &M) -> M {
    model.clone().map(&mut NewLeaves)
}

/// Replaces each float parameter by a detached copy (see [`leaf_copy`]).
struct NewLeaves;

impl ModuleMapper for NewLeaves {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        param.map(|tensor| {
            let tracked = tensor.is_require_grad();
            let leaf = tensor.detach();
            if tracked { leaf.require_grad() } else { leaf }
        })
    }
}

/// One run's data and destination.
struct Run<'a> {
    train: &'a PolicyData,
    valid: &'a PolicyData,
    tokens: &'a (Vec<Vec<usize>>, Vec<Vec<usize>>),
    config: &'a McrTrainConfig,
    out: &'a Path,
}

impl Run<'_> {
    /// The epochs left, checkpointing after each.
    fn fit<M: Module>(
        &self,
        mut model: M,
        mut report: McrReport,
        device: &Device,
        progress: &mut dyn FnMut(usize, usize),
        loss_fn: &LossFn<M>,
    ) -> Result<McrReport, AgentError> {
        let config = self.config;
        let mut optim: ModuleOptimizer = FusedAdamConfig::new().init();
        // A run may be continued for more epochs: everything else must match.
        let same_run = |saved: &str| {
            serde_json::from_str::<McrTrainConfig>(saved).is_ok_and(|s| {
                McrTrainConfig {
                    epochs: config.epochs,
                    ..s
                } == *config
            })
        };
        if let Some(saved) = resume::<M, McrReport>(&mut model, &mut optim, &same_run, self.out)? {
            if saved.sequences != report.sequences || saved.steps != report.steps {
                return Err(AgentError::Model {
                    path: self.out.display().to_string(),
                    message: format!(
                        "was trained on {} sequences ({} steps), now {} ({}); use a new folder",
                        saved.sequences, saved.steps, report.sequences, report.steps
                    ),
                });
            }
            report = saved;
        }
        write_atomic(&RunFiles::of(self.out).config, config.to_json().as_bytes())?;
        let n = self.train.sequences.len();
        let batches = n.div_ceil(config.batch_size);
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        for epoch in report.epochs.len()..config.epochs {
            let mut order: Vec<usize> = (0..n).collect();
            SplitMix(config.seed ^ (epoch as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15))
                .shuffle(&mut order);
            let started = Instant::now();
            let mut loss_sum = 0.0f64;
            let lr = config.learning_rate_at(epoch);
            for (k, ids) in order.chunks(config.batch_size).enumerate() {
                let place = (epoch * batches + k) as u64;
                let sharding = Sharding {
                    shards: config.grad_shards,
                    threads,
                    stream: SplitMix(config.seed ^ place.wrapping_mul(0xD1B5_4A32_D192_ED03))
                        .next(),
                };
                let batch = (self.train, ids, &self.tokens.0[..]);
                let (loss, grads) = batch_gradients(&model, batch, sharding, device, loss_fn);
                loss_sum += loss * ids.len() as f64;
                model = optim.step(lr, model, grads);
                progress(epoch * batches + k + 1, config.epochs * batches);
            }
            let seconds = started.elapsed().as_secs_f64();
            let scored = self.score(&model, loss_fn);
            report.epochs.push(McrEpoch {
                epoch: epoch + 1,
                train_loss: loss_sum / n as f64,
                valid_loss: scored.map(|s| s.0),
                valid_action_accuracy: scored.map(|s| s.1),
                valid_class_accuracy: scored.and_then(|s| s.2),
                sequences_per_s: n as f64 / seconds.max(1e-9),
            });
            checkpoint(&model, &optim, &report, self.out)?;
        }
        Ok(report)
    }

    /// Held-out (loss, action accuracy, class accuracy), without dropout; `None` without
    /// held-out sequences.
    fn score<M: Module>(&self, model: &M, loss_fn: &LossFn<M>) -> Option<(f64, f64, Option<f64>)> {
        let n = self.valid.sequences.len();
        if n == 0 {
            return None;
        }
        // The inner device tracks no gradients, which also turns dropout off.
        let model = model.valid();
        let device = Backend::from_env().and_then(|b| b.device()).ok()?;
        let (mut loss, mut actions, mut classes) = (0.0f64, (0, 0), (0, 0));
        let ids: Vec<usize> = (0..n).collect();
        for chunk in ids.chunks(self.config.batch_size.max(32)) {
            let b = loss_fn(
                &model,
                self.valid,
                Shard::whole(chunk),
                &self.tokens.1,
                true,
                &device,
            );
            loss += b.loss.into_scalar::<f32>() as f64 * chunk.len() as f64;
            actions = (actions.0 + b.actions.0, actions.1 + b.actions.1);
            classes = (classes.0 + b.classes.0, classes.1 + b.classes.1);
        }
        let pct = |(r, c): (usize, usize)| 100.0 * r as f64 / c.max(1) as f64;
        Some((
            loss / n as f64,
            pct(actions),
            (classes.1 > 0).then(|| pct(classes)),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::nn::{Linear, LinearConfig};

    fn values(t: Tensor<2>) -> Vec<f32> {
        t.into_data()
            .convert::<f32>()
            .try_to_vec::<f32>()
            .expect("floats")
    }

    #[test]
    fn a_leaf_copy_keeps_ids_and_values_and_differentiates_on_its_own() {
        let device = Device::flex().autodiff();
        let model: Linear = seeded(&device, 3, || LinearConfig::new(5, 3).init(&device));
        let copy = leaf_copy(&model);
        assert_eq!(copy.weight.id, model.weight.id);
        assert!(copy.weight.val().is_require_grad());
        assert_eq!(values(copy.weight.val()), values(model.weight.val()));
        let x = Tensor::<2>::ones([2, 5], &device);
        let loss = copy.forward(x).sum();
        let grads = GradientsParams::from_grads(loss.backward(), &copy);
        let g = grads
            .get::<2>(copy.weight.id)
            .expect("the copy's weight has a gradient");
        assert_eq!(g.dims(), [5, 3]);
        // The original was not part of that graph: it still differentiates a loss of its own.
        let again = model.forward(Tensor::<2>::ones([2, 5], &device)).sum();
        let original = GradientsParams::from_grads(again.backward(), &model);
        assert_eq!(
            values(original.get::<2>(model.weight.id).expect("a gradient")),
            values(g)
        );
    }
}
