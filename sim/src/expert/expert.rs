//! The expert: carries out a task in a live environment and records what it did.
//!
//! It plans the subgoals ALFRED's planner would (go to the object, pick it up, go to the
//! microwave, heat it, ...) and expands each into low-level actions: a shortest path on the
//! reachable grid to a pose from which the next interaction works (see [`find_view`]), then the
//! interaction with a mask cut from the instance buffer of the frame the agent sees. It acts
//! only through [`Env::step`], as a learned agent does; every action must succeed.

use serde::{Deserialize, Serialize};

use super::{Demonstration, LowAction, Subgoal, SubgoalContext, SubgoalKind, find_view};
use crate::action::{Action, Target, Verb};
use crate::catalogue::{Placement, TypeSource};
use crate::env::Env;
use crate::error::SimError;
use crate::task::{TaskParams, TaskType, evaluate};

/// Settings of the expert.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExpertConfig {
    /// Candidate poses rendered per approach before giving up on an instance. Default: 24.
    pub max_probes: usize,
    /// Target pixels that make a view good enough to stop looking. Default: 60.
    pub preferred_pixels: u32,
    /// Instances of a type tried per approach, nearest first. Default: 4.
    pub max_instances: usize,
    /// Most low-level actions in a demonstration (ALFRED's limit is 1000). Default: 900.
    pub max_actions: usize,
}

impl Default for ExpertConfig {
    fn default() -> Self {
        ExpertConfig {
            max_probes: 24,
            preferred_pixels: 60,
            max_instances: 4,
            max_actions: 900,
        }
    }
}

/// Solves `task` from the environment's current state, stepping it. Fails (and the task should
/// not be emitted) when some interaction has no pose that works or the goal is not met at the
/// end. Needs rendering on (the masks come from the instance buffer).
pub fn solve(
    env: &mut Env,
    task: &TaskParams,
    config: &ExpertConfig,
) -> Result<Demonstration, SimError> {
    if goal_met_now(env, task)? {
        return Err(SimError::Expert(
            "the goal is already met at the start".into(),
        ));
    }
    carry_out(env, task, config, false)
}

/// Whether `task`'s goal holds in the environment now; refused with rendering off (the
/// expert's masks come from the instance buffer).
fn goal_met_now(env: &mut Env, task: &TaskParams) -> Result<bool, SimError> {
    if env.frame().is_none() {
        return Err(SimError::Expert("the expert needs rendering on".into()));
    }
    Ok(evaluate(task, &env.observe()).success)
}

/// Solves `task` from whatever state the environment is in, as DAgger's expert must label the
/// states a learner reaches: the hand may hold something (kept when it is what the plan picks
/// up next, put down on the nearest free surface otherwise), the object may already be sliced,
/// heated, cooled or cleaned (that step is skipped), one of two objects may already be placed,
/// or the object already in its movable receptacle (only what is left is done). Receptacles a
/// learner left open are opened or passed as the plan needs. An empty demonstration when the
/// goal is already met. From a task's start state it plans as [`solve`] does.
pub fn solve_from_any_state(
    env: &mut Env,
    task: &TaskParams,
    config: &ExpertConfig,
) -> Result<Demonstration, SimError> {
    if goal_met_now(env, task)? {
        return Ok(Demonstration {
            task: task.clone(),
            start: env.agent(),
            subgoals: Vec::new(),
            actions: Vec::new(),
        });
    }
    carry_out(env, task, config, true)
}

/// The plan of `task` from here, checked to meet the goal at the end.
fn carry_out(
    env: &mut Env,
    task: &TaskParams,
    config: &ExpertConfig,
    recover: bool,
) -> Result<Demonstration, SimError> {
    let start = env.agent();
    let mut run = Run {
        env,
        config,
        recover,
        demo: Demonstration {
            task: task.clone(),
            start,
            subgoals: Vec::new(),
            actions: Vec::new(),
        },
    };
    run.plan(task)?;
    let report = evaluate(task, &run.env.observe());
    if !report.success {
        return Err(SimError::Expert(format!(
            "the plan ran but met {} of {} goal conditions",
            report.met, report.total
        )));
    }
    Ok(run.demo)
}

/// Walks to entity `i` and picks it up, opening what it is shut in first, as a task's pickup
/// subgoal would; stepping `env`. Fails when no reachable pose lets the agent do it: the
/// object is out of every reachable camera's reach or sight. Needs rendering on.
pub fn pick_up(env: &mut Env, i: usize, config: &ExpertConfig) -> Result<(), SimError> {
    if env.frame().is_none() {
        return Err(SimError::Expert("the expert needs rendering on".into()));
    }
    let start = env.agent();
    let task = TaskParams {
        task_type: TaskType::PickAndPlaceSimple,
        object_target: env.object_type(i).name.clone(),
        parent_target: String::new(),
        mrecep_target: String::new(),
        toggle_target: String::new(),
        object_sliced: false,
    };
    let mut run = Run {
        env,
        config,
        recover: false,
        demo: Demonstration {
            task,
            start,
            subgoals: Vec::new(),
            actions: Vec::new(),
        },
    };
    let first = match run.closed_container(i) {
        Some(c) => (OPEN, c),
        None => (PICKUP, i),
    };
    run.goto(vec![Option_ { instance: i, first }])?;
    let k = run.subgoal(SubgoalKind::PickupObject, vec![run.type_name(i)], i, None);
    if let Some(c) = run.closed_container(i) {
        run.act(k, OPEN, c)?;
    }
    run.act(k, PICKUP, i)
}

/// The interactions, by the short names the plans below use.
const PICKUP: Verb = Verb::PickupObject;
const PUT: Verb = Verb::PutObject;
const OPEN: Verb = Verb::OpenObject;
const CLOSE: Verb = Verb::CloseObject;
const ON: Verb = Verb::ToggleObjectOn;
const OFF: Verb = Verb::ToggleObjectOff;
const SLICE: Verb = Verb::SliceObject;

/// One way to start a subgoal: the instance it is about, and its first interaction.
struct Option_ {
    instance: usize,
    first: (Verb, usize),
}

struct Run<'a> {
    env: &'a mut Env,
    config: &'a ExpertConfig,
    /// Planning from any state ([`solve_from_any_state`]): what is already done is skipped and
    /// a full hand is used or emptied.
    recover: bool,
    demo: Demonstration,
}

type Step = Result<(), SimError>;

/// Why the expert could not carry out a plan.
fn failed(message: impl Into<String>) -> SimError {
    SimError::Expert(message.into())
}

impl Run<'_> {
    /// The subgoals of `task`, carried out: slicing first when the task asks for slices, then
    /// the task type's own plan.
    fn plan(&mut self, task: &TaskParams) -> Step {
        let object_type = if task.object_sliced {
            let sliced_already = self.recover && !self.of_type(&task.goal_object()).is_empty();
            if !sliced_already {
                self.slice_first(task)?;
            }
            task.goal_object()
        } else {
            task.object_target.clone()
        };
        let goal = object_type.as_str();
        let parent = task.parent_target.as_str();
        match task.task_type {
            TaskType::PickAndPlaceSimple => self.pick_and_place(goal, parent),
            TaskType::PickTwoObjAndPlace => self.pick_two_and_place(goal, parent),
            TaskType::LookAtObjInLight => self.look_at_in_light(task, goal),
            TaskType::PickCleanThenPlaceInRecep => self.clean_then_place(goal, parent),
            TaskType::PickHeatThenPlaceInRecep | TaskType::PickCoolThenPlaceInRecep => {
                self.heat_or_cool_then_place(task, goal, parent)
            }
            TaskType::PickAndPlaceWithMovableRecep => {
                self.place_with_movable_receptacle(task, goal, parent)
            }
        }
    }

    /// A sliced task begins by slicing: pick up a knife, slice the object, put the knife down.
    fn slice_first(&mut self, task: &TaskParams) -> Step {
        let knives: Vec<String> = self
            .env
            .scene()
            .catalogue
            .types()
            .iter()
            .filter(|t| t.cuts)
            .map(|t| t.name.clone())
            .collect();
        let knives: Vec<&str> = knives.iter().map(String::as_str).collect();
        let knife = self.pickup_any(&knives, &[])?;
        let whole = self.of_type(&task.object_target);
        let options = whole
            .iter()
            .map(|&i| Option_ {
                instance: i,
                first: (SLICE, i),
            })
            .collect();
        let target = self.goto(options)?;
        let before = self.env.entities().len();
        let k = self.subgoal(
            SubgoalKind::SliceObject,
            vec![task.object_target.clone()],
            target,
            None,
        );
        self.act(k, SLICE, target)?;
        if self.env.entities().len() == before {
            return Err(failed("slicing made no pieces"));
        }
        self.put_down(knife)?;

        Ok(())
    }

    /// pick_and_place_simple: pick the goal object up and put it in the parent.
    fn pick_and_place(&mut self, goal: &str, parent: &str) -> Step {
        self.pickup_any(&[goal], &[])?;
        self.place(parent)?;

        Ok(())
    }

    /// pick_two_obj_and_place: two goal objects into one parent that held none.
    fn pick_two_and_place(&mut self, goal: &str, parent: &str) -> Step {
        if self.recover
            && let Some(r) = self.of_type(parent).into_iter().find(|&r| {
                self.contents_of(r)
                    .iter()
                    .any(|&c| self.type_name(c) == goal)
            })
        {
            // One is placed already: the second joins it.
            let placed = self.contents_of(r);
            self.pickup_any(&[goal], &placed)?;
            self.place_in(vec![r])?;
            return Ok(());
        }
        let first = self.pickup_any(&[goal], &[])?;
        // A receptacle that holds no target yet, so that both placements count.
        let empty: Vec<usize> = self
            .of_type(parent)
            .into_iter()
            .filter(|&r| {
                !self
                    .contents_of(r)
                    .iter()
                    .any(|&c| self.type_name(c) == goal)
            })
            .collect();
        let r = self.place_in(empty)?;
        let exclude: Vec<usize> = self.contents_of(r).into_iter().chain([first]).collect();
        self.pickup_any(&[goal], &exclude)?;
        self.place_in(vec![r])?;

        Ok(())
    }

    /// look_at_obj_in_light: the goal object in hand, go to a lamp and switch it on (or to a lit one).
    fn look_at_in_light(&mut self, task: &TaskParams, goal: &str) -> Step {
        self.pickup_any(&[goal], &[])?;
        let lamps = self.of_type(&task.toggle_target);
        let off: Vec<usize> = lamps
            .iter()
            .copied()
            .filter(|&l| !self.env.object_state(l).is_on)
            .collect();
        if off.is_empty() {
            // A lamp is already lit: going where it is in view and in reach is enough
            // (a switch-off that would work is the test of "in view and in reach").
            let options = lamps
                .iter()
                .map(|&l| Option_ {
                    instance: l,
                    first: (OFF, l),
                })
                .collect();
            self.goto(options)?;
        } else {
            let options = off
                .iter()
                .map(|&l| Option_ {
                    instance: l,
                    first: (ON, l),
                })
                .collect();
            let lamp = self.goto(options)?;
            let k = self.subgoal(
                SubgoalKind::ToggleObject,
                vec![task.toggle_target.clone()],
                lamp,
                None,
            );
            self.act(k, ON, lamp)?;
        }

        Ok(())
    }

    /// pick_clean_then_place_in_recep: wash it in a sink basin, then place it.
    fn clean_then_place(&mut self, goal: &str, parent: &str) -> Step {
        let x = self.pickup_any(&[goal], &[])?;
        if self.recover && self.env.object_state(x).was_cleaned {
            self.place(parent)?;
            return Ok(());
        }
        let basins = self.of_type("SinkBasin");
        let options = basins
            .iter()
            .map(|&b| Option_ {
                instance: b,
                first: (PUT, b),
            })
            .collect();
        let basin = self.goto(options)?;
        let faucet = self
            .nearest_of_type("Faucet", basin)
            .ok_or_else(|| failed("no faucet by the sink"))?;
        let k = self.subgoal(
            SubgoalKind::CleanObject,
            vec![goal.to_string()],
            basin,
            Some(x),
        );
        for (verb, i) in [(PUT, basin), (ON, faucet), (OFF, faucet), (PICKUP, x)] {
            self.act(k, verb, i)?;
        }
        self.place(parent)?;

        Ok(())
    }

    /// pick_heat_then_place_in_recep and pick_cool_then_place_in_recep: microwave or fridge, then place it.
    fn heat_or_cool_then_place(&mut self, task: &TaskParams, goal: &str, parent: &str) -> Step {
        let heat = task.task_type == TaskType::PickHeatThenPlaceInRecep;
        let x = self.pickup_any(&[goal], &[])?;
        let state = self.env.object_state(x);
        if self.recover
            && (if heat {
                state.was_heated
            } else {
                state.was_cooled
            })
        {
            self.place(parent)?;
            return Ok(());
        }
        let appliance = if heat { "Microwave" } else { "Fridge" };
        let units = self.of_type(appliance);
        let options = units
            .iter()
            .map(|&u| Option_ {
                instance: u,
                first: (if self.is_open(u) { PUT } else { OPEN }, u),
            })
            .collect();
        let unit = self.goto(options)?;
        let kind = if heat {
            SubgoalKind::HeatObject
        } else {
            SubgoalKind::CoolObject
        };
        let k = self.subgoal(kind, vec![goal.to_string()], unit, Some(x));
        let mut verbs = Vec::new();
        if !self.is_open(unit) {
            verbs.push((OPEN, unit));
        }
        verbs.extend([(PUT, unit), (CLOSE, unit)]);
        if heat {
            verbs.extend([(ON, unit), (OFF, unit)]);
        }
        verbs.extend([(OPEN, unit), (PICKUP, x), (CLOSE, unit)]);
        for (verb, i) in verbs {
            self.act(k, verb, i)?;
        }
        self.place(parent)?;

        Ok(())
    }

    /// pick_and_place_with_movable_recep: into a movable receptacle, which is then carried to the parent.
    fn place_with_movable_receptacle(
        &mut self,
        task: &TaskParams,
        goal: &str,
        parent: &str,
    ) -> Step {
        if self.recover
            && let Some(m) = self.of_type(&task.mrecep_target).into_iter().find(|&m| {
                self.contents_of(m)
                    .iter()
                    .any(|&c| self.type_name(c) == goal)
            })
        {
            // The object is in its holder already: carry the holder to the parent.
            let others: Vec<usize> = self
                .of_type(&task.mrecep_target)
                .into_iter()
                .filter(|&o| o != m)
                .collect();
            self.pickup_any(&[task.mrecep_target.as_str()], &others)?;
            self.place(parent)?;
            return Ok(());
        }
        let x = self.pickup_any(&[goal], &[])?;
        let holders: Vec<usize> = self.of_type(&task.mrecep_target);
        let options = holders
            .iter()
            .map(|&m| Option_ {
                instance: m,
                first: (if self.needs_opening(m) { OPEN } else { PUT }, m),
            })
            .collect();
        let m = self.goto(options)?;
        let k = self.subgoal(
            SubgoalKind::PutObject,
            vec![goal.to_string(), task.mrecep_target.clone()],
            m,
            Some(x),
        );
        if self.needs_opening(m) {
            self.act(k, OPEN, m)?;
            self.act(k, PUT, m)?;
            self.act(k, CLOSE, m)?;
        } else {
            self.act(k, PUT, m)?;
        }
        let k = self.subgoal(
            SubgoalKind::PickupObject,
            vec![task.mrecep_target.clone()],
            m,
            None,
        );
        self.act(k, PICKUP, m)?;
        self.place(parent)?;

        Ok(())
    }

    // ----- subgoals -----

    /// Goes to and picks up the nearest instance of any of `types` (not in `exclude`), opening
    /// and closing the closed receptacle it is in. Returns the instance.
    fn pickup_any(&mut self, types: &[&str], exclude: &[usize]) -> Result<usize, SimError> {
        if self.recover
            && let Some(h) = self.env.held()
        {
            let name = self.type_name(h);
            if types.contains(&name.as_str()) && !exclude.contains(&h) {
                return Ok(h);
            }
            self.put_down(h)?;
        }
        let mut options = Vec::new();
        for t in types {
            for i in self.of_type(t) {
                if exclude.contains(&i) || self.env.held() == Some(i) {
                    continue;
                }
                let first = match self.closed_container(i) {
                    Some(c) => (OPEN, c),
                    None => (PICKUP, i),
                };
                options.push(Option_ { instance: i, first });
            }
        }
        let x = self.goto(options)?;
        let name = self.type_name(x);
        let k = self.subgoal(SubgoalKind::PickupObject, vec![name], x, None);
        match self.closed_container(x) {
            Some(c) => {
                self.act(k, OPEN, c)?;
                self.act(k, PICKUP, x)?;
                self.act(k, CLOSE, c)?;
            }
            None => self.act(k, PICKUP, x)?,
        }
        Ok(x)
    }

    /// Goes to the nearest receptacle of type `parent` that takes the held object and puts it
    /// there. Returns the receptacle.
    fn place(&mut self, parent: &str) -> Result<usize, SimError> {
        let rs = self.of_type(parent);
        self.place_in(rs)
    }

    fn place_in(&mut self, receptacles: Vec<usize>) -> Result<usize, SimError> {
        let held = self
            .env
            .held()
            .ok_or_else(|| failed("nothing in hand to put down"))?;
        let options = receptacles
            .iter()
            .map(|&r| Option_ {
                instance: r,
                first: (if self.needs_opening(r) { OPEN } else { PUT }, r),
            })
            .collect();
        let r = self.goto(options)?;
        let k = self.subgoal(
            SubgoalKind::PutObject,
            vec![self.type_name(held), self.type_name(r)],
            r,
            Some(held),
        );
        if self.needs_opening(r) {
            self.act(k, OPEN, r)?;
            self.act(k, PUT, r)?;
            self.act(k, CLOSE, r)?;
        } else {
            self.act(k, PUT, r)?;
        }
        Ok(r)
    }

    /// Puts the held object (the knife after slicing) on the nearest open surface that takes
    /// it.
    fn put_down(&mut self, held: usize) -> Step {
        let name = self.type_name(held);
        let n = self.env.entities().len();
        let surfaces: Vec<usize> = (0..n)
            .filter(|&r| {
                let t = self.env.object_type(r);
                !self.env.is_removed(r)
                    && t.accepts(&name)
                    && !t.openable
                    && !t.pickupable
                    && t.name != "SinkBasin"
                    && t.name != "GarbageCan"
            })
            .collect();
        let mut surfaces = surfaces;
        self.sort_by_distance(&mut surfaces);
        self.place_in(surfaces).map(|_| ())
    }

    /// Walks to a pose from which the first interaction of one of `options` works (nearest
    /// instances first) and records the walk as a GotoLocation subgoal. Returns the instance.
    fn goto(&mut self, mut options: Vec<Option_>) -> Result<usize, SimError> {
        if options.is_empty() {
            return Err(failed("no instance to go to"));
        }
        let here = self.env.agent().position;
        let pos = |env: &Env, i: usize| {
            let p = env.object_pose(i).position;
            (glam::Vec2::new(p.x, p.z) - here).length()
        };
        options.sort_by(|a, b| {
            pos(self.env, a.instance)
                .total_cmp(&pos(self.env, b.instance))
                .then(a.instance.cmp(&b.instance))
        });
        for o in options.iter().take(self.config.max_instances) {
            let (verb, target) = o.first;
            let action = self.by_id(verb, target);
            let agent = self.env.agent();
            if self.env.probe(agent, &action).outcome.is_ok() {
                return Ok(o.instance);
            }
            if let Some(view) = find_view(
                self.env,
                target,
                &action,
                self.config.max_probes,
                self.config.preferred_pixels,
            ) {
                let location = self.location_name(target);
                let k = self.subgoal(SubgoalKind::GotoLocation, vec![location], target, None);
                for a in view.actions {
                    self.step(k, a, None)?;
                }
                return Ok(o.instance);
            }
        }
        Err(failed(format!(
            "no pose from which to {} {}",
            options[0].first.0,
            self.env.entities()[options[0].first.1].id
        )))
    }

    // ----- low level -----

    /// Does `verb` on entity `i`, walking to a better pose first if it cannot be done from here.
    fn act(&mut self, k: usize, verb: Verb, i: usize) -> Step {
        let action = self.by_id(verb, i);
        let agent = self.env.agent();
        let probe = self.env.probe(agent, &action);
        if let Err(why) = probe.outcome {
            let view = find_view(
                self.env,
                i,
                &action,
                self.config.max_probes,
                self.config.preferred_pixels,
            )
            .ok_or_else(|| failed(why))?;
            for a in view.actions {
                self.step(k, a, None)?;
            }
        }
        let mask = self
            .env
            .frame()
            .ok_or_else(|| failed("no frame"))?
            .entity_mask(i);
        if mask.runs.is_empty() {
            return Err(failed(format!(
                "{} is not in the frame for {verb}",
                self.env.entities()[i].id
            )));
        }
        let action = Action::interaction(verb, Target::Mask(mask));
        let id = self.env.entities()[i].id.clone();
        let held = self.env.held();
        self.step(k, action, Some(id))?;
        // What is put down must stay there: a learner is judged on it (the subgoal check).
        if let (PUT, Some(h)) = (verb, held)
            && !self.parents_of(h).contains(&i)
        {
            return Err(failed(format!(
                "{} did not come to rest in or on {}",
                self.env.entities()[h].id,
                self.env.entities()[i].id
            )));
        }
        Ok(())
    }

    fn step(
        &mut self,
        k: usize,
        action: Action,
        object_id: Option<crate::types::ObjectId>,
    ) -> Step {
        if self.demo.actions.len() >= self.config.max_actions {
            return Err(failed(format!(
                "more than {} actions",
                self.config.max_actions
            )));
        }
        let r = self.env.step(&action);
        if !r.success {
            return Err(failed(
                r.error
                    .unwrap_or_else(|| format!("{} failed", action.name())),
            ));
        }
        self.demo.actions.push(LowAction {
            high_idx: k,
            action,
            object_id,
        });
        Ok(())
    }

    fn subgoal(
        &mut self,
        kind: SubgoalKind,
        args: Vec<String>,
        target: usize,
        held: Option<usize>,
    ) -> usize {
        let object_id = self.env.entities()[target].id.clone();
        let held_id = held.map(|h| self.env.entities()[h].id.clone());
        let context = self.context(target);
        self.demo.subgoals.push(Subgoal {
            kind,
            args,
            object_id,
            held_id,
            context,
        });
        self.demo.subgoals.len() - 1
    }

    // ----- the world -----

    fn context(&self, target: usize) -> SubgoalContext {
        let entities = self.env.entities();
        let at = self.env.object_pose(target).position;
        let on = self.parents_of(target).first().copied();
        let landmark = (0..entities.len())
            .filter(|&i| {
                let t = self.env.object_type(i);
                i != target
                    && Some(i) != on
                    && !self.env.is_removed(i)
                    && t.placement == Placement::Floor
                    && t.source == TypeSource::Alfred
            })
            .map(|i| (self.env.object_pose(i).position.distance(at), i))
            .filter(|(d, _)| *d < 2.5)
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .map(|(_, i)| self.type_name(i));
        let target_type = self.type_name(target);
        SubgoalContext {
            agent: self.env.agent(),
            same_type: self.of_type(&target_type).len(),
            target_type,
            target_position: at,
            target_colour: entities[target].colour,
            on: on.map(|p| self.type_name(p)),
            landmark,
        }
    }

    fn by_id(&self, verb: Verb, i: usize) -> Action {
        Action::interaction(
            verb,
            Target::ObjectId(self.env.entities()[i].id.to_string()),
        )
    }

    fn type_name(&self, i: usize) -> String {
        self.env.object_type(i).name.clone()
    }

    /// Instances of type `name` still in the world, nearest first.
    fn of_type(&self, name: &str) -> Vec<usize> {
        let mut v: Vec<usize> = (0..self.env.entities().len())
            .filter(|&i| !self.env.is_removed(i) && self.env.object_type(i).name == name)
            .collect();
        self.sort_by_distance(&mut v);
        v
    }

    fn sort_by_distance(&self, v: &mut [usize]) {
        let here = self.env.agent().position;
        let d = |i: usize| {
            let p = self.env.object_pose(i).position;
            (glam::Vec2::new(p.x, p.z) - here).length()
        };
        v.sort_by(|&a, &b| d(a).total_cmp(&d(b)).then(a.cmp(&b)));
    }

    fn nearest_of_type(&self, name: &str, to: usize) -> Option<usize> {
        let at = self.env.object_pose(to).position;
        (0..self.env.entities().len())
            .filter(|&i| !self.env.is_removed(i) && self.env.object_type(i).name == name)
            .min_by(|&a, &b| {
                let d = |i: usize| self.env.object_pose(i).position.distance(at);
                d(a).total_cmp(&d(b)).then(a.cmp(&b))
            })
    }

    fn is_open(&self, i: usize) -> bool {
        self.env.object_state(i).is_open
    }

    fn needs_opening(&self, r: usize) -> bool {
        self.env.object_type(r).openable && !self.is_open(r)
    }

    /// Receptacles `i` rests in, nearest first, as indices.
    fn parents_of(&self, i: usize) -> Vec<usize> {
        self.env.parent_receptacles_of(i)
    }

    fn closed_container(&self, i: usize) -> Option<usize> {
        self.parents_of(i)
            .into_iter()
            .find(|&p| self.needs_opening(p))
    }

    fn contents_of(&self, r: usize) -> Vec<usize> {
        self.env.receptacle_contents_of(r)
    }

    /// ALFRED names a GotoLocation by where it leads: the receptacle itself, or the one the
    /// object lies on.
    fn location_name(&self, target: usize) -> String {
        let t = self.env.object_type(target);
        if t.is_receptacle() && !t.pickupable {
            return t.name.clone();
        }
        self.parents_of(target)
            .first()
            .map(|&p| self.type_name(p))
            .unwrap_or_else(|| t.name.clone())
    }
}
