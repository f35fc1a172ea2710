//! `traj_data.json` in ALFRED 2.1's schema, with Hearth's additions under `hearth`.
//!
//! Differences from ALFRED: object ids are Hearth's (`Mug_2`, not `Mug|+01.2|...`); the scene is
//! named by `scene.hearth_scene` (a bundled file or a generated floor plan) and the floor plan
//! name is Hearth's; masks are stored uncompressed as `[start, length]` runs, the form ALFRED's
//! loader decompresses into; `images` lists one frame per low-level action (what the agent saw
//! before taking it) plus the final frame.

use serde::{Deserialize, Serialize};

use crate::action::{Action, Mask, Target};
use crate::annotation::Annotation;
use crate::demonstration::{Demonstration, LowAction};
use crate::error::ApiError;
use crate::ids::ObjectId;
use crate::pose::{AgentPose, wrap_deg};
use crate::scene_ref::SceneRef;
use crate::subgoal::{Subgoal, SubgoalContext, SubgoalKind};
use crate::task_params::TaskParams;
use crate::task_type::TaskType;
use crate::verb::Verb;

/// One episode, as ALFRED writes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajData {
    pub task_id: String,
    pub task_type: TaskType,
    pub pddl_params: PddlParams,
    pub scene: TrajScene,
    pub plan: Plan,
    pub turk_annotations: TurkAnnotations,
    /// Frames written for the episode (empty without `--frames`).
    #[serde(default)]
    pub images: Vec<ImageRef>,
    pub hearth: HearthInfo,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PddlParams {
    pub object_target: String,
    pub parent_target: String,
    pub mrecep_target: String,
    pub toggle_target: String,
    pub object_sliced: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajScene {
    /// The scene's name (`kitchen_1`, `gen_kitchen_27`).
    pub floor_plan: String,
    /// ALFRED's floor plan number (kitchens 1–30, living rooms 201–230, bedrooms 301–330,
    /// bathrooms 401–430; `FloorPlan<n>`), from the order of the splits manifest; absent in
    /// datasets written before it existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene_num: Option<u32>,
    /// The episode's seed (it drew the task and the start pose).
    pub random_seed: u64,
    /// Where the agent starts: `{"action": "TeleportFull", x, y, z, rotation, horizon}`.
    pub init_action: InitAction,
    /// Every pickupable object's pose at the start.
    pub object_poses: Vec<ObjectPose>,
    /// Toggleable objects that start on.
    pub object_toggles: Vec<ObjectToggle>,
    /// Whether receptacles were emptied and objects made dirty (never, in Hearth).
    pub dirty_and_empty: bool,
    /// The scene to load: a file of the scenes folder or a generated floor plan.
    pub hearth_scene: SceneRef,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InitAction {
    pub action: String,
    pub x: f32,
    pub y: f32,
    pub z: f32,
    pub rotation: f32,
    pub horizon: f32,
    /// ALFRED's `rotateOnTeleport` (always true: the rotation is part of the pose).
    #[serde(default = "always", rename = "rotateOnTeleport")]
    pub rotate_on_teleport: bool,
}

fn always() -> bool {
    true
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ObjectPose {
    pub object_name: String,
    pub position: Xyz,
    pub rotation: Xyz,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ObjectToggle {
    pub object_type: String,
    pub is_on: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Xyz {
    pub x: f32,
    pub y: f32,
    pub z: f32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub high_pddl: Vec<HighPddl>,
    pub low_actions: Vec<LowActionJson>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HighPddl {
    pub high_idx: usize,
    pub discrete_action: DiscreteHigh,
    pub planner_action: PlannerAction,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiscreteHigh {
    pub action: String,
    /// Lower-cased type names, as ALFRED writes them.
    pub args: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PlannerAction {
    pub action: String,
    /// The instance acted on or gone to (the receptacle for PutObject).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object_id: Option<ObjectId>,
    /// For PutObject, CleanObject, HeatObject, CoolObject: the object in the hand.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub held_object_id: Option<ObjectId>,
    /// Type arguments in AI2-THOR spelling.
    #[serde(default)]
    pub types: Vec<String>,
    /// For GotoLocation, ALFRED's `location`: where the agent stands when the subgoal ends, as
    /// `loc|<x>|<z>|<rotation>|<horizon>` (x and z in 0.25 m grid steps, rotation in quarter
    /// turns, horizon in degrees).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub location: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LowActionJson {
    pub high_idx: usize,
    pub discrete_action: DiscreteLow,
    pub api_action: ApiAction,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiscreteLow {
    pub action: String,
    pub args: LowArgs,
}

/// Interaction arguments: the target's bounding box `[x1, y1, x2, y2]` in the frame (the end
/// exclusive, as ALFRED reads it) and its mask as `[start, length]` runs over the row-major
/// frame. Empty for navigation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LowArgs {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bbox: Option<[u32; 4]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mask: Option<Vec<[u32; 2]>>,
}

/// The action as AI2-THOR's API takes it, in ALFRED's spelling: interactions name `objectId`;
/// `PutObject` names the held object there and the receptacle in `receptacleObjectId` (ai2thor
/// 2.1's form; files written before Hearth followed it name the receptacle in `objectId`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ApiAction {
    pub action: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object_id: Option<ObjectId>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub receptacle_object_id: Option<ObjectId>,
    /// ALFRED writes `forceAction: true` on every action.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_action: Option<bool>,
    /// ALFRED writes `placeStationary: true` on `PutObject`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub place_stationary: Option<bool>,
}

impl ApiAction {
    /// The object the action resolved to: the receptacle for `PutObject`, else `objectId`.
    pub fn target(&self) -> Option<&ObjectId> {
        self.receptacle_object_id
            .as_ref()
            .or(self.object_id.as_ref())
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TurkAnnotations {
    pub anns: Vec<Annotation>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImageRef {
    pub low_idx: usize,
    pub high_idx: usize,
    pub image_name: String,
}

/// What Hearth adds: enough to replay the episode exactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HearthInfo {
    /// Hearth's version that wrote the file.
    pub version: String,
    /// The split the episode belongs to.
    pub split: String,
    /// The episode's index in its split.
    pub index: u64,
    /// Frame size the masks refer to, pixels.
    pub frame_width: u32,
    pub frame_height: u32,
    /// Goal conditions of the task.
    pub goal_conditions: u32,
    /// What the subgoals' instructions refer to, one per subgoal.
    pub subgoal_contexts: Vec<SubgoalContext>,
    /// Digest of the world when the expert finished (`sim::dataset::state_digest`),
    /// which `hearth replay` checks.
    #[serde(default)]
    pub final_state_digest: Option<String>,
}

impl TrajData {
    /// ALFRED's record of a demonstration.
    pub fn from_demonstration(
        demo: &Demonstration,
        info: HearthInfo,
        scene: TrajScene,
        annotations: Vec<Annotation>,
    ) -> TrajData {
        let t = &demo.task;
        let ends = subgoal_end_poses(demo);
        let mut high_pddl: Vec<HighPddl> = demo
            .subgoals
            .iter()
            .enumerate()
            .map(|(k, s)| HighPddl {
                high_idx: k,
                discrete_action: DiscreteHigh {
                    action: s.kind.name().into(),
                    args: s.args.iter().map(|a| alfred_arg(a)).collect(),
                },
                planner_action: PlannerAction {
                    action: s.kind.name().into(),
                    object_id: Some(s.object_id.clone()),
                    held_object_id: s.held_id.clone(),
                    types: s.args.clone(),
                    location: (s.kind == SubgoalKind::GotoLocation)
                        .then(|| alfred_location(&ends[k])),
                },
            })
            .collect();
        let end = demo.subgoals.len();
        high_pddl.push(HighPddl {
            high_idx: end,
            discrete_action: DiscreteHigh {
                action: "NoOp".into(),
                args: Vec::new(),
            },
            planner_action: PlannerAction {
                action: "End".into(),
                object_id: None,
                held_object_id: None,
                types: Vec::new(),
                location: None,
            },
        });
        let mut held: Option<ObjectId> = None;
        let low_actions = demo
            .actions
            .iter()
            .map(|a| {
                let json = low_json(a, held.as_ref(), info.frame_width);
                match a.action {
                    Action::PickupObject { .. } => held = a.object_id.clone(),
                    Action::PutObject { .. } => held = None,
                    _ => {}
                }
                json
            })
            .collect();
        TrajData {
            task_id: format!("trial_H{}_{:06}", info.split, info.index),
            task_type: t.task_type,
            pddl_params: PddlParams {
                object_target: t.object_target.clone(),
                parent_target: t.parent_target.clone(),
                mrecep_target: t.mrecep_target.clone(),
                toggle_target: t.toggle_target.clone(),
                object_sliced: t.object_sliced,
            },
            scene,
            plan: Plan {
                high_pddl,
                low_actions,
            },
            turk_annotations: TurkAnnotations { anns: annotations },
            images: Vec::new(),
            hearth: info,
        }
    }

    /// ALFRED's task folder name, e.g. `pick_heat_then_place_in_recep-Apple-None-CounterTop-kitchen_1`.
    pub fn pddl_params_folder(&self) -> String {
        self.task().folder_name(&self.scene.floor_plan)
    }

    /// The task.
    pub fn task(&self) -> TaskParams {
        let p = &self.pddl_params;
        TaskParams {
            task_type: self.task_type,
            object_target: p.object_target.clone(),
            parent_target: p.parent_target.clone(),
            mrecep_target: p.mrecep_target.clone(),
            toggle_target: p.toggle_target.clone(),
            object_sliced: p.object_sliced,
        }
    }

    /// One episode per annotation, each with that annotation alone and the task id
    /// `<task_id>_ann<k>` (ALFRED evaluates every (episode, annotation) pair).
    pub fn per_annotation(&self) -> Vec<TrajData> {
        self.turk_annotations
            .anns
            .iter()
            .enumerate()
            .map(|(k, ann)| {
                let mut one = self.clone();
                one.task_id = format!("{}_ann{k}", self.task_id);
                one.turk_annotations.anns = vec![ann.clone()];
                one
            })
            .collect()
    }

    /// The start pose.
    pub fn start(&self) -> AgentPose {
        let i = &self.scene.init_action;
        AgentPose {
            position: glam::Vec2::new(i.x, i.z),
            rotation_deg: i.rotation,
            horizon_deg: i.horizon,
        }
    }

    /// A dataset error about this episode.
    fn error(&self, message: String) -> ApiError {
        ApiError::Dataset {
            path: self.task_id.clone(),
            message,
        }
    }

    /// The subgoals, without the final NoOp.
    pub fn subgoals(&self) -> Result<Vec<Subgoal>, ApiError> {
        self.plan
            .high_pddl
            .iter()
            .filter(|h| h.discrete_action.action != "NoOp")
            .enumerate()
            .map(|(k, h)| {
                let kind = SubgoalKind::from_name(&h.discrete_action.action).ok_or_else(|| {
                    self.error(format!(
                        "high_pddl[{k}]: unknown subgoal {:?}",
                        h.discrete_action.action
                    ))
                })?;
                let context = self
                    .hearth
                    .subgoal_contexts
                    .get(k)
                    .cloned()
                    .ok_or_else(|| {
                        self.error(format!("high_pddl[{k}]: no hearth.subgoal_contexts entry"))
                    })?;
                Ok(Subgoal {
                    kind,
                    args: h.planner_action.types.clone(),
                    object_id: h
                        .planner_action
                        .object_id
                        .clone()
                        .ok_or_else(|| self.error(format!("high_pddl[{k}]: no objectId")))?,
                    held_id: h.planner_action.held_object_id.clone(),
                    context,
                })
            })
            .collect()
    }

    /// The low-level actions as the agent sent them (interactions with their masks).
    pub fn actions(&self) -> Result<Vec<LowAction>, ApiError> {
        let (w, h) = (self.hearth.frame_width, self.hearth.frame_height);
        self.plan
            .low_actions
            .iter()
            .enumerate()
            .map(|(k, a)| {
                let name = a.discrete_action.action.as_str();
                let action = match &a.discrete_action.args.mask {
                    Some(runs) => Verb::from_name(name).map(|verb| {
                        Action::interaction(
                            verb,
                            Target::Mask(Mask {
                                width: w,
                                height: h,
                                runs: runs.clone(),
                            }),
                        )
                    }),
                    None => Action::parse_list(name)
                        .ok()
                        .and_then(|mut v| (v.len() == 1).then(|| v.remove(0))),
                }
                .ok_or_else(|| self.error(format!("low_actions[{k}]: unknown action {name:?}")))?;
                Ok(LowAction {
                    high_idx: a.high_idx,
                    action,
                    object_id: a.api_action.target().cloned(),
                })
            })
            .collect()
    }

    /// The whole demonstration back.
    pub fn demonstration(&self) -> Result<Demonstration, ApiError> {
        Ok(Demonstration {
            task: self.task(),
            start: self.start(),
            subgoals: self.subgoals()?,
            actions: self.actions()?,
        })
    }

    /// Reads a `traj_data.json`, checking that its plan parses.
    pub fn load(path: &std::path::Path) -> Result<TrajData, ApiError> {
        let bad = |message: String| ApiError::Dataset {
            path: path.display().to_string(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
        let t: TrajData = serde_json::from_str(&text)
            .map_err(|e| bad(format!("line {} column {}: {e}", e.line(), e.column())))?;
        if let Err(ApiError::Dataset { message, .. }) = t.demonstration() {
            return Err(bad(message));
        }
        Ok(t)
    }
}

/// AI2-THOR's navigation steps, which ALFRED's names and locations assume.
const GRID_M: f32 = 0.25;
const TURN_DEG: f32 = 90.0;
const TILT_DEG: f32 = 15.0;

/// Where the agent stands after each subgoal's actions, by subgoal index: the start pose moved
/// by every navigation action in turn (the demonstration's actions all succeeded).
fn subgoal_end_poses(demo: &Demonstration) -> Vec<AgentPose> {
    let mut pose = demo.start;
    let mut ends = vec![pose; demo.subgoals.len()];
    for a in &demo.actions {
        let (forward, right) = (pose.forward(), pose.right());
        match a.action {
            Action::MoveAhead => pose.position += forward * GRID_M,
            Action::MoveBack => pose.position -= forward * GRID_M,
            Action::MoveRight => pose.position += right * GRID_M,
            Action::MoveLeft => pose.position -= right * GRID_M,
            Action::RotateLeft => pose.rotation_deg = wrap_deg(pose.rotation_deg - TURN_DEG),
            Action::RotateRight => pose.rotation_deg = wrap_deg(pose.rotation_deg + TURN_DEG),
            Action::LookUp => pose.horizon_deg -= TILT_DEG,
            Action::LookDown => pose.horizon_deg += TILT_DEG,
            _ => {}
        }
        if let Some(end) = ends.get_mut(a.high_idx) {
            *end = pose;
        }
        // Later subgoals start where this one ended.
        for later in ends.iter_mut().skip(a.high_idx + 1) {
            *later = pose;
        }
    }
    ends
}

/// ALFRED's `loc|x|z|rotation|horizon` for a pose.
fn alfred_location(p: &AgentPose) -> String {
    format!(
        "loc|{}|{}|{}|{}",
        (p.position.x / GRID_M).round() as i64,
        (p.position.y / GRID_M).round() as i64,
        (p.rotation_deg / TURN_DEG).round() as i64 % 4,
        p.horizon_deg.round() as i64
    )
}

/// A high-level argument as ALFRED writes it: lower case, and the object rather than its slice
/// (`apple` for `AppleSliced`).
fn alfred_arg(arg: &str) -> String {
    let lower = arg.to_lowercase();
    match lower.strip_suffix("sliced") {
        Some(object) if !object.is_empty() => object.to_string(),
        _ => lower,
    }
}

/// A low-level action's name in ALFRED's `discrete_action` vocabulary: navigation carries its
/// size (`MoveAhead_25`, `RotateLeft_90`, `LookDown_15`, AI2-THOR's steps); the rest as AI2-THOR.
fn alfred_low_name(a: &Action) -> &'static str {
    match a {
        Action::MoveAhead => "MoveAhead_25",
        Action::RotateLeft => "RotateLeft_90",
        Action::RotateRight => "RotateRight_90",
        Action::LookUp => "LookUp_15",
        Action::LookDown => "LookDown_15",
        other => other.name(),
    }
}

/// One low-level action as ALFRED records it; `held` is the object in the hand before it.
fn low_json(a: &LowAction, held: Option<&ObjectId>, width: u32) -> LowActionJson {
    let args = match a.action.target() {
        Some(Target::Mask(m)) => LowArgs {
            bbox: bbox(m, width),
            mask: Some(m.runs.clone()),
        },
        _ => LowArgs::default(),
    };
    let put = matches!(a.action, Action::PutObject { .. });
    LowActionJson {
        high_idx: a.high_idx,
        discrete_action: DiscreteLow {
            action: alfred_low_name(&a.action).into(),
            args,
        },
        api_action: ApiAction {
            action: a.action.name().into(),
            object_id: if put {
                held.cloned()
            } else {
                a.object_id.clone()
            },
            receptacle_object_id: if put { a.object_id.clone() } else { None },
            force_action: Some(true),
            place_stationary: put.then_some(true),
        },
    }
}

/// The box `[x1, y1, x2, y2]` around a mask's pixels, the end exclusive as ALFRED's
/// `bbox_to_mask` reads it (`mask[y1:y2, x1:x2]`).
fn bbox(m: &Mask, width: u32) -> Option<[u32; 4]> {
    let w = width.max(1);
    let mut b: Option<[u32; 4]> = None;
    for &[start, len] in &m.runs {
        if len == 0 {
            continue;
        }
        let (y0, y1) = (start / w, (start + len - 1) / w);
        let (x0, x1) = if y0 == y1 {
            (start % w, (start + len - 1) % w)
        } else {
            (0, w - 1)
        };
        b = Some(match b {
            None => [x0, y0, x1 + 1, y1 + 1],
            Some([a, b_, c, d]) => [a.min(x0), b_.min(y0), c.max(x1 + 1), d.max(y1 + 1)],
        });
    }
    b
}
