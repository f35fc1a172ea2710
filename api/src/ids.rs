//! Ids: objects by readable name, pixels of the instance buffer by [`InstanceId`].

use std::fmt;

use serde::{Deserialize, Serialize};

/// A stable, readable object id such as `Mug_3`: the type name and a per-type counter in
/// scene-file order (furniture first, then objects), unless the scene names the id itself.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct ObjectId(pub String);

impl fmt::Display for ObjectId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// AI2-THOR's form of an object id, `Type|+x.xx|+y.yy|+z.zz` from a position in metres (the
/// form ALFRED's code parses; the Python `Controller` and `hearth export alfred-layouts` name
/// objects so, from their pose at the episode's start).
pub fn thor_object_id(object_type: &str, position: glam::Vec3) -> String {
    let p = position;
    format!("{object_type}|{:+06.2}|{:+06.2}|{:+06.2}", p.x, p.y, p.z)
}

impl ObjectId {
    /// The id as a string slice.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

/// What one pixel of an instance buffer shows: nothing, a wall, floor or ceiling, or the
/// episode's entity `i` (objects and furniture in scene order, then sliced pieces).
///
/// Stored as one `u32` per pixel (`0` nothing, `1 + i` entity `i`, `0x8000_0000` and above
/// structure), which is what the renderers write and [`InstanceId::raw`] returns.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize,
)]
#[serde(transparent)]
#[repr(transparent)]
pub struct InstanceId(u32);

impl InstanceId {
    /// Pixels that show nothing (outside every room).
    pub const NONE: InstanceId = InstanceId(0);
    /// The first id of walls, floors and ceilings; structure ids are this plus a structure index.
    pub const STRUCTURE: InstanceId = InstanceId(0x8000_0000);

    /// The id drawn for the episode's entity `i`.
    pub fn entity(i: usize) -> InstanceId {
        InstanceId(i as u32 + 1)
    }

    /// The id of structure piece `k` (a wall, a floor, a ceiling).
    pub fn structure(k: u32) -> InstanceId {
        InstanceId(Self::STRUCTURE.0 | k)
    }

    /// The entity index behind this id, if it is one.
    pub fn entity_index(self) -> Option<usize> {
        (self != Self::NONE && self < Self::STRUCTURE).then(|| self.0 as usize - 1)
    }

    /// Whether this pixel shows a wall, floor or ceiling.
    pub fn is_structure(self) -> bool {
        self >= Self::STRUCTURE
    }

    /// The stored value (as written to `.npy` files and GPU targets).
    pub fn raw(self) -> u32 {
        self.0
    }

    /// The id of a stored value.
    pub fn from_raw(raw: u32) -> InstanceId {
        InstanceId(raw)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entity_ids_round_trip_and_structure_is_not_an_entity() {
        for i in [0, 1, 41, 1000] {
            assert_eq!(InstanceId::entity(i).entity_index(), Some(i));
        }
        assert_eq!(InstanceId::NONE.entity_index(), None);
        assert_eq!(InstanceId::structure(3).entity_index(), None);
        assert!(InstanceId::structure(3).is_structure());
        assert!(!InstanceId::entity(3).is_structure());
    }
}
