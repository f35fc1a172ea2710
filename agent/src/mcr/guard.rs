//! The guard around a navigating policy's choice, shared by MCR-Agent's master policy and the
//! flat policy of the ablations: obstruction evasion (a navigation step that failed or left the
//! view unchanged is not repeated at once; what failed tilts and steps tell is remembered) and
//! the loop escape module (a navigation action from a seeded shuffle when the views repeat).

use hearth_api::Action;

use super::actions::PolicyAction;
use super::agent::McrAgentConfig;
use super::loop_escape::{LoopEscape, unchanged};
use super::obstruction::Obstructions;

/// Features closer than this (L2) count as an unchanged view.
const UNCHANGED_TOLERANCE: f32 = 1e-3;

/// Front views a MoveAhead failed from that the guard remembers (the oldest go first).
const BLOCKED_VIEWS: usize = 64;

/// One episode's obstruction evasion and loop escape (see the module).
#[derive(Clone, Debug)]
pub struct NavigationGuard {
    evade: bool,
    escape: LoopEscape,
    obstructions: Obstructions,
    /// The last action sent and the front view's features it was sent from.
    last: Option<(Vec<f32>, PolicyAction)>,
    /// Whether failed MoveAheads' front views are remembered.
    remember: bool,
    /// The front views a MoveAhead failed from, oldest first.
    blocked_views: Vec<Vec<f32>>,
}

impl NavigationGuard {
    /// A fresh guard with `config`'s switches: evasion on or off, the loop window (0: off) and
    /// the escape's seed.
    pub fn new(config: &McrAgentConfig) -> NavigationGuard {
        NavigationGuard {
            evade: config.obstruction_evasion,
            escape: LoopEscape::new(config.loop_window, config.seed),
            obstructions: Obstructions::default(),
            last: None,
            remember: config.obstruction_evasion && config.remember_blocked,
            blocked_views: Vec::new(),
        }
    }

    /// Records how the last action sent came out (call once per observation, before deciding).
    pub fn record(&mut self, last_success: bool) {
        let Some((front, a)) = &self.last else {
            return;
        };
        self.obstructions.record(*a, last_success);
        if self.remember && *a == PolicyAction::MoveAhead && !last_success {
            if self.blocked_views.len() == BLOCKED_VIEWS {
                self.blocked_views.remove(0);
            }
            self.blocked_views.push(front.clone());
        }
    }

    /// What evasion rules out at this step, from the front view's features now and whether the
    /// last action succeeded: repeating a navigation step that failed or changed nothing, and
    /// what failed tilts and steps have shown to be blocked. Rules out nothing with evasion off.
    pub fn blocked(
        &self,
        front: &[f32],
        last_success: bool,
    ) -> impl Fn(PolicyAction) -> bool + use<> {
        let evade = self.evade;
        let obstructed = evade
            && matches!(&self.last, Some((before, a)) if a.is_navigation()
                && (!last_success || unchanged(before, front, UNCHANGED_TOLERANCE)));
        let repeated = self.last.as_ref().map(|l| l.1);
        let known = self.obstructions.clone();
        let seen_blocked = self
            .blocked_views
            .iter()
            .any(|v| unchanged(v, front, UNCHANGED_TOLERANCE));
        move |a| {
            (obstructed && Some(a) == repeated)
                || (evade && known.blocks(a))
                || (seen_blocked && a == PolicyAction::MoveAhead)
        }
    }

    /// The loop escape: records this step's views; when they close a loop, a navigation action
    /// replaces `choice` (never the one taken where the loop began), unless `choice` is
    /// `keep` (the hand-over, or the end of the episode).
    pub fn escape(
        &mut self,
        cells: &[f32],
        choice: PolicyAction,
        keep: PolicyAction,
    ) -> PolicyAction {
        self.escape.observe(cells);
        match self.escape.loop_start() {
            Some(at) if choice != keep => {
                let nav: Vec<usize> = PolicyAction::navigation()
                    .iter()
                    .map(|a| a.index())
                    .collect();
                PolicyAction::from_index(self.escape.escape(&nav, at))
            }
            _ => choice,
        }
    }

    /// Records the policy-level action taken at the step [`NavigationGuard::escape`] last saw.
    pub fn acted(&mut self, choice: PolicyAction) {
        self.escape.acted(choice.index());
    }

    /// Remembers the action sent to the environment and the front view it was sent from.
    pub fn sent(&mut self, action: &Action, front: &[f32]) {
        self.last = PolicyAction::of_action(action).map(|a| (front.to_vec(), a));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hearth_api::Target;

    fn send(g: &mut NavigationGuard, a: PolicyAction, front: &[f32]) {
        let action = a
            .to_action(Target::ObjectId(String::new()))
            .expect("navigation");
        g.sent(&action, front);
    }

    #[test]
    fn a_step_that_changed_nothing_is_not_repeated_and_evasion_off_blocks_nothing() {
        let mut g = NavigationGuard::new(&McrAgentConfig::default());
        send(&mut g, PolicyAction::MoveAhead, &[1.0, 2.0]);
        g.record(true);
        let blocked = g.blocked(&[1.0, 2.0], true);
        assert!(blocked(PolicyAction::MoveAhead), "the view did not change");
        assert!(!blocked(PolicyAction::RotateLeft));
        assert!(
            !g.blocked(&[1.0, 3.0], true)(PolicyAction::MoveAhead),
            "the view changed"
        );
        let mut off = NavigationGuard::new(&McrAgentConfig {
            obstruction_evasion: false,
            ..McrAgentConfig::default()
        });
        send(&mut off, PolicyAction::MoveAhead, &[1.0, 2.0]);
        off.record(false);
        assert!(!off.blocked(&[1.0, 2.0], false)(PolicyAction::MoveAhead));
    }

    #[test]
    fn a_view_a_step_failed_from_blocks_the_step_again_after_turning_away_and_back() {
        let remember = McrAgentConfig {
            remember_blocked: true,
            ..McrAgentConfig::default()
        };
        for (config, blocked_on_return) in [(remember, true), (McrAgentConfig::default(), false)] {
            let mut g = NavigationGuard::new(&config);
            let wall = [1.0, 2.0];
            send(&mut g, PolicyAction::MoveAhead, &wall);
            g.record(false);
            assert!(g.blocked(&wall, false)(PolicyAction::MoveAhead));
            send(&mut g, PolicyAction::RotateLeft, &wall);
            g.record(true);
            assert!(
                !g.blocked(&[5.0, 5.0], true)(PolicyAction::MoveAhead),
                "another view"
            );
            send(&mut g, PolicyAction::RotateRight, &[5.0, 5.0]);
            g.record(true);
            let back = g.blocked(&wall, true);
            assert_eq!(back(PolicyAction::MoveAhead), blocked_on_return);
            assert!(!back(PolicyAction::RotateLeft));
        }
    }

    #[test]
    fn a_loop_of_views_is_escaped_except_for_the_kept_action() {
        let config = McrAgentConfig {
            loop_window: 2,
            ..McrAgentConfig::default()
        };
        let mut g = NavigationGuard::new(&config);
        let mut kept = NavigationGuard::new(&config);
        for v in [1.0, 2.0, 1.0] {
            for guard in [&mut g, &mut kept] {
                let c = guard.escape(&[v], PolicyAction::RotateLeft, PolicyAction::Manipulate);
                assert_eq!(c, PolicyAction::RotateLeft, "no loop yet");
                guard.acted(c);
            }
        }
        let escaped = g.escape(&[2.0], PolicyAction::RotateLeft, PolicyAction::Manipulate);
        assert!(escaped.is_navigation());
        assert_ne!(
            escaped,
            PolicyAction::RotateLeft,
            "the loop began with RotateLeft"
        );
        let c = kept.escape(&[2.0], PolicyAction::Manipulate, PolicyAction::Manipulate);
        assert_eq!(c, PolicyAction::Manipulate);
    }
}
