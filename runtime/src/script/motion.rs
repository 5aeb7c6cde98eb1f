//! The scripted vehicle's kinematics: what each behaviour does to the position and heading.
//! Bound once by behaviour and argument role (never by name); at a request the target is
//! computed from the arguments, and the vehicle moves to it linearly over the action's duration.
//! Headings are in degrees, counter-clockwise from the x axis; directions as
//! [`Direction::world`] turns them.

use crate::behavior::{Behavior, Direction, Role};
use crate::program::Action;
use crate::vm::{ArgRef, CallRef};

/// An action as the kinematics see it: its behaviour, each argument's role and, for a direction
/// argument, the direction of each of its words.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Bound {
    pub behavior: Behavior,
    roles: Vec<(Role, Vec<Option<Direction>>)>,
}

/// Binds an action of the vocabulary by its behaviour and its arguments' roles.
pub(super) fn bind(action: &Action) -> Bound {
    let roles = action
        .arguments
        .iter()
        .map(|a| {
            let words = match a.role {
                Role::Direction => a.values.iter().map(Direction::of).collect(),
                _ => Vec::new(),
            };
            (a.role, words)
        })
        .collect();
    Bound {
        behavior: action.behavior,
        roles,
    }
}

/// Where a request takes the vehicle: the position (None: it stays) and the heading (None: it
/// keeps it).
pub(super) fn target(
    bound: &Bound,
    call: &CallRef<'_>,
    here: [f64; 3],
    yaw: f64,
    take_off_altitude: f64,
) -> (Option<[f64; 3]>, Option<f64>) {
    let plus = |d: [f64; 3]| [here[0] + d[0], here[1] + d[1], here[2] + d[2]];
    let mut to = None;
    let mut turn = None;
    let (mut unit, mut distance) = (None, None);
    for (index, value) in call.arguments() {
        let Some((role, words)) = bound.roles.get(index as usize) else {
            continue;
        };
        match (bound.behavior, role, value) {
            (_, Role::Point, ArgRef::Point(p)) => to = Some(p),
            (_, Role::Point, ArgRef::Label { point, .. }) => to = point,
            (_, Role::Offset, ArgRef::Point(d)) => to = Some(plus(d)),
            (_, Role::Offset, ArgRef::Label { point, .. }) => to = point.map(plus),
            (_, Role::Direction, ArgRef::Enum(v)) => {
                unit = words.get(v as usize).copied().flatten();
            }
            (_, Role::Distance, ArgRef::Number(d)) => distance = Some(d),
            (_, Role::Heading, ArgRef::Number(a)) => turn = Some(a),
            (_, Role::Angle, ArgRef::Number(a)) => turn = Some(yaw + a),
            _ => {}
        }
    }
    match bound.behavior {
        Behavior::TakeOff => to = Some([here[0], here[1], take_off_altitude]),
        Behavior::Land => to = Some([here[0], here[1], 0.0]),
        Behavior::MoveForwards => unit = Some(Direction::Forward),
        Behavior::Stabilize
        | Behavior::Hover
        | Behavior::GoToPoint
        | Behavior::Move
        | Behavior::Turn
        | Behavior::Flip
        | Behavior::FlyThroughFrame
        | Behavior::Explore
        | Behavior::PickUp
        | Behavior::Drop
        | Behavior::Memorize => {}
    }
    if let (Some(u), Some(d)) = (unit, distance) {
        let u = u.world(yaw);
        to = Some(plus([u[0] * d, u[1] * d, u[2] * d]));
    }
    (to, turn.map(|a| a.rem_euclid(360.0)))
}

/// The point `fraction` (0 to 1) of the way from `a` to `b`.
pub(super) fn between(a: [f64; 3], b: [f64; 3], fraction: f64) -> [f64; 3] {
    if fraction >= 1.0 {
        return b;
    }
    let f = fraction.max(0.0);
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
    ]
}
