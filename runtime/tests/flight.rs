//! The flight loop: its hooks in the order they are documented, the two limits (S12's step limit,
//! the simulator's time limit), a vehicle's fault, an observer's error, and the scripted vehicle
//! with the trace writer.

mod vm_support;

use tml_runtime::flight::{self, Finish, Limit, Observer, Stepped, Stop, VehicleFault};
use tml_runtime::program::Outcome;
use tml_runtime::vm::{CallRef, Machine, ParamRef, Status, Vehicle, VmEvent};
use vm_support::*;

/// A vehicle whose actions take `steps` steps each, and that crashes at `crash`, if given.
struct Clock {
    step: u64,
    steps: u64,
    started: Option<u64>,
    crash: Option<u64>,
}

impl Clock {
    fn new(steps: u64) -> Clock {
        Clock {
            step: 0,
            steps,
            started: None,
            crash: None,
        }
    }
}

impl Vehicle for Clock {
    fn request(&mut self, _: CallRef<'_>) {
        self.started = Some(self.step);
    }
    fn cancel(&mut self) {
        self.started = None;
    }
    fn status(&mut self) -> Status {
        match self.started {
            Some(at) if self.step - at < self.steps => Status::Running,
            Some(_) | None => {
                self.started = None;
                Status::Done
            }
        }
    }
    fn set_skill(&mut self, _: u32, _: bool) {}
    fn parameter(&self, _: u32) -> Option<ParamRef<'_>> {
        None
    }
    fn position(&mut self) -> [f64; 3] {
        [0.0; 3]
    }

    fn behaviors(&self) -> &[tml_runtime::behavior::Behavior] {
        &tml_runtime::behavior::Behavior::ALL
    }
}

impl Stepped for Clock {
    fn step(&self) -> u64 {
        self.step
    }
    fn next_step(&mut self) {
        self.step += 1;
    }
    /// Ten steps a second.
    fn time(&self) -> f64 {
        self.step as f64 / 10.0
    }
    fn here(&self) -> [f64; 3] {
        [self.step as f64, 0.0, 0.0]
    }
    fn fault(&self) -> Option<Stop<'_>> {
        self.crash.filter(|&at| self.step >= at).map(|_| Stop {
            fault: VehicleFault::Collision,
            message: "hit the wall",
        })
    }
}

/// Every hook, as a line; `fail_at`: `stepped` fails at that step.
#[derive(Default)]
struct Log {
    lines: Vec<String>,
    fail_at: Option<u64>,
}

impl Observer<Clock> for Log {
    type Error = String;

    fn begin(&mut self, v: &mut Clock) -> Result<(), String> {
        self.lines.push(format!("begin {}", v.step()));
        Ok(())
    }
    fn event(&mut self, step: u64, event: VmEvent<'_>) {
        let what = match event {
            VmEvent::Request { call, .. } => format!("request {call}"),
            VmEvent::ActionEnd { call, .. } => format!("action_end {call}"),
            VmEvent::TaskEnter { state, .. } => format!("enter {state}"),
            VmEvent::TaskExit { state } => format!("exit {state}"),
            VmEvent::End { .. } => "vm end".to_string(),
            other => format!("{other:?}"),
        };
        self.lines.push(format!("  event {step} {what}"));
    }
    fn request(&mut self, call: CallRef<'_>) {
        self.lines.push(format!("  ask {}", call.call()));
    }
    fn cancel(&mut self) {
        self.lines.push("  cancel".to_string());
    }
    fn status(&mut self, _: &Clock, status: Status) {
        self.lines.push(format!("  status {status:?}"));
    }
    fn stepped(&mut self, v: &mut Clock) -> Result<(), String> {
        self.lines.push(format!("stepped {}", v.step()));
        match self.fail_at {
            Some(at) if at == v.step() => Err(format!("stopped at {at}")),
            Some(_) | None => Ok(()),
        }
    }
    fn end(&mut self, v: &mut Clock, finish: Finish) -> Result<(), String> {
        let why = v.fault().map_or("", |s| s.message);
        self.lines
            .push(format!("end {} {finish:?} {why}", v.step()));
        Ok(())
    }
}

fn two_legs() -> tml_runtime::Verified {
    build(&Mission {
        tasks: vec![leaf("a", Do::Go(1.0)), leaf("b", Do::Go(2.0))],
        ..Mission::default()
    })
}

#[test]
fn the_hooks_come_in_order() {
    let verified = two_legs();
    let mut machine = Machine::new(&verified);
    let mut vehicle = Clock::new(2);
    let mut log = Log::default();
    let finish = flight::fly(&mut machine, &mut vehicle, Limit::Steps(100), &mut log);
    assert_eq!(finish, Ok(Finish::Outcome(Outcome::Completed)));
    assert_eq!(
        log.lines,
        [
            "begin 0",
            "  event 0 enter 0",
            "  event 0 enter 1",
            "  event 0 request 0",
            "  ask 0",
            "stepped 0",
            "begin 1",
            "  status Running",
            "stepped 1",
            "begin 2",
            "  status Done",
            "  event 2 action_end 0",
            "  event 2 exit 1",
            "  event 2 enter 2",
            "  event 2 request 1",
            "  ask 1",
            "stepped 2",
            "begin 3",
            "  status Running",
            "stepped 3",
            "begin 4",
            "  status Done",
            "  event 4 action_end 1",
            "  event 4 exit 2",
            "  event 4 exit 0",
            "  event 4 vm end",
            "stepped 4",
            "end 4 Outcome(Completed) ",
        ]
    );
}

#[test]
fn the_step_limit_runs_steps_0_to_n_and_stops_at_n() {
    let verified = two_legs();
    let mut machine = Machine::new(&verified);
    let mut vehicle = Clock::new(u64::MAX);
    let mut log = Log::default();
    let finish = flight::fly(&mut machine, &mut vehicle, Limit::Steps(5), &mut log);
    assert_eq!(finish, Ok(Finish::StepLimit));
    assert_eq!(machine.step_index(), Some(5));
    assert_eq!(vehicle.step(), 5);
    assert_eq!(
        log.lines
            .iter()
            .filter(|l| l.starts_with("stepped"))
            .count(),
        6
    );
    assert_eq!(
        log.lines[log.lines.len() - 2..],
        ["stepped 5", "end 5 StepLimit "]
    );
}

#[test]
fn the_time_limit_stops_at_step_n_before_the_vm_steps() {
    let verified = two_legs();
    let mut machine = Machine::new(&verified);
    let mut vehicle = Clock::new(u64::MAX);
    let mut log = Log::default();
    let finish = flight::fly(&mut machine, &mut vehicle, Limit::Until(5), &mut log);
    assert_eq!(finish, Ok(Finish::TimeLimit));
    assert_eq!(machine.step_index(), Some(4));
    assert_eq!(vehicle.step(), 5);
    assert_eq!(
        log.lines[log.lines.len() - 3..],
        ["stepped 4", "begin 5", "end 5 TimeLimit "]
    );
}

#[test]
fn a_fault_ends_the_flight_before_the_vm_sees_the_step() {
    let verified = two_legs();
    let mut machine = Machine::new(&verified);
    let mut vehicle = Clock::new(u64::MAX);
    vehicle.crash = Some(3);
    let mut log = Log::default();
    let finish = flight::fly(&mut machine, &mut vehicle, Limit::Steps(100), &mut log);
    assert_eq!(finish, Ok(Finish::Vehicle(VehicleFault::Collision)));
    assert_eq!(machine.step_index(), Some(2));
    assert_eq!(
        log.lines[log.lines.len() - 3..],
        [
            "stepped 2",
            "begin 3",
            "end 3 Vehicle(Collision) hit the wall"
        ]
    );
}

#[test]
fn an_observers_error_stops_the_flight_at_once() {
    let verified = two_legs();
    let mut machine = Machine::new(&verified);
    let mut vehicle = Clock::new(u64::MAX);
    let mut log = Log {
        fail_at: Some(2),
        ..Log::default()
    };
    let finish = flight::fly(&mut machine, &mut vehicle, Limit::Steps(100), &mut log);
    assert_eq!(finish, Err("stopped at 2".to_string()));
    assert_eq!(vehicle.step(), 2);
    assert_eq!(log.lines.last().map(String::as_str), Some("stepped 2"));
}

#[test]
fn the_tracer_writes_a_line_per_event_and_the_end() {
    let verified = two_legs();
    let mut machine = Machine::new(&verified);
    let mut vehicle = Clock::new(u64::MAX);
    let mut tracer = tml_runtime::trace::Tracer::new(verified.program());
    let Ok(finish) = flight::fly(&mut machine, &mut vehicle, Limit::Until(3), &mut tracer);
    assert_eq!(finish, Finish::TimeLimit);
    let mut out = Vec::new();
    tracer.flush(&mut out).expect("into memory");
    let text = String::from_utf8(out).expect("UTF-8");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines,
        [
            r#"{"t":0.0,"step":0,"kind":"mission_start","task":null,"pos":[0.0,0.0,0.0]}"#,
            r#"{"t":0.0,"step":0,"kind":"task_enter","task":null,"run":1,"pos":[0.0,0.0,0.0]}"#,
            r#"{"t":0.0,"step":0,"kind":"task_enter","task":"state 1","run":1,"pos":[0.0,0.0,0.0]}"#,
            r#"{"t":0.0,"step":0,"kind":"action_start","task":"state 1","action":"GO","call":0,"args":{"x":1.0},"pos":[0.0,0.0,0.0]}"#,
            r#"{"t":0.3,"step":3,"kind":"mission_end","task":null,"status":"failed","fault":"time_limit","pos":[3.0,0.0,0.0]}"#,
        ]
    );
}
