//! From the file's text to a [`Scene`]: checks that need no physics, each problem a [`Diagnostic`].

use std::collections::{HashMap, HashSet};
use std::path::Path;
use std::sync::Arc;

use glam::{Vec2, Vec3};

use super::scene::{Entity, EntityKind, Light, Room, Scene, WALL_THICKNESS_M, Wall};
use super::scene_file::{ItemDesc, SceneFile};
use crate::articulation::ArticulatedModel;
use crate::catalogue::Catalogue;
use crate::diagnostic::Diagnostic;
use crate::geometry::{OrientedBox, distance_to_segment, is_self_intersecting, signed_area};
use crate::state::ObjectState;
use crate::types::{AgentPose, ObjectId, Pose, wrap_deg};

/// Largest coordinate magnitude accepted, metres.
pub const MAX_COORD_M: f32 = 500.0;
/// Most entities (furniture and objects together) in one scene.
pub const MAX_ENTITIES: usize = 4096;
/// Most rooms in one scene.
pub const MAX_ROOMS: usize = 64;
/// Most corners in one room outline.
pub const MAX_OUTLINE_POINTS: usize = 256;
/// Largest item edge, metres.
pub const MAX_ITEM_SIZE_M: f32 = 20.0;
/// Horizon limits, degrees (AI2-THOR's).
pub const HORIZON_RANGE_DEG: (f32, f32) = (-30.0, 60.0);

/// Collects diagnostics for one file.
pub(crate) struct Report {
    pub file: String,
    pub list: Vec<Diagnostic>,
}

impl Report {
    pub fn new(file: &str) -> Report {
        Report {
            file: file.to_string(),
            list: Vec::new(),
        }
    }

    pub fn item(&mut self, item: impl Into<String>, message: impl Into<String>) {
        self.list.push(Diagnostic {
            file: self.file.clone(),
            line_col: None,
            item: Some(item.into()),
            message: message.into(),
        });
    }

    pub fn at(&mut self, line_col: Option<(usize, usize)>, message: impl Into<String>) {
        self.list.push(Diagnostic {
            file: self.file.clone(),
            line_col,
            item: None,
            message: message.into(),
        });
    }
}

fn finite_in_range(values: &[f32]) -> bool {
    values
        .iter()
        .all(|v| v.is_finite() && v.abs() <= MAX_COORD_M)
}

/// Largest rotation accepted, degrees (either way).
pub const MAX_ROTATION_DEG: f32 = 360.0;

/// What is wrong with an angle `name` of `deg` degrees, if anything.
fn angle_problem(name: &str, deg: f32) -> Option<String> {
    if !deg.is_finite() {
        Some(format!(
            "{name} must be a finite number of degrees, got {deg}"
        ))
    } else if deg.abs() > MAX_ROTATION_DEG {
        Some(format!(
            "{name} {deg}° is outside [-{MAX_ROTATION_DEG}°, {MAX_ROTATION_DEG}°]: give the angle \
             in degrees, 0–360 ({deg}° turns as {}°)",
            crate::types::wrap_deg(deg).rem_euclid(360.0)
        ))
    } else {
        None
    }
}

fn coord_problem(values: &[f32]) -> Option<String> {
    if values.iter().any(|v| !v.is_finite()) {
        Some(format!(
            "coordinates must be finite numbers, got {values:?}"
        ))
    } else if !finite_in_range(values) {
        Some(format!("coordinates beyond ±{MAX_COORD_M} m: {values:?}"))
    } else {
        None
    }
}

/// Resolves a parsed file against the catalogue. Problems go to `report`; `None` when the file
/// is too broken to build a scene from.
pub(crate) fn resolve(
    file: SceneFile,
    path: &Path,
    catalogue: &Arc<Catalogue>,
    assets_dir: &Path,
    report: &mut Report,
) -> Option<Scene> {
    if file.version != 1 {
        report.item(
            "version",
            format!(
                "unsupported scene version {} (this Hearth reads version 1)",
                file.version
            ),
        );
        return None;
    }
    let name = file.name.clone().unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    });

    let rooms = resolve_rooms(&file, report);
    let walls = build_walls(&file, &rooms, report);
    let entities = resolve_entities(&file, catalogue, assets_dir, report);

    let a = &file.agent;
    let mut agent_start = None;
    if let Some(problem) = coord_problem(&[a.position.0, a.position.1])
        .or_else(|| angle_problem("rotation_deg", a.rotation_deg))
        .or_else(|| angle_problem("horizon_deg", a.horizon_deg))
    {
        report.item("agent", problem);
    } else if a.horizon_deg < HORIZON_RANGE_DEG.0 || a.horizon_deg > HORIZON_RANGE_DEG.1 {
        report.item(
            "agent",
            format!("horizon_deg {} outside [-30, 60]", a.horizon_deg),
        );
    } else {
        agent_start = Some(AgentPose {
            position: Vec2::new(a.position.0, a.position.1),
            rotation_deg: wrap_deg(a.rotation_deg),
            horizon_deg: a.horizon_deg,
        });
    }

    let mut lights = Vec::new();
    for (i, l) in file.lights.iter().enumerate() {
        let p = [l.position.0, l.position.1, l.position.2];
        if let Some(problem) = coord_problem(&p) {
            report.item(format!("lights[{i}]"), problem);
        } else if !(0.0..=10.0).contains(&l.intensity) {
            report.item(
                format!("lights[{i}]"),
                format!("intensity {} outside [0, 10]", l.intensity),
            );
        } else {
            lights.push(Light {
                position: Vec3::from(p),
                intensity: l.intensity,
                colour: l.colour,
            });
        }
    }

    let scene = Scene {
        name,
        file: report.file.clone(),
        room_type: file.room_type,
        description: file.description,
        rooms: rooms?,
        walls,
        entities,
        agent_start: agent_start?,
        lights,
        catalogue: catalogue.clone(),
        out_of_reach: Vec::new(),
    };
    if !scene.on_floor(scene.agent_start.position) {
        report.item(
            "agent",
            format!(
                "start {:?} is not on the floor of any room",
                file.agent.position
            ),
        );
    }
    for (i, e) in scene.entities.iter().enumerate() {
        let t = scene.object_type(i);
        let c = e.pose.position;
        if t.placement != crate::catalogue::Placement::Wall && !scene.on_floor(Vec2::new(c.x, c.z))
        {
            report.item(
                &e.label,
                format!("stands outside every room at ({:.2}, {:.2})", c.x, c.z),
            );
        }
    }
    Some(scene)
}

fn resolve_rooms(file: &SceneFile, report: &mut Report) -> Option<Vec<Room>> {
    if file.rooms.is_empty() {
        report.item("rooms", "a scene needs at least one room");
        return None;
    }
    if file.rooms.len() > MAX_ROOMS {
        report.item(
            "rooms",
            format!(
                "{} rooms; at most {MAX_ROOMS} are allowed",
                file.rooms.len()
            ),
        );
        return None;
    }
    let mut rooms = Vec::new();
    let mut ok = true;
    for (i, r) in file.rooms.iter().enumerate() {
        let name = r.name.clone().unwrap_or_else(|| format!("room{i}"));
        let label = format!("rooms[{i}] {name:?}");
        if r.outline.len() < 3 || r.outline.len() > MAX_OUTLINE_POINTS {
            report.item(
                &label,
                format!(
                    "outline needs 3 to {MAX_OUTLINE_POINTS} corners, has {}",
                    r.outline.len()
                ),
            );
            ok = false;
            continue;
        }
        let flat: Vec<f32> = r.outline.iter().flat_map(|&(x, z)| [x, z]).collect();
        if let Some(problem) = coord_problem(&flat) {
            report.item(&label, problem);
            ok = false;
            continue;
        }
        let mut outline: Vec<Vec2> = r.outline.iter().map(|&(x, z)| Vec2::new(x, z)).collect();
        if is_self_intersecting(&outline) {
            report.item(&label, "outline crosses itself");
            ok = false;
            continue;
        }
        let area = signed_area(&outline);
        if area.abs() < 0.5 {
            report.item(
                &label,
                format!("floor area {:.2} m² is below 0.5 m²", area.abs()),
            );
            ok = false;
            continue;
        }
        if outline.windows(2).any(|w| (w[0] - w[1]).length() < 0.05)
            || (outline[0] - outline[outline.len() - 1]).length() < 0.05
        {
            report.item(
                &label,
                "outline has repeated corners (edges shorter than 5 cm)",
            );
            ok = false;
            continue;
        }
        if area < 0.0 {
            outline.reverse();
        }
        if !(1.0..=10.0).contains(&r.wall_height_m) {
            report.item(
                &label,
                format!("wall_height_m {} outside [1, 10]", r.wall_height_m),
            );
            ok = false;
            continue;
        }
        rooms.push(Room {
            name,
            outline,
            wall_height_m: r.wall_height_m,
            floor_colour: r.floor_colour,
            wall_colour: r.wall_colour,
        });
    }
    ok.then_some(rooms)
}

/// Splits each outline edge around the doorways on it and gives each piece a box: outside the
/// outline for exterior walls, centred on the line for partitions shared with another room.
fn build_walls(file: &SceneFile, rooms: &Option<Vec<Room>>, report: &mut Report) -> Vec<Wall> {
    let Some(rooms) = rooms else {
        return Vec::new();
    };
    let mut gaps_used = vec![false; file.doorways.len()];
    let mut walls = Vec::new();
    for (d, door) in file.doorways.iter().enumerate() {
        let label = format!("doorways[{d}]");
        if let Some(problem) = coord_problem(&[door.at.0, door.at.1, door.width_m, door.height_m]) {
            report.item(&label, problem);
            gaps_used[d] = true;
        } else if !(0.5..=5.0).contains(&door.width_m) || !(1.0..=10.0).contains(&door.height_m) {
            report.item(
                &label,
                "width_m must be in [0.5, 5] and height_m in [1, 10]",
            );
            gaps_used[d] = true;
        }
    }
    let mut partitions_built: Vec<(Vec2, Vec2)> = Vec::new();
    for (ri, room) in rooms.iter().enumerate() {
        let n = room.outline.len();
        for e in 0..n {
            let (a, b) = (room.outline[e], room.outline[(e + 1) % n]);
            let len = (b - a).length();
            let dir = (b - a) / len;
            // Counter-clockwise outline: the outward normal is to the right of a→b.
            let outward = Vec2::new(dir.y, -dir.x);
            let probe = (a + b) * 0.5 + outward * (WALL_THICKNESS_M * 0.5);
            let partition = rooms
                .iter()
                .enumerate()
                .any(|(j, r)| j != ri && crate::geometry::point_in_polygon(probe, &r.outline));
            if partition {
                let key = if (a.x, a.y) < (b.x, b.y) {
                    (a, b)
                } else {
                    (b, a)
                };
                if partitions_built
                    .iter()
                    .any(|(p, q)| (*p - key.0).length() < 1e-3 && (*q - key.1).length() < 1e-3)
                {
                    continue;
                }
                partitions_built.push(key);
            }
            // Intervals along the edge, in metres from a, that are open.
            let mut gaps: Vec<(f32, f32, f32)> = Vec::new();
            for (d, door) in file.doorways.iter().enumerate() {
                let p = Vec2::new(door.at.0, door.at.1);
                if !door.width_m.is_finite() || !door.height_m.is_finite() || !p.is_finite() {
                    continue;
                }
                if distance_to_segment(p, a, b) <= 0.05 {
                    let t = (p - a).dot(dir);
                    let (lo, hi) = (t - door.width_m * 0.5, t + door.width_m * 0.5);
                    if lo < -1e-3 || hi > len + 1e-3 {
                        if !gaps_used[d] {
                            report.item(
                                format!("doorways[{d}]"),
                                format!(
                                    "a {:.2} m doorway does not fit on the {:.2} m wall it lies on",
                                    door.width_m, len
                                ),
                            );
                        }
                    } else {
                        gaps.push((
                            lo.max(0.0),
                            hi.min(len),
                            door.height_m.min(room.wall_height_m),
                        ));
                    }
                    gaps_used[d] = true;
                }
            }
            gaps.sort_by(|x, y| x.0.total_cmp(&y.0));
            let mut pieces: Vec<(f32, f32, f32, f32)> = Vec::new(); // (from, to, bottom, top)
            let mut cursor = 0.0;
            for &(lo, hi, h) in &gaps {
                if lo > cursor {
                    pieces.push((cursor, lo, 0.0, room.wall_height_m));
                }
                if h < room.wall_height_m {
                    pieces.push((lo, hi, h, room.wall_height_m));
                }
                cursor = cursor.max(hi);
            }
            if cursor < len {
                pieces.push((cursor, len, 0.0, room.wall_height_m));
            }
            // Exterior walls reach past convex corners by one thickness so the corners close; at
            // reflex corners (the inside of an L) that would poke into the room.
            let convex = |k: usize| {
                let (p, c, q) = (
                    room.outline[(k + n - 1) % n],
                    room.outline[k],
                    room.outline[(k + 1) % n],
                );
                (c - p).perp_dot(q - c) > 0.0
            };
            let extend_start = if partition || !convex(e) {
                0.0
            } else {
                WALL_THICKNESS_M
            };
            let extend_end = if partition || !convex((e + 1) % n) {
                0.0
            } else {
                WALL_THICKNESS_M
            };
            for (from, to, bottom, top) in pieces {
                if to - from < 1e-3 {
                    continue;
                }
                let from = if from <= 0.0 {
                    from - extend_start
                } else {
                    from
                };
                let to = if to >= len { to + extend_end } else { to };
                let mid = a + dir * ((from + to) * 0.5);
                let offset = if partition {
                    0.0
                } else {
                    WALL_THICKNESS_M * 0.5
                };
                let c = mid + outward * offset;
                walls.push(Wall {
                    room: ri,
                    edge: e,
                    bounds: OrientedBox {
                        center: Vec3::new(c.x, (bottom + top) * 0.5, c.y),
                        half_extents: Vec3::new(
                            (to - from) * 0.5,
                            (top - bottom) * 0.5,
                            WALL_THICKNESS_M * 0.5,
                        ),
                        // Local +x runs along the wall: (cos φ, -sin φ) = dir.
                        yaw_deg: (-dir.y).atan2(dir.x).to_degrees(),
                    },
                    colour: room.wall_colour,
                });
            }
        }
    }
    for (d, used) in gaps_used.iter().enumerate() {
        if !used {
            report.item(
                format!("doorways[{d}]"),
                "does not lie on any wall (must be within 5 cm of a room edge)",
            );
        }
    }
    walls
}

fn resolve_entities(
    file: &SceneFile,
    catalogue: &Arc<Catalogue>,
    assets_dir: &Path,
    report: &mut Report,
) -> Vec<Entity> {
    let total = file.furniture.len() + file.objects.len();
    if total > MAX_ENTITIES {
        report.item(
            "objects",
            format!("{total} items; at most {MAX_ENTITIES} are allowed"),
        );
        return Vec::new();
    }
    let mut entities = Vec::new();
    let mut counters: HashMap<String, usize> = HashMap::new();
    let mut explicit: HashSet<String> = file
        .furniture
        .iter()
        .chain(&file.objects)
        .filter_map(|i| i.id.clone())
        .collect();
    let mut seen: HashSet<String> = HashSet::new();
    let mut models: HashMap<String, Arc<ArticulatedModel>> = HashMap::new();
    let lists = [
        ("furniture", EntityKind::Furniture, &file.furniture),
        ("objects", EntityKind::Object, &file.objects),
    ];
    for (list_name, kind, items) in lists {
        for (i, item) in items.iter().enumerate() {
            if let Some(e) = resolve_item(
                list_name,
                i,
                kind,
                item,
                catalogue,
                assets_dir,
                &mut counters,
                &mut explicit,
                &mut models,
                report,
            ) {
                if !seen.insert(e.id.0.clone()) {
                    report.item(&e.label, format!("id {:?} is used twice", e.id.0));
                    continue;
                }
                entities.push(e);
            }
        }
    }
    entities
}

#[allow(clippy::too_many_arguments)]
fn resolve_item(
    list_name: &str,
    i: usize,
    kind: EntityKind,
    item: &ItemDesc,
    catalogue: &Arc<Catalogue>,
    assets_dir: &Path,
    counters: &mut HashMap<String, usize>,
    explicit: &mut HashSet<String>,
    models: &mut HashMap<String, Arc<ArticulatedModel>>,
    report: &mut Report,
) -> Option<Entity> {
    let Some(type_index) = catalogue.index_of(&item.kind) else {
        let hint = catalogue
            .suggest(&item.kind)
            .map(|s| format!(" (did you mean {s:?}?)"))
            .unwrap_or_default();
        report.item(
            format!("{list_name}[{i}] {:?}", item.kind),
            format!("unknown type{hint}"),
        );
        return None;
    };
    let t = catalogue.get(type_index);
    let id = match &item.id {
        Some(id) => id.clone(),
        None => loop {
            let n = counters.entry(item.kind.clone()).or_insert(0);
            *n += 1;
            let candidate = format!("{}_{}", item.kind, n);
            if !explicit.contains(&candidate) {
                break candidate;
            }
        },
    };
    explicit.insert(id.clone());
    let label = format!("{list_name}[{i}] {id:?}");
    let mut ok = true;
    if id.is_empty()
        || id.len() > 64
        || !id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        report.item(&label, "id must be 1-64 letters, digits, '_' or '-'");
        ok = false;
    }
    match (kind, t.pickupable) {
        (EntityKind::Furniture, true) => {
            report.item(
                &label,
                format!("{} is pickupable: list it under objects", t.name),
            );
            ok = false;
        }
        (EntityKind::Object, false) => {
            report.item(
                &label,
                format!("{} is not pickupable: list it under furniture", t.name),
            );
            ok = false;
        }
        _ => {}
    }
    let (x, y, z) = item.position;
    if let Some(problem) =
        coord_problem(&[x, y, z]).or_else(|| angle_problem("rotation_deg", item.rotation_deg))
    {
        report.item(&label, problem);
        return None;
    }
    let size = item.size_m.unwrap_or(t.size_m);
    let size_ok = [size.0, size.1, size.2]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0 && *v <= MAX_ITEM_SIZE_M);
    if !size_ok {
        report.item(
            &label,
            format!("size_m must be positive and at most {MAX_ITEM_SIZE_M} m, got {size:?}"),
        );
        return None;
    }
    for (flag, set, affords) in [
        ("open", item.open, t.openable),
        ("on", item.on, t.toggleable),
        ("dirty", item.dirty, t.dirtyable),
    ] {
        if set && !affords {
            report.item(
                &label,
                format!("'{flag}' is set but {} cannot be {flag}", t.name),
            );
            ok = false;
        }
    }
    let asset = item.asset.clone().or_else(|| t.asset.clone());
    let mut model = None;
    if let Some(asset) = &asset {
        if let Err(problem) = check_asset_path(asset, assets_dir) {
            report.item(&label, problem);
            ok = false;
        } else if let Some(m) = models.get(asset) {
            model = Some(m.clone());
        } else {
            match ArticulatedModel::load(&assets_dir.join(asset)) {
                Ok(m) => {
                    let m = Arc::new(m);
                    models.insert(asset.clone(), m.clone());
                    model = Some(m);
                }
                Err(problem) => {
                    report.item(&label, format!("asset {asset:?}: {problem}"));
                    ok = false;
                }
            }
        }
    }
    ok.then(|| Entity {
        id: ObjectId(id),
        type_index,
        kind,
        label,
        pose: Pose {
            position: Vec3::new(x, y, z),
            yaw_deg: wrap_deg(item.rotation_deg),
        },
        size_m: Vec3::new(size.0, size.1, size.2),
        colour: item.colour.unwrap_or(t.colour),
        asset,
        model,
        initial_state: ObjectState {
            is_open: item.open,
            is_on: item.on,
            is_dirty: item.dirty,
            ..Default::default()
        },
    })
}

/// An asset path must be relative, stay inside the assets folder, name a `.urdf` file and exist.
pub(crate) fn check_asset_path(asset: &str, assets_dir: &Path) -> Result<(), String> {
    let p = Path::new(asset);
    if p.is_absolute() || asset.starts_with('/') || asset.starts_with('\\') || asset.contains(':') {
        return Err(format!(
            "asset {asset:?} must be a path relative to the assets folder"
        ));
    }
    if p.components()
        .any(|c| !matches!(c, std::path::Component::Normal(_)))
    {
        return Err(format!(
            "asset {asset:?} must stay inside the assets folder (no '..' or '.')"
        ));
    }
    if p.extension().and_then(|e| e.to_str()) != Some("urdf") {
        return Err(format!("asset {asset:?} is not a .urdf file"));
    }
    if !assets_dir.join(p).is_file() {
        return Err(format!(
            "asset {asset:?} not found in {} ({})",
            assets_dir.display(),
            crate::install_dirs::where_looked("assets", crate::install_dirs::ASSETS_ENV)
        ));
    }
    Ok(())
}
