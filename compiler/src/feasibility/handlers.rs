//! Event handlers, checked from the worst state in their scope: the event may fire during any
//! action of the tasks it watches, so its actions are checked from the flight before and after
//! each of them, with the lowest battery met anywhere in the scope. A handler's finding is
//! reported once, on its action, with the task during which the event fires.

use super::action::{Checker, Checks};
use super::report::{Place, Reporter};
use super::walk::Record;
use std::collections::BTreeSet;

/// Distinct starting points checked per event at most (the first ones met).
const MAX_STARTS: usize = 512;

pub fn check(cx: &Checker<'_>, records: &[Record], out: &mut Reporter) {
    let module = cx.module;
    for (e, event) in module.events.iter() {
        let body = &module.bodies[event.body];
        if body.actions.is_empty() {
            continue;
        }
        let scope: Vec<&Record> = records
            .iter()
            .filter(|r| !r.flight.lost && module.is_within(r.leaf, event.scope))
            .collect();
        let Some(lowest) = scope
            .iter()
            .map(|r| r.flight.state.battery)
            .min_by(f64::total_cmp)
        else {
            continue;
        };
        // Below the reserve the main line has reported the battery already.
        let checks = Checks {
            battery: lowest > cx.limits.reserve,
        };
        let mut seen = BTreeSet::new();
        for r in scope {
            if !seen.insert(key(r)) {
                continue;
            }
            if seen.len() > MAX_STARTS {
                break;
            }
            let mut flight = r.flight.clone();
            flight.state.battery = lowest;
            let place = Place::Handler {
                event: e,
                during: r.leaf,
            };
            for &call in &body.actions {
                cx.perform(&mut flight, call, place, checks, out);
            }
        }
    }
}

/// What a handler's checks depend on in a start.
fn key(r: &Record) -> Vec<u64> {
    let f = &r.flight;
    let s = &f.state;
    let mut k: Vec<u64> = s.position.iter().map(|x| x.to_bits()).collect();
    k.push(f.heading.to_bits());
    k.push(
        u64::from(s.airborne)
            | u64::from(s.avoid_obstacles) << 1
            | u64::from(s.carrying) << 2
            | u64::from(s.active_skills) << 3,
    );
    for l in &f.labels {
        match l {
            Some(p) => k.extend(p.iter().map(|x| x.to_bits())),
            None => k.push(u64::MAX),
        }
    }
    k
}
