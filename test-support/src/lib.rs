//! What the workspace's tests, benchmarks, examples and fuzz target share, as one crate rather
//! than source files each includes by path, so that every user compiles the same code once.
//!
//! Layered so that no crate's tests link a second copy of that crate (`tests/crate_graph.rs`):
//! the modules below depend on no crate of ours and serve the tests of any crate; `invariants`
//! and `random_mission` need the compiler and exist only with their features, which only the
//! crates above the compiler (the root package, the fuzz target) ask for. What one crate's tests
//! alone use stays a module of those tests (`runtime/tests/programs/`, `tests/support/`).

pub mod annotations;
pub mod counting;
pub mod generate;
#[cfg(feature = "invariants")]
pub mod invariants;
pub mod lsp;
#[cfg(feature = "random-mission")]
pub mod random_mission;
pub mod skip;

use std::path::{Path, PathBuf};

/// The workspace's root, where `missions/`, `snapshots/` and `docs/` are, whichever crate's test
/// asks.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("test-support/ is a folder of the workspace")
        .to_path_buf()
}
