//! The drone simulator the runtime flies missions against: a deterministic, fixed-step world
//! (`world`) and a vehicle in it ([`Sim`]) that implements the runtime's `Vehicle` trait.
//! `docs/simulator.md` describes the physics and every action.

mod actions;
mod binding;
mod explore;
mod faults;
mod flight_checks;
mod guidance;
mod noise;
mod sensors;
mod sim;
mod state;
mod vehicle;

pub use sim::Sim;
pub use state::{FlightMode, ItemState, Note, Sample, SimFault, SimFaultKind};
pub mod plot;
