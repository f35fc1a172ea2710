//! Obstruction evasion from the agent's own history: a navigation action that just failed is
//! not tried again until something has changed. The agent counts its own successful tilts, so
//! once a LookDown (LookUp) has failed it knows where the camera's limit is and does not tilt
//! past it again; a blocked MoveAhead stays blocked until the agent has turned or moved.

use super::actions::PolicyAction;

/// What the agent's failed navigation actions tell it.
#[derive(Clone, Debug, Default)]
pub struct Obstructions {
    /// Successful LookDowns minus LookUps since the episode began.
    pitch_steps: i32,
    /// The pitch at which a LookDown failed (the lower limit), if one has.
    bottom: Option<i32>,
    /// The pitch at which a LookUp failed (the upper limit), if one has.
    top: Option<i32>,
    /// A MoveAhead failed and the agent has not turned or moved since.
    ahead_blocked: bool,
}

impl Obstructions {
    /// Records the outcome of an action the agent took.
    pub fn record(&mut self, action: PolicyAction, success: bool) {
        match (action, success) {
            (PolicyAction::LookDown, true) => self.pitch_steps += 1,
            (PolicyAction::LookUp, true) => self.pitch_steps -= 1,
            (PolicyAction::LookDown, false) => self.bottom = Some(self.pitch_steps),
            (PolicyAction::LookUp, false) => self.top = Some(self.pitch_steps),
            (PolicyAction::MoveAhead, false) => self.ahead_blocked = true,
            (PolicyAction::MoveAhead | PolicyAction::RotateLeft | PolicyAction::RotateRight, true) => {
                self.ahead_blocked = false
            }
            _ => {}
        }
    }

    /// Whether `action` would fail again for what the agent knows.
    pub fn blocks(&self, action: PolicyAction) -> bool {
        match action {
            PolicyAction::LookDown => self.bottom == Some(self.pitch_steps),
            PolicyAction::LookUp => self.top == Some(self.pitch_steps),
            PolicyAction::MoveAhead => self.ahead_blocked,
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use PolicyAction::*;

    #[test]
    fn a_failed_tilt_marks_the_limit_and_a_blocked_step_waits_for_a_turn() {
        let mut o = Obstructions::default();
        o.record(LookDown, true);
        o.record(LookDown, true);
        o.record(LookDown, false);
        assert!(o.blocks(LookDown), "at the lower limit");
        o.record(LookUp, true);
        assert!(!o.blocks(LookDown), "one step above it");
        o.record(LookDown, true);
        assert!(o.blocks(LookDown), "back at the limit");
        assert!(!o.blocks(LookUp));
        o.record(MoveAhead, false);
        assert!(o.blocks(MoveAhead));
        o.record(LookUp, true);
        assert!(o.blocks(MoveAhead), "tilting does not clear the way");
        o.record(RotateLeft, true);
        assert!(!o.blocks(MoveAhead));
    }
}
