//! Interactions: pick up, put, open, close, toggle and slice, by object id or by mask.
//! Validation reads the world and says why an action cannot be done; application changes it.

use glam::Vec3;

use super::view::Sight;
use super::world::{Effect, GridChange, World};
use crate::action::{Action, Mask, Target};
use crate::physics::BodyRef;
use crate::scene::{Entity, EntityKind};
use crate::types::{ObjectId, Pose, sin_cos_deg};

/// Grid spacing of the spots PutObject tries on a surface, metres.
const PUT_SPACING_M: f32 = 0.03;
/// How far a placed object may sink into its neighbours and still count as free, metres.
const PUT_TOLERANCE_M: f32 = 0.003;

impl World {
    /// The entity an interaction names: by id, or by ALFRED's mask rule over the current frame.
    fn resolve_target(&self, target: &Target, sight: Option<&Sight>) -> Result<usize, String> {
        match target {
            Target::ObjectId(id) => match self.entity_index(id) {
                Some(i) if !self.removed[i] => Ok(i),
                _ => Err(format!("no object {id:?} in this scene")),
            },
            Target::Mask(mask) => self.resolve_mask(mask, sight),
        }
    }

    /// ALFRED's rule: IoU of the mask with every instance; the held object is dropped, only
    /// interactable types are kept; the best IoU wins (ties: the lower index). No minimum IoU.
    fn resolve_mask(&self, mask: &Mask, sight: Option<&Sight>) -> Result<usize, String> {
        let frame = &sight.ok_or("masks need rendering on")?.frame;
        if (mask.width, mask.height) != (frame.width, frame.height) {
            return Err(format!(
                "bad interact mask: {}x{} does not match the {}x{} frame",
                mask.width, mask.height, frame.width, frame.height
            ));
        }
        let bits = mask.to_bitmap();
        let n = self.entities.len();
        let mut inter = vec![0u32; n];
        let mut area = vec![0u32; n];
        let mut mask_area = 0u32;
        for (&b, &id) in bits.iter().zip(&frame.instance) {
            mask_area += u32::from(b != 0);
            if let Some(i) = id.entity_index().filter(|&i| i < n) {
                area[i] += 1;
                inter[i] += u32::from(b != 0);
            }
        }
        (0..n)
            .filter(|&i| {
                inter[i] > 0 && Some(i) != self.held && self.object_type(i).is_interactable()
            })
            .map(|i| (inter[i] as f64 / (area[i] + mask_area - inter[i]) as f64, i))
            .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)))
            .map(|(_, i)| i)
            .ok_or_else(|| {
                "bad interact mask: it covers no object that can be interacted with".to_string()
            })
    }

    /// AI2-THOR's precondition: visible in the current frame and within reach.
    fn check_reachable(&self, verb: &str, i: usize, sight: Option<&Sight>) -> Result<(), String> {
        let id = &self.entities[i].id;
        let distance = self.entities[i]
            .bounds_at(&self.pose(i))
            .distance(self.camera_position());
        let reach = self.config.agent.visibility_distance_m;
        if distance > reach {
            return Err(format!(
                "{verb} failed: {id} is too far ({distance:.2} m; reach is {reach} m)"
            ));
        }
        if sight.and_then(|s| s.visible.get(i)) != Some(&true) {
            return Err(format!("{verb} failed: {id} is not visible"));
        }
        Ok(())
    }

    /// The closed openable receptacle `i` is inside, if any.
    fn enclosed_by(&self, i: usize) -> Option<usize> {
        self.parents()
            .chain(i)
            .into_iter()
            .find(|&p| self.object_type(p).openable && !self.states[p].is_open)
    }

    pub(super) fn validate_interaction(
        &self,
        action: &Action,
        sight: Option<&Sight>,
    ) -> Result<Effect, String> {
        let verb = action.name();
        let target = action
            .target()
            .ok_or_else(|| format!("{verb} is not an interaction"))?;
        let i = self
            .resolve_target(target, sight)
            .map_err(|e| format!("{verb} failed: {e}"))?;
        let t = self.object_type(i);
        let id = self.entities[i].id.clone();
        if Some(i) == self.held
            && !matches!(
                action,
                Action::OpenObject { .. }
                    | Action::CloseObject { .. }
                    | Action::ToggleObjectOn { .. }
                    | Action::ToggleObjectOff { .. }
            )
        {
            return Err(format!("{verb} failed: {id} is in the hand"));
        }
        if Some(i) != self.held {
            self.check_reachable(verb, i, sight)?;
        }
        match action {
            Action::PickupObject { .. } => {
                if !t.pickupable {
                    return Err(format!("PickupObject failed: {id} is not pickupable"));
                }
                if let Some(h) = self.held {
                    return Err(format!(
                        "PickupObject failed: the hand is full (holding {})",
                        self.entities[h].id
                    ));
                }
                if let Some(p) = self.enclosed_by(i) {
                    return Err(format!(
                        "PickupObject failed: {id} is inside {}, which is closed",
                        self.entities[p].id
                    ));
                }
                Ok(Effect::Pickup(i))
            }
            Action::PutObject { .. } => {
                let Some(h) = self.held else {
                    return Err("PutObject failed: the hand is empty".into());
                };
                let held_type = &self.object_type(h).name;
                if !t.is_receptacle() {
                    return Err(format!("PutObject failed: {id} is not a receptacle"));
                }
                if !t.accepts(held_type) {
                    return Err(format!(
                        "PutObject failed: {id} does not accept {held_type}"
                    ));
                }
                if t.openable && !self.states[i].is_open {
                    return Err(format!("PutObject failed: {id} is closed"));
                }
                if self.carried.iter().any(|c| c.0 == i) {
                    return Err(format!("PutObject failed: {id} is being carried"));
                }
                let pose = self.free_spot(i, h).ok_or_else(|| {
                    format!(
                        "PutObject failed: no room for {} in or on {id}",
                        self.entities[h].id
                    )
                })?;
                Ok(Effect::Put(pose))
            }
            Action::OpenObject { .. } | Action::CloseObject { .. } => {
                let open = matches!(action, Action::OpenObject { .. });
                if !t.openable {
                    return Err(format!("{verb} failed: {id} cannot be opened or closed"));
                }
                if self.states[i].is_open == open {
                    return Err(format!(
                        "{verb} failed: {id} is already {}",
                        if open { "open" } else { "closed" }
                    ));
                }
                if let Some(p) = self.enclosed_by(i) {
                    return Err(format!(
                        "{verb} failed: {id} is inside {}, which is closed",
                        self.entities[p].id
                    ));
                }
                if open && self.door_hits_agent(i) {
                    return Err(format!(
                        "OpenObject failed: {id} would hit the agent; step back first"
                    ));
                }
                Ok(Effect::Open(i, open))
            }
            Action::ToggleObjectOn { .. } | Action::ToggleObjectOff { .. } => {
                let on = matches!(action, Action::ToggleObjectOn { .. });
                if !t.toggleable {
                    return Err(format!("{verb} failed: {id} cannot be switched on or off"));
                }
                if self.states[i].is_on == on {
                    return Err(format!(
                        "{verb} failed: {id} is already {}",
                        if on { "on" } else { "off" }
                    ));
                }
                Ok(Effect::Toggle(i, on))
            }
            Action::SliceObject { .. } => {
                if !t.sliceable {
                    return Err(format!("SliceObject failed: {id} cannot be sliced"));
                }
                if self.states[i].is_sliced {
                    return Err(format!("SliceObject failed: {id} is already sliced"));
                }
                if !self.held.is_some_and(|h| self.object_type(h).cuts) {
                    return Err("SliceObject failed: no knife in hand".into());
                }
                if self
                    .scene
                    .catalogue
                    .sliced_type_of(self.entities[i].type_index)
                    .is_none()
                {
                    return Err(format!(
                        "SliceObject failed: the catalogue has no sliced type for {}",
                        t.name
                    ));
                }
                Ok(Effect::Slice(i))
            }
            _ => Err(format!("{verb} is not an interaction")),
        }
    }

    /// Whether opening articulated entity `i` would sweep its door through the agent's body.
    fn door_hits_agent(&self, i: usize) -> bool {
        let e = &self.entities[i];
        if e.model.is_none() || e.kind != EntityKind::Furniture {
            return false;
        }
        let pose = self.pose(i);
        let a = self.agent.position;
        let cfg = &self.config.agent;
        (1..=4).any(|k| {
            e.parts_at(&pose, k as f32 / 4.0)
                .iter()
                .filter(|(link, _, _)| *link != 0)
                .any(|(_, b, _)| {
                    let y = b.center.y.clamp(cfg.clearance_m, cfg.height_m);
                    b.distance(Vec3::new(a.x, y, a.y)) < cfg.radius_m
                })
        })
    }

    /// A free pose for the held object `h` on a surface of receptacle `r`: the spot nearest the
    /// camera where its box touches nothing (so that it stays within reach, on the shelf at eye
    /// level rather than the one at the floor).
    fn free_spot(&self, r: usize, h: usize) -> Option<Pose> {
        let rpose = self.pose(r);
        let held = &self.entities[h];
        let half = held.size_m * 0.5;
        let ignore: Vec<usize> = std::iter::once(h)
            .chain(self.carried.iter().map(|c| c.0))
            .collect();
        let camera = self.camera_position();
        let mut candidates: Vec<(f32, Pose)> = Vec::new();
        for s in self.entities[r].surfaces_at(&rpose, self.openness(r)) {
            // Along the surface's axes, then turned a quarter: a long spatula fits a narrow
            // shelf lengthwise.
            let turns = [
                (0.0, Vec3::new(half.x, 0.0, half.z)),
                (90.0, Vec3::new(half.z, 0.0, half.x)),
            ];
            let fits = |foot: Vec3| foot.x <= s.half_extents.x && foot.z <= s.half_extents.z;
            let any_fits = turns.iter().any(|(_, f)| fits(*f));
            for (k, &(turn_deg, foot)) in turns.iter().enumerate() {
                // A square footprint needs no turn; one that fits neither way gets the centre.
                if (k == 1 && (half.x - half.z).abs() < 1e-4) || (any_fits && !fits(foot)) {
                    continue;
                }
                let room = (s.half_extents - foot).max(Vec3::ZERO);
                // At most 81 spots along each side: long counters get a coarser grid, not a
                // shorter one.
                let spacing = |extent: f32| PUT_SPACING_M.max(extent / 40.0);
                let (sx, sz) = (spacing(room.x), spacing(room.z));
                let (nx, nz) = ((room.x / sx).floor() as i32, (room.z / sz).floor() as i32);
                for ix in -nx..=nx {
                    for iz in -nz..=nz {
                        let local = Vec3::new(ix as f32 * sx, s.half_extents.y, iz as f32 * sz);
                        let on = Pose {
                            position: s.center,
                            yaw_deg: s.yaw_deg,
                        }
                        .transform_point(local)
                            + Vec3::new(0.0, 0.001, 0.0);
                        let d = (on + Vec3::new(0.0, half.y, 0.0)).distance(camera);
                        candidates.push((
                            d + turn_deg * 1e-4,
                            Pose {
                                position: on,
                                yaw_deg: s.yaw_deg + turn_deg,
                            },
                        ));
                    }
                }
            }
        }
        candidates.sort_by(|a, b| {
            a.0.total_cmp(&b.0)
                .then(a.1.position.x.total_cmp(&b.1.position.x))
                .then(a.1.position.z.total_cmp(&b.1.position.z))
        });
        candidates.into_iter().map(|(_, p)| p).find(|p| {
            let b = held.bounds_at(p);
            self.physics
                .box_blockers(&b, PUT_TOLERANCE_M, &ignore)
                .iter()
                .all(|hit| *hit == BodyRef::Floor)
        })
    }

    /// Where the hand holds things: in front of the camera, below eye level.
    fn hand_pose(&self) -> Pose {
        let (s, c) = sin_cos_deg(self.agent.rotation_deg);
        let cam = self.camera_position();
        Pose {
            position: Vec3::new(cam.x + s * 0.45, cam.y - 0.45, cam.z + c * 0.45),
            yaw_deg: self.agent.rotation_deg + self.held_yaw_deg,
        }
    }

    /// Moves the held object (and what it carries) to the hand.
    pub(super) fn move_held(&mut self) {
        let Some(h) = self.held else { return };
        let hand = self.hand_pose();
        self.physics.set_entity_pose(h, &hand);
        for k in 0..self.carried.len() {
            let (c, local) = self.carried[k];
            let pose = Pose {
                position: hand.transform_point(local.position),
                yaw_deg: hand.yaw_deg + local.yaw_deg,
            };
            self.physics.set_entity_pose(c, &pose);
        }
    }

    pub(super) fn apply_interaction(&mut self, effect: Effect) -> GridChange {
        match effect {
            Effect::Pickup(i) => {
                let parents = self.parents();
                let pose = self.pose(i);
                let carried = parents.contents(i);
                self.carried = carried
                    .into_iter()
                    .map(|j| {
                        let p = self.pose(j);
                        (
                            j,
                            Pose {
                                position: pose.inverse_transform_point(p.position),
                                yaw_deg: p.yaw_deg - pose.yaw_deg,
                            },
                        )
                    })
                    .collect();
                self.held = Some(i);
                self.held_yaw_deg = pose.yaw_deg - self.agent.rotation_deg;
                self.physics.set_detached(i, true);
                for k in 0..self.carried.len() {
                    self.physics.set_detached(self.carried[k].0, true);
                }
                self.move_held();
                // Taking an object can only free space; the reachable grid changes only when it
                // stood on the floor itself (objects on furniture lie within its footprint).
                if parents.parents[i].is_none() {
                    return GridChange::Changed;
                }
            }
            Effect::Put(pose) => {
                let Some(h) = self.held.take() else {
                    return GridChange::Unchanged;
                };
                self.physics.set_entity_pose(h, &pose);
                self.physics.set_detached(h, false);
                for (c, local) in std::mem::take(&mut self.carried) {
                    let p = Pose {
                        position: pose.transform_point(local.position),
                        yaw_deg: pose.yaw_deg + local.yaw_deg,
                    };
                    self.physics.set_entity_pose(c, &p);
                    self.physics.set_detached(c, false);
                }
                // The spot lies within the receptacle's surface, inside its footprint, so the
                // reachable grid stays as it was.
            }
            Effect::Open(i, open) => {
                self.open(i, open);
                return GridChange::Changed;
            }
            Effect::Toggle(i, on) => {
                self.states[i].is_on = on;
                if let Some(&(_, burner)) = self.knob_burner.iter().find(|(k, _)| *k == i) {
                    self.states[burner].is_on = on;
                }
            }
            Effect::Slice(i) => self.slice(i),
            Effect::Agent(_) | Effect::Nothing => {}
        }
        GridChange::Unchanged
    }

    /// Opens (or closes) entity `i`; what lies in a drawer slides out (or in) with its tray.
    fn open(&mut self, i: usize, open: bool) {
        let parents = self.parents();
        let from = self.openness(i);
        self.states[i].is_open = open;
        let to = self.openness(i);
        let e = self.entities[i].clone();
        let pose = self.pose(i);
        let slides = e.slide_between(&pose, from, to);
        self.physics.set_openness(i, &e, to);
        if slides.is_empty() {
            return;
        }
        // All the tray's links move together in Hearth's drawers; contents move by the largest.
        let delta = slides
            .iter()
            .map(|(_, d)| *d)
            .max_by(|a, b| a.length().total_cmp(&b.length()))
            .unwrap_or(Vec3::ZERO);
        for j in parents.contents(i) {
            let mut p = self.pose(j);
            p.position += delta;
            self.physics.set_entity_pose(j, &p);
        }
    }

    /// Replaces entity `i` by pieces of its sliced type laid side by side along its longest
    /// horizontal axis (an egg cracks into one).
    fn slice(&mut self, i: usize) {
        let catalogue = self.scene.catalogue.clone();
        let Some(piece_type) = catalogue.sliced_type_of(self.entities[i].type_index) else {
            return;
        };
        let original = self.entities[i].clone();
        let pose = self.pose(i);
        let name = catalogue.get(piece_type).name.clone();
        let count = catalogue.get(original.type_index).slice_pieces.max(1) as usize;
        let along_x = original.size_m.x >= original.size_m.z;
        let length = if along_x {
            original.size_m.x
        } else {
            original.size_m.z
        };
        let piece_len = length / count as f32;
        let size = if count == 1 {
            catalogue.get(piece_type).size_m.into()
        } else if along_x {
            Vec3::new(piece_len * 0.9, original.size_m.y, original.size_m.z)
        } else {
            Vec3::new(original.size_m.x, original.size_m.y, piece_len * 0.9)
        };
        self.states[i].is_sliced = true;
        self.physics.set_detached(i, true);
        self.removed[i] = true;
        for k in 0..count {
            let offset = (k as f32 + 0.5) * piece_len - length * 0.5;
            let local = if along_x {
                Vec3::new(offset, 0.0, 0.0)
            } else {
                Vec3::new(0.0, 0.0, offset)
            };
            let n = (1..)
                .find(|n| self.entity_index(&format!("{name}_{n}")).is_none())
                .unwrap_or(1);
            let piece = Entity {
                id: ObjectId(format!("{name}_{n}")),
                type_index: piece_type,
                kind: EntityKind::Object,
                label: format!("sliced from {}", original.id),
                pose: Pose {
                    position: pose.transform_point(local) + Vec3::new(0.0, 0.002, 0.0),
                    yaw_deg: pose.yaw_deg,
                },
                size_m: size,
                colour: catalogue.get(piece_type).colour,
                asset: None,
                model: None,
                initial_state: Default::default(),
            };
            let mut state = crate::state::ObjectState {
                temperature: self.states[i].temperature,
                ..Default::default()
            };
            state.was_heated = self.states[i].was_heated;
            state.was_cooled = self.states[i].was_cooled;
            state.was_cleaned = self.states[i].was_cleaned;
            let index = self.physics.add_object(&piece);
            debug_assert_eq!(index, self.entities.len());
            self.entities.push(piece);
            self.states.push(state);
            self.removed.push(false);
        }
    }
}
