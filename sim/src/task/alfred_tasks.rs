//! ALFRED's training tasks counted by their parameters (`assets/alfred_train_tasks.json`, written
//! by `tools/alfred_task_counts.py` from ALFRED 2.1's train split): what the task sampler draws
//! towards and what the coverage report compares a dataset with.

use std::collections::HashMap;
use std::sync::OnceLock;

use serde::Deserialize;

use super::{TaskParams, TaskType};
use crate::scene::RoomType;

/// The bundled counts, compiled into the library.
const BUNDLED: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../assets/alfred_train_tasks.json"
));

/// One row of the file: the room type, the six parameters and how many tasks have them.
type Row = (
    RoomType,
    TaskType,
    String,
    String,
    String,
    String,
    bool,
    u32,
);

#[derive(Deserialize)]
struct File {
    tasks: u32,
    rows: Vec<Row>,
}

/// How many of ALFRED's training tasks have each set of parameters, in each room type.
#[derive(Debug)]
pub struct AlfredTasks {
    counts: HashMap<(RoomType, TaskParams), u32>,
    /// Per room type, task type and object (with whether it is sliced), the tasks about it.
    objects: HashMap<(RoomType, TaskType, String, bool), u32>,
    /// Per task type and room type, the tasks.
    rooms: HashMap<(TaskType, RoomType), u32>,
    total: u32,
}

impl AlfredTasks {
    /// The counts bundled with Hearth (6,574 training tasks).
    pub fn bundled() -> &'static AlfredTasks {
        static TASKS: OnceLock<AlfredTasks> = OnceLock::new();
        TASKS.get_or_init(|| {
            let file: File =
                serde_json::from_str(BUNDLED).expect("assets/alfred_train_tasks.json parses");
            AlfredTasks::from_rows(file.rows, file.tasks)
        })
    }

    fn from_rows(rows: Vec<Row>, total: u32) -> AlfredTasks {
        let mut counts = HashMap::new();
        let mut objects = HashMap::new();
        let mut rooms = HashMap::new();
        for (room, task_type, object, parent, mrecep, toggle, sliced, n) in rows {
            *objects
                .entry((room, task_type, object.clone(), sliced))
                .or_insert(0) += n;
            *rooms.entry((task_type, room)).or_insert(0) += n;
            let params = TaskParams {
                task_type,
                object_target: object,
                parent_target: parent,
                mrecep_target: mrecep,
                toggle_target: toggle,
                object_sliced: sliced,
            };
            *counts.entry((room, params)).or_insert(0) += n;
        }
        AlfredTasks {
            counts,
            objects,
            rooms,
            total,
        }
    }

    /// Training tasks in `room` with exactly these parameters.
    pub fn count(&self, room: RoomType, p: &TaskParams) -> u32 {
        self.counts.get(&(room, p.clone())).copied().unwrap_or(0)
    }

    /// Training tasks of `task_type` in `room` about `object` (sliced or not), whatever the rest.
    pub fn object_count(
        &self,
        room: RoomType,
        task_type: TaskType,
        object: &str,
        sliced: bool,
    ) -> u32 {
        self.objects
            .get(&(room, task_type, object.to_string(), sliced))
            .copied()
            .unwrap_or(0)
    }

    /// Training tasks of `task_type` in `room`.
    pub fn room_count(&self, task_type: TaskType, room: RoomType) -> u32 {
        self.rooms.get(&(task_type, room)).copied().unwrap_or(0)
    }

    /// Every room type and set of parameters with its count.
    pub fn iter(&self) -> impl Iterator<Item = (RoomType, &TaskParams, u32)> {
        self.counts.iter().map(|((r, p), n)| (*r, p, *n))
    }

    /// How many training tasks were counted.
    pub fn total(&self) -> u32 {
        self.total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundled_counts_add_up_to_alfreds_training_tasks() {
        let a = AlfredTasks::bundled();
        assert_eq!(a.total(), 6574);
        assert_eq!(a.iter().map(|(_, _, n)| n).sum::<u32>(), 6574);
        let mug = TaskParams {
            task_type: TaskType::PickHeatThenPlaceInRecep,
            object_target: "Mug".into(),
            parent_target: "CoffeeMachine".into(),
            mrecep_target: String::new(),
            toggle_target: String::new(),
            object_sliced: false,
        };
        assert_eq!(a.count(RoomType::Kitchen, &mug), 61);
        assert_eq!(a.count(RoomType::Bedroom, &mug), 0);
        let heat = TaskType::PickHeatThenPlaceInRecep;
        assert!(a.object_count(RoomType::Kitchen, heat, "Mug", false) >= 61);
        assert_eq!(a.room_count(heat, RoomType::Kitchen), 918);
        assert_eq!(
            a.room_count(TaskType::PickAndPlaceSimple, RoomType::Bathroom),
            350
        );
    }
}
