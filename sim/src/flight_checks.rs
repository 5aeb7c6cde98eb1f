//! The feasibility checks in flight (issue 6, item 4): before a motion action starts, the
//! simulator's vehicle asks the same checker as the compiler (`feasibility::check`) with the
//! state it is in now and the obstacles present now, so that an obstacle that appeared makes a
//! straight leg through it infeasible. A refused action does not start: it fails with the
//! reason `infeasible` and a note naming the constraint and its numbers.
//!
//! The limits are the simulator's own vehicle (`Limits::of_world`); a real vehicle would use the
//! program's profile limits.

use crate::feasibility::{self, Constraint, Motion, State};
use crate::sim::Sim;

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

#[cfg(test)]
mod tests {
    use crate::Sim;
    use crate::binding::reason;
    use crate::test_world::room;
    use crate::world::{Obstacle, Shape, World};
    use nalgebra::{Point2, Vector2};
    use tml_compiler::compile::{Options, compile_source};
    use tml_compiler::profile::Profile;
    use tml_runtime::Verified;
    use tml_runtime::program::NONE;
    use tml_runtime::vm::{Machine, Status, StepResult, VmEvent};

    /// Take off, fly to (4, 4, 1), then straight to `to`; `events` may name ACTION_FAILURE.
    fn program(to: &str, events: &str) -> Verified {
        let xml = format!(
            r#"<mission name="m"><task name="a"><action name="TAKE_OFF"/></task>
            <task name="b"><action name="GO_TO_POINT"><argument name="coordinates" value="(4, 4, 1)"/></action></task>
            <task name="c"><action name="GO_TO_POINT"><argument name="coordinates" value="{to}"/></action></task>
            <event_handling>{events}</event_handling></mission>"#
        );
        let profile = Profile::builtin();
        let compiled = compile_source(&xml, &profile, &Default::default(), Options::default());
        let module = compiled.module.expect("compiles");
        tml_runtime::verify(tml_compiler::back::emit(&module, &profile, None)).expect("verifies")
    }

    const ON_INFEASIBLE: &str = r#"<event name="e"><condition parameter="ACTION_FAILURE" comparison="equal" value="infeasible"/><action name="LAND"/><termination mode="ABORT_MISSION"/></event>"#;

    /// Flies for at most 30 s: the statuses of the actions that ended, the sim.
    fn fly(world: &World, v: &Verified, checks: bool) -> (Vec<Status>, Sim) {
        let mut sim = Sim::new(world, v.program(), 0);
        sim.set_flight_checks(checks);
        let mut machine = Machine::new(v);
        let mut ends = Vec::new();
        while sim.ticks() < 30 * Sim::HZ && sim.fault().is_none() {
            let mut sink = |_: u64, e: VmEvent<'_>| {
                if let VmEvent::ActionEnd { status, .. } = e {
                    ends.push(status);
                }
            };
            if machine.step(&mut sim, &mut sink) != StepResult::Running {
                break;
            }
            sim.tick();
        }
        (ends, sim)
    }

    fn noted(sim: &mut Sim, text: &str) -> bool {
        sim.take_notes().any(|n| n.text.contains(text))
    }

    #[test]
    fn a_straight_leg_past_the_pole_is_refused_and_not_flown() {
        let v = program("(6, 4, 1)", ON_INFEASIBLE);
        let infeasible = reason(v.program(), "infeasible");
        assert_ne!(infeasible, NONE);
        let (ends, mut sim) = fly(&room(), &v, true);
        assert_eq!(
            ends[..3],
            [Status::Done, Status::Done, Status::Failed(infeasible)]
        );
        assert!(sim.fault().is_none(), "{:?}", sim.fault());
        assert!(sim.state().pos[0] < 4.1, "it never left for the leg");
        assert!(noted(
            &mut sim,
            "GO_TO_POINT fails: infeasible: c1 path clearance (needs 0.20, has -0.20)"
        ));
    }

    #[test]
    fn without_the_checks_the_same_leg_crashes() {
        let (_, sim) = fly(&room(), &program("(6, 4, 1)", ON_INFEASIBLE), false);
        assert!(sim.fault().is_some());
    }

    #[test]
    fn a_clear_leg_is_flown_and_one_that_appeared_is_seen() {
        let v = program("(4, 7, 1)", ON_INFEASIBLE);
        let (ends, sim) = fly(&room(), &v, true);
        assert_eq!(ends, [Status::Done; 3]);
        assert!(sim.fault().is_none());
        let mut w = room();
        w.obstacles.push(Obstacle {
            name: "crate".into(),
            shape: Shape::Box {
                center: Point2::new(4.0, 5.5),
                size: Vector2::new(0.4, 0.4),
            },
            height: 2.0,
            appears_at: Some(2.0),
        });
        let (ends, mut sim) = fly(&w, &v, true);
        assert_eq!(ends[2], Status::Failed(reason(v.program(), "infeasible")));
        assert!(noted(&mut sim, "obstacle crate"));
    }

    #[test]
    fn a_program_without_the_word_gets_no_reason() {
        let v = program("(6, 4, 1)", "");
        let (ends, sim) = fly(&room(), &v, true);
        assert_eq!(ends[2], Status::Failed(NONE));
        assert!(sim.fault().is_none());
    }
}
