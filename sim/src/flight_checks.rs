//! The feasibility checks in flight: before a motion action starts, the
//! simulator's vehicle asks the same checker as the compiler (`feasibility::check`) with the
//! state it is in now and the obstacles present now, so that an obstacle that appeared makes a
//! straight leg through it infeasible. A refused action does not start: it fails with the
//! reason `infeasible` and a note naming the constraint and its numbers.
//!
//! The limits are the simulator's own vehicle (`Limits::of_world`); a real vehicle would use the
//! program's profile limits.

use crate::sim::Sim;
use tml_vehicle::feasibility::{self, Constraint, Motion, State};

/// One motion to check and whether a translation among them is planned (AVOID_OBSTACLES).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Step {
    pub motion: Motion,
    pub planned: bool,
}

impl Sim {
    /// Whether requests are checked before they start (on unless switched off).
    pub fn flight_checks(&self) -> bool {
        self.flight_checks
    }

    /// Switches the checks in flight on or off (`tmlrt --sim --no-flight-checks`).
    pub fn set_flight_checks(&mut self, on: bool) {
        self.flight_checks = on;
    }

    /// Why `steps`, flown in turn from the state now, cannot be flown: every violation of the
    /// first infeasible step, or `None` when all are feasible or the checks are off.
    pub(crate) fn refusal(&self, steps: &[Step]) -> Option<String> {
        if !self.flight_checks {
            return None;
        }
        let mut state = self.check_state();
        for step in steps {
            state.avoid_obstacles = step.planned;
            match feasibility::check(
                &self.world,
                &self.present,
                &self.limits,
                &state,
                &step.motion,
            ) {
                Ok(p) => state = p.end,
                Err(violations) => return Some(describe(&violations)),
            }
        }
        None
    }

    /// The variables x_i as the vehicle knows them now: where it believes it is.
    fn check_state(&self) -> State {
        State {
            position: self.estimate().into(),
            battery: self.battery,
            airborne: self.mode.airborne(),
            time: self.time(),
            avoid_obstacles: self.skill_on(self.names.skills.avoid),
            active_skills: self.skills.iter().filter(|&&s| s).count() as u32,
            carrying: self.carrying.is_some(),
        }
    }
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
pub(crate) fn name(c: Constraint) -> &'static str {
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
