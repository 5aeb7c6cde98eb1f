//! The back end: a state machine ([`ir::Module`]) into a `tml_runtime::Program`, the flat tables
//! that the runtime encodes (`docs/bytecode.md`), verifies and runs.
//!
//! As in naga, a back end only reads the IR. The optimizer may leave holes in the arenas and
//! states out of order, so program indices are assigned by walking the task tree: the root is
//! state 0 and the others follow in depth-first order, the order `docs/semantics.md` runs them
//! in. Every other table is filled in the order that walk (then the events, in priority order)
//! first meets its entries, so the same module always gives the same program, in the layout the
//! binary reader rebuilds (`read(write(p)) == p`). Conditions and calls are emitted once per IR
//! node: the calls of a body the optimizer shared stay shared.

mod debug;
#[cfg(test)]
mod tests;
mod vocabulary;

pub use debug::DebugInput;

use crate::ir::{self, Handle, Module, StateKind};
use crate::mission::Comparison;
use crate::profile::Profile;
use tml_runtime::program::{self as rt, NONE, Program, Range};
use vocabulary::Pools;

/// The program for a module; with `debug`, its debug section (names and source locations).
pub fn emit(module: &Module, profile: &Profile, debug: Option<&DebugInput<'_>>) -> Program {
    let mut emitter = Emitter {
        module,
        pools: Pools::new(profile),
        program: Program::default(),
        states: vec![NONE; module.states.len()],
        conditions: vec![NONE; module.conditions.len()],
        calls: vec![NONE; module.actions.len()],
        spans: debug::Spans::default(),
        state_tasks: Vec::with_capacity(module.states.len()),
    };
    let tree = module.tree();
    for (i, s) in tree.iter().enumerate() {
        emitter.states[s.index()] = i as u32;
    }
    for &s in &tree {
        emitter.state(s);
    }
    for (e, event) in module.events.iter() {
        emitter.event(e, event);
    }
    let mut program = emitter.program;
    program.labels = module.labels.len() as u32;
    match debug {
        Some(input) => {
            let tasks = emitter.state_tasks;
            program.debug = Some(debug::section(module, input, &emitter.spans, tasks));
        }
        None => program = tml_runtime::binary::strip(&program),
    }
    program
}

struct Emitter<'m, 'p> {
    module: &'m Module,
    pools: Pools<'p>,
    program: Program,
    /// Program indices by IR handle; [`NONE`] for what is not emitted (which the verifier would
    /// refuse, were a validated module ever to refer to it).
    states: Vec<u32>,
    conditions: Vec<u32>,
    calls: Vec<u32>,
    spans: debug::Spans,
    /// By program state: the innermost source task, for the debug section.
    state_tasks: Vec<u32>,
}

impl Emitter<'_, '_> {
    fn state(&mut self, s: Handle<ir::State>) {
        let module = self.module;
        let state = &module.states[s];
        let guard = self.guard(&state.guard);
        let entry = self.effects(&state.entry);
        let exit = self.effects(&state.exit);
        let kind = match &state.kind {
            StateKind::Compound(children) => {
                let start = self.program.children.len();
                for &c in children {
                    self.program.children.push(self.states[c.index()]);
                }
                rt::StateKind::Compound(Range::new(start, children.len()))
            }
            StateKind::Leaf(a) => rt::StateKind::Leaf(self.call(*a)),
            // Never in the task tree (terminations name them, emitted as outcomes); were one
            // there, a compound without children is refused by the verifier.
            StateKind::Final(_) => rt::StateKind::Compound(Range::EMPTY),
        };
        self.program.states.push(rt::State {
            parent: self.state_index(state.parent),
            kind,
            next: self.state_index(state.next),
            repeat: state.repeat,
            guard,
            entry,
            exit,
        });
        self.state_tasks
            .push(state.tasks.last().map_or(NONE, |t| t.0));
        self.spans.states.push(module.states.span(s));
    }

    fn state_index(&self, s: Option<Handle<ir::State>>) -> u32 {
        s.map_or(NONE, |s| self.states[s.index()])
    }

    fn guard(&mut self, guard: &[Handle<ir::Condition>]) -> Range {
        let indices: Vec<u32> = guard.iter().map(|&c| self.condition(c)).collect();
        let start = self.program.guards.len();
        self.program.guards.extend_from_slice(&indices);
        Range::new(start, indices.len())
    }

    fn condition(&mut self, c: Handle<ir::Condition>) -> u32 {
        if self.conditions[c.index()] != NONE {
            return self.conditions[c.index()];
        }
        let condition = match self.module.conditions[c] {
            ir::Condition::Compare {
                parameter,
                comparison,
                value,
            } => rt::Condition::Compare {
                parameter: self.pools.parameter(&mut self.program, parameter),
                comparison: compare(comparison),
                value: match value {
                    ir::Value::Number(x) => {
                        rt::Value::Number(self.pools.number(&mut self.program, x))
                    }
                    ir::Value::Enum(i) => rt::Value::Enum(i as u32),
                    ir::Value::Bool(b) => rt::Value::Bool(b),
                },
            },
            ir::Condition::Known { label, known } => rt::Condition::Known {
                label: label.0,
                known,
            },
            ir::Condition::InState { state, negated } => rt::Condition::InState {
                state: self.states[state.index()],
                negated,
            },
            ir::Condition::Const(b) => rt::Condition::Const(b),
        };
        let index = self.program.conditions.len() as u32;
        self.program.conditions.push(condition);
        self.spans.conditions.push(self.module.conditions.span(c));
        self.conditions[c.index()] = index;
        index
    }

    fn effects(&mut self, effects: &[ir::Effect]) -> Range {
        let start = self.program.effects.len();
        for effect in effects {
            let effect = match *effect {
                ir::Effect::SkillOn(k) => {
                    rt::Effect::SkillOn(self.pools.skill(&mut self.program, k))
                }
                ir::Effect::SkillOff(k) => {
                    rt::Effect::SkillOff(self.pools.skill(&mut self.program, k))
                }
            };
            self.program.effects.push(effect);
        }
        Range::new(start, effects.len())
    }

    fn call(&mut self, a: Handle<ir::ActionCall>) -> u32 {
        if self.calls[a.index()] != NONE {
            return self.calls[a.index()];
        }
        let call = &self.module.actions[a];
        let action = self.pools.action(&mut self.program, call.action);
        let start = self.program.arguments.len();
        for argument in &call.arguments {
            let value = self.pools.argument(&mut self.program, &argument.value);
            self.program.arguments.push(rt::Argument {
                index: argument.index as u32,
                value,
            });
        }
        let index = self.program.calls.len() as u32;
        self.program.calls.push(rt::Call {
            action,
            arguments: Range::new(start, call.arguments.len()),
        });
        self.spans.calls.push(self.module.actions.span(a));
        self.calls[a.index()] = index;
        index
    }

    /// A body's call list, written out for each event (the binary format keeps a body with its
    /// event); the calls themselves are emitted once, so a shared body shares them.
    fn body(&mut self, b: Handle<ir::HandlerBody>) -> Range {
        let calls: Vec<u32> = self.module.bodies[b]
            .actions
            .iter()
            .map(|&a| self.call(a))
            .collect();
        let range = Range::new(self.program.body_calls.len(), calls.len());
        self.program.body_calls.extend_from_slice(&calls);
        range
    }

    fn event(&mut self, e: Handle<ir::EventTransition>, event: &ir::EventTransition) {
        let guard = self.guard(&event.guard);
        let body = self.body(event.body);
        let target = |s: Option<Handle<ir::State>>| self.state_index(s);
        let termination = match event.termination {
            ir::Termination::Next => rt::Termination::Next,
            ir::Termination::Continue => rt::Termination::Continue,
            ir::Termination::Repeat(s) => rt::Termination::Repeat(target(s)),
            ir::Termination::Abort(s) => rt::Termination::Abort(target(s)),
            ir::Termination::Jump(s) => rt::Termination::Jump(target(Some(s))),
            ir::Termination::Final(f) => match self.module.states[f].kind {
                StateKind::Final(outcome) => rt::Termination::End(match outcome {
                    ir::Outcome::Completed => rt::Outcome::Completed,
                    ir::Outcome::Aborted => rt::Outcome::Aborted,
                    ir::Outcome::Failed => rt::Outcome::Failed,
                }),
                // Not a final state (an invalid module): a jump the verifier refuses.
                StateKind::Compound(_) | StateKind::Leaf(_) => rt::Termination::Jump(NONE),
            },
        };
        self.program.events.push(rt::Event {
            scope: self.states[event.scope.index()],
            guard,
            body,
            termination,
        });
        self.spans.events.push(self.module.events.span(e));
    }
}

fn compare(comparison: Comparison) -> rt::Comparison {
    match comparison {
        Comparison::Equal => rt::Comparison::Equal,
        Comparison::NotEqual => rt::Comparison::NotEqual,
        Comparison::Less => rt::Comparison::Less,
        Comparison::LessOrEqual => rt::Comparison::LessOrEqual,
        Comparison::Greater => rt::Comparison::Greater,
        Comparison::GreaterOrEqual => rt::Comparison::GreaterOrEqual,
        Comparison::Includes => rt::Comparison::Includes,
    }
}
