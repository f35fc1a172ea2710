//! A random start: a reachable cell and a heading on the rotation grid.

use glam::Vec2;

use super::AgentConfig;
use crate::rng::Rng;
use crate::types::{AgentPose, wrap_deg};

/// A cell of `cells` and a heading that is a multiple of the rotation step, drawn from `rng` in
/// that order, at `horizon_deg`; `None` when there are no cells.
pub fn random_pose(
    cells: &[Vec2],
    agent: &AgentConfig,
    horizon_deg: f32,
    rng: &mut Rng,
) -> Option<AgentPose> {
    if cells.is_empty() {
        return None;
    }
    let position = cells[rng.below(cells.len())];
    let turns = (360.0 / agent.rotate_step_deg).round().max(1.0) as usize;
    let rotation = rng.below(turns) as f32 * agent.rotate_step_deg;
    Some(AgentPose {
        position,
        rotation_deg: wrap_deg(rotation),
        horizon_deg,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headings_lie_on_the_rotation_grid_and_cells_come_from_the_list() {
        let cells = [Vec2::new(1.0, 2.0), Vec2::new(3.0, 4.0)];
        let agent = AgentConfig::default();
        let mut rng = Rng::new(7);
        for _ in 0..50 {
            let p = random_pose(&cells, &agent, 30.0, &mut rng).unwrap();
            assert!(cells.contains(&p.position));
            assert_eq!(p.rotation_deg % agent.rotate_step_deg, 0.0);
            assert_eq!(p.horizon_deg, 30.0);
        }
        assert!(random_pose(&[], &agent, 0.0, &mut rng).is_none());
    }
}
