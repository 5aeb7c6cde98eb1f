//! Event handlers, checked from the worst state in their scope: the event may fire during any
//! action of the tasks it watches, so its actions are checked from the flight before and after
//! each of them, with the lowest battery met anywhere in the scope. A handler's finding is
//! reported once, on its action, with the task during which the event fires.
//!
//! Then the flight is followed past each handler ([`follow`]): from each distinct firing point,
//! with the battery the main line has there, the handler is flown and the mission walked on
//! from where its termination leads, to the end. Those paths are walked worst battery first,
//! within a budget of actions for the whole mission.

use super::action::{Checker, Checks};
use super::motion::WalkState;
use super::report::{Place, Reporter};
use super::walk::{Record, Walk};
use crate::codes::{self, Code};
use crate::ir::{EventTransition, Handle, State as IrState};
use std::collections::{BTreeMap, BTreeSet};

/// Distinct starting points checked per event at most (the first ones met).
const MAX_STARTS: usize = 512;
/// Actions walked after handlers at most, over all the paths of a mission.
pub const BUDGET: usize = 100_000;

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

/// A path after a handler: where the event fires and the flight the handler leaves.
struct Path<'r> {
    event: Handle<EventTransition>,
    from: &'r Record,
    flight: WalkState,
}

/// Walks on after every handler whose termination does not end the mission; the findings go
/// to `out` (each (code, action) once, and TML1001 and TML1007 once per event, the worst
/// battery's first). Returns how many paths the
/// budget left unwalked, or cut short.
pub fn follow(cx: &Checker<'_>, records: &[Record], out: &mut Reporter) -> usize {
    let module = cx.module;
    let mut paths = Vec::new();
    for (e, event) in module.events.iter() {
        if event.termination.ends_mission() {
            continue;
        }
        for from in firing_points(cx, records, event.scope) {
            let mut flight = from.flight.clone();
            // The handler's own findings are reported from the scope's worst state (`check`).
            let mut quiet = Reporter::default();
            let place = Place::Handler {
                event: e,
                during: from.leaf,
            };
            for &call in &module.bodies[event.body].actions {
                cx.perform(
                    &mut flight,
                    call,
                    place,
                    Checks { battery: true },
                    &mut quiet,
                );
            }
            if !flight.lost {
                paths.push(Path {
                    event: e,
                    from,
                    flight,
                });
            }
        }
    }
    let reserve = cx.limits.reserve;
    paths.sort_by(|a, b| worst_first(reserve, a.flight.state.battery, b.flight.state.battery));
    let mut used = 0;
    let mut skipped = 0;
    // The battery codes once per event: each path reports where its own charge runs out.
    let mut battery: BTreeSet<(Handle<EventTransition>, Code)> = BTreeSet::new();
    for p in paths {
        if used >= BUDGET {
            skipped += 1;
            continue;
        }
        let mut walk = Walk::after(cx, p.flight, p.event, p.from.leaf, BUDGET - used);
        walk.follow(p.from, module.events[p.event].termination);
        used += walk.steps;
        skipped += usize::from(walk.stopped);
        for d in walk.report.out {
            let once = [codes::BATTERY_SHORT, codes::NO_RETURN].contains(&d.code);
            if !once || battery.insert((p.event, d.code)) {
                out.push(d);
            }
        }
    }
    skipped
}

/// The distinct points of the main line where an event watching `scope` may fire, each with
/// the lowest battery it is met with, worst first; `MAX_STARTS` at most.
fn firing_points<'r>(
    cx: &Checker<'_>,
    records: &'r [Record],
    scope: Handle<IrState>,
) -> Vec<&'r Record> {
    let mut lowest: BTreeMap<(Vec<u64>, Handle<IrState>, bool), &Record> = BTreeMap::new();
    for r in records
        .iter()
        .filter(|r| !r.flight.lost && cx.module.is_within(r.leaf, scope))
    {
        let best = lowest.entry((key(r), r.leaf, r.done)).or_insert(r);
        if r.flight.state.battery < best.flight.state.battery {
            *best = r;
        }
    }
    let mut points: Vec<&Record> = lowest.into_values().collect();
    let reserve = cx.limits.reserve;
    points.sort_by(|a, b| worst_first(reserve, a.flight.state.battery, b.flight.state.battery));
    points.truncate(MAX_STARTS);
    points
}

/// The lowest battery first, but those already below the reserve last: there the main line
/// has reported the battery, and a path from them checks no battery.
fn worst_first(reserve: f64, a: f64, b: f64) -> std::cmp::Ordering {
    (a < reserve).cmp(&(b < reserve)).then(a.total_cmp(&b))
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
    for l in f.labels.iter() {
        match l {
            Some(p) => k.extend(p.iter().map(|x| x.to_bits())),
            None => k.push(u64::MAX),
        }
    }
    k
}

#[cfg(test)]
mod tests {
    /// A look south during the watch: from (5, 2) the way north passes through the pole.
    const LOOK_SOUTH: &str = r#"<mission name="Look south">
  <task name="Take off"><action name="TAKE_OFF"/></task>
  <task name="Watch">
    <action name="WAIT"><argument name="duration" value="5"/></action>
  </task>
  <task name="Go north">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(5.0, 8.0, 1.0)"/></action>
  </task>
  <task name="Land"><action name="LAND"/></task>
  <event_handling>
    <event name="Noise in the south">
      <condition currentTask="Watch"/>
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="50"/>
      <action name="GO_TO_POINT"><argument name="coordinates" value="(5.0, 2.0, 1.0)"/></action>
      <termination mode="MODE"/>
    </event>
  </event_handling>
</mission>"#;

    /// (code, primary text, secondary labels) of every finding in the default world.
    fn findings(mode: &str) -> Vec<(String, String, Vec<String>)> {
        let text = LOOK_SOUTH.replace("MODE", mode);
        crate::feasibility::tests::in_default_world(&text)
            .iter()
            .map(|d| {
                let labels = d.labels.iter().map(|l| l.message.clone()).collect();
                (
                    d.code.to_string(),
                    text[d.primary.span.range()].to_string(),
                    labels,
                )
            })
            .collect()
    }

    #[test]
    fn after_a_continue_the_flight_goes_on_from_where_the_handler_left_it() {
        let found = findings("CONTINUE");
        let [(code, at, labels)] = found.as_slice() else {
            panic!("one finding, on the way north: {found:?}");
        };
        assert_eq!((code.as_str(), at.as_str()), ("TML1005", "GO_TO_POINT"));
        assert!(
            labels.contains(&"after event `Noise in the south` fires during `Watch`".to_string()),
            "{labels:?}"
        );
        assert!(
            labels.contains(&"in task `Go north`".to_string()),
            "{labels:?}"
        );
    }

    #[test]
    fn next_and_repeat_are_followed_too() {
        for mode in ["NEXT_TASK", "REPEAT_TASK", "ABORT_TASK"] {
            let found = findings(mode);
            assert_eq!(found.len(), 1, "{mode}: {found:?}");
            assert_eq!(found[0].0, "TML1005", "{mode}");
        }
    }

    #[test]
    fn a_handler_that_ends_the_mission_is_not_followed() {
        // TML0803 says the vehicle is left in the air; no TML10xx.
        let found = findings("END_MISSION");
        assert!(found.iter().all(|f| f.0 == "TML0803"), "{found:?}");
    }
}
