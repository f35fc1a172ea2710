//! `hearth._hearth.generate`: `hearth gen` in-process, through the same generation loop
//! (`sim::output::generate_split`): the same files, markers and manifest, resumable and sharded.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use rayon::prelude::*;
use sim::LoadOptions;
use sim::env::EnvConfig;
use sim::output::{GenSpec, generate_split};
use sim::render::RendererKind;

use crate::errors::{sim_error, value_error};

/// Generates episodes `0..episodes` of `split` into `out` (the indices of shard `shard` =
/// (index, count)); returns (made, already done, indices with no solvable task).
#[pyfunction]
#[pyo3(signature = (split, episodes, out, *, seed=0, scenes=None, frames=false, surround=false,
    labels=false, annotations=3, jobs=0, shard=(0, 1), renderer="cpu"))]
#[allow(clippy::too_many_arguments)]
pub fn generate(
    py: Python<'_>,
    split: &str,
    episodes: u64,
    out: PathBuf,
    seed: u64,
    scenes: Option<PathBuf>,
    frames: bool,
    surround: bool,
    labels: bool,
    annotations: usize,
    jobs: usize,
    shard: (u64, u64),
    renderer: &str,
) -> PyResult<(usize, usize, Vec<u64>)> {
    if shard.1 == 0 || shard.0 >= shard.1 {
        return Err(value_error(format!(
            "shard {shard:?}: need 0 <= index < count"
        )));
    }
    if (labels || surround) && !frames {
        return Err(value_error(
            "labels=True and surround=True need frames=True",
        ));
    }
    let splits = crate::scenes::manifest(scenes.as_deref())?;
    let refs = splits.scenes(split).to_vec();
    if refs.is_empty() {
        return Err(value_error(format!(
            "split {split:?} has no scenes in the manifest (splits: {:?})",
            splits.names()
        )));
    }
    let mut config = EnvConfig::default();
    config.render.renderer = renderer.parse::<RendererKind>().map_err(sim_error)?;
    config.render.threads = 1;
    config.render.on_demand = true;
    // Without frames nobody looks at colour: masks need only instance ids.
    config.render.colour = frames;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| value_error(e.to_string()))?;
    let scene_nums = splits.floor_plan_numbers();
    let source = sim::splits::scenes_source(scenes.as_deref());
    py.detach(|| {
        pool.install(|| {
            let options = LoadOptions::default();
            let loaded = refs
                .par_iter()
                .map(|r| {
                    splits
                        .load_scene(r, &options)
                        .map(|s| (r.clone(), Arc::new(s)))
                })
                .collect::<Result<Vec<_>, _>>()
                .map_err(sim_error)?;
            let spec = GenSpec {
                out: &out,
                split,
                episodes,
                seed,
                shard,
                scenes: &loaded,
                scene_nums: &scene_nums,
                config: &config,
                frames,
                surround,
                labels,
                annotations,
            };
            let report = generate_split(&spec, source, &|_, _| {}).map_err(sim_error)?;
            Ok((report.made, report.already_done, report.failed))
        })
    })
}
