//! World files: what the simulated vehicle flies in.

mod model;

pub use model::*;
