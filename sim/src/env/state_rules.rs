//! The state rules ALFRED's tasks count on, applied after physics every step.

use super::world::World;
use crate::catalogue::ContentsRule;
use crate::containment::Containment;
use crate::state::Temperature;

/// How far a faucet reaches to the sink basin it fills, metres (horizontal).
const FAUCET_REACH_M: f32 = 1.0;

impl World {
    /// Each type's catalogue `contents_rule`: a microwave on and closed → contents hot; a lit
    /// burner (or toaster) → what is on it, and in a pan or pot on it, hot; a fridge closed →
    /// contents cold; a faucet on → contents of its sink basin clean.
    pub(super) fn apply_state_rules(&mut self, parents: &Containment) {
        let n = self.entities.len();
        let mut heat = Vec::new();
        let mut cool = Vec::new();
        let mut wash = Vec::new();
        for r in 0..n {
            if self.removed[r] {
                continue;
            }
            let Some(rule) = self.object_type(r).contents_rule.clone() else {
                continue;
            };
            let s = self.states[r];
            let inside = || parents.contents(r);
            match rule {
                ContentsRule::HeatWhenOnAndClosed if s.is_on && !s.is_open => heat.extend(inside()),
                ContentsRule::HeatWhenOn if s.is_on => heat.extend(inside()),
                ContentsRule::CoolWhenClosed if !s.is_open => cool.extend(inside()),
                ContentsRule::WashWhenOn { basin } if s.is_on => {
                    let at = self.pose(r).position;
                    let basin = (0..n)
                        .filter(|&b| self.object_type(b).name == basin)
                        .map(|b| {
                            (
                                glam::Vec2::new(
                                    self.pose(b).position.x - at.x,
                                    self.pose(b).position.z - at.z,
                                )
                                .length(),
                                b,
                            )
                        })
                        .filter(|(d, _)| *d <= FAUCET_REACH_M)
                        .min_by(|a, b| a.0.total_cmp(&b.0));
                    if let Some((_, b)) = basin {
                        wash.extend(parents.contents(b));
                    }
                }
                _ => {}
            }
        }
        for j in heat {
            if self.object_type(j).heatable {
                self.states[j].temperature = Temperature::Hot;
                self.states[j].was_heated = true;
            }
        }
        for j in cool {
            if self.object_type(j).coolable {
                self.states[j].temperature = Temperature::Cold;
                self.states[j].was_cooled = true;
            }
        }
        for j in wash {
            let t = self.object_type(j);
            if t.cleanable || t.dirtyable {
                self.states[j].is_dirty = false;
                self.states[j].was_cleaned = true;
            }
        }
    }
}
