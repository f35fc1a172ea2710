//! ALFRED's room types.

use serde::{Deserialize, Serialize};

/// The room types of ALFRED's floor plans.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum RoomType {
    Kitchen,
    LivingRoom,
    Bedroom,
    Bathroom,
}

impl RoomType {
    /// All four, in ALFRED's order.
    pub const ALL: [RoomType; 4] = [
        RoomType::Kitchen,
        RoomType::LivingRoom,
        RoomType::Bedroom,
        RoomType::Bathroom,
    ];

    /// The number before ALFRED's floor plans of this type: `FloorPlan1`–`30` are kitchens,
    /// `201`–`230` living rooms, `301`–`330` bedrooms, `401`–`430` bathrooms.
    pub fn alfred_floor_plan_base(self) -> u32 {
        match self {
            RoomType::Kitchen => 0,
            RoomType::LivingRoom => 200,
            RoomType::Bedroom => 300,
            RoomType::Bathroom => 400,
        }
    }

    /// The name in generated scene names and on the command line: `kitchen`, `living_room`.
    pub fn slug(self) -> &'static str {
        match self {
            RoomType::Kitchen => "kitchen",
            RoomType::LivingRoom => "living_room",
            RoomType::Bedroom => "bedroom",
            RoomType::Bathroom => "bathroom",
        }
    }
}
