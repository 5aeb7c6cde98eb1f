//! The machine's state and its step function: rules S1-S12 of `docs/semantics.md`, move for move
//! as the reference interpreter (`tml_compiler::interp`) runs them, over the flat tables of a
//! verified program.
//!
//! Everything a run needs is allocated by [`Machine::new`]: the active path (a stack as deep as
//! the tree), an active bit per state, a counter per skill, a point per memory label, an edge bit
//! per event and the events that test an action's end. A step observes the vehicle, evaluates the
//! events unless a handler runs, and acts on the status: a handler's next action (S9), the leaf's
//! completion and the walk to the next leaf (S1-S5, S10), or a termination (S11). The walk is a
//! loop of small moves, so long sequences need no recursion; every move and every condition
//! evaluated is charged to the step's instruction budget, whose exhaustion ends the run with a
//! fault.
//!
//! Indices are used unchecked (slice indexing): the verifier has proved every one in range, the
//! tree a tree and its depth within bounds.

use super::compare::{Expected, compare};
use super::sink::{By, End, Fault, Sink, Skills, VmEvent};
use super::vehicle::{CallRef, ParamRef, Status, Vehicle};
use crate::Verified;
use crate::program::{
    Condition, Effect, NONE, Outcome, ParamType, Program, Range, Source, StateKind, Termination,
    Value,
};

/// What a step left the run in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepResult {
    /// The mission goes on: step again.
    Running,
    /// The mission ended (S12); stepping again changes nothing.
    Ended(Outcome),
    /// The run was stopped (the instruction budget was exhausted); stepping again changes
    /// nothing.
    Faulted(Fault),
}

/// An active state.
#[derive(Debug, Clone, Copy)]
struct Frame {
    state: u32,
    /// The run of a repeated state, from 1.
    run: u32,
    /// The step and request count when this run began at its first child, for S3's shortcut;
    /// `None` for a run entered in the middle by a jump (S11e), which must not take it.
    began: Option<(u64, u64)>,
}

/// A handler in progress (S9).
#[derive(Debug, Clone, Copy)]
struct HandlerRun {
    event: u32,
    /// The next body position to perform.
    next: u32,
    /// The commanding call being waited for, or [`NONE`].
    waiting: u32,
    /// The task action's status at the step the event fired.
    interrupted: Status,
    preempted: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Waiting {
    Leaf,
    Handler,
    Ended,
}

/// The walk through the tree, one move at a time.
#[derive(Debug, Clone, Copy)]
enum Walk {
    Enter(u32),
    BeginRun,
    BodyDone,
    After(u32),
    Stop,
}

/// The vehicle and the sink of the step being run.
struct Io<'v, 's> {
    vehicle: &'v mut dyn Vehicle,
    sink: &'s mut dyn Sink,
}

/// A verified program being run.
pub struct Machine<'p> {
    program: &'p Program,
    /// Root first; the top is the running leaf while the mission runs.
    path: Vec<Frame>,
    /// Whether each state is on the path.
    active: Vec<bool>,
    /// Ancestors of a jump's target, innermost first (S11e).
    scratch: Vec<u32>,
    /// How many active states switched each skill on (S4).
    skills: Vec<u32>,
    /// Each label's memorized point; `Some` once it is known (S6f).
    points: Vec<Option<[f64; 3]>>,
    /// Each event's condition at its last evaluation (S8).
    last: Vec<bool>,
    /// The events whose condition tests an action's end (S8d).
    about_outcome: Vec<u32>,
    /// For `ActionOutcome` parameters, the indices of `success` and `failure` in their values.
    outcome_words: Vec<[u32; 2]>,
    handler: Option<HandlerRun>,
    waiting: Waiting,
    /// The task action's status while the events are evaluated at the step it ended (S6d).
    reported: Option<Status>,
    /// The running leaf and its call, while `waiting` is not `Ended`.
    leaf: u32,
    leaf_call: u32,
    /// The call the vehicle is running (requested and not reported finished), or [`NONE`].
    running: u32,
    step: u64,
    started: bool,
    requests: u64,
    budget: u64,
    fuel: u64,
    exhausted: bool,
    result: StepResult,
}

impl<'p> Machine<'p> {
    /// A machine at the start of the mission, with everything a run needs allocated.
    pub fn new(verified: &'p Verified) -> Self {
        let program = verified.program();
        let depth = verified.max_depth();
        let parameters = &program.vocabulary.parameters;
        let about_outcome = (0..program.events.len() as u32)
            .filter(|&e| {
                let guard = program.events[e as usize].guard;
                program.guards[guard.indices()].iter().any(|&c| {
                    matches!(
                        program.conditions[c as usize],
                        Condition::Compare { parameter, .. }
                            if matches!(
                                parameters[parameter as usize].source,
                                Source::ActionOutcome | Source::ActionFailure
                            )
                    )
                })
            })
            .collect();
        let outcome_words = parameters
            .iter()
            .map(|p| {
                let find = |word: &str| p.value(word).unwrap_or(NONE);
                if p.source == Source::ActionOutcome {
                    [find("success"), find("failure")]
                } else {
                    [NONE, NONE]
                }
            })
            .collect();
        Machine {
            program,
            path: Vec::with_capacity(depth + 1),
            active: vec![false; program.states.len()],
            scratch: Vec::with_capacity(depth + 1),
            skills: vec![0; program.vocabulary.skills.len()],
            points: vec![None; program.labels as usize],
            last: vec![false; program.events.len()],
            about_outcome,
            outcome_words,
            handler: None,
            waiting: Waiting::Leaf,
            reported: None,
            leaf: NONE,
            leaf_call: NONE,
            running: NONE,
            step: 0,
            started: false,
            requests: 0,
            budget: default_budget(program, depth),
            fuel: 0,
            exhausted: false,
            result: StepResult::Running,
        }
    }

    pub fn program(&self) -> &'p Program {
        self.program
    }

    /// The most work one step may do, in walk moves plus conditions evaluated.
    pub fn budget(&self) -> u64 {
        self.budget
    }

    /// Sets the budget. The default, from the program's size, is several times what the worst
    /// step of a correct run can need, so that only a broken invariant can exhaust it.
    pub fn set_budget(&mut self, budget: u64) {
        self.budget = budget;
    }

    /// The step last run, `None` before the first.
    pub fn step_index(&self) -> Option<u64> {
        self.started.then_some(self.step)
    }

    pub fn result(&self) -> StepResult {
        self.result
    }

    /// The active states, root first (the running leaf last).
    pub fn active_states(&self) -> impl Iterator<Item = u32> + '_ {
        self.path.iter().map(|f| f.state)
    }

    pub fn is_active(&self, state: u32) -> bool {
        self.active.get(state as usize).copied().unwrap_or(false)
    }

    /// The point memorized in a label, `None` while it is unknown.
    pub fn label(&self, label: u32) -> Option<[f64; 3]> {
        self.points.get(label as usize).copied().flatten()
    }

    /// The event whose handler is running, if any.
    pub fn handler(&self) -> Option<u32> {
        self.handler.map(|h| h.event)
    }

    /// Runs one step: step 0 enters the mission, each later one reads the vehicle's status once.
    /// Allocates nothing.
    pub fn step(&mut self, vehicle: &mut dyn Vehicle, sink: &mut dyn Sink) -> StepResult {
        if self.result != StepResult::Running {
            return self.result;
        }
        let mut io = Io { vehicle, sink };
        self.fuel = self.budget;
        if self.started {
            self.step += 1;
            let status = io.vehicle.status();
            self.advance(&mut io, status);
        } else {
            self.started = true;
            self.walk(&mut io, Walk::Enter(0));
        }
        if self.exhausted && self.result == StepResult::Running {
            self.stop(&mut io, End::Fault(Fault::Budget));
        }
        self.result
    }

    /// One step after step 0 (S7-S10).
    fn advance(&mut self, io: &mut Io<'_, '_>, status: Status) {
        if self.waiting == Waiting::Handler {
            match status {
                Status::Running => {}
                Status::Done => {
                    self.action_ended(io, status);
                    let waited = self
                        .handler
                        .as_mut()
                        .map_or(NONE, |h| std::mem::replace(&mut h.waiting, NONE));
                    if waited != NONE {
                        self.complete(io, waited);
                    }
                    self.handler_next(io);
                }
                // S9c
                Status::Failed(_) => {
                    self.action_ended(io, status);
                    self.end(io, Outcome::Failed);
                }
            }
            return;
        }
        self.reported = (status != Status::Running).then_some(status);
        let fired = self.evaluate_events(&*io.vehicle);
        self.reported = None;
        if self.exhausted {
            return;
        }
        if status != Status::Running {
            self.action_ended(io, status);
        }
        // S10: the completion comes before the handler.
        if status == Status::Done {
            self.complete(io, self.leaf_call);
        }
        match (fired, status) {
            (NONE, Status::Running) => {}
            (NONE, Status::Done) => self.walk(io, Walk::BodyDone),
            (NONE, Status::Failed(_)) => self.end(io, Outcome::Failed),
            (event, status) => self.start_handler(io, event, status),
        }
    }

    /// S8: the first event, in priority order, whose condition has just become true; a later
    /// one rising too keeps its edge (S8b). [`NONE`] when none fires.
    fn evaluate_events(&mut self, vehicle: &dyn Vehicle) -> u32 {
        let mut fired = NONE;
        for (e, event) in self.program.events.iter().enumerate() {
            self.charge(1);
            if self.exhausted {
                return NONE;
            }
            let holds = self.active[event.scope as usize] && self.holds(vehicle, event.guard);
            let rising = holds && !self.last[e];
            if rising && fired != NONE {
                continue;
            }
            if rising {
                fired = e as u32;
            }
            self.last[e] = holds;
        }
        fired
    }

    fn start_handler(&mut self, io: &mut Io<'_, '_>, event: u32, interrupted: Status) {
        io.sink.event(self.step, VmEvent::Fire { event });
        self.handler = Some(HandlerRun {
            event,
            next: 0,
            waiting: NONE,
            interrupted,
            preempted: false,
        });
        self.handler_next(io);
    }

    /// S9: performs the handler's actions up to the next one that commands the vehicle (S9b),
    /// doing the others at once (S9a); after the last, the termination (S11).
    fn handler_next(&mut self, io: &mut Io<'_, '_>) {
        let program = self.program;
        loop {
            self.charge(1);
            if self.exhausted {
                return;
            }
            let Some(h) = self.handler.as_mut() else {
                return;
            };
            let body = program.events[h.event as usize].body;
            if h.next >= body.len {
                self.terminate(io);
                return;
            }
            let call = program.body_calls[(body.start + h.next) as usize];
            h.next += 1;
            let by = By::Event(h.event);
            let action = program.calls[call as usize].action;
            if program.vocabulary.actions[action as usize].commands_vehicle() {
                h.preempted |= h.interrupted == Status::Running;
                h.waiting = call;
                self.announce(io, call, by);
                self.command(io, call);
                self.waiting = Waiting::Handler;
                return;
            }
            self.announce(io, call, by);
            io.sink.event(
                self.step,
                VmEvent::ActionEnd {
                    call,
                    status: Status::Done,
                },
            );
            self.complete(io, call);
        }
    }

    /// S11.
    fn terminate(&mut self, io: &mut Io<'_, '_>) {
        let Some(h) = self.handler.take() else {
            return;
        };
        self.waiting = Waiting::Leaf;
        let leaf = self.leaf;
        let or_leaf = |target: u32| if target == NONE { leaf } else { target };
        match self.program.events[h.event as usize].termination {
            // S11a
            Termination::Next => self.walk(io, Walk::BodyDone),
            // S11b
            Termination::Continue => match (h.interrupted, h.preempted) {
                (Status::Done, _) => self.walk(io, Walk::BodyDone),
                (Status::Running, false) => {}
                (Status::Running, true) | (Status::Failed(_), _) => {
                    self.announce(io, self.leaf_call, By::Task(leaf));
                    self.command(io, self.leaf_call);
                }
            },
            // S11c
            Termination::Repeat(target) => {
                let target = or_leaf(target);
                self.leave_through(io, target);
                self.walk(io, Walk::Enter(target));
            }
            // S11d
            Termination::Abort(target) => {
                let target = or_leaf(target);
                self.leave_through(io, target);
                self.walk(io, Walk::After(target));
            }
            Termination::Jump(target) => self.jump(io, target),
            // S11f, S11g
            Termination::End(outcome) => self.end(io, outcome),
        }
    }

    /// S11e: leave up to the deepest active ancestor of the target, enter the others without
    /// their guards, then enter the target.
    fn jump(&mut self, io: &mut Io<'_, '_>, target: u32) {
        let states = &self.program.states[..];
        self.scratch.clear();
        let mut s = states[target as usize].parent;
        while s != NONE {
            self.scratch.push(s);
            s = states[s as usize].parent;
        }
        // The path is a chain from the root, as the ancestors (innermost first in `scratch`) are:
        // its top is an ancestor exactly when it is the ancestor at its depth.
        let ancestors = self.scratch.len();
        while let Some(top) = self.path.last() {
            let depth = self.path.len();
            if depth <= ancestors && top.state == self.scratch[ancestors - depth] {
                break;
            }
            self.leave_top(io);
        }
        for depth in self.path.len()..ancestors {
            let a = self.scratch[ancestors - 1 - depth];
            self.push(a);
            io.sink
                .event(self.step, VmEvent::TaskEnter { state: a, run: 1 });
            self.effects(io, states[a as usize].entry);
        }
        self.walk(io, Walk::Enter(target));
    }

    fn walk(&mut self, io: &mut Io<'_, '_>, mut walk: Walk) {
        loop {
            self.charge(1);
            if self.exhausted {
                return;
            }
            walk = match walk {
                Walk::Enter(state) => {
                    self.push(state);
                    Walk::BeginRun
                }
                Walk::BeginRun => self.begin_run(io),
                Walk::BodyDone => self.body_done(io),
                Walk::After(state) => match self.program.states[state as usize].next {
                    NONE if self.path.is_empty() => {
                        self.end(io, Outcome::Completed);
                        Walk::Stop
                    }
                    NONE => Walk::BodyDone,
                    next => Walk::Enter(next),
                },
                Walk::Stop => return,
            };
        }
    }

    /// S2, S4, S5: a run of the top state begins.
    fn begin_run(&mut self, io: &mut Io<'_, '_>) -> Walk {
        let (step, requests) = (self.step, self.requests);
        let Some(top) = self.path.last_mut() else {
            return Walk::Stop;
        };
        top.began = Some((step, requests));
        let (state, run) = (top.state, top.run);
        let program = self.program;
        let st = &program.states[state as usize];
        if !self.holds(&*io.vehicle, st.guard) {
            self.path.pop();
            self.active[state as usize] = false;
            io.sink.event(self.step, VmEvent::TaskSkip { state });
            return Walk::After(state);
        }
        io.sink.event(self.step, VmEvent::TaskEnter { state, run });
        self.effects(io, st.entry);
        match st.kind {
            StateKind::Compound(children) => Walk::Enter(program.children[children.start as usize]),
            StateKind::Leaf(call) => {
                self.leaf = state;
                self.leaf_call = call;
                self.announce(io, call, By::Task(state));
                self.command(io, call);
                self.waiting = Waiting::Leaf;
                Walk::Stop
            }
        }
    }

    /// S1, S3: the top state's body is done; it runs again or is left.
    fn body_done(&mut self, io: &mut Io<'_, '_>) -> Walk {
        let now = Some((self.step, self.requests));
        let Some(top) = self.path.last_mut() else {
            return Walk::Stop;
        };
        let state = top.state;
        let program = self.program;
        let st = &program.states[state as usize];
        // S3: a whole run that requested nothing within this step would repeat identically.
        if top.began == now {
            top.run = st.repeat;
        }
        if top.run < st.repeat {
            top.run += 1;
            self.effects(io, st.exit);
            io.sink.event(self.step, VmEvent::TaskExit { state });
            return Walk::BeginRun;
        }
        self.leave_top(io);
        Walk::After(state)
    }

    /// A state becomes active at its first run; `begin_run` sets the run's beginning, so a state
    /// a jump enters without one (S11e) never takes S3's shortcut for this run.
    fn push(&mut self, state: u32) {
        self.path.push(Frame {
            state,
            run: 1,
            began: None,
        });
        self.active[state as usize] = true;
    }

    fn leave_top(&mut self, io: &mut Io<'_, '_>) {
        if let Some(frame) = self.path.pop() {
            self.active[frame.state as usize] = false;
            self.effects(io, self.program.states[frame.state as usize].exit);
            io.sink
                .event(self.step, VmEvent::TaskExit { state: frame.state });
        }
    }

    fn leave_through(&mut self, io: &mut Io<'_, '_>, state: u32) {
        while let Some(top) = self.path.last() {
            let found = top.state == state;
            self.leave_top(io);
            if found {
                return;
            }
        }
    }

    /// S4: skill counters; the vehicle hears of a skill when its counter leaves or reaches 0.
    fn effects(&mut self, io: &mut Io<'_, '_>, effects: Range) {
        let program = self.program;
        for effect in &program.effects[effects.indices()] {
            let (skill, on, switched) = match *effect {
                Effect::SkillOn(s) => {
                    let count = &mut self.skills[s as usize];
                    *count += 1;
                    (s, true, *count == 1)
                }
                Effect::SkillOff(s) => {
                    let count = &mut self.skills[s as usize];
                    if *count == 0 {
                        continue;
                    }
                    *count -= 1;
                    (s, false, *count == 0)
                }
            };
            if switched {
                io.vehicle.set_skill(skill, on);
                io.sink.event(self.step, VmEvent::Skill { skill, on });
            }
        }
    }

    /// S12: the mission ends.
    fn end(&mut self, io: &mut Io<'_, '_>, outcome: Outcome) {
        self.stop(io, End::Outcome(outcome));
    }

    /// Gives up the running action, leaves every task and reports the end.
    fn stop(&mut self, io: &mut Io<'_, '_>, end: End) {
        if self.running != NONE {
            io.vehicle.cancel();
            self.running = NONE;
        }
        while !self.path.is_empty() {
            self.leave_top(io);
        }
        self.handler = None;
        self.waiting = Waiting::Ended;
        io.sink.event(self.step, VmEvent::End { end });
        self.result = match end {
            End::Outcome(outcome) => StepResult::Ended(outcome),
            End::Fault(fault) => StepResult::Faulted(fault),
        };
    }

    /// An action is requested (S5, S9): counted for S3, reported, and for a task action each
    /// end-testing event's last evaluation forgotten (S8d).
    fn announce(&mut self, io: &mut Io<'_, '_>, call: u32, by: By) {
        self.requests += 1;
        if let By::Task(_) = by {
            for &e in &self.about_outcome {
                self.last[e as usize] = false;
            }
        }
        let skills = Skills(&self.skills);
        io.sink
            .event(self.step, VmEvent::Request { call, by, skills });
    }

    /// The vehicle starts the call, replacing (cancelling) what it was running.
    fn command(&mut self, io: &mut Io<'_, '_>, call: u32) {
        if self.running != NONE {
            io.vehicle.cancel();
        }
        io.vehicle
            .request(CallRef::new(self.program, call, &self.points));
        self.running = call;
    }

    /// The vehicle reported the running action done or failed.
    fn action_ended(&mut self, io: &mut Io<'_, '_>, status: Status) {
        if self.running != NONE {
            let call = std::mem::replace(&mut self.running, NONE);
            io.sink
                .event(self.step, VmEvent::ActionEnd { call, status });
        }
    }

    /// S5: a finished action's effect on memory.
    fn complete(&mut self, io: &mut Io<'_, '_>, call: u32) {
        let program = self.program;
        let record = program.calls[call as usize];
        let def = &program.vocabulary.actions[record.action as usize];
        for argument in &program.arguments[record.arguments.indices()] {
            if let crate::program::ArgValue::Label(label) = argument.value
                && def.arguments[argument.index as usize].writes_label
            {
                let point = io.vehicle.position();
                self.points[label as usize] = Some(point);
                io.sink.event(self.step, VmEvent::Memorize { label, point });
            }
        }
    }

    fn charge(&mut self, work: u64) {
        match self.fuel.checked_sub(work) {
            Some(left) => self.fuel = left,
            None => {
                self.fuel = 0;
                self.exhausted = true;
            }
        }
    }

    /// A guard (a conjunction; empty is true), charged by its length.
    fn holds(&mut self, vehicle: &dyn Vehicle, guard: Range) -> bool {
        self.charge(u64::from(guard.len));
        self.program.guards[guard.indices()]
            .iter()
            .all(|&c| self.condition(vehicle, self.program.conditions[c as usize]))
    }

    /// S6: a condition now; no value makes a comparison false.
    fn condition(&self, vehicle: &dyn Vehicle, condition: Condition) -> bool {
        match condition {
            Condition::Const(b) => b,
            Condition::Known { label, known } => self.points[label as usize].is_some() == known,
            Condition::InState { state, negated } => self.active[state as usize] != negated,
            Condition::Compare {
                parameter,
                comparison,
                value,
            } => {
                let expected = match value {
                    Value::Number(i) => Expected::Number(self.program.numbers[i as usize]),
                    Value::Enum(v) => Expected::Enum(v),
                    Value::Bool(b) => Expected::Bool(b),
                };
                self.value(vehicle, parameter)
                    .is_some_and(|actual| compare(actual, comparison, expected))
            }
        }
    }

    fn value<'v>(&self, vehicle: &'v dyn Vehicle, parameter: u32) -> Option<ParamRef<'v>> {
        let def = &self.program.vocabulary.parameters[parameter as usize];
        let word = |i: u32| (i != NONE).then_some(ParamRef::Enum(i));
        match def.source {
            // S6a, S6b
            Source::Vehicle => {
                if def.skill != NONE && self.skills[def.skill as usize] == 0 {
                    None
                } else {
                    vehicle.parameter(parameter)
                }
            }
            // Lowered to `InState`.
            Source::CurrentTask => None,
            // S6d
            Source::ActionOutcome => match self.reported {
                Some(Status::Done) => word(self.outcome_words[parameter as usize][0]),
                Some(Status::Failed(_)) => word(self.outcome_words[parameter as usize][1]),
                Some(Status::Running) | None => None,
            },
            Source::ActionFailure => match self.reported {
                Some(Status::Failed(reason))
                    if def.ty == ParamType::Enum && (reason as usize) < def.values.len() =>
                {
                    Some(ParamRef::Enum(reason))
                }
                Some(Status::Failed(_) | Status::Done | Status::Running) | None => None,
            },
        }
    }
}

/// Several times the worst step of a correct run: the walk may cross each state's subtree once
/// more for each active ancestor whose run ends in the step (S3's shortcut bounds the rest), and
/// each entry evaluates a guard; the events and a handler's body come on top.
fn default_budget(program: &Program, depth: usize) -> u64 {
    let per_walk = program.states.len() + program.guards.len() + program.effects.len() + 1;
    let walk = 8u64
        .saturating_mul(depth as u64 + 2)
        .saturating_mul(per_walk as u64);
    let once = 4 * (program.events.len() + program.guards.len() + program.body_calls.len()) as u64;
    walk.saturating_add(once).saturating_add(1024)
}
