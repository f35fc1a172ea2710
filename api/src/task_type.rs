//! The seven task types and the room types each is generated in.

use serde::{Deserialize, Serialize};

use crate::room::RoomType;

/// One of ALFRED's seven task types, named as ALFRED's `task_type` field spells them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskType {
    PickAndPlaceSimple,
    PickTwoObjAndPlace,
    LookAtObjInLight,
    PickCleanThenPlaceInRecep,
    PickHeatThenPlaceInRecep,
    PickCoolThenPlaceInRecep,
    PickAndPlaceWithMovableRecep,
}

impl TaskType {
    /// All seven, in ALFRED's order.
    pub const ALL: [TaskType; 7] = [
        TaskType::PickAndPlaceSimple,
        TaskType::PickTwoObjAndPlace,
        TaskType::LookAtObjInLight,
        TaskType::PickCleanThenPlaceInRecep,
        TaskType::PickHeatThenPlaceInRecep,
        TaskType::PickCoolThenPlaceInRecep,
        TaskType::PickAndPlaceWithMovableRecep,
    ];

    /// ALFRED's name, e.g. `pick_and_place_simple`.
    pub fn name(self) -> &'static str {
        match self {
            TaskType::PickAndPlaceSimple => "pick_and_place_simple",
            TaskType::PickTwoObjAndPlace => "pick_two_obj_and_place",
            TaskType::LookAtObjInLight => "look_at_obj_in_light",
            TaskType::PickCleanThenPlaceInRecep => "pick_clean_then_place_in_recep",
            TaskType::PickHeatThenPlaceInRecep => "pick_heat_then_place_in_recep",
            TaskType::PickCoolThenPlaceInRecep => "pick_cool_then_place_in_recep",
            TaskType::PickAndPlaceWithMovableRecep => "pick_and_place_with_movable_recep",
        }
    }

    /// Parses ALFRED's name.
    pub fn from_name(name: &str) -> Option<TaskType> {
        TaskType::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The room types ALFRED generates this task in (`task_types_by_room` of the catalogue data).
    pub fn rooms(self) -> &'static [RoomType] {
        use RoomType::*;
        match self {
            TaskType::PickAndPlaceSimple | TaskType::PickTwoObjAndPlace => {
                &[Kitchen, LivingRoom, Bedroom, Bathroom]
            }
            TaskType::LookAtObjInLight => &[LivingRoom, Bedroom],
            TaskType::PickCleanThenPlaceInRecep => &[Kitchen, Bathroom],
            TaskType::PickHeatThenPlaceInRecep | TaskType::PickCoolThenPlaceInRecep => &[Kitchen],
            TaskType::PickAndPlaceWithMovableRecep => &[Kitchen, LivingRoom, Bedroom],
        }
    }

    /// Goal conditions of the unsliced variant (ALFRED's count); slicing adds one, two for the
    /// two-object task.
    pub fn conditions(self, sliced: bool) -> u32 {
        let base = match self {
            TaskType::PickAndPlaceSimple => 1,
            TaskType::PickTwoObjAndPlace | TaskType::LookAtObjInLight => 2,
            _ => 3,
        };
        base + match (sliced, self) {
            (false, _) => 0,
            (true, TaskType::PickTwoObjAndPlace) => 2,
            (true, _) => 1,
        }
    }
}

impl std::fmt::Display for TaskType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_match_serde() {
        for t in TaskType::ALL {
            assert_eq!(TaskType::from_name(t.name()), Some(t));
            assert_eq!(
                serde_json::to_string(&t).unwrap(),
                format!("\"{}\"", t.name())
            );
        }
    }
}
