//! Teacher-forced losses of a batch of sequences: cross-entropy of the action head at every
//! step, the object-class head at every interaction (interaction policies), the subgoal and
//! progress monitors (master policy); and, held out, how many targets the heads got right.

use burn::tensor::activation::log_softmax;
use burn::tensor::{Device, Int, Tensor, TensorData};

use super::actions::PolicyAction;
use super::data::PolicyData;
use super::features::FRONT_VIEW;
use super::flat::FlatPolicy;
use super::interaction::InteractionPolicy;
use super::master::MasterPolicy;
use super::sequences::Sequence;
use crate::perception::MaskClass;

/// A batch's loss and, when scored, (right, counted) for the action and class heads.
pub struct SequenceLoss {
    pub loss: Tensor<1>,
    pub actions: (usize, usize),
    pub classes: (usize, usize),
}

/// The actions a policy may take at inference: navigation and `Manipulate` for the master
/// policy, navigation, interactions and `<<stop>>` for an interaction policy.
pub fn allowed(master: bool, a: PolicyAction) -> bool {
    match a {
        PolicyAction::Start => false,
        PolicyAction::Manipulate => master,
        PolicyAction::Interact(_) | PolicyAction::Stop => !master,
        _ => true,
    }
}

/// The sequences a loss is computed on: a whole batch, or one shard of it. The losses are
/// normalised over the whole batch (its steps, its interactions), so the shards' losses and
/// gradients add up to the batch's.
#[derive(Clone, Copy, Debug)]
pub struct Shard<'a> {
    /// The sequences of this shard.
    pub ids: &'a [usize],
    /// The sequences of the batch it is part of.
    pub batch: &'a [usize],
}

impl<'a> Shard<'a> {
    /// The whole batch `ids`.
    pub fn whole(ids: &'a [usize]) -> Shard<'a> {
        Shard { ids, batch: ids }
    }
}

/// A batch (or a shard of one) of sequences, with what its losses are normalised by.
struct Batch<'a> {
    data: &'a PolicyData,
    seqs: Vec<&'a Sequence>,
    /// Steps over the batch: the action loss's and the monitors' normaliser.
    steps: usize,
    /// Interactions over the batch (at least 1): the class loss's normaliser.
    interactions: usize,
    /// The instructions' token ids, per sequence.
    tokens: Vec<Vec<usize>>,
}

impl<'a> Batch<'a> {
    /// The sequences of `shard` of `data`, with `tokens[i]` the instruction of sequence `i`.
    fn new(data: &'a PolicyData, shard: Shard<'_>, tokens: &[Vec<usize>]) -> Batch<'a> {
        let seqs: Vec<&Sequence> = shard.ids.iter().map(|&i| &data.sequences[i]).collect();
        let whole = || shard.batch.iter().map(|&i| &data.sequences[i]);
        Batch {
            steps: whole().map(|s| s.len()).sum(),
            interactions: whole()
                .map(|s| s.classes.iter().flatten().count())
                .sum::<usize>()
                .max(1),
            tokens: shard.ids.iter().map(|&i| tokens[i].clone()).collect(),
            data,
            seqs,
        }
    }

    fn len(&self) -> usize {
        self.seqs.len()
    }

    /// The longest sequence's steps.
    fn longest(&self) -> usize {
        self.seqs.iter().map(|s| s.len()).max().unwrap_or(0)
    }

    /// Inputs of step `t`: the `views`' cells (zeros past a sequence's end) and the previous
    /// actions (what was taken, where a sequence records it).
    fn inputs(&self, t: usize, views: &[usize], device: &Device) -> (Tensor<3>, Tensor<1, Int>) {
        let (channels, cells) = self.data.features.shape();
        let per = views.len() * cells * channels;
        let mut x = Vec::with_capacity(self.len() * per);
        for s in &self.seqs {
            match s.frames.get(t) {
                Some(&row) => self
                    .data
                    .features
                    .append_cells(s.episode, row, views, &mut x),
                None => x.resize(x.len() + per, 0.0),
            }
        }
        let previous: Vec<i64> = self
            .seqs
            .iter()
            .map(|s| {
                match t
                    .checked_sub(1)
                    .and_then(|p| s.taken.as_ref().unwrap_or(&s.actions).get(p))
                {
                    Some(a) => a.index() as i64,
                    None => PolicyAction::Start.index() as i64,
                }
            })
            .collect();
        (
            Tensor::from_data(
                TensorData::new(x, [self.len(), views.len() * cells, channels]),
                device,
            ),
            Tensor::from_data(TensorData::new(previous, [self.len()]), device),
        )
    }

    /// The OEM's class of every sequence at step `t` (a flat sequence's segment's, else the
    /// sequence's).
    fn objects(&self, t: usize, device: &Device) -> Tensor<1, Int> {
        let ids: Vec<i64> = self
            .seqs
            .iter()
            .map(|s| s.objects.get(t).copied().unwrap_or(s.object).index() as i64)
            .collect();
        Tensor::from_data(TensorData::new(ids, [self.len()]), device)
    }

    /// The expert's actions at step `t` (none past a sequence's end).
    fn action_targets(&self, t: usize) -> Vec<Option<usize>> {
        self.seqs
            .iter()
            .map(|s| s.actions.get(t).map(|a| a.index()))
            .collect()
    }

    /// The target classes at step `t` (none where it is no interaction).
    fn class_targets(&self, t: usize) -> Vec<Option<usize>> {
        self.seqs
            .iter()
            .map(|s| s.classes.get(t).copied().flatten().map(MaskClass::index))
            .collect()
    }

    /// The action head's cross-entropy at one step, over the batch's steps.
    fn action_loss(
        &self,
        logits: &Tensor<2>,
        targets: &[Option<usize>],
        device: &Device,
    ) -> Tensor<1> {
        let w = target_weights(targets, PolicyAction::COUNT, self.steps as f32, device);
        cross_entropy(logits.clone(), w)
    }

    /// The class head's cross-entropy at one step, over the batch's interactions; `None`
    /// where no sequence interacts at that step.
    fn class_loss(
        &self,
        logits: &Tensor<2>,
        targets: &[Option<usize>],
        device: &Device,
    ) -> Option<Tensor<1>> {
        targets.iter().any(Option::is_some).then(|| {
            let w = target_weights(targets, MaskClass::COUNT, self.interactions as f32, device);
            cross_entropy(logits.clone(), w)
        })
    }

    /// The subgoal and progress monitors' squared errors at step `t`, weighted by `aux`.
    fn monitors_loss(
        &self,
        subgoal: Tensor<2>,
        progress: Tensor<2>,
        t: usize,
        aux: (f64, f64),
        device: &Device,
    ) -> Tensor<1> {
        self.monitor_loss(subgoal, t, |s| &s.subgoal, device) * aux.0
            + self.monitor_loss(progress, t, |s| &s.progress, device) * aux.1
    }

    /// Squared error of a monitor's predictions at step `t` against `target(s)[t]`, over the
    /// batch's steps.
    fn monitor_loss(
        &self,
        pred: Tensor<2>,
        t: usize,
        target: impl Fn(&Sequence) -> &Vec<f32>,
        device: &Device,
    ) -> Tensor<1> {
        let (mut y, mut m) = (Vec::new(), Vec::new());
        for s in &self.seqs {
            let v = target(s).get(t).copied();
            y.push(v.unwrap_or(0.0));
            m.push(if v.is_some() {
                1.0 / self.steps as f32
            } else {
                0.0
            });
        }
        let y = Tensor::<2>::from_data(TensorData::new(y, [self.len(), 1]), device);
        let m = Tensor::<2>::from_data(TensorData::new(m, [self.len(), 1]), device);
        ((pred - y).powi_scalar(2) * m).sum()
    }
}

/// Held-out counts of the heads' right answers: (right, counted).
#[derive(Default)]
struct Scores {
    actions: (usize, usize),
    classes: (usize, usize),
}

impl Scores {
    /// Counts the action head at one step; `master`: the master policy's actions are allowed.
    fn actions(&mut self, logits: &Tensor<2>, targets: &[Option<usize>], master: bool) {
        let r = count_right(logits, targets, &|j| {
            allowed(master, PolicyAction::from_index(j))
        });
        self.actions = (self.actions.0 + r.0, self.actions.1 + r.1);
    }

    /// Counts the class head at one step (the background is never an answer).
    fn classes(&mut self, logits: &Tensor<2>, targets: &[Option<usize>]) {
        let r = count_right(logits, targets, &|j| j > 0);
        self.classes = (self.classes.0 + r.0, self.classes.1 + r.1);
    }

    fn with(self, loss: Tensor<1>) -> SequenceLoss {
        SequenceLoss {
            loss,
            actions: self.actions,
            classes: self.classes,
        }
    }
}

/// Cross-entropy weights: `1 / norm` at each row's target, zero rows where there is none.
fn target_weights(
    targets: &[Option<usize>],
    width: usize,
    norm: f32,
    device: &Device,
) -> Tensor<2> {
    let mut w = vec![0.0f32; targets.len() * width];
    for (b, t) in targets.iter().enumerate() {
        if let Some(k) = t {
            w[b * width + k] = 1.0 / norm;
        }
    }
    Tensor::from_data(TensorData::new(w, [targets.len(), width]), device)
}

/// Of the rows with a target, how many the logits' best allowed entry gets right.
fn count_right(
    logits: &Tensor<2>,
    targets: &[Option<usize>],
    allow: &dyn Fn(usize) -> bool,
) -> (usize, usize) {
    let [b, width] = logits.dims();
    let v: Vec<f32> = logits
        .clone()
        .into_data()
        .convert::<f32>()
        .try_to_vec::<f32>()
        .expect("floats");
    let mut right = 0;
    let mut counted = 0;
    for (i, t) in targets.iter().enumerate().take(b) {
        let Some(k) = t else { continue };
        let row = &v[i * width..(i + 1) * width];
        let best = (0..width)
            .filter(|&j| allow(j))
            .max_by(|&x, &y| row[x].total_cmp(&row[y]));
        counted += 1;
        right += usize::from(best == Some(*k));
    }
    (right, counted)
}

/// Sum of `-log p(target)` weighted by `weights`.
fn cross_entropy(logits: Tensor<2>, weights: Tensor<2>) -> Tensor<1> {
    (log_softmax(logits, 1) * weights).sum().neg()
}

/// The master policy's loss on the sequences of `shard` (with their instructions' token ids); `aux` weighs
/// the subgoal and progress monitors; `reads_object`: the policy has the OEM's class input.
#[allow(clippy::too_many_arguments)]
pub fn master_loss(
    model: &MasterPolicy,
    data: &PolicyData,
    shard: Shard<'_>,
    tokens: &[Vec<usize>],
    aux: (f64, f64),
    reads_object: bool,
    score: bool,
    device: &Device,
) -> SequenceLoss {
    let batch = Batch::new(data, shard, tokens);
    let memory = model.core.read(&batch.tokens, device);
    let mut state = model.core.start(batch.len(), device);
    let object = reads_object.then(|| batch.objects(0, device));
    let mut loss = Tensor::<1>::zeros([1], device);
    let mut scores = Scores::default();
    for t in 0..batch.longest() {
        let (cells, previous) = batch.inputs(t, &[0, 1, 2, 3, 4], device);
        let out = model.step(&memory, state, cells, previous, object.clone());
        state = out.state;
        let targets = batch.action_targets(t);
        loss = loss + batch.action_loss(&out.logits, &targets, device);
        loss = loss + batch.monitors_loss(out.subgoal, out.progress, t, aux, device);
        if score {
            scores.actions(&out.logits, &targets, true);
        }
    }
    scores.with(loss)
}

/// The flat policy's loss on the sequences of `shard`: actions at every step, classes at interactions,
/// the monitors weighted by `aux`; `egocentric`: it reads the front view only (else all five).
#[allow(clippy::too_many_arguments)]
pub fn flat_loss(
    model: &FlatPolicy,
    data: &PolicyData,
    shard: Shard<'_>,
    tokens: &[Vec<usize>],
    aux: (f64, f64),
    reads_object: bool,
    egocentric: bool,
    score: bool,
    device: &Device,
) -> SequenceLoss {
    let batch = Batch::new(data, shard, tokens);
    let memory = model.read(&batch.tokens, device);
    let mut state = model.start(batch.len(), device);
    let views: &[usize] = if egocentric {
        &[FRONT_VIEW]
    } else {
        &[0, 1, 2, 3, 4]
    };
    let mut loss = Tensor::<1>::zeros([1], device);
    let mut scores = Scores::default();
    for t in 0..batch.longest() {
        let (cells, previous) = batch.inputs(t, views, device);
        let object = reads_object.then(|| batch.objects(t, device));
        let out = model.step(&memory, state, cells, previous, object);
        state = out.state;
        let (targets, class_targets) = (batch.action_targets(t), batch.class_targets(t));
        loss = loss + batch.action_loss(&out.logits, &targets, device);
        if let Some(l) = batch.class_loss(&out.class_logits, &class_targets, device) {
            loss = loss + l;
        }
        loss = loss + batch.monitors_loss(out.subgoal, out.progress, t, aux, device);
        if score {
            scores.actions(&out.logits, &targets, false);
            scores.classes(&out.class_logits, &class_targets);
        }
    }
    scores.with(loss)
}

/// An interaction policy's loss on the sequences of `shard`.
pub fn interaction_loss(
    model: &InteractionPolicy,
    data: &PolicyData,
    shard: Shard<'_>,
    tokens: &[Vec<usize>],
    score: bool,
    device: &Device,
) -> SequenceLoss {
    let batch = Batch::new(data, shard, tokens);
    let memory = model.core.read(&batch.tokens, device);
    let mut state = model.core.start(batch.len(), device);
    let mut loss = Tensor::<1>::zeros([1], device);
    let mut scores = Scores::default();
    for t in 0..batch.longest() {
        let (cells, previous) = batch.inputs(t, &[FRONT_VIEW], device);
        let out = model.step(&memory, state, cells, previous);
        state = out.state;
        let (targets, class_targets) = (batch.action_targets(t), batch.class_targets(t));
        loss = loss + batch.action_loss(&out.logits, &targets, device);
        if let Some(l) = batch.class_loss(&out.class_logits, &class_targets, device) {
            loss = loss + l;
        }
        if score {
            scores.actions(&out.logits, &targets, false);
            scores.classes(&out.class_logits, &class_targets);
        }
    }
    scores.with(loss)
}
