//! The main line: the mission as it flies when no event fires, from the world's start through
//! the task tree in order. A task with conditions is taken (its path is the main line; skipping
//! it would leave more battery and less time, so the worst case is the path through it); a
//! repeat runs its body as many times, and once two runs in a row end in the same place the
//! runs whose battery stays clear of the reserve are accounted at once, not walked. After every
//! action: can the vehicle still return to its take-off point and land (TML1007)?
//!
//! The same walk goes on after a handler ([`Walk::after`]): from where the handler's termination
//! sends the flight (the interrupted leaf's next run, a task entered afresh, a jump's target),
//! with the state the handler left, to the mission's end, within a budget of actions.

use super::action::{Checker, Checks};
use super::motion::WalkState;
use super::report::{self, Place, Reporter, Site, Start};
use crate::ir::{
    ActionCall, Effect, EventTransition, Handle, State as IrState, StateKind, Termination,
};
use std::collections::BTreeMap;
use tml_vehicle::feasibility as model;

/// Actions checked from a known position at most; beyond, the position counts as not known.
const MAX_STEPS: usize = 100_000;

/// An active state: a run of it is under way, `left` more to come.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frame {
    pub state: Handle<IrState>,
    pub left: u32,
}

/// The flight before and after an action of the main line.
pub struct Record {
    pub leaf: Handle<IrState>,
    pub flight: WalkState,
    /// The active states, the root first and the leaf last.
    pub path: Vec<Frame>,
    /// After the action (an event firing then finds it done).
    pub done: bool,
}

pub struct Walk<'c> {
    cx: &'c Checker<'c>,
    pub flight: WalkState,
    /// How many states hold each skill on, by skill.
    skills: Vec<u32>,
    pub records: Vec<Record>,
    pub report: Reporter,
    battery_out: bool,
    return_reported: bool,
    pub steps: usize,
    returns: BTreeMap<[u64; 5], Option<f64>>,
    /// The active states, as [`Record::path`].
    path: Vec<Frame>,
    /// After a handler: the event and the task it fired during; records are not kept.
    after: Option<(Handle<EventTransition>, Handle<IrState>)>,
    /// After a handler: actions walked at most; beyond, the walk stops.
    limit: usize,
    pub stopped: bool,
}

impl<'c> Walk<'c> {
    pub fn new(cx: &'c Checker<'c>, flight: WalkState) -> Self {
        Walk {
            cx,
            flight,
            skills: vec![0; cx.profile.skills.len()],
            records: Vec::new(),
            report: Reporter::default(),
            battery_out: false,
            return_reported: false,
            steps: 0,
            returns: BTreeMap::new(),
            path: Vec::new(),
            after: None,
            limit: usize::MAX,
            stopped: false,
        }
    }

    /// A walk of what follows when `event` fires during `during`, from the state its handler
    /// left, of `limit` actions at most.
    pub fn after(
        cx: &'c Checker<'c>,
        flight: WalkState,
        event: Handle<EventTransition>,
        during: Handle<IrState>,
        limit: usize,
    ) -> Self {
        let battery_out = flight.state.battery < cx.limits.reserve;
        Walk {
            after: Some((event, during)),
            limit,
            battery_out,
            ..Walk::new(cx, flight)
        }
    }

    pub fn run(&mut self) {
        self.state(self.cx.module.root);
    }

    fn state(&mut self, s: Handle<IrState>) {
        self.runs(s, self.cx.module.states[s].repeat.max(1));
    }

    /// `n` runs of `s`.
    fn runs(&mut self, s: Handle<IrState>, n: u32) {
        let mut done = 0;
        let mut last: Option<WalkState> = None;
        while done < n && !self.stopped {
            self.path.push(Frame {
                state: s,
                left: n - done - 1,
            });
            self.once(s);
            self.path.pop();
            done += 1;
            let now = self.flight.clone();
            if let Some(before) = last.replace(now.clone())
                && done < n
                && same_place(&before, &now)
            {
                let skipped = self.skippable(&before, &now, n - done);
                let k = f64::from(skipped);
                self.flight.state.battery -= (before.state.battery - now.state.battery) * k;
                self.flight.state.time += (now.state.time - before.state.time) * k;
                done += skipped;
                last = None;
            }
        }
    }

    /// How many of the `left` runs can be accounted without walking: all but the last when the
    /// battery no longer matters, else those that leave two runs' drain above the reserve.
    fn skippable(&self, before: &WalkState, now: &WalkState, left: u32) -> u32 {
        let drain = before.state.battery - now.state.battery;
        let above = now.state.battery - self.cx.limits.reserve;
        if self.battery_out || drain <= 0.0 || above <= 0.0 || now.lost {
            return left - 1;
        }
        let runs = (above / drain).floor() - 2.0;
        if runs <= 0.0 {
            0
        } else {
            (runs.min(f64::from(left - 1))) as u32
        }
    }

    fn once(&mut self, s: Handle<IrState>) {
        let module = self.cx.module;
        let state = &module.states[s];
        self.effects(&state.entry);
        match &state.kind {
            StateKind::Compound(children) => {
                for &c in children {
                    self.state(c);
                }
            }
            StateKind::Leaf(call) => self.leaf(s, *call),
            StateKind::Final(_) => {}
        }
        self.effects(&state.exit);
    }

    fn effects(&mut self, effects: &[Effect]) {
        for e in effects {
            let (skill, on) = match *e {
                Effect::SkillOn(k) => (k, true),
                Effect::SkillOff(k) => (k, false),
            };
            if let Some(n) = self.skills.get_mut(skill.0 as usize) {
                *n = if on { *n + 1 } else { n.saturating_sub(1) };
            }
        }
        self.cx.set_skills(&mut self.flight.state, &self.skills);
    }

    fn leaf(&mut self, leaf: Handle<IrState>, call: Handle<ActionCall>) {
        if self.stopped || self.steps >= self.limit {
            self.stopped = true;
            return;
        }
        self.steps += 1;
        if self.steps > MAX_STEPS {
            self.flight.lost = true;
        }
        self.record(leaf, false);
        let checks = Checks {
            battery: !self.battery_out,
        };
        let place = self.place(leaf);
        self.battery_out |=
            self.cx
                .perform(&mut self.flight, call, place, checks, &mut self.report);
        self.record(leaf, true);
        self.can_return(leaf, call);
    }

    /// Keeps the flight for the handlers' checks, which start only from known positions: once
    /// the position is lost (always, without a world) there is nothing to keep.
    fn record(&mut self, leaf: Handle<IrState>, done: bool) {
        if self.after.is_none() && !self.flight.lost {
            self.records.push(Record {
                leaf,
                flight: self.flight.clone(),
                path: self.path.clone(),
                done,
            });
        }
    }

    fn place(&self, leaf: Handle<IrState>) -> Place {
        match self.after {
            Some((event, during)) => Place::After {
                event,
                during,
                task: leaf,
            },
            None => Place::Task(leaf),
        }
    }

    /// Walks on from `from` once a handler ends with `termination` (S11 of
    /// `docs/semantics.md`), to the mission's end; a final state ends it at once.
    pub fn follow(&mut self, from: &Record, termination: Termination) {
        let module = self.cx.module;
        let mut stack = from.path.clone();
        self.skills.iter_mut().for_each(|n| *n = 0);
        for f in &stack {
            self.effects(&module.states[f.state].entry);
        }
        let leaf = from.leaf;
        match termination {
            Termination::Next => self.run_done(&mut stack),
            Termination::Continue => {
                // A preempted action is requested again; one that was done is as NEXT.
                if let (false, StateKind::Leaf(call)) = (from.done, &module.states[leaf].kind) {
                    self.leaf(leaf, *call);
                }
                self.run_done(&mut stack);
            }
            Termination::Repeat(task) => {
                let task = task.unwrap_or(leaf);
                if self.leave(&mut stack, task) {
                    self.state(task);
                    self.unwind(&mut stack, task);
                }
            }
            Termination::Abort(task) => {
                let task = task.unwrap_or(leaf);
                if self.leave(&mut stack, task) {
                    self.unwind(&mut stack, task);
                }
            }
            Termination::Jump(target) => {
                self.enter_above(&mut stack, target);
                self.state(target);
                self.unwind(&mut stack, target);
            }
            Termination::Final(_) => {}
        }
    }

    /// The innermost active state's run is done: its runs left, then what follows it.
    fn run_done(&mut self, stack: &mut Vec<Frame>) {
        let module = self.cx.module;
        let Some(f) = stack.pop() else {
            return;
        };
        self.effects(&module.states[f.state].exit);
        self.runs(f.state, f.left);
        self.unwind(stack, f.state);
    }

    /// `child` of the innermost active state is done: its later siblings, then the runs left
    /// of each active state, innermost first, each followed by its own later siblings.
    fn unwind(&mut self, stack: &mut Vec<Frame>, child: Handle<IrState>) {
        let module = self.cx.module;
        let mut child = child;
        while let Some(&top) = stack.last() {
            let siblings = module.children(top.state);
            let at = siblings.iter().position(|&c| c == child);
            for &s in &siblings[at.map_or(siblings.len(), |i| i + 1)..] {
                self.state(s);
            }
            stack.pop();
            self.effects(&module.states[top.state].exit);
            self.runs(top.state, top.left);
            child = top.state;
        }
    }

    /// Leaves the active states up to and including `task`; false when it is not active.
    fn leave(&mut self, stack: &mut Vec<Frame>, task: Handle<IrState>) -> bool {
        let module = self.cx.module;
        if !stack.iter().any(|f| f.state == task) {
            return false;
        }
        while let Some(f) = stack.pop() {
            self.effects(&module.states[f.state].exit);
            if f.state == task {
                break;
            }
        }
        true
    }

    /// A jump to `target`: leaves the active states that are not its ancestors, then enters
    /// those of its ancestors not active, outermost first, at their first run.
    fn enter_above(&mut self, stack: &mut Vec<Frame>, target: Handle<IrState>) {
        let module = self.cx.module;
        let above = |s: Handle<IrState>| s != target && module.is_within(target, s);
        while let Some(f) = stack.last().copied()
            && !above(f.state)
        {
            stack.pop();
            self.effects(&module.states[f.state].exit);
        }
        let mut missing: Vec<Handle<IrState>> = module
            .ancestry(target)
            .skip(1)
            .take_while(|&a| !stack.iter().any(|f| f.state == a))
            .collect();
        missing.reverse();
        for a in missing {
            self.effects(&module.states[a].entry);
            stack.push(Frame {
                state: a,
                left: module.states[a].repeat.max(1) - 1,
            });
        }
    }

    /// TML1007, where it first happens.
    fn can_return(&mut self, leaf: Handle<IrState>, call: Handle<ActionCall>) {
        let f = &self.flight;
        let Some(home) = f.home else {
            return;
        };
        if self.battery_out || self.return_reported || f.lost || !f.state.airborne {
            return;
        }
        let s = f.state;
        let key = [
            s.position[0].to_bits(),
            s.position[1].to_bits(),
            s.position[2].to_bits(),
            u64::from(s.avoid_obstacles) | u64::from(s.carrying) << 1,
            u64::from(s.active_skills),
        ];
        let cx = self.cx;
        let needed = *self
            .returns
            .entry(key)
            .or_insert_with(|| model::return_drain(cx.world, &cx.present, &cx.limits, &s, home));
        let left = s.battery - cx.limits.reserve;
        if needed.is_some_and(|n| n <= left) {
            return;
        }
        let module = cx.module;
        let name = cx
            .profile
            .actions
            .get(module.actions[call].action.0 as usize)
            .map_or("?", |a| a.name.as_str());
        let site = Site {
            name,
            span: module.actions.span(call),
            place: self.place(leaf),
            state: Start::After(s),
        };
        let reserve = cx.limits.reserve;
        self.report.push(report::no_return(
            module, &site, home, needed, left, reserve,
        ));
        self.return_reported = true;
    }
}

/// Whether two runs of a repeat end alike, but for the battery and the time.
fn same_place(a: &WalkState, b: &WalkState) -> bool {
    let (s, t) = (&a.state, &b.state);
    let close = |p: [f64; 3], q: [f64; 3]| p.iter().zip(&q).all(|(x, y)| (x - y).abs() < 1e-9);
    close(s.position, t.position)
        && (a.heading - b.heading).abs() < 1e-9
        && (s.airborne, s.carrying, s.avoid_obstacles, s.active_skills)
            == (t.airborne, t.carrying, t.avoid_obstacles, t.active_skills)
        && a.lost == b.lost
        && a.home == b.home
        && a.labels == b.labels
}
