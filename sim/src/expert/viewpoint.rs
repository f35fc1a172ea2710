//! Finding a pose from which an interaction works: on the reachable grid, facing the target,
//! close enough, and checked by rendering the view from there.

use glam::Vec3;

use crate::action::Action;
use crate::env::Env;
use crate::navigation::NavGraph;
use crate::types::{AgentPose, wrap_deg};

/// A pose to go to and the way there.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    pub pose: AgentPose,
    /// MoveAhead / RotateLeft / RotateRight, then LookUp / LookDown.
    pub actions: Vec<Action>,
    /// Pixels the target covers from there.
    pub pixels: u32,
}

/// The cheapest pose (fewest actions, then nearest) from which `action` on entity `target`
/// succeeds. Poses are proposed geometrically (within reach, heading and horizon towards the
/// target) and checked with [`Env::probe`], at most `max_probes` of them; the first that shows
/// at least `preferred_pixels` of the target wins, else the first that works at all.
pub fn find_view(
    env: &mut Env,
    target: usize,
    action: &Action,
    max_probes: usize,
    preferred_pixels: u32,
) -> Option<View> {
    let agent = env.agent();
    let cfg = env.config().agent.clone();
    let graph = env.nav_graph().clone();
    let tree = graph.search(agent)?;
    let bounds = env.entities()[target].bounds_at(&env.object_pose(target));
    let reach = cfg.visibility_distance_m - 0.05;
    let mut candidates: Vec<(u32, f32, usize, usize, f32)> = Vec::new();
    for cell in 0..graph.len() {
        let p = graph.position(cell);
        let camera = Vec3::new(p.x, cfg.camera_height_m, p.y);
        let d = bounds.distance(camera);
        if d > reach {
            continue;
        }
        let to = bounds.center - camera;
        let yaw = to.x.atan2(to.z).to_degrees();
        let flat = (to.x * to.x + to.z * to.z).sqrt();
        let pitch = (-to.y).atan2(flat).to_degrees();
        let step = cfg.horizon_step_deg;
        let horizon =
            ((pitch / step).round() * step).clamp(cfg.min_horizon_deg, cfg.max_horizon_deg);
        let nearest = (yaw / 90.0).round();
        let mut headings = vec![nearest];
        // Near a diagonal the neighbouring heading may frame it as well.
        let off = yaw - nearest * 90.0;
        if off.abs() > 30.0 {
            headings.push(nearest + off.signum());
        }
        for h in headings {
            let heading = (h as i64).rem_euclid(4) as usize;
            let Some(cost) = tree.cost(cell, heading) else {
                continue;
            };
            let looks = ((horizon - agent.horizon_deg).abs() / step).round() as u32;
            candidates.push((cost + looks, d, cell, heading, horizon));
        }
    }
    candidates.sort_by(|a, b| {
        a.0.cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then(a.2.cmp(&b.2))
            .then(a.3.cmp(&b.3))
    });
    // The cheapest poses first; should none of them work (the target deep in a fridge, seen
    // only from close by), the nearest ones.
    let mut nearest: Vec<_> = candidates.iter().skip(max_probes).copied().collect();
    nearest.sort_by(|a, b| {
        a.1.total_cmp(&b.1)
            .then(a.0.cmp(&b.0))
            .then(a.2.cmp(&b.2))
            .then(a.3.cmp(&b.3))
    });
    let cheapest = candidates.iter().take(max_probes).copied();
    let fallback =
        probe_in_turn(env, &graph, target, action, preferred_pixels, cheapest).or_else(|| {
            probe_in_turn(
                env,
                &graph,
                target,
                action,
                preferred_pixels,
                nearest.into_iter().take(max_probes),
            )
        });
    let (pose, cell, heading, pixels) = fallback?;
    let mut actions = tree.path_to(cell, heading)?;
    let step = cfg.horizon_step_deg;
    let looks = ((pose.horizon_deg - agent.horizon_deg) / step).round() as i32;
    let look = if looks > 0 {
        Action::LookDown
    } else {
        Action::LookUp
    };
    actions.extend(std::iter::repeat_n(look, looks.unsigned_abs() as usize));
    Some(View {
        pose,
        actions,
        pixels,
    })
}

/// Probes `candidates` (cost, distance, cell, heading, horizon) in order: the first pose that
/// shows at least `preferred_pixels` of `target`, else the first from which `action` works at
/// all, with its cell, heading and the target's pixels.
fn probe_in_turn(
    env: &mut Env,
    graph: &NavGraph,
    target: usize,
    action: &Action,
    preferred_pixels: u32,
    candidates: impl Iterator<Item = (u32, f32, usize, usize, f32)>,
) -> Option<(AgentPose, usize, usize, u32)> {
    let mut fallback = None;
    for (_, _, cell, heading, horizon) in candidates {
        let pose = AgentPose {
            position: graph.position(cell),
            rotation_deg: wrap_deg(heading as f32 * 90.0),
            horizon_deg: horizon,
        };
        let probe = env.probe(pose, action);
        if let Err(e) = &probe.outcome {
            if std::env::var_os("HEARTH_DEBUG_EXPERT").is_some() {
                eprintln!("  probe {pose:?}: {e}");
            }
            continue;
        }
        let pixels = probe.pixels.get(target).copied().unwrap_or(0);
        if pixels >= preferred_pixels {
            return Some((pose, cell, heading, pixels));
        }
        fallback.get_or_insert((pose, cell, heading, pixels));
    }
    fallback
}
