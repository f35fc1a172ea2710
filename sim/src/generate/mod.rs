//! The procedural scene generator: seeded, deterministic rooms of each ALFRED room type.

mod generator;
mod layout;

pub use generator::{MAX_ATTEMPTS, generate, generate_layout, room_key, to_ron};
