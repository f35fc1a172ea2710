//! The expert as an agent: it replays the demonstration, cutting each interaction's mask from
//! the privileged instance buffer of the frame in front of it.

use hearth_api::{Action, Agent, AgentFactory, EpisodeInfo, LowAction, Observation, Target};

/// Replays demonstrations; privileged.
#[derive(Default)]
pub struct ExpertAgent {
    actions: Vec<LowAction>,
    next: usize,
}

/// Makes [`ExpertAgent`]s.
#[derive(Clone, Copy, Debug, Default)]
pub struct ExpertFactory;

impl AgentFactory for ExpertFactory {
    fn name(&self) -> &str {
        "expert"
    }

    fn make(&self) -> Box<dyn Agent> {
        Box::new(ExpertAgent::default())
    }
}

impl Agent for ExpertAgent {
    fn name(&self) -> &str {
        "expert"
    }

    fn privileged(&self) -> bool {
        true
    }

    fn wants_frame(&self) -> bool {
        self.actions
            .get(self.next)
            .is_some_and(|a| a.action.target().is_some())
    }

    fn reset(&mut self, episode: &EpisodeInfo<'_>) {
        self.actions = episode
            .demonstration
            .map(|d| d.actions.clone())
            .unwrap_or_default();
        self.next = episode.start_action;
    }

    fn act(&mut self, obs: &Observation<'_>) -> Action {
        let Some(a) = self.actions.get(self.next).cloned() else {
            return Action::Done;
        };
        self.next += 1;
        let (Some(id), Some(p)) = (a.object_id.as_ref(), obs.privileged.as_ref()) else {
            return a.action;
        };
        // The mask of the object now, from the instance buffer.
        let Some(i) = p.metadata.objects.iter().position(|o| &o.id == id) else {
            return a.action;
        };
        let mask = p.frame.entity_mask(i);
        a.action.with_target(Target::Mask(mask)).unwrap_or(a.action)
    }
}
