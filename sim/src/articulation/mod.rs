//! Articulated furniture: URDF models of doors and drawers on joints.

mod articulated_model;

pub use articulated_model::{
    ArticulatedModel, JointKind, LinkBox, MAX_BOXES, MAX_LINKS, MAX_URDF_BYTES, ModelJoint,
    ModelLink, PlacedBox,
};
