//! The main line: the mission as it flies when no event fires, from the world's start through
//! the task tree in order. A task with conditions is taken (its path is the main line; skipping
//! it would leave more battery and less time, so the worst case is the path through it); a
//! repeat runs its body as many times, and once two runs in a row end in the same place the
//! runs whose battery stays clear of the reserve are accounted at once, not walked. After every
//! action: can the vehicle still return to its take-off point and land (TML1007)?

use super::action::{Checker, Checks};
use super::motion::Flight;
use super::report::{self, Place, Reporter, Site};
use crate::ir::{ActionCall, Effect, Handle, State as IrState, StateKind};
use std::collections::BTreeMap;
use tml_sim::feasibility as model;

/// Actions checked from a known position at most; beyond, the position counts as not known.
const MAX_STEPS: usize = 100_000;

/// The flight before and after an action of the main line.
pub struct Record {
    pub leaf: Handle<IrState>,
    pub flight: Flight,
}

pub struct Walk<'c> {
    cx: &'c Checker<'c>,
    pub flight: Flight,
    /// How many states hold each skill on, by skill.
    skills: Vec<u32>,
    pub records: Vec<Record>,
    pub report: Reporter,
    battery_out: bool,
    return_reported: bool,
    steps: usize,
    returns: BTreeMap<[u64; 5], Option<f64>>,
}

impl<'c> Walk<'c> {
    pub fn new(cx: &'c Checker<'c>, flight: Flight) -> Self {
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
        }
    }

    pub fn run(&mut self) {
        self.state(self.cx.module.root);
    }

    fn state(&mut self, s: Handle<IrState>) {
        let n = self.cx.module.states[s].repeat.max(1);
        let mut done = 0;
        let mut last: Option<Flight> = None;
        while done < n {
            self.once(s);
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
    fn skippable(&self, before: &Flight, now: &Flight, left: u32) -> u32 {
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
        self.steps += 1;
        if self.steps > MAX_STEPS {
            self.flight.lost = true;
        }
        self.records.push(Record {
            leaf,
            flight: self.flight.clone(),
        });
        let checks = Checks {
            battery: !self.battery_out,
        };
        let place = Place::Task(leaf);
        self.battery_out |=
            self.cx
                .perform(&mut self.flight, call, place, checks, &mut self.report);
        self.records.push(Record {
            leaf,
            flight: self.flight.clone(),
        });
        self.can_return(leaf, call);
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
            place: Place::Task(leaf),
            state: format!(
                "after it the vehicle is at {} with {:.2} % of battery, AVOID_OBSTACLES {}",
                report::show(s.position),
                s.battery,
                if s.avoid_obstacles { "on" } else { "off" }
            ),
        };
        let reserve = cx.limits.reserve;
        self.report.push(report::no_return(
            module, &site, home, needed, left, reserve,
        ));
        self.return_reported = true;
    }
}

/// Whether two runs of a repeat end alike, but for the battery and the time.
fn same_place(a: &Flight, b: &Flight) -> bool {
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
