//! All-or-nothing moves of the agent's body on the floor.

use glam::Vec2;

use crate::physics::{BodyRef, PhysicsWorld};
use crate::scene::Scene;

/// Why the agent cannot stand or move somewhere.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Blocked {
    /// Its body would hit this.
    By(BodyRef),
    /// There is no floor there.
    NoFloor,
}

/// Checks a straight move of the agent's body from `from` to `to` (x, z): all or nothing.
pub fn check_move(
    physics: &PhysicsWorld,
    scene: &Scene,
    from: Vec2,
    to: Vec2,
    ignore: Option<usize>,
) -> Result<(), Blocked> {
    if !scene.on_floor(to) {
        return Err(Blocked::NoFloor);
    }
    match physics.agent_sweep(from, to, ignore) {
        Some(b) => Err(Blocked::By(b)),
        None => Ok(()),
    }
}

/// Checks the agent's body can stand at `p`.
pub fn check_stand(
    physics: &PhysicsWorld,
    scene: &Scene,
    p: Vec2,
    ignore: Option<usize>,
) -> Result<(), Blocked> {
    if !scene.on_floor(p) {
        return Err(Blocked::NoFloor);
    }
    match physics.agent_blocker_at(p, ignore) {
        Some(b) => Err(Blocked::By(b)),
        None => Ok(()),
    }
}
