//! Re-running a recorded episode from its initial state and checking that it ends where it did.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::TrajData;
use crate::env::{Env, Metadata};
use crate::error::SimError;
use crate::render::Frame;
use crate::scene::Scene;
use crate::task::{GoalReport, evaluate};

/// What a replay found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReplayReport {
    pub task_id: String,
    /// Low-level actions re-executed.
    pub actions: usize,
    /// Index and message of the first action that failed, if any did.
    pub first_failure: Option<(usize, String)>,
    /// The goal conditions at the end.
    pub goal: GoalReport,
    /// Digest of the final world state (every object's pose and states, the agent).
    pub state_digest: String,
    /// The digest the dataset recorded when the expert ran, if it holds one.
    pub recorded_digest: Option<String>,
    /// Digest of every frame drawn (RGB, depth and instance ids), when frames were drawn.
    pub frames_digest: Option<String>,
}

impl ReplayReport {
    /// Every action succeeded, the goal is met and the final state is the recorded one.
    pub fn verified(&self) -> bool {
        self.first_failure.is_none()
            && self.goal.success
            && self
                .recorded_digest
                .as_ref()
                .is_none_or(|d| *d == self.state_digest)
    }
}

/// FNV-1a, 64 bits: a stable digest (not a cryptographic one) for comparing runs.
#[derive(Clone, Copy)]
pub struct Digest(u64);

impl Default for Digest {
    fn default() -> Self {
        Digest(0xcbf2_9ce4_8422_2325)
    }
}

impl Digest {
    pub fn update(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
    }

    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

/// The digest of a world state: its metadata as JSON, whose floats print exactly (shortest
/// round-tripping form), so equal digests mean equal bits.
pub fn state_digest(m: &Metadata) -> String {
    let mut d = Digest::default();
    d.update(&serde_json::to_vec(m).expect("metadata serialises"));
    d.hex()
}

fn frame_digest(d: &mut Digest, f: &Frame) {
    d.update(&f.rgb);
    for v in &f.depth_m {
        d.update(&v.to_bits().to_le_bytes());
    }
    for v in &f.instance {
        d.update(&v.raw().to_le_bytes());
    }
}

/// Replays `traj` in `env` from its start; with `frames`, draws and digests the frame before
/// every action and the last one.
pub fn replay(
    env: &mut Env,
    scene: Arc<Scene>,
    traj: &TrajData,
    frames: bool,
) -> Result<ReplayReport, SimError> {
    let demo = traj.demonstration()?;
    env.start_episode(scene, traj)?;
    let mut digest = frames.then(Digest::default);
    let mut first_failure = None;
    for (k, a) in demo.actions.iter().enumerate() {
        if let (Some(d), Some(f)) = (digest.as_mut(), if frames { env.frame() } else { None }) {
            frame_digest(d, f);
        }
        let r = env.step(&a.action);
        if !r.success && first_failure.is_none() {
            first_failure = Some((k, r.error.unwrap_or_default()));
        }
    }
    if let (Some(d), Some(f)) = (digest.as_mut(), if frames { env.frame() } else { None }) {
        frame_digest(d, f);
    }
    let end = env.observe();
    Ok(ReplayReport {
        task_id: traj.task_id.clone(),
        actions: demo.actions.len(),
        first_failure,
        goal: evaluate(&demo.task, &end),
        state_digest: state_digest(&env.metadata()),
        recorded_digest: traj.hearth.final_state_digest.clone(),
        frames_digest: digest.map(|d| d.hex()),
    })
}
