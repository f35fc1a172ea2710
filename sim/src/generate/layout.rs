//! Placing things in a rectangular room: against walls, as islands, on surfaces.

use crate::rng::Rng;
use crate::scene::ItemDesc;

/// An axis-aligned rectangle on the floor plane: (x0, z0, x1, z1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rect {
    pub x0: f32,
    pub z0: f32,
    pub x1: f32,
    pub z1: f32,
}

impl Rect {
    pub fn around(x: f32, z: f32, half_x: f32, half_z: f32) -> Rect {
        Rect {
            x0: x - half_x,
            z0: z - half_z,
            x1: x + half_x,
            z1: z + half_z,
        }
    }

    pub fn grow(&self, by: f32) -> Rect {
        Rect {
            x0: self.x0 - by,
            z0: self.z0 - by,
            x1: self.x1 + by,
            z1: self.z1 + by,
        }
    }

    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.z0 < o.z1 && o.z0 < self.z1
    }

    pub fn contains_point(&self, x: f32, z: f32) -> bool {
        x >= self.x0 && x <= self.x1 && z >= self.z0 && z <= self.z1
    }
}

/// Surfaces smaller than this (m²: a bin's floor, a burner, an armchair's seat) are stocked
/// with at most one object, so that a task's object still fits beside it.
pub(crate) const SMALL_SURFACE_M2: f32 = 0.12;

/// A surface objects can be set on: its rectangle, height, owner type and what is already on it.
#[derive(Clone, Debug)]
pub(crate) struct Surface {
    pub rect: Rect,
    /// Yaw of the piece it belongs to, degrees.
    pub yaw: f32,
    pub top_m: f32,
    pub owner: String,
    pub taken: Vec<Rect>,
}

/// Which wall of the rectangle: 0 south (z = 0), 1 east (x = W), 2 north (z = D), 3 west (x = 0).
pub(crate) type WallIndex = usize;

/// The room being furnished.
pub(crate) struct Layout {
    pub width_m: f32,
    pub depth_m: f32,
    /// Floor kept clear: furniture footprints and the space in front of the doorway.
    pub occupied: Vec<Rect>,
    /// Wall spans already used by wall hangings, per wall: (from, to, bottom, top).
    pub hangings: Vec<(WallIndex, f32, f32, f32, f32)>,
    pub furniture: Vec<ItemDesc>,
    /// Footprint and top height of every piece of furniture.
    pub furniture_tops: Vec<(Rect, f32)>,
    pub objects: Vec<ItemDesc>,
    pub surfaces: Vec<Surface>,
}

/// An item of `kind` at bottom-centre (x, y, z).
pub(crate) fn item(
    kind: &str,
    x: f32,
    y: f32,
    z: f32,
    yaw: f32,
    size: Option<(f32, f32, f32)>,
) -> ItemDesc {
    let r = |v: f32| (v * 1000.0).round() / 1000.0;
    ItemDesc {
        kind: kind.to_string(),
        id: None,
        position: (r(x), r(y), r(z)),
        rotation_deg: yaw,
        size_m: size.map(|(a, b, c)| (r(a), r(b), r(c))),
        colour: None,
        asset: None,
        open: false,
        on: false,
        dirty: false,
    }
}

impl Layout {
    pub fn wall_length(&self, wall: WallIndex) -> f32 {
        if wall.is_multiple_of(2) {
            self.width_m
        } else {
            self.depth_m
        }
    }

    /// Centre (x, z), yaw and footprint of a piece `width` wide and `depth` deep with its back to
    /// `wall`, `t` metres along it.
    pub fn against(
        &self,
        wall: WallIndex,
        t: f32,
        width: f32,
        depth: f32,
    ) -> (f32, f32, f32, Rect) {
        let (w, d) = (self.width_m, self.depth_m);
        match wall {
            0 => (
                t,
                depth / 2.0,
                0.0,
                Rect::around(t, depth / 2.0, width / 2.0, depth / 2.0),
            ),
            1 => (
                w - depth / 2.0,
                t,
                270.0,
                Rect::around(w - depth / 2.0, t, depth / 2.0, width / 2.0),
            ),
            2 => (
                t,
                d - depth / 2.0,
                180.0,
                Rect::around(t, d - depth / 2.0, width / 2.0, depth / 2.0),
            ),
            _ => (
                depth / 2.0,
                t,
                90.0,
                Rect::around(depth / 2.0, t, depth / 2.0, width / 2.0),
            ),
        }
    }

    pub fn is_free(&self, r: &Rect, clearance: f32) -> bool {
        let g = r.grow(clearance);
        r.x0 >= 0.0
            && r.z0 >= 0.0
            && r.x1 <= self.width_m
            && r.z1 <= self.depth_m
            && !self.occupied.iter().any(|o| o.overlaps(&g))
    }

    /// Puts a floor piece with its back to a wall (any of `walls`); returns (x, z, yaw, rect).
    pub fn place_on_wall(
        &mut self,
        rng: &mut Rng,
        walls: &[WallIndex],
        width: f32,
        depth: f32,
        tries: usize,
    ) -> Option<(f32, f32, f32, Rect)> {
        for _ in 0..tries {
            let wall = walls[rng.below(walls.len())];
            let len = self.wall_length(wall);
            let room = len - width - 0.1;
            if room <= 0.0 {
                continue;
            }
            let t = 0.05 + width / 2.0 + (rng.below(1000) as f32 / 1000.0) * room;
            let t = (t * 20.0).round() / 20.0;
            let (x, z, yaw, rect) = self.against(wall, t, width, depth);
            if self.is_free(&rect, 0.05) {
                self.occupied.push(rect);
                return Some((x, z, yaw, rect));
            }
        }
        None
    }

    /// Puts a floor piece away from the walls with `clearance` all round.
    pub fn place_island(
        &mut self,
        rng: &mut Rng,
        width: f32,
        depth: f32,
        clearance: f32,
        tries: usize,
    ) -> Option<(f32, f32, f32, Rect)> {
        for _ in 0..tries {
            let turn = rng.below(2) == 1;
            let (hx, hz) = if turn {
                (depth / 2.0, width / 2.0)
            } else {
                (width / 2.0, depth / 2.0)
            };
            let (lo_x, hi_x) = (clearance + hx, self.width_m - clearance - hx);
            let (lo_z, hi_z) = (clearance + hz, self.depth_m - clearance - hz);
            if lo_x >= hi_x || lo_z >= hi_z {
                return None;
            }
            let x =
                ((lo_x + (hi_x - lo_x) * rng.below(1000) as f32 / 1000.0) * 20.0).round() / 20.0;
            let z =
                ((lo_z + (hi_z - lo_z) * rng.below(1000) as f32 / 1000.0) * 20.0).round() / 20.0;
            let rect = Rect::around(x, z, hx, hz);
            if self.is_free(&rect, clearance) {
                self.occupied.push(rect);
                return Some((x, z, if turn { 90.0 } else { 0.0 }, rect));
            }
        }
        None
    }

    /// Hangs a thin piece on a wall at `y` (bottom) metres; returns (x, z, yaw).
    pub fn hang(
        &mut self,
        rng: &mut Rng,
        width: f32,
        height: f32,
        thickness: f32,
        y: f32,
        tries: usize,
    ) -> Option<(f32, f32, f32)> {
        for _ in 0..tries {
            let wall = rng.below(4);
            let len = self.wall_length(wall);
            if len < width + 0.4 {
                continue;
            }
            let t = ((0.2 + width / 2.0 + (len - width - 0.4) * rng.below(1000) as f32 / 1000.0)
                * 20.0)
                .round()
                / 20.0;
            let clash = self.hangings.iter().any(|&(w, a, b, lo, hi)| {
                w == wall
                    && t - width / 2.0 < b + 0.05
                    && a - 0.05 < t + width / 2.0
                    && y < hi
                    && lo < y + height
            });
            // Keep clear of furniture standing against this wall that reaches up to it.
            let (x, z, yaw, rect) = self.against(wall, t, width, thickness + 0.02);
            let below = self.furniture_heights(&rect);
            if clash || below > y - 0.05 {
                continue;
            }
            self.hangings
                .push((wall, t - width / 2.0, t + width / 2.0, y, y + height));
            let inset = thickness / 2.0 - 0.01;
            let (x, z) = match wall {
                0 => (x, inset),
                1 => (self.width_m - inset, z),
                2 => (x, self.depth_m - inset),
                _ => (inset, z),
            };
            return Some((x, z, yaw));
        }
        None
    }

    /// The tallest furniture top over `rect` (0 when none).
    fn furniture_heights(&self, rect: &Rect) -> f32 {
        self.surfaces
            .iter()
            .filter(|s| s.rect.overlaps(rect))
            .map(|s| s.top_m)
            .fold(0.0, f32::max)
            .max(
                self.furniture_tops
                    .iter()
                    .filter(|(r, _)| r.overlaps(rect))
                    .map(|(_, h)| *h)
                    .fold(0.0, f32::max),
            )
    }

    /// Sets an object of footprint (hx, hz) on a random free spot of a surface whose owner
    /// satisfies `accepts`; returns its centre and height.
    /// `hx`, `hz` are half the object's size along its own axes; it is turned like the surface's
    /// owner, whose yaw is returned too.
    pub fn place_on_surface(
        &mut self,
        rng: &mut Rng,
        hx: f32,
        hz: f32,
        accepts: impl Fn(&str) -> bool,
        tries: usize,
    ) -> Option<(f32, f32, f32, f32)> {
        let candidates: Vec<usize> = (0..self.surfaces.len())
            .filter(|&i| accepts(&self.surfaces[i].owner))
            .collect();
        if candidates.is_empty() {
            return None;
        }
        for _ in 0..tries {
            let s = &mut self.surfaces[candidates[rng.below(candidates.len())]];
            let turned = (s.yaw / 90.0).round() as i32 % 2 != 0;
            let (hx, hz) = if turned { (hz, hx) } else { (hx, hz) };
            let (lo_x, hi_x) = (s.rect.x0 + hx + 0.01, s.rect.x1 - hx - 0.01);
            let (lo_z, hi_z) = (s.rect.z0 + hz + 0.01, s.rect.z1 - hz - 0.01);
            if lo_x > hi_x || lo_z > hi_z {
                continue;
            }
            let x = lo_x + (hi_x - lo_x) * rng.below(1000) as f32 / 1000.0;
            let z = lo_z + (hi_z - lo_z) * rng.below(1000) as f32 / 1000.0;
            let (x, z) = ((x * 200.0).round() / 200.0, (z * 200.0).round() / 200.0);
            let r = Rect::around(x, z, hx, hz);
            if !(r.x0 >= s.rect.x0 && r.x1 <= s.rect.x1 && r.z0 >= s.rect.z0 && r.z1 <= s.rect.z1) {
                continue;
            }
            if s.taken.iter().any(|t| t.grow(0.015).overlaps(&r)) {
                continue;
            }
            // A small receptacle (a bin, a chair's seat) keeps room for what a task brings.
            let area = (s.rect.x1 - s.rect.x0) * (s.rect.z1 - s.rect.z0);
            if area < SMALL_SURFACE_M2 && !s.taken.is_empty() {
                continue;
            }
            s.taken.push(r);
            return Some((x, s.top_m, z, s.yaw));
        }
        None
    }
}
