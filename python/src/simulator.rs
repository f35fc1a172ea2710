//! `Simulator`: one Hearth environment (`sim::Env`) owned by a Python object. Every call that
//! simulates or renders releases the GIL, so Python threads step several simulators at once;
//! [`step_batch`] steps many on native threads in one call.

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

use hearth_api::{Action, Mask, Metadata, StepResult, Target, TaskParams};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use sim::env::{Env, EnvConfig};
use sim::navigation::AgentConfig;
use sim::render::{RenderConfig, RendererKind};
use sim::splits::SceneRef;
use sim::{AgentPose, LoadOptions};

use crate::dataset::Dataset;
use crate::errors::{sim_error, value_error};
use crate::thor_metadata::{LastAction, Screen, ThorIds, ThorSnapshot};

/// What a `Simulator` owns: the environment, the episode's AI2-THOR ids and, during a dataset
/// episode, its task.
struct Inner {
    env: Env,
    scenes: Option<PathBuf>,
    /// The manifest reference the scene was loaded by, if any.
    reference: Option<SceneRef>,
    task: Option<TaskParams>,
    thor_ids: ThorIds,
}

/// One simulated household: AI2-THOR's step API over a Hearth scene.
#[pyclass(module = "hearth._hearth", frozen)]
pub struct Simulator {
    inner: Mutex<Inner>,
}

impl Simulator {
    fn lock(&self) -> MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// `action` (Hearth's action JSON, as `hearth play --json` reads it) with its target replaced by
/// `mask` (one byte per pixel, nonzero = set) when one is given.
fn parse_action(json: &str, mask: Option<Vec<u8>>, width: u32, height: u32) -> PyResult<Action> {
    let action: Action =
        serde_json::from_str(json).map_err(|e| value_error(format!("action {json}: {e}")))?;
    let Some(bits) = mask else { return Ok(action) };
    if bits.len() != (width * height) as usize {
        return Err(value_error(format!(
            "the mask has {} pixels; the frame has {width}×{height} = {}",
            bits.len(),
            width * height
        )));
    }
    action
        .with_target(Target::Mask(Mask::from_bitmap(&bits, width, height)))
        .ok_or_else(|| value_error(format!("{} takes no mask", action.name())))
}

/// The step's result for Python: (success, error message, metadata JSON).
type PyStep = (bool, Option<String>, String);

fn to_py(r: StepResult) -> PyStep {
    (r.success, r.error, metadata_json(&r.metadata))
}

fn metadata_json(m: &Metadata) -> String {
    serde_json::to_string(m).unwrap_or_default()
}

impl Inner {
    fn step(&mut self, json: &str, mask: Option<Vec<u8>>) -> PyResult<PyStep> {
        let r = &self.env.config().render;
        let action = parse_action(json, mask, r.width, r.height)?;
        Ok(to_py(self.env.step(&action)))
    }

    /// `m` as AI2-THOR's metadata, to be written when read; entities new since the last call
    /// get their ids now.
    fn thor_snapshot(&mut self, m: Metadata, last: LastAction) -> ThorSnapshot {
        self.thor_ids.update(&m);
        let removed: Vec<bool> = (0..m.objects.len())
            .map(|i| self.env.is_removed(i))
            .collect();
        let r = &self.env.config().render;
        ThorSnapshot {
            screen: Screen {
                width: r.width,
                height: r.height,
                fov_deg: r.fov_deg,
            },
            metadata: m,
            ids: self.thor_ids.snapshot(),
            removed,
            last,
        }
    }

    /// A new episode: AI2-THOR ids are given afresh.
    fn restart_ids(&mut self) {
        self.thor_ids = ThorIds::default();
    }
}

#[pymethods]
impl Simulator {
    /// A simulator on `scene` (a `.ron` path, a bundled scene's name, or a split's scene id
    /// such as `gen_kitchen_27`). Defaults are AI2-THOR's as ALFRED sets them.
    #[new]
    #[pyo3(signature = (scene, *, width=300, height=300, fov_deg=90.0, grid_size_m=0.25,
        rotate_step_deg=90.0, horizon_step_deg=15.0, visibility_distance_m=1.5,
        renderer="auto", render=true, seed=0, scenes=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        scene: &str,
        width: u32,
        height: u32,
        fov_deg: f32,
        grid_size_m: f32,
        rotate_step_deg: f32,
        horizon_step_deg: f32,
        visibility_distance_m: f32,
        renderer: &str,
        render: bool,
        seed: u64,
        scenes: Option<PathBuf>,
    ) -> PyResult<Simulator> {
        if !(16..=2048).contains(&width) || !(16..=2048).contains(&height) {
            return Err(value_error(format!(
                "frame size {width}×{height}: each side must be 16 to 2048 pixels"
            )));
        }
        let config = EnvConfig {
            agent: AgentConfig {
                step_m: grid_size_m,
                rotate_step_deg,
                horizon_step_deg,
                visibility_distance_m,
                ..AgentConfig::default()
            },
            render: RenderConfig {
                enabled: render,
                width,
                height,
                fov_deg,
                renderer: renderer.parse::<RendererKind>().map_err(sim_error)?,
                ..RenderConfig::default()
            },
            ..EnvConfig::default()
        };
        let options = LoadOptions {
            agent: config.agent.clone(),
            ..LoadOptions::default()
        };
        let scene_name = scene.to_string();
        let scenes2 = scenes.clone();
        let (env, reference) = py.detach(move || -> PyResult<(Env, Option<SceneRef>)> {
            let loaded = crate::scenes::load(&scene_name, scenes2.as_deref(), &options)?;
            let env = Env::new(config, loaded.scene, seed).map_err(sim_error)?;
            Ok((env, loaded.reference))
        })?;
        Ok(Simulator {
            inner: Mutex::new(Inner {
                env,
                scenes,
                reference,
                task: None,
                thor_ids: ThorIds::default(),
            }),
        })
    }

    /// Back to the initial state of `scene` (default: the current one), with `seed`; returns the
    /// metadata JSON.
    #[pyo3(signature = (scene=None, seed=0))]
    fn reset(&self, py: Python<'_>, scene: Option<&str>, seed: u64) -> PyResult<String> {
        let scene = scene.map(str::to_string);
        py.detach(|| {
            let mut inner = self.lock();
            let next = match &scene {
                Some(name) => {
                    let options = LoadOptions {
                        agent: inner.env.config().agent.clone(),
                        ..LoadOptions::default()
                    };
                    let loaded = crate::scenes::load(name, inner.scenes.as_deref(), &options)?;
                    inner.reference = loaded.reference;
                    loaded.scene
                }
                None => inner.env.scene().clone(),
            };
            inner.task = None;
            inner.restart_ids();
            Ok(metadata_json(&inner.env.reset(next, seed)))
        })
    }

    /// Takes one action (Hearth's action JSON); an interaction's target may be given as `mask`
    /// instead (bytes, one per pixel, nonzero = set). Returns (success, error, metadata JSON).
    #[pyo3(signature = (action, mask=None))]
    fn step(&self, py: Python<'_>, action: &str, mask: Option<Vec<u8>>) -> PyResult<PyStep> {
        py.detach(|| self.lock().step(action, mask))
    }

    /// The metadata with AI2-THOR's visibility from the current frame.
    fn observe(&self, py: Python<'_>) -> String {
        py.detach(|| metadata_json(&self.lock().env.observe()))
    }

    /// Takes one action; returns AI2-THOR's metadata with `lastAction` set to `name` (the name
    /// the caller used), written as JSON when read.
    fn thor_step(&self, py: Python<'_>, action: &str, name: &str) -> PyResult<ThorSnapshot> {
        py.detach(|| {
            let mut inner = self.lock();
            let r = &inner.env.config().render;
            let action = parse_action(action, None, r.width, r.height)?;
            let result = inner.env.step(&action);
            let last = LastAction {
                name: name.to_string(),
                success: result.success,
                error: result.error.unwrap_or_default(),
            };
            Ok(inner.thor_snapshot(result.metadata, last))
        })
    }

    /// AI2-THOR's metadata of the current state (with visibility), without taking a step,
    /// reporting the action `name` as ending with `success` and `error`.
    fn thor_observe(&self, py: Python<'_>, name: &str, success: bool, error: &str) -> ThorSnapshot {
        py.detach(|| {
            let mut inner = self.lock();
            let m = inner.env.observe();
            let last = LastAction {
                name: name.to_string(),
                success,
                error: error.to_string(),
            };
            inner.thor_snapshot(m, last)
        })
    }

    /// The episode's AI2-THOR ids, entity by entity (the instance id of entity i is i + 1).
    fn thor_ids(&self) -> Vec<String> {
        self.lock().thor_ids.ids().to_vec()
    }

    /// What the camera sees: (width, height, RGB bytes, depth in metres as float32 bytes or
    /// `None`, instance ids as uint32 bytes or `None`: 0 = nothing, entity i = i + 1, structure
    /// ≥ 2^31). Depth and instances are copied only when asked for (`depth`, `instances`).
    /// `None` when rendering is off.
    #[pyo3(signature = (depth=true, instances=true))]
    #[allow(clippy::type_complexity)]
    fn frame<'py>(
        &self,
        py: Python<'py>,
        depth: bool,
        instances: bool,
    ) -> Option<(
        u32,
        u32,
        Bound<'py, PyBytes>,
        Option<Bound<'py, PyBytes>>,
        Option<Bound<'py, PyBytes>>,
    )> {
        // Draw (if the world changed) without the GIL, then copy the buffers out once.
        let drawn = py.detach(|| self.lock().env.frame().is_some());
        if !drawn {
            return None;
        }
        let mut inner = self.lock();
        let frame = inner.env.frame()?;
        let depth = depth.then(|| PyBytes::new(py, bytemuck::cast_slice(&frame.depth_m)));
        let instances = instances.then(|| {
            let ids: Vec<u32> = frame.instance.iter().map(|i| i.raw()).collect();
            PyBytes::new(py, bytemuck::cast_slice(&ids))
        });
        Some((
            frame.width,
            frame.height,
            PyBytes::new(py, &frame.rgb),
            depth,
            instances,
        ))
    }

    /// The four views around the camera as RGB bytes: left, right, up and down (one rotation or
    /// horizon step each), as MCR-Agent's surround views take them.
    fn surround_rgb<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyBytes>> {
        let frames = py.detach(|| self.lock().env.surround_views());
        frames.iter().map(|f| PyBytes::new(py, &f.rgb)).collect()
    }

    /// Grid positions reachable from the scene's start, as (x, z) metres (GetReachablePositions).
    fn reachable_positions(&self, py: Python<'_>) -> Vec<(f32, f32)> {
        py.detach(|| {
            self.lock()
                .env
                .reachable_positions()
                .into_iter()
                .map(|p| (p.x, p.y))
                .collect()
        })
    }

    /// Puts the agent at a pose without taking a step; the error message where it cannot stand.
    fn place_agent(
        &self,
        py: Python<'_>,
        x: f32,
        z: f32,
        rotation_deg: f32,
        horizon_deg: f32,
    ) -> Option<String> {
        py.detach(|| {
            let pose = AgentPose {
                position: glam::Vec2::new(x, z),
                rotation_deg,
                horizon_deg,
            };
            self.lock()
                .env
                .place_agent(pose)
                .err()
                .map(|e| e.to_string())
        })
    }

    /// ALFRED's `SetObjectPoses` as Hearth can honour it: objects are not moved one by one, but
    /// when every pose (object id, x, y, z) is where this layout or another layout of the same
    /// floor plan has it, the simulator is now on that layout (reset to its start). Returns the
    /// layout's name, or raises `ValueError` naming an object that is elsewhere.
    fn restore_layout(
        &self,
        py: Python<'_>,
        poses: Vec<(String, f32, f32, f32)>,
    ) -> PyResult<String> {
        py.detach(|| {
            let mut inner = self.lock();
            let current = inner.env.scene().clone();
            let Err(why) = crate::scenes::poses_match(&current, &poses) else {
                return Ok(current.name.clone());
            };
            let options = LoadOptions {
                agent: inner.env.config().agent.clone(),
                ..LoadOptions::default()
            };
            let found = match &inner.reference {
                Some(r) => {
                    crate::scenes::layout_with(r, &poses, inner.scenes.as_deref(), &options)?
                }
                None => None,
            };
            let Some(scene) = found else {
                return Err(value_error(format!(
                    "{why}, and no other layout of this floor plan has every object where the \
                     poses put it (Hearth cannot move objects one by one: author the poses in a \
                     scene file)"
                )));
            };
            let seed = inner.env.seed();
            let name = scene.name.clone();
            inner.env.reset(scene, seed);
            inner.restart_ids();
            Ok(name)
        })
    }

    /// The current scene's name.
    #[getter]
    fn scene_name(&self) -> String {
        self.lock().env.scene().name.clone()
    }

    /// Camera height above the floor, metres.
    #[getter]
    fn camera_height_m(&self) -> f32 {
        self.lock().env.config().agent.camera_height_m
    }

    /// Starts episode `index` of `dataset` (its scene, seed and start pose) and makes its task
    /// the one [`Simulator::goal_conditions`] scores. Returns the episode's `traj_data.json` text.
    fn start_episode(&self, py: Python<'_>, dataset: &Dataset, index: usize) -> PyResult<String> {
        let path = dataset.episode_path(index)?;
        py.detach(|| {
            let (traj, scene) = dataset.episode(index)?;
            let mut inner = self.lock();
            inner.env.start_episode(scene, &traj).map_err(sim_error)?;
            inner.reference = Some(traj.scene.hearth_scene.clone());
            inner.restart_ids();
            inner.task = Some(traj.task());
            std::fs::read_to_string(&path)
                .map_err(|e| value_error(format!("{}: {e}", path.display())))
        })
    }

    /// The episode's goal conditions in the current state: (success, met, total), ALFRED's.
    fn goal_conditions(&self, py: Python<'_>) -> PyResult<(bool, u32, u32)> {
        py.detach(|| {
            let mut inner = self.lock();
            let task = inner.task.clone().ok_or_else(|| {
                value_error("no episode is running: call start_episode(dataset, index) first")
            })?;
            let report = sim::task::evaluate(&task, &inner.env.observe());
            Ok((report.success, report.met, report.total))
        })
    }
}

/// Steps `sims[i]` with `actions[i]` (and `masks[i]`, if any), all at once on native threads
/// with the GIL released. Returns each one's (success, error, metadata JSON).
#[pyfunction]
#[pyo3(signature = (sims, actions, masks=None))]
pub fn step_batch(
    py: Python<'_>,
    sims: Vec<Py<Simulator>>,
    actions: Vec<String>,
    masks: Option<Vec<Option<Vec<u8>>>>,
) -> PyResult<Vec<PyStep>> {
    let n = sims.len();
    let masks = masks.unwrap_or_else(|| vec![None; n]);
    if actions.len() != n || masks.len() != n {
        return Err(value_error(format!(
            "{n} simulators, {} actions and {} masks: give one each",
            actions.len(),
            masks.len()
        )));
    }
    let sims: Vec<&Simulator> = sims.iter().map(|s| s.get()).collect();
    py.detach(|| {
        std::thread::scope(|scope| {
            let handles: Vec<_> = sims
                .iter()
                .zip(actions.iter().zip(masks))
                .map(|(sim, (a, m))| scope.spawn(move || sim.lock().step(a, m)))
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join()
                        .unwrap_or_else(|_| Err(value_error("a simulator panicked")))
                })
                .collect::<PyResult<Vec<PyStep>>>()
        })
    })
}
