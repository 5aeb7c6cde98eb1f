//! The subsets of constraints by category of action (the profile's `category`): only the
//! motion's own subset is checked. Each function records the violations it finds and returns
//! the prediction, or `None` when there is nothing to predict (no trajectory).

use super::constraints::{self as c, Violation};
use super::functions::{length, trajectory};
use super::timing::{self, TICKS, TIME_FACTOR};
use super::{Limits, Prediction, State};
use crate::physics::PICK_MAX_ALTITUDE;
use crate::world::World;

/// Seconds a manipulation takes at most: centring over the item or bucket (within the
/// footprint), then the simulator's hold (1 s to pick up, 0.5 s to drop).
pub const MANIPULATION_SECONDS: f64 = 3.0;

/// The inputs every category reads.
pub(crate) struct Ask<'a> {
    pub world: &'a World,
    pub present: &'a [bool],
    pub limits: &'a Limits,
    pub state: &'a State,
}

type Found = Vec<Violation>;

/// Translation: airborne, the fence, c1 at the destination and along a straight leg, a
/// trajectory, c2 and c3.
pub(crate) fn translation(
    ask: &Ask<'_>,
    to: [f64; 3],
    arrive_by: Option<f64>,
    found: &mut Found,
) -> Option<Prediction> {
    let (limits, state) = (ask.limits, ask.state);
    found.extend(c::ground(state, true));
    found.extend(c::geofence(limits, &[to], true));
    found.extend(c::clearance(ask.world, ask.present, limits, to));
    let from = state.position;
    let avoid = state.avoid_obstacles;
    let Some(path) = trajectory(ask.world, ask.present, limits, from, to, avoid) else {
        found.push(c::no_path(from, to));
        return None;
    };
    if avoid {
        found.extend(c::geofence(limits, &path[1..], true));
    } else {
        found.extend(c::path_clearance(ask.world, ask.present, limits, &path));
    }
    let len = length(&path);
    let seconds = timing::leg_seconds(limits, &path);
    let drain = timing::drain(limits, state, true, len, seconds);
    found.extend(c::battery(limits, state, drain, len));
    found.extend(c::speed(limits, state, seconds, len, arrive_by));
    Some(predict(state, path, seconds, drain, to, true))
}

/// Take-off: on the ground, the ceiling, c1 for the column climbed (its lowest point, where it
/// is nearest any obstacle), c2.
pub(crate) fn take_off(ask: &Ask<'_>, found: &mut Found) -> Option<Prediction> {
    let (limits, state) = (ask.limits, ask.state);
    let from = state.position;
    let top = [from[0], from[1], from[2] + limits.takeoff_altitude];
    found.extend(c::ground(state, false));
    found.extend(c::geofence(limits, &[top], false));
    found.extend(c::clearance(ask.world, ask.present, limits, from));
    let seconds = timing::vertical_seconds(limits, limits.takeoff_altitude);
    let drain = timing::drain(limits, state, true, limits.takeoff_altitude, seconds);
    found.extend(c::battery(limits, state, drain, limits.takeoff_altitude));
    Some(predict(state, vec![from, top], seconds, drain, top, true))
}

/// Landing: airborne, c1 for the column descended (down to the ground point), c2.
pub(crate) fn land(ask: &Ask<'_>, found: &mut Found) -> Option<Prediction> {
    let (limits, state) = (ask.limits, ask.state);
    let from = state.position;
    let ground = [from[0], from[1], 0.0];
    found.extend(c::ground(state, true));
    found.extend(c::clearance(ask.world, ask.present, limits, ground));
    let (seconds, drain) = landing(limits, state);
    found.extend(c::battery(limits, state, drain, from[2].max(0.0)));
    Some(predict(
        state,
        vec![from, ground],
        seconds,
        drain,
        ground,
        false,
    ))
}

/// Rotation: airborne. Turning in place is not timed (the limits hold no yaw rate).
pub(crate) fn rotation(ask: &Ask<'_>, found: &mut Found) -> Option<Prediction> {
    let state = ask.state;
    found.extend(c::ground(state, true));
    let at = state.position;
    Some(predict(state, vec![at, at], 0.0, 0.0, at, state.airborne))
}

/// Hover: c2 over the seconds held (airborne or, for WAIT, on the ground).
pub(crate) fn hover(ask: &Ask<'_>, seconds: f64, found: &mut Found) -> Option<Prediction> {
    let state = ask.state;
    let seconds = seconds.max(0.0) + TICKS;
    hold(ask, seconds, state.airborne, found)
}

/// Manipulation: airborne, low enough, c2 over [`MANIPULATION_SECONDS`].
pub(crate) fn manipulation(ask: &Ask<'_>, found: &mut Found) -> Option<Prediction> {
    let state = ask.state;
    found.extend(c::ground(state, true));
    found.extend(c::below(state, PICK_MAX_ALTITUDE));
    hold(ask, MANIPULATION_SECONDS * TIME_FACTOR, true, found)
}

/// The seconds and drain of landing from where `state` is.
pub(crate) fn landing(limits: &Limits, state: &State) -> (f64, f64) {
    let dz = state.position[2].max(0.0);
    let seconds = timing::vertical_seconds(limits, -dz);
    (seconds, timing::drain(limits, state, true, dz, seconds))
}

fn hold(ask: &Ask<'_>, seconds: f64, airborne: bool, found: &mut Found) -> Option<Prediction> {
    let state = ask.state;
    let drain = timing::drain(ask.limits, state, airborne, 0.0, seconds);
    found.extend(c::battery(ask.limits, state, drain, 0.0));
    let at = state.position;
    Some(predict(
        state,
        vec![at, at],
        seconds,
        drain,
        at,
        state.airborne,
    ))
}

fn predict(
    state: &State,
    trajectory: Vec<[f64; 3]>,
    seconds: f64,
    drain: f64,
    end: [f64; 3],
    airborne: bool,
) -> Prediction {
    Prediction {
        end: State {
            position: end,
            battery: state.battery - drain,
            airborne,
            time: state.time + seconds,
            ..*state
        },
        length: length(&trajectory),
        trajectory,
        seconds,
        drain,
    }
}
