//! A plan's navigation segments: MCR-Agent groups the step-by-step instructions from one
//! GotoLocation up to the next, which is the "subtask language" the master policy and the
//! object encoding module read, and the interaction subgoals that follow it.

use std::ops::Range;

use hearth_api::SubgoalKind;

/// One segment of a plan.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Segment {
    /// The subgoals it spans: a GotoLocation first when `navigate`, then interactions.
    pub subgoals: Range<usize>,
    /// Whether it begins by navigating (false only for interactions before the first
    /// GotoLocation of a predicted plan).
    pub navigate: bool,
}

impl Segment {
    /// The interaction subgoals, in order.
    pub fn interactions(&self) -> Range<usize> {
        let start = self.subgoals.start + usize::from(self.navigate);
        start..self.subgoals.end
    }
}

/// Splits a plan before every GotoLocation.
pub fn segments(kinds: &[SubgoalKind]) -> Vec<Segment> {
    let mut out: Vec<Segment> = Vec::new();
    for (k, &kind) in kinds.iter().enumerate() {
        match out.last_mut() {
            Some(s) if kind != SubgoalKind::GotoLocation => s.subgoals.end = k + 1,
            _ => out.push(Segment {
                subgoals: k..k + 1,
                navigate: kind == SubgoalKind::GotoLocation,
            }),
        }
    }
    out
}

/// A segment's subtask language: its instructions joined.
pub fn subtask_text(instructions: &[String], segment: &Segment) -> String {
    instructions[segment.subgoals.start.min(instructions.len())..segment.subgoals.end.min(instructions.len())]
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use SubgoalKind::*;

    #[test]
    fn a_plan_splits_before_each_goto_and_keeps_a_leading_interaction() {
        let s = segments(&[GotoLocation, PickupObject, ToggleObject, GotoLocation, PutObject]);
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].subgoals, 0..3);
        assert_eq!(s[0].interactions(), 1..3);
        assert_eq!(s[1].subgoals, 3..5);
        let s = segments(&[PickupObject, GotoLocation, PutObject]);
        assert_eq!(s[0], Segment { subgoals: 0..1, navigate: false });
        assert_eq!(s[0].interactions(), 0..1);
        assert!(s[1].navigate);
        let text = subtask_text(
            &["Go to the sink.".into(), "Take the cup.".into(), "Go.".into()],
            &segments(&[GotoLocation, PickupObject, GotoLocation])[0],
        );
        assert_eq!(text, "Go to the sink. Take the cup.");
    }
}
