//! Finding a scene by what a Python user calls it: a path to a RON file, a bundled scene's
//! name (`kitchen_1`), or the id of a split's generated scene (`gen_kitchen_27`, `gen_bathroom_3_v1`).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pyo3::prelude::*;
use sim::splits::{SceneRef, Splits};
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

/// The splits manifest `scenes` names, as the command line reads `--scenes` (`Splits::locate`):
/// a manifest file, a folder holding `splits.ron`, or a folder of scene files (one split,
/// `all`); by default the bundled one.
pub fn manifest(scenes: Option<&Path>) -> PyResult<Splits> {
    Splits::locate(scenes).map_err(sim_error)
}

/// A scene and, when it came from a manifest, the reference it was loaded by (whose other
/// layouts `SetObjectPoses` may switch to).
pub struct Loaded {
    pub scene: Arc<Scene>,
    pub reference: Option<SceneRef>,
}

/// Loads the scene `name` names: a `.ron` path, a bundled scene, ALFRED's `FloorPlan<n>` (the
/// manifest's numbering, `Splits::floor_plan_numbers`), or a scene of any split of the manifest
/// (`scenes`, or the bundled one) by the name datasets give it.
pub fn load(name: &str, scenes: Option<&Path>, options: &LoadOptions) -> PyResult<Loaded> {
    let as_path = PathBuf::from(name);
    let plain = |scene: Scene| Loaded {
        scene: Arc::new(scene),
        reference: None,
    };
    if name.ends_with(".ron") || as_path.is_file() {
        return sim::load_scene(&as_path, options)
            .map(plain)
            .map_err(sim_error);
    }
    let splits = manifest(scenes)?;
    let reference = match name
        .strip_prefix("FloorPlan")
        .and_then(|n| n.parse::<u32>().ok())
    {
        Some(n) => splits
            .floor_plan_numbers()
            .into_iter()
            .find_map(|(r, k)| (k == n).then_some(r)),
        None => splits.names().into_iter().find_map(|split| {
            splits
                .scenes(split)
                .iter()
                .find(|r| r.name() == name)
                .cloned()
        }),
    };
    if let Some(r) = reference {
        let scene = splits.load_scene(&r, options).map_err(sim_error)?;
        return Ok(Loaded {
            scene: Arc::new(scene),
            reference: Some(r),
        });
    }
    let bundled = sim::load::bundled_scenes_dir().join(format!("{name}.ron"));
    if scenes.is_none() && bundled.is_file() {
        return sim::load_scene(&bundled, options)
            .map(plain)
            .map_err(sim_error);
    }
    Err(value_error(format!(
        "no scene {name:?}: not a .ron file, not a bundled scene ({}), not FloorPlan<n> of the \
         manifest's numbering, and no split of the manifest has it",
        bundled_scene_names().join(", ")
    )))
}

/// The layouts of `r`'s floor plan that `SetObjectPoses` may switch between: a generated floor
/// plan's variants 0 to `MAX_VARIANT` (a file has only its own).
pub const MAX_VARIANT: u64 = 8;

/// Whether every pose (object id, x, y, z) is where `scene` has that object, within 3 cm; the
/// first that is not, as a sentence, otherwise.
pub fn poses_match(scene: &Scene, poses: &[(String, f32, f32, f32)]) -> Result<(), String> {
    for (id, x, y, z) in poses {
        let Some(i) = scene.entity_index(id) else {
            return Err(format!("{} has no object {id}", scene.name));
        };
        let p = scene.entities[i].pose.position;
        let d = p.distance(glam::Vec3::new(*x, *y, *z));
        if d > 0.03 {
            return Err(format!("{id} is {d:.2} m from there in {}", scene.name));
        }
    }
    Ok(())
}

/// The layout of `r`'s floor plan that has every object where `poses` puts it.
pub fn layout_with(
    r: &SceneRef,
    poses: &[(String, f32, f32, f32)],
    scenes: Option<&Path>,
    options: &LoadOptions,
) -> PyResult<Option<Arc<Scene>>> {
    let SceneRef::Generated { room, seed, .. } = r else {
        return Ok(None);
    };
    let splits = manifest(scenes)?;
    for variant in 0..=MAX_VARIANT {
        let candidate = SceneRef::Generated {
            room: *room,
            seed: *seed,
            variant,
        };
        if &candidate == r {
            continue;
        }
        let Ok(scene) = splits.load_scene(&candidate, options) else {
            continue;
        };
        if poses_match(&scene, poses).is_ok() {
            return Ok(Some(Arc::new(scene)));
        }
    }
    Ok(None)
}
