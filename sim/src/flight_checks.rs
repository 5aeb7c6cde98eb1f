//! The feasibility checks in flight: before a motion action starts, the vehicle asks the same
//! checker as the compiler (`feasibility::check`) with the state it is in now and the obstacles
//! present now, so that an obstacle that appeared makes a straight leg through it infeasible. A
//! refused action does not start: it fails with the reason `infeasible` and a note naming the
//! constraint and its numbers.
//!
//! The limits are the simulator's own vehicle (`Limits::of_world`); a real vehicle would use the
//! program's profile limits.

use tml_vehicle::feasibility::{self, Constraint, Limits, Motion, State};
use tml_vehicle::world::World;

/// One motion to check and whether a translation among them is planned (AVOID_OBSTACLES).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MotionCheck {
    pub motion: Motion,
    pub planned: bool,
}

/// Why `steps`, flown in turn from `from` among the obstacles `present`, cannot be flown: every
/// violation of the first infeasible step, or `None` when all are feasible.
pub(crate) fn refusal(
    world: &World,
    present: &[bool],
    limits: &Limits,
    from: State,
    steps: &[MotionCheck],
) -> Option<String> {
    let mut state = from;
    for step in steps {
        state.avoid_obstacles = step.planned;
        match feasibility::check(world, present, limits, &state, &step.motion) {
            Ok(p) => state = p.end,
            Err(violations) => return Some(describe(&violations)),
        }
    }
    None
}

/// `infeasible: ` and each violation: the constraint, then its sentence with the numbers.
fn describe(violations: &[feasibility::Violation]) -> String {
    let each: Vec<String> = violations
        .iter()
        .map(|v| format!("{} ({}): {}", name(v.constraint), numbers(v), v.message))
        .collect();
    format!("infeasible: {}", each.join("; "))
}

fn numbers(v: &feasibility::Violation) -> String {
    format!("needs {:.2}, has {:.2}", v.needed, v.available)
}

/// The constraint's name in notes (docs/feasibility.md).
fn name(c: Constraint) -> &'static str {
    match c {
        Constraint::Clearance => "c1 clearance",
        Constraint::PathClearance => "c1 path clearance",
        Constraint::Battery => "c2 battery",
        Constraint::Speed => "c3 speed",
        Constraint::Geofence => "geofence",
        Constraint::NoPath => "no path",
        Constraint::Ground => "ground",
    }
}
