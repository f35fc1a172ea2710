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

/// Inputs of step `t` of a batch: the views' cells (zeros past a sequence's end) and the
/// previous actions.
fn step_inputs(
    data: &PolicyData,
    seqs: &[&Sequence],
    t: usize,
    views: &[usize],
    device: &Device,
) -> (Tensor<3>, Tensor<1, Int>) {
    let (channels, cells) = data.features.shape();
    let per = views.len() * cells * channels;
    let mut x = Vec::with_capacity(seqs.len() * per);
    for s in seqs {
        match s.frames.get(t) {
            Some(&row) => data.features.append_cells(s.episode, row, views, &mut x),
            None => x.resize(x.len() + per, 0.0),
        }
    }
    let previous: Vec<i64> = seqs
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
            TensorData::new(x, [seqs.len(), views.len() * cells, channels]),
            device,
        ),
        Tensor::from_data(TensorData::new(previous, [seqs.len()]), device),
    )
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

fn longest(seqs: &[&Sequence]) -> usize {
    seqs.iter().map(|s| s.len()).max().unwrap_or(0)
}

/// The master policy's loss on sequences `ids` (with their instructions' token ids); `aux` weighs
/// the subgoal and progress monitors; `reads_object`: the policy has the OEM's class input.
#[allow(clippy::too_many_arguments)]
pub fn master_loss(
    model: &MasterPolicy,
    data: &PolicyData,
    ids: &[usize],
    tokens: &[Vec<usize>],
    aux: (f64, f64),
    reads_object: bool,
    score: bool,
    device: &Device,
) -> SequenceLoss {
    let seqs: Vec<&Sequence> = ids.iter().map(|&i| &data.sequences[i]).collect();
    let steps: usize = seqs.iter().map(|s| s.len()).sum();
    let batch_tokens: Vec<Vec<usize>> = ids.iter().map(|&i| tokens[i].clone()).collect();
    let memory = model.core.read(&batch_tokens, device);
    let mut state = model.core.start(seqs.len(), device);
    let object: Vec<i64> = seqs.iter().map(|s| s.object.index() as i64).collect();
    let object = reads_object
        .then(|| Tensor::<1, Int>::from_data(TensorData::new(object, [seqs.len()]), device));
    let mut loss = Tensor::<1>::zeros([1], device);
    let mut actions = (0, 0);
    for t in 0..longest(&seqs) {
        let (cells, previous) = step_inputs(data, &seqs, t, &[0, 1, 2, 3, 4], device);
        let out = model.step(&memory, state, cells, previous, object.clone());
        state = out.state;
        let targets: Vec<Option<usize>> = seqs
            .iter()
            .map(|s| s.actions.get(t).map(|a| a.index()))
            .collect();
        let w = target_weights(&targets, PolicyAction::COUNT, steps as f32, device);
        loss = loss + cross_entropy(out.logits.clone(), w);
        loss = loss
            + monitor_loss(out.subgoal, &seqs, steps, t, |s| &s.subgoal, device) * aux.0
            + monitor_loss(out.progress, &seqs, steps, t, |s| &s.progress, device) * aux.1;
        if score {
            let r = count_right(&out.logits, &targets, &|j| {
                allowed(true, PolicyAction::from_index(j))
            });
            actions = (actions.0 + r.0, actions.1 + r.1);
        }
    }
    SequenceLoss {
        loss,
        actions,
        classes: (0, 0),
    }
}

/// The flat policy's loss on sequences `ids`: actions at every step, classes at interactions,
/// the monitors weighted by `aux`; `egocentric`: it reads the front view only (else all five).
#[allow(clippy::too_many_arguments)]
pub fn flat_loss(
    model: &FlatPolicy,
    data: &PolicyData,
    ids: &[usize],
    tokens: &[Vec<usize>],
    aux: (f64, f64),
    reads_object: bool,
    egocentric: bool,
    score: bool,
    device: &Device,
) -> SequenceLoss {
    let seqs: Vec<&Sequence> = ids.iter().map(|&i| &data.sequences[i]).collect();
    let steps: usize = seqs.iter().map(|s| s.len()).sum();
    let interactions: usize = seqs.iter().map(|s| s.classes.iter().flatten().count()).sum();
    let batch_tokens: Vec<Vec<usize>> = ids.iter().map(|&i| tokens[i].clone()).collect();
    let memory = model.read(&batch_tokens, device);
    let mut state = model.start(seqs.len(), device);
    let views: &[usize] = if egocentric { &[FRONT_VIEW] } else { &[0, 1, 2, 3, 4] };
    let mut loss = Tensor::<1>::zeros([1], device);
    let (mut actions, mut classes) = ((0, 0), (0, 0));
    for t in 0..longest(&seqs) {
        let (cells, previous) = step_inputs(data, &seqs, t, views, device);
        let object = reads_object.then(|| {
            let ids: Vec<i64> = seqs
                .iter()
                .map(|s| s.objects.get(t).copied().unwrap_or(s.object).index() as i64)
                .collect();
            Tensor::<1, Int>::from_data(TensorData::new(ids, [seqs.len()]), device)
        });
        let out = model.step(&memory, state, cells, previous, object);
        state = out.state;
        let targets: Vec<Option<usize>> = seqs
            .iter()
            .map(|s| s.actions.get(t).map(|a| a.index()))
            .collect();
        let class_targets: Vec<Option<usize>> = seqs
            .iter()
            .map(|s| s.classes.get(t).copied().flatten().map(MaskClass::index))
            .collect();
        let w = target_weights(&targets, PolicyAction::COUNT, steps as f32, device);
        loss = loss + cross_entropy(out.logits.clone(), w);
        if class_targets.iter().any(Option::is_some) {
            let w = target_weights(&class_targets, MaskClass::COUNT, interactions.max(1) as f32, device);
            loss = loss + cross_entropy(out.class_logits.clone(), w);
        }
        loss = loss
            + monitor_loss(out.subgoal, &seqs, steps, t, |s| &s.subgoal, device) * aux.0
            + monitor_loss(out.progress, &seqs, steps, t, |s| &s.progress, device) * aux.1;
        if score {
            let r = count_right(&out.logits, &targets, &|j| allowed(false, PolicyAction::from_index(j)));
            actions = (actions.0 + r.0, actions.1 + r.1);
            let r = count_right(&out.class_logits, &class_targets, &|j| j > 0);
            classes = (classes.0 + r.0, classes.1 + r.1);
        }
    }
    SequenceLoss { loss, actions, classes }
}

/// Squared error of a monitor's predictions at step `t` against `target(s)[t]`, over the
/// batch's `steps`.
fn monitor_loss(
    pred: Tensor<2>,
    seqs: &[&Sequence],
    steps: usize,
    t: usize,
    target: impl Fn(&Sequence) -> &Vec<f32>,
    device: &Device,
) -> Tensor<1> {
    let (mut y, mut m) = (Vec::new(), Vec::new());
    for s in seqs {
        let v = target(s).get(t).copied();
        y.push(v.unwrap_or(0.0));
        m.push(if v.is_some() { 1.0 / steps as f32 } else { 0.0 });
    }
    let y = Tensor::<2>::from_data(TensorData::new(y, [seqs.len(), 1]), device);
    let m = Tensor::<2>::from_data(TensorData::new(m, [seqs.len(), 1]), device);
    ((pred - y).powi_scalar(2) * m).sum()
}

/// An interaction policy's loss on sequences `ids`.
pub fn interaction_loss(
    model: &InteractionPolicy,
    data: &PolicyData,
    ids: &[usize],
    tokens: &[Vec<usize>],
    score: bool,
    device: &Device,
) -> SequenceLoss {
    let seqs: Vec<&Sequence> = ids.iter().map(|&i| &data.sequences[i]).collect();
    let steps: usize = seqs.iter().map(|s| s.len()).sum();
    let interactions: usize = seqs
        .iter()
        .map(|s| s.classes.iter().flatten().count())
        .sum();
    let batch_tokens: Vec<Vec<usize>> = ids.iter().map(|&i| tokens[i].clone()).collect();
    let memory = model.core.read(&batch_tokens, device);
    let mut state = model.core.start(seqs.len(), device);
    let mut loss = Tensor::<1>::zeros([1], device);
    let (mut actions, mut classes) = ((0, 0), (0, 0));
    for t in 0..longest(&seqs) {
        let (cells, previous) = step_inputs(data, &seqs, t, &[FRONT_VIEW], device);
        let out = model.step(&memory, state, cells, previous);
        state = out.state;
        let targets: Vec<Option<usize>> = seqs
            .iter()
            .map(|s| s.actions.get(t).map(|a| a.index()))
            .collect();
        let class_targets: Vec<Option<usize>> = seqs
            .iter()
            .map(|s| s.classes.get(t).copied().flatten().map(MaskClass::index))
            .collect();
        loss = loss
            + cross_entropy(
                out.logits.clone(),
                target_weights(&targets, PolicyAction::COUNT, steps as f32, device),
            );
        if class_targets.iter().any(Option::is_some) {
            loss = loss
                + cross_entropy(
                    out.class_logits.clone(),
                    target_weights(
                        &class_targets,
                        MaskClass::COUNT,
                        interactions.max(1) as f32,
                        device,
                    ),
                );
        }
        if score {
            let r = count_right(&out.logits, &targets, &|j| {
                allowed(false, PolicyAction::from_index(j))
            });
            actions = (actions.0 + r.0, actions.1 + r.1);
            let r = count_right(&out.class_logits, &class_targets, &|j| j > 0);
            classes = (classes.0 + r.0, classes.1 + r.1);
        }
    }
    SequenceLoss {
        loss,
        actions,
        classes,
    }
}
