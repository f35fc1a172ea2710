//! Object states: open, on, dirty, sliced, temperature, held (defined in the interface crate).

pub use hearth_api::{ObjectState, Temperature};
