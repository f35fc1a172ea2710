//! The procedural scene generator: seeded, deterministic rooms of each ALFRED room type.

mod generator;
mod layout;

pub use generator::{generate, room_key, room_slug, to_ron, MAX_ATTEMPTS};
