//! The checker against the simulator: legs flown in the default world and in a cluttered one,
//! each predicted from the state the simulator was really in when the action began. The
//! predicted time and drain must be at least what the simulator spends (`timing`'s margins).

use nalgebra::{Point2, Vector2};
use std::convert::Infallible;
use tml_compiler::compile::{Options, compile_source};
use tml_compiler::profile::Profile;
use tml_runtime::flight::{self, Finish, Limit, Observer};
use tml_runtime::vm::{Machine, VmEvent};
use tml_sim::Sim;
use tml_vehicle::feasibility::*;
use tml_vehicle::world::{Obstacle, Shape, World, default_world};

/// What the simulator was at when an action began and ended.
#[derive(Debug, Clone, Copy)]
struct Span {
    call: u32,
    start: (u64, f64, [f64; 3]),
    end: (u64, f64),
}

fn go(p: [f64; 3]) -> String {
    format!(
        r#"<action name="GO_TO_POINT"><argument name="coordinates" value="({}, {}, {})"/></action>"#,
        p[0], p[1], p[2]
    )
}

/// TAKE_OFF, the legs, LAND, in one task (with AVOID_OBSTACLES when `avoid`).
fn mission(legs: &[[f64; 3]], avoid: bool) -> String {
    let mut actions = vec![r#"<action name="TAKE_OFF"/>"#.to_string()];
    actions.extend(legs.iter().map(|&p| go(p)));
    actions.push(r#"<action name="LAND"/>"#.into());
    let tasks: String = actions
        .iter()
        .enumerate()
        .map(|(i, a)| format!(r#"<task name="t{i}">{a}</task>"#))
        .collect();
    let skill = if avoid {
        r#"<skill name="AVOID_OBSTACLES"/>"#
    } else {
        ""
    };
    format!(r#"<mission name="m"><task name="all">{skill}{tasks}</task></mission>"#)
}

/// Flies the mission; every action's span, in order.
fn fly(world: &World, xml: &str) -> Vec<Span> {
    let profile = Profile::builtin();
    let compiled = compile_source(xml, &profile, &Default::default(), Options::default());
    let module = compiled.module.expect("compiles");
    let program = tml_compiler::back::emit(&module, &profile, None);
    let verified = tml_runtime::verify(program).expect("verifies");
    let mut sim = Sim::new(world, verified.program(), 0);
    let mut machine = Machine::new(&verified);
    let mut spans = Spans::default();
    let limit = Limit::Until(2000 * Sim::HZ);
    let Ok(finish) = flight::fly(&mut machine, &mut sim, limit, &mut spans);
    assert!(
        matches!(finish, Finish::Outcome(_) | Finish::TimeLimit),
        "{finish:?}: {:?}",
        sim.fault()
    );
    spans.spans
}

/// Each action's span, from the state after the step that requested it to the state after the
/// step that saw it end.
#[derive(Default)]
struct Spans {
    spans: Vec<Span>,
    /// The step's requests and ends: (call, whether it begins).
    events: Vec<(u32, bool)>,
}

impl Observer<Sim> for Spans {
    type Error = Infallible;

    fn event(&mut self, _: u64, e: VmEvent<'_>) {
        match e {
            VmEvent::Request { call, .. } => self.events.push((call, true)),
            VmEvent::ActionEnd { call, .. } => self.events.push((call, false)),
            _ => {}
        }
    }

    fn stepped(&mut self, sim: &mut Sim) -> Result<(), Infallible> {
        let s = sim.state();
        for (call, begins) in self.events.drain(..) {
            if begins {
                let start = (sim.ticks(), s.battery, s.pos);
                self.spans.push(Span {
                    call,
                    start,
                    end: (0, 0.0),
                });
            } else if let Some(span) = self.spans.iter_mut().rev().find(|x| x.call == call) {
                span.end = (sim.ticks(), s.battery);
            }
        }
        Ok(())
    }
}

/// Predicts each action of the flight from its real start and compares.
fn agree(legs: &[[f64; 3]], avoid: bool) {
    agree_in(&default_world(), legs, avoid);
}

fn agree_in(world: &World, legs: &[[f64; 3]], avoid: bool) {
    let spans = fly(world, &mission(legs, avoid));
    let present = vec![true; world.obstacles.len()];
    let limits = Limits::of_world(world);
    assert_eq!(spans.len(), legs.len() + 2, "{spans:?}");
    let motions = std::iter::once(Motion::TakeOff)
        .chain(legs.iter().map(|&to| Motion::GoTo {
            to,
            arrive_by: None,
        }))
        .chain([Motion::Land]);
    for (span, motion) in spans.iter().zip(motions) {
        let (tick, battery, position) = span.start;
        let state = State {
            position,
            battery,
            airborne: !matches!(motion, Motion::TakeOff),
            time: tick as f64 / Sim::HZ as f64,
            avoid_obstacles: avoid,
            active_skills: u32::from(avoid),
            carrying: false,
        };
        let p = check(world, &present, &limits, &state, &motion)
            .unwrap_or_else(|v| panic!("{motion:?} from {state:?}: {v:#?}"));
        let seconds = (span.end.0 - tick) as f64 / Sim::HZ as f64;
        let drain = battery - span.end.1;
        assert!(
            p.seconds >= seconds,
            "{motion:?}: {seconds} s > {}",
            p.seconds
        );
        assert!(p.drain >= drain, "{motion:?}: {drain} % > {}", p.drain);
    }
}

#[test]
fn straight_legs_take_no_longer_and_drain_no_more_than_predicted() {
    agree(
        &[
            [4.0, 6.0, 1.0],
            [8.0, 12.0, 2.5],
            [1.0, 0.0, 1.0],
            [1.0, 0.4, 1.0],
            [1.0, 0.4, 0.4],
            [7.0, 0.4, 0.4],
        ],
        false,
    );
}

#[test]
fn planned_legs_take_no_longer_and_drain_no_more_than_predicted() {
    agree(
        &[
            [4.0, 4.0, 1.0],
            [6.0, 4.0, 1.0],
            [4.0, 3.6, 1.2],
            [5.0, 2.0, 1.0],
            [5.0, 6.0, 2.0],
        ],
        true,
    );
}

/// A room with columns and a wall, for planned legs with many corners.
fn cluttered() -> World {
    let mut w = default_world();
    let columns = [
        (2.0, 2.0, 0.4, 3.0),
        (6.5, 7.0, 0.6, 3.0),
        (3.0, 9.0, 0.3, 1.0),
        (7.0, 2.0, 0.5, 3.0),
        (4.5, 5.5, 0.3, 3.0),
    ];
    for (i, (x, y, radius, height)) in columns.into_iter().enumerate() {
        w.obstacles.push(Obstacle {
            name: format!("column {i}"),
            shape: Shape::Cylinder {
                center: Point2::new(x, y),
                radius,
            },
            height,
            appears_at: None,
        });
    }
    w.obstacles.push(Obstacle {
        name: "wall".into(),
        shape: Shape::Box {
            center: Point2::new(3.0, 6.0),
            size: Vector2::new(5.0, 0.2),
        },
        height: 3.0,
        appears_at: None,
    });
    w
}

/// Reproducible points in `[lo, hi]` per axis (a 64-bit LCG: the test needs no better).
fn points(seed: u64, lo: [f64; 3], hi: [f64; 3]) -> impl Iterator<Item = [f64; 3]> {
    let mut s = seed;
    let mut unit = move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    std::iter::repeat_with(move || std::array::from_fn(|k| lo[k] + (hi[k] - lo[k]) * unit()))
}

#[test]
fn random_straight_legs_clear_of_the_pole() {
    let w = default_world();
    let limits = Limits::of_world(&w);
    let mut legs: Vec<[f64; 3]> = Vec::new();
    for p in points(1, [0.5, -0.5, 0.3], [8.5, 12.5, 2.5]) {
        let from = legs.last().copied().unwrap_or([4.0, 4.0, 0.7]);
        if constraints::path_clearance(&w, &[true], &limits, &[from, p]).is_none() {
            legs.push(p);
        }
        if legs.len() == 25 {
            break;
        }
    }
    agree(&legs, false);
}

#[test]
fn random_planned_legs_in_a_cluttered_room() {
    let w = cluttered();
    let present = vec![true; w.obstacles.len()];
    let limits = Limits::of_world(&w);
    let legs: Vec<_> = points(2, [0.5, -0.5, 0.5], [8.5, 12.5, 2.5])
        .filter(|&p| constraints::clearance(&w, &present, &limits, p).is_none())
        .take(40)
        .collect();
    agree_in(&w, &legs, true);
}
