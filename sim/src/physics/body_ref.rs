//! What a collider stands for, in the simulator's own terms.

use crate::scene::{Entity, Scene};

/// The scene element behind a collider.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BodyRef {
    /// The floor slab under every room.
    Floor,
    /// `scene.walls[i]`.
    Wall(usize),
    /// `scene.entities[i]`.
    Entity(usize),
}

impl BodyRef {
    /// The element in words, for messages: `the floor`, `a wall of room "Kitchen"`, `Mug_1`
    /// (`entities` are the episode's: the scene's, then sliced pieces).
    pub fn describe(self, scene: &Scene, entities: &[Entity]) -> String {
        match self {
            BodyRef::Floor => "the floor".into(),
            BodyRef::Wall(w) => {
                format!("a wall of room {:?}", scene.rooms[scene.walls[w].room].name)
            }
            BodyRef::Entity(j) => entities[j].id.to_string(),
        }
    }

    const WALL: u128 = 1 << 64;
    const ENTITY: u128 = 2 << 64;

    /// Packs the reference into a collider's `user_data`.
    pub(crate) fn to_user_data(self) -> u128 {
        match self {
            BodyRef::Floor => 0,
            BodyRef::Wall(i) => Self::WALL | i as u128,
            BodyRef::Entity(i) => Self::ENTITY | i as u128,
        }
    }

    /// Unpacks a collider's `user_data`.
    pub(crate) fn from_user_data(data: u128) -> BodyRef {
        let index = (data & u64::MAX as u128) as usize;
        match data >> 64 {
            1 => BodyRef::Wall(index),
            2 => BodyRef::Entity(index),
            _ => BodyRef::Floor,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn user_data_round_trips() {
        for b in [BodyRef::Floor, BodyRef::Wall(7), BodyRef::Entity(4095)] {
            assert_eq!(BodyRef::from_user_data(b.to_user_data()), b);
        }
    }
}
