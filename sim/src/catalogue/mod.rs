//! The object catalogue: AI2-THOR's object types and their affordances, read from data.

mod catalogue;
mod object_type;

pub use catalogue::{Catalogue, TypeIndex, suggest};
pub use object_type::{ContentsRule, ObjectType, Placement, Shape, TypeSource};
