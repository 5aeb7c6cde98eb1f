//! The vehicle's physical limits: the parameters k_i of the paper's section 3, which the
//! feasibility checks weigh an action against (a leg too long for the battery, too fast, too
//! close to an obstacle, outside the fence).
//!
//! They live in the profile because they describe the vehicle, as its vocabulary does; the world
//! file describes the room. Each defaults to the built-in AR.Drone 2.0's value, which is also the
//! simulator's default (`sim/src/world/defaults.rs`; `tests/vehicle_defaults.rs` holds them
//! equal), so that a mission checked with the built-in profile and flown in the default world
//! agree.

/// The vehicle's physical limits, from the profile's optional `[vehicle]` table.
///
/// There is no battery capacity: the charge is a percentage of a full battery, so the capacity
/// is 100 % by definition, and a bigger battery shows as smaller drains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vehicle {
    /// k3: the top horizontal speed, m/s.
    pub max_speed: f64,
    /// The top acceleration, m/s^2: speeding up and braking take time.
    pub max_acceleration: f64,
    /// The top climbing speed, m/s.
    pub climb_rate: f64,
    /// The top descending speed, m/s.
    pub descent_rate: f64,
    /// The radius of the vehicle's body, m: its centre stays this far from anything solid.
    pub radius: f64,
    /// k2: the free space kept between the vehicle's body (not its centre) and an obstacle, m.
    pub clearance: f64,
    /// The altitude a take-off climbs to, m above the ground.
    pub takeoff_altitude: f64,
    /// k1: battery drained per metre flown, horizontally or vertically, % of a full charge.
    pub drain_per_metre: f64,
    /// Battery drained per second airborne, moving or not, %.
    pub drain_per_second: f64,
    /// Battery drained per second for each active skill, %.
    pub drain_per_skill_second: f64,
    /// Battery drained per second for each carried item, %.
    pub drain_per_item_second: f64,
    /// The charge that must be left on landing, %, at least 0 and below 100.
    pub reserve: f64,
    /// The geofence's ceiling, m above the ground: the vehicle's body stays below it.
    pub max_altitude: f64,
    /// The horizontal geofence; `None` for no fence.
    pub geofence: Option<Geofence>,
    /// An action the vehicle has not finished after this long fails, s; the feasibility checks
    /// take it as the latest arrival when a mission plans none.
    pub action_timeout: f64,
}

/// A horizontal fence: the vehicle's centre stays within `x` and `y`, each `[min, max]` in
/// metres in the world frame, `min < max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geofence {
    pub x: [f64; 2],
    pub y: [f64; 2],
}

impl Geofence {
    /// Whether the point (`x`, `y`) is inside the fence, its edges included.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        (self.x[0]..=self.x[1]).contains(&x) && (self.y[0]..=self.y[1]).contains(&y)
    }
}

impl Default for Vehicle {
    /// A Parrot AR.Drone 2.0 indoors, as the simulator's default world flies it; the ceiling is
    /// the default room's.
    fn default() -> Self {
        Vehicle {
            max_speed: 1.0,
            max_acceleration: 1.0,
            climb_rate: 0.5,
            descent_rate: 0.5,
            radius: 0.3,
            clearance: 0.2,
            takeoff_altitude: 0.7,
            drain_per_metre: 0.05,
            drain_per_second: 0.03,
            drain_per_skill_second: 0.005,
            drain_per_item_second: 0.01,
            reserve: 10.0,
            max_altitude: 3.0,
            geofence: None,
            action_timeout: 120.0,
        }
    }
}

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
        let v = Vehicle::default();
        assert!(v.takeoff_altitude + v.radius < v.max_altitude);
        assert!(v.geofence.is_none());
    }
}
