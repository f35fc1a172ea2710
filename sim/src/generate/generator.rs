//! The seeded room generator: a room outline, furniture against walls and as islands, and
//! objects on compatible receptacles with ALFRED-like frequencies and initial states.

use std::path::Path;

use super::layout::{Layout, Rect, Surface, item};
use crate::catalogue::Catalogue;
use crate::error::SimError;
use crate::load::{LoadOptions, load_scene_str};
use crate::rng::Rng;
use crate::scene::{AgentStartDesc, DoorwayDesc, LightDesc, RoomDesc, RoomType, Scene, SceneFile};

/// A bathroom vanity's sink base (width, height, depth), metres; the counter top sits on it.
const VANITY_SIZE_M: (f32, f32, f32) = (0.9, 0.8, 0.55);
/// Chance that a generated kitchen's sink basin is left empty when the room is stocked.
const KITCHEN_SINK_EMPTY_CHANCE: f32 = 0.5;
/// Height of the vanity's counter top and basin surfaces, metres.
const VANITY_TOP_M: f32 = 0.85;
/// How far the faucet stands behind the basin's centre, towards the wall, metres.
const FAUCET_SETBACK_M: f32 = 0.22;
/// Heights of the centres of what hangs on walls, metres.
const WINDOW_Y_M: f32 = 1.0;
const PICTURE_Y_M: f32 = 1.35;
const LIGHT_SWITCH_Y_M: f32 = 1.2;

/// Most attempts (derived seeds) before giving up on a seed.
pub const MAX_ATTEMPTS: u64 = 32;

/// The catalogue's room-frequency key of a room type.
pub fn room_key(room: RoomType) -> &'static str {
    match room {
        RoomType::Kitchen => "Kitchen",
        RoomType::LivingRoom => "LivingRoom",
        RoomType::Bedroom => "Bedroom",
        RoomType::Bathroom => "Bathroom",
    }
}

/// Objects every scene of a room type holds, so that each of ALFRED's task types allowed there
/// can be sampled (something to pick, slice, heat, cool, clean, and carry in a container).
fn required_objects(room: RoomType) -> &'static [&'static str] {
    match room {
        RoomType::Kitchen => &[
            "Apple",
            "Tomato",
            "Potato",
            "Bread",
            "Lettuce",
            "Egg",
            "Knife",
            "ButterKnife",
            "Mug",
            "Cup",
            "Bowl",
            "Plate",
            "Pan",
            "Pot",
            "Fork",
            "Spoon",
            "Spatula",
            "DishSponge",
            "SoapBottle",
            "SaltShaker",
            "PepperShaker",
        ],
        RoomType::LivingRoom => &[
            "Laptop",
            "RemoteControl",
            "KeyChain",
            "CreditCard",
            "Pillow",
            "Statue",
            "Vase",
            "Newspaper",
            "Watch",
            "Box",
            "Plate",
            "Bowl",
        ],
        RoomType::Bedroom => &[
            "CD",
            "Laptop",
            "Pen",
            "Pencil",
            "CellPhone",
            "Book",
            "Pillow",
            "CreditCard",
            "AlarmClock",
            "KeyChain",
            "Mug",
            "Bowl",
            "Box",
            "BaseballBat",
        ],
        // Towels and toilet paper hang on their holders (placed with them).
        RoomType::Bathroom => &[
            "SoapBar",
            "SoapBottle",
            "Cloth",
            "SprayBottle",
            "Candle",
            "ScrubBrush",
            "Plunger",
            "TissueBox",
            "DishSponge",
        ],
    }
}

/// The tray floor of `assets/urdf/drawer.urdf`: its top over the drawer's bottom, and its width
/// and depth, as fractions of the model's height, width and depth.
const DRAWER_FLOOR: (f32, f32, f32) = (0.02 / 0.18, 0.46 / 0.5, 0.455 / 0.5);
/// The inner floor of `assets/urdf/safe.urdf`, likewise.
const SAFE_FLOOR: (f32, f32, f32) = (0.04 / 0.45, 0.37 / 0.45, 0.36 / 0.45);
/// A drawer's size (width, height, depth) in kitchens' counter runs and on side tables, metres.
const DRAWER_SIZE_M: (f32, f32, f32) = (0.6, 0.2, 0.55);
const SMALL_DRAWER_SIZE_M: (f32, f32, f32) = (0.45, 0.18, 0.4);
/// Least chance of each receptacle ALFRED's tasks use that rooms rarely have (carts, ottomans,
/// safes, shelves): frequent enough that every split's scenes have some, while the task sampler
/// keeps their share of tasks near ALFRED's.
const MIN_RARE_CHANCE: f32 = 0.35;

/// The floor rectangle of a piece at (x, z) with half width `hw` and half depth `hd` along its
/// own axes, turned `yaw` (a multiple of 90°).
fn footprint(x: f32, z: f32, hw: f32, hd: f32, yaw: f32) -> Rect {
    if (yaw / 90.0).round() as i32 % 2 != 0 {
        Rect::around(x, z, hd, hw)
    } else {
        Rect::around(x, z, hw, hd)
    }
}

/// The height free over the inner floor of what encloses its contents (drawers, safes), metres:
/// what is stocked there must fit under the lid.
fn headroom_m(owner: &str) -> f32 {
    match owner {
        // The smaller drawer: 0.145 m between the tray floor and the top, less a margin.
        "Drawer" => 0.13,
        "Safe" => 0.33,
        _ => f32::INFINITY,
    }
}

struct Gen<'a> {
    cat: &'a Catalogue,
    rng: Rng,
    /// A stream of its own for the receptacles added to the original layouts (drawers, shelves,
    /// safes, carts, ottomans), so that those layouts keep their draws.
    extra: Rng,
    room: RoomType,
    l: Layout,
    /// Objects to stock besides the room's usual ones (toilet paper kept off its hanger).
    wanted: Vec<String>,
}

impl Gen<'_> {
    fn size(&self, kind: &str) -> (f32, f32, f32) {
        self.cat.by_name(kind).map_or((0.5, 0.5, 0.5), |t| t.size_m)
    }

    fn freq(&self, kind: &str) -> f32 {
        self.cat
            .by_name(kind)
            .and_then(|t| t.room_frequency.get(room_key(self.room)).copied())
            .unwrap_or(0.0)
    }

    fn chance(&mut self, p: f32) -> bool {
        (self.rng.below(10_000) as f32) < p * 10_000.0
    }

    /// A draw from the extra stream.
    fn extra_chance(&mut self, p: f32) -> bool {
        (self.extra.below(10_000) as f32) < p * 10_000.0
    }

    /// An inner floor objects can be stocked on: of a piece at (x, y, z) turned `yaw`, of size
    /// `size`, whose floor is `floor` (top, width, depth as fractions of the size).
    fn inner_floor(
        &mut self,
        owner: &str,
        (x, y, z, yaw): (f32, f32, f32, f32),
        size: (f32, f32, f32),
        floor: (f32, f32, f32),
    ) {
        let (hw, hd) = (size.0 * floor.1 / 2.0 - 0.02, size.2 * floor.2 / 2.0 - 0.02);
        let rect = footprint(x, z, hw, hd, yaw);
        self.l.surfaces.push(Surface {
            rect,
            yaw: crate::types::wrap_deg(yaw),
            top_m: y + size.1 * floor.0,
            owner: owner.into(),
            taken: Vec::new(),
        });
    }

    /// A drawer of `size` standing at (x, y, z) turned `yaw` (on a cabinet, a side table).
    fn drawer_at(&mut self, x: f32, y: f32, z: f32, yaw: f32, size: (f32, f32, f32)) {
        self.l
            .furniture
            .push(item("Drawer", x, y, z, yaw, Some(size)));
        let rect = footprint(x, z, size.0 / 2.0, size.2 / 2.0, yaw);
        self.l.furniture_tops.push((rect, y + size.1));
        self.inner_floor("Drawer", (x, y, z, yaw), size, DRAWER_FLOOR);
    }

    /// A chest against a wall: a drawer standing on a `base` (a side table, a low cabinet) of
    /// its footprint, whose top it covers.
    fn chest(&mut self, base: &str, base_height_m: f32) -> bool {
        let (w, h, d) = SMALL_DRAWER_SIZE_M;
        let Some((x, z, yaw)) = self.extra_wall_piece(base, Some((w, base_height_m, d))) else {
            return false;
        };
        // The drawer covers the base's top: nothing is stocked there.
        if let Some(top) = self.l.surfaces.last_mut().filter(|s| s.owner == base) {
            top.taken.push(top.rect);
        }
        self.drawer_at(x, base_height_m, z, yaw, (w, h, d));
        true
    }

    /// A shelf on a wall at a reachable height, with its top as a surface.
    fn wall_shelf(&mut self) {
        let (w, h, d) = self.size("Shelf");
        let y = 1.0 + 0.05 * self.extra.below(5) as f32;
        if let Some((x, z, yaw)) = self.l.hang(&mut self.extra, w, h, d, y, 40) {
            self.l.furniture.push(item("Shelf", x, y, z, yaw, None));
            let rect = footprint(x, z, w / 2.0 - 0.03, d / 2.0 - 0.03, yaw);
            self.l.surfaces.push(Surface {
                rect,
                yaw,
                top_m: y + h,
                owner: "Shelf".into(),
                taken: Vec::new(),
            });
        }
    }

    /// A safe against a wall, its inner floor a surface.
    fn safe(&mut self) {
        let size = self.size("Safe");
        if let Some((x, z, yaw)) = self.extra_wall_piece("Safe", None) {
            self.inner_floor("Safe", (x, 0.0, z, yaw), size, SAFE_FLOOR);
        }
    }

    /// The receptacles ALFRED's tasks use that the original layouts lacked or rarely had:
    /// drawers, shelves, safes, carts, ottomans, side tables in kitchens, each with a chance
    /// from its room type's frequency.
    fn extra_receptacles(&mut self) {
        let rare = |f: f32| f.max(MIN_RARE_CHANCE);
        match self.room {
            RoomType::Kitchen => {
                if self.extra_chance(rare(self.freq("SideTable"))) {
                    self.extra_wall_piece("SideTable", None);
                }
            }
            RoomType::LivingRoom | RoomType::Bedroom => {
                if self.extra_chance(self.freq("Drawer")) {
                    self.chest("SideTable", 0.5);
                }
                if self.extra_chance(rare(self.freq("Safe"))) {
                    self.safe();
                }
                if self.room == RoomType::LivingRoom
                    && self.extra_chance(rare(self.freq("Ottoman")))
                {
                    self.extra_wall_piece("Ottoman", None);
                }
            }
            RoomType::Bathroom => {
                if self.extra_chance(self.freq("Drawer")) {
                    self.chest("Cabinet", 0.6);
                }
                if self.extra_chance(rare(self.freq("Cart"))) {
                    self.extra_wall_piece("Cart", None);
                }
            }
        }
        if self.extra_chance(rare(self.freq("Shelf"))) {
            self.wall_shelf();
        }
    }

    /// A floor piece against a wall; adds its top as a surface when it is a receptacle.
    fn wall_piece(&mut self, kind: &str, size: Option<(f32, f32, f32)>) -> Option<(f32, f32, f32)> {
        let (w, h, d) = size.unwrap_or_else(|| self.size(kind));
        let (x, z, yaw, rect) = self
            .l
            .place_on_wall(&mut self.rng, &[0, 1, 2, 3], w, d, 60)?;
        self.add_furniture(kind, x, 0.0, z, yaw, size, rect, h);
        Some((x, z, yaw))
    }

    /// [`Gen::wall_piece`] drawn from the extra stream.
    fn extra_wall_piece(
        &mut self,
        kind: &str,
        size: Option<(f32, f32, f32)>,
    ) -> Option<(f32, f32, f32)> {
        let (w, h, d) = size.unwrap_or_else(|| self.size(kind));
        let (x, z, yaw, rect) = self
            .l
            .place_on_wall(&mut self.extra, &[0, 1, 2, 3], w, d, 60)?;
        self.add_furniture(kind, x, 0.0, z, yaw, size, rect, h);
        Some((x, z, yaw))
    }

    fn island(&mut self, kind: &str, clearance: f32) -> Option<(f32, f32, f32)> {
        let (w, h, d) = self.size(kind);
        let (x, z, yaw, rect) = self.l.place_island(&mut self.rng, w, d, clearance, 60)?;
        self.add_furniture(kind, x, 0.0, z, yaw, None, rect, h);
        Some((x, z, yaw))
    }

    #[allow(clippy::too_many_arguments)]
    fn add_furniture(
        &mut self,
        kind: &str,
        x: f32,
        y: f32,
        z: f32,
        yaw: f32,
        size: Option<(f32, f32, f32)>,
        rect: Rect,
        h: f32,
    ) {
        let mut it = item(kind, x, y, z, yaw, size);
        let t = self.cat.by_name(kind);
        let yaw = crate::types::wrap_deg(yaw);
        if t.is_some_and(|t| t.toggleable) && matches!(kind, "DeskLamp" | "FloorLamp") {
            // The first lamp starts off, as ALFRED's look-at task needs one to switch on;
            // others are on half the time.
            let lamps_before = self
                .l
                .furniture
                .iter()
                .filter(|f| matches!(f.kind.as_str(), "DeskLamp" | "FloorLamp"))
                .count();
            it.on = lamps_before > 0 && self.chance(0.5);
        }
        self.l.furniture.push(it);
        self.l.furniture_tops.push((rect, y + h));
        if t.is_some_and(|t| t.is_receptacle() && t.asset.is_none()) {
            self.l.surfaces.push(Surface {
                rect,
                yaw,
                top_m: y + h,
                owner: kind.to_string(),
                taken: Vec::new(),
            });
        }
    }

    /// A piece standing on a surface owned by one of `owners`.
    fn on_furniture(&mut self, kind: &str, owners: &[&str]) -> bool {
        let (w, h, d) = self.size(kind);
        let Some((x, y, z, yaw)) =
            self.l
                .place_on_surface(&mut self.rng, w / 2.0, d / 2.0, |o| owners.contains(&o), 40)
        else {
            return false;
        };
        let turned = (yaw / 90.0).round() as i32 % 2 != 0;
        let rect = if turned {
            Rect::around(x, z, d / 2.0, w / 2.0)
        } else {
            Rect::around(x, z, w / 2.0, d / 2.0)
        };
        self.add_furniture(kind, x, y, z, yaw, None, rect, h);
        true
    }

    fn hang(&mut self, kind: &str, y: f32) {
        let (w, h, d) = self.size(kind);
        if let Some((x, z, yaw)) = self.l.hang(&mut self.rng, w, h, d, y, 40) {
            self.l.furniture.push(item(kind, x, y, z, yaw, None));
        }
    }

    /// A counter run along a wall: cabinets (one of them the sink) under a top slab, a sink
    /// basin and faucet, four burners with their knobs.
    fn counter_run(&mut self) -> bool {
        let wall = self.rng.below(4);
        let len = self.l.wall_length(wall);
        let units = (((len - 1.0) / 0.6).floor() as usize).clamp(3, 6);
        let run = units as f32 * 0.6;
        let t0 = ((0.1 + (len - run - 0.2) * self.rng.below(1000) as f32 / 1000.0) * 20.0).round()
            / 20.0;
        let (_, _, yaw, rect) = self.l.against(wall, t0 + run / 2.0, run, 0.65);
        if !self.l.is_free(&rect, 0.05) {
            return false;
        }
        self.l.occupied.push(rect);
        let (cx, cz, _, _) = self.l.against(wall, t0 + run / 2.0, run, 0.65);
        let slab = item("CounterTop", cx, 0.85, cz, yaw, Some((run, 0.05, 0.65)));
        self.l.furniture.push(slab);
        self.l.furniture_tops.push((rect, 0.9));
        let sink = self.rng.below(units);
        let stove = (sink + 1 + self.rng.below(units - 1)) % units;
        let mut taken = Vec::new();
        for u in 0..units {
            let t = t0 + 0.3 + u as f32 * 0.6;
            let (x, z, yaw, _) = self.l.against(wall, t, 0.6, 0.55);
            let kind = if u == sink { "Sink" } else { "Cabinet" };
            // Some cabinets are a drawer over a lower cabinet.
            let with_drawer =
                u != sink && u != stove && self.extra_chance(self.freq("Drawer") * 0.5);
            if with_drawer {
                let (_, dh, _) = DRAWER_SIZE_M;
                self.l
                    .furniture
                    .push(item(kind, x, 0.0, z, yaw, Some((0.6, 0.85 - dh, 0.55))));
                self.drawer_at(x, 0.85 - dh, z, yaw, DRAWER_SIZE_M);
            } else {
                self.l
                    .furniture
                    .push(item(kind, x, 0.0, z, yaw, Some((0.6, 0.85, 0.55))));
            }
            let (sx, sz, _, _) = self.l.against(wall, t, 0.6, 0.65);
            if u == sink {
                let (_, _, _, brect) = self.l.against(wall, t, 0.54, 0.7);
                self.l.furniture.push(item(
                    "SinkBasin",
                    sx,
                    0.87,
                    sz,
                    yaw,
                    Some((0.54, 0.04, 0.40)),
                ));
                let (fx, fz, _, _) = self.l.against(wall, t, 0.06, 0.1);
                self.l
                    .furniture
                    .push(item("Faucet", fx, 0.9, fz, yaw, Some((0.06, 0.25, 0.08))));
                let basin = Rect::around(
                    sx,
                    sz,
                    if wall.is_multiple_of(2) { 0.27 } else { 0.2 },
                    if wall.is_multiple_of(2) { 0.2 } else { 0.27 },
                );
                // Half the kitchen sinks start empty: a pan or a pot fills a basin, so one
                // holding a sponge could never take them (ALFRED's pan and pot tasks are mostly
                // about the sink).
                let empty = self.extra_chance(KITCHEN_SINK_EMPTY_CHANCE);
                self.l.surfaces.push(Surface {
                    rect: basin,
                    yaw,
                    top_m: 0.91,
                    owner: "SinkBasin".into(),
                    taken: if empty { vec![basin] } else { Vec::new() },
                });
                taken.push(brect);
            }
            if u == stove {
                // Four burners in a square, knobs along the front edge, clear of the front
                // burners (a pot on one overhangs it by 1 cm each side).
                for (k, (dt, dd)) in [(-0.15, 0.11), (0.15, 0.11), (-0.15, -0.13), (0.15, -0.13)]
                    .into_iter()
                    .enumerate()
                {
                    let (bx, bz, _, _) = self.l.against(wall, t + dt, 0.24, 0.65 - 2.0 * dd);
                    self.l
                        .furniture
                        .push(item("StoveBurner", bx, 0.9, bz, yaw, None));
                    self.l.surfaces.push(Surface {
                        rect: Rect::around(bx, bz, 0.12, 0.12),
                        yaw,
                        top_m: 0.92,
                        owner: "StoveBurner".into(),
                        taken: Vec::new(),
                    });
                    let (kx, kz, _, _) =
                        self.l
                            .against(wall, t - 0.225 + k as f32 * 0.15, 0.05, 1.25);
                    self.l
                        .furniture
                        .push(item("StoveKnob", kx, 0.9, kz, yaw, None));
                }
                let (_, _, _, srect) = self.l.against(wall, t, 0.6, 0.65);
                taken.push(srect);
            }
        }
        self.l.surfaces.push(Surface {
            rect,
            yaw,
            top_m: 0.9,
            owner: "CounterTop".into(),
            taken,
        });
        true
    }

    /// The room type's furniture, then what hangs on its walls. `false` when a piece every room of
    /// the type needs finds no place.
    fn furnish(&mut self) -> bool {
        let placed = match self.room {
            RoomType::Kitchen => self.furnish_kitchen(),
            RoomType::LivingRoom => self.furnish_living_room(),
            RoomType::Bedroom => self.furnish_bedroom(),
            RoomType::Bathroom => self.furnish_bathroom(),
        };
        if placed {
            self.extra_receptacles();
            self.hang_wall_pieces();
        }
        placed
    }

    /// A counter run with its appliances, the fridge, a dining table (an island where it fits).
    fn furnish_kitchen(&mut self) -> bool {
        if !self.counter_run() {
            return false;
        }
        if self.wall_piece("Fridge", None).is_none() {
            return false;
        }
        for kind in ["Microwave", "CoffeeMachine", "Toaster"] {
            if !self.on_furniture(kind, &["CounterTop"]) {
                return false;
            }
        }
        self.wall_piece("GarbageCan", None);
        if self.island("DiningTable", 0.75).is_none()
            && self.wall_piece("DiningTable", None).is_none()
        {
            return false;
        }
        if self.chance(self.freq("Chair")) {
            self.wall_piece("Chair", None);
        }
        if self.chance(self.freq("Shelf")) {
            self.wall_piece("SideTable", None);
        }

        true
    }

    /// A sofa facing a TV on its stand, a coffee table, a side table and a lamp to switch on.
    fn furnish_living_room(&mut self) -> bool {
        let Some(_) = self.wall_piece("Sofa", None) else {
            return false;
        };
        if self.wall_piece("TVStand", None).is_none()
            || !self.on_furniture("Television", &["TVStand"])
        {
            return false;
        }
        if self.island("CoffeeTable", 0.7).is_none() {
            return false;
        }
        if self.wall_piece("SideTable", None).is_none() {
            return false;
        }
        let desk_lamp = self.chance(0.5) && self.on_furniture("DeskLamp", &["SideTable"]);
        // Every living room has a lamp to switch on (ALFRED's look-at task).
        if self.wall_piece("FloorLamp", None).is_none() && !desk_lamp {
            return false;
        }
        self.wall_piece("GarbageCan", None);
        self.wall_piece("HousePlant", None);
        for kind in ["ArmChair", "Dresser", "DiningTable"] {
            if self.chance(self.freq(kind)) {
                self.wall_piece(kind, None);
            }
        }

        true
    }

    /// A bed, a side table, a desk lamp (on the side table or a desk), a dresser.
    fn furnish_bedroom(&mut self) -> bool {
        if self.wall_piece("Bed", None).is_none() || self.wall_piece("SideTable", None).is_none() {
            return false;
        }
        // Every bedroom has a lamp to switch on (ALFRED's look-at task).
        let mut lamp =
            self.chance(self.freq("DeskLamp")) && self.on_furniture("DeskLamp", &["SideTable"]);
        if self.chance(self.freq("Desk"))
            && self.wall_piece("Desk", None).is_some()
            && (self.chance(0.7) || !lamp)
        {
            lamp |= self.on_furniture("DeskLamp", &["Desk"]);
        }
        if !lamp && !self.on_furniture("DeskLamp", &["SideTable"]) {
            return false;
        }
        if self.wall_piece("Dresser", None).is_none() {
            return false;
        }
        self.wall_piece("GarbageCan", None);
        if self.chance(self.freq("Chair")) {
            self.wall_piece("Chair", None);
        }

        true
    }

    /// A toilet, a vanity, maybe a bathtub and a cabinet, and the holders on the walls.
    fn furnish_bathroom(&mut self) -> bool {
        if self.wall_piece("Toilet", None).is_none() {
            return false;
        }
        if !self.vanity() {
            return false;
        }
        if self.chance(self.freq("Bathtub")) {
            self.bathtub();
        }
        self.wall_piece("GarbageCan", None);
        if self.chance(self.freq("Cabinet")) {
            self.wall_piece("Cabinet", Some((0.6, 0.8, 0.4)));
        }
        self.holders();
        true
    }

    /// The vanity: a sink base under a short counter top with a basin and a faucet.
    fn vanity(&mut self) -> bool {
        let Some((x, z, yaw)) = self.wall_piece("Sink", Some(VANITY_SIZE_M)) else {
            return false;
        };
        let (hx, hz) = if yaw == 90.0 || yaw == 270.0 {
            (0.275, 0.45)
        } else {
            (0.45, 0.275)
        };
        self.l.furniture.push(item(
            "CounterTop",
            x,
            VANITY_SIZE_M.1,
            z,
            yaw,
            Some((VANITY_SIZE_M.0, 0.05, VANITY_SIZE_M.2)),
        ));
        self.l
            .furniture
            .push(item("SinkBasin", x, 0.81, z, yaw, Some((0.4, 0.04, 0.3))));
        let (s, c) = crate::types::sin_cos_deg(yaw);
        self.l.furniture.push(item(
            "Faucet",
            x - s * FAUCET_SETBACK_M,
            0.85,
            z - c * FAUCET_SETBACK_M,
            yaw,
            Some((0.06, 0.2, 0.08)),
        ));
        let rect = Rect::around(x, z, hx, hz);
        let basin = Rect::around(
            x,
            z,
            if hx > hz { 0.2 } else { 0.15 },
            if hx > hz { 0.15 } else { 0.2 },
        );
        // The basin is kept clear: it is small, and the clean task needs room in it.
        self.l.surfaces.push(Surface {
            rect: basin,
            yaw,
            top_m: VANITY_TOP_M,
            owner: "SinkBasin".into(),
            taken: vec![basin],
        });
        self.l.surfaces.push(Surface {
            rect,
            yaw,
            top_m: VANITY_TOP_M,
            owner: "CounterTop".into(),
            taken: vec![
                basin,
                Rect::around(
                    x - s * FAUCET_SETBACK_M,
                    z - c * FAUCET_SETBACK_M,
                    0.05,
                    0.05,
                ),
            ],
        });
        true
    }

    /// A bathtub against a wall, with its basin.
    fn bathtub(&mut self) {
        let Some((bx, bz, byaw)) = self.wall_piece("Bathtub", None) else {
            return;
        };
        let (w, _, d) = self.size("Bathtub");
        let (sw, sd) = (w - 0.2, d - 0.15);
        self.l.furniture.push(item(
            "BathtubBasin",
            bx,
            0.51,
            bz,
            byaw,
            Some((sw, 0.04, sd)),
        ));
        let (hw, hd) = if byaw == 90.0 || byaw == 270.0 {
            (sd / 2.0, sw / 2.0)
        } else {
            (sw / 2.0, sd / 2.0)
        };
        self.l.surfaces.push(Surface {
            rect: Rect::around(bx, bz, hw, hd),
            yaw: byaw,
            top_m: 0.55,
            owner: "BathtubBasin".into(),
            taken: Vec::new(),
        });
    }

    /// Towel holders and a toilet paper hanger on the walls, each holding what it is for.
    fn holders(&mut self) {
        for (holder, held, y) in [
            ("TowelHolder", "Towel", 1.2),
            ("HandTowelHolder", "HandTowel", 1.1),
            ("ToiletPaperHanger", "ToiletPaper", 0.7),
        ] {
            let (w, h, d) = self.size(holder);
            if let Some((hx, hz, hyaw)) = self.l.hang(&mut self.rng, w, h, d + 0.1, y, 40) {
                // Stand the holder off the wall so what it holds clears the wall.
                let (s, c) = crate::types::sin_cos_deg(hyaw);
                let (px, pz) = (hx + s * 0.05, hz + c * 0.05);
                self.l.furniture.push(item(holder, px, y, pz, hyaw, None));
                // Half the toilet paper hangers start empty, the paper elsewhere: putting it
                // on the hanger is one of ALFRED's tasks.
                if holder == "ToiletPaperHanger" && self.extra_chance(0.5) {
                    self.wanted.push(held.to_string());
                } else {
                    self.l.objects.push(item(held, px, y + h, pz, hyaw, None));
                }
            }
        }
    }

    /// Walls: a window, a painting or mirror, a light switch.
    fn hang_wall_pieces(&mut self) {
        self.hang("Window", WINDOW_Y_M);
        self.hang(
            if matches!(self.room, RoomType::Bathroom | RoomType::Bedroom) {
                "Mirror"
            } else {
                "Painting"
            },
            PICTURE_Y_M,
        );
        self.hang("LightSwitch", LIGHT_SWITCH_Y_M);
    }

    /// Objects: the required ones, then others by their ALFRED frequency in this room type, each
    /// on a random receptacle that accepts it. `false` when a required one finds no place.
    fn stock(&mut self) -> bool {
        let required = required_objects(self.room).len();
        let room = room_key(self.room);
        let mut kinds: Vec<String> = required_objects(self.room)
            .iter()
            .map(|s| s.to_string())
            .chain(self.wanted.iter().cloned())
            .collect();
        let required = required + self.wanted.len();
        let optional: Vec<(String, f32)> = self
            .cat
            .types()
            .iter()
            .filter(|t| t.pickupable && t.sliced_from.is_none())
            .filter_map(|t| t.room_frequency.get(room).map(|f| (t.name.clone(), *f)))
            .collect();
        for (name, f) in &optional {
            if self.chance(*f) {
                kinds.push(name.clone());
            }
            if *f >= 0.5 && self.chance(0.4) {
                kinds.push(name.clone());
            }
        }
        // At least one type twice, for ALFRED's two-object task.
        let twice = kinds
            .iter()
            .enumerate()
            .any(|(i, k)| kinds[..i].contains(k));
        let common: Vec<&String> = optional
            .iter()
            .filter(|(n, f)| *f >= 0.5 && kinds.contains(n))
            .map(|(n, _)| n)
            .collect();
        if !twice && !common.is_empty() {
            let extra = common[self.rng.below(common.len())].clone();
            kinds.push(extra);
        }
        for (n, kind) in kinds.into_iter().enumerate() {
            let Some(t) = self.cat.by_name(&kind) else {
                continue;
            };
            let (w, _, d) = t.size_m;
            // A pan goes on the back-left burner, its handle along the wall; the stove is then
            // full, so the pan's footprint is kept clear on every surface under it.
            if kind == "Pan"
                && let Some(b) = self
                    .l
                    .surfaces
                    .iter()
                    .position(|s| s.owner == "StoveBurner" && s.taken.is_empty())
            {
                let (x, z, top, yaw) = {
                    let s = &self.l.surfaces[b];
                    (
                        (s.rect.x0 + s.rect.x1) / 2.0,
                        (s.rect.z0 + s.rect.z1) / 2.0,
                        s.top_m,
                        s.yaw,
                    )
                };
                let along = (yaw / 90.0).round() as i32 % 2 == 0;
                let footprint = if along {
                    Rect::around(x, z, d / 2.0, w / 2.0)
                } else {
                    Rect::around(x, z, w / 2.0, d / 2.0)
                };
                for s in self
                    .l
                    .surfaces
                    .iter_mut()
                    .filter(|s| s.rect.overlaps(&footprint.grow(0.3)) && s.owner != "SinkBasin")
                {
                    s.taken.push(if s.owner == "StoveBurner" {
                        s.rect
                    } else {
                        footprint.grow(0.02)
                    });
                }
                self.l.objects.push(item(
                    &kind,
                    x,
                    top,
                    z,
                    crate::types::wrap_deg(yaw + 90.0),
                    None,
                ));
                continue;
            }
            // Floor things (plungers, brushes) stand against a wall.
            if t.placement == crate::catalogue::Placement::Floor {
                match self.l.place_on_wall(&mut self.rng, &[0, 1, 2, 3], w, d, 40) {
                    Some((x, z, yaw, _)) => self.l.objects.push(item(&kind, x, 0.0, z, yaw, None)),
                    None if n < required => return false,
                    None => {}
                }
                continue;
            }
            let tall = t.size_m.1;
            let accepts = |owner: &str| {
                self.cat.by_name(owner).is_some_and(|o| o.accepts(&kind))
                    && tall <= headroom_m(owner)
            };
            let placed = self.l.place_on_surface(
                &mut self.rng,
                w / 2.0,
                d / 2.0,
                accepts,
                if n < required { 120 } else { 30 },
            );
            let Some((x, y, z, yaw)) = placed else {
                if n < required {
                    return false;
                }
                continue;
            };
            let mut it = item(&kind, x, y, z, yaw, None);
            if t.dirtyable
                && matches!(
                    kind.as_str(),
                    "Mug" | "Cup" | "Bowl" | "Plate" | "Pan" | "Pot"
                )
            {
                it.dirty = self.chance(0.3);
            }
            self.l.objects.push(it);
        }
        true
    }

    /// A start on the 0.25 m grid, at least 0.45 m from every footprint.
    fn agent_start(&mut self) -> Option<AgentStartDesc> {
        let mut cells = Vec::new();
        let (nx, nz) = (
            (self.l.width_m / 0.25) as i32,
            (self.l.depth_m / 0.25) as i32,
        );
        for i in 2..nx - 1 {
            for j in 2..nz - 1 {
                let (x, z) = (i as f32 * 0.25, j as f32 * 0.25);
                if self
                    .l
                    .occupied
                    .iter()
                    .all(|r| !r.grow(0.45).contains_point(x, z))
                {
                    cells.push((x, z));
                }
            }
        }
        if cells.is_empty() {
            return None;
        }
        let (x, z) = cells[self.rng.below(cells.len())];
        Some(AgentStartDesc {
            position: (x, z),
            rotation_deg: (self.rng.below(4) * 90) as f32,
            horizon_deg: 30.0,
        })
    }
}

/// One attempt at a scene of `room` from `seed`; `None` when the furniture did not fit.
fn attempt(
    cat: &Catalogue,
    room: RoomType,
    seed: u64,
    variant: u64,
    name: &str,
) -> Option<SceneFile> {
    let mut rng = Rng::new(seed ^ (room as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let (min_w, min_d) = match room {
        RoomType::Kitchen => (4.0, 3.5),
        RoomType::LivingRoom => (4.5, 4.0),
        RoomType::Bedroom => (3.75, 3.5),
        RoomType::Bathroom => (2.75, 2.5),
    };
    let mut width = min_w + 0.25 * rng.below(9) as f32;
    let mut depth = min_d + 0.25 * rng.below(7) as f32;
    let door_wall = rng.below(4);
    // Some rooms are L-shaped: a rectangle with one corner cut away (drawn from its own stream,
    // so that rectangular rooms stay what they were).
    let mut shape = Rng::new(seed ^ 0x4C5F_5348_4150_4521);
    let l_percent = match room {
        RoomType::Kitchen | RoomType::LivingRoom => 35,
        RoomType::Bedroom => 25,
        RoomType::Bathroom => 0,
    };
    let notch = (shape.below(100) < l_percent).then(|| {
        width += 1.0;
        depth += 1.0;
        let corner = shape.below(4);
        let nw = 1.0 + 0.25 * shape.below(3) as f32;
        let nd = 1.0 + 0.25 * shape.below(3) as f32;
        Notch {
            corner,
            width_m: nw,
            depth_m: nd,
        }
    });
    let mut g = Gen {
        cat,
        rng,
        extra: Rng::new(seed ^ 0x4558_5452_4152_4543 ^ (room as u64 + 1).wrapping_mul(0x9E37_79B9)),
        wanted: Vec::new(),
        room,
        l: Layout {
            width_m: width,
            depth_m: depth,
            occupied: Vec::new(),
            hangings: Vec::new(),
            furniture: Vec::new(),
            furniture_tops: Vec::new(),
            objects: Vec::new(),
            surfaces: Vec::new(),
        },
    };
    let len = g.l.wall_length(door_wall);
    // The door keeps to the part of its wall the notch leaves.
    let (lo, hi) = match notch
        .as_ref()
        .and_then(|n| n.span_on(door_wall, width, depth))
    {
        Some((a, b)) if a <= 0.0 => (b, len),
        Some((a, _)) => (0.0, a),
        None => (0.0, len),
    };
    if hi - lo < 1.6 {
        return None;
    }
    let t = ((lo + 0.8 + (hi - lo - 1.6) * g.rng.below(1000) as f32 / 1000.0) * 4.0).round() / 4.0;
    let (_, _, _, door_rect) = g.l.against(door_wall, t, 1.1, 1.0);
    g.l.occupied.push(door_rect);
    if let Some(n) = &notch {
        // Nothing stands, hangs or starts in the cut-away corner.
        g.l.occupied.push(n.rect(width, depth));
        for wall in 0..4 {
            if let Some((a, b)) = n.span_on(wall, width, depth) {
                g.l.hangings.push((wall, a, b, 0.0, 10.0));
            }
        }
    }
    g.l.hangings.push((door_wall, t - 0.55, t + 0.55, 0.0, 2.2));
    let at = match door_wall {
        0 => (t, 0.0),
        1 => (width, t),
        2 => (t, depth),
        _ => (0.0, t),
    };
    if !g.furnish() {
        return None;
    }
    // The floor plan comes from the seed alone; the objects and the start from the variant too,
    // so that variants are other layouts of the same floor plan.
    if variant != 0 {
        g.rng = Rng::new(seed ^ variant.wrapping_mul(0xD6E8_FEB8_6659_FD93));
    }
    if !g.stock() {
        return None;
    }
    let agent = g.agent_start()?;
    Some(SceneFile {
        version: 1,
        name: Some(name.to_string()),
        room_type: room,
        description: format!(
            "Generated {}{} {:.2} x {:.2} m (seed {seed}).",
            if notch.is_some() { "L-shaped " } else { "" },
            room.slug().replace('_', " "),
            width,
            depth
        ),
        rooms: vec![RoomDesc {
            name: Some(room.slug().to_string()),
            outline: match &notch {
                Some(n) => n.outline(width, depth),
                None => vec![(0.0, 0.0), (width, 0.0), (width, depth), (0.0, depth)],
            },
            wall_height_m: 2.6,
            floor_colour: [
                (182, 160, 130),
                (150, 118, 86),
                (168, 140, 110),
                (200, 205, 210),
            ][room as usize],
            wall_colour: (236, 232, 222),
        }],
        doorways: vec![DoorwayDesc {
            at,
            width_m: 0.9,
            height_m: 2.1,
        }],
        furniture: g.l.furniture,
        objects: g.l.objects,
        agent,
        lights: vec![LightDesc {
            position: (width / 2.0, 2.4, depth / 2.0),
            intensity: 1.0,
            colour: (255, 244, 229),
        }],
    })
}

/// The corner cut from an L-shaped room: which corner (0 at the origin, then counter-clockwise:
/// (w, 0), (w, d), (0, d)) and how much of each side it takes.
struct Notch {
    corner: usize,
    width_m: f32,
    depth_m: f32,
}

impl Notch {
    /// The cut-away rectangle.
    fn rect(&self, w: f32, d: f32) -> Rect {
        let (nw, nd) = (self.width_m, self.depth_m);
        let (x, z) = match self.corner {
            0 => (nw / 2.0, nd / 2.0),
            1 => (w - nw / 2.0, nd / 2.0),
            2 => (w - nw / 2.0, d - nd / 2.0),
            _ => (nw / 2.0, d - nd / 2.0),
        };
        Rect::around(x, z, nw / 2.0, nd / 2.0)
    }

    /// The floor outline, counter-clockwise, with the corner cut away.
    fn outline(&self, w: f32, d: f32) -> Vec<(f32, f32)> {
        let (nw, nd) = (self.width_m, self.depth_m);
        match self.corner {
            0 => vec![(nw, 0.0), (w, 0.0), (w, d), (0.0, d), (0.0, nd), (nw, nd)],
            1 => vec![
                (0.0, 0.0),
                (w - nw, 0.0),
                (w - nw, nd),
                (w, nd),
                (w, d),
                (0.0, d),
            ],
            2 => vec![
                (0.0, 0.0),
                (w, 0.0),
                (w, d - nd),
                (w - nw, d - nd),
                (w - nw, d),
                (0.0, d),
            ],
            _ => vec![
                (0.0, 0.0),
                (w, 0.0),
                (w, d),
                (nw, d),
                (nw, d - nd),
                (0.0, d - nd),
            ],
        }
    }

    /// The stretch (from, to) of the bounding rectangle's wall `wall` (0: z = 0, 1: x = w,
    /// 2: z = d, 3: x = 0, measured along x or z) that the notch removes, if any.
    fn span_on(&self, wall: usize, w: f32, d: f32) -> Option<(f32, f32)> {
        let r = self.rect(w, d);
        let touches = match wall {
            0 => r.z0 <= 0.0,
            1 => r.x1 >= w,
            2 => r.z1 >= d,
            _ => r.x0 <= 0.0,
        };
        touches.then(|| {
            if wall.is_multiple_of(2) {
                (r.x0, r.x1)
            } else {
                (r.z0, r.z1)
            }
        })
    }
}

/// RON text of a scene file, as `hearth scene generate` writes it.
pub fn to_ron(file: &SceneFile) -> Result<String, SimError> {
    let config = ron::ser::PrettyConfig::new()
        .struct_names(true)
        .extensions(ron::extensions::Extensions::IMPLICIT_SOME);
    let body =
        ron::ser::to_string_pretty(file, config).map_err(|e| SimError::Encode(e.to_string()))?;
    Ok(format!(
        "// Generated by `hearth scene generate`; edit freely, then `hearth scene check`.\n{body}\n"
    ))
}

/// Loads a generated scene file; objects no reachable camera comes within reach of (too low, too
/// deep, behind furniture) are left out and the rest loaded again.
fn load_within_reach(
    mut file: SceneFile,
    name: &str,
    options: &LoadOptions,
) -> Result<(String, Scene), SimError> {
    let path = format!("{name}.ron");
    let text = to_ron(&file)?;
    let scene = load_scene_str(&text, Path::new(&path), options)?;
    let far = &scene.out_of_reach;
    if far.is_empty() {
        return Ok((text, scene));
    }
    let furniture = file.furniture.len();
    let mut k = 0;
    file.objects.retain(|_| {
        k += 1;
        !far.iter().any(|&(i, _)| i == furniture + k - 1)
    });
    let text = to_ron(&file)?;
    let scene = load_scene_str(&text, Path::new(&path), options)?;
    Ok((text, scene))
}

/// A scene of `room` from `seed` that passes every check of `scene check`: attempts derived from
/// the seed are tried in order until one validates. Same seed, same bytes.
pub fn generate(
    room: RoomType,
    seed: u64,
    options: &LoadOptions,
) -> Result<(String, Scene), SimError> {
    generate_layout(room, seed, 0, options)
}

/// Layout `variant` of the floor plan `seed` gives: the same room and furniture, other objects
/// and start (variant 0 is [`generate`]'s scene).
pub fn generate_layout(
    room: RoomType,
    seed: u64,
    variant: u64,
    options: &LoadOptions,
) -> Result<(String, Scene), SimError> {
    let name = hearth_api::SceneRef::Generated {
        room,
        seed,
        variant,
    }
    .name();
    let mut last = None;
    for k in 0..MAX_ATTEMPTS {
        let derived = seed.wrapping_mul(0x1000_0000_01B3).wrapping_add(k);
        let Some(file) = attempt(&options.catalogue, room, derived, variant, &name) else {
            continue;
        };
        match load_within_reach(file, &name, options) {
            Ok(done) => return Ok(done),
            Err(e) => last = Some(e),
        }
    }
    Err(last.unwrap_or_else(|| {
        SimError::Config(format!(
            "no layout of a {} fitted for seed {seed}",
            room.slug()
        ))
    }))
}
