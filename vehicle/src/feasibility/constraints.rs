//! The constraints c_i, one function each: `None` when it holds, else the violation with the
//! numbers (what the action needs against what there is) and a sentence saying so.

use super::functions::{distance_battery, nearest_obstacle, segment_distance_obstacle};
use super::{Geofence, Limits, State};
use crate::world::World;

/// Which constraint an action breaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Constraint {
    /// c1 at the destination: DistanceObstacle(x2) > k2.
    Clearance,
    /// c1 along the trajectory (a straight leg without AVOID_OBSTACLES).
    PathClearance,
    /// c2: Length(Trajectory(x1, x2)) < DistanceBattery(x3, k1), less the reserve.
    Battery,
    /// c3: the leg fits in the time left before the planned arrival x4 (or the timeout).
    Speed,
    /// The fence, the maximum altitude, the ground, the manipulation altitude.
    Geofence,
    /// AVOID_OBSTACLES finds no trajectory.
    NoPath,
    /// The action needs the vehicle airborne, or on the ground.
    Ground,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    pub constraint: Constraint,
    /// What the action needs, in the unit of the constraint (docs/feasibility.md).
    pub needed: f64,
    /// What there is.
    pub available: f64,
    pub message: String,
}

/// The lowest a translation may take the vehicle's centre, m: the simulator crashes at z = 0.
pub const GROUND_MARGIN: f64 = 0.1;

/// Airborne (`airborne`) or on the ground, as the action needs.
pub fn ground(state: &State, airborne: bool) -> Option<Violation> {
    (state.airborne != airborne).then(|| Violation {
        constraint: Constraint::Ground,
        needed: f64::from(u8::from(airborne)),
        available: f64::from(u8::from(state.airborne)),
        message: if airborne {
            "the vehicle is on the ground: this action needs it airborne".into()
        } else {
            "the vehicle is already airborne".into()
        },
    })
}

/// c1 at `point`: the body keeps more than the clearance from every obstacle.
pub fn clearance(
    world: &World,
    present: &[bool],
    limits: &Limits,
    point: [f64; 3],
) -> Option<Violation> {
    let (i, d) = nearest_obstacle(world, present, point, limits.radius)?;
    (d <= limits.clearance).then(|| Violation {
        constraint: Constraint::Clearance,
        needed: limits.clearance,
        available: d,
        message: format!(
            "at {} the body is {d:.2} m from obstacle {}; the clearance is {:.2} m",
            show(point),
            world.obstacles[i].name,
            limits.clearance
        ),
    })
}

/// c1 along a straight trajectory: every segment keeps more than the clearance.
pub fn path_clearance(
    world: &World,
    present: &[bool],
    limits: &Limits,
    trajectory: &[[f64; 3]],
) -> Option<Violation> {
    let c = trajectory
        .windows(2)
        .filter_map(|w| segment_distance_obstacle(world, present, w[0], w[1], limits.radius))
        .min_by(|a, b| a.distance.total_cmp(&b.distance))?;
    (c.distance <= limits.clearance).then(|| Violation {
        constraint: Constraint::PathClearance,
        needed: limits.clearance,
        available: c.distance,
        message: format!(
            "the straight leg passes {:.2} m from obstacle {} at {}: the body {:.2} m from it, \
             the clearance is {:.2} m (AVOID_OBSTACLES would plan around it)",
            c.distance + limits.radius,
            world.obstacles[c.obstacle].name,
            show(c.point),
            c.distance,
            limits.clearance
        ),
    })
}

/// c2: the drain leaves at least the reserve. `length` is the flight's, for the range.
pub fn battery(limits: &Limits, state: &State, drain: f64, length: f64) -> Option<Violation> {
    let left = state.battery - limits.reserve;
    (left - drain < 0.0).then(|| {
        let k1 = limits.effective_drain_per_metre(state);
        let range = distance_battery(left, k1);
        Violation {
            constraint: Constraint::Battery,
            needed: drain,
            available: left,
            message: format!(
                "needs {drain:.2} % of battery ({length:.2} m of flight); {:.2} % is left above \
                 the {:.2} % reserve, a range of {range:.2} m at {k1:.3} % per metre",
                left.max(0.0),
                limits.reserve
            ),
        }
    })
}

/// c3: the leg's predicted `seconds` fit before the planned arrival and the action's timeout.
pub fn speed(
    limits: &Limits,
    state: &State,
    seconds: f64,
    length: f64,
    arrive_by: Option<f64>,
) -> Option<Violation> {
    let (left, before) = match arrive_by {
        Some(t) if t - state.time < limits.action_timeout => {
            (t - state.time, format!("the planned arrival at {t:.2} s"))
        }
        _ => (
            limits.action_timeout,
            format!("the action's timeout of {:.2} s", limits.action_timeout),
        ),
    };
    (seconds > left).then(|| Violation {
        constraint: Constraint::Speed,
        needed: seconds,
        available: left,
        message: format!(
            "needs {seconds:.2} s for {length:.2} m at up to {:.2} m/s; {:.2} s are left before \
             {before} (a mean speed of {:.2} m/s)",
            limits.max_speed,
            left.max(0.0),
            if left > 0.0 {
                length / left
            } else {
                f64::INFINITY
            }
        ),
    })
}

/// The fence, the ceiling and, with `floor`, the ground margin, at each of `points`.
pub fn geofence(limits: &Limits, points: &[[f64; 3]], floor: bool) -> Option<Violation> {
    points.iter().find_map(|&p| outside(limits, p, floor))
}

/// Manipulation works below `max_z` (the simulator's PICK_UP_ITEM limit).
pub fn below(state: &State, max_z: f64) -> Option<Violation> {
    let z = state.position[2];
    (z >= max_z).then(|| Violation {
        constraint: Constraint::Geofence,
        needed: z,
        available: max_z,
        message: format!("at {z:.2} m the vehicle is too high to manipulate (below {max_z:.2} m)"),
    })
}

pub fn no_path(from: [f64; 3], to: [f64; 3]) -> Violation {
    Violation {
        constraint: Constraint::NoPath,
        needed: super::functions::distance(from, to),
        available: 0.0,
        message: format!(
            "AVOID_OBSTACLES finds no path from {} to {} keeping the radius and the clearance",
            show(from),
            show(to)
        ),
    }
}

fn outside(limits: &Limits, p: [f64; 3], floor: bool) -> Option<Violation> {
    let at = |needed: f64, available: f64, what: String| Violation {
        constraint: Constraint::Geofence,
        needed,
        available,
        message: format!("{} is {what}", show(p)),
    };
    let top = p[2] + limits.radius;
    if top > limits.max_altitude {
        let most = limits.max_altitude;
        let what =
            format!("too high: the body's top at {top:.2} m, the maximum altitude {most:.2} m");
        return Some(at(top, most, what));
    }
    if floor && p[2] < GROUND_MARGIN {
        return Some(at(
            p[2],
            GROUND_MARGIN,
            format!("below {GROUND_MARGIN:.2} m, the ground"),
        ));
    }
    let Geofence { x: xs, y: ys } = limits.geofence?;
    [(p[0], xs, "x"), (p[1], ys, "y")]
        .into_iter()
        .find_map(|(v, [lo, hi], axis)| {
            let bound = if v < lo { lo } else { hi };
            (v < lo || v > hi).then(|| {
                let what = format!("outside the fence: {axis} in [{lo:.2}, {hi:.2}]");
                at(v, bound, what)
            })
        })
}

/// A point in messages.
pub fn show(p: [f64; 3]) -> String {
    format!("({:.2}, {:.2}, {:.2})", p[0], p[1], p[2])
}
