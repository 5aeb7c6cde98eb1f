//! The simulator's feasibility checks in flight: a leg the model refuses is failed with the
//! reason `infeasible` before the vehicle moves, and flown when it is clear. Each constraint
//! refuses in a case of its own (`REFUSALS`).

mod support;

use nalgebra::{Point2, Vector2};
use std::convert::Infallible;
use support::flying::reason;
use tml_compiler::compile::{Options, compile_source};
use tml_compiler::profile::Profile;
use tml_runtime::Verified;
use tml_runtime::flight::{self, Limit, Observer};
use tml_runtime::program::NONE;
use tml_runtime::vm::{Machine, Status, VmEvent};
use tml_sim::{Sim, SimFaultKind};
use tml_vehicle::test_world::room;
use tml_vehicle::world::{Obstacle, Shape, World};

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
    let debug = tml_compiler::back::DebugInput {
        file: "test.xml",
        source: &xml,
    };
    tml_runtime::verify(tml_compiler::back::emit(&module, &profile, Some(&debug)))
        .expect("verifies")
}

const ON_INFEASIBLE: &str = r#"<event name="e"><condition parameter="ACTION_FAILURE" comparison="equal" value="infeasible"/><action name="LAND"/><termination mode="ABORT_MISSION"/></event>"#;

/// Flies for at most 30 s: the statuses of the actions that ended, the sim.
fn fly(world: &World, v: &Verified, checks: bool) -> (Vec<Status>, Sim) {
    let mut sim = Sim::new(world, v.program(), 0);
    sim.set_flight_checks(checks);
    let mut machine = Machine::new(v);
    let mut ends = Ends(Vec::new());
    let Ok(_) = flight::fly(
        &mut machine,
        &mut sim,
        Limit::Until(30 * Sim::HZ),
        &mut ends,
    );
    (ends.0, sim)
}

/// The statuses of the actions that ended, in order.
struct Ends(Vec<Status>);

impl Observer<Sim> for Ends {
    type Error = Infallible;

    fn event(&mut self, _: u64, e: VmEvent<'_>) {
        if let VmEvent::ActionEnd { status, .. } = e {
            self.0.push(status);
        }
    }
}

fn noted(sim: &mut Sim, text: &str) -> bool {
    sim.take_notes().any(|n| n.text.contains(text))
}

#[test]
fn a_straight_leg_past_the_pole_is_refused_and_not_flown() {
    let v = program("(6, 4, 1)", ON_INFEASIBLE);
    let infeasible = reason(&v, "infeasible");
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
    let fault = sim.fault().expect("a crash");
    assert_eq!(
        fault.kind,
        SimFaultKind::Collision {
            obstacle: Some("pole".into())
        },
        "{fault:?}"
    );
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
    assert_eq!(ends[2], Status::Failed(reason(&v, "infeasible")));
    assert!(noted(&mut sim, "obstacle crate"));
}

#[test]
fn a_program_without_the_word_gets_no_reason() {
    let v = program("(6, 4, 1)", "");
    let (ends, sim) = fly(&room(), &v, true);
    assert_eq!(ends[2], Status::Failed(NONE));
    assert!(sim.fault().is_none());
}

/// One refusal in flight: the world the simulator flies, the mission's actions, the action
/// refused (by its position) and the words of its note.
struct Refusal {
    name: &'static str,
    world: fn(&mut World),
    actions: &'static [&'static str],
    refused: usize,
    note: &'static str,
}

const TAKE_OFF: &str = r#"<action name="TAKE_OFF"/>"#;
const LAND: &str = r#"<action name="LAND"/>"#;

macro_rules! go {
    ($to:literal) => {
        concat!(
            r#"<action name="GO_TO_POINT"><argument name="coordinates" value=""#,
            $to,
            r#""/></action>"#
        )
    };
}

/// Every constraint the checks in flight refuse a request for, each in a world the compiler
/// did not see (so the program compiles, and only the flight knows).
const REFUSALS: &[Refusal] = &[
    Refusal {
        name: "battery",
        world: |w| w.battery.initial = 1.0,
        actions: &[TAKE_OFF, go!("(4, 11, 1)")],
        refused: 1,
        note: "GO_TO_POINT fails: infeasible: c2 battery",
    },
    Refusal {
        name: "geofence",
        world: |w| w.bounds.max.x = 7.0,
        actions: &[TAKE_OFF, go!("(6.8, 6, 1)")],
        refused: 1,
        note: "GO_TO_POINT fails: infeasible: geofence",
    },
    Refusal {
        name: "ceiling",
        world: |w| w.bounds.ceiling = 2.0,
        actions: &[TAKE_OFF, go!("(4, 6, 1.8)")],
        refused: 1,
        note: "GO_TO_POINT fails: infeasible: geofence",
    },
    Refusal {
        name: "speed (the action's timeout)",
        world: |w| w.vehicle.action_timeout = 4.0,
        actions: &[TAKE_OFF, go!("(4, 11, 1)")],
        refused: 1,
        note: "GO_TO_POINT fails: infeasible: c3 speed",
    },
    Refusal {
        name: "destination clearance",
        world: |_| {},
        actions: &[TAKE_OFF, go!("(4.5, 3.8, 1)")],
        refused: 1,
        note: "GO_TO_POINT fails: infeasible: c1 clearance",
    },
    Refusal {
        name: "no path",
        world: |w| {
            w.obstacles.push(Obstacle {
                name: "wall".into(),
                shape: Shape::Box {
                    center: Point2::new(4.5, 7.0),
                    size: Vector2::new(9.0, 0.4),
                },
                height: 3.0,
                appears_at: None,
            })
        },
        actions: &[
            TAKE_OFF,
            r#"<skill name="AVOID_OBSTACLES"/><action name="GO_TO_POINT"><argument name="coordinates" value="(4, 9, 1)"/></action>"#,
        ],
        refused: 1,
        note: "GO_TO_POINT fails: infeasible: no path",
    },
    Refusal {
        name: "take-off spot",
        world: |w| w.start.position.x = 4.6,
        actions: &[TAKE_OFF],
        refused: 0,
        note: "TAKE_OFF fails: infeasible: c1 clearance",
    },
    Refusal {
        name: "landing spot",
        world: |_| {},
        actions: &[TAKE_OFF, go!("(4, 4, 2)"), go!("(5, 3.8, 2)"), LAND],
        refused: 3,
        note: "LAND fails: infeasible: c1 clearance",
    },
];

#[test]
fn every_refusal_in_flight_fails_the_action_before_it_moves() {
    for case in REFUSALS {
        let mut world = room();
        (case.world)(&mut world);
        let v = support::flying::compile(&support::flying::mission(
            &support::flying::tasks(case.actions),
            "",
        ));
        let run = support::flying::fly(&world, &v, 0, 60.0);
        let statuses = run.statuses();
        let name = case.name;
        assert!(
            statuses[..case.refused].iter().all(|s| *s == Status::Done),
            "{name}: {statuses:?} {:?}",
            run.notes
        );
        assert!(
            matches!(statuses.get(case.refused), Some(Status::Failed(_))),
            "{name}: {statuses:?} {:?}",
            run.notes
        );
        let note = run
            .notes
            .iter()
            .find(|n| n.text.contains("fails"))
            .unwrap_or_else(|| panic!("{name}: no failure noted: {:?}", run.notes));
        assert!(note.text.starts_with(case.note), "{name}: {note:?}");
        assert!(run.fault.is_none(), "{name}: {:?}", run.fault);
        // Refused at the request: where it stood then, it still stands a tick later.
        let at = run
            .samples
            .iter()
            .position(|s| s.t >= note.t)
            .expect("a sample at the refusal");
        let (then, after) = (
            run.samples[at],
            run.samples[(at + 1).min(run.samples.len() - 1)],
        );
        let moved = (0..3)
            .map(|i| (after.pos[i] - then.pos[i]).abs())
            .fold(0.0, f64::max);
        assert!(moved < 0.02, "{name}: moved {moved} m at the refusal");
    }
}
