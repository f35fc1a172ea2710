//! The flat agent of the ablations without the navigation–interaction hierarchy (the paper's
//! "w/o NIH" and "OEM only" rows): the flat policy chooses every action of the episode, `<<stop>>`
//! ends it. With the OEM, it reads the target class of the segment it is in; having no
//! hierarchy to say where it is, it moves on to the plan's next interaction subgoal when the
//! interaction that ends the current one succeeds. Interaction targets come from the modular
//! interaction policies' class heads when the folder has them (row c) and from the flat
//! policy's own class head otherwise (row e). Loop escape and obstruction evasion guard it as
//! they guard the master policy.

use std::sync::Arc;

use burn::tensor::{Int, Tensor, TensorData};
use hearth_api::{
    Action, Agent, AgentFactory, EpisodeInfo, Observation, SubgoalKind, Target, Verb,
};

use super::actions::PolicyAction;
use super::agent::{
    McrAgentConfig, McrModels, best, best_class, front_of, index_tensor, panorama, row,
};
use super::features::channels_last;
use super::flat::{FlatMemory, FlatState};
use super::guard::NavigationGuard;
use super::language::LanguageMemory;
use super::losses::allowed;
use super::lstm_cell::CellState;
use super::plan::Segment;
use super::policies::FlatPolicies;
use crate::perception::{Instance, InstanceSelector, MaskClass, MaskSource};

/// The interaction that completes a subgoal of `kind` (heating, cooling and cleaning end by
/// taking the object back out; ALFRED's and Hearth's experts close a door after some, which
/// the flat policy does with the next target in view).
pub fn ending_verb(kind: SubgoalKind) -> Option<Verb> {
    Some(match kind {
        SubgoalKind::GotoLocation => return None,
        SubgoalKind::PutObject => Verb::PutObject,
        SubgoalKind::SliceObject => Verb::SliceObject,
        SubgoalKind::ToggleObject => Verb::ToggleObjectOn,
        _ => Verb::PickupObject,
    })
}

/// Makes [`FlatAgent`]s over shared models.
pub struct FlatFactory {
    models: Arc<McrModels<FlatPolicies>>,
    config: McrAgentConfig,
    name: String,
}

impl FlatFactory {
    pub fn new(models: McrModels<FlatPolicies>, config: McrAgentConfig) -> FlatFactory {
        let p = &models.policies;
        let mut name = p.name().to_string();
        if let MaskSource::Oracle = models.masks {
            name.push_str("+oracle-masks");
        }
        if config.loop_window == 0 {
            name.push_str("-lem");
        }
        FlatFactory {
            models: Arc::new(models),
            config,
            name,
        }
    }
}

impl AgentFactory for FlatFactory {
    fn name(&self) -> &str {
        &self.name
    }

    fn make(&self) -> Box<dyn Agent> {
        Box::new(FlatAgent::new(
            self.models.clone(),
            self.config.clone(),
            self.name.clone(),
        ))
    }
}

/// The modular interaction policy naming the targets of one subgoal.
struct ClassRun {
    subgoal: usize,
    memory: LanguageMemory,
    state: CellState,
    previous: PolicyAction,
}

/// The flat agent (see the module).
pub struct FlatAgent {
    models: Arc<McrModels<FlatPolicies>>,
    config: McrAgentConfig,
    name: String,
    kinds: Vec<SubgoalKind>,
    instructions: Vec<String>,
    plan: Vec<Segment>,
    /// The OEM's class per segment.
    objects: Vec<MaskClass>,
    /// The plan's interaction subgoal the agent is at (the plan's length when past the last).
    subgoal: usize,
    memory: Option<FlatMemory>,
    state: Option<FlatState>,
    previous: PolicyAction,
    class_run: Option<ClassRun>,
    selector: InstanceSelector,
    fails: usize,
    /// The interaction sent last, whose outcome this observation tells.
    awaiting: Option<Verb>,
    guard: NavigationGuard,
    seen: Option<Vec<Instance>>,
}

impl FlatAgent {
    fn new(
        models: Arc<McrModels<FlatPolicies>>,
        config: McrAgentConfig,
        name: String,
    ) -> FlatAgent {
        FlatAgent {
            guard: NavigationGuard::new(&config),
            models,
            config,
            name,
            kinds: Vec::new(),
            instructions: Vec::new(),
            plan: Vec::new(),
            objects: Vec::new(),
            subgoal: 0,
            memory: None,
            state: None,
            previous: PolicyAction::Start,
            class_run: None,
            selector: InstanceSelector::new(),
            fails: 0,
            awaiting: None,
            seen: None,
        }
    }

    /// The PCC's subgoals, the OEM's class per segment (when the policy reads it) and the
    /// flat policy's language: the step-by-step instructions joined.
    fn read(&mut self, instructions: &[String]) {
        self.instructions = instructions.to_vec();
        (self.kinds, self.plan, self.objects) = self
            .models
            .read_plan(instructions, self.models.policies.reads_object());
        let p = &self.models.policies.flat;
        self.memory = Some(p.model.read(
            &[p.tokens(&instructions.join(" "))],
            &self.models.policies.device,
        ));
    }

    /// The first interaction subgoal of the plan at or after `j`.
    fn interaction_from(&self, j: usize) -> usize {
        (j..self.kinds.len())
            .find(|&k| ending_verb(self.kinds[k]).is_some())
            .unwrap_or(self.kinds.len())
    }

    /// The OEM's class for where the agent is: the segment of its current subgoal.
    fn target(&self) -> Option<MaskClass> {
        self.models.policies.reads_object().then(|| {
            let k = self
                .plan
                .iter()
                .position(|s| s.subgoals.contains(&self.subgoal))
                .unwrap_or(self.plan.len().saturating_sub(1));
            self.objects
                .get(k)
                .copied()
                .unwrap_or(MaskClass::BACKGROUND)
        })
    }

    /// An interaction `verb` succeeded: the subgoal it ends is done.
    fn succeeded(&mut self, verb: Verb) {
        if self.kinds.get(self.subgoal).and_then(|&k| ending_verb(k)) == Some(verb) {
            self.subgoal = self.interaction_from(self.subgoal + 1);
            self.selector.new_subgoal();
            self.class_run = None;
        }
    }

    /// The views the flat policy reads, channels last: all five, or the front.
    fn features(&self, obs: &Observation<'_>) -> Option<Vec<f32>> {
        let (channels, side) = self.models.encoder.shape();
        let n = side * side;
        if self.models.policies.egocentric() {
            let raw = self.models.encoder.encode(&[obs.rgb]).ok()?;
            return Some(channels_last(&raw, 1, channels, n));
        }
        let views = panorama(obs.rgb, obs.surround)?;
        let raw = self.models.encoder.encode(&views).ok()?;
        Some(channels_last(&raw, 5, channels, n))
    }

    fn front<'a>(&self, cells: &'a [f32]) -> &'a [f32] {
        if self.models.policies.egocentric() {
            return cells;
        }
        let (channels, n) = self.models.policies.flat.shape;
        front_of(cells, n, channels)
    }

    fn instances(&mut self, obs: &Observation<'_>) -> Vec<Instance> {
        let masks = &self.models.masks;
        self.seen
            .get_or_insert_with(|| masks.instances(obs))
            .clone()
    }

    /// The target class of an interaction `verb`: the current subgoal's modular interaction
    /// policy's class head where there is one, else the flat policy's own.
    fn class_for(&mut self, verb: Verb, own: &[f32], front: &[f32]) -> MaskClass {
        let kind = self.kinds.get(self.subgoal).copied();
        let device = self.models.policies.device.clone();
        let models = self.models.clone();
        let modular = kind.and_then(|k| models.policies.interaction(k));
        let logits = match modular {
            Some(p) => {
                if self
                    .class_run
                    .as_ref()
                    .is_none_or(|r| r.subgoal != self.subgoal)
                {
                    let text = self
                        .instructions
                        .get(self.subgoal)
                        .cloned()
                        .unwrap_or_default();
                    self.class_run = Some(ClassRun {
                        subgoal: self.subgoal,
                        memory: p.model.core.read(&[p.tokens(&text)], &device),
                        state: p.model.core.start(1, &device),
                        previous: PolicyAction::Start,
                    });
                }
                let run = self.class_run.as_mut().expect("begun");
                let (channels, n) = p.shape;
                let x = Tensor::<3>::from_data(
                    TensorData::new(front.to_vec(), [1, n, channels]),
                    &device,
                );
                let state = std::mem::replace(&mut run.state, p.model.core.start(1, &device));
                let out = p
                    .model
                    .step(&run.memory, state, x, index_tensor(run.previous, &device));
                run.state = out.state;
                run.previous = PolicyAction::Interact(verb);
                row(out.class_logits)
            }
            None => own.to_vec(),
        };
        best_class(&logits)
    }

    /// The flat policy's next action from this step's features.
    fn decide(&mut self, obs: &Observation<'_>, cells: &[f32]) -> Action {
        let models = self.models.clone();
        let p = &models.policies.flat;
        let device = &models.policies.device;
        let (channels, n) = p.shape;
        let views = cells.len() / (n * channels);
        let state = self
            .state
            .take()
            .unwrap_or_else(|| p.model.start(1, device));
        let x = Tensor::<3>::from_data(
            TensorData::new(cells.to_vec(), [1, views * n, channels]),
            device,
        );
        let object = self.target().map(|c| {
            Tensor::<1, Int>::from_data(TensorData::new(vec![c.index() as i64], [1]), device)
        });
        let memory = self.memory.as_ref().expect("an episode is begun");
        let out = p.model.step(
            memory,
            state,
            x,
            index_tensor(self.previous, device),
            object,
        );
        self.state = Some(out.state);
        let logits = row(out.logits);
        let front = self.front(cells).to_vec();
        let evaded = self.guard.blocked(&front, obs.last_success);
        let blocked = move |a: PolicyAction| !allowed(false, a) || evaded(a);
        let mut choice = best(&logits, &blocked);
        choice = self.guard.escape(cells, choice, PolicyAction::Stop);
        if let PolicyAction::Interact(verb) = choice {
            let class = self.class_for(verb, &row(out.class_logits), &front);
            let instances = self.instances(obs);
            if let Some(mask) = self
                .selector
                .select(&instances, class)
                .map(|i| i.mask.clone())
            {
                self.guard.acted(choice);
                self.previous = choice;
                self.awaiting = Some(verb);
                return choice
                    .to_action(Target::Mask(mask))
                    .expect("an interaction");
            }
            // Nothing of the class in view: a failed interaction; navigate instead.
            self.fails += 1;
            choice = best(&logits, &|a| blocked(a) || !a.is_navigation());
        }
        self.guard.acted(choice);
        self.previous = choice;
        choice
            .to_action(Target::ObjectId(String::new()))
            .unwrap_or(Action::Done)
    }
}

impl Agent for FlatAgent {
    fn name(&self) -> &str {
        &self.name
    }

    /// Only oracle perception needs the ground truth.
    fn privileged(&self) -> bool {
        matches!(self.models.masks, MaskSource::Oracle)
    }

    fn wants_surround(&self) -> bool {
        !self.models.policies.egocentric()
    }

    fn reset(&mut self, episode: &EpisodeInfo<'_>) {
        let (models, config, name) = (self.models.clone(), self.config.clone(), self.name.clone());
        *self = FlatAgent::new(models, config, name);
        self.read(episode.instructions);
        // Per-subgoal evaluation: take over at the expert's subgoal.
        self.subgoal = self.interaction_from(episode.start_subgoal);
    }

    fn act(&mut self, obs: &Observation<'_>) -> Action {
        if let Some(verb) = self.awaiting.take() {
            if obs.last_success {
                self.succeeded(verb);
            } else {
                self.fails += 1;
            }
        }
        self.guard.record(obs.last_success);
        if self.fails >= self.config.max_fails {
            return Action::Done;
        }
        self.seen = None;
        let Some(cells) = self.features(obs) else {
            return Action::Done;
        };
        let action = self.decide(obs, &cells);
        let front = self.front(&cells).to_vec();
        self.guard.sent(&action, &front);
        action
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_interaction_subgoal_ends_with_one_verb() {
        assert_eq!(ending_verb(SubgoalKind::GotoLocation), None);
        assert_eq!(
            ending_verb(SubgoalKind::HeatObject),
            Some(Verb::PickupObject)
        );
        assert_eq!(
            ending_verb(SubgoalKind::ToggleObject),
            Some(Verb::ToggleObjectOn)
        );
        for &k in SubgoalKind::interactions() {
            assert!(ending_verb(k).is_some(), "{k:?}");
        }
    }
}
