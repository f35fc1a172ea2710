//! The world of one episode: physics, the episode's entities and their states, the agent's
//! body and what it holds. Everything a step changes lives here; nothing here renders.

use std::sync::Arc;

use glam::{Vec2, Vec3};

use super::env_config::EnvConfig;
use super::view::Sight;
use crate::action::Action;
use crate::catalogue::ObjectType;
use crate::containment::{Containment, resting_on};
use crate::navigation::{Blocked, check_move, check_stand};
use crate::physics::PhysicsWorld;
use crate::render::Camera;
use crate::scene::{Entity, Scene};
use crate::state::ObjectState;
use crate::types::{AgentPose, Pose, wrap_deg};
use hearth_api::{AgentMetadata, Metadata, ObjectMetadata};

/// What a validated action will change.
pub(super) enum Effect {
    /// Move or turn the agent.
    Agent(AgentPose),
    /// Nothing changes.
    Nothing,
    /// Take entity i into the hand, with the objects it carries.
    Pickup(usize),
    /// Put the held object down at this pose.
    Put(Pose),
    /// Open (true) or close entity i.
    Open(usize, bool),
    /// Switch entity i on (true) or off.
    Toggle(usize, bool),
    /// Slice entity i.
    Slice(usize),
}

/// Whether an applied effect may have changed where the agent can walk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum GridChange {
    Unchanged,
    /// Something on the floor moved, or a door opened or closed.
    Changed,
}

/// The simulated household of one episode.
pub struct World {
    pub(super) config: EnvConfig,
    pub(super) scene: Arc<Scene>,
    pub(super) physics: PhysicsWorld,
    pub(super) agent: AgentPose,
    /// The episode's entities: the scene's, then pieces made by slicing.
    pub(super) entities: Vec<Entity>,
    pub(super) states: Vec<ObjectState>,
    /// Entities taken out of the world by slicing.
    pub(super) removed: Vec<bool>,
    pub(super) held: Option<usize>,
    /// Objects carried along with the held one (the contents of a bowl, say), with their pose in
    /// the held object's frame.
    pub(super) carried: Vec<(usize, Pose)>,
    /// The held object's yaw relative to the agent's heading, degrees.
    pub(super) held_yaw_deg: f32,
    /// Which burner each stove knob drives.
    pub(super) knob_burner: Vec<(usize, usize)>,
    pub(super) step_count: u64,
    pub(super) seed: u64,
}

impl World {
    /// The scene's initial state, the agent at the scene's start.
    pub(super) fn new(config: EnvConfig, scene: Arc<Scene>, seed: u64) -> World {
        let mut physics = PhysicsWorld::build(&scene, &config.physics, config.agent.shape());
        physics.sleep_all();
        World {
            agent: scene.agent_start,
            entities: scene.entities.clone(),
            states: scene.entities.iter().map(|e| e.initial_state).collect(),
            removed: vec![false; scene.entities.len()],
            held: None,
            carried: Vec::new(),
            held_yaw_deg: 0.0,
            knob_burner: pair_knobs(&scene),
            step_count: 0,
            seed,
            config,
            scene,
            physics,
        }
    }

    /// The catalogue entry of entity `i`.
    pub(super) fn object_type(&self, i: usize) -> &ObjectType {
        self.scene.catalogue.get(self.entities[i].type_index)
    }

    /// Entity index of an object id.
    pub(super) fn entity_index(&self, id: &str) -> Option<usize> {
        self.entities.iter().position(|e| e.id.as_str() == id)
    }

    /// Current pose of entity `i`.
    pub(super) fn pose(&self, i: usize) -> Pose {
        self.physics.entity_pose(i)
    }

    /// The camera's position, metres.
    pub(super) fn camera_position(&self) -> Vec3 {
        Vec3::new(
            self.agent.position.x,
            self.config.agent.camera_height_m,
            self.agent.position.y,
        )
    }

    /// The agent's egocentric camera.
    pub(super) fn camera(&self) -> Camera {
        let r = &self.config.render;
        Camera {
            position: self.camera_position(),
            yaw_deg: self.agent.rotation_deg,
            horizon_deg: self.agent.horizon_deg,
            fov_deg: r.fov_deg,
            width: r.width,
            height: r.height,
        }
    }

    /// Runs `f` on the world as it would be with the agent at `pose` (the held object in its
    /// hand there), then puts the agent and the held object back. Nothing else can change: `f`
    /// sees the world read-only.
    pub(super) fn with_agent_at<R>(&mut self, pose: AgentPose, f: impl FnOnce(&World) -> R) -> R {
        let saved = self.agent;
        self.agent = pose;
        self.move_held();
        let out = f(self);
        self.agent = saved;
        self.move_held();
        out
    }

    /// A sentence naming what blocked the agent.
    pub(super) fn blocked_message(&self, action: &str, blocked: Blocked) -> String {
        match blocked {
            Blocked::NoFloor => format!("{action} failed: there is no floor there"),
            Blocked::By(body) => format!(
                "{action} blocked by {}",
                body.describe(&self.scene, &self.entities)
            ),
        }
    }

    /// Why the agent cannot stand at `pose` (with that horizon), if it cannot.
    pub(super) fn check_placement(&self, pose: AgentPose) -> Result<(), String> {
        let cfg = &self.config.agent;
        // A NaN horizon is outside every range.
        if !(cfg.min_horizon_deg..=cfg.max_horizon_deg).contains(&pose.horizon_deg)
            || !pose.rotation_deg.is_finite()
        {
            return Err(format!(
                "horizon {}° outside [{}°, {}°] or bad rotation",
                pose.horizon_deg, cfg.min_horizon_deg, cfg.max_horizon_deg
            ));
        }
        check_stand(&self.physics, &self.scene, pose.position, None)
            .map_err(|b| self.blocked_message("place_agent", b))
    }

    /// Checks an action against the world (and what the agent sees, for interactions) without
    /// changing anything.
    pub(super) fn validate(
        &self,
        action: &Action,
        sight: Option<&Sight>,
    ) -> Result<Effect, String> {
        match action {
            Action::MoveAhead => self.step_to(action, self.agent.forward()),
            Action::MoveBack => self.step_to(action, -self.agent.forward()),
            Action::MoveRight => self.step_to(action, self.agent.right()),
            Action::MoveLeft => self.step_to(action, -self.agent.right()),
            Action::RotateLeft => Ok(self.turned(-self.config.agent.rotate_step_deg)),
            Action::RotateRight => Ok(self.turned(self.config.agent.rotate_step_deg)),
            Action::LookUp => self.looked(action, -1.0),
            Action::LookDown => self.looked(action, 1.0),
            Action::Teleport {
                x,
                z,
                rotation_deg,
                horizon_deg,
            } => self.teleported(Vec2::new(*x, *z), *rotation_deg, *horizon_deg),
            Action::Done => Ok(Effect::Nothing),
            other => self.validate_interaction(other, sight),
        }
    }

    /// A grid move one step along `dir`, all or nothing.
    fn step_to(&self, action: &Action, dir: Vec2) -> Result<Effect, String> {
        let a = self.agent;
        let to = a.position + dir * self.config.agent.step_m;
        check_move(&self.physics, &self.scene, a.position, to, None)
            .map(|()| Effect::Agent(AgentPose { position: to, ..a }))
            .map_err(|b| self.blocked_message(action.name(), b))
    }

    /// A turn by `delta_deg`.
    fn turned(&self, delta_deg: f32) -> Effect {
        Effect::Agent(AgentPose {
            rotation_deg: wrap_deg(self.agent.rotation_deg + delta_deg),
            ..self.agent
        })
    }

    /// A look up (`sign` -1) or down (+1) by the horizon step, within the horizon limits.
    fn looked(&self, action: &Action, sign: f32) -> Result<Effect, String> {
        let cfg = &self.config.agent;
        let h = self.agent.horizon_deg + sign * cfg.horizon_step_deg;
        if h < cfg.min_horizon_deg - 1e-3 || h > cfg.max_horizon_deg + 1e-3 {
            return Err(format!(
                "{} failed: horizon {h}° would leave [{}°, {}°]",
                action.name(),
                cfg.min_horizon_deg,
                cfg.max_horizon_deg
            ));
        }
        Ok(Effect::Agent(AgentPose {
            horizon_deg: h,
            ..self.agent
        }))
    }

    /// A teleport to `to`, keeping rotation and horizon where they are not given.
    fn teleported(
        &self,
        to: Vec2,
        rotation_deg: Option<f32>,
        horizon_deg: Option<f32>,
    ) -> Result<Effect, String> {
        let cfg = &self.config.agent;
        let values = [Some(to.x), Some(to.y), rotation_deg, horizon_deg];
        if values
            .iter()
            .flatten()
            .any(|v| !v.is_finite() || v.abs() > crate::scene::MAX_COORD_M)
        {
            return Err("Teleport failed: coordinates must be finite numbers within ±500".into());
        }
        let h = horizon_deg.unwrap_or(self.agent.horizon_deg);
        if h < cfg.min_horizon_deg || h > cfg.max_horizon_deg {
            return Err(format!(
                "Teleport failed: horizon {h}° outside [{}°, {}°]",
                cfg.min_horizon_deg, cfg.max_horizon_deg
            ));
        }
        check_stand(&self.physics, &self.scene, to, None)
            .map_err(|b| self.blocked_message("Teleport", b))?;
        Ok(Effect::Agent(AgentPose {
            position: to,
            rotation_deg: wrap_deg(rotation_deg.unwrap_or(self.agent.rotation_deg)),
            horizon_deg: h,
        }))
    }

    /// Carries out a validated effect.
    pub(super) fn apply(&mut self, effect: Effect) -> GridChange {
        match effect {
            Effect::Agent(pose) => {
                self.agent = pose;
                self.move_held();
                GridChange::Unchanged
            }
            Effect::Nothing => GridChange::Unchanged,
            other => self.apply_interaction(other),
        }
    }

    /// For every entity, the receptacle it rests in or on (held and sliced-away objects rest on
    /// nothing; they are not surfaces either); movable receptacles pass containment on.
    pub(super) fn parents(&self) -> Containment {
        let n = self.entities.len();
        let absent = |i: usize| {
            self.removed[i] || Some(i) == self.held || self.carried.iter().any(|c| c.0 == i)
        };
        let poses: Vec<Pose> = (0..n).map(|i| self.pose(i)).collect();
        let boxes: Vec<_> = (0..n)
            .map(|i| self.entities[i].bounds_at(&poses[i]))
            .collect();
        let mut surfaces = Vec::new();
        for i in 0..n {
            if self.object_type(i).is_receptacle() && !absent(i) {
                surfaces.extend(
                    self.entities[i]
                        .surfaces_at(&poses[i], self.openness(i))
                        .into_iter()
                        .map(|b| (i, b)),
                );
            }
        }
        let mut parents = resting_on(&boxes, &surfaces);
        for (i, p) in parents.iter_mut().enumerate() {
            if absent(i) {
                *p = None;
            }
        }
        let passes_on = (0..n)
            .map(|i| self.object_type(i).movable_receptacle)
            .collect();
        Containment { parents, passes_on }
    }

    /// How far entity `i`'s doors and drawers are open: 0 closed, 1 open.
    pub(super) fn openness(&self, i: usize) -> f32 {
        if self.states[i].is_open { 1.0 } else { 0.0 }
    }

    /// Current states of entity `i`, the hand included.
    pub(super) fn object_state(&self, i: usize) -> ObjectState {
        let mut s = self.states[i];
        s.is_picked_up = Some(i) == self.held;
        s
    }

    /// A snapshot: the agent and every object with its pose, states and containment (`visible`
    /// is left `None`; the view fills it in).
    pub(super) fn metadata_with(&self, parents: &Containment) -> Metadata {
        let n = self.entities.len();
        let poses: Vec<Pose> = (0..n).map(|i| self.pose(i)).collect();
        let camera = self.camera_position();
        let objects = (0..n)
            .map(|i| {
                let e = &self.entities[i];
                let t = self.object_type(i);
                ObjectMetadata {
                    id: e.id.clone(),
                    object_type: t.name.clone(),
                    position: poses[i].position,
                    rotation_deg: poses[i].yaw_deg,
                    size_m: e.size_m,
                    distance_m: e.bounds_at(&poses[i]).distance(camera),
                    visible: None,
                    pickupable: t.pickupable,
                    receptacle: t.is_receptacle(),
                    openable: t.openable,
                    toggleable: t.toggleable,
                    sliceable: t.sliceable,
                    state: self.object_state(i),
                    parent_receptacles: parents
                        .chain(i)
                        .into_iter()
                        .map(|p| self.entities[p].id.clone())
                        .collect(),
                    receptacle_object_ids: parents
                        .direct(i)
                        .into_iter()
                        .map(|j| self.entities[j].id.clone())
                        .collect(),
                }
            })
            .collect();
        Metadata {
            scene: self.scene.name.clone(),
            step: self.step_count,
            agent: AgentMetadata {
                position: Vec3::new(
                    self.agent.position.x,
                    self.config.agent.body_y_m,
                    self.agent.position.y,
                ),
                rotation_deg: self.agent.rotation_deg,
                horizon_deg: self.agent.horizon_deg,
                camera_position: camera,
            },
            held_object: self.held.map(|i| self.entities[i].id.clone()),
            objects,
        }
    }

    /// The snapshot with containment computed afresh.
    pub(super) fn metadata(&self) -> Metadata {
        self.metadata_with(&self.parents())
    }
}

/// Pairs each part that drives another (the catalogue's `drives`: a stove knob its burner) with
/// one of the driven type, in file order.
fn pair_knobs(scene: &Scene) -> Vec<(usize, usize)> {
    let of = |name: &str| -> Vec<usize> {
        (0..scene.entities.len())
            .filter(|&i| scene.object_type(i).name == name)
            .collect()
    };
    let mut pairs = Vec::new();
    for t in scene.catalogue.types() {
        if let Some(driven) = &t.drives {
            pairs.extend(of(&t.name).into_iter().zip(of(driven)));
        }
    }
    pairs
}
