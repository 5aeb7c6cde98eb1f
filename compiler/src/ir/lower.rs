//! Lowering: the checked mission to the state machine, one state per task in depth-first order.

use super::{
    ActionCall, Arena, Condition, Effect, EventTransition, Handle, HandlerBody, Module, Outcome,
    State, StateKind, Termination, Value,
};
use crate::mission::{self, Body, CondValue, Mission, Mode, SkillUse, TaskId};
use crate::profile::{Profile, Source};
use crate::span::Span;
use smallvec::smallvec;

/// Lowers a checked mission. State `i + 1` is task `i`; the root is state 0. A node's span is
/// its name: the task's, action's or event's `name` value, the mission's for the root.
pub fn lower(mission: &Mission, profile: &Profile) -> Module {
    let n = mission.tasks.len();
    let mut states = Arena::with_capacity(n + 4);
    let root = states.append(
        State {
            name: mission.name.clone(),
            tasks: smallvec![],
            parent: None,
            kind: StateKind::Compound(mission.roots.iter().map(|t| state_of(*t)).collect()),
            guard: Vec::new(),
            repeat: 1,
            entry: skills_on(&mission.skills),
            exit: skills_off(&mission.skills),
            next: None,
        },
        mission.name_span,
    );
    let mut lowering = Lowering {
        profile,
        conditions: Arena::with_capacity(n / 4),
        actions: Arena::with_capacity(n),
    };
    for (i, task) in mission.tasks.iter().enumerate() {
        let state = lowering.task(TaskId(i as u32), task);
        states.append(state, task.name_span);
    }
    link_siblings(&mut states);
    let finals = Outcome::ALL.map(|outcome| {
        states.append(
            State {
                name: outcome.name().to_string(),
                tasks: smallvec![],
                parent: None,
                kind: StateKind::Final(outcome),
                guard: Vec::new(),
                repeat: 1,
                entry: Vec::new(),
                exit: Vec::new(),
                next: None,
            },
            Span::default(),
        )
    });
    let mut bodies = Arena::with_capacity(mission.events.len());
    let mut events = Arena::with_capacity(mission.events.len());
    for event in &mission.events {
        let transition = lowering.event(event, &states, root, &finals, &mut bodies);
        events.append(transition, event.name_span);
    }
    Module {
        name: mission.name.clone(),
        states,
        conditions: lowering.conditions,
        actions: lowering.actions,
        bodies,
        events,
        root,
        finals,
        labels: mission.labels.iter().map(|l| l.name.clone()).collect(),
        task_paths: (0..n as u32).map(|t| mission.path(TaskId(t))).collect(),
    }
}

fn state_of(task: TaskId) -> Handle<State> {
    Handle::new(task.0 + 1)
}

fn skills_on(skills: &[SkillUse]) -> Vec<Effect> {
    let mut seen = Vec::with_capacity(skills.len());
    for s in skills {
        if !seen.contains(&s.skill) {
            seen.push(s.skill);
        }
    }
    seen.into_iter().map(Effect::SkillOn).collect()
}

fn skills_off(skills: &[SkillUse]) -> Vec<Effect> {
    skills_on(skills)
        .into_iter()
        .rev()
        .map(|e| match e {
            Effect::SkillOn(s) | Effect::SkillOff(s) => Effect::SkillOff(s),
        })
        .collect()
}

/// Sets every state's sequence transition to its next sibling.
fn link_siblings(states: &mut Arena<State>) {
    for s in states.handles() {
        let count = match &states[s].kind {
            StateKind::Compound(children) => children.len(),
            StateKind::Leaf(_) | StateKind::Final(_) => 0,
        };
        for i in 1..count {
            if let StateKind::Compound(c) = &states[s].kind {
                let (from, to) = (c[i - 1], c[i]);
                states[from].next = Some(to);
            }
        }
    }
}

struct Lowering<'a> {
    profile: &'a Profile,
    conditions: Arena<Condition>,
    actions: Arena<ActionCall>,
}

impl Lowering<'_> {
    fn task(&mut self, id: TaskId, task: &mission::Task) -> State {
        let kind = match &task.body {
            Body::Action(action) => StateKind::Leaf(self.action(action)),
            Body::Tasks(children) => {
                StateKind::Compound(children.iter().map(|t| state_of(*t)).collect())
            }
        };
        State {
            name: task.name.clone(),
            tasks: smallvec![id],
            parent: Some(task.parent.map_or(Handle::new(0), state_of)),
            kind,
            guard: task.conditions.iter().map(|c| self.condition(c)).collect(),
            repeat: task.repeat.map_or(1, |r| r.times.max(1)),
            entry: skills_on(&task.skills),
            exit: skills_off(&task.skills),
            next: None,
        }
    }

    fn action(&mut self, action: &mission::Action) -> Handle<ActionCall> {
        self.actions.append(
            ActionCall {
                action: action.action,
                arguments: action.arguments.clone(),
            },
            action.name_span,
        )
    }

    fn condition(&mut self, condition: &mission::Condition) -> Handle<Condition> {
        let (lowered, span) = match condition {
            mission::Condition::Compare {
                parameter,
                comparison,
                value,
                span,
            } => {
                let lowered = match value {
                    CondValue::Task(task) => Condition::InState {
                        state: state_of(*task),
                        negated: *comparison != mission::Comparison::Equal,
                    },
                    CondValue::Number(x) => compare(*parameter, *comparison, Value::Number(*x)),
                    CondValue::Enum(i) => compare(*parameter, *comparison, Value::Enum(*i)),
                    CondValue::Bool(b) => compare(*parameter, *comparison, Value::Bool(*b)),
                };
                debug_assert!(
                    !matches!(value, CondValue::Task(_))
                        || self.profile.parameter(*parameter).source == Source::CurrentTask
                        || self.profile.parameter(*parameter).ty == crate::profile::ParamType::Task
                );
                (lowered, *span)
            }
            mission::Condition::Known { label, known, span } => (
                Condition::Known {
                    label: *label,
                    known: *known,
                },
                *span,
            ),
            mission::Condition::CurrentTask { task, span } => (
                Condition::InState {
                    state: state_of(*task),
                    negated: false,
                },
                *span,
            ),
        };
        self.conditions.append(lowered, span)
    }

    fn event(
        &mut self,
        event: &mission::Event,
        states: &Arena<State>,
        root: Handle<State>,
        finals: &[Handle<State>; 3],
        bodies: &mut Arena<HandlerBody>,
    ) -> EventTransition {
        let conditions: Vec<Handle<Condition>> =
            event.conditions.iter().map(|c| self.condition(c)).collect();
        let (scope, scope_condition, guard) = self.scope(&conditions, states, root);
        let body = bodies.append(
            HandlerBody {
                actions: event.actions.iter().map(|a| self.action(a)).collect(),
            },
            event.span,
        );
        let named = (scope != root).then_some(scope);
        let termination = match event.termination.mode {
            Mode::NextTask => Termination::Next,
            Mode::Continue => Termination::Continue,
            Mode::RepeatTask => Termination::Repeat(named),
            Mode::AbortTask => Termination::Abort(named),
            Mode::JumpToTask => match event.termination.target {
                Some(task) => Termination::Jump(state_of(task)),
                None => Termination::Final(finals[Outcome::Aborted as usize]),
            },
            Mode::AbortMission => Termination::Final(finals[Outcome::Aborted as usize]),
            Mode::EndMission => Termination::Final(finals[Outcome::Completed as usize]),
        };
        EventTransition {
            name: event.name.clone(),
            scope,
            scope_condition,
            guard,
            body,
            termination,
            termination_span: event.termination.span,
        }
    }

    /// The event's scope: the innermost of its `currentTask` states when they are nested (each
    /// inside the next); the others stay in the guard, where a contradiction is found later.
    fn scope(
        &self,
        conditions: &[Handle<Condition>],
        states: &Arena<State>,
        root: Handle<State>,
    ) -> (
        Handle<State>,
        Option<Handle<Condition>>,
        Vec<Handle<Condition>>,
    ) {
        let within = |inner: Handle<State>, outer: Handle<State>| {
            std::iter::successors(Some(inner), |s| states[*s].parent).any(|s| s == outer)
        };
        let mut scope = root;
        let mut scope_condition = None;
        let mut guard = Vec::with_capacity(conditions.len());
        for &c in conditions {
            match self.conditions[c] {
                Condition::InState {
                    state,
                    negated: false,
                } if within(state, scope) => {
                    scope = state;
                    scope_condition = Some(c);
                }
                Condition::InState {
                    state,
                    negated: false,
                } if within(scope, state) => {}
                Condition::InState { .. }
                | Condition::Compare { .. }
                | Condition::Known { .. }
                | Condition::Const(_) => guard.push(c),
            }
        }
        (scope, scope_condition, guard)
    }
}

fn compare(
    parameter: crate::profile::ParameterId,
    comparison: mission::Comparison,
    value: Value,
) -> Condition {
    Condition::Compare {
        parameter,
        comparison,
        value,
    }
}
