//! The built-in profile's vehicle is the simulator's default vehicle: a mission checked with the
//! built-in profile and flown in the default world must meet the same limits in both.

use tml_compiler::profile::{Profile, Vehicle};
use tml_vehicle::world::default_world;

#[test]
fn the_profile_vehicle_is_the_default_worlds() {
    let v = Profile::builtin().vehicle;
    let world = default_world();
    let (spec, battery) = (world.vehicle, world.battery);
    let shared = [
        ("max_speed", v.max_speed, spec.max_speed),
        (
            "max_acceleration",
            v.max_acceleration,
            spec.max_acceleration,
        ),
        ("max_climb_rate", v.climb_rate, spec.max_climb_rate),
        ("max_descent_rate", v.descent_rate, spec.max_descent_rate),
        ("radius", v.radius, spec.radius),
        ("clearance", v.clearance, spec.clearance),
        (
            "takeoff_altitude",
            v.takeoff_altitude,
            spec.takeoff_altitude,
        ),
        ("action_timeout", v.action_timeout, spec.action_timeout),
        ("drain_per_metre", v.drain_per_metre, battery.per_metre),
        (
            "drain_per_second",
            v.drain_per_second,
            battery.per_second_airborne,
        ),
        (
            "drain_per_skill_second",
            v.drain_per_skill_second,
            battery.per_second_per_skill,
        ),
        (
            "drain_per_item_second",
            v.drain_per_item_second,
            battery.per_second_per_item,
        ),
        ("max_altitude", v.max_altitude, world.bounds.ceiling),
    ];
    for (key, profile, sim) in shared {
        assert_eq!(
            profile, sim,
            "`{key}`: the profile has {profile}, the simulator {sim}"
        );
    }
    // The profile has no capacity: its percentages are of a full battery, where the world starts.
    assert_eq!(battery.initial, 100.0);
}

/// The default world's values are its defaults, so the profile agrees with any world that
/// leaves `[vehicle]` and `[battery]` out, not only with the shipped file.
#[test]
fn the_built_in_profile_is_the_default_vehicle() {
    assert_eq!(Profile::builtin().vehicle, Vehicle::default());
    let world = default_world();
    assert_eq!(world.vehicle, tml_vehicle::world::VehicleSpec::default());
    assert_eq!(world.battery, tml_vehicle::world::BatterySpec::default());
}
