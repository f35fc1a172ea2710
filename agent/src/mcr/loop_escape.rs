//! MCR-Agent's loop escape module and obstruction evasion, as its evaluation code does them:
//! a loop is the last `window` observations repeating an earlier run of `window` exactly; an
//! obstruction is a navigation step after which the view did not change.

use crate::rng::SplitMix;

/// What the agent has seen and done while navigating, for loop detection.
#[derive(Clone, Debug)]
pub struct LoopEscape {
    /// Observations compared (MCR-Agent: 10).
    pub window: usize,
    /// A digest of each navigation step's features, and the action taken there.
    history: Vec<(u64, Option<usize>)>,
    rng: SplitMix,
}

impl LoopEscape {
    /// An empty history; `seed` chooses the escape actions.
    pub fn new(window: usize, seed: u64) -> LoopEscape {
        LoopEscape {
            window,
            history: Vec::new(),
            rng: SplitMix(seed),
        }
    }

    /// Records the features of a navigation step (before its action is known).
    pub fn observe(&mut self, features: &[f32]) {
        self.history.push((digest(features), None));
    }

    /// Records the action taken at the last observed step.
    pub fn acted(&mut self, action: usize) {
        if let Some(last) = self.history.last_mut() {
            last.1 = Some(action);
        }
    }

    /// The step at which the last `window` observations were seen before, in the same order
    /// (a loop), if they were; needs at least twice `window` observations, as MCR-Agent does.
    pub fn loop_start(&self) -> Option<usize> {
        let n = self.history.len();
        let w = self.window;
        if w == 0 || n < 2 * w {
            return None;
        }
        let recent: Vec<u64> = self.history[n - w..].iter().map(|h| h.0).collect();
        (w..=n - w)
            .rev()
            .find(|&end| {
                end != n && self.history[end - w..end].iter().map(|h| h.0).eq(recent.iter().copied())
            })
            .map(|end| end - 1)
    }

    /// The escape: one of `navigation` in a seeded shuffled order, not the action taken where
    /// the loop began.
    pub fn escape(&mut self, navigation: &[usize], looped_at: usize) -> usize {
        let mut order = navigation.to_vec();
        self.rng.shuffle(&mut order);
        let taken = self.history.get(looped_at).and_then(|h| h.1);
        order
            .iter()
            .copied()
            .find(|&a| Some(a) != taken)
            .unwrap_or(order[0])
    }
}

/// Whether a navigation step left the view unchanged: the features before and after differ by
/// less than `tolerance` (L2).
pub fn unchanged(before: &[f32], after: &[f32], tolerance: f32) -> bool {
    before.len() == after.len()
        && before
            .iter()
            .zip(after)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f32>()
            .sqrt()
            < tolerance
}

/// FNV-1a over the features' bits.
fn digest(features: &[f32]) -> u64 {
    features.iter().fold(0xcbf2_9ce4_8422_2325, |h, v| {
        (h ^ v.to_bits() as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_repeated_window_is_a_loop_and_the_escape_differs_from_what_began_it() {
        let mut l = LoopEscape::new(3, 7);
        // Views a b c a b c: the last three repeat the first three.
        for (k, v) in [1.0, 2.0, 3.0, 1.0, 2.0].iter().enumerate() {
            l.observe(&[*v]);
            l.acted(k % 2);
        }
        assert_eq!(l.loop_start(), None, "five observations are too few for window 3");
        l.observe(&[3.0]);
        assert_eq!(l.loop_start(), Some(2));
        for _ in 0..20 {
            assert_ne!(l.escape(&[0, 1, 2, 3, 4], 2), 0, "the action taken at step 2 was 0");
        }
        let mut fresh = LoopEscape::new(3, 7);
        for v in 0..8 {
            fresh.observe(&[v as f32]);
        }
        assert_eq!(fresh.loop_start(), None);
    }

    #[test]
    fn an_unchanged_view_is_an_obstruction() {
        assert!(unchanged(&[1.0, 2.0], &[1.0, 2.0], 1e-3));
        assert!(!unchanged(&[1.0, 2.0], &[1.0, 2.5], 1e-3));
    }
}
