//! The interpreter's state and its step function: S1-S12 of `docs/semantics.md`.
//!
//! The active path is a stack of frames, root first; the top is the running leaf while the
//! mission runs. A step observes the environment, evaluates the events (S7, S8) unless a handler
//! runs, and then acts on the status: a handler's next action (S9), the leaf's completion and the
//! walk to the next leaf (S1-S5, S10), or a termination (S11). The walk is a loop of small moves
//! so that long sequences need no recursion.

use super::timeline::{Environment, ParamValue, Status};
use super::trace::{By, End, Entry, Trace};
use crate::ir::{
    ActionCall, Condition, Effect, EventTransition, Handle, Module, Outcome, State, StateKind,
    Termination, Value,
};
use crate::mission::Comparison;
use crate::profile::{ParamType, Profile, SkillId, Source};

/// An active state.
struct Frame {
    state: Handle<State>,
    /// The run of a repeated state, from 1.
    run: u32,
    /// The step and request count when this run began at its first child, for S3's shortcut;
    /// `None` for a run entered in the middle by a jump (S11e), which the shortcut must not
    /// take for a whole run.
    began: Option<(u64, u64)>,
}

/// A handler in progress (S9).
struct HandlerRun {
    event: Handle<EventTransition>,
    /// The next body action to perform.
    next: usize,
    /// The commanding action being waited for.
    waiting: Option<Handle<ActionCall>>,
    /// The task action's status at the step the event fired.
    interrupted: Status,
    preempted: bool,
}

#[derive(PartialEq)]
enum Waiting {
    Leaf,
    Handler,
    Ended,
}

/// The walk through the tree, one move at a time so that long sequences need no recursion.
enum Walk {
    Enter(Handle<State>),
    BeginRun,
    BodyDone,
    After(Handle<State>),
    Stop,
}

pub struct Machine<'a> {
    module: &'a Module,
    profile: &'a Profile,
    path: Vec<Frame>,
    /// How many active states switched each skill on (S4).
    skills: Vec<u32>,
    memory: Vec<bool>,
    /// Each event's condition at its last evaluation (S8).
    last: Vec<bool>,
    /// The events whose condition tests an action's end (S8d).
    about_outcome: Vec<Handle<EventTransition>>,
    handler: Option<HandlerRun>,
    waiting: Waiting,
    /// The environment's values at this step (S6a).
    values: Vec<Option<ParamValue>>,
    /// The task action's status while the events are evaluated at the step it ended; none
    /// otherwise (S6d).
    reported: Option<Status>,
    step: u64,
    requests: u64,
    trace: Trace,
    /// Whether the trace is detailed: states, skills, action ends and labels too.
    detailed: bool,
}

impl<'a> Machine<'a> {
    pub fn new(module: &'a Module, profile: &'a Profile) -> Self {
        Machine {
            module,
            profile,
            path: Vec::new(),
            skills: vec![0; profile.skills.len()],
            memory: vec![false; module.labels.len()],
            last: vec![false; module.events.len()],
            about_outcome: module
                .events
                .iter()
                .filter(|(_, e)| tests_outcome(module, profile, e))
                .map(|(h, _)| h)
                .collect(),
            handler: None,
            waiting: Waiting::Ended,
            values: vec![None; profile.parameters.len()],
            reported: None,
            step: 0,
            requests: 0,
            trace: Trace::default(),
            detailed: false,
        }
    }

    /// A machine whose trace is detailed (see [`Entry`]).
    pub fn detailed(mut self) -> Self {
        self.detailed = true;
        self
    }

    /// Records an entry of the detailed trace.
    fn note(&mut self, entry: impl FnOnce(u64) -> Entry) {
        if self.detailed {
            let entry = entry(self.step);
            self.trace.entries.push(entry);
        }
    }

    pub fn run(mut self, env: &mut dyn Environment, max_steps: u64) -> Trace {
        self.observe(env);
        self.waiting = Waiting::Leaf;
        self.walk(Walk::Enter(self.module.root));
        while self.waiting != Waiting::Ended {
            if self.step == max_steps {
                self.trace.entries.push(Entry::End {
                    step: self.step,
                    end: End::StepLimit,
                });
                break;
            }
            self.step += 1;
            let status = self.observe(env);
            self.advance(status);
        }
        self.trace
    }

    fn observe(&mut self, env: &mut dyn Environment) -> Status {
        let observation = env.observe(self.step);
        self.values.clone_from_slice(observation.values);
        observation.status.clone()
    }

    /// One step, after step 0 (S7-S10).
    fn advance(&mut self, status: Status) {
        if self.waiting == Waiting::Handler {
            match status {
                Status::Running => {}
                Status::Done => {
                    if let Some(action) = self.handler.as_mut().and_then(|h| h.waiting.take()) {
                        self.ended(action, &status);
                        self.complete(action);
                    }
                    self.handler_next();
                }
                Status::Failed(_) => {
                    if let Some(action) = self.handler.as_ref().and_then(|h| h.waiting) {
                        self.ended(action, &status);
                    }
                    self.end(Outcome::Failed);
                }
            }
            return;
        }
        self.reported = (status != Status::Running).then(|| status.clone());
        let fired = self.evaluate_events();
        self.reported = None;
        if status != Status::Running {
            self.ended(self.leaf_action(), &status);
        }
        if status == Status::Done {
            self.complete(self.leaf_action());
        }
        match (fired, status) {
            (Some(event), status) => self.start_handler(event, status),
            (None, Status::Running) => {}
            (None, Status::Done) => self.walk(Walk::BodyDone),
            (None, Status::Failed(_)) => self.end(Outcome::Failed),
        }
    }

    /// S8: the first event, in priority order, whose condition has just become true.
    fn evaluate_events(&mut self) -> Option<Handle<EventTransition>> {
        let mut fired = None;
        for (e, event) in self.module.events.iter() {
            let holds = self.is_active(event.scope) && self.holds(&event.guard);
            let rising = holds && !self.last[e.index()];
            if rising && fired.is_some() {
                continue;
            }
            if rising {
                fired = Some(e);
            }
            self.last[e.index()] = holds;
        }
        fired
    }

    fn start_handler(&mut self, event: Handle<EventTransition>, interrupted: Status) {
        self.trace.entries.push(Entry::Fire {
            step: self.step,
            event: self.module.events[event].name.clone(),
        });
        self.handler = Some(HandlerRun {
            event,
            next: 0,
            waiting: None,
            interrupted,
            preempted: false,
        });
        self.handler_next();
    }

    /// S9: performs the handler's actions up to the next one that commands the vehicle (S9b),
    /// doing the others at once (S9a); after the last, the termination (S11).
    fn handler_next(&mut self) {
        loop {
            let Some(h) = self.handler.as_mut() else {
                return;
            };
            let event = &self.module.events[h.event];
            let body = &self.module.bodies[event.body];
            let Some(&action) = body.actions.get(h.next) else {
                self.terminate();
                return;
            };
            h.next += 1;
            let by = By::Event(event.name.clone());
            let commands = self
                .profile
                .action(self.module.actions[action].action)
                .commands_vehicle();
            if commands {
                h.preempted |= h.interrupted == Status::Running;
                h.waiting = Some(action);
                self.request(action, by);
                self.waiting = Waiting::Handler;
                return;
            }
            self.request(action, by);
            self.ended(action, &Status::Done);
            self.complete(action);
        }
    }

    /// S11.
    fn terminate(&mut self) {
        let Some(h) = self.handler.take() else {
            return;
        };
        self.waiting = Waiting::Leaf;
        let leaf = self.path.last().map(|f| f.state).expect("a leaf is active");
        match self.module.events[h.event].termination {
            // S11a
            Termination::Next => self.walk(Walk::BodyDone),
            // S11b
            Termination::Continue => match (&h.interrupted, h.preempted) {
                (Status::Done, _) => self.walk(Walk::BodyDone),
                (Status::Running, false) => {}
                (Status::Running, true) | (Status::Failed(_), _) => {
                    self.request(self.leaf_action(), self.leaf_by())
                }
            },
            // S11c
            Termination::Repeat(target) => {
                let target = target.unwrap_or(leaf);
                self.leave_through(target);
                self.walk(Walk::Enter(target));
            }
            // S11d
            Termination::Abort(target) => {
                let target = target.unwrap_or(leaf);
                self.leave_through(target);
                self.walk(Walk::After(target));
            }
            Termination::Jump(target) => self.jump(target),
            // S11f, S11g
            Termination::Final(state) => match self.module.states[state].kind {
                StateKind::Final(outcome) => self.end(outcome),
                StateKind::Compound(_) | StateKind::Leaf(_) => self.end(Outcome::Failed),
            },
        }
    }

    /// S11e: leave up to the deepest active ancestor of the target, enter the others without
    /// their guards, then enter the target.
    fn jump(&mut self, target: Handle<State>) {
        let mut ancestors: Vec<Handle<State>> = self.module.ancestry(target).skip(1).collect();
        ancestors.reverse();
        while let Some(top) = self.path.last() {
            if ancestors.contains(&top.state) {
                break;
            }
            self.leave_top();
        }
        for &a in &ancestors[self.path.len()..] {
            self.push(a);
            self.note(|step| Entry::Enter {
                step,
                state: a,
                run: 1,
            });
            self.effects(a, true);
        }
        self.walk(Walk::Enter(target));
    }

    fn walk(&mut self, mut walk: Walk) {
        loop {
            walk = match walk {
                Walk::Enter(state) => {
                    self.push(state);
                    Walk::BeginRun
                }
                Walk::BeginRun => self.begin_run(),
                Walk::BodyDone => self.body_done(),
                Walk::After(state) => match self.module.states[state].next {
                    Some(next) => Walk::Enter(next),
                    None if self.path.is_empty() => {
                        self.end(Outcome::Completed);
                        Walk::Stop
                    }
                    None => Walk::BodyDone,
                },
                Walk::Stop => return,
            };
        }
    }

    /// S2, S4, S5: a run of the top state begins.
    fn begin_run(&mut self) -> Walk {
        let top = self.path.last_mut().expect("a state is being entered");
        top.began = Some((self.step, self.requests));
        let (state, run) = (top.state, top.run);
        if !self.holds(&self.module.states[state].guard) {
            self.path.pop();
            self.note(|step| Entry::Skip { step, state });
            return Walk::After(state);
        }
        self.note(|step| Entry::Enter { step, state, run });
        self.effects(state, true);
        match &self.module.states[state].kind {
            StateKind::Compound(children) => Walk::Enter(children[0]),
            StateKind::Leaf(action) => {
                self.request(*action, self.leaf_by());
                self.waiting = Waiting::Leaf;
                Walk::Stop
            }
            StateKind::Final(outcome) => {
                self.end(*outcome);
                Walk::Stop
            }
        }
    }

    /// S1, S3: the top state's body is done; it runs again or is left.
    fn body_done(&mut self) -> Walk {
        let top = self.path.last_mut().expect("a state is active");
        let state = top.state;
        let repeat = self.module.states[state].repeat;
        if top.began == Some((self.step, self.requests)) {
            top.run = repeat;
        }
        if top.run < repeat {
            top.run += 1;
            self.effects(state, false);
            self.note(|step| Entry::Exit { step, state });
            return Walk::BeginRun;
        }
        self.leave_top();
        Walk::After(state)
    }

    /// A state becomes active at its first run; the run's beginning is set by `begin_run`, so a
    /// state entered by a jump without one (S11e) never takes S3's shortcut for this run.
    fn push(&mut self, state: Handle<State>) {
        self.path.push(Frame {
            state,
            run: 1,
            began: None,
        });
    }

    fn leave_top(&mut self) {
        if let Some(frame) = self.path.pop() {
            self.effects(frame.state, false);
            self.note(|step| Entry::Exit {
                step,
                state: frame.state,
            });
        }
    }

    fn leave_through(&mut self, state: Handle<State>) {
        while let Some(top) = self.path.last() {
            let found = top.state == state;
            self.leave_top();
            if found {
                return;
            }
        }
    }

    /// S4: skill counters; a skill is switched when its counter leaves or reaches 0.
    fn effects(&mut self, state: Handle<State>, entry: bool) {
        let module = self.module;
        let st = &module.states[state];
        for effect in if entry { &st.entry } else { &st.exit } {
            let (skill, on) = match *effect {
                Effect::SkillOn(s) => (s, true),
                Effect::SkillOff(s) => (s, false),
            };
            let count = &mut self.skills[skill.0 as usize];
            let before = *count;
            *count = if on {
                before + 1
            } else {
                before.saturating_sub(1)
            };
            let switched = if on { before == 0 } else { before == 1 };
            if switched {
                self.note(|step| Entry::Skill { step, skill, on });
            }
        }
    }

    fn end(&mut self, outcome: Outcome) {
        while !self.path.is_empty() {
            self.leave_top();
        }
        self.handler = None;
        self.waiting = Waiting::Ended;
        self.trace.entries.push(Entry::End {
            step: self.step,
            end: End::Outcome(outcome),
        });
    }

    fn leaf_action(&self) -> Handle<ActionCall> {
        let leaf = self.path.last().expect("a leaf is active").state;
        match self.module.states[leaf].kind {
            StateKind::Leaf(action) => action,
            StateKind::Compound(_) | StateKind::Final(_) => {
                unreachable!("the top of the path is a leaf while an action runs")
            }
        }
    }

    fn leaf_by(&self) -> By {
        let leaf = self.path.last().expect("a leaf is active").state;
        let task = *self.module.states[leaf]
            .tasks
            .last()
            .expect("a leaf stands for a task");
        By::Task(task)
    }

    fn request(&mut self, action: Handle<ActionCall>, by: By) {
        let call = &self.module.actions[action];
        self.requests += 1;
        if matches!(by, By::Task(_)) {
            for e in &self.about_outcome {
                self.last[e.index()] = false;
            }
        }
        self.trace.entries.push(Entry::Request {
            step: self.step,
            action: call.action,
            arguments: call
                .arguments
                .iter()
                .map(|a| (a.index, a.value.clone()))
                .collect(),
            skills: (0..self.skills.len() as u32)
                .filter(|s| self.skills[*s as usize] > 0)
                .map(SkillId)
                .collect(),
            by,
        });
    }

    /// S5: a finished action's effect on memory.
    fn complete(&mut self, action: Handle<ActionCall>) {
        let (module, profile) = (self.module, self.profile);
        for label in module.actions[action].written_labels(profile) {
            self.memory[label.0 as usize] = true;
            self.note(|step| Entry::Memorize { step, label });
        }
    }

    /// The action that ran ended, done or failed (detailed traces only).
    fn ended(&mut self, action: Handle<ActionCall>, status: &Status) {
        let failed = match status {
            Status::Failed(reason) => Some(reason.clone()),
            Status::Running | Status::Done => None,
        };
        let action = self.module.actions[action].action;
        self.note(|step| Entry::ActionEnd {
            step,
            action,
            failed,
        });
    }

    fn is_active(&self, state: Handle<State>) -> bool {
        self.path.iter().any(|f| f.state == state)
    }

    fn holds(&self, guard: &[Handle<Condition>]) -> bool {
        guard
            .iter()
            .all(|c| self.condition(&self.module.conditions[*c]))
    }

    /// S6: a condition in the current observation; no value makes a comparison false.
    fn condition(&self, condition: &Condition) -> bool {
        match condition {
            Condition::Const(b) => *b,
            Condition::Known { label, known } => self.memory[label.0 as usize] == *known,
            Condition::InState { state, negated } => self.is_active(*state) != *negated,
            Condition::Compare {
                parameter,
                comparison,
                value,
            } => match self.value(*parameter) {
                Some(actual) => compare(&actual, *comparison, *value),
                None => false,
            },
        }
    }

    fn value(&self, parameter: crate::profile::ParameterId) -> Option<ParamValue> {
        let def = self.profile.parameter(parameter);
        let index = |word: &str| {
            def.values
                .iter()
                .position(|v| v == word)
                .map(ParamValue::Enum)
        };
        match def.source {
            Source::Vehicle => match def.skill {
                Some(skill) if self.skills[skill.0 as usize] == 0 => None,
                _ => self.values[parameter.0 as usize].clone(),
            },
            Source::CurrentTask => None,
            Source::ActionOutcome => match &self.reported {
                Some(Status::Done) => index("success"),
                Some(Status::Failed(_)) => index("failure"),
                Some(Status::Running) | None => None,
            },
            Source::ActionFailure => match &self.reported {
                Some(Status::Failed(reason)) if def.ty == ParamType::Enum => index(reason),
                Some(Status::Failed(_) | Status::Done | Status::Running) | None => None,
            },
        }
    }
}

fn compare(actual: &ParamValue, comparison: Comparison, expected: Value) -> bool {
    use std::cmp::Ordering;
    let ordering = match (actual, expected) {
        (ParamValue::Number(a), Value::Number(b)) => a.partial_cmp(&b),
        (ParamValue::Enum(a), Value::Enum(b)) => Some(a.cmp(&b)),
        (ParamValue::Bool(a), Value::Bool(b)) => Some(a.cmp(&b)),
        (ParamValue::Set(items), Value::Number(b)) => {
            return match comparison {
                Comparison::Includes => items.contains(&b),
                Comparison::Equal => items.as_slice() == [b],
                Comparison::NotEqual => items.as_slice() != [b],
                Comparison::Less
                | Comparison::LessOrEqual
                | Comparison::Greater
                | Comparison::GreaterOrEqual => false,
            };
        }
        // A value of another type than the parameter's.
        (ParamValue::Number(_) | ParamValue::Set(_), Value::Enum(_) | Value::Bool(_))
        | (ParamValue::Enum(_), Value::Number(_) | Value::Bool(_))
        | (ParamValue::Bool(_), Value::Number(_) | Value::Enum(_)) => None,
    };
    let Some(ordering) = ordering else {
        return false;
    };
    let ordered = matches!(actual, ParamValue::Number(_));
    match comparison {
        Comparison::Equal | Comparison::Includes => ordering == Ordering::Equal,
        Comparison::NotEqual => ordering != Ordering::Equal,
        Comparison::Less => ordered && ordering == Ordering::Less,
        Comparison::LessOrEqual => ordered && ordering != Ordering::Greater,
        Comparison::Greater => ordered && ordering == Ordering::Greater,
        Comparison::GreaterOrEqual => ordered && ordering != Ordering::Less,
    }
}

/// Whether an event's condition tests the end of an action (`action confirmation`,
/// `ACTION_FAILURE`): each task action's end is then a new occurrence (S8d).
fn tests_outcome(module: &Module, profile: &Profile, event: &EventTransition) -> bool {
    event.guard.iter().any(|c| match module.conditions[*c] {
        Condition::Compare { parameter, .. } => matches!(
            profile.parameter(parameter).source,
            Source::ActionOutcome | Source::ActionFailure
        ),
        Condition::Known { .. } | Condition::InState { .. } | Condition::Const(_) => false,
    })
}
