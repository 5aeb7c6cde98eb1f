//! The drone simulator the runtime flies missions against: a deterministic, fixed-step world
//! and a vehicle in it ([`Sim`]) that implements the runtime's `Vehicle` trait.
//! `docs/simulator.md` describes the physics and every action.
//!
//! Each part of the state is a struct in the module that keeps it, and `Sim` composes them. The
//! modules are layered, each using only those before it in ARCHITECTURE.md's table
//! (`tests/layers.rs`), so that a part can be read without the ones that use it.

mod actions;
mod battery;
mod binding;
mod body;
mod clock;
mod explore;
mod faults;
mod flight_checks;
mod guidance;
mod noise;
mod notes;
mod sensed;
mod sensors;
mod sim;
mod skills;
mod state;
mod surroundings;
mod vehicle;

pub use sim::Sim;
pub use state::{FlightMode, ItemState, Note, Sample, SimFault, SimFaultKind};
pub mod plot;
