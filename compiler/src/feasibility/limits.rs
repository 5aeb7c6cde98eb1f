//! The parameters k_i of the checks: the profile's `[vehicle]`, narrowed by the world when there
//! is one. The profile describes the vehicle; a world describes the room it flies in and the
//! simulator's vehicle, so each limit is the stricter of the two: the fence within the room's
//! walls, the ceiling below the room's, the slower speed and rate, the larger body and
//! clearance, the higher drain and reserve, the shorter timeout.

use tml_vehicle::feasibility::{Geofence, Limits};
use tml_vehicle::world::World;

/// The limits the checks weigh actions against: the profile's alone without a world.
pub fn limits(vehicle: &Limits, world: Option<&World>) -> Limits {
    let own = *vehicle;
    match world {
        None => own,
        Some(w) => stricter(&own, &Limits::of_world(w)),
    }
}

/// The take-off altitude stays the profile's: it is where the vehicle goes, not a bound.
fn stricter(own: &Limits, room: &Limits) -> Limits {
    Limits {
        max_speed: own.max_speed.min(room.max_speed),
        climb_rate: own.climb_rate.min(room.climb_rate),
        descent_rate: own.descent_rate.min(room.descent_rate),
        max_acceleration: own.max_acceleration.min(room.max_acceleration),
        radius: own.radius.max(room.radius),
        clearance: own.clearance.max(room.clearance),
        takeoff_altitude: own.takeoff_altitude,
        drain_per_metre: own.drain_per_metre.max(room.drain_per_metre),
        drain_per_second: own.drain_per_second.max(room.drain_per_second),
        drain_per_skill_second: own.drain_per_skill_second.max(room.drain_per_skill_second),
        drain_per_item_second: own.drain_per_item_second.max(room.drain_per_item_second),
        reserve: own.reserve.max(room.reserve),
        max_altitude: own.max_altitude.min(room.max_altitude),
        geofence: match (own.geofence, room.geofence) {
            (Some(a), Some(b)) => Some(Geofence {
                x: within(a.x, b.x),
                y: within(a.y, b.y),
            }),
            (a, b) => a.or(b),
        },
        action_timeout: own.action_timeout.min(room.action_timeout),
    }
}

fn within(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0].max(b[0]), a[1].min(b[1])]
}

#[cfg(test)]
mod tests {
    use super::*;
    use tml_vehicle::world::default_world;

    #[test]
    fn without_a_world_the_profile_alone() {
        let v = Limits::default();
        let l = limits(&v, None);
        assert_eq!((l.max_speed, l.reserve, l.geofence), (1.0, 10.0, None));
        assert_eq!(l.climb_rate, 0.5);
    }

    #[test]
    fn a_world_narrows_the_fence_the_ceiling_and_the_rates() {
        let v = Limits {
            geofence: Some(Geofence {
                x: [2.0, 20.0],
                y: [-5.0, 5.0],
            }),
            max_speed: 3.0,
            ..Limits::default()
        };
        let l = limits(&v, Some(&default_world()));
        let Geofence {
            x: [x0, x1],
            y: [y0, y1],
        } = l.geofence.unwrap();
        assert_eq!((x0, y1), (2.0, 5.0));
        assert!((x1 - 8.5).abs() < 1e-12 && (y0 + 0.5).abs() < 1e-12);
        assert_eq!(l.max_speed, 1.0);
        assert!((l.climb_rate - 0.7 / 3.0).abs() < 1e-12);
        assert!((l.max_altitude - 2.95).abs() < 1e-12);
        assert_eq!(
            l.reserve, 10.0,
            "the profile's reserve, not the simulator's 0"
        );
    }
}
