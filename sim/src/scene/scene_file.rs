//! The RON scene format, version 1, exactly as authors write it. See `scenes/README.md`.

use serde::{Deserialize, Serialize};

pub use hearth_api::RoomType;

/// A whole scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Scene")]
pub struct SceneFile {
    /// Format version; must be 1.
    pub version: u32,
    /// Scene name. Default: the file name without `.ron`.
    #[serde(default)]
    pub name: Option<String>,
    /// Which of ALFRED's room types this scene is.
    pub room_type: RoomType,
    /// Free text for people. Default: empty.
    #[serde(default)]
    pub description: String,
    /// The rooms; the floor is their union. At least one.
    pub rooms: Vec<RoomDesc>,
    /// Gaps cut into walls. Default: none.
    #[serde(default)]
    pub doorways: Vec<DoorwayDesc>,
    /// Fixed pieces: counters, tables, appliances, wall hangings. Default: none.
    #[serde(default)]
    pub furniture: Vec<ItemDesc>,
    /// Small pickupable objects, simulated as dynamic bodies. Default: none.
    #[serde(default)]
    pub objects: Vec<ItemDesc>,
    /// Where the agent starts.
    pub agent: AgentStartDesc,
    /// Lights. Default: none (the renderer then uses its own key and ambient light).
    #[serde(default)]
    pub lights: Vec<LightDesc>,
}

/// One room: a floor polygon surrounded by walls.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoomDesc {
    /// Room name, for people and error messages. Default: `room<i>`.
    #[serde(default)]
    pub name: Option<String>,
    /// Floor outline as (x, z) corners in metres, either winding, at least 3, not self-intersecting.
    pub outline: Vec<(f32, f32)>,
    /// Wall height in metres. Default: 2.6.
    #[serde(default = "default_wall_height_m")]
    pub wall_height_m: f32,
    /// Floor colour, sRGB. Default: (182, 160, 130), light wood.
    #[serde(default = "default_floor_colour")]
    pub floor_colour: (u8, u8, u8),
    /// Wall colour, sRGB. Default: (236, 232, 222), off-white.
    #[serde(default = "default_wall_colour")]
    pub wall_colour: (u8, u8, u8),
}

/// A doorway: a gap in whichever walls pass through `at`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DoorwayDesc {
    /// A point on the wall line, (x, z) metres: the centre of the gap.
    pub at: (f32, f32),
    /// Gap width in metres. Default: 0.9.
    #[serde(default = "default_door_width_m")]
    pub width_m: f32,
    /// Gap height in metres. Default: 2.1.
    #[serde(default = "default_door_height_m")]
    pub height_m: f32,
}

/// A piece of furniture or a small object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ItemDesc {
    /// Catalogue type name, e.g. `"CounterTop"`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Explicit id. Default: `<Type>_<n>`, counting per type from 1 in file order.
    #[serde(default)]
    pub id: Option<String>,
    /// Centre of the bounding box's bottom face, (x, y, z) metres.
    pub position: (f32, f32, f32),
    /// Rotation about the vertical axis in degrees, clockwise from above. Default: 0.
    #[serde(default)]
    pub rotation_deg: f32,
    /// Bounding-box size (x, y, z) in metres before rotation. Default: the catalogue's size.
    #[serde(default)]
    pub size_m: Option<(f32, f32, f32)>,
    /// Colour, sRGB. Default: the catalogue's colour.
    #[serde(default)]
    pub colour: Option<(u8, u8, u8)>,
    /// URDF model under `assets/` for articulated furniture, e.g. `"urdf/fridge.urdf"`. Default: none.
    #[serde(default)]
    pub asset: Option<String>,
    /// Initially open (openable types only). Default: false.
    #[serde(default)]
    pub open: bool,
    /// Initially switched on (toggleable types only). Default: false.
    #[serde(default)]
    pub on: bool,
    /// Initially dirty (dirtyable types only). Default: false.
    #[serde(default)]
    pub dirty: bool,
}

/// The agent's start pose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentStartDesc {
    /// Position on the floor, (x, z) metres.
    pub position: (f32, f32),
    /// Heading in degrees clockwise from +z. Default: 0.
    #[serde(default)]
    pub rotation_deg: f32,
    /// Camera pitch in degrees, positive down, within [-30, 60]. Default: 30 (ALFRED's start horizon).
    #[serde(default = "default_horizon_deg")]
    pub horizon_deg: f32,
}

/// A point light.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightDesc {
    /// Position (x, y, z) in metres.
    pub position: (f32, f32, f32),
    /// Relative intensity, 0 to 10. Default: 1.
    #[serde(default = "default_intensity")]
    pub intensity: f32,
    /// Colour, sRGB. Default: (255, 244, 229), warm white.
    #[serde(default = "default_light_colour")]
    pub colour: (u8, u8, u8),
}

fn default_wall_height_m() -> f32 {
    2.6
}
fn default_floor_colour() -> (u8, u8, u8) {
    (182, 160, 130)
}
fn default_wall_colour() -> (u8, u8, u8) {
    (236, 232, 222)
}
fn default_door_width_m() -> f32 {
    0.9
}
fn default_door_height_m() -> f32 {
    2.1
}
fn default_horizon_deg() -> f32 {
    30.0
}
fn default_intensity() -> f32 {
    1.0
}
fn default_light_colour() -> (u8, u8, u8) {
    (255, 244, 229)
}
