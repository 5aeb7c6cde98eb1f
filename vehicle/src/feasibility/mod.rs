//! Physical feasibility, the paper's section 3: can the vehicle fly this action from this state
//! in this world? A constraint model of variables ([`State`]), parameters ([`Limits`]),
//! functions (Table 2, in [`functions`]) and constraints c_i ([`Constraint`]) grouped by the
//! action's category ([`Motion`]); only the motion's own category is checked.
//!
//! The compiler (before the mission flies) and the runtime (before each motion, in flight) ask
//! the same [`check`]. Its predictions err on the safe side of the simulator: never less time
//! or battery than it spends (`timing` says where the margins are). `docs/feasibility.md`
//! describes the model.

mod categories;
pub mod constraints;
pub mod functions;
mod limits;
pub mod timing;

#[cfg(test)]
mod tests;

pub use categories::MANIPULATION_SECONDS;
pub use constraints::{Constraint, GROUND_MARGIN, Violation};
pub use functions::{distance, distance_battery, distance_obstacle, length, speed, trajectory};
pub use limits::{Geofence, Limits, State};

use crate::world::World;
use categories::Ask;

/// What an action asks of the vehicle, by category (the profile's `category` of the action).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    TakeOff,
    Land,
    /// Translation to `to`, planned to arrive by `arrive_by` (s from the mission's start).
    GoTo {
        to: [f64; 3],
        arrive_by: Option<f64>,
    },
    Rotate,
    Hover {
        seconds: f64,
    },
    Manipulate,
}

/// What a feasible action is predicted to do: the state after it, the trajectory, its length
/// (m), its time (s) and its drain (%), each at least what the simulator spends.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    pub end: State,
    pub trajectory: Vec<[f64; 3]>,
    pub length: f64,
    pub seconds: f64,
    pub drain: f64,
}

/// Checks `motion` from `state`: the prediction when every constraint of its category holds,
/// else every violation found, in a fixed order.
pub fn check(
    world: &World,
    present: &[bool],
    limits: &Limits,
    state: &State,
    motion: &Motion,
) -> Result<Prediction, Vec<Violation>> {
    let ask = Ask {
        world,
        present,
        limits,
        state,
    };
    let mut found = Vec::new();
    let prediction = match *motion {
        Motion::TakeOff => categories::take_off(&ask, &mut found),
        Motion::Land => categories::land(&ask, &mut found),
        Motion::GoTo { to, arrive_by } => categories::translation(&ask, to, arrive_by, &mut found),
        Motion::Rotate => categories::rotation(&ask, &mut found),
        Motion::Hover { seconds } => categories::hover(&ask, seconds, &mut found),
        Motion::Manipulate => categories::manipulation(&ask, &mut found),
    };
    match prediction {
        Some(p) if found.is_empty() => Ok(p),
        _ => Err(found),
    }
}

/// "Can it still return and land": the drain of flying from `state` to `home` (planned when
/// `state.avoid_obstacles`) and landing there; `None` when there is no way; 0 on the ground.
pub fn return_drain(
    world: &World,
    present: &[bool],
    limits: &Limits,
    state: &State,
    home: [f64; 3],
) -> Option<f64> {
    if !state.airborne {
        return Some(0.0);
    }
    let path = trajectory(
        world,
        present,
        limits,
        state.position,
        home,
        state.avoid_obstacles,
    )?;
    let len = length(&path);
    let seconds = timing::leg_seconds(limits, &path);
    let fly = timing::drain(limits, state, true, len, seconds);
    let at_home = State {
        position: home,
        ..*state
    };
    Some(fly + categories::landing(limits, &at_home).1)
}
