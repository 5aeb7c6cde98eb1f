//! The vehicle model the checker and the simulator share: the vehicle's keys, which a profile
//! and a world both read (`spec`), the world a vehicle flies in and its TOML reader (`world`),
//! the vehicle's limits and the feasibility model of the paper's section 3 (`feasibility`), the
//! geometry both measure with, AVOID_OBSTACLES's planner, and the physical constants both use
//! (`physics`). It knows nothing of missions, programs or the simulator's
//! physics: the compiler checks against it before the flight, the simulator flies by it.

pub mod feasibility;
pub mod geometry;
pub mod physics;
pub mod planner;
pub mod spec;
pub mod world;

/// The paper's section 5.1 room built in code, for the tests of this crate and of the crates
/// above it (the `test-worlds` feature).
#[cfg(any(test, feature = "test-worlds"))]
pub mod test_world;
