//! A labelled top-down map of a scene: floor, walls, the reachable grid, furniture, objects and the agent.

use font8x8::UnicodeFonts;
use glam::Vec2;

use super::image::RgbImage;
use crate::diagnostic::Diagnostic;
use crate::geometry::{OrientedBox, point_in_polygon};
use crate::scene::{EntityKind, Scene};
use crate::types::Pose;
use hearth_api::Metadata;

/// Pixels per metre.
const SCALE: f32 = 80.0;
const MARGIN_M: f32 = 0.4;

struct Canvas {
    image: RgbImage,
    origin: Vec2,
}

impl Canvas {
    /// World (x, z) → pixel; +x right, +z up, as seen from above.
    fn px(&self, p: Vec2) -> (f32, f32) {
        (
            (p.x - self.origin.x) * SCALE,
            self.image.height as f32 - (p.y - self.origin.y) * SCALE,
        )
    }

    fn world(&self, x: i32, y: i32) -> Vec2 {
        Vec2::new(
            self.origin.x + (x as f32 + 0.5) / SCALE,
            self.origin.y + (self.image.height as f32 - y as f32 - 0.5) / SCALE,
        )
    }

    fn fill_box(&mut self, b: &OrientedBox, colour: [u8; 3], outline: Option<[u8; 3]>) {
        let corners = b.footprint().map(|c| self.px(c));
        let (x0, x1) = corners.iter().fold((f32::MAX, f32::MIN), |(lo, hi), c| {
            (lo.min(c.0), hi.max(c.0))
        });
        let (y0, y1) = corners.iter().fold((f32::MAX, f32::MIN), |(lo, hi), c| {
            (lo.min(c.1), hi.max(c.1))
        });
        for y in y0.floor() as i32..=y1.ceil() as i32 {
            for x in x0.floor() as i32..=x1.ceil() as i32 {
                let w = self.world(x, y);
                if b.footprint_contains(w) {
                    let edge = outline.is_some() && {
                        let inner = OrientedBox {
                            half_extents: b.half_extents - glam::Vec3::splat(1.5 / SCALE),
                            ..*b
                        };
                        !inner.footprint_contains(w)
                    };
                    self.image.put(
                        x,
                        y,
                        if edge {
                            outline.unwrap_or(colour)
                        } else {
                            colour
                        },
                    );
                }
            }
        }
    }

    /// A 3-pixel outline around the footprint of `b`.
    fn outline_box(&mut self, b: &OrientedBox, colour: [u8; 3]) {
        let corners = b.footprint();
        for k in 0..4 {
            self.line(corners[k], corners[(k + 1) % 4], colour, 3);
        }
    }

    fn disc(&mut self, c: Vec2, radius_px: f32, colour: [u8; 3]) {
        let (cx, cy) = self.px(c);
        let r = radius_px.ceil() as i32;
        for dy in -r..=r {
            for dx in -r..=r {
                if (dx * dx + dy * dy) as f32 <= radius_px * radius_px {
                    self.image.put(cx as i32 + dx, cy as i32 + dy, colour);
                }
            }
        }
    }

    fn line(&mut self, a: Vec2, b: Vec2, colour: [u8; 3], width: i32) {
        let (ax, ay) = self.px(a);
        let (bx, by) = self.px(b);
        let n = ((bx - ax).abs().max((by - ay).abs()) as i32).max(1);
        for k in 0..=n {
            let t = k as f32 / n as f32;
            let (x, y) = (ax + (bx - ax) * t, ay + (by - ay) * t);
            for dy in -width / 2..=width / 2 {
                for dx in -width / 2..=width / 2 {
                    self.image.put(x as i32 + dx, y as i32 + dy, colour);
                }
            }
        }
    }

    /// Writes `s` centred on pixel `(cx, cy)`, in 8×8 glyphs with a dark shadow.
    fn text_px(&mut self, (cx, cy): (f32, f32), s: &str, colour: [u8; 3]) {
        let x0 = cx as i32 - (s.len() as i32 * 8) / 2;
        let y0 = cy as i32 - 4;
        for (k, ch) in s.chars().enumerate() {
            let Some(glyph) = font8x8::BASIC_FONTS.get(ch) else {
                continue;
            };
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    let x = x0 + k as i32 * 8 + col;
                    let y = y0 + row as i32;
                    if bits & (1 << col) != 0 {
                        self.image.put(x, y, colour);
                    } else if row > 0 && glyph[row - 1] & (1 << col) != 0 {
                        self.image.put(x, y, [20, 20, 20]);
                    }
                }
            }
        }
    }
}

/// Draws the map for `scene` in the state `metadata` describes, with `reachable` grid points.
pub fn top_down_map(scene: &Scene, metadata: &Metadata, reachable: &[Vec2]) -> RgbImage {
    let poses: Vec<Pose> = metadata
        .objects
        .iter()
        .map(|o| Pose {
            position: o.position,
            yaw_deg: o.rotation_deg,
        })
        .collect();
    let a = &metadata.agent;
    let agent = (Vec2::new(a.position.x, a.position.z), a.rotation_deg);
    draw(scene, &poses, agent, reachable, &[])
}

/// Draws `scene` as authored (every item where the file puts it, the agent at its start, no
/// reachable grid), the items `problems` name outlined in red: the map of a scene that does not
/// load, showing where its problems are.
pub fn authored_map(scene: &Scene, problems: &[Diagnostic]) -> RgbImage {
    let poses: Vec<Pose> = scene.entities.iter().map(|e| e.pose).collect();
    let flagged: Vec<usize> = (0..scene.entities.len())
        .filter(|&i| {
            let label = &scene.entities[i].label;
            problems.iter().any(|d| {
                d.item.as_deref() == Some(label.as_str())
                    || d.message.contains(&format!(" {} ", scene.entities[i].id))
                    || d.message.ends_with(&format!(" {}", scene.entities[i].id))
            })
        })
        .collect();
    let start = &scene.agent_start;
    draw(
        scene,
        &poses,
        (start.position, start.rotation_deg),
        &[],
        &flagged,
    )
}

/// The map: rooms' floors, walls, `reachable` points, entities at `poses` (those in `flagged`
/// outlined in red), receptacle labels, the agent at `agent` (position, heading in degrees).
fn draw(
    scene: &Scene,
    poses: &[Pose],
    agent: (Vec2, f32),
    reachable: &[Vec2],
    flagged: &[usize],
) -> RgbImage {
    let (lo, hi) = scene.floor_bounds();
    let origin = lo - Vec2::splat(MARGIN_M);
    let size = (hi - lo + Vec2::splat(2.0 * MARGIN_M)) * SCALE;
    let mut c = Canvas {
        image: RgbImage::filled(size.x.ceil() as u32, size.y.ceil() as u32, [32, 34, 40]),
        origin,
    };
    for y in 0..c.image.height as i32 {
        for x in 0..c.image.width as i32 {
            let w = c.world(x, y);
            if let Some(room) = scene.rooms.iter().find(|r| point_in_polygon(w, &r.outline)) {
                let f = room.floor_colour;
                c.image.put(x, y, [f.0, f.1, f.2]);
            }
        }
    }
    for wall in &scene.walls {
        c.fill_box(&wall.bounds, [90, 92, 100], None);
    }
    for p in reachable {
        c.disc(*p, 2.0, [70, 150, 230]);
    }
    // Furniture first, then objects on top; labels last so nothing covers them.
    let mut order: Vec<usize> = (0..scene.entities.len()).collect();
    order.sort_by_key(|&i| {
        (
            scene.entities[i].kind == EntityKind::Object,
            poses[i].position.y.to_bits(),
        )
    });
    for &i in &order {
        let e = &scene.entities[i];
        let b = e.bounds_at(&poses[i]);
        let col = [e.colour.0, e.colour.1, e.colour.2];
        c.fill_box(&b, col, Some([15, 15, 15]));
    }
    for &i in flagged {
        let b = scene.entities[i].bounds_at(&poses[i]);
        c.outline_box(&b, [235, 40, 40]);
    }
    label_receptacles(&mut c, scene, poses);
    let (at, heading) = agent;
    let (s, co) = crate::types::sin_cos_deg(heading);
    c.disc(at, 0.2 * SCALE, [220, 60, 50]);
    c.line(at, at + Vec2::new(s, co) * 0.4, [255, 230, 80], 3);
    c.image
}

/// Labels receptacles standing on the floor, then the others. A label that would overlap one
/// already drawn moves a line down or up (stacked shelves share a footprint); one with no free
/// line nearby is left out. Labels stay inside the picture.
fn label_receptacles(c: &mut Canvas, scene: &Scene, poses: &[Pose]) {
    let mut placed: Vec<(f32, f32, f32, f32)> = Vec::new();
    let mut labelled: Vec<usize> = (0..scene.entities.len())
        .filter(|&i| {
            scene.entities[i].kind == EntityKind::Furniture && scene.object_type(i).is_receptacle()
        })
        .collect();
    labelled.sort_by_key(|&i| {
        (
            scene.object_type(i).placement != crate::catalogue::Placement::Floor,
            poses[i].position.y.to_bits(),
        )
    });
    let (w, h) = (c.image.width as f32, c.image.height as f32);
    for i in labelled {
        let p = poses[i].position;
        let label = scene.entities[i].id.as_str();
        let (x, y) = c.px(Vec2::new(p.x, p.z));
        let half = label.len() as f32 * 4.0 + 2.0;
        let x = x.clamp(half, (w - half).max(half));
        for dy in [0.0, 11.0, -11.0, 22.0, -22.0] {
            let y = (y + dy).clamp(6.0, (h - 6.0).max(6.0));
            let rect = (x - half, y - 6.0, x + half, y + 6.0);
            if placed
                .iter()
                .any(|r| rect.0 < r.2 && r.0 < rect.2 && rect.1 < r.3 && r.1 < rect.3)
            {
                continue;
            }
            placed.push(rect);
            c.text_px((x, y), label, [250, 250, 250]);
            break;
        }
    }
}
