//! What an agent is told: the episode when it begins, then one observation per step, with
//! ground truth only for privileged agents.

use crate::demonstration::Demonstration;
use crate::image::{Frame, RgbView};
use crate::metadata::Metadata;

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
    /// Index of the subgoal (and of its instruction) the agent takes over at: 0 for whole
    /// episodes; in ALFRED's per-subgoal evaluation, the subgoal the expert led up to.
    pub start_subgoal: usize,
}

/// What an agent perceives at one step. Everything outside `privileged` is what a robot's
/// camera would give: colour images.
#[derive(Clone, Copy, Debug)]
pub struct Observation<'a> {
    /// Steps taken so far in the episode.
    pub step: usize,
    /// Whether the last action succeeded (true at the start).
    pub last_success: bool,
    /// The egocentric colour image; its `data` is empty when the agent did not ask for a frame
    /// (its size is the frame size all the same).
    pub rgb: RgbView<'a>,
    /// The four surround views' colour images (left, right, up, down) without moving, when the
    /// agent asked for them ([`Agent::wants_surround`]); empty otherwise.
    pub surround: &'a [RgbView<'a>],
    /// Depth, instance masks and metadata, for privileged agents only.
    pub privileged: Option<Privileged<'a>>,
}

/// Ground truth a learned agent must not see: given only to agents whose
/// [`Agent::privileged`] is true (the expert; oracle ablations).
#[derive(Clone, Copy, Debug)]
pub struct Privileged<'a> {
    /// The egocentric frame with depth and instance ids.
    pub frame: &'a Frame,
    /// The surround views' frames with depth and instance ids (same order as
    /// [`Observation::surround`]).
    pub surround: &'a [Frame],
    /// The world's metadata.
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
    fn act(&mut self, observation: &Observation<'_>) -> crate::Action;
}

/// Makes agents: an evaluation makes one per worker and resets it for every episode, so an
/// agent with a network loads its weights once (a factory shares them between the agents it
/// makes, through `Arc`, say).
pub trait AgentFactory: Send + Sync {
    /// The name of the agents it makes, for results.
    fn name(&self) -> &str;
    /// A new agent.
    fn make(&self) -> Box<dyn Agent>;
}
