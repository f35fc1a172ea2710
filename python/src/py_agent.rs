//! A Python object as a Hearth agent: anything with `reset(episode)` and `act(observation)`,
//! evaluated by the same episode loop, limits and metrics as the agents of `hearth eval`.
//!
//! `episode` is a dict: `goal`, `instructions` (list), `start_subgoal`, `start_action`, and for
//! privileged agents `demonstration` (a list of `{high_idx, action, object_id}`, Hearth's action
//! JSON). `observation` is a dict: `step`, `last_success`, `rgb` (H×W×3 uint8), with
//! `wants_surround` `surround` (5×H×W×3, MCR-Agent's order: left, up, front, down, right), and for
//! privileged agents `depth` (H×W float32 metres), `instances` (H×W uint32, entity i = i + 1) and
//! `metadata` (Hearth's metadata dict). `act` returns an action name (`"MoveAhead"`, `"Stop"`),
//! or a dict `{"action": name, "mask": H×W}` for interactions (privileged agents may name an
//! `"objectId"` instead). Optional attributes: `name`, `privileged`, `wants_surround`.

use std::sync::{Arc, Mutex};

use hearth_api::{Action, Agent, AgentFactory, EpisodeInfo, Mask, Observation, RgbView, Target};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

/// The first Python exception an agent raised; the evaluation stops its episodes and re-raises it.
pub type ErrorSlot = Arc<Mutex<Option<PyErr>>>;

/// Makes [`PyAgent`]s that all call one Python object (evaluation runs them on one worker).
pub struct PyAgentFactory {
    pub agent: Py<PyAny>,
    pub name: String,
    pub privileged: bool,
    pub wants_surround: bool,
    pub error: ErrorSlot,
}

impl PyAgentFactory {
    /// Reads the agent's optional attributes.
    pub fn new(py: Python<'_>, agent: Py<PyAny>, error: ErrorSlot) -> PyResult<PyAgentFactory> {
        let a = agent.bind(py);
        for method in ["reset", "act"] {
            if !a.hasattr(method)? {
                return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                    "the agent has no {method}(): an agent needs reset(episode) and act(observation)"
                )));
            }
        }
        let flag = |name: &str| -> PyResult<bool> {
            Ok(a.hasattr(name)? && a.getattr(name)?.is_truthy()?)
        };
        let name = if a.hasattr("name")? {
            a.getattr("name")?.str()?.to_string()
        } else {
            a.get_type().name()?.to_string()
        };
        Ok(PyAgentFactory {
            privileged: flag("privileged")?,
            wants_surround: flag("wants_surround")?,
            name,
            agent,
            error,
        })
    }
}

impl AgentFactory for PyAgentFactory {
    fn name(&self) -> &str {
        &self.name
    }

    fn make(&self) -> Box<dyn Agent> {
        Box::new(PyAgent {
            agent: Python::attach(|py| self.agent.clone_ref(py)),
            name: self.name.clone(),
            privileged: self.privileged,
            wants_surround: self.wants_surround,
            error: self.error.clone(),
        })
    }
}

/// One Python agent, called with the GIL taken for each call.
pub struct PyAgent {
    agent: Py<PyAny>,
    name: String,
    privileged: bool,
    wants_surround: bool,
    error: ErrorSlot,
}

fn array<'py>(
    py: Python<'py>,
    bytes: &[u8],
    dtype: &str,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    np.call_method1("frombuffer", (PyBytes::new(py, bytes), dtype))?
        .call_method1("reshape", (shape.to_vec(),))?
        .call_method0("copy")
}

impl PyAgent {
    fn failed(&self) -> bool {
        self.error.lock().map(|e| e.is_some()).unwrap_or(true)
    }

    fn keep(&self, e: PyErr) {
        if let Ok(mut slot) = self.error.lock()
            && slot.is_none()
        {
            *slot = Some(e);
        }
    }

    fn episode<'py>(&self, py: Python<'py>, e: &EpisodeInfo<'_>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("goal", e.goal)?;
        d.set_item("instructions", PyList::new(py, e.instructions)?)?;
        d.set_item("start_subgoal", e.start_subgoal)?;
        d.set_item("start_action", e.start_action)?;
        if let Some(demo) = e.demonstration {
            let json = py.import("json")?;
            let text = serde_json::to_string(&demo.actions).unwrap_or_default();
            d.set_item("demonstration", json.call_method1("loads", (text,))?)?;
        }
        Ok(d)
    }

    fn observation<'py>(
        &self,
        py: Python<'py>,
        o: &Observation<'_>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (w, h) = (o.rgb.width as usize, o.rgb.height as usize);
        let d = PyDict::new(py);
        d.set_item("step", o.step)?;
        d.set_item("last_success", o.last_success)?;
        d.set_item("rgb", array(py, o.rgb.data, "uint8", &[h, w, 3])?)?;
        if self.wants_surround && o.surround.len() == 4 {
            // Hearth's order is left, right, up, down; MCR-Agent's puts the front in the middle.
            let views: [&RgbView<'_>; 5] = [
                &o.surround[0],
                &o.surround[2],
                &o.rgb,
                &o.surround[3],
                &o.surround[1],
            ];
            let bytes: Vec<u8> = views.iter().flat_map(|v| v.data.iter().copied()).collect();
            d.set_item("surround", array(py, &bytes, "uint8", &[5, h, w, 3])?)?;
        }
        if let Some(p) = &o.privileged {
            let depth: &[u8] = bytemuck::cast_slice(&p.frame.depth_m);
            let ids: Vec<u32> = p.frame.instance.iter().map(|i| i.raw()).collect();
            d.set_item("depth", array(py, depth, "float32", &[h, w])?)?;
            d.set_item(
                "instances",
                array(py, bytemuck::cast_slice(&ids), "uint32", &[h, w])?,
            )?;
            let text = serde_json::to_string(p.metadata).unwrap_or_default();
            d.set_item(
                "metadata",
                py.import("json")?.call_method1("loads", (text,))?,
            )?;
        }
        Ok(d)
    }

    /// The agent's answer as an action.
    fn action(
        &self,
        py: Python<'_>,
        answer: &Bound<'_, PyAny>,
        w: u32,
        h: u32,
    ) -> PyResult<Action> {
        let (name, dict) = if let Ok(name) = answer.extract::<String>() {
            (name, None)
        } else {
            let d = answer.cast::<PyDict>().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "act() returned {}: return an action name or {{'action': name, 'mask': ...}}",
                    answer.repr().map(|r| r.to_string()).unwrap_or_default()
                ))
            })?;
            let name: String = d
                .get_item("action")?
                .ok_or_else(|| crate::errors::value_error("the action dict has no 'action'"))?
                .extract()?;
            (name, Some(d.clone()))
        };
        let name = if name == "Stop" || name == "<<stop>>" {
            "Done".to_string()
        } else {
            name
        };
        let plain: Result<Action, _> = serde_json::from_value(serde_json::json!({"action": name}));
        if let Ok(a) = plain {
            return Ok(a);
        }
        let verb_action: Action =
            serde_json::from_value(serde_json::json!({"action": name, "target": {"ObjectId": ""}}))
                .map_err(|_| {
                    crate::errors::value_error(format!("act() returned an unknown action {name:?}"))
                })?;
        let d = dict.ok_or_else(|| {
            crate::errors::value_error(format!(
                "{name} needs a mask: return {{'action': {name:?}, 'mask': H×W}}"
            ))
        })?;
        if let Some(id) = d.get_item("objectId")? {
            if !self.privileged {
                return Err(crate::errors::value_error(
                    "only a privileged agent may name an objectId; return a mask",
                ));
            }
            let id: String = id.extract()?;
            return Ok(verb_action
                .with_target(Target::ObjectId(id))
                .unwrap_or(verb_action));
        }
        let mask = d
            .get_item("mask")?
            .ok_or_else(|| crate::errors::value_error(format!("{name} needs a 'mask'")))?;
        let np = py.import("numpy")?;
        let bits = np
            .call_method1("asarray", (mask,))?
            .call_method1("astype", ("uint8",))?;
        let shape: Vec<usize> = bits.getattr("shape")?.extract()?;
        if shape != [h as usize, w as usize] {
            return Err(crate::errors::value_error(format!(
                "the mask is {shape:?}; the frame is [{h}, {w}]"
            )));
        }
        let bytes: Vec<u8> = bits.call_method0("tobytes")?.extract()?;
        let mask = Mask::from_bitmap(&bytes, w, h);
        Ok(verb_action
            .with_target(Target::Mask(mask))
            .unwrap_or(verb_action))
    }
}

impl Agent for PyAgent {
    fn name(&self) -> &str {
        &self.name
    }

    fn privileged(&self) -> bool {
        self.privileged
    }

    fn wants_surround(&self) -> bool {
        self.wants_surround
    }

    fn reset(&mut self, episode: &EpisodeInfo<'_>) {
        if self.failed() {
            return;
        }
        let r = Python::attach(|py| {
            let e = self.episode(py, episode)?;
            self.agent.bind(py).call_method1("reset", (e,)).map(|_| ())
        });
        if let Err(e) = r {
            self.keep(e);
        }
    }

    fn act(&mut self, observation: &Observation<'_>) -> Action {
        if self.failed() {
            return Action::Done;
        }
        let (w, h) = (observation.rgb.width, observation.rgb.height);
        let r = Python::attach(|py| {
            let o = self.observation(py, observation)?;
            let answer = self.agent.bind(py).call_method1("act", (o,))?;
            self.action(py, &answer, w, h)
        });
        r.unwrap_or_else(|e| {
            self.keep(e);
            Action::Done
        })
    }
}
