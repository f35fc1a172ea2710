//! ALFRED's layout files for Hearth's floor plans (`gen/layouts/` in ALFRED's code, which its task
//! and navigation-graph code read): per floor plan `FloorPlan<n>-layout.npy` (the reachable grid,
//! `[x, z]` metres, float32), `FloorPlan<n>-objects.json` (the object types in it) and
//! `FloorPlan<n>-openable.json` (for each openable object, by its AI2-THOR-form id, a pose
//! `[x, z, rotation, horizon]` from which opening it works).

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use super::write_atomic;
use crate::action::{Action, Target};
use crate::env::{Env, EnvConfig};
use crate::error::SimError;
use crate::expert::find_view;
use crate::scene::Scene;
use hearth_api::npy::write_npy_f32;
use hearth_api::thor_object_id;

/// Poses `find_view` may try per openable object.
const MAX_PROBES: usize = 64;

/// One floor plan's layout files' contents.
#[derive(Clone, Debug, PartialEq)]
pub struct AlfredLayout {
    /// ALFRED's number (`FloorPlan<num>`).
    pub num: u32,
    /// Hearth's scene name.
    pub scene: String,
    /// The reachable grid, `[x, z]` metres, sorted.
    pub reachable: Vec<[f32; 2]>,
    /// Object and furniture types in the scene, sorted, once each.
    pub objects: Vec<String>,
    /// Openable object (AI2-THOR-form id) → `[x, z, rotation_deg, horizon_deg]`.
    pub openable: BTreeMap<String, [f32; 4]>,
    /// Openable objects no reachable pose opens (Hearth ids), left out of `openable`.
    pub unopenable: Vec<String>,
}

/// The layout of `scene` (its start state), numbered `num`.
pub fn alfred_layout(
    config: &EnvConfig,
    scene: Arc<Scene>,
    num: u32,
) -> Result<AlfredLayout, SimError> {
    let mut env = Env::new(config.clone(), scene.clone(), 0)?;
    let reachable = env
        .reachable_positions()
        .into_iter()
        .map(|p| [p.x, p.y])
        .collect();
    let mut objects: Vec<String> = (0..env.entities().len())
        .map(|i| env.object_type(i).name.clone())
        .collect();
    objects.sort();
    objects.dedup();
    let start = env.metadata();
    let mut openable = BTreeMap::new();
    let mut unopenable = Vec::new();
    for (i, o) in start.objects.iter().enumerate() {
        if !o.openable {
            continue;
        }
        let open = Action::OpenObject {
            target: Target::ObjectId(o.id.to_string()),
        };
        match find_view(&mut env, i, &open, MAX_PROBES, 1) {
            Some(v) => {
                let p = v.pose;
                openable.insert(
                    thor_object_id(&o.object_type, o.position),
                    [p.position.x, p.position.y, p.rotation_deg, p.horizon_deg],
                );
            }
            None => unopenable.push(o.id.to_string()),
        }
    }
    Ok(AlfredLayout {
        num,
        scene: scene.name.clone(),
        reachable,
        objects,
        openable,
        unopenable,
    })
}

/// Writes `layout`'s three files into `dir`.
pub fn write_alfred_layout(dir: &Path, layout: &AlfredLayout) -> Result<(), SimError> {
    let stem = format!("FloorPlan{}", layout.num);
    let flat: Vec<f32> = layout.reachable.iter().flatten().copied().collect();
    write_atomic(
        &dir.join(format!("{stem}-layout.npy")),
        &write_npy_f32(&[layout.reachable.len(), 2], &flat),
    )?;
    let json = |v: serde_json::Value, name: String| -> Result<(), SimError> {
        let path = dir.join(name);
        let text = serde_json::to_vec_pretty(&v).map_err(|e| SimError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        write_atomic(&path, &text)
    };
    json(
        serde_json::json!(layout.objects),
        format!("{stem}-objects.json"),
    )?;
    json(
        serde_json::json!(layout.openable),
        format!("{stem}-openable.json"),
    )
}
