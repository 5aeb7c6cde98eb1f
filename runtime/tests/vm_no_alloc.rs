//! After `Machine::new`, flying allocates nothing: a counting global allocator, armed on this
//! thread only while `flight::fly` runs, counts zero allocations over runs that go through every kind of
//! move (repeats and S3's shortcut, guards, skills, handlers that preempt and memorize, pending
//! edges, each termination, failures, the end).

mod vm_support;

use std::convert::Infallible;
use tml_runtime::flight::{self, Limit, Observer, Stepped};
use tml_runtime::program::{Comparison, Outcome};
use tml_runtime::vm::{CallRef, Machine, ParamRef, Status, Vehicle, VmEvent};
use tml_test_support::counting;
use vm_support::*;

#[global_allocator]
static ALLOCATOR: counting::Counting = counting::Counting;

/// A vehicle that allocates nothing: a fixed cycle of statuses and battery values.
struct Quiet {
    step: usize,
    statuses: &'static [Status],
    battery: [f64; 5],
    markers: [f64; 2],
    requests: u64,
}

impl Vehicle for Quiet {
    fn request(&mut self, call: CallRef<'_>) {
        self.requests += call.arguments().count() as u64;
    }
    fn cancel(&mut self) {}
    fn status(&mut self) -> Status {
        self.statuses[self.step % self.statuses.len()]
    }
    fn set_skill(&mut self, _: u32, _: bool) {}
    fn parameter(&self, parameter: u32) -> Option<ParamRef<'_>> {
        match parameter {
            BATTERY => Some(ParamRef::Number(
                self.battery[self.step % self.battery.len()],
            )),
            SEEN => Some(ParamRef::Bool(self.step.is_multiple_of(3))),
            MARKERS => Some(ParamRef::Set(&self.markers[..self.step % 3])),
            _ => None,
        }
    }
    fn position(&mut self) -> [f64; 3] {
        [self.step as f64, 0.0, 1.0]
    }

    fn behaviors(&self) -> &[tml_runtime::behavior::Behavior] {
        &tml_runtime::behavior::Behavior::ALL
    }
}

impl Stepped for Quiet {
    fn step(&self) -> u64 {
        self.step as u64
    }
    fn next_step(&mut self) {
        self.step += 1;
    }
    /// One step a second.
    fn time(&self) -> f64 {
        self.step as f64
    }
    fn here(&self) -> [f64; 3] {
        [self.step as f64, 0.0, 1.0]
    }
}

/// Counts the steps and the events.
struct Count {
    steps: u64,
    events: u64,
}

impl Observer<Quiet> for Count {
    type Error = Infallible;

    fn begin(&mut self, _: &mut Quiet) -> Result<(), Infallible> {
        self.steps += 1;
        Ok(())
    }

    fn event(&mut self, _: u64, _: VmEvent<'_>) {
        self.events += 1;
    }
}

fn mission(then: Then) -> Mission {
    Mission {
        skills: vec![1],
        tasks: vec![
            leaf("m", Do::Mem(0)),
            group(
                "g",
                vec![
                    leaf("g1", Do::Go(1.0)).skills(&[0]).repeat(2),
                    leaf("g2", Do::Fly(0)).guard(vec![If::Battery(Comparison::Greater, 30.0)]),
                    group("skip", vec![leaf("never", Do::Go(5.0))])
                        .guard(vec![If::Const(false)])
                        .repeat(1_000_000),
                ],
            )
            .repeat(1_000),
            leaf("z", Do::Go(2.0)).guard(vec![If::Known(0, true)]),
        ],
        events: vec![
            on(
                "g",
                vec![If::Battery(Comparison::Less, 20.0)],
                vec![Do::Mem(1), Do::Go(9.0), Do::Fly(1)],
                then,
            ),
            on("", vec![If::Outcome(false)], vec![], Then::Continue),
            on(
                "g1",
                vec![If::Seen(true), If::Markers(Comparison::Includes, 0.0)],
                vec![Do::Go(3.0)],
                Then::Next,
            ),
            on("", vec![If::Failure(TIMEOUT)], vec![], Then::Jump("g2")),
        ],
        labels: 2,
    }
}

#[test]
fn steps_allocate_nothing() {
    // The counter works.
    counting::arm();
    let boxed = std::hint::black_box(Box::new(1u8));
    counting::disarm();
    drop(boxed);
    assert_eq!(counting::take(), 1);

    let terminations = [
        Then::Next,
        Then::Continue,
        Then::Repeat(""),
        Then::Repeat("g"),
        Then::Abort(""),
        Then::Abort("g"),
        Then::Jump("m"),
        Then::Jump("g1"),
        Then::End(Outcome::Aborted),
    ];
    let mut count = Count {
        steps: 0,
        events: 0,
    };
    const CALM: [Status; 5] = [
        Status::Running,
        Status::Done,
        Status::Running,
        Status::Done,
        Status::Done,
    ];
    const FAILING: [Status; 7] = [
        Status::Running,
        Status::Done,
        Status::Running,
        Status::Failed(TIMEOUT),
        Status::Done,
        Status::Failed(u32::MAX),
        Status::Done,
    ];
    for (then, statuses) in terminations
        .iter()
        .flat_map(|t| [(*t, &CALM[..]), (*t, &FAILING[..])])
    {
        let verified = build(&mission(then));
        let mut machine = Machine::new(&verified);
        let mut vehicle = Quiet {
            step: 0,
            statuses,
            battery: [90.0, 50.0, 15.0, 10.0, 40.0],
            markers: [0.0, 1.0],
            requests: 0,
        };
        counting::arm();
        let Ok(_) = flight::fly(&mut machine, &mut vehicle, Limit::Steps(2_999), &mut count);
        counting::disarm();
    }
    let Count { steps, events } = count;
    assert_eq!(counting::count(), 0, "allocations in {steps} steps");
    eprintln!("{steps} steps, {events} events, no allocation");
    assert!(
        steps > 10_000 && events > 10_000,
        "{steps} steps, {events} events"
    );
}
