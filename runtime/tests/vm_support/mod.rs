//! Hand-built programs for the VM's tests: a [`Mission`] description (tasks by name, events,
//! conditions) built into a verified `Program` over a small fixed vocabulary, a scripted
//! [`Vehicle`] that logs what it is asked, and a sink that renders each event as one line.

#![allow(dead_code)]

use std::convert::Infallible;
use std::fmt::Write;
use tml_runtime::behavior::{Behavior, Role};
use tml_runtime::flight::{self, Finish, Limit, Observer, Stepped};
use tml_runtime::program::{
    Action, ArgValue, Argument, ArgumentDef, Call, Comparison, Condition, Effect, Event, NONE,
    Outcome, ParamType, Parameter, Program, Range, Source, State, StateKind, Termination, Value,
    Vocabulary,
};
use tml_runtime::vm::{ArgRef, By, CallRef, End, Machine, ParamRef, Status, Vehicle, VmEvent};
use tml_runtime::{Verified, verify};

/// Actions: GO (commands, a number argument `x`), MEM (memorizes into a label, does not command),
/// FLY (commands, a label argument it reads).
pub const GO: u32 = 0;
pub const MEM: u32 = 1;
pub const FLY: u32 = 2;
/// Parameters.
pub const BATTERY: u32 = 0;
/// A yes/no fed by skill 0.
pub const SEEN: u32 = 1;
pub const OUTCOME: u32 = 2;
pub const FAILURE: u32 = 3;
pub const MARKERS: u32 = 4;
pub const TIMEOUT: u32 = 0;
pub const GENERAL: u32 = 1;

#[derive(Debug, Clone, Copy)]
pub enum Do {
    Go(f64),
    Mem(u32),
    Fly(u32),
}

#[derive(Debug, Clone)]
pub enum If {
    Battery(Comparison, f64),
    Seen(bool),
    Outcome(bool),
    Failure(u32),
    Markers(Comparison, f64),
    Known(u32, bool),
    In(&'static str, bool),
    Const(bool),
}

#[derive(Debug, Clone)]
pub struct Task {
    pub name: &'static str,
    pub repeat: u32,
    pub guard: Vec<If>,
    pub skills: Vec<u32>,
    pub body: Body,
}

#[derive(Debug, Clone)]
pub enum Body {
    Leaf(Do),
    Tasks(Vec<Task>),
}

pub fn leaf(name: &'static str, action: Do) -> Task {
    Task {
        name,
        repeat: 1,
        guard: Vec::new(),
        skills: Vec::new(),
        body: Body::Leaf(action),
    }
}

pub fn group(name: &'static str, children: Vec<Task>) -> Task {
    Task {
        name,
        repeat: 1,
        guard: Vec::new(),
        skills: Vec::new(),
        body: Body::Tasks(children),
    }
}

impl Task {
    pub fn repeat(mut self, n: u32) -> Task {
        self.repeat = n;
        self
    }
    pub fn guard(mut self, conditions: Vec<If>) -> Task {
        self.guard = conditions;
        self
    }
    pub fn skills(mut self, skills: &[u32]) -> Task {
        self.skills = skills.to_vec();
        self
    }
}

#[derive(Debug, Clone, Copy)]
pub enum Then {
    Next,
    Continue,
    /// A task, or `""` for the interrupted leaf.
    Repeat(&'static str),
    Abort(&'static str),
    Jump(&'static str),
    End(Outcome),
}

#[derive(Debug, Clone)]
pub struct On {
    /// A task, or `""` for the root.
    pub scope: &'static str,
    pub guard: Vec<If>,
    pub body: Vec<Do>,
    pub then: Then,
}

pub fn on(scope: &'static str, guard: Vec<If>, body: Vec<Do>, then: Then) -> On {
    On {
        scope,
        guard,
        body,
        then,
    }
}

#[derive(Debug, Clone, Default)]
pub struct Mission {
    pub skills: Vec<u32>,
    pub tasks: Vec<Task>,
    pub events: Vec<On>,
    pub labels: u32,
}

fn vocabulary() -> Vocabulary {
    let arg = |name: &str, writes_label| ArgumentDef {
        name: name.into(),
        writes_label,
        role: Role::Other,
        values: Vec::new(),
    };
    let action = |name: &str, commands_vehicle, arguments| Action {
        name: name.into(),
        // The behaviour matters here only for whether the action commands the vehicle.
        behavior: if commands_vehicle {
            Behavior::Stabilize
        } else {
            Behavior::Memorize
        },
        arguments,
    };
    let parameter = |name: &str, ty, source, skill, values: &[&str]| Parameter {
        name: name.into(),
        ty,
        source,
        skill,
        values: values.iter().map(|&v| v.into()).collect(),
    };
    Vocabulary {
        actions: vec![
            action("GO", true, vec![arg("x", false)]),
            action("MEM", false, vec![arg("label", true)]),
            action("FLY", true, vec![arg("to", false)]),
        ],
        skills: vec!["S0".into(), "S1".into()],
        parameters: vec![
            parameter("battery", ParamType::Number, Source::Vehicle, NONE, &[]),
            parameter("seen", ParamType::Bool, Source::Vehicle, 0, &[]),
            parameter(
                "outcome",
                ParamType::Enum,
                Source::ActionOutcome,
                NONE,
                &["success", "failure"],
            ),
            parameter(
                "failure",
                ParamType::Enum,
                Source::ActionFailure,
                NONE,
                &["timeout", "general"],
            ),
            parameter("markers", ParamType::Set, Source::Vehicle, NONE, &[]),
        ],
    }
}

/// Builds the program: state 0 the root, then the tasks depth-first (task `i` is the `i`-th in
/// that order); verified.
pub fn build(mission: &Mission) -> Verified {
    let mut b = Builder {
        p: Program {
            vocabulary: vocabulary(),
            labels: mission.labels,
            ..Program::default()
        },
        names: vec![""],
        pending: Vec::new(),
    };
    let root = Task {
        name: "",
        repeat: 1,
        guard: Vec::new(),
        skills: mission.skills.clone(),
        body: Body::Tasks(mission.tasks.clone()),
    };
    // Number the states depth-first first, so that conditions can name any of them.
    let mut order = Vec::new();
    number(&root, &mut order);
    b.names = order;
    b.state(&root, NONE, NONE);
    for (s, guard) in std::mem::take(&mut b.pending) {
        b.p.states[s].guard = b.guard(&guard);
    }
    for e in &mission.events {
        let guard = b.guard(&e.guard);
        let start = b.p.body_calls.len();
        for d in &e.body {
            let call = b.call(*d);
            b.p.body_calls.push(call);
        }
        let target = |name: &str| if name.is_empty() { NONE } else { b.find(name) };
        let termination = match e.then {
            Then::Next => Termination::Next,
            Then::Continue => Termination::Continue,
            Then::Repeat(t) => Termination::Repeat(target(t)),
            Then::Abort(t) => Termination::Abort(target(t)),
            Then::Jump(t) => Termination::Jump(b.find(t)),
            Then::End(o) => Termination::End(o),
        };
        let scope = b.find(e.scope);
        b.p.events.push(Event {
            scope,
            guard,
            body: Range::new(start, e.body.len()),
            termination,
        });
    }
    verify(b.p).unwrap_or_else(|e| panic!("the test program is invalid: {e}"))
}

fn number(task: &Task, order: &mut Vec<&'static str>) {
    order.push(task.name);
    if let Body::Tasks(children) = &task.body {
        for c in children {
            number(c, order);
        }
    }
}

struct Builder {
    p: Program,
    names: Vec<&'static str>,
    /// Guards are built after every state is numbered.
    pending: Vec<(usize, Vec<If>)>,
}

impl Builder {
    fn find(&self, name: &str) -> u32 {
        self.names
            .iter()
            .position(|n| *n == name)
            .unwrap_or_else(|| panic!("no task `{name}`")) as u32
    }

    fn state(&mut self, task: &Task, parent: u32, next: u32) -> u32 {
        let s = self.p.states.len();
        let entry_start = self.p.effects.len();
        self.p
            .effects
            .extend(task.skills.iter().map(|&k| Effect::SkillOn(k)));
        let exit_start = self.p.effects.len();
        self.p
            .effects
            .extend(task.skills.iter().rev().map(|&k| Effect::SkillOff(k)));
        let n = task.skills.len();
        self.p.states.push(State {
            parent,
            kind: StateKind::Leaf(0),
            next,
            repeat: task.repeat,
            guard: Range::EMPTY,
            entry: Range::new(entry_start, n),
            exit: Range::new(exit_start, n),
        });
        self.pending.push((s, task.guard.clone()));
        let kind = match &task.body {
            Body::Leaf(d) => StateKind::Leaf(self.call(*d)),
            Body::Tasks(children) => {
                // Children's indices follow depth-first: compute them by numbering.
                let mut ids = Vec::new();
                let mut at = s + 1;
                for c in children {
                    ids.push(at as u32);
                    let mut sub = Vec::new();
                    number(c, &mut sub);
                    at += sub.len();
                }
                let start = self.p.children.len();
                self.p.children.extend(&ids);
                for (i, c) in children.iter().enumerate() {
                    let next = ids.get(i + 1).copied().unwrap_or(NONE);
                    self.state(c, s as u32, next);
                }
                StateKind::Compound(Range::new(start, ids.len()))
            }
        };
        self.p.states[s].kind = kind;
        s as u32
    }

    fn call(&mut self, d: Do) -> u32 {
        let (action, value) = match d {
            Do::Go(x) => {
                self.p.numbers.push(x);
                (GO, ArgValue::Number(self.p.numbers.len() as u32 - 1))
            }
            Do::Mem(l) => (MEM, ArgValue::Label(l)),
            Do::Fly(l) => (FLY, ArgValue::Label(l)),
        };
        self.p.arguments.push(Argument { index: 0, value });
        self.p.calls.push(Call {
            action,
            arguments: Range::new(self.p.arguments.len() - 1, 1),
        });
        self.p.calls.len() as u32 - 1
    }

    fn guard(&mut self, conditions: &[If]) -> Range {
        let start = self.p.guards.len();
        for c in conditions {
            let mut number = |x: f64| {
                self.p.numbers.push(x);
                Value::Number(self.p.numbers.len() as u32 - 1)
            };
            let compare = |parameter, comparison, value| Condition::Compare {
                parameter,
                comparison,
                value,
            };
            let condition = match *c {
                If::Battery(cmp, x) => compare(BATTERY, cmp, number(x)),
                If::Markers(cmp, x) => compare(MARKERS, cmp, number(x)),
                If::Seen(b) => compare(SEEN, Comparison::Equal, Value::Bool(b)),
                If::Outcome(success) => compare(
                    OUTCOME,
                    Comparison::Equal,
                    Value::Enum(if success { 0 } else { 1 }),
                ),
                If::Failure(reason) => compare(FAILURE, Comparison::Equal, Value::Enum(reason)),
                If::Known(label, known) => Condition::Known { label, known },
                If::In(name, negated) => Condition::InState {
                    state: self.find(name),
                    negated,
                },
                If::Const(b) => Condition::Const(b),
            };
            self.p.conditions.push(condition);
            self.p.guards.push(self.p.conditions.len() as u32 - 1);
        }
        Range::new(start, conditions.len())
    }
}

/// One scripted step: the status, and parameter values set from this step on (`None` clears).
#[derive(Debug, Clone)]
pub struct Step {
    pub status: Status,
    pub set: Vec<(u32, Option<Val>)>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Val {
    Number(f64),
    Bool(bool),
    Set(Vec<f64>),
}

pub fn st(status: Status) -> Step {
    Step {
        status,
        set: Vec::new(),
    }
}

pub fn set(status: Status, set: Vec<(u32, Option<Val>)>) -> Step {
    Step { status, set }
}

pub const RUN: Status = Status::Running;
pub const DONE: Status = Status::Done;

/// A vehicle playing a script (after its end every action is done) and logging what the VM asks
/// of it.
pub struct Scripted {
    pub steps: Vec<Step>,
    pub at: usize,
    pub values: Vec<Option<Val>>,
    pub status: Status,
    pub log: Vec<String>,
    pub position: [f64; 3],
}

impl Scripted {
    pub fn new(steps: Vec<Step>) -> Scripted {
        Scripted {
            steps,
            at: 0,
            values: vec![None; 5],
            status: Status::Done,
            log: Vec::new(),
            position: [1.0, 2.0, 3.0],
        }
    }

    /// Moves to the next scripted step.
    pub fn advance(&mut self) {
        match self.steps.get(self.at) {
            Some(step) => {
                for (p, v) in &step.set {
                    self.values[*p as usize] = v.clone();
                }
                self.status = step.status;
            }
            None => self.status = Status::Done,
        }
        self.at += 1;
    }
}

impl Vehicle for Scripted {
    fn request(&mut self, call: CallRef<'_>) {
        let args: Vec<String> = call.arguments().map(|(_, a)| arg(a)).collect();
        self.log
            .push(format!("request {} {}", call.action(), args.join(",")));
    }
    fn cancel(&mut self) {
        self.log.push("cancel".into());
    }
    fn status(&mut self) -> Status {
        self.status
    }
    fn set_skill(&mut self, skill: u32, on: bool) {
        self.log.push(format!("skill {skill} {on}"));
    }
    fn parameter(&self, parameter: u32) -> Option<ParamRef<'_>> {
        Some(match self.values[parameter as usize].as_ref()? {
            Val::Number(x) => ParamRef::Number(*x),
            Val::Bool(b) => ParamRef::Bool(*b),
            Val::Set(items) => ParamRef::Set(items),
        })
    }
    fn position(&mut self) -> [f64; 3] {
        self.position
    }

    fn behaviors(&self) -> &[Behavior] {
        &Behavior::ALL
    }
}

fn arg(a: ArgRef<'_>) -> String {
    match a {
        ArgRef::Number(x) => x.to_string(),
        ArgRef::Label { label, point } => format!("L{label}={point:?}"),
        other => format!("{other:?}"),
    }
}

/// The script's steps are the flight's: the observation of step `n` is `steps[n]`.
impl Stepped for Scripted {
    fn step(&self) -> u64 {
        self.at.saturating_sub(1) as u64
    }
    fn next_step(&mut self) {
        self.advance();
    }
    /// One step a second.
    fn time(&self) -> f64 {
        self.step() as f64
    }
    fn here(&self) -> [f64; 3] {
        self.position
    }
}

/// Runs the program against the script for at most `max` steps; returns the sink's lines (only
/// requests, fires and the end, as in the interpreter's trace, unless `all`) and the vehicle.
pub fn run_with(verified: &Verified, steps: Vec<Step>, max: u64, all: bool) -> (String, Scripted) {
    let mut machine = Machine::new(verified);
    let mut vehicle = Scripted::new(steps);
    vehicle.advance();
    let mut lines = Lines {
        program: verified.program(),
        all,
        out: String::new(),
    };
    let Ok(_) = flight::fly(&mut machine, &mut vehicle, Limit::Steps(max), &mut lines);
    (lines.out, vehicle)
}

/// The events as lines, `STEP WHAT`.
struct Lines<'p> {
    program: &'p Program,
    all: bool,
    out: String,
}

impl Observer<Scripted> for Lines<'_> {
    type Error = Infallible;

    fn event(&mut self, step: u64, event: VmEvent<'_>) {
        let program = self.program;
        let line = match event {
            VmEvent::Request { call, by, skills } => {
                let c = program.calls[call as usize];
                let who = match by {
                    By::Task(s) => format!("task {}", s - 1),
                    By::Event(e) => format!("event {e}"),
                };
                let skills: Vec<u32> = skills.iter().collect();
                format!("request {} by {who} skills={skills:?}", c.action)
            }
            VmEvent::Fire { event } => format!("fire {event}"),
            VmEvent::End { end } => match end {
                End::Outcome(o) => format!("end {o:?}"),
                End::Fault(f) => format!("fault {f:?}"),
            },
            other if self.all => format!("{other:?}"),
            _ => return,
        };
        let _ = writeln!(self.out, "{step} {line}");
    }

    fn end(&mut self, vehicle: &mut Scripted, finish: Finish) -> Result<(), Infallible> {
        if finish == Finish::StepLimit {
            let _ = writeln!(self.out, "{} step limit", vehicle.step());
        }
        Ok(())
    }
}

pub fn run(verified: &Verified, steps: Vec<Step>) -> String {
    run_with(verified, steps, 100, false).0
}
