//! The environment: reset a scene, step actions, read metadata.

use std::sync::Arc;

use glam::{Vec2, Vec3};

use super::env_config::EnvConfig;
use super::step_result::{AgentMetadata, Metadata, ObjectMetadata, StepResult};
use crate::action::Action;
use crate::catalogue::ObjectType;
use crate::containment::{parent_chain, resting_on};
use crate::error::SimError;
use crate::navigation::{Blocked, NavGraph, check_move, check_stand};
use crate::physics::{BodyRef, PhysicsWorld};
use crate::render::{Camera, Frame, MeshLibrary, Renderer, extract};
use crate::rng::Rng;
use crate::scene::{Entity, Scene};
use crate::state::ObjectState;
use crate::types::{AgentPose, Pose, wrap_deg};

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

/// What [`Env::probe`] found.
#[derive(Clone, Debug)]
pub struct Probe {
    /// Whether the action would succeed, or why not.
    pub outcome: Result<(), String>,
    /// Pixels of each entity in the view from the probed pose (empty when rendering is off).
    pub pixels: Vec<u32>,
}

/// One simulated household and one agent in it.
///
/// A step reads top to bottom: validate the action → apply it → advance physics → snapshot
/// into metadata. A refused action changes nothing and returns `success: false` with a message.
pub struct Env {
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
    /// Visibility of every entity in the current frame.
    pub(super) visible: Vec<bool>,
    /// Whether the world changed since `frame` and `visible` were drawn (on-demand rendering).
    stale: bool,
    step_count: u64,
    seed: u64,
    pub(super) nav: Option<NavGraph>,
    renderer: Option<Renderer>,
    meshes: MeshLibrary,
    frame: Option<Frame>,
    triangles: usize,
    render_error: Option<String>,
}

impl Env {
    /// An environment on `scene`, reset with `seed`.
    pub fn new(config: EnvConfig, scene: Arc<Scene>, seed: u64) -> Result<Env, SimError> {
        config.agent.validate().map_err(SimError::Config)?;
        let mut physics = PhysicsWorld::build(&scene, &config.physics, config.agent.shape());
        physics.sleep_all();
        let renderer = if config.render.enabled {
            Some(Renderer::new(&config.render)?)
        } else {
            None
        };
        let mut env = Env {
            meshes: MeshLibrary::new(&scene),
            renderer,
            frame: None,
            triangles: 0,
            render_error: None,
            agent: scene.agent_start,
            entities: scene.entities.clone(),
            states: scene.entities.iter().map(|e| e.initial_state).collect(),
            removed: vec![false; scene.entities.len()],
            carried: Vec::new(),
            held_yaw_deg: 0.0,
            knob_burner: Vec::new(),
            visible: Vec::new(),
            stale: true,
            config,
            scene,
            physics,
            held: None,
            step_count: 0,
            seed,
            nav: None,
        };
        env.reset_in_place(seed);
        Ok(env)
    }

    /// Starts a new episode on `scene`: everything back to the scene's initial state. With
    /// `random_start`, the agent's pose is drawn from `seed`.
    pub fn reset(&mut self, scene: Arc<Scene>, seed: u64) -> Metadata {
        if !Arc::ptr_eq(&scene, &self.scene) {
            self.meshes = MeshLibrary::new(&scene);
        }
        // Interactions may have moved, sliced or opened things: start from the scene again.
        self.physics = PhysicsWorld::build(&scene, &self.config.physics, self.config.agent.shape());
        self.physics.sleep_all();
        self.scene = scene;
        self.reset_in_place(seed)
    }

    fn reset_in_place(&mut self, seed: u64) -> Metadata {
        let scene = self.scene.clone();
        self.entities = scene.entities.clone();
        self.states = scene.entities.iter().map(|e| e.initial_state).collect();
        self.removed = vec![false; scene.entities.len()];
        self.carried.clear();
        self.knob_burner = pair_knobs(&scene);
        self.seed = seed;
        self.held = None;
        self.step_count = 0;
        self.nav = None;
        self.agent = self.scene.agent_start;
        if self.config.random_start {
            let grid = self.reachable_positions();
            if !grid.is_empty() {
                let mut rng = Rng::new(seed);
                let p = grid[rng.below(grid.len())];
                let turns = (360.0 / self.config.agent.rotate_step_deg).round().max(1.0) as usize;
                let rotation = rng.below(turns) as f32 * self.config.agent.rotate_step_deg;
                self.agent = AgentPose {
                    position: p,
                    rotation_deg: wrap_deg(rotation),
                    horizon_deg: self.agent.horizon_deg,
                };
            }
        }
        self.observe()
    }

    /// The scene being simulated.
    pub fn scene(&self) -> &Arc<Scene> {
        &self.scene
    }

    /// The configuration.
    pub fn config(&self) -> &EnvConfig {
        &self.config
    }

    /// The seed of the current episode.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The agent's pose.
    pub fn agent(&self) -> AgentPose {
        self.agent
    }

    /// Puts the agent at `pose` as an episode's start, without taking a step (ALFRED's
    /// `init_action`). Refused, changing nothing, where the agent cannot stand or the horizon is
    /// out of range.
    pub fn place_agent(&mut self, pose: AgentPose) -> Result<Metadata, String> {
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
            .map_err(|b| self.blocked_message("place_agent", b))?;
        self.agent = AgentPose {
            rotation_deg: wrap_deg(pose.rotation_deg),
            ..pose
        };
        self.move_held();
        Ok(self.observe())
    }

    /// The reachable grid from the scene's start, built on first use and kept until something moves.
    pub fn nav_graph(&mut self) -> &NavGraph {
        let (physics, scene, step) = (&self.physics, &self.scene, self.config.agent.step_m);
        self.nav.get_or_insert_with(|| {
            NavGraph::build(physics, scene, scene.agent_start.position, step, None)
        })
    }

    /// Grid positions the agent can walk to from the scene's start, sorted by (x, z)
    /// (AI2-THOR's GetReachablePositions).
    pub fn reachable_positions(&mut self) -> Vec<Vec2> {
        self.nav_graph().positions()
    }

    /// Takes one action.
    pub fn step(&mut self, action: &Action) -> StepResult {
        self.step_count += 1;
        if action.target().is_some() {
            // Interactions read visibility: make sure it describes this pose.
            self.refresh_frame();
        }
        let outcome = self.validate(action);
        let error = match outcome {
            Ok(effect) => {
                self.apply(effect);
                None
            }
            Err(message) => Some(message),
        };
        self.physics.settle();
        // State rules change states, not poses: one containment pass serves them and the snapshot.
        let parents = self.parents();
        self.apply_state_rules(&parents);
        let metadata = self.observe_with(&parents);
        StepResult {
            action: action.clone(),
            success: error.is_none(),
            error,
            metadata,
        }
    }

    /// The catalogue entry of entity `i`.
    pub fn object_type(&self, i: usize) -> &ObjectType {
        self.scene.catalogue.get(self.entities[i].type_index)
    }

    /// The episode's entities (the scene's, then any sliced pieces).
    pub fn entities(&self) -> &[Entity] {
        &self.entities
    }

    /// Current pose of entity `i` (bottom centre and yaw).
    pub fn object_pose(&self, i: usize) -> Pose {
        self.pose(i)
    }

    /// Current states of entity `i`.
    pub fn object_state(&self, i: usize) -> ObjectState {
        let mut s = self.states[i];
        s.is_picked_up = Some(i) == self.held;
        s
    }

    /// The receptacles entity `i` rests in or on, nearest first (by index; the metadata's
    /// `parent_receptacles` names the same by id).
    pub fn parent_receptacles_of(&self, i: usize) -> Vec<usize> {
        parent_chain(&self.parents(), i)
    }

    /// The entities resting directly in or on receptacle `r` (the metadata's
    /// `receptacle_object_ids`, by index).
    pub fn receptacle_contents_of(&self, r: usize) -> Vec<usize> {
        let parents = self.parents();
        (0..parents.len())
            .filter(|&j| parents[j] == Some(r))
            .collect()
    }

    /// Whether entity `i` was taken out of the world (sliced into pieces).
    pub fn is_removed(&self, i: usize) -> bool {
        self.removed[i]
    }

    /// Entity index of an object id.
    pub fn entity_index(&self, id: &str) -> Option<usize> {
        self.entities.iter().position(|e| e.id.as_str() == id)
    }

    /// The metadata with visibility from the current frame (`visible` is filled in only by a
    /// step; this reads it back without stepping, drawing the frame first if it is stale).
    pub fn metadata_with_visibility(&mut self) -> Metadata {
        self.refresh_frame();
        let mut m = self.metadata();
        for (o, v) in m.objects.iter_mut().zip(&self.visible) {
            o.visible = Some(*v);
        }
        m
    }

    /// The object in the hand, if any.
    pub fn held(&self) -> Option<usize> {
        self.held
    }

    /// Snapshot → render → observation: the metadata, with visibility from the new frame.
    fn observe(&mut self) -> Metadata {
        let parents = self.parents();
        self.observe_with(&parents)
    }

    fn observe_with(&mut self, parents: &[Option<usize>]) -> Metadata {
        let mut metadata = self.metadata_with(parents);
        self.stale = true;
        if self.config.render.on_demand {
            return metadata;
        }
        self.draw_current(&mut metadata);
        metadata
    }

    /// Draws the agent's view of the world as it is now, and the visibility it implies.
    fn draw_current(&mut self, metadata: &mut Metadata) {
        let camera = self.camera();
        let recycled: Vec<Frame> = self.frame.take().into_iter().collect();
        if let Some(frame) = self
            .render_views(metadata, &[camera], recycled)
            .and_then(|mut f| f.pop())
        {
            let counts = frame.entity_pixel_counts(self.entities.len());
            let min_pixels = self.config.render.min_visible_pixels;
            let reach = self.config.agent.visibility_distance_m;
            self.visible.clear();
            for (o, &n) in metadata.objects.iter_mut().zip(&counts) {
                let v = n >= min_pixels && o.distance_m <= reach;
                o.visible = Some(v);
                self.visible.push(v);
            }
            self.frame = Some(frame);
            self.stale = false;
        }
    }

    /// Draws the current view if the world changed since the last frame (on-demand rendering);
    /// does nothing when the frame is current or rendering is off.
    pub fn refresh_frame(&mut self) {
        if self.stale && self.renderer.is_some() {
            let mut metadata = self.metadata();
            self.draw_current(&mut metadata);
        }
    }

    /// The frame of the world as it is now, drawn first if it is stale; `None` when rendering is off.
    pub fn current_frame(&mut self) -> Option<&Frame> {
        self.refresh_frame();
        self.frame.as_ref()
    }

    /// Whether `action` would succeed if the agent stood at `pose`, and why not otherwise, with
    /// how many pixels each entity covers in the view from there. Renders that view; changes
    /// nothing (the agent, the held object, the last frame are all as before). For planners:
    /// AI2-THOR has no such query, so an expert that uses it still acts only through steps.
    pub fn probe(&mut self, pose: AgentPose, action: &Action) -> Probe {
        if pose == self.agent {
            self.refresh_frame();
            let pixels = self
                .frame
                .as_ref()
                .map(|f| f.entity_pixel_counts(self.entities.len()))
                .unwrap_or_default();
            return Probe {
                outcome: self.validate(action).map(|_| ()),
                pixels,
            };
        }
        let saved = (
            self.agent,
            self.frame.take(),
            std::mem::take(&mut self.visible),
            self.stale,
        );
        self.agent = pose;
        self.move_held();
        let mut metadata = self.metadata();
        self.draw_current(&mut metadata);
        let pixels = self
            .frame
            .as_ref()
            .map(|f| f.entity_pixel_counts(self.entities.len()))
            .unwrap_or_default();
        let outcome = self.validate(action).map(|_| ());
        (self.agent, self.frame, self.visible, self.stale) = saved;
        self.move_held();
        Probe { outcome, pixels }
    }

    fn render_views(
        &mut self,
        metadata: &Metadata,
        cameras: &[Camera],
        recycled: Vec<Frame>,
    ) -> Option<Vec<Frame>> {
        let renderer = self.renderer.as_mut()?;
        let frame_scene = extract(&self.scene, &self.entities, &self.meshes, metadata);
        self.triangles = frame_scene.triangles(&self.meshes);
        match renderer.render(&frame_scene, &self.meshes, cameras, recycled) {
            Ok(frames) => Some(frames),
            Err(e) => {
                self.render_error = Some(e.to_string());
                None
            }
        }
    }

    /// The last rendering failure, if a frame could not be drawn (a lost GPU device, say).
    pub fn render_error(&self) -> Option<&str> {
        self.render_error.as_deref()
    }

    /// The agent's egocentric camera.
    pub fn camera(&self) -> Camera {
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

    /// The frame of the last step or reset (RGB, depth, instances); `None` when rendering is off.
    pub fn frame(&self) -> Option<&Frame> {
        self.frame.as_ref()
    }

    /// Triangles drawn for the last frame.
    pub fn triangles_drawn(&self) -> usize {
        self.triangles
    }

    /// The renderer in use, described (`cpu (2 threads)`, `gpu (...)`), or `None` when off.
    pub fn renderer_name(&self) -> Option<String> {
        self.renderer.as_ref().map(Renderer::describe)
    }

    /// The four surround views MCR-Agent perceives, as if after RotateLeft, RotateRight, LookUp
    /// and LookDown, rendered without changing any state. Empty when rendering is off.
    pub fn surround_views(&mut self) -> Vec<Frame> {
        let a = &self.config.agent;
        let c = self.camera();
        let cameras = [
            c.turned(-a.rotate_step_deg, 0.0),
            c.turned(a.rotate_step_deg, 0.0),
            c.turned(0.0, -a.horizon_step_deg),
            c.turned(0.0, a.horizon_step_deg),
        ];
        let metadata = self.metadata();
        self.render_views(&metadata, &cameras, Vec::new())
            .unwrap_or_default()
    }

    /// Renders the world from any camera, without changing state (for maps, debugging, tests).
    pub fn render_from(&mut self, cameras: &[Camera]) -> Vec<Frame> {
        let metadata = self.metadata();
        self.render_views(&metadata, cameras, Vec::new())
            .unwrap_or_default()
    }

    fn blocked_message(&self, action: &str, blocked: Blocked) -> String {
        match blocked {
            Blocked::NoFloor => format!("{action} failed: there is no floor there"),
            Blocked::By(BodyRef::Entity(i)) => {
                format!("{action} blocked by {}", self.entities[i].id)
            }
            Blocked::By(BodyRef::Wall(w)) => {
                format!(
                    "{action} blocked by a wall of room {:?}",
                    self.scene.rooms[self.scene.walls[w].room].name
                )
            }
            Blocked::By(BodyRef::Floor) => format!("{action} blocked by the floor"),
        }
    }

    /// Checks an action against the world without changing anything.
    fn validate(&self, action: &Action) -> Result<Effect, String> {
        let a = self.agent;
        let cfg = &self.config.agent;
        let step_to = |dir: Vec2| -> Result<Effect, String> {
            let to = a.position + dir * cfg.step_m;
            check_move(&self.physics, &self.scene, a.position, to, None)
                .map(|()| Effect::Agent(AgentPose { position: to, ..a }))
                .map_err(|b| self.blocked_message(action.name(), b))
        };
        match action {
            Action::MoveAhead => step_to(a.forward()),
            Action::MoveBack => step_to(-a.forward()),
            Action::MoveRight => step_to(a.right()),
            Action::MoveLeft => step_to(-a.right()),
            Action::RotateLeft => Ok(Effect::Agent(AgentPose {
                rotation_deg: wrap_deg(a.rotation_deg - cfg.rotate_step_deg),
                ..a
            })),
            Action::RotateRight => Ok(Effect::Agent(AgentPose {
                rotation_deg: wrap_deg(a.rotation_deg + cfg.rotate_step_deg),
                ..a
            })),
            Action::LookUp | Action::LookDown => {
                let sign = if matches!(action, Action::LookUp) {
                    -1.0
                } else {
                    1.0
                };
                let h = a.horizon_deg + sign * cfg.horizon_step_deg;
                if h < cfg.min_horizon_deg - 1e-3 || h > cfg.max_horizon_deg + 1e-3 {
                    Err(format!(
                        "{} failed: horizon {h}° would leave [{}°, {}°]",
                        action.name(),
                        cfg.min_horizon_deg,
                        cfg.max_horizon_deg
                    ))
                } else {
                    Ok(Effect::Agent(AgentPose {
                        horizon_deg: h,
                        ..a
                    }))
                }
            }
            Action::Teleport {
                x,
                z,
                rotation_deg,
                horizon_deg,
            } => {
                let values = [Some(*x), Some(*z), *rotation_deg, *horizon_deg];
                if values
                    .iter()
                    .flatten()
                    .any(|v| !v.is_finite() || v.abs() > crate::scene::MAX_COORD_M)
                {
                    return Err(
                        "Teleport failed: coordinates must be finite numbers within ±500".into(),
                    );
                }
                let h = horizon_deg.unwrap_or(a.horizon_deg);
                if h < cfg.min_horizon_deg || h > cfg.max_horizon_deg {
                    return Err(format!(
                        "Teleport failed: horizon {h}° outside [{}°, {}°]",
                        cfg.min_horizon_deg, cfg.max_horizon_deg
                    ));
                }
                let to = Vec2::new(*x, *z);
                check_stand(&self.physics, &self.scene, to, None)
                    .map_err(|b| self.blocked_message("Teleport", b))?;
                Ok(Effect::Agent(AgentPose {
                    position: to,
                    rotation_deg: wrap_deg(rotation_deg.unwrap_or(a.rotation_deg)),
                    horizon_deg: h,
                }))
            }
            Action::Done => Ok(Effect::Nothing),
            other => self.validate_interaction(other),
        }
    }

    fn apply(&mut self, effect: Effect) {
        match effect {
            Effect::Agent(pose) => {
                self.agent = pose;
                self.move_held();
            }
            Effect::Nothing => {}
            other => self.apply_interaction(other),
        }
    }

    /// The camera's position, metres.
    pub fn camera_position(&self) -> Vec3 {
        Vec3::new(
            self.agent.position.x,
            self.config.agent.camera_height_m,
            self.agent.position.y,
        )
    }

    /// Current pose of entity `i`.
    pub(super) fn pose(&self, i: usize) -> Pose {
        self.physics.entity_pose(i)
    }

    /// For every entity, the receptacle it rests in or on (held and sliced-away objects rest on
    /// nothing; they are not surfaces either).
    pub(super) fn parents(&self) -> Vec<Option<usize>> {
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
                        .surfaces_at(&poses[i])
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
        parents
    }

    /// A snapshot of the world: the agent and every object with its pose, states and containment.
    pub fn metadata(&self) -> Metadata {
        self.metadata_with(&self.parents())
    }

    fn metadata_with(&self, parents: &[Option<usize>]) -> Metadata {
        let n = self.entities.len();
        let poses: Vec<Pose> = (0..n).map(|i| self.pose(i)).collect();
        let camera = self.camera_position();
        let objects = (0..n)
            .map(|i| {
                let e = &self.entities[i];
                let t = self.object_type(i);
                let mut state = self.states[i];
                state.is_picked_up = Some(i) == self.held;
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
                    state,
                    parent_receptacles: parent_chain(parents, i)
                        .into_iter()
                        .map(|p| self.entities[p].id.clone())
                        .collect(),
                    receptacle_object_ids: (0..n)
                        .filter(|&j| parents[j] == Some(i))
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
}

/// Pairs each StoveKnob with a StoveBurner, in file order.
fn pair_knobs(scene: &Scene) -> Vec<(usize, usize)> {
    let of = |name: &str| -> Vec<usize> {
        (0..scene.entities.len())
            .filter(|&i| scene.object_type(i).name == name)
            .collect()
    };
    of("StoveKnob").into_iter().zip(of("StoveBurner")).collect()
}
