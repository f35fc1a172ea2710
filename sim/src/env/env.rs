//! The environment: reset a scene, step actions, observe.

use std::sync::Arc;

use glam::{Vec2, Vec3};

use super::env_config::EnvConfig;
use super::view::{Sight, View};
use super::world::{GridChange, World};
use crate::action::Action;
use crate::catalogue::ObjectType;
use crate::containment::Containment;
use crate::error::SimError;
use crate::navigation::{NavGraph, random_pose};
use crate::render::{Camera, Frame};
use crate::rng::Rng;
use crate::scene::{Entity, Scene};
use crate::state::ObjectState;
use crate::types::{AgentPose, Pose, wrap_deg};
use hearth_api::dataset::TrajData;
use hearth_api::{Metadata, StepResult};

/// What [`Env::probe`] found.
#[derive(Clone, Debug)]
pub struct Probe {
    /// Whether the action would succeed, or why not.
    pub outcome: Result<(), String>,
    /// Pixels of each entity in the view from the probed pose (empty when rendering is off).
    pub pixels: Vec<u32>,
}

/// One simulated household and one agent in it: the [`World`] (physics, entities, states, the
/// agent's body), its view (renderer, current frame, visibility) and the reachable grid, built on
/// first use and dropped when something moves.
///
/// A step reads top to bottom: validate the action → apply it → advance physics → state rules
/// → snapshot into metadata → render → visibility. A refused action changes nothing and returns
/// `success: false` with a message.
///
/// Reading the environment:
///
/// | read | what it gives | draws a frame |
/// |---|---|---|
/// | [`Env::metadata`] | the world's state: poses, states, containment (`visible: None`) | no |
/// | [`Env::observe`] | the same with AI2-THOR's visibility, as a step returns it | if stale |
/// | [`Env::frame`] | what the agent sees: RGB, depth, instance ids | if stale |
pub struct Env {
    world: World,
    view: View,
    nav: Option<NavGraph>,
}

impl Env {
    /// An environment on `scene`, reset with `seed`.
    pub fn new(config: EnvConfig, scene: Arc<Scene>, seed: u64) -> Result<Env, SimError> {
        config.agent.validate()?;
        let view = View::new(&config.render, &scene)?;
        let mut env = Env {
            world: World::new(config, scene, seed),
            view,
            nav: None,
        };
        env.start(seed);
        Ok(env)
    }

    /// Starts a new episode on `scene`: everything back to the scene's initial state. With
    /// `random_start`, the agent's pose is drawn from `seed`.
    pub fn reset(&mut self, scene: Arc<Scene>, seed: u64) -> Metadata {
        if !Arc::ptr_eq(&scene, &self.world.scene) {
            self.view.set_scene(&scene);
        }
        // Interactions may have moved, sliced or opened things: start from the scene again.
        self.world = World::new(self.world.config.clone(), scene, seed);
        self.start(seed)
    }

    /// Resets to the initial state of a recorded episode: its scene and seed, then the agent at
    /// `init_action` (without taking a step). Generation, evaluation and replay all start here.
    pub fn start_episode(&mut self, scene: Arc<Scene>, traj: &TrajData) -> Result<(), SimError> {
        self.reset(scene, traj.scene.random_seed);
        self.place_agent(traj.start())
            .map(|_| ())
            .map_err(|e| SimError::Dataset {
                path: traj.task_id.clone(),
                message: format!("start pose: {e}"),
            })
    }

    /// The episode's start: the grid dropped, the agent at the scene's start or (with
    /// `random_start`) at a reachable pose drawn from `seed`, the state rules applied.
    fn start(&mut self, seed: u64) -> Metadata {
        self.nav = None;
        if self.world.config.random_start {
            let cells = self.reachable_positions();
            let horizon = self.world.agent.horizon_deg;
            if let Some(pose) = random_pose(
                &cells,
                &self.world.config.agent,
                horizon,
                &mut Rng::new(seed),
            ) {
                self.world.agent = pose;
            }
        }
        // The state rules hold from the first observation on: what starts in a closed fridge
        // is cold at step 0, not after the first action.
        let parents = self.world.parents();
        self.world.apply_state_rules(&parents);
        self.snapshot_with(&parents)
    }

    /// The scene being simulated.
    pub fn scene(&self) -> &Arc<Scene> {
        &self.world.scene
    }

    /// The configuration.
    pub fn config(&self) -> &EnvConfig {
        &self.world.config
    }

    /// The seed of the current episode.
    pub fn seed(&self) -> u64 {
        self.world.seed
    }

    /// The agent's pose.
    pub fn agent(&self) -> AgentPose {
        self.world.agent
    }

    /// Puts the agent at `pose` as an episode's start, without taking a step (ALFRED's
    /// `init_action`). Refused, changing nothing, where the agent cannot stand or the horizon is
    /// out of range.
    pub fn place_agent(&mut self, pose: AgentPose) -> Result<Metadata, SimError> {
        self.world
            .check_placement(pose)
            .map_err(SimError::Placement)?;
        self.world.agent = AgentPose {
            rotation_deg: wrap_deg(pose.rotation_deg),
            ..pose
        };
        self.world.move_held();
        Ok(self.snapshot())
    }

    /// The reachable grid from the scene's start, built on first use and kept until something moves.
    pub fn nav_graph(&mut self) -> &NavGraph {
        let w = &self.world;
        self.nav.get_or_insert_with(|| {
            NavGraph::build(
                &w.physics,
                &w.scene,
                w.scene.agent_start.position,
                w.config.agent.step_m,
                None,
            )
        })
    }

    /// Grid positions the agent can walk to from the scene's start, sorted by (x, z)
    /// (AI2-THOR's GetReachablePositions).
    pub fn reachable_positions(&mut self) -> Vec<Vec2> {
        self.nav_graph().positions()
    }

    /// Takes one action.
    pub fn step(&mut self, action: &Action) -> StepResult {
        self.world.step_count += 1;
        // Interactions read visibility: make sure it describes this pose.
        let sight = if action.target().is_some() {
            self.view.sight(&self.world)
        } else {
            self.view.last()
        };
        let error = match self.world.validate(action, sight) {
            Ok(effect) => {
                if self.world.apply(effect) == GridChange::Changed {
                    self.nav = None;
                }
                None
            }
            Err(message) => Some(message),
        };
        self.world.physics.settle();
        // State rules change states, not poses: one containment pass serves them and the snapshot.
        let parents = self.world.parents();
        self.world.apply_state_rules(&parents);
        let metadata = self.snapshot_with(&parents);
        StepResult {
            action: action.clone(),
            success: error.is_none(),
            error,
            metadata,
        }
    }

    /// Snapshot → render → observation: the metadata, with visibility from the new frame
    /// (drawn now unless rendering is on demand).
    fn snapshot(&mut self) -> Metadata {
        let parents = self.world.parents();
        self.snapshot_with(&parents)
    }

    fn snapshot_with(&mut self, parents: &Containment) -> Metadata {
        let mut metadata = self.world.metadata_with(parents);
        self.view.mark_stale();
        if !self.world.config.render.on_demand {
            self.view.draw_current(&self.world, &mut metadata);
        }
        metadata
    }

    /// The world's state: the agent and every object with its pose, states and containment.
    /// `visible` is `None` here; [`Env::observe`] fills it in.
    pub fn metadata(&self) -> Metadata {
        self.world.metadata()
    }

    /// The metadata as a step returns it, with AI2-THOR's visibility from the current frame
    /// (drawn first if the world changed since the last one).
    pub fn observe(&mut self) -> Metadata {
        let mut m = self.world.metadata();
        if let Some(sight) = self.view.sight(&self.world) {
            for (o, v) in m.objects.iter_mut().zip(&sight.visible) {
                o.visible = Some(*v);
            }
        }
        m
    }

    /// What the agent sees now (RGB, depth, instance ids), drawn first if the world changed
    /// since the last frame; `None` when rendering is off.
    pub fn frame(&mut self) -> Option<&Frame> {
        self.view.sight(&self.world).map(|s| &s.frame)
    }

    /// Whether `action` would succeed if the agent stood at `pose`, and why not otherwise, with
    /// how many pixels each entity covers in the view from there. Renders that view into a frame
    /// of its own; changes nothing (the world sees the probe read-only, and the current frame is
    /// not touched). For planners: AI2-THOR has no such query, so an expert that uses it still
    /// acts only through steps.
    pub fn probe(&mut self, pose: AgentPose, action: &Action) -> Probe {
        let entities = self.world.entities.len();
        let pixels = |sight: Option<&Sight>| {
            sight
                .map(|s| s.frame.entity_pixel_counts(entities))
                .unwrap_or_default()
        };
        if pose == self.world.agent {
            let sight = self.view.sight(&self.world);
            return Probe {
                outcome: self.world.validate(action, sight).map(|_| ()),
                pixels: pixels(sight),
            };
        }
        let view = &mut self.view;
        self.world.with_agent_at(pose, |world| {
            let sight = view.sight_of(world);
            Probe {
                outcome: world.validate(action, sight.as_ref()).map(|_| ()),
                pixels: pixels(sight.as_ref()),
            }
        })
    }

    /// The catalogue entry of entity `i`.
    pub fn object_type(&self, i: usize) -> &ObjectType {
        self.world.object_type(i)
    }

    /// The episode's entities (the scene's, then any sliced pieces).
    pub fn entities(&self) -> &[Entity] {
        &self.world.entities
    }

    /// Current pose of entity `i` (bottom centre and yaw).
    pub fn object_pose(&self, i: usize) -> Pose {
        self.world.pose(i)
    }

    /// Current states of entity `i`.
    pub fn object_state(&self, i: usize) -> ObjectState {
        self.world.object_state(i)
    }

    /// The receptacles entity `i` rests in or on, nearest first (by index; the metadata's
    /// `parent_receptacles` names the same by id).
    pub fn parent_receptacles_of(&self, i: usize) -> Vec<usize> {
        self.world.parents().chain(i)
    }

    /// The entities resting directly in or on receptacle `r` (the metadata's
    /// `receptacle_object_ids`, by index).
    pub fn receptacle_contents_of(&self, r: usize) -> Vec<usize> {
        self.world.parents().direct(r)
    }

    /// Whether entity `i` was taken out of the world (sliced into pieces).
    pub fn is_removed(&self, i: usize) -> bool {
        self.world.removed[i]
    }

    /// Entity index of an object id.
    pub fn entity_index(&self, id: &str) -> Option<usize> {
        self.world.entity_index(id)
    }

    /// The object in the hand, if any.
    pub fn held(&self) -> Option<usize> {
        self.world.held
    }

    /// The last rendering failure, if a frame could not be drawn (a lost GPU device, say).
    pub fn render_error(&self) -> Option<&str> {
        self.view.render_error()
    }

    /// The agent's egocentric camera.
    pub fn camera(&self) -> Camera {
        self.world.camera()
    }

    /// The camera's position, metres.
    pub fn camera_position(&self) -> Vec3 {
        self.world.camera_position()
    }

    /// Triangles drawn for the last frame.
    pub fn triangles_drawn(&self) -> usize {
        self.view.triangles()
    }

    /// The renderer in use, described (`cpu (2 threads)`, `gpu (...)`), or `None` when off.
    pub fn renderer_name(&self) -> Option<String> {
        self.view.renderer_name()
    }

    /// The four surround views MCR-Agent perceives, as if after RotateLeft, RotateRight, LookUp
    /// and LookDown, rendered without changing any state. Empty when rendering is off.
    pub fn surround_views(&mut self) -> Vec<Frame> {
        let a = &self.world.config.agent;
        let c = self.world.camera();
        let cameras = [
            c.turned(-a.rotate_step_deg, 0.0),
            c.turned(a.rotate_step_deg, 0.0),
            c.turned(0.0, -a.horizon_step_deg),
            c.turned(0.0, a.horizon_step_deg),
        ];
        self.render_from(&cameras)
    }

    /// Renders the world from any camera, without changing state (for maps, debugging, tests).
    pub fn render_from(&mut self, cameras: &[Camera]) -> Vec<Frame> {
        let metadata = self.world.metadata();
        self.view
            .render(&self.world, &metadata, cameras, Vec::new())
            .unwrap_or_default()
    }
}
