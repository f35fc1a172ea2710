//! One entry of the catalogue: an AI2-THOR object type and what it affords.

use serde::{Deserialize, Serialize};

/// Where a type's name comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum TypeSource {
    /// One of ALFRED's 108 object types.
    Alfred,
    /// A piece that slicing (or cracking) another type produces.
    Sliced,
    /// A type ALFRED's rules or frequencies name outside its 108-type list (Faucet, ShowerHead, ...).
    Extra,
}

/// The procedural mesh family a type is drawn with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Shape {
    Box,
    Sphere,
    Cylinder,
    Bottle,
    Mug,
    Bowl,
    Plate,
    Utensil,
    Basin,
    Table,
    Chair,
    Sofa,
    Bed,
    Cabinet,
    Shelf,
    Lamp,
    Laptop,
    Plant,
}

impl Shape {
    /// Every shape, in declaration order (the mesh library's order).
    pub const ALL: [Shape; 18] = [
        Shape::Box,
        Shape::Sphere,
        Shape::Cylinder,
        Shape::Bottle,
        Shape::Mug,
        Shape::Bowl,
        Shape::Plate,
        Shape::Utensil,
        Shape::Basin,
        Shape::Table,
        Shape::Chair,
        Shape::Sofa,
        Shape::Bed,
        Shape::Cabinet,
        Shape::Shelf,
        Shape::Lamp,
        Shape::Laptop,
        Shape::Plant,
    ];
}

/// How an instance of a type is placed in a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Placement {
    /// Stands on the floor (tables, fridges, beds).
    Floor,
    /// Rests on a receptacle's surface (mugs, apples, microwaves).
    Surface,
    /// Hangs on a wall (paintings, windows, light switches); may overlap the wall it hangs on.
    Wall,
    /// A part fixed on or in a piece of furniture (sink basins, burners, knobs, faucets).
    Fixture,
}

/// An object type and its affordances, as the catalogue file lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectType {
    /// AI2-THOR's type name, e.g. `"Mug"`.
    pub name: String,
    /// Where the name comes from.
    pub source: TypeSource,
    /// Default bounding box (x, y, z) in metres when a scene gives no size.
    pub size_m: (f32, f32, f32),
    /// Mesh family for rendering.
    pub shape: Shape,
    /// Base colour, sRGB 0-255.
    pub colour: (u8, u8, u8),
    /// How instances are placed; decides which validation rules apply.
    pub placement: Placement,
    /// Can be held in the agent's hand. Default: false.
    #[serde(default)]
    pub pickupable: bool,
    /// Has a door or lid that opens. Default: false.
    #[serde(default)]
    pub openable: bool,
    /// Can be switched on and off. Default: false.
    #[serde(default)]
    pub toggleable: bool,
    /// Becomes `<Type>Sliced` pieces when sliced with a knife. Default: false.
    #[serde(default)]
    pub sliceable: bool,
    /// Can start dirty (AI2-THOR's dirtyable). Default: false.
    #[serde(default)]
    pub dirtyable: bool,
    /// Can be washed clean in a sink basin (ALFRED's cleanable list). Default: false.
    #[serde(default)]
    pub cleanable: bool,
    /// Becomes hot in a running microwave or on a lit burner. Default: false.
    #[serde(default)]
    pub heatable: bool,
    /// Becomes cold in a closed fridge. Default: false.
    #[serde(default)]
    pub coolable: bool,
    /// A pickupable receptacle that carries its contents (Bowl, Mug, Plate, ...). Default: false.
    #[serde(default)]
    pub movable_receptacle: bool,
    /// The types this receptacle accepts; `None` for types that are not receptacles. Default: None.
    #[serde(default)]
    pub accepts: Option<Vec<String>>,
    /// For sliced pieces, the type they are cut from. Default: None.
    #[serde(default)]
    pub sliced_from: Option<String>,
    /// URDF model (relative to `assets/`) of articulated furniture. Default: None.
    #[serde(default)]
    pub asset: Option<String>,
    /// Share of ALFRED's floor plans of each room type (`"Kitchen"`, `"LivingRoom"`,
    /// `"Bedroom"`, `"Bathroom"`) that contain this type. Default: empty.
    #[serde(default)]
    pub room_frequency: std::collections::BTreeMap<String, f32>,
    /// What this type does to the objects resting in or on it (AI2-THOR's state rules: a
    /// microwave heats, a fridge cools, a faucet washes a sink basin). Default: None.
    #[serde(default)]
    pub contents_rule: Option<ContentsRule>,
    /// Slices a sliceable object when held (knives). Default: false.
    #[serde(default)]
    pub cuts: bool,
    /// Pieces slicing an object of this type makes. Default: 3.
    #[serde(default = "default_slice_pieces")]
    pub slice_pieces: u32,
    /// The type of the part this one switches together with it (a stove knob's burner; pairs
    /// are made in file order). Default: None.
    #[serde(default)]
    pub drives: Option<String>,
}

fn default_slice_pieces() -> u32 {
    3
}

/// A state rule of an appliance, applied to what rests in or on it after every step.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ContentsRule {
    /// Heats its contents while on and closed (a microwave).
    HeatWhenOnAndClosed,
    /// Heats what is on it, and in a pan or pot on it, while on (a burner, a toaster).
    HeatWhenOn,
    /// Cools its contents while closed (a fridge).
    CoolWhenClosed,
    /// While on, cleans the contents of the nearest part of type `basin` within reach (a faucet
    /// over a sink basin).
    WashWhenOn { basin: String },
}

impl ObjectType {
    /// Whether other objects can be put on or in this type.
    pub fn is_receptacle(&self) -> bool {
        self.accepts.is_some()
    }

    /// Whether this receptacle type accepts objects of type `name`.
    pub fn accepts(&self, name: &str) -> bool {
        self.accepts
            .as_ref()
            .is_some_and(|list| list.iter().any(|t| t == name))
    }

    /// Whether an agent can interact with this type at all (ALFRED's mask-target filter).
    pub fn is_interactable(&self) -> bool {
        self.pickupable
            || self.is_receptacle()
            || self.openable
            || self.toggleable
            || self.sliceable
    }
}
