//! The drone simulator the runtime flies missions against: a deterministic, fixed-step world
//! (`world`) and a vehicle in it that implements the runtime's `Vehicle` trait.

pub mod world;
