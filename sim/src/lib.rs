//! The drone simulator the runtime flies missions against: a deterministic, fixed-step world
//! (`world`) and a vehicle in it ([`Sim`]) that implements the runtime's `Vehicle` trait.
//! `docs/simulator.md` describes the physics and every action.

pub mod feasibility;
pub mod world;

mod actions;
mod binding;
mod explore;
mod faults;
mod flight_checks;
mod geometry;
mod guidance;
mod noise;
mod planner;
mod sensors;
mod sim;
mod state;
#[cfg(test)]
mod test_world;
mod vehicle;

/// How long FLIP and (at most) STABILIZE take, and how far GO_TO_RECTANGLE flies on each side of
/// a frame: what the compile-time feasibility walk predicts with.
pub use actions::{FLIP_TIME, STABILIZE_MAX, THROUGH};
pub use sim::Sim;
pub use state::{FlightMode, ItemState, Note, Sample, SimFault, SimFaultKind};
pub mod plot;
