//! DAgger's data: the states a learner visited in a closed-loop rollout, each labelled with the
//! expert's next action from that state, cut into master-policy sequences as demonstrations
//! are. The rollout and the expert that labels it belong to the caller (they need the
//! simulator); this module only turns labelled steps into training sequences.

use hearth_api::{Action, Demonstration, SubgoalKind};
use serde::{Deserialize, Serialize};

use super::actions::PolicyAction;
use super::plan::{segments, subtask_text};
use super::sequences::{Sequence, segment_object};

/// What the learner was doing when it chose an action.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LearnerMode {
    /// The master policy, navigating segment `segment` of the predicted plan.
    Navigating { segment: usize },
    /// The interaction policy of subgoal `subgoal`.
    Interacting { subgoal: usize },
    /// Neither: the plan is done or the agent gave up.
    Other,
}

/// One visited state of a rollout: the learner's mode there, what it did, and what the
/// expert would have done (`None` where the expert had nothing to say: the goal was met or no
/// plan was found). Actions are stored as their vocabulary index ([`PolicyAction::index`]).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VisitedStep {
    pub mode: LearnerMode,
    pub taken: usize,
    pub label: Option<usize>,
}

/// The master policy's label for the expert's next action: a navigation action as it is, any
/// interaction as `Manipulate` (the expert stands where it can act), nothing for `Done`.
pub fn master_label(expert: &Action) -> Option<PolicyAction> {
    match PolicyAction::of_action(expert)? {
        PolicyAction::Interact(_) => Some(PolicyAction::Manipulate),
        a => Some(a),
    }
}

/// The master policy's view of what the learner did from mode `mode`: a hand-over (an
/// interaction chosen while navigating) is `Manipulate`.
pub fn master_taken(mode: LearnerMode, action: &Action) -> PolicyAction {
    match (mode, PolicyAction::of_action(action)) {
        (LearnerMode::Navigating { .. }, Some(PolicyAction::Interact(_))) => {
            PolicyAction::Manipulate
        }
        (_, Some(a)) => a,
        (_, None) => PolicyAction::Stop,
    }
}

/// The master-policy sequences of one labelled rollout: every run of consecutive steps that
/// navigated one segment and have a label, reading feature rows `0..steps.len()` of features
/// episode `episode`. The segment's subtask language comes from `instructions` (the ones the
/// learner read), its subgoal structure and target class from the episode's demonstration (as
/// [`super::episode_sequences`] does), so the sequences sit beside the demonstrations' own.
pub fn master_sequences(
    steps: &[VisitedStep],
    demo: &Demonstration,
    instructions: &[String],
    episode: usize,
) -> Vec<Sequence> {
    let kinds: Vec<SubgoalKind> = demo.subgoals.iter().map(|s| s.kind).collect();
    let plan = segments(&kinds);
    let mut out = Vec::new();
    let mut t = 0;
    while t < steps.len() {
        let LearnerMode::Navigating { segment } = steps[t].mode else {
            t += 1;
            continue;
        };
        let mut end = t;
        while end < steps.len() && steps[end].mode == steps[t].mode && steps[end].label.is_some() {
            end += 1;
        }
        if end == t {
            t += 1;
            continue;
        }
        if let Some(seg) = plan.get(segment).filter(|s| s.navigate) {
            out.push(run_sequence(
                &steps[t..end],
                t,
                seg.subgoals.start,
                kinds.len(),
                subtask_text(instructions, seg),
                segment_object(demo, seg.subgoals.start),
                episode,
            ));
        }
        t = end;
    }
    out
}

/// One run of labelled navigation steps starting at row `first`, as a sequence.
fn run_sequence(
    run: &[VisitedStep],
    first: usize,
    goto: usize,
    subgoals: usize,
    text: String,
    object: crate::perception::MaskClass,
    episode: usize,
) -> Sequence {
    let n = run.len();
    let progress: Vec<f32> = (1..=n).map(|i| i as f32 / n as f32).collect();
    Sequence {
        episode,
        frames: (first..first + n).collect(),
        actions: run
            .iter()
            .map(|s| PolicyAction::from_index(s.label.expect("labelled")))
            .collect(),
        taken: Some(
            run.iter()
                .map(|s| PolicyAction::from_index(s.taken))
                .collect(),
        ),
        classes: vec![None; n],
        text,
        object,
        objects: Vec::new(),
        subgoal: progress
            .iter()
            .map(|p| (goto as f32 + p) / subgoals.max(1) as f32)
            .collect(),
        progress,
    }
}

/// Channels-last cells of `views` views (`[views * cells, channels]`, as the agent holds them)
/// back in the encoder's order `[views, channels, cells]`, as feature files store them.
pub fn views_first(cells_last: &[f32], views: usize, channels: usize, cells: usize) -> Vec<f32> {
    let mut out = vec![0.0f32; cells_last.len()];
    for v in 0..views {
        for p in 0..cells {
            for ch in 0..channels {
                out[(v * channels + ch) * cells + p] = cells_last[(v * cells + p) * channels + ch];
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mcr::channels_last;
    use hearth_api::{LowAction, Subgoal, Target, Verb};

    fn pose() -> hearth_api::AgentPose {
        hearth_api::AgentPose {
            position: glam::Vec2::ZERO,
            rotation_deg: 0.0,
            horizon_deg: 0.0,
        }
    }

    fn subgoal(kind: SubgoalKind) -> Subgoal {
        Subgoal {
            kind,
            args: Vec::new(),
            object_id: hearth_api::ObjectId("Mug_1".into()),
            held_id: None,
            context: hearth_api::SubgoalContext {
                agent: pose(),
                target_type: "Mug".into(),
                target_position: glam::Vec3::ZERO,
                target_colour: (0, 0, 0),
                on: None,
                landmark: None,
                same_type: 1,
            },
        }
    }

    fn step(mode: LearnerMode, taken: PolicyAction, label: Option<PolicyAction>) -> VisitedStep {
        VisitedStep {
            mode,
            taken: taken.index(),
            label: label.map(PolicyAction::index),
        }
    }

    #[test]
    fn navigation_runs_become_sequences_with_the_learners_actions_as_previous_inputs() {
        use PolicyAction::*;
        let demo = Demonstration {
            task: hearth_api::TaskParams {
                task_type: hearth_api::TaskType::PickAndPlaceSimple,
                object_target: "Mug".into(),
                parent_target: "Shelf".into(),
                mrecep_target: String::new(),
                toggle_target: String::new(),
                object_sliced: false,
            },
            start: pose(),
            subgoals: vec![
                subgoal(SubgoalKind::GotoLocation),
                subgoal(SubgoalKind::PickupObject),
            ],
            actions: vec![LowAction {
                high_idx: 1,
                action: Action::interaction(Verb::PickupObject, Target::ObjectId("Mug_1".into())),
                object_id: Some(hearth_api::ObjectId("Mug_1".into())),
            }],
        };
        let nav = LearnerMode::Navigating { segment: 0 };
        let steps = vec![
            step(nav, RotateLeft, Some(MoveAhead)),
            step(nav, MoveAhead, Some(MoveAhead)),
            step(nav, Manipulate, Some(Manipulate)),
            step(
                LearnerMode::Interacting { subgoal: 1 },
                Interact(Verb::PickupObject),
                None,
            ),
            step(nav, MoveAhead, None),
            step(nav, RotateRight, Some(RotateLeft)),
        ];
        let texts = vec!["go to the table".to_string(), "pick up the mug".to_string()];
        let seqs = master_sequences(&steps, &demo, &texts, 7);
        assert_eq!(
            seqs.len(),
            2,
            "split at the interaction and at the unlabelled step"
        );
        assert_eq!(seqs[0].frames, vec![0, 1, 2]);
        assert_eq!(seqs[0].actions, vec![MoveAhead, MoveAhead, Manipulate]);
        assert_eq!(
            seqs[0].taken.as_deref(),
            Some(&[RotateLeft, MoveAhead, Manipulate][..])
        );
        assert_eq!(seqs[0].text, "go to the table pick up the mug");
        assert_eq!(seqs[0].object.name(), "Mug");
        assert_eq!(seqs[0].episode, 7);
        assert_eq!(seqs[1].frames, vec![5]);
        assert!((seqs[0].subgoal[2] - 0.5).abs() < 1e-6);
    }

    #[test]
    fn expert_interactions_label_manipulate_and_hand_overs_count_as_manipulate() {
        let pick = Action::interaction(Verb::PickupObject, Target::ObjectId("Mug_1".into()));
        assert_eq!(master_label(&pick), Some(PolicyAction::Manipulate));
        assert_eq!(
            master_label(&Action::MoveAhead),
            Some(PolicyAction::MoveAhead)
        );
        assert_eq!(master_label(&Action::Done), None);
        let nav = LearnerMode::Navigating { segment: 0 };
        assert_eq!(master_taken(nav, &pick), PolicyAction::Manipulate);
        assert_eq!(
            master_taken(LearnerMode::Interacting { subgoal: 1 }, &pick),
            PolicyAction::Interact(Verb::PickupObject)
        );
    }

    #[test]
    fn views_first_undoes_channels_last() {
        let raw: Vec<f32> = (0..2 * 3 * 4).map(|i| i as f32).collect();
        let last = channels_last(&raw, 2, 3, 4);
        assert_eq!(views_first(&last, 2, 3, 4), raw);
    }
}
