//! The vehicle's physical limits: the parameters k_i of the paper's section 3, which the
//! feasibility checks weigh an action against (a leg too long for the battery, too fast, too
//! close to an obstacle, outside the fence).
//!
//! They live in the profile because they describe the vehicle, as its vocabulary does; the world
//! file describes the room. Each defaults to the built-in AR.Drone 2.0's value, which is also the
//! simulator's default: both come from `tml_vehicle::spec`'s one table of keys, so that a
//! mission checked with the built-in profile and flown in the default world agree
//! (`tests/vehicle_defaults.rs` holds the built-in profile and the docs to the table).

/// The profile's `[vehicle]` is read straight into the checker's parameters, so that the two
/// cannot drift apart: they are `tml_vehicle::feasibility::Limits`, whose fields document
/// units and meanings, and whose `Default` is the built-in AR.Drone 2.0.
pub use tml_vehicle::feasibility::{Geofence, Limits};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fence_holds_its_edges_and_nothing_beyond() {
        let fence = Geofence {
            x: [0.0, 9.0],
            y: [-1.0, 13.0],
        };
        assert!(fence.contains(0.0, 13.0));
        assert!(fence.contains(4.5, 0.0));
        assert!(!fence.contains(-0.01, 0.0));
        assert!(!fence.contains(4.5, 13.01));
    }

    #[test]
    fn the_default_can_take_off_under_its_ceiling() {
        let v = Limits::default();
        assert!(v.takeoff_altitude + v.radius < v.max_altitude);
        assert!(v.geofence.is_none());
    }
}
