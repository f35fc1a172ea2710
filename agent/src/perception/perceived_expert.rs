//! The expert acting through perception: its demonstration replayed, but each interaction
//! sent with the mask perception gives for the class of the expert's target, selected as MOCA
//! does. It measures what perception costs the expert (the interaction-success measure).

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use hearth_api::{Action, Agent, AgentFactory, EpisodeInfo, LowAction, Observation, Target};

use super::{Instance, InstanceSelector, MaskClass, MaskPredictor, oracle_instances_of};

/// Where the expert's masks come from.
#[derive(Clone, Debug)]
pub enum MaskSource {
    /// The ground truth's instances, chosen by class as a model's would be (results are marked
    /// `oracle`).
    Oracle,
    /// The mask model's instances, from the colour frame alone.
    Model(Arc<MaskPredictor>),
}

impl MaskSource {
    /// The name results carry.
    pub fn name(&self) -> &'static str {
        match self {
            MaskSource::Oracle => "oracle",
            MaskSource::Model(_) => "model",
        }
    }

    /// The instances this source finds in `observation`'s frame (none where it cannot look:
    /// the oracle without privileged observations, a frame the model refuses).
    pub fn instances(&self, observation: &Observation<'_>) -> Vec<Instance> {
        match self {
            MaskSource::Oracle => oracle_instances_of(observation).unwrap_or_default(),
            MaskSource::Model(m) => m.instances(&observation.rgb).unwrap_or_default(),
        }
    }
}

/// Interactions sent and those the simulator carried out, over every agent of a factory, by
/// action and in all; and how often perception found nothing of the target's class.
#[derive(Debug, Default)]
pub struct InteractionTally {
    by_action: Mutex<BTreeMap<String, (u64, u64)>>,
    missing: AtomicU64,
}

impl InteractionTally {
    fn record(&self, action: &str, success: bool) {
        let mut map = self.by_action.lock().expect("tally lock");
        let e = map.entry(action.to_string()).or_default();
        e.0 += 1;
        e.1 += u64::from(success);
    }

    /// (sent, succeeded) over all actions.
    pub fn counts(&self) -> (u64, u64) {
        self.by_action()
            .values()
            .fold((0, 0), |(a, b), (s, k)| (a + s, b + k))
    }

    /// (sent, succeeded) per action name.
    pub fn by_action(&self) -> BTreeMap<String, (u64, u64)> {
        self.by_action.lock().expect("tally lock").clone()
    }

    /// Interactions sent with an empty mask: nothing of the target's class was found.
    pub fn missing(&self) -> u64 {
        self.missing.load(Ordering::Relaxed)
    }
}

/// Makes [`PerceivedExpert`]s.
pub struct PerceivedExpertFactory {
    pub source: MaskSource,
    name: String,
    /// What the agents' interactions came to.
    pub tally: Arc<InteractionTally>,
}

impl PerceivedExpertFactory {
    pub fn new(source: MaskSource) -> PerceivedExpertFactory {
        PerceivedExpertFactory {
            name: format!("expert+{}-masks", source.name()),
            source,
            tally: Arc::default(),
        }
    }
}

impl AgentFactory for PerceivedExpertFactory {
    fn name(&self) -> &str {
        &self.name
    }

    fn make(&self) -> Box<dyn Agent> {
        Box::new(PerceivedExpert {
            source: self.source.clone(),
            name: self.name.clone(),
            actions: Vec::new(),
            next: 0,
            selector: InstanceSelector::new(),
            subgoal: None,
            tally: self.tally.clone(),
            awaiting: None,
        })
    }
}

/// The expert's actions with perception's masks (see the module).
pub struct PerceivedExpert {
    source: MaskSource,
    name: String,
    actions: Vec<LowAction>,
    next: usize,
    selector: InstanceSelector,
    /// The subgoal of the last interaction: selection starts over with each subgoal.
    subgoal: Option<usize>,
    tally: Arc<InteractionTally>,
    /// The last action's name when it was an interaction, whose outcome this observation
    /// tells.
    awaiting: Option<&'static str>,
}

impl PerceivedExpert {
    /// The instances perception finds in the observation's frame.
    fn instances(&self, obs: &Observation<'_>) -> Vec<Instance> {
        self.source.instances(obs)
    }
}

impl Agent for PerceivedExpert {
    fn name(&self) -> &str {
        &self.name
    }

    /// The demonstration and the target's type come from the privileged side; the masks only
    /// from perception.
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
        self.selector = InstanceSelector::new();
        self.subgoal = None;
        self.awaiting = None;
    }

    fn act(&mut self, obs: &Observation<'_>) -> Action {
        if let Some(action) = self.awaiting.take() {
            self.tally.record(action, obs.last_success);
        }
        let Some(a) = self.actions.get(self.next).cloned() else {
            return Action::Done;
        };
        self.next += 1;
        let (Some(id), Some(p)) = (a.object_id.as_ref(), obs.privileged.as_ref()) else {
            return a.action;
        };
        if self.subgoal != Some(a.high_idx) {
            self.selector.new_subgoal();
            self.subgoal = Some(a.high_idx);
        }
        let class = p
            .metadata
            .objects
            .iter()
            .find(|o| &o.id == id)
            .and_then(|o| MaskClass::from_name(&o.object_type));
        let instances = self.instances(obs);
        self.awaiting = Some(a.action.name());
        let mask = class
            .and_then(|c| self.selector.select(&instances, c))
            .map(|i| i.mask.clone())
            // Nothing of the class in view: an empty mask, which the simulator refuses.
            .unwrap_or_else(|| {
                self.tally.missing.fetch_add(1, Ordering::Relaxed);
                hearth_api::Mask::from_bitmap(&[], p.frame.width, p.frame.height)
            });
        a.action.with_target(Target::Mask(mask)).unwrap_or(a.action)
    }
}
