//! A uniformly random agent: the floor any learned agent must clear.

use hearth_api::{Action, Agent, AgentFactory, EpisodeInfo, Mask, Observation, Target, Verb};

use crate::rng::Rng;

/// Picks among the five navigation actions and seven interactions uniformly; an interaction's
/// mask is a random rectangle. Never stops on its own.
pub struct RandomAgent {
    seed: u64,
    rng: Rng,
}

impl RandomAgent {
    /// A random agent whose choices follow from `seed` (and each episode's goal text).
    pub fn new(seed: u64) -> RandomAgent {
        RandomAgent {
            seed,
            rng: Rng::new(seed),
        }
    }
}

/// Makes [`RandomAgent`]s with one seed.
#[derive(Clone, Copy, Debug, Default)]
pub struct RandomFactory {
    pub seed: u64,
}

impl AgentFactory for RandomFactory {
    fn name(&self) -> &str {
        "random"
    }

    fn make(&self) -> Box<dyn Agent> {
        Box::new(RandomAgent::new(self.seed))
    }
}

impl Agent for RandomAgent {
    fn name(&self) -> &str {
        "random"
    }

    fn reset(&mut self, episode: &EpisodeInfo<'_>) {
        let h = episode
            .goal
            .bytes()
            .fold(self.seed ^ episode.start_action as u64, |h, b| {
                (h ^ b as u64).wrapping_mul(0x1000_0000_01B3)
            });
        self.rng = Rng::new(h);
    }

    fn act(&mut self, obs: &Observation<'_>) -> Action {
        let k = self.rng.below(5 + Verb::ALL.len());
        match k {
            0 => Action::MoveAhead,
            1 => Action::RotateLeft,
            2 => Action::RotateRight,
            3 => Action::LookUp,
            4 => Action::LookDown,
            _ => {
                let (w, h) = (obs.rgb.width.max(1), obs.rgb.height.max(1));
                let (x0, y0) = (
                    self.rng.below(w as usize) as u32,
                    self.rng.below(h as usize) as u32,
                );
                let (x1, y1) = (
                    (x0 + 1 + self.rng.below(w as usize / 3 + 1) as u32).min(w),
                    (y0 + 1 + self.rng.below(h as usize / 3 + 1) as u32).min(h),
                );
                let runs = (y0..y1).map(|y| [y * w + x0, x1 - x0]).collect();
                Action::interaction(
                    Verb::ALL[k - 5],
                    Target::Mask(Mask {
                        width: w,
                        height: h,
                        runs,
                    }),
                )
            }
        }
    }
}
