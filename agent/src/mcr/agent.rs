//! MCR-Agent closed-loop, as its evaluation loop runs: the PCC predicts the subgoals from the
//! step-by-step instructions and the OEM each navigation segment's target class; the master
//! policy navigates over the five views until `Manipulate`; the interaction policies of the
//! segment's subgoals then act in turn, their classes turned into masks by perception and
//! MOCA's instance selection; a failed interaction hands back to navigation; loop escape and
//! obstruction evasion guard the navigation.

use std::sync::Arc;

use burn::tensor::{Int, Tensor, TensorData};
use hearth_api::{
    Action, Agent, AgentFactory, EpisodeInfo, Observation, RgbView, SubgoalKind, Target,
};

use super::actions::PolicyAction;
use super::dagger::LearnerMode;
use super::features::{FRONT_VIEW, channels_last};
use super::guard::NavigationGuard;
use super::language::LanguageMemory;
use super::losses::allowed;
use super::lstm_cell::CellState;
use super::plan::{Segment, segments, subtask_text};
use super::policies::McrPolicies;
use crate::perception::{FeatureEncoder, FramePerception, InstanceSelector, MaskClass, MaskSource};
use crate::training::LanguageModel;

/// The switches of MCR-Agent's evaluation (the ablations turn them off).
#[derive(Clone, Debug)]
pub struct McrAgentConfig {
    /// Loop escape module on, with this window (MCR-Agent: 10); 0 turns it off.
    pub loop_window: usize,
    /// Obstruction evasion: after a navigation step that changed nothing, take the next-best
    /// action instead of repeating it.
    pub obstruction_evasion: bool,
    /// Interaction failures after which the agent gives up (ALFRED: 10).
    pub max_fails: usize,
    /// Steps an interaction policy may take in one subgoal before it is stopped.
    pub max_interaction_steps: usize,
    /// Steps after a failed or refused manipulation during which `Manipulate` is masked
    /// (MCR-Agent: 3).
    pub manipulate_cooldown: usize,
    /// Hand over only when perception sees the OEM's target in the frame (MCR-Agent's rule);
    /// off, `Manipulate` always hands over.
    pub handover_check: bool,
    /// With obstruction evasion, also remember the front views a MoveAhead failed from and
    /// never step ahead from one of them again (Hearth's addition: the paper's evasion forgets
    /// a blocked step once the agent has turned, so turning away and back retries it).
    pub remember_blocked: bool,
    /// Seed of the loop escape's choices.
    pub seed: u64,
}

impl Default for McrAgentConfig {
    fn default() -> Self {
        McrAgentConfig {
            loop_window: 10,
            obstruction_evasion: true,
            max_fails: 10,
            max_interaction_steps: 20,
            manipulate_cooldown: 3,
            handover_check: true,
            remember_blocked: false,
            seed: 0,
        }
    }
}

/// What every MCR agent of a factory shares: the networks (the flat agent of the ablations
/// holds [`super::FlatPolicies`] instead of the hierarchy's policies).
pub struct McrModels<P = McrPolicies> {
    pub policies: P,
    pub encoder: FeatureEncoder,
    pub masks: MaskSource,
    pub pcc: LanguageModel,
    pub oem: LanguageModel,
}

impl<P> McrModels<P> {
    /// What the language modules read from the step-by-step instructions: the PCC's subgoal
    /// per instruction (a class that is no subgoal type reads as navigation), the plan's
    /// segments, and, when `objects`, the OEM's class per segment (else none).
    pub fn read_plan(
        &self,
        instructions: &[String],
        objects: bool,
    ) -> (Vec<SubgoalKind>, Vec<Segment>, Vec<MaskClass>) {
        let kinds: Vec<SubgoalKind> = self
            .pcc
            .predict(instructions)
            .iter()
            .map(|n| SubgoalKind::from_name(n).unwrap_or(SubgoalKind::GotoLocation))
            .collect();
        let plan = segments(&kinds);
        let texts: Vec<String> = plan.iter().map(|s| subtask_text(instructions, s)).collect();
        let classes = if texts.is_empty() || !objects {
            Vec::new()
        } else {
            self.oem
                .predict(&texts)
                .iter()
                .map(|c| MaskClass::from_name(c).unwrap_or(MaskClass::BACKGROUND))
                .collect()
        };
        (kinds, plan, classes)
    }
}

/// Makes [`McrAgent`]s over shared models.
pub struct McrFactory {
    models: Arc<McrModels>,
    config: McrAgentConfig,
    name: String,
}

impl McrFactory {
    pub fn new(models: McrModels, config: McrAgentConfig) -> McrFactory {
        let mut name = "mcr".to_string();
        if let MaskSource::Oracle = models.masks {
            name.push_str("+oracle-masks");
        }
        if !models.policies.reads_object() {
            name.push_str("-wo-oem");
        }
        if models.policies.shared.is_some() {
            name.push_str("-wo-mip");
        }
        if config.loop_window == 0 {
            name.push_str("-lem");
        }
        if !config.handover_check {
            name.push_str("-unchecked");
        }
        McrFactory {
            models: Arc::new(models),
            config,
            name,
        }
    }

    /// A new agent, as [`AgentFactory::make`] gives it but of its own type (for callers that
    /// read its [`McrAgent::mode`] and [`McrAgent::last_views`], as DAgger's rollouts do).
    pub fn agent(&self) -> McrAgent {
        McrAgent::new(self.models.clone(), self.config.clone(), self.name.clone())
    }
}

impl AgentFactory for McrFactory {
    fn name(&self) -> &str {
        &self.name
    }

    fn make(&self) -> Box<dyn Agent> {
        Box::new(McrAgent::new(
            self.models.clone(),
            self.config.clone(),
            self.name.clone(),
        ))
    }
}

/// The interaction policy running one subgoal.
struct Interacting {
    subgoal: usize,
    memory: LanguageMemory,
    state: CellState,
    previous: PolicyAction,
    steps: usize,
}

/// MCR-Agent (see the module).
pub struct McrAgent {
    models: Arc<McrModels>,
    config: McrAgentConfig,
    name: String,
    kinds: Vec<SubgoalKind>,
    instructions: Vec<String>,
    plan: Vec<Segment>,
    /// The OEM's class per segment.
    objects: Vec<MaskClass>,
    segment: usize,
    /// The segment's first interaction subgoal not yet done: where a hand-over starts (after a
    /// failure too, so finished subgoals are not redone).
    next_interaction: usize,
    nav_memory: Option<LanguageMemory>,
    nav_state: Option<CellState>,
    nav_previous: PolicyAction,
    interacting: Option<Interacting>,
    selector: InstanceSelector,
    fails: usize,
    cooldown: usize,
    guard: NavigationGuard,
    /// Whether the last action was an interaction whose outcome this observation tells.
    awaiting: bool,
    /// Perception of this observation's frame, each part found once per step when first
    /// needed (the hand-over check and the interaction that follows read the same frame).
    perceived: FramePerception,
    /// The last observation's five views' features, channels last (what DAgger's rollouts
    /// record).
    views: Option<Vec<f32>>,
    /// The mode its last action was decided in.
    decided: LearnerMode,
}

impl McrAgent {
    fn new(models: Arc<McrModels>, config: McrAgentConfig, name: String) -> McrAgent {
        McrAgent {
            guard: NavigationGuard::new(&config),
            models,
            config,
            name,
            kinds: Vec::new(),
            instructions: Vec::new(),
            plan: Vec::new(),
            objects: Vec::new(),
            segment: 0,
            next_interaction: 0,
            nav_memory: None,
            nav_state: None,
            nav_previous: PolicyAction::Start,
            interacting: None,
            selector: InstanceSelector::new(),
            fails: 0,
            cooldown: 0,
            awaiting: false,
            perceived: FramePerception::default(),
            views: None,
            decided: LearnerMode::Other,
        }
    }

    /// What the agent is doing now, before its next action: navigating a segment, running an
    /// interaction policy, or neither.
    pub fn mode(&self) -> LearnerMode {
        if let Some(run) = &self.interacting {
            return LearnerMode::Interacting {
                subgoal: run.subgoal,
            };
        }
        match self.plan.get(self.segment) {
            Some(s) if s.navigate && self.fails < self.config.max_fails => {
                LearnerMode::Navigating {
                    segment: self.segment,
                }
            }
            _ => LearnerMode::Other,
        }
    }

    /// The mode its last action was decided in: the policy that chose first (a hand-over
    /// step was decided navigating).
    pub fn last_mode(&self) -> LearnerMode {
        self.decided
    }

    /// The five views' features (left, up, front, down, right; channels last, `[5 × cells,
    /// channels]`) of the last observation it acted on, and their (channels, cells).
    pub fn last_views(&self) -> Option<(&[f32], (usize, usize))> {
        let (channels, side) = self.models.encoder.shape();
        self.views.as_deref().map(|v| (v, (channels, side * side)))
    }

    /// The subgoals the PCC reads from the instructions, one per instruction (a class that is
    /// no subgoal type reads as navigation), and the OEM's class per segment.
    fn predicted_plan(&mut self, instructions: &[String]) {
        self.instructions = instructions.to_vec();
        (self.kinds, self.plan, self.objects) = self
            .models
            .read_plan(instructions, self.models.policies.reads_object());
    }

    /// Starts navigating segment `k` afresh, as the master policy was trained: zero state,
    /// no previous action, the segment's subtask language.
    fn begin_segment(&mut self, k: usize) {
        self.segment = k;
        self.next_interaction = self.plan.get(k).map_or(0, |s| s.interactions().start);
        self.interacting = None;
        self.nav_state = None;
        self.nav_previous = PolicyAction::Start;
        self.nav_memory = self.plan.get(k).map(|s| {
            let p = &self.models.policies.master;
            let text = subtask_text(&self.instructions, s);
            p.model
                .core
                .read(&[p.tokens(&text)], &self.models.policies.device)
        });
    }

    /// Starts the interaction policy of subgoal `j`.
    fn begin_interaction(&mut self, j: usize) -> Option<()> {
        let p = self.models.policies.interaction(*self.kinds.get(j)?)?;
        let memory = p.model.core.read(
            &[p.tokens(&self.instructions[j])],
            &self.models.policies.device,
        );
        self.selector.new_subgoal();
        self.interacting = Some(Interacting {
            subgoal: j,
            memory,
            state: p.model.core.start(1, &self.models.policies.device),
            previous: PolicyAction::Start,
            steps: 0,
        });
        Some(())
    }

    /// Starts subgoal `j`'s interaction policy; without one (the policies' folder lacks it),
    /// the hand-over fails. Whether it started.
    fn begin_or_fail(&mut self, j: usize) -> bool {
        let started = self.begin_interaction(j).is_some();
        if !started {
            self.fail();
        }
        started
    }

    /// A failed interaction: back to navigating the same segment.
    fn fail(&mut self) {
        self.fails += 1;
        self.interacting = None;
        self.cooldown = self.config.manipulate_cooldown;
    }

    /// The five views' features (left, up, front, down, right), channels last.
    fn features(&self, obs: &Observation<'_>) -> Option<Vec<f32>> {
        let views = panorama(obs.rgb, obs.surround)?;
        let raw = self.models.encoder.encode(&views).ok()?;
        let (channels, side) = self.models.encoder.shape();
        Some(channels_last(&raw, 5, channels, side * side))
    }

    /// The OEM's class for the segment being navigated (the background when it named none);
    /// `None` when the master policy reads no object (the ablation without the OEM).
    fn target(&self) -> Option<MaskClass> {
        self.models.policies.reads_object().then(|| {
            self.objects
                .get(self.segment)
                .copied()
                .unwrap_or(MaskClass::BACKGROUND)
        })
    }

    /// The master policy's next action, or the hand-over.
    fn navigate(&mut self, obs: &Observation<'_>, cells: &[f32]) -> PolicyAction {
        let p = &self.models.policies.master;
        let device = &self.models.policies.device;
        let (channels, n) = p.shape;
        let state = self
            .nav_state
            .take()
            .unwrap_or_else(|| p.model.core.start(1, device));
        let memory = self.nav_memory.as_ref().expect("a segment is begun");
        let x = Tensor::<3>::from_data(
            TensorData::new(cells.to_vec(), [1, 5 * n, channels]),
            device,
        );
        let object = self.target().map(|c| {
            Tensor::<1, Int>::from_data(TensorData::new(vec![c.index() as i64], [1]), device)
        });
        let out = p.model.step(
            memory,
            state,
            x,
            index_tensor(self.nav_previous, device),
            object,
        );
        self.nav_state = Some(out.state);
        let logits = row(out.logits);
        let cooling = self.cooldown > 0;
        let evaded = self
            .guard
            .blocked(front_of(cells, n, channels), obs.last_success);
        let blocked = move |a: PolicyAction| {
            !allowed(true, a) || (a == PolicyAction::Manipulate && cooling) || evaded(a)
        };
        let mut choice = best(&logits, &blocked);
        choice = self.guard.escape(cells, choice, PolicyAction::Manipulate);
        self.guard.acted(choice);
        if choice == PolicyAction::Manipulate
            && self.config.handover_check
            && self.models.policies.reads_object()
        {
            // MCR-Agent hands over only when perception sees the OEM's target (without the OEM
            // there is no target to look for).
            let target = self.target();
            let masks = &self.models.masks;
            let seen = target.is_some_and(|c| self.perceived.sees(masks, obs, c));
            if !seen {
                self.cooldown = self.config.manipulate_cooldown;
                choice = best(&logits, &|a| blocked(a) || a == PolicyAction::Manipulate);
            }
        }
        self.nav_previous = choice;
        choice
    }

    /// The interaction policy's next step: an action with its target class, or `<<stop>>`.
    fn interact(&mut self, cells: &[f32]) -> (PolicyAction, MaskClass) {
        let run = self.interacting.as_mut().expect("interacting");
        let p = self
            .models
            .policies
            .interaction(self.kinds[run.subgoal])
            .expect("an interaction subgoal");
        let device = &self.models.policies.device;
        let (channels, n) = p.shape;
        let front = front_of(cells, n, channels).to_vec();
        let x = Tensor::<3>::from_data(TensorData::new(front, [1, n, channels]), device);
        let state = std::mem::replace(&mut run.state, p.model.core.start(1, device));
        let out = p
            .model
            .step(&run.memory, state, x, index_tensor(run.previous, device));
        run.state = out.state;
        run.steps += 1;
        let logits = row(out.logits);
        let mut choice = best(&logits, &|a| !allowed(false, a));
        if run.steps > self.config.max_interaction_steps {
            choice = PolicyAction::Stop;
        }
        run.previous = choice;
        (choice, best_class(&row(out.class_logits)))
    }

    /// The next action of the episode from this observation.
    fn decide(&mut self, obs: &Observation<'_>, cells: &[f32]) -> Action {
        // Each pass either returns an action or moves the plan on (a finished subgoal, a
        // hand-over); a plan has finitely many subgoals, so the loop ends.
        for _ in 0..=2 * self.kinds.len() + 2 {
            if self.segment >= self.plan.len() {
                return Action::Done;
            }
            if let Some(run) = &self.interacting {
                let j = run.subgoal;
                let (choice, class) = self.interact(cells);
                match choice {
                    PolicyAction::Stop => {
                        let next = j + 1;
                        self.next_interaction = next;
                        if next < self.plan[self.segment].interactions().end {
                            self.begin_or_fail(next);
                        } else {
                            self.begin_segment(self.segment + 1);
                        }
                        continue;
                    }
                    PolicyAction::Interact(_) => {
                        let instances = self.perceived.instances(&self.models.masks, obs);
                        let Some(mask) = self
                            .selector
                            .select(instances, class)
                            .map(|i| i.mask.clone())
                        else {
                            self.fail();
                            continue;
                        };
                        self.awaiting = true;
                        return choice
                            .to_action(Target::Mask(mask))
                            .expect("an interaction");
                    }
                    nav => {
                        return nav
                            .to_action(Target::ObjectId(String::new()))
                            .expect("navigation");
                    }
                }
            }
            let seg = self.plan[self.segment].clone();
            if !seg.navigate {
                let first = self.next_interaction.max(seg.interactions().start);
                if !self.begin_or_fail(first) {
                    // Nothing to act with here: move on rather than fail forever.
                    self.begin_segment(self.segment + 1);
                }
                continue;
            }
            if self.cooldown > 0 {
                self.cooldown -= 1;
            }
            match self.navigate(obs, cells) {
                PolicyAction::Manipulate => {
                    let first = self.next_interaction.max(seg.interactions().start);
                    if first < seg.subgoals.end {
                        self.begin_or_fail(first);
                    } else {
                        self.begin_segment(self.segment + 1);
                    }
                }
                nav => {
                    return nav
                        .to_action(Target::ObjectId(String::new()))
                        .expect("navigation");
                }
            }
        }
        Action::Done
    }
}

impl Agent for McrAgent {
    fn name(&self) -> &str {
        &self.name
    }

    /// Only oracle perception needs the ground truth.
    fn privileged(&self) -> bool {
        matches!(self.models.masks, MaskSource::Oracle)
    }

    fn wants_surround(&self) -> bool {
        true
    }

    fn reset(&mut self, episode: &EpisodeInfo<'_>) {
        let (models, config, name) = (self.models.clone(), self.config.clone(), self.name.clone());
        *self = McrAgent::new(models, config, name);
        self.predicted_plan(episode.instructions);
        // Per-subgoal evaluation: the expert led up to subgoal `start_subgoal`; take over in
        // its segment, at that interaction when it is one.
        let j = episode.start_subgoal;
        let k = self
            .plan
            .iter()
            .position(|s| s.subgoals.contains(&j))
            .unwrap_or(if j == 0 { 0 } else { self.plan.len() });
        self.begin_segment(k);
        if self
            .plan
            .get(k)
            .is_some_and(|s| s.interactions().contains(&j))
        {
            self.begin_interaction(j);
        }
    }

    fn act(&mut self, obs: &Observation<'_>) -> Action {
        if std::mem::take(&mut self.awaiting) && !obs.last_success {
            self.fail();
        }
        self.guard.record(obs.last_success);
        if self.fails >= self.config.max_fails {
            return Action::Done;
        }
        self.perceived = FramePerception::default();
        let Some(cells) = self.features(obs) else {
            return Action::Done;
        };
        self.decided = self.mode();
        let action = self.decide(obs, &cells);
        let (channels, n) = self.models.policies.master.shape;
        self.guard.sent(&action, front_of(&cells, n, channels));
        self.views = Some(cells);
        action
    }
}

/// The five views in MCR-Agent's order (left, up, front, down, right) from a front view and
/// the surround views in the order observations and `Env::surround_views` give them (left,
/// right, up, down); `None` without all four or without the front.
pub fn panorama<'a>(front: RgbView<'a>, surround: &[RgbView<'a>]) -> Option<[RgbView<'a>; 5]> {
    let s = surround;
    (s.len() == 4 && !front.is_empty()).then(|| [s[0], s[2], front, s[3], s[1]])
}

/// The front view's cells of five views' channels-last features.
pub(super) fn front_of(cells: &[f32], n: usize, channels: usize) -> &[f32] {
    &cells[FRONT_VIEW * n * channels..(FRONT_VIEW + 1) * n * channels]
}

pub(super) fn index_tensor(a: PolicyAction, device: &burn::tensor::Device) -> Tensor<1, Int> {
    Tensor::from_data(TensorData::new(vec![a.index() as i64], [1]), device)
}

pub(super) fn row(t: Tensor<2>) -> Vec<f32> {
    t.into_data()
        .convert::<f32>()
        .try_into_vec::<f32>()
        .expect("f32 logits")
}

/// The highest-scoring class other than the background (the background when there is none).
pub(super) fn best_class(logits: &[f32]) -> MaskClass {
    (1..logits.len())
        .max_by(|&a, &b| logits[a].total_cmp(&logits[b]))
        .and_then(MaskClass::from_index)
        .unwrap_or(MaskClass::BACKGROUND)
}

/// The highest-scoring entry not `blocked` (Stop if all are).
pub(super) fn best(logits: &[f32], blocked: &dyn Fn(PolicyAction) -> bool) -> PolicyAction {
    (0..logits.len())
        .map(PolicyAction::from_index)
        .filter(|&a| !blocked(a))
        .max_by(|a, b| logits[a.index()].total_cmp(&logits[b.index()]))
        .unwrap_or(PolicyAction::Stop)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::examples::Module as LangModule;
    use crate::mcr::McrTrainConfig;
    use crate::mcr::config::PolicySizes;
    use crate::mcr::interaction::InteractionPolicyConfig;
    use crate::mcr::master::MasterPolicyConfig;
    use crate::mcr::module::PolicyModule;
    use crate::mcr::policies::LoadedPolicy;
    use crate::perception::MaskPredictor;
    use crate::tokenizer::Tokenizer;
    use burn::tensor::Device;
    use std::path::Path;

    /// The shipped encoder, mask model, PCC and OEM with tiny untrained policies.
    fn models() -> Arc<McrModels> {
        let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/models");
        let device = Device::flex();
        device.seed(3);
        let sizes = PolicySizes {
            embed_dim: 8,
            lang_hidden: 8,
            hidden: 16,
            action_dim: 8,
            object_dim: 8,
            ..PolicySizes::default()
        };
        let tokenizer = Tokenizer::build(["walk to the counter pick up the mug"], 1);
        let core = |m| sizes.core(m, tokenizer.len(), 64, 49);
        let config = |m| McrTrainConfig {
            sizes: sizes.clone(),
            ..McrTrainConfig::for_module(m)
        };
        let master = LoadedPolicy {
            model: MasterPolicyConfig::new(core(PolicyModule::Nav)).init(&device),
            tokenizer: tokenizer.clone(),
            config: config(PolicyModule::Nav),
            shape: (64, 49),
        };
        let interactions = SubgoalKind::interactions()
            .iter()
            .map(|&k| {
                let m = PolicyModule::of_kind(k);
                Some(LoadedPolicy {
                    model: InteractionPolicyConfig::new(core(m)).init(&device),
                    tokenizer: tokenizer.clone(),
                    config: config(m),
                    shape: (64, 49),
                })
            })
            .collect();
        Arc::new(McrModels {
            policies: McrPolicies {
                master,
                interactions,
                shared: None,
                device,
            },
            encoder: FeatureEncoder::load(&assets.join("encoder")).unwrap(),
            masks: MaskSource::Model(Arc::new(
                MaskPredictor::load(&assets.join("masks")).unwrap(),
            )),
            pcc: LanguageModel::bundled(LangModule::Pcc).unwrap(),
            oem: LanguageModel::bundled(LangModule::Oem).unwrap(),
        })
    }

    fn episode(agent: &mut McrAgent, instructions: &[String]) {
        agent.reset(&EpisodeInfo {
            goal: "Put a mug away.",
            instructions,
            demonstration: None,
            start_action: 0,
            start_subgoal: 0,
        });
    }

    /// A grey 300 × 300 view.
    fn grey() -> Vec<u8> {
        vec![128; 300 * 300 * 3]
    }

    fn observe<'a>(
        step: usize,
        last_success: bool,
        pixels: &'a [u8],
        around: &'a [RgbView<'a>],
    ) -> Observation<'a> {
        Observation {
            step,
            last_success,
            rgb: RgbView {
                width: 300,
                height: 300,
                data: pixels,
            },
            surround: around,
            privileged: None,
        }
    }

    #[test]
    fn a_failed_interaction_hands_control_back_to_navigation() {
        let mut agent = McrAgent::new(models(), McrAgentConfig::default(), "mcr".into());
        let instructions = vec![
            "Walk to the counter.".to_string(),
            "Pick up the mug.".to_string(),
        ];
        episode(&mut agent, &instructions);
        assert_eq!(
            agent.kinds,
            [SubgoalKind::GotoLocation, SubgoalKind::PickupObject]
        );
        // The pickup policy sent an interaction, and the simulator refused it.
        agent.begin_interaction(1).unwrap();
        agent.awaiting = true;
        let pixels = grey();
        let view = RgbView {
            width: 300,
            height: 300,
            data: &pixels,
        };
        let around = [view; 4];
        let action = agent.act(&observe(5, false, &pixels, &around));
        assert!(
            agent.interacting.is_none(),
            "still interacting after the failure"
        );
        assert_eq!(agent.fails, 1);
        let p = PolicyAction::of_action(&action);
        assert!(
            p.is_some_and(PolicyAction::is_navigation),
            "{action:?} is not navigation"
        );
        // The next hand-over resumes the pickup (not yet done), not the segment's start.
        assert_eq!(agent.next_interaction, 1);
    }

    #[test]
    fn loop_escape_breaks_a_loop_of_identical_views() {
        let models = models();
        let config = McrAgentConfig {
            obstruction_evasion: false,
            ..McrAgentConfig::default()
        };
        let instructions = vec![
            "Walk to the counter.".to_string(),
            "Pick up the mug.".to_string(),
        ];
        let pixels = grey();
        let view = RgbView {
            width: 300,
            height: 300,
            data: &pixels,
        };
        let around = [view; 4];
        let run = |window: usize| {
            let mut agent = McrAgent::new(
                models.clone(),
                McrAgentConfig {
                    loop_window: window,
                    ..config.clone()
                },
                "mcr".into(),
            );
            episode(&mut agent, &instructions);
            // The room never changes: every step sees the same views.
            (0..40)
                .map(|t| agent.act(&observe(t, true, &pixels, &around)))
                .collect::<Vec<_>>()
        };
        let (with, without) = (run(10), run(0));
        assert_eq!(
            with[..19],
            without[..19],
            "no loop can be seen before 20 views"
        );
        assert_ne!(with, without, "the loop escape never acted");
    }
}
