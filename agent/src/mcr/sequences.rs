//! Training sequences cut from demonstrations, as MCR-Agent's code cuts them: for the master
//! policy, each navigation segment's steps and the first step after it (labelled
//! `Manipulate`); for an interaction policy, each subgoal of its type and the step after it
//! (labelled `<<stop>>`), with the interacted object's class at every interaction; for the
//! flat policy of the ablations, each annotation's whole episode.

use hearth_api::{Annotation, Demonstration, ObjectId, SubgoalKind};

use super::actions::PolicyAction;
use super::plan::{segments, subtask_text};
use crate::perception::MaskClass;

/// One sequence of (features row, target) steps with its instruction.
#[derive(Clone, Debug)]
pub struct Sequence {
    /// Which episode's features it reads.
    pub episode: usize,
    /// The feature row of each step (the observation before the action).
    pub frames: Vec<usize>,
    /// The target action of each step.
    pub actions: Vec<PolicyAction>,
    /// The action the learner took at each step, when it is not the target (DAgger's
    /// sequences: the next step's previous-action input is what was done, not what should
    /// have been); `None`: the targets were taken (a demonstration).
    pub taken: Option<Vec<PolicyAction>>,
    /// The target class of each step that interacts.
    pub classes: Vec<Option<MaskClass>>,
    /// The instruction: the subtask language (navigation) or the subgoal's instruction.
    pub text: String,
    /// The class of the first object acted on after a navigation segment (the OEM's target).
    pub object: MaskClass,
    /// The OEM's target at each step (the flat policy's sequences, which cross segments);
    /// empty: `object` at every step.
    pub objects: Vec<MaskClass>,
    /// Share of the plan's subgoals done after each step (the subgoal monitor's target).
    pub subgoal: Vec<f32>,
    /// Share of the sequence's steps done after each step (the progress monitor's target).
    pub progress: Vec<f32>,
}

impl Sequence {
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }
}

/// The mask class of an object id (`Mug_3` → Mug, `AppleSliced_2` → AppleSliced).
pub fn class_of_object(id: &ObjectId) -> Option<MaskClass> {
    let s = id.as_str();
    let name = match s.rsplit_once('_') {
        Some((head, tail)) if tail.chars().all(|c| c.is_ascii_digit()) => head,
        _ => s,
    };
    MaskClass::from_name(name)
}

/// The class of the first object acted on after GotoLocation subgoal `k` (the OEM's target of
/// its segment); the background when none is.
pub fn segment_object(demo: &Demonstration, k: usize) -> MaskClass {
    demo.actions
        .iter()
        .filter(|a| a.high_idx > k)
        .find_map(|a| a.object_id.as_ref())
        .and_then(class_of_object)
        .unwrap_or(MaskClass::BACKGROUND)
}

/// The sequences one episode gives the policy of `kind` (GotoLocation: the master policy), one
/// set per annotation.
pub fn episode_sequences(
    demo: &Demonstration,
    annotations: &[Annotation],
    episode: usize,
    kind: SubgoalKind,
) -> Vec<Sequence> {
    let kinds: Vec<SubgoalKind> = demo.subgoals.iter().map(|s| s.kind).collect();
    let mut out = Vec::new();
    for ann in annotations {
        if kind == SubgoalKind::GotoLocation {
            for seg in segments(&kinds).iter().filter(|s| s.navigate) {
                let k = seg.subgoals.start;
                let object = segment_object(demo, k);
                let mut s = subgoal_sequence(demo, k, episode, PolicyAction::Manipulate);
                let n = s.len() as f32;
                s.subgoal = (0..s.len())
                    .map(|t| (k as f32 + (t + 1) as f32 / n) / kinds.len() as f32)
                    .collect();
                s.text = subtask_text(&ann.high_descs, seg);
                s.object = object;
                out.push(s);
            }
        } else {
            for (j, _) in kinds.iter().enumerate().filter(|(_, k)| **k == kind) {
                let mut s = subgoal_sequence(demo, j, episode, PolicyAction::Stop);
                s.text = ann.high_descs.get(j).cloned().unwrap_or_default();
                out.push(s);
            }
        }
    }
    out
}

/// Subgoal `k`'s steps and the step after them, labelled `last`.
fn subgoal_sequence(
    demo: &Demonstration,
    k: usize,
    episode: usize,
    last: PolicyAction,
) -> Sequence {
    let first = demo.first_action_of(k);
    let mut frames = Vec::new();
    let mut actions = Vec::new();
    let mut classes = Vec::new();
    for (t, a) in demo.actions.iter().enumerate().skip(first) {
        if a.high_idx != k {
            break;
        }
        let Some(p) = PolicyAction::of_action(&a.action) else {
            continue;
        };
        frames.push(t);
        actions.push(p);
        classes.push(match p {
            PolicyAction::Interact(_) => a.object_id.as_ref().and_then(class_of_object),
            _ => None,
        });
    }
    frames.push(first + demo.actions_of(k).count());
    actions.push(last);
    classes.push(None);
    let n = frames.len();
    Sequence {
        episode,
        progress: (1..=n).map(|t| t as f32 / n as f32).collect(),
        subgoal: vec![0.0; n],
        frames,
        actions,
        taken: None,
        classes,
        text: String::new(),
        object: MaskClass::BACKGROUND,
        objects: Vec::new(),
    }
}

/// The flat policy's sequence of each annotation: every step of the episode and the step
/// after its last action (labelled `<<stop>>`), the instruction the step-by-step instructions
/// joined, and at each step the class of the first object acted on from its segment's start
/// on (what the OEM names for the segment).
pub fn flat_sequences(demo: &Demonstration, annotations: &[Annotation], episode: usize) -> Vec<Sequence> {
    let kinds: Vec<SubgoalKind> = demo.subgoals.iter().map(|s| s.kind).collect();
    let steps: Vec<(usize, PolicyAction)> = demo
        .actions
        .iter()
        .enumerate()
        .filter_map(|(t, a)| PolicyAction::of_action(&a.action).map(|p| (t, p)))
        .collect();
    let last = kinds.len().saturating_sub(1);
    let high = |t: usize| demo.actions.get(t).map_or(last, |a| a.high_idx.min(last));
    let mut frames: Vec<usize> = steps.iter().map(|s| s.0).collect();
    let mut actions: Vec<PolicyAction> = steps.iter().map(|s| s.1).collect();
    let mut classes: Vec<Option<MaskClass>> = steps
        .iter()
        .map(|&(t, p)| match p {
            PolicyAction::Interact(_) => demo.actions[t].object_id.as_ref().and_then(class_of_object),
            _ => None,
        })
        .collect();
    frames.push(demo.actions.len());
    actions.push(PolicyAction::Stop);
    classes.push(None);
    let objects: Vec<MaskClass> = frames.iter().map(|&t| step_object(demo, &kinds, high(t))).collect();
    let mut per_subgoal = vec![0usize; last + 1];
    for &t in &frames {
        per_subgoal[high(t)] += 1;
    }
    let mut seen = vec![0usize; per_subgoal.len()];
    let subgoal: Vec<f32> = frames
        .iter()
        .map(|&t| {
            let h = high(t);
            seen[h] += 1;
            (h as f32 + seen[h] as f32 / per_subgoal[h] as f32) / per_subgoal.len() as f32
        })
        .collect();
    let n = frames.len();
    annotations
        .iter()
        .map(|ann| Sequence {
            episode,
            frames: frames.clone(),
            actions: actions.clone(),
            taken: None,
            classes: classes.clone(),
            text: ann.high_descs.join(" "),
            object: objects[0],
            objects: objects.clone(),
            subgoal: subgoal.clone(),
            progress: (1..=n).map(|t| t as f32 / n as f32).collect(),
        })
        .collect()
}

/// The OEM's target for a step of subgoal `h`: the first object acted on from the start of
/// the segment holding `h` (its last GotoLocation at or before `h`).
fn step_object(demo: &Demonstration, kinds: &[SubgoalKind], h: usize) -> MaskClass {
    let start = (0..=h)
        .rev()
        .find(|&k| kinds.get(k) == Some(&SubgoalKind::GotoLocation))
        .unwrap_or(0);
    demo.actions
        .iter()
        .filter(|a| a.high_idx >= start)
        .find_map(|a| a.object_id.as_ref())
        .and_then(class_of_object)
        .unwrap_or(MaskClass::BACKGROUND)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn object_ids_name_their_class() {
        assert_eq!(
            class_of_object(&ObjectId("Mug_3".into())).unwrap().name(),
            "Mug"
        );
        assert_eq!(
            class_of_object(&ObjectId("AppleSliced_12".into()))
                .unwrap()
                .name(),
            "AppleSliced"
        );
        assert_eq!(
            class_of_object(&ObjectId("SinkBasin".into()))
                .unwrap()
                .name(),
            "SinkBasin"
        );
        assert!(class_of_object(&ObjectId("Gizmo_1".into())).is_none());
    }
}
