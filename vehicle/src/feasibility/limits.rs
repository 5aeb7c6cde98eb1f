//! Section 3's parameters k_i (what is known of the vehicle) and variables x_i (where it is and
//! what it has). The compiler fills [`Limits`] from the vehicle profile; [`Limits::of_world`]
//! takes them from a world's vehicle and battery, the simulator's truth.

use crate::physics::ARRIVE_DIST;
use crate::world::World;

/// The parameters k_i: the vehicle's physical limits, as the vehicle profile's optional
/// `[vehicle]` table gives them (the compiler reads it into this type). `Default` is
/// `crate::spec`'s defaults.
///
/// There is no battery capacity: the charge is a percentage of a full battery, so the capacity
/// is 100 % by definition, and a bigger battery shows as smaller drains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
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

/// The variables x_i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    pub position: [f64; 3],
    /// %.
    pub battery: f64,
    pub airborne: bool,
    /// s from the mission's start.
    pub time: f64,
    pub avoid_obstacles: bool,
    pub active_skills: u32,
    pub carrying: bool,
}

impl Limits {
    /// The limits the simulator enforces in `world`. Where the simulator is exact about something
    /// the limits cannot say, the limits are the slower or the smaller:
    /// - the climb rate is the slower of `max_climb_rate` and the take-off's own rate
    ///   (`takeoff_altitude / takeoff_time`), the descent rate the slower of
    ///   `max_descent_rate` and `landing_speed`, so that take-off and landing times are not
    ///   under-estimated;
    /// - the walls are brought in by the radius (the fence is for the centre) and by the
    ///   clearance k2, as obstacles are (a corner near a wall is flown a little wide), the
    ///   ceiling by the arrival tolerance (the vehicle settles within it of its point);
    /// - no reserve: the simulator's battery is empty at 0 %.
    pub fn of_world(world: &World) -> Limits {
        let v = &world.vehicle;
        let b = &world.battery;
        let inset = v.radius + v.clearance.max(ARRIVE_DIST);
        let (lo, hi) = (world.bounds.min, world.bounds.max);
        Limits {
            max_speed: v.max_speed,
            climb_rate: v.max_climb_rate.min(v.takeoff_altitude / v.takeoff_time),
            descent_rate: v.max_descent_rate.min(v.landing_speed),
            max_acceleration: v.max_acceleration,
            radius: v.radius,
            clearance: v.clearance,
            takeoff_altitude: v.takeoff_altitude,
            drain_per_metre: b.per_metre,
            drain_per_second: b.per_second_airborne,
            drain_per_skill_second: b.per_second_per_skill,
            drain_per_item_second: b.per_second_per_item,
            reserve: 0.0,
            max_altitude: world.bounds.ceiling - ARRIVE_DIST,
            geofence: Some(Geofence {
                x: [lo.x + inset, hi.x - inset],
                y: [lo.y + inset, hi.y - inset],
            }),
            action_timeout: v.action_timeout,
        }
    }

    /// The drain per second in `state`: airborne, per active skill, per carried item.
    pub fn drain_rate(&self, state: &State, airborne: bool) -> f64 {
        let mut rate = f64::from(state.active_skills) * self.drain_per_skill_second;
        if airborne {
            rate += self.drain_per_second;
        }
        if state.carrying {
            rate += self.drain_per_item_second;
        }
        rate
    }

    /// k1 for straight flight at top speed: `drain_per_metre + drain_rate / max_speed`
    /// (sim-facts: the drain per metre at speed v is c_move + (c_hover + skills) / v).
    pub fn effective_drain_per_metre(&self, state: &State) -> f64 {
        self.drain_per_metre + self.drain_rate(state, true) / self.max_speed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::default_world;

    fn state(skills: u32, carrying: bool) -> State {
        State {
            position: [4.0, 4.0, 1.0],
            battery: 100.0,
            airborne: true,
            time: 0.0,
            avoid_obstacles: false,
            active_skills: skills,
            carrying,
        }
    }

    #[test]
    fn the_default_world_gives_the_slower_rates_and_an_inset_fence() {
        let l = Limits::of_world(&default_world());
        assert_eq!(l.max_speed, 1.0);
        assert!((l.climb_rate - 0.7 / 3.0).abs() < 1e-12, "{}", l.climb_rate);
        assert_eq!(l.descent_rate, 0.5);
        assert!((l.max_altitude - 2.95).abs() < 1e-12);
        let Geofence {
            x: [x0, x1],
            y: [y0, y1],
        } = l.geofence.unwrap();
        assert!((x0 - 0.5).abs() < 1e-12 && (x1 - 8.5).abs() < 1e-12);
        assert!((y0 + 0.5).abs() < 1e-12 && (y1 - 12.5).abs() < 1e-12);
        assert_eq!((l.radius, l.clearance, l.reserve), (0.3, 0.2, 0.0));
    }

    #[test]
    fn the_effective_drain_per_metre_adds_the_time_drains_at_top_speed() {
        let l = Limits::of_world(&default_world());
        // 0.05 + (0.03 + 2 * 0.005 + 0.01) / 1.0
        let k = l.effective_drain_per_metre(&state(2, true));
        assert!((k - 0.1).abs() < 1e-12, "{k}");
        assert!((l.drain_rate(&state(1, false), false) - 0.005).abs() < 1e-12);
    }
}
