//! World files: what the simulated vehicle flies in. A world is written in TOML
//! (docs/world.md) and read by [`parse`], which diagnoses a broken file like a broken mission:
//! every error with a code (`TML09xx`), a span and, where it can, a fix.

mod check;
mod defaults;
mod draft;
mod error;
mod faults;
mod model;
mod parse;
mod range;
mod read;
mod sections;
mod things;

pub use error::{WorldError, codes};
pub use model::*;
pub use parse::{MAX_BYTES, parse};

/// The world flown when no `--world` is given: the room of the paper's section 5.1 with its
/// pole, shipped as `missions/default_world.toml` for users to copy.
pub const DEFAULT_WORLD: &str = include_str!("../../../missions/default_world.toml");

/// [`DEFAULT_WORLD`], read.
pub fn default_world() -> World {
    parse(DEFAULT_WORLD).expect("the embedded default world parses (a test checks it)")
}
