//! Loading a scene file: parse, resolve, then the checks that need physics (overlaps,
//! settling, a free start, reachable receptacles). Every problem is reported, none panics.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{Vec2, Vec3};

use crate::catalogue::{Catalogue, Placement};
use crate::diagnostic::Diagnostic;
use crate::error::SimError;
use crate::install_dirs::default_assets_dir;
use crate::navigation::{AgentConfig, Blocked, NavGraph, check_stand};
use crate::physics::{BodyRef, PhysicsConfig, PhysicsWorld};
use crate::scene::{EntityKind, Report, Scene, SceneFile, resolve};

/// Largest scene file read, bytes.
pub const MAX_SCENE_BYTES: u64 = 8 * 1024 * 1024;
/// Deepest nesting the RON parser follows.
pub const MAX_NESTING: usize = 32;
/// How far apart overlapping boxes must reach into each other to count as "inside", metres.
pub const OVERLAP_TOLERANCE_M: f32 = 0.01;
/// How far an object may move while settling at load and still count as resting where placed, metres.
pub const SETTLE_DRIFT_M: f32 = 0.03;

/// What loading needs besides the file.
#[derive(Clone, Debug)]
pub struct LoadOptions {
    /// Object types. Default: the bundled catalogue.
    pub catalogue: Arc<Catalogue>,
    /// Folder that asset paths in scenes are relative to. Default: [`default_assets_dir`]
    /// (`$HEARTH_ASSETS`, next to the binary, an installed prefix, the source tree).
    pub assets_dir: PathBuf,
    /// Agent constants used by the start and reachability checks. Default: AI2-THOR's.
    pub agent: AgentConfig,
    /// Physics used to settle objects. Default: [`PhysicsConfig::default`].
    pub physics: PhysicsConfig,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            catalogue: Catalogue::bundled(),
            assets_dir: default_assets_dir(),
            agent: AgentConfig::default(),
            physics: PhysicsConfig::default(),
        }
    }
}

/// Reads, parses and validates the scene at `path`.
pub fn load_scene(path: &Path, options: &LoadOptions) -> Result<Scene, SimError> {
    let text = read_scene_text(path)?;
    load_scene_str(&text, path, options)
}

/// The scene at `path` as authored (parsed and resolved, not settled) and every problem loading
/// it finds, for drawing a scene that does not load. Fails only where there is nothing to draw:
/// the file cannot be read, parsed or resolved.
pub fn load_scene_as_authored(
    path: &Path,
    options: &LoadOptions,
) -> Result<(Scene, Vec<Diagnostic>), SimError> {
    let text = read_scene_text(path)?;
    let mut report = Report::new(&path.display().to_string());
    let scene = parse_scene_file(&text, &mut report).and_then(|file| {
        resolve(
            file,
            path,
            &options.catalogue,
            &options.assets_dir,
            &mut report,
        )
    });
    match scene {
        Some(scene) if report.list.is_empty() => {
            let problems = match load_scene_str(&text, path, options) {
                Err(SimError::Scene(list)) => list,
                Err(e) => vec![Diagnostic {
                    file: report.file.clone(),
                    line_col: None,
                    item: None,
                    message: e.to_string(),
                }],
                Ok(_) => Vec::new(),
            };
            Ok((scene, problems))
        }
        _ => Err(SimError::Scene(report.list)),
    }
}

/// A scene file's text: bounded in size, UTF-8; problems name the file.
fn read_scene_text(path: &Path) -> Result<String, SimError> {
    let label = path.display().to_string();
    let problem = |message: String| {
        SimError::Scene(vec![Diagnostic {
            file: label.clone(),
            line_col: None,
            item: None,
            message,
        }])
    };
    let meta = std::fs::metadata(path).map_err(|e| problem(e.to_string()))?;
    if meta.len() > MAX_SCENE_BYTES {
        return Err(problem(format!(
            "file is {} bytes; scenes are limited to {MAX_SCENE_BYTES}",
            meta.len()
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| problem(e.to_string()))?;
    String::from_utf8(bytes).map_err(|_| problem("not a text file (invalid UTF-8)".to_string()))
}

/// Parses and validates scene text; `path` names it in diagnostics and gives the default name.
pub fn load_scene_str(text: &str, path: &Path, options: &LoadOptions) -> Result<Scene, SimError> {
    let mut report = Report::new(&path.display().to_string());
    let scene = parse_scene_file(text, &mut report).and_then(|file| {
        resolve(
            file,
            path,
            &options.catalogue,
            &options.assets_dir,
            &mut report,
        )
    });
    match scene {
        Some(mut scene) if report.list.is_empty() => {
            // Untrusted input must never take the process down: should the physics engine
            // itself panic on some geometry, that becomes one more problem in the report.
            let checked = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                let mut inner = Report::new(&report.file);
                physical_checks(&mut scene, options, &mut inner);
                (scene, inner.list)
            }));
            let scene = match checked {
                Ok((scene, problems)) => {
                    report.list.extend(problems);
                    scene
                }
                Err(panic) => {
                    let what = panic
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default();
                    report.at(
                        None,
                        format!("the physics engine failed on this scene: {what}"),
                    );
                    return Err(SimError::Scene(report.list));
                }
            };
            if report.list.is_empty() {
                Ok(scene)
            } else {
                Err(SimError::Scene(report.list))
            }
        }
        _ => Err(SimError::Scene(report.list)),
    }
}

/// Parses RON text into the file structure, reporting syntax errors with line and column.
pub fn parse_scene_file_str(text: &str, file_label: &str) -> Result<SceneFile, Vec<Diagnostic>> {
    let mut report = Report::new(file_label);
    parse_scene_file(text, &mut report).ok_or(report.list)
}

fn parse_scene_file(text: &str, report: &mut Report) -> Option<SceneFile> {
    if text.trim().is_empty() {
        report.at(None, "empty file");
        return None;
    }
    let options = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .with_recursion_limit(MAX_NESTING);
    match options.from_str::<SceneFile>(text) {
        Ok(f) => Some(f),
        Err(e) => {
            let pos = e.span.start;
            let message = super::parse_hints::explain(text, &e.code, (pos.line, pos.col));
            report.at(Some((pos.line, pos.col)), message);
            None
        }
    }
}

/// Which of two overlapping entities to blame and what to say: an object sunk into furniture
/// is named first, with how deep it sinks and the height it should stand at; otherwise the
/// first is inside the second.
fn overlap_message(scene: &Scene, i: usize, j: usize) -> (String, String) {
    let (a, b) = (&scene.entities[i], &scene.entities[j]);
    let (object, furniture) = match (a.kind, b.kind) {
        (EntityKind::Object, EntityKind::Furniture) => (a, b),
        (EntityKind::Furniture, EntityKind::Object) => (b, a),
        _ => return (a.label.clone(), format!("is inside {}", b.id)),
    };
    let ob = object.bounds();
    let centre = Vec2::new(ob.center.x, ob.center.z);
    let openness = if furniture.initial_state.is_open {
        1.0
    } else {
        0.0
    };
    // The surface the object reaches into: the highest top of the furniture's boxes under its
    // centre that lies between its bottom and its top.
    let top = furniture
        .parts_at(&furniture.pose, openness)
        .into_iter()
        .map(|(_, part, _)| part)
        .filter(|p| p.footprint_contains(centre) && p.top() > ob.bottom() && p.top() <= ob.top())
        .map(|p| p.top())
        .fold(f32::NEG_INFINITY, f32::max);
    if top.is_finite() {
        let depth_cm = (top - ob.bottom()) * 100.0;
        (
            object.label.clone(),
            format!(
                "sinks {depth_cm:.1} cm into {}: its bottom is at y = {:.3} m, the surface it \
                 should rest on at {top:.3} m; set its y to {top:.3}",
                furniture.id,
                ob.bottom()
            ),
        )
    } else {
        (object.label.clone(), format!("is inside {}", furniture.id))
    }
}

/// How far the nearest of the reachable camera positions (`grid`, at `camera_m` above the floor)
/// is from the box `b`, metres.
fn nearest_camera_m(grid: &[Vec2], b: &crate::geometry::OrientedBox, camera_m: f32) -> f32 {
    grid.iter()
        .map(|p| b.distance(Vec3::new(p.x, camera_m, p.y)))
        .fold(f32::INFINITY, f32::min)
}

fn physical_checks(scene: &mut Scene, options: &LoadOptions, report: &mut Report) {
    let mut physics = PhysicsWorld::build(scene, &options.physics, options.agent.shape());
    let n = scene.entities.len();

    // Inside walls, inside each other.
    for i in 0..n {
        let placement_i = scene.object_type(i).placement;
        for hit in physics.penetrations(i, OVERLAP_TOLERANCE_M) {
            match hit {
                BodyRef::Wall(_) if placement_i != Placement::Wall => {
                    report.item(
                        &scene.entities[i].label,
                        format!("is inside {}", hit.describe(scene, &scene.entities)),
                    );
                }
                BodyRef::Entity(j) if j > i => {
                    let pj = scene.object_type(j).placement;
                    let fixture_on_furniture = (placement_i == Placement::Fixture
                        && scene.entities[j].kind == EntityKind::Furniture)
                        || (pj == Placement::Fixture
                            && scene.entities[i].kind == EntityKind::Furniture);
                    if !fixture_on_furniture {
                        let (label, message) = overlap_message(scene, i, j);
                        report.item(label, message);
                    }
                }
                _ => {}
            }
        }
    }
    if !report.list.is_empty() {
        return;
    }

    // Objects come to rest where they were placed.
    let before: Vec<_> = (0..n).map(|i| physics.entity_pose(i)).collect();
    let outcome = physics.settle();
    for i in 0..n {
        if scene.entities[i].kind != EntityKind::Object {
            continue;
        }
        let after = physics.entity_pose(i);
        let moved = after.position - before[i].position;
        let label = &scene.entities[i].label;
        if !outcome.at_rest && physics.is_moving(i) {
            report.item(
                label,
                format!(
                    "does not come to rest: still moving after {} physics steps",
                    outcome.steps
                ),
            );
        } else if moved.y < -SETTLE_DRIFT_M {
            report.item(
                label,
                format!(
                    "does not rest on a surface: it fell {:.2} m when the scene settled",
                    -moved.y
                ),
            );
        } else if moved.length() > SETTLE_DRIFT_M {
            report.item(
                label,
                format!(
                    "does not rest where placed: it moved {:.2} m when the scene settled",
                    moved.length()
                ),
            );
        }
    }
    for (i, e) in scene.entities.iter_mut().enumerate() {
        e.pose = physics.entity_pose(i);
    }

    // A free start, and every receptacle within reach of some reachable position.
    let start = scene.agent_start.position;
    match check_stand(&physics, scene, start, None) {
        Err(Blocked::By(b)) => report.item(
            "agent",
            format!(
                "start is not free floor: the agent's body overlaps {}",
                b.describe(scene, &scene.entities)
            ),
        ),
        Err(Blocked::NoFloor) => report.item("agent", "start is not on the floor"),
        Ok(()) => {
            let grid =
                NavGraph::build(&physics, scene, start, options.agent.step_m, None).positions();
            let reach = options.agent.visibility_distance_m;
            for (i, e) in scene.entities.iter().enumerate() {
                if !scene.object_type(i).is_receptacle() {
                    continue;
                }
                let nearest = nearest_camera_m(&grid, &e.bounds(), options.agent.camera_height_m);
                if nearest > reach {
                    report.item(
                        &e.label,
                        format!("receptacle cannot be reached: the nearest reachable camera position is {nearest:.3} m away (limit {reach:.3} m)"),
                    );
                }
            }
            // Objects out of every camera's reach (less the expert's 5 cm margin): a warning
            // for `scene check`, and what the generator leaves out.
            scene.out_of_reach = (0..scene.entities.len())
                .filter(|&i| scene.object_type(i).pickupable)
                .map(|i| {
                    let b = scene.entities[i].bounds();
                    (
                        i,
                        nearest_camera_m(&grid, &b, options.agent.camera_height_m),
                    )
                })
                .filter(|&(_, d)| d > reach - 0.05)
                .collect();
        }
    }
}
