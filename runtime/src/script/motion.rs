//! The scripted vehicle's kinematics: what each action of the built-in vocabulary does to the
//! position and heading. Bound once by name (actions and their arguments); at a request the
//! target is computed from the arguments, and the vehicle moves to it linearly over the action's
//! duration. Headings are in degrees, counter-clockwise from the x axis; `forward` is along the
//! heading, `left` 90° counter-clockwise from it, `up` is +z.

use crate::program::{Action, ArgumentDef};
use crate::vm::{ArgRef, CallRef};

/// What an action does to the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    Still,
    TakeOff,
    Land,
    /// GO_TO_POINT: `coordinates` absolute (or a label), `relative coordinates` relative.
    GoTo,
    /// MOVE: `coordinates` relative, or `direction` and `distance`.
    Move,
    /// MOVE_FORWARDS: `distance` along the heading.
    Forwards,
    /// ROTATE_YAW: `orientation angle` absolute, `rotation angle` relative.
    Rotate,
}

/// What one argument means to the kinematics.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Role {
    Other,
    Absolute,
    Relative,
    /// By enumeration word: the unit direction in the vehicle's frame.
    Direction(Vec<Option<[f64; 3]>>),
    Distance,
    Orientation,
    Rotation,
}

const KINDS: [(&str, Kind); 6] = [
    ("TAKE_OFF", Kind::TakeOff),
    ("LAND", Kind::Land),
    ("GO_TO_POINT", Kind::GoTo),
    ("MOVE", Kind::Move),
    ("MOVE_FORWARDS", Kind::Forwards),
    ("ROTATE_YAW", Kind::Rotate),
];

const DIRECTIONS: [(&str, [f64; 3]); 6] = [
    ("forward", [1.0, 0.0, 0.0]),
    ("backward", [-1.0, 0.0, 0.0]),
    ("left", [0.0, 1.0, 0.0]),
    ("right", [0.0, -1.0, 0.0]),
    ("up", [0.0, 0.0, 1.0]),
    ("down", [0.0, 0.0, -1.0]),
];

/// Binds an action of the vocabulary by its name and its arguments' names.
pub(super) fn bind(action: &Action) -> (Kind, Vec<Role>) {
    let kind = KINDS
        .iter()
        .find(|(name, _)| action.name.is(name))
        .map_or(Kind::Still, |&(_, kind)| kind);
    let roles = action.arguments.iter().map(|a| role(kind, a)).collect();
    (kind, roles)
}

fn role(kind: Kind, argument: &ArgumentDef) -> Role {
    let named = |name: &str| argument.name.is(name);
    match kind {
        Kind::GoTo if named("coordinates") => Role::Absolute,
        Kind::GoTo if named("relative coordinates") => Role::Relative,
        Kind::Move if named("coordinates") => Role::Relative,
        Kind::Move if named("direction") => Role::Direction(
            argument
                .values
                .iter()
                .map(|w| DIRECTIONS.iter().find(|(d, _)| w.is(d)).map(|&(_, v)| v))
                .collect(),
        ),
        Kind::Move | Kind::Forwards if named("distance") => Role::Distance,
        Kind::Rotate if named("orientation angle") => Role::Orientation,
        Kind::Rotate if named("rotation angle") => Role::Rotation,
        _ => Role::Other,
    }
}

/// Where a request takes the vehicle: the position (None: it stays) and the heading (None: it
/// keeps it).
pub(super) fn target(
    kind: Kind,
    roles: &[Role],
    call: &CallRef<'_>,
    here: [f64; 3],
    yaw: f64,
    take_off_altitude: f64,
) -> (Option<[f64; 3]>, Option<f64>) {
    let heading = |v: [f64; 3]| {
        let (s, c) = yaw.to_radians().sin_cos();
        [v[0] * c - v[1] * s, v[0] * s + v[1] * c, v[2]]
    };
    let plus = |d: [f64; 3]| [here[0] + d[0], here[1] + d[1], here[2] + d[2]];
    let mut to = None;
    let mut turn = None;
    let (mut unit, mut distance) = (None, None);
    for (index, value) in call.arguments() {
        let role = roles.get(index as usize).unwrap_or(&Role::Other);
        match (role, value) {
            (Role::Absolute, ArgRef::Point(p)) => to = Some(p),
            (Role::Absolute, ArgRef::Label { point, .. }) => to = point,
            (Role::Relative, ArgRef::Point(d)) => to = Some(plus(d)),
            (Role::Relative, ArgRef::Label { point, .. }) => to = point.map(plus),
            (Role::Direction(units), ArgRef::Enum(v)) => {
                unit = units.get(v as usize).copied().flatten();
            }
            (Role::Distance, ArgRef::Number(d)) => distance = Some(d),
            (Role::Orientation, ArgRef::Number(a)) => turn = Some(a),
            (Role::Rotation, ArgRef::Number(a)) => turn = Some(yaw + a),
            _ => {}
        }
    }
    match kind {
        Kind::TakeOff => to = Some([here[0], here[1], take_off_altitude]),
        Kind::Land => to = Some([here[0], here[1], 0.0]),
        Kind::Forwards => unit = Some([1.0, 0.0, 0.0]),
        _ => {}
    }
    if let (Some(u), Some(d)) = (unit, distance) {
        let u = heading(u);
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
