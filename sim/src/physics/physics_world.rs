//! The rapier world built from a scene. The only file in Hearth that talks to rapier.

use glam::{Quat, Vec2, Vec3};
use rapier3d::parry::query::ShapeCastOptions;
use rapier3d::parry::shape::{Capsule, Cuboid};
use rapier3d::prelude as rp;
use serde::{Deserialize, Serialize};

use super::body_ref::BodyRef;
use crate::geometry::OrientedBox;
use crate::scene::{EntityKind, Scene};
use crate::types::Pose;

/// Physics settings. Fixed time step: the simulation never reads the clock.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsConfig {
    /// Time step in seconds. Default: 1/60.
    pub dt_s: f32,
    /// Most steps one settle (at load, after an action) may take. Default: 600 (10 s).
    pub max_settle_steps: u32,
    /// Speed below which a body counts as at rest, m/s (and rad/s). Default: 0.005.
    pub rest_speed: f32,
    /// Consecutive steps all bodies must be at rest before settling ends. Default: 10.
    pub rest_steps: u32,
    /// Friction coefficient of every collider. Default: 0.8.
    pub friction: f32,
}

impl Default for PhysicsConfig {
    fn default() -> Self {
        PhysicsConfig {
            dt_s: 1.0 / 60.0,
            max_settle_steps: 600,
            rest_speed: 0.005,
            rest_steps: 10,
            friction: 0.8,
        }
    }
}

/// The agent's collision shape: a vertical capsule standing just above the floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AgentShape {
    /// Capsule radius, metres.
    pub radius_m: f32,
    /// Height of the capsule's top above the floor, metres.
    pub height_m: f32,
    /// Gap between the floor and the capsule's bottom, metres.
    pub clearance_m: f32,
}

/// How a settle ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SettleOutcome {
    /// Steps simulated.
    pub steps: u32,
    /// Whether every dynamic body came to rest.
    pub at_rest: bool,
}

/// A rapier world holding a scene's floor, walls, furniture (fixed) and objects (dynamic).
pub struct PhysicsWorld {
    world: rp::PhysicsWorld,
    config: PhysicsConfig,
    bodies: Vec<rp::RigidBodyHandle>,
    /// Every collider of each entity (one for plain entities, one per box for articulated ones).
    colliders: Vec<Vec<rp::ColliderHandle>>,
    /// For articulated entities, the body of each joint's moving link: fixed, and moved
    /// only by teleporting it to the joint's pose (a kinematic body let objects resting on a
    /// closed drawer's tray fall through it while flagged asleep).
    joint_bodies: Vec<Vec<rp::RigidBodyHandle>>,
    /// Set by any pose change: the next settle steps at least once so scene queries see it.
    dirty: bool,
    /// Half heights of entity boxes, to convert between body centres and bottom-centre poses.
    half_heights: Vec<f32>,
    dynamic: Vec<usize>,
    agent: Capsule,
    agent_clearance_m: f32,
    agent_half_span_m: f32,
}

fn to_rp_pose(b: &OrientedBox) -> rp::Pose {
    rp::Pose::from_parts(b.center, Quat::from_rotation_y(b.yaw_deg.to_radians()))
}

/// Yaw of a rotation that turns only about +y (x and z rotations are locked).
fn yaw_deg_of(q: Quat) -> f32 {
    let f = q * Vec3::Z;
    crate::types::wrap_deg(f.x.atan2(f.z).to_degrees())
}

impl PhysicsWorld {
    /// Builds the world for `scene` with every entity at its scene pose.
    pub fn build(scene: &Scene, config: &PhysicsConfig, agent: AgentShape) -> PhysicsWorld {
        let mut world = rp::PhysicsWorld::new();
        world.integration_parameters.dt = config.dt_s;
        let friction = config.friction;

        let (lo, hi) = scene.floor_bounds();
        let centre = (lo + hi) * 0.5;
        let half = (hi - lo) * 0.5 + Vec2::splat(1.0);
        world.insert(
            rp::RigidBodyBuilder::fixed().translation(Vec3::new(centre.x, -0.1, centre.y)),
            rp::ColliderBuilder::cuboid(half.x, 0.1, half.y)
                .friction(friction)
                .user_data(BodyRef::Floor.to_user_data()),
        );
        for (i, wall) in scene.walls.iter().enumerate() {
            let h = wall.bounds.half_extents;
            world.insert(
                rp::RigidBodyBuilder::fixed().pose(to_rp_pose(&wall.bounds)),
                rp::ColliderBuilder::cuboid(h.x, h.y, h.z)
                    .friction(friction)
                    .user_data(BodyRef::Wall(i).to_user_data()),
            );
        }
        let mut bodies = Vec::new();
        let mut colliders = Vec::new();
        let mut joint_bodies = Vec::new();
        let mut half_heights = Vec::new();
        let mut dynamic = Vec::new();
        for (i, e) in scene.entities.iter().enumerate() {
            let (body, cols, joints) =
                insert_entity(&mut world, i, e, e.initial_state.is_open, friction);
            if e.kind == EntityKind::Object {
                dynamic.push(i);
            }
            bodies.push(body);
            colliders.push(cols);
            joint_bodies.push(joints);
            half_heights.push(e.size_m.y * 0.5);
        }
        // Scene queries read the broad phase, which only a physics step fills (a collision-only
        // pass leaves new bodies out of the island manager, which rapier later trips over).
        // Without gravity, one step moves nothing that rests where it was placed.
        let gravity = world.gravity;
        world.gravity = Vec3::ZERO;
        world.step();
        world.gravity = gravity;
        let half_span = ((agent.height_m - agent.clearance_m) * 0.5 - agent.radius_m).max(0.0);
        PhysicsWorld {
            world,
            config: config.clone(),
            bodies,
            colliders,
            joint_bodies,
            dirty: false,
            half_heights,
            dynamic,
            agent: Capsule::new_y(half_span, agent.radius_m),
            agent_clearance_m: agent.clearance_m,
            agent_half_span_m: half_span,
        }
    }

    /// Steps until every dynamic body has been at rest for `rest_steps` consecutive steps
    /// (then puts them to sleep), or `max_settle_steps` have passed.
    pub fn settle(&mut self) -> SettleOutcome {
        let mut calm = 0;
        let mut steps = 0;
        if self.dirty {
            self.world.step();
            steps += 1;
            self.dirty = false;
        }
        if self.all_asleep() {
            return SettleOutcome {
                steps,
                at_rest: true,
            };
        }
        while steps < self.config.max_settle_steps {
            self.world.step();
            steps += 1;
            if self.all_slow() {
                calm += 1;
                if calm >= self.config.rest_steps {
                    self.sleep_all();
                    return SettleOutcome {
                        steps,
                        at_rest: true,
                    };
                }
            } else {
                calm = 0;
            }
        }
        SettleOutcome {
            steps,
            at_rest: false,
        }
    }

    /// Puts every dynamic body to sleep: for worlds built from an already settled scene.
    pub fn sleep_all(&mut self) {
        for &i in &self.dynamic {
            if let Some(b) = self.world.bodies.get_mut(self.bodies[i]) {
                b.sleep();
            }
        }
    }

    fn all_asleep(&self) -> bool {
        self.dynamic.iter().all(|&i| {
            self.world
                .bodies
                .get(self.bodies[i])
                .is_none_or(|b| b.is_sleeping())
        })
    }

    fn all_slow(&self) -> bool {
        let v = self.config.rest_speed;
        self.dynamic.iter().all(|&i| {
            self.world.bodies.get(self.bodies[i]).is_none_or(|b| {
                b.is_sleeping() || (b.linvel().length() < v && b.angvel().length() < v)
            })
        })
    }

    /// Entity `i`'s current pose (centre of its bottom face and yaw).
    pub fn entity_pose(&self, i: usize) -> Pose {
        let b = &self.world.bodies[self.bodies[i]];
        let p = b.position();
        Pose {
            position: p.translation - Vec3::new(0.0, self.half_heights[i], 0.0),
            yaw_deg: yaw_deg_of(p.rotation),
        }
    }

    /// Whether entity `i` is a dynamic body still moving.
    pub fn is_moving(&self, i: usize) -> bool {
        let b = &self.world.bodies[self.bodies[i]];
        b.is_dynamic() && !b.is_sleeping()
    }

    /// Entities whose boxes, shrunk by `tolerance_m` on every side, intersect entity `i`'s
    /// box or a wall: what "inside a wall" and "inside each other" mean.
    pub fn penetrations(&self, i: usize, tolerance_m: f32) -> Vec<BodyRef> {
        let own = &self.colliders[i];
        let keep = |h: rp::ColliderHandle, c: &rp::Collider| c.is_enabled() && !own.contains(&h);
        let filter = rp::QueryFilter::default().predicate(&keep);
        let qp = self.world.query_pipeline_with_filter(filter);
        let mut hits = Vec::new();
        for &h in own {
            let collider = &self.world.colliders[h];
            let Some(cuboid) = collider.shape().as_cuboid() else {
                continue;
            };
            let shrunk = Cuboid::new(
                (cuboid.half_extents - Vec3::splat(tolerance_m)).max(Vec3::splat(0.001)),
            );
            hits.extend(
                qp.intersect_shape(*collider.position(), &shrunk)
                    .map(|(_, c)| BodyRef::from_user_data(c.user_data))
                    .filter(|b| *b != BodyRef::Floor),
            );
        }
        hits.sort();
        hits.dedup();
        hits
    }

    /// What a box (shrunk by `tolerance_m`) would intersect, ignoring the colliders of `ignore`.
    pub fn box_blockers(
        &self,
        b: &OrientedBox,
        tolerance_m: f32,
        ignore: &[usize],
    ) -> Vec<BodyRef> {
        let skip: Vec<rp::ColliderHandle> = ignore
            .iter()
            .flat_map(|&i| self.colliders[i].iter().copied())
            .collect();
        let keep = |h: rp::ColliderHandle, c: &rp::Collider| c.is_enabled() && !skip.contains(&h);
        let filter = rp::QueryFilter::default().predicate(&keep);
        let shrunk =
            Cuboid::new((b.half_extents - Vec3::splat(tolerance_m)).max(Vec3::splat(0.001)));
        let mut hits: Vec<BodyRef> = self
            .world
            .query_pipeline_with_filter(filter)
            .intersect_shape(to_rp_pose(b), &shrunk)
            .map(|(_, c)| BodyRef::from_user_data(c.user_data))
            .collect();
        hits.sort();
        hits.dedup();
        hits
    }

    /// Moves entity `i` to `pose` (its bottom-face centre and yaw) and wakes it.
    pub fn set_entity_pose(&mut self, i: usize, pose: &Pose) {
        let centre = pose.position + Vec3::new(0.0, self.half_heights[i], 0.0);
        let p = rp::Pose::from_parts(centre, Quat::from_rotation_y(pose.yaw_deg.to_radians()));
        if let Some(b) = self.world.bodies.get_mut(self.bodies[i]) {
            b.set_position(p, true);
            b.set_linvel(Vec3::ZERO, true);
            b.set_angvel(Vec3::ZERO, true);
        }
        self.dirty = true;
    }

    /// Takes entity `i` out of the simulation (held in the hand, or sliced away): its body stops
    /// moving and its colliders stop colliding and answering queries. `false` puts it back.
    pub fn set_detached(&mut self, i: usize, detached: bool) {
        let kind = if detached {
            rp::RigidBodyType::KinematicPositionBased
        } else {
            rp::RigidBodyType::Dynamic
        };
        if let Some(b) = self.world.bodies.get_mut(self.bodies[i])
            && b.body_type() != rp::RigidBodyType::Fixed
        {
            b.set_body_type(kind, true);
        }
        for &h in &self.colliders[i] {
            if let Some(c) = self.world.colliders.get_mut(h) {
                c.set_enabled(!detached);
            }
        }
        self.dirty = true;
    }

    /// Adds a new dynamic object (a sliced piece) at its pose; returns its entity index, which
    /// must be the next one after the entities already there.
    pub fn add_object(&mut self, e: &crate::scene::Entity) -> usize {
        let i = self.bodies.len();
        let (body, cols, joints) =
            insert_entity(&mut self.world, i, e, false, self.config.friction);
        self.bodies.push(body);
        self.colliders.push(cols);
        self.joint_bodies.push(joints);
        self.half_heights.push(e.size_m.y * 0.5);
        self.dynamic.push(i);
        self.dirty = true;
        i
    }

    /// Poses the moving links of articulated entity `e` (index `i`) with its joints at `openness`.
    pub fn set_openness(&mut self, i: usize, e: &crate::scene::Entity, openness: f32) {
        let Some(model) = e.model.as_ref().filter(|_| e.kind == EntityKind::Furniture) else {
            return;
        };
        let pose = self.entity_pose(i);
        for (k, j) in model.joints.iter().enumerate() {
            let frame = joint_frame(&pose, model, j, e.size_m, openness);
            if let Some(b) = self.world.bodies.get_mut(self.joint_bodies[i][k]) {
                b.set_position(frame, true);
            }
        }
        // Objects the door now touches must wake up to be pushed clear.
        self.world.wake_up_all(true);
        self.dirty = true;
    }

    fn agent_pose_at(&self, p: Vec2) -> rp::Pose {
        let y = self.agent_clearance_m + self.agent.radius + self.agent_half_span_m;
        rp::Pose::from_translation(Vec3::new(p.x, y, p.y))
    }

    /// What the agent's body would intersect standing at `p` (x, z), ignoring `ignore`.
    pub fn agent_blocker_at(&self, p: Vec2, ignore: Option<usize>) -> Option<BodyRef> {
        let skip: &[rp::ColliderHandle] = ignore.map_or(&[], |i| &self.colliders[i]);
        let keep = |h: rp::ColliderHandle, c: &rp::Collider| c.is_enabled() && !skip.contains(&h);
        let filter = rp::QueryFilter::default().predicate(&keep);
        let qp = self.world.query_pipeline_with_filter(filter);
        let mut hits: Vec<BodyRef> = qp
            .intersect_shape(self.agent_pose_at(p), &self.agent)
            .map(|(_, c)| BodyRef::from_user_data(c.user_data))
            .collect();
        hits.sort();
        hits.into_iter().find(|b| *b != BodyRef::Floor)
    }

    /// The first thing the agent's body hits sliding in a straight line from `from` to `to`,
    /// or what it would intersect at `to`. `None` means the whole move is free.
    pub fn agent_sweep(&self, from: Vec2, to: Vec2, ignore: Option<usize>) -> Option<BodyRef> {
        let skip: &[rp::ColliderHandle] = ignore.map_or(&[], |i| &self.colliders[i]);
        let keep = |h: rp::ColliderHandle, c: &rp::Collider| c.is_enabled() && !skip.contains(&h);
        let filter = rp::QueryFilter::default().predicate(&keep);
        let start = self.agent_pose_at(from);
        let delta = to - from;
        let options = ShapeCastOptions {
            max_time_of_impact: 1.0,
            target_distance: 0.0,
            stop_at_penetration: false,
            compute_impact_geometry_on_penetration: false,
        };
        let qp = self.world.query_pipeline_with_filter(filter);
        if let Some((handle, _)) = qp.cast_shape(
            &start,
            Vec3::new(delta.x, 0.0, delta.y),
            &self.agent,
            options,
        ) {
            let b = BodyRef::from_user_data(self.world.colliders[handle].user_data);
            if b != BodyRef::Floor {
                return Some(b);
            }
        }
        self.agent_blocker_at(to, ignore)
    }
}

/// The pose of joint `j`'s frame (its moving link's body) for an entity at `pose`.
fn joint_frame(
    pose: &Pose,
    model: &crate::articulation::ArticulatedModel,
    j: &crate::articulation::ModelJoint,
    size_m: Vec3,
    openness: f32,
) -> rp::Pose {
    let (offset, rotation) = j.frame(model.scale_for(size_m), openness);
    rp::Pose::from_parts(
        pose.transform_point(offset),
        Quat::from_rotation_y(pose.yaw_deg.to_radians()) * rotation,
    )
}

/// Inserts entity `i`: a fixed body for furniture (with one collider per box of an articulated
/// model's root link, and a fixed body per joint that only teleports), a dynamic one for objects.
fn insert_entity(
    world: &mut rp::PhysicsWorld,
    i: usize,
    e: &crate::scene::Entity,
    open: bool,
    friction: f32,
) -> (
    rp::RigidBodyHandle,
    Vec<rp::ColliderHandle>,
    Vec<rp::RigidBodyHandle>,
) {
    let tag = BodyRef::Entity(i).to_user_data();
    let cuboid = |half: Vec3| {
        rp::ColliderBuilder::cuboid(half.x, half.y, half.z)
            .friction(friction)
            .restitution(0.0)
            .density(300.0)
            .user_data(tag)
    };
    // Pickupable articulated objects (a box with a lid, a laptop) move as one box; only their
    // drawing shows the lid.
    let model = e.model.as_ref().filter(|_| e.kind == EntityKind::Furniture);
    let Some(model) = model else {
        let b = e.bounds();
        let builder = match e.kind {
            EntityKind::Furniture => rp::RigidBodyBuilder::fixed(),
            EntityKind::Object => rp::RigidBodyBuilder::dynamic()
                .enabled_rotations(false, true, false)
                .can_sleep(true),
        };
        let (body, col) = world.insert(builder.pose(to_rp_pose(&b)), cuboid(b.half_extents));
        return (body, vec![col], Vec::new());
    };
    // The body's frame is the entity's pose (bottom centre); box offsets are local to it.
    let scale = model.scale_for(e.size_m);
    let half_y = e.size_m.y * 0.5;
    let base = rp::Pose::from_parts(
        e.pose.position + Vec3::new(0.0, half_y, 0.0),
        Quat::from_rotation_y(e.pose.yaw_deg.to_radians()),
    );
    let body = world.insert_body(rp::RigidBodyBuilder::fixed().pose(base));
    let mut cols = Vec::new();
    for b in &model.links[0].boxes {
        let local = rp::Pose::from_translation(b.centre * scale - Vec3::new(0.0, half_y, 0.0));
        cols.push(
            world.insert_collider(cuboid(b.half_extents * scale).position(local), Some(body)),
        );
    }
    let mut joints = Vec::new();
    for j in &model.joints {
        let frame = joint_frame(&e.pose, model, j, e.size_m, if open { 1.0 } else { 0.0 });
        let jb = world.insert_body(rp::RigidBodyBuilder::fixed().pose(frame));
        for b in &model.links[j.child].boxes {
            let local = rp::Pose::from_translation(b.centre * scale);
            cols.push(
                world.insert_collider(cuboid(b.half_extents * scale).position(local), Some(jb)),
            );
        }
        joints.push(jb);
    }
    (body, cols, joints)
}
