//! The expert acting through perception: its demonstration replayed, but each interaction
//! sent with the mask perception gives for the class of the expert's target, selected as MOCA
//! does. It measures what perception costs the expert (the interaction-success measure).

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use hearth_api::{
    Action, Agent, AgentFactory, EpisodeInfo, LowAction, Mask, Observation, Privileged, Target,
};
use serde::Serialize;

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

/// One interaction the simulator refused, with what perception had in view when it was sent:
/// where the interaction-success measure loses, interaction by interaction.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FailedInteraction {
    /// The episode's goal statement (episodes run in parallel; this and `step` name the
    /// interaction).
    pub goal: String,
    /// Steps taken before it.
    pub step: usize,
    pub action: String,
    /// The expert's target.
    pub target: String,
    /// The target's class (`unknown`: its type has none).
    pub class: String,
    /// The chosen instance's score (`None`: nothing of the class was found).
    pub chosen_score: Option<f32>,
    #[serde(flatten)]
    pub in_view: InView,
}

/// What the privileged frame says of an interaction's mask and candidates.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct InView {
    /// The target's type (empty: the target is not in the world, as a slice never cut).
    pub target_type: String,
    /// The target's true pixels in the frame.
    pub target_pixels: u64,
    /// Every instance of the class perception found in the frame (for a cut piece, also of
    /// its whole object's class, which selection falls back to).
    pub candidates: Vec<Candidate>,
    /// The chosen mask's pixels.
    pub chosen_pixels: u64,
    /// The chosen mask's pixels on the target.
    pub overlap_pixels: u64,
    /// The type of the object the chosen mask overlaps best by IoU (ALFRED's rule, without
    /// its filter of interactable types), or `None` for an empty mask.
    pub best_iou_type: Option<String>,
}

/// An instance of the target's class in a failed interaction's frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Candidate {
    pub score: f32,
    pub pixels: u64,
    /// Its pixels on the target.
    pub overlap_pixels: u64,
    /// Its centroid, in pixels from the frame's top-left.
    pub centroid: (f32, f32),
}

/// An interaction sent, waiting for the next observation to say whether it succeeded.
struct Sent {
    action: &'static str,
    failure: FailedInteraction,
}

/// Interactions sent and those the simulator carried out, over every agent of a factory, by
/// action and in all; how often perception found nothing of the target's class; and every
/// failed interaction.
#[derive(Debug, Default)]
pub struct InteractionTally {
    by_action: Mutex<BTreeMap<String, (u64, u64)>>,
    missing: AtomicU64,
    failures: Mutex<Vec<FailedInteraction>>,
}

impl InteractionTally {
    fn record(&self, sent: Sent, success: bool) {
        let mut map = self.by_action.lock().expect("tally lock");
        let e = map.entry(sent.action.to_string()).or_default();
        e.0 += 1;
        e.1 += u64::from(success);
        if !success {
            self.failures.lock().expect("tally lock").push(sent.failure);
        }
    }

    /// Every failed interaction, ordered by goal and step (the same for any number of jobs).
    pub fn failures(&self) -> Vec<FailedInteraction> {
        let mut f = self.failures.lock().expect("tally lock").clone();
        f.sort_by(|a, b| (&a.goal, a.step).cmp(&(&b.goal, b.step)));
        f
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
            goal: String::new(),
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
    /// The last action when it was an interaction, whose outcome this observation tells.
    awaiting: Option<Sent>,
    /// The episode's goal statement.
    goal: String,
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
        self.goal = episode.goal.to_string();
    }

    fn act(&mut self, obs: &Observation<'_>) -> Action {
        if let Some(sent) = self.awaiting.take() {
            self.tally.record(sent, obs.last_success);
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
        let chosen = class.and_then(|c| self.selector.select(&instances, c));
        let candidates: Vec<&Instance> = instances
            .iter()
            .filter(|i| Some(i.class) == class || class.and_then(MaskClass::whole) == Some(i.class))
            .collect();
        let chosen_score = chosen.map(|i| i.score);
        let mask = chosen
            .map(|i| i.mask.clone())
            // Nothing of the class in view: an empty mask, which the simulator refuses.
            .unwrap_or_else(|| {
                self.tally.missing.fetch_add(1, Ordering::Relaxed);
                Mask::from_bitmap(&[], p.frame.width, p.frame.height)
            });
        let failure = FailedInteraction {
            goal: self.goal.clone(),
            step: obs.step,
            action: a.action.name().to_string(),
            target: id.to_string(),
            class: class.map_or_else(|| "unknown".into(), |c| c.name().to_string()),
            chosen_score,
            in_view: in_view(&p, id, &mask, &candidates),
        };
        self.awaiting = Some(Sent {
            action: a.action.name(),
            failure,
        });
        a.action.with_target(Target::Mask(mask)).unwrap_or(a.action)
    }
}

/// What the privileged frame says of `mask` and `candidates`: the target's pixels, the mask's,
/// their overlaps, and the type of the object the mask overlaps best by IoU.
fn in_view(
    p: &Privileged<'_>,
    target: &hearth_api::ObjectId,
    mask: &Mask,
    candidates: &[&Instance],
) -> InView {
    let objects = &p.metadata.objects;
    let target = objects.iter().position(|o| &o.id == target);
    // The frame's pixels per object, then the mask's pixels and its pixels on each object.
    let mut area = vec![0u64; objects.len()];
    for i in p.frame.instance.iter().filter_map(|id| id.entity_index()) {
        if let Some(a) = area.get_mut(i) {
            *a += 1;
        }
    }
    let overlaps = |m: &Mask| -> (u64, Vec<u64>) {
        let mut inter = vec![0u64; objects.len()];
        let mut pixels = 0;
        for (&b, id) in m.to_bitmap().iter().zip(&p.frame.instance) {
            if b == 0 {
                continue;
            }
            pixels += 1;
            if let Some(n) = id.entity_index().and_then(|i| inter.get_mut(i)) {
                *n += 1;
            }
        }
        (pixels, inter)
    };
    let on_target = |inter: &[u64]| target.map_or(0, |t| inter[t]);
    let (chosen_pixels, inter) = overlaps(mask);
    let held = p.metadata.held_object.as_ref();
    InView {
        target_type: target.map_or_else(String::new, |t| objects[t].object_type.clone()),
        target_pixels: target.map_or(0, |t| area[t]),
        candidates: candidates
            .iter()
            .map(|i| Candidate {
                score: i.score,
                pixels: i.pixels(),
                overlap_pixels: on_target(&overlaps(&i.mask).1),
                centroid: i.centroid().unwrap_or_default(),
            })
            .collect(),
        chosen_pixels,
        overlap_pixels: on_target(&inter),
        best_iou_type: (0..objects.len())
            .filter(|&i| inter[i] > 0 && Some(&objects[i].id) != held)
            .map(|i| {
                (
                    inter[i] as f64 / (area[i] + chosen_pixels - inter[i]) as f64,
                    i,
                )
            })
            .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)))
            .map(|(_, i)| objects[i].object_type.clone()),
    }
}
