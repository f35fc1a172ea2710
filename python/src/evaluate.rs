//! `hearth._hearth.evaluate`: `hearth eval` for a Python agent, in-process, with the same
//! episode loop, limits, per-subgoal runs and metrics as the command line.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use pyo3::prelude::*;
use sim::env::EnvConfig;
use sim::evaluation::{EvalLimits, EvalOptions, NoHooks, evaluate_episodes};
use sim::metrics::SplitMetrics;
use sim::render::{RenderConfig, RendererKind};

use crate::dataset::Dataset;
use crate::errors::{sim_error, value_error};
use crate::py_agent::PyAgentFactory;

/// Evaluates `agent` (an object with `reset(episode)` and `act(observation)`) closed-loop on
/// `dataset`'s episodes: the first `limit`, each annotation its own run with `annotations="all"`,
/// every subgoal too with `subgoals`. Returns (results JSON as `hearth eval --out` writes it,
/// the table it prints).
#[pyfunction]
#[pyo3(signature = (agent, dataset, *, limit=None, annotations="first", subgoals=true,
    max_steps=1000, max_failures=10, renderer="cpu"))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate(
    py: Python<'_>,
    agent: Py<PyAny>,
    dataset: &Dataset,
    limit: Option<usize>,
    annotations: &str,
    subgoals: bool,
    max_steps: usize,
    max_failures: usize,
    renderer: &str,
) -> PyResult<(String, String)> {
    let mut trajs = dataset.episodes()?;
    if let Some(n) = limit {
        trajs.truncate(n);
    }
    trajs = match annotations {
        "first" => trajs,
        "all" => trajs.iter().flat_map(|t| t.per_annotation()).collect(),
        other => {
            return Err(value_error(format!(
                "annotations must be 'first' or 'all', not {other:?}"
            )));
        }
    };
    let mut scenes = HashMap::new();
    for t in &trajs {
        let r = &t.scene.hearth_scene;
        if !scenes.contains_key(r) {
            scenes.insert(r.clone(), dataset.scene(r)?);
        }
    }
    let config = EnvConfig {
        render: RenderConfig {
            renderer: renderer.parse::<RendererKind>().map_err(sim_error)?,
            on_demand: true,
            ..RenderConfig::default()
        },
        ..EnvConfig::default()
    };
    let error = Arc::new(Mutex::new(None));
    let factory = PyAgentFactory::new(py, agent, error.clone())?;
    let options = EvalOptions {
        jobs: 1,
        limits: EvalLimits {
            max_steps,
            max_failures,
        },
        subgoals,
    };
    let results = py
        .detach(|| evaluate_episodes(&trajs, &scenes, &config, &factory, &options, &NoHooks))
        .map_err(sim_error)?;
    if let Some(e) = error.lock().ok().and_then(|mut e| e.take()) {
        return Err(e);
    }
    let subgoal_results: Vec<sim::metrics::SubgoalOutcome> = results
        .iter()
        .flat_map(|r| r.subgoals.iter().cloned())
        .collect();
    let metrics = SplitMetrics::new(
        &dataset.split_name(),
        &factory.name,
        results.into_iter().map(|r| r.outcome).collect(),
        &subgoal_results,
    );
    let json = serde_json::to_string_pretty(&metrics).unwrap_or_default();
    Ok((json, metrics.table()))
}
