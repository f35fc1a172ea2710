//! What an agent sees and does.

use crate::action::Action;
use crate::env::Metadata;
use crate::expert::Demonstration;
use crate::render::Frame;

/// What an agent is told when an episode begins.
#[derive(Clone, Debug)]
pub struct EpisodeInfo<'a> {
    /// The goal statement.
    pub goal: &'a str,
    /// Step-by-step instructions, one per subgoal.
    pub instructions: &'a [String],
    /// The expert's demonstration, for privileged agents only (the expert agent replays it).
    pub demonstration: Option<&'a Demonstration>,
    /// Index of the demonstration's action the agent takes over at (0 for whole episodes; the
    /// first action of a subgoal when the expert led up to it).
    pub start_action: usize,
}

/// What an agent perceives at one step.
#[derive(Clone, Copy, Debug)]
pub struct Observation<'a> {
    /// Steps taken so far in the episode.
    pub step: usize,
    /// Whether the last action succeeded (true at the start).
    pub last_success: bool,
    /// Egocentric RGB, `width × height × 3` bytes; empty when the agent did not ask for a frame.
    pub rgb: &'a [u8],
    pub width: u32,
    pub height: u32,
    /// The four surround views (left, right, up, down) without moving, when asked for.
    pub surround: &'a [Frame],
    /// Depth, instance masks and metadata, for privileged agents only.
    pub privileged: Option<Privileged<'a>>,
}

/// Ground truth a learned agent must not see.
#[derive(Clone, Copy, Debug)]
pub struct Privileged<'a> {
    pub frame: &'a Frame,
    pub metadata: &'a Metadata,
}

/// An agent: told the episode, then one action per observation. Interactions name their target
/// with a mask (`Target::Mask`), as in ALFRED; `Action::Done` ends the episode.
pub trait Agent {
    /// A short name for results (`expert`, `random`, `mcr`).
    fn name(&self) -> &str;
    /// Whether it receives depth, instance masks and metadata.
    fn privileged(&self) -> bool {
        false
    }
    /// Whether it wants the surround views each step (MCR-Agent's panoramic input).
    fn wants_surround(&self) -> bool {
        false
    }
    /// Whether it needs a frame for its next action (rendering is skipped otherwise).
    fn wants_frame(&self) -> bool {
        true
    }
    /// A new episode begins.
    fn reset(&mut self, episode: &EpisodeInfo<'_>);
    /// The next action.
    fn act(&mut self, observation: &Observation<'_>) -> Action;
}
