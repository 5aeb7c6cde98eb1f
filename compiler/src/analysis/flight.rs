//! TML0803 and TML0804: where the vehicle may be when it completes the mission, and when it
//! is asked to fly.
//!
//! A may-analysis over the live control-flow graph: each node holds the set of flight states
//! the vehicle may be in there. It starts on the ground; TAKE_OFF puts it in the air (from its
//! request: a handler that fires while it runs finds the vehicle leaving the ground), LAND on the
//! ground (once done: while it runs the vehicle is still in the air). An action that needs the
//! air (GO_TO_POINT, STABILIZE...) reached while the vehicle may be on the ground is TML0804;
//! after reporting it the analysis takes the vehicle as flying but "recovered", so one missing
//! take-off is reported once, and the end of that path is not reported as airborne. Reaching
//! `completed` (the end of the task tree, or END_MISSION) possibly in the air is TML0803;
//! ABORT_MISSION is not checked. Each state remembers the TAKE_OFF or LAND that first produced
//! it, to point at.

use super::cfg::{Cfg, Edge, Node, node};
use super::tree::{NONE, Tree};
use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::ir::{ActionCall, Handle, Module, Outcome, StateKind, Termination};
use crate::profile::{FlightClass, Profile};
use petgraph::visit::EdgeRef;
use std::collections::VecDeque;

/// Never taken off.
const GROUND: u8 = 1;
/// Landed after flying.
const LANDED: u8 = 2;
const AIR: u8 = 4;
/// Asked to fly while on the ground (already reported).
const RECOVERED: u8 = 8;
const ON_GROUND: u8 = GROUND | LANDED;

#[derive(Clone, Copy)]
struct State {
    bits: u8,
    /// The TAKE_OFF that put the vehicle in the air, when `bits` has AIR.
    took_off: u32,
    /// The LAND that put it on the ground, when `bits` has LANDED.
    landed: u32,
}

const UNREACHED: State = State {
    bits: 0,
    took_off: NONE,
    landed: NONE,
};

impl State {
    /// Adds `other`; whether anything was new.
    fn join(&mut self, other: State) -> bool {
        let new = other.bits & !self.bits;
        if new == 0 {
            return false;
        }
        if new & AIR != 0 {
            self.took_off = other.took_off;
        }
        if new & LANDED != 0 {
            self.landed = other.landed;
        }
        self.bits |= other.bits;
        true
    }

    /// The action requested (while it runs).
    fn request(self, flight: FlightClass, a: Handle<ActionCall>) -> State {
        if self.bits == 0 {
            return self;
        }
        match flight {
            FlightClass::TakeOff => State {
                bits: AIR,
                took_off: a.index() as u32,
                landed: NONE,
            },
            FlightClass::Airborne if self.bits & ON_GROUND != 0 => State {
                bits: (self.bits & !ON_GROUND) | RECOVERED,
                ..self
            },
            FlightClass::Airborne | FlightClass::Land | FlightClass::Any => self,
        }
    }

    /// The action done.
    fn done(self, flight: FlightClass, a: Handle<ActionCall>) -> State {
        match flight {
            FlightClass::Land if self.bits != 0 => State {
                bits: LANDED,
                took_off: NONE,
                landed: a.index() as u32,
            },
            FlightClass::Land | FlightClass::TakeOff | FlightClass::Airborne | FlightClass::Any => {
                self.request(flight, a)
            }
        }
    }
}

struct Flow<'a> {
    module: &'a Module,
    profile: &'a Profile,
    cfg: &'a Cfg,
}

impl Flow<'_> {
    fn flight(&self, a: Handle<ActionCall>) -> FlightClass {
        self.profile
            .actions
            .get(self.module.actions[a].action.0 as usize)
            .map_or(FlightClass::Any, |def| def.flight)
    }

    fn leaf_action(&self, s: Handle<crate::ir::State>) -> Option<Handle<ActionCall>> {
        match self.module.states[s].kind {
            StateKind::Leaf(a) => Some(a),
            StateKind::Compound(_) | StateKind::Final(_) => None,
        }
    }

    fn handler(&self, e: Handle<crate::ir::EventTransition>, mut f: State) -> State {
        let body = self.module.events[e].body;
        for &a in &self.module.bodies[body].actions {
            let flight = self.flight(a);
            f = f.request(flight, a).done(flight, a);
        }
        f
    }

    fn transfer(&self, edge: Edge, from: Node, f: State) -> State {
        match edge {
            Edge::Request(s) => self
                .leaf_action(s)
                .map_or(f, |a| f.request(self.flight(a), a)),
            Edge::Done(s) => self.leaf_action(s).map_or(f, |a| f.done(self.flight(a), a)),
            Edge::Handler(e) => self.handler(e, f),
            Edge::Finish(e) => match from {
                Node::Running(s) => {
                    let done = self.leaf_action(s).map_or(f, |a| f.done(self.flight(a), a));
                    self.handler(e, done)
                }
                Node::Entry(_) | Node::Exit(_) | Node::End | Node::Hub(_) => self.handler(e, f),
            },
            Edge::Resume(e) => {
                let after = self.handler(e, f);
                match from {
                    Node::Running(s) => self
                        .leaf_action(s)
                        .map_or(after, |a| after.request(self.flight(a), a)),
                    Node::Entry(_) | Node::Exit(_) | Node::End | Node::Hub(_) => after,
                }
            }
            Edge::Flow | Edge::Enter(_) | Edge::Repeat | Edge::Fire(_) => f,
        }
    }

    fn solve(&self, start: u32) -> Vec<State> {
        let graph = &self.cfg.graph;
        let mut states = vec![UNREACHED; graph.node_count()];
        let mut queued = vec![false; graph.node_count()];
        let mut work = VecDeque::new();
        states[start as usize] = State {
            bits: GROUND,
            ..UNREACHED
        };
        work.push_back(node(start));
        while let Some(n) = work.pop_front() {
            queued[n.index()] = false;
            let f = states[n.index()];
            for e in graph.edges(n) {
                if !self.cfg.live(*e.weight()) {
                    continue;
                }
                let out = self.transfer(*e.weight(), graph[n], f);
                let t = e.target().index();
                if states[t].join(out) && !queued[t] {
                    queued[t] = true;
                    work.push_back(e.target());
                }
            }
        }
        states
    }
}

pub fn report(
    module: &Module,
    profile: &Profile,
    tree: &Tree,
    cfg: &Cfg,
    out: &mut Vec<Diagnostic>,
) {
    let flow = Flow {
        module,
        profile,
        cfg,
    };
    let states = flow.solve(tree.entry(module.root));
    let action = |i: u32| Handle::<ActionCall>::new(i);
    for &leaf in &tree.leaves {
        let Some(a) = flow.leaf_action(leaf) else {
            continue;
        };
        let f = states[tree.entry(leaf) as usize];
        if !cfg.is_dead(leaf) && flow.flight(a) == FlightClass::Airborne && f.bits & ON_GROUND != 0
        {
            out.push(grounded(module, profile, a, f, None));
        }
    }
    for (e, event) in module.events.iter() {
        let mut f = UNREACHED;
        let mut first = None;
        for &leaf in cfg.fires(e) {
            let at = states[tree.running(leaf) as usize];
            if at.bits & ON_GROUND != 0 && first.is_none() {
                first = Some(leaf);
            }
            f.join(at);
        }
        if f.bits == 0 {
            continue;
        }
        for &a in &module.bodies[event.body].actions {
            let flight = flow.flight(a);
            if flight == FlightClass::Airborne && f.bits & ON_GROUND != 0 {
                let during = first.map(|l| module.state_path(l).to_string());
                out.push(grounded(module, profile, a, f, Some((&event.name, during))));
            }
            f = f.request(flight, a).done(flight, a);
        }
        let completes = matches!(event.termination, Termination::Final(s) if s == module.final_state(Outcome::Completed));
        if completes && f.bits & AIR != 0 {
            let mut d = Diagnostic::new(
                codes::ENDS_AIRBORNE,
                "the mission may complete with the vehicle in the air",
                event.termination_span,
            )
            .with_primary_message(format!(
                "event `{}` ends the mission here, maybe before landing",
                event.name
            ))
            .with_help("add `<action name=\"LAND\"/>` as the event's last action");
            if f.took_off != NONE {
                d = d.with_label(
                    module.actions.span(action(f.took_off)),
                    "the vehicle takes off here",
                );
            }
            out.push(d);
        }
    }
    let end = states[tree.end() as usize];
    if end.bits & AIR != 0 {
        let span = if end.took_off != NONE {
            module.actions.span(action(end.took_off))
        } else {
            module.states.span(module.root)
        };
        let mut d = Diagnostic::new(
            codes::ENDS_AIRBORNE,
            "the mission may complete with the vehicle in the air",
            span,
        )
        .with_primary_message(
            "the vehicle takes off here, and on some path no LAND follows before the mission ends",
        );
        let skippable: Vec<_> = skippable_landings(&flow, tree, &states).take(2).collect();
        for &(condition, landing) in &skippable {
            d = d.with_label(
                module.conditions.span(condition),
                format!(
                    "when this is false, `{}` is skipped",
                    module.state_path(landing)
                ),
            );
        }
        d = d.with_note("the mission is complete after its last task (or at END_MISSION), and the vehicle should then be on the ground");
        out.push(if skippable.is_empty() {
            d.with_help("end the mission with a task that lands: `<task name=\"Land\"><action name=\"LAND\"/></task>`")
        } else {
            d.with_help("land on every path: drop the condition from the landing, or end the mission with a LAND that has none")
        });
    }
}

/// LAND leaves reached in the air that a guard may skip: the guard's first condition (of the
/// leaf or its innermost guarded ancestor) and the leaf.
fn skippable_landings<'a>(
    flow: &'a Flow,
    tree: &'a Tree,
    states: &'a [State],
) -> impl Iterator<Item = (Handle<crate::ir::Condition>, Handle<crate::ir::State>)> + 'a {
    let m = flow.module;
    tree.leaves.iter().filter_map(move |&leaf| {
        let a = flow.leaf_action(leaf)?;
        let landing = flow.flight(a) == FlightClass::Land
            && states[tree.entry(leaf) as usize].bits & AIR != 0;
        if !landing || flow.cfg.is_dead(leaf) {
            return None;
        }
        let guarded = m.ancestry(leaf).find(|s| !m.states[*s].guard.is_empty())?;
        Some((m.states[guarded].guard[0], leaf))
    })
}

/// TML0804 at action `a`, reached in state `f`; `in_event` names the event and the task during
/// which it may fire on the ground.
fn grounded(
    module: &Module,
    profile: &Profile,
    a: Handle<ActionCall>,
    f: State,
    in_event: Option<(&str, Option<String>)>,
) -> Diagnostic {
    let name = profile
        .actions
        .get(module.actions[a].action.0 as usize)
        .map_or("the action", |def| def.name.as_str());
    let before = f.bits & GROUND != 0;
    let when = if before {
        "before the vehicle has taken off"
    } else {
        "after the vehicle has landed"
    };
    let what = match &in_event {
        Some((event, _)) => format!("event `{event}`'s `{name}`"),
        None => format!("`{name}`"),
    };
    let mut d = Diagnostic::new(
        codes::GROUNDED_MOVE,
        format!("{what} may run {when}"),
        module.actions.span(a),
    )
    .with_primary_message(format!(
        "`{name}` needs the vehicle in the air, but it may be on the ground here"
    ));
    if !before && f.landed != NONE {
        d = d.with_label(
            module.actions.span(Handle::new(f.landed)),
            "the vehicle lands here",
        );
    }
    if let Some((event, Some(task))) = &in_event {
        d = d.with_note(format!(
            "`{event}` may fire while `{task}` runs, with the vehicle on the ground"
        ));
    }
    if before {
        d = d.with_note("the vehicle starts on the ground, and only TAKE_OFF puts it in the air");
    }
    if let Some((_, Some(task))) = in_event {
        d.with_help(format!(
            "let the event watch only tasks that fly (a `currentTask` condition), or take off before `{task}`"
        ))
    } else if before {
        d.with_help("take off first: put a task with `<action name=\"TAKE_OFF\"/>` before it")
    } else {
        d.with_help("take off again before it, or move the LAND after it")
    }
}
