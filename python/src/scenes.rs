//! Finding a scene by what a Python user calls it: a path to a RON file, a bundled scene's
//! name (`kitchen_1`), or the id of a split's generated scene (`gen_kitchen_27`, `gen_bathroom_3_v1`).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pyo3::prelude::*;
use sim::splits::Splits;
use sim::{LoadOptions, Scene};

use crate::errors::{sim_error, value_error};

/// The folder of bundled scenes this build uses (`$HEARTH_SCENES`, else the source tree's).
#[pyfunction]
pub fn bundled_scenes_dir() -> PathBuf {
    sim::load::bundled_scenes_dir()
}

/// The bundled scene files' names (`kitchen_1`, ...), sorted.
#[pyfunction]
pub fn bundled_scene_names() -> Vec<String> {
    let dir = sim::load::bundled_scenes_dir();
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .into_iter()
        .flatten()
        .filter_map(|e| {
            let p = e.ok()?.path();
            let stem = p.file_stem()?.to_string_lossy().into_owned();
            (p.extension()? == "ron" && stem != "splits").then_some(stem)
        })
        .collect();
    names.sort();
    names
}

/// The splits manifest `scenes` names, as the command line reads `--scenes`: a manifest file, a
/// folder holding `splits.ron`, or a folder of scene files (one split, `all`); by default the
/// bundled one.
pub fn manifest(scenes: Option<&Path>) -> PyResult<Splits> {
    let path = match scenes {
        Some(p) if p.is_dir() && !p.join("splits.ron").is_file() => {
            let mut files: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| value_error(format!("{}: {e}", p.display())))?
                .filter_map(|e| Some(e.ok()?.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "ron"))
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(value_error(format!(
                    "{}: no scene files (*.ron) and no splits.ron",
                    p.display()
                )));
            }
            return Ok(Splits::of_files(p, &files));
        }
        Some(p) if p.is_dir() => p.join("splits.ron"),
        Some(p) => p.to_path_buf(),
        None => sim::load::bundled_scenes_dir().join("splits.ron"),
    };
    Splits::load(&path).map_err(sim_error)
}

/// Loads the scene `name` names: a `.ron` path, a bundled scene, or a scene of any split of the
/// manifest (`scenes`, or the bundled one), by the name datasets give it.
pub fn load(name: &str, scenes: Option<&Path>, options: &LoadOptions) -> PyResult<Arc<Scene>> {
    let as_path = PathBuf::from(name);
    if name.ends_with(".ron") || as_path.is_file() {
        return sim::load_scene(&as_path, options)
            .map(Arc::new)
            .map_err(sim_error);
    }
    let bundled = sim::load::bundled_scenes_dir().join(format!("{name}.ron"));
    if scenes.is_none() && bundled.is_file() {
        return sim::load_scene(&bundled, options)
            .map(Arc::new)
            .map_err(sim_error);
    }
    let splits = manifest(scenes)?;
    for split in splits.names() {
        if let Some(r) = splits.scenes(split).iter().find(|r| r.name() == name) {
            return splits
                .load_scene(r, options)
                .map(Arc::new)
                .map_err(sim_error);
        }
    }
    Err(value_error(format!(
        "no scene {name:?}: not a .ron file, not a bundled scene ({}), and no split of the manifest has it",
        bundled_scene_names().join(", ")
    )))
}
