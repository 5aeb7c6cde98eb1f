//! A task worked at for a tick: waiting out holds, flying routes leg by leg (planning each leg
//! when AVOID_OBSTACLES is on, and again when an obstacle appears), searching for a frame, and
//! picking up or dropping at the end of a hold.

use super::task::{self, Leg, Route, Task, Then};
use super::{DROP_TIME, Failure, PICK_TIME, Parts, Running, STEADY_TIME, steps};
use crate::clock::ticks;
use crate::sensors;
use crate::state::FlightMode;
use tml_runtime::vm::Status;
use tml_vehicle::geometry::V3;
use tml_vehicle::physics::{ARRIVE_SPEED, STABILIZE_MAX};
use tml_vehicle::planner;

/// Works at the task; `Ok(true)` once it is done.
pub(super) fn work(run: &mut Running, p: &mut Parts<'_>) -> Result<bool, Failure> {
    let speed = p.body.velocity().norm();
    let elapsed = p.tick - run.started;
    let then = match &mut run.task {
        Task::Instant => return Ok(true),
        Task::TakeOff { end, z } => {
            if p.tick < *end {
                return Ok(false);
            }
            p.body.took_off(*z);
            return Ok(true);
        }
        Task::Land => {
            let landed = p.body.mode() == FlightMode::Landed;
            if landed {
                let [x, y, _]: [f64; 3] = p.body.position().into();
                p.note(format!("landed at ({x:.2}, {y:.2})"));
            }
            return Ok(landed);
        }
        Task::Stabilize { steady } => {
            *steady = if speed < ARRIVE_SPEED { *steady + 1 } else { 0 };
            return Ok(*steady >= ticks(STEADY_TIME) || elapsed >= ticks(STABILIZE_MAX));
        }
        Task::Hold { end, then } => {
            if p.tick < *end {
                return Ok(false);
            }
            finish(*then, p);
            return Ok(true);
        }
        Task::Rotate { .. } => return Ok(p.body.arrived() && p.body.turned()),
        Task::Search { word, turned, last } => {
            let word = *word;
            let words = &p.names.frame_words;
            let (world, present) = (p.around.world(), p.around.present());
            let wanted = |i: usize| words.get(i) == Some(&Some(word));
            let Some(f) = sensors::nearest_frame(world, present, p.body.camera(), wanted) else {
                let yaw = p.body.yaw();
                *turned += (yaw - *last).abs();
                *last = yaw;
                if *turned >= 360.0 {
                    return Err(p.fail("no frame of that colour seen in a full turn"));
                }
                p.body.turn_on(90.0);
                return Ok(false);
            };
            let mut route = task::through(world, p.body, p.avoid(), f);
            steps::check_route(&route, p)?;
            if !fly_route(&mut route, p)? {
                run.task = Task::Route(route);
                return Ok(false);
            }
            return Ok(true);
        }
        Task::Route(route) => {
            if !fly_route(route, p)? {
                return Ok(false);
            }
            route.then
        }
    };
    let time = match then {
        Then::Done => return Ok(true),
        Then::Drop => DROP_TIME,
        Then::PickUp(_) => PICK_TIME,
    };
    run.task = Task::Hold {
        end: p.tick + ticks(time),
        then,
    };
    Ok(false)
}

/// Flies the route's legs in turn; `Ok(true)` once the last is flown.
fn fly_route(route: &mut Route, p: &mut Parts<'_>) -> Result<bool, Failure> {
    loop {
        if route.begun {
            if !p.body.arrived() {
                return Ok(false);
            }
            route.next += 1;
            route.begun = false;
        }
        let Some(&leg) = route.legs.get(route.next) else {
            return Ok(true);
        };
        match path_to(leg, p) {
            Some(path) => {
                p.body.follow(path, route.face);
                route.begun = true;
                return Ok(false);
            }
            None if route.skip_unreachable => {
                p.note(format!("no path to ({}), skipped", point(leg.to)));
                route.next += 1;
            }
            None => return Err(p.fail(&format!("no path to ({})", point(leg.to)))),
        }
    }
}

fn path_to(leg: Leg, p: &Parts<'_>) -> Option<Vec<V3>> {
    if leg.plan {
        let (world, present) = (p.around.world(), p.around.present());
        planner::plan(world, present, p.body.estimate(), leg.to)
    } else {
        Some(vec![leg.to])
    }
}

/// Obstacle `obstacle` appeared: a planned leg being flown is planned again from here.
pub(super) fn replan(run: &mut Running, obstacle: &str, p: &mut Parts<'_>) {
    let (Task::Route(route), None) = (&mut run.task, run.outcome) else {
        return;
    };
    if !route.begun || !route.legs[route.next].plan {
        return;
    }
    let leg = route.legs[route.next];
    match path_to(leg, p) {
        Some(path) => {
            p.note(format!("replanned around obstacle {obstacle}"));
            p.body.follow(path, route.face);
        }
        None if route.skip_unreachable => {
            p.note(format!("no path to ({}) any more, skipped", point(leg.to)));
            route.begun = false;
            route.next += 1;
            if let Err(f) = fly_route(route, p) {
                run.outcome = Some(Status::Failed(f.reason));
            }
        }
        None => {
            p.note(format!(
                "{} fails: no path to ({}) after obstacle {obstacle} appeared",
                run.name,
                point(leg.to)
            ));
            p.body.hold_here();
            run.outcome = Some(Status::Failed(p.names.general));
        }
    }
}

/// Picks up or drops at the end of a hold.
fn finish(then: Then, p: &mut Parts<'_>) {
    let pos = p.body.position();
    match then {
        Then::Done => {}
        Then::PickUp(i) => {
            let name = p.around.pick_up(i, pos).to_string();
            p.note(format!("item {name} picked up"));
        }
        Then::Drop => {
            let Some(d) = p.around.drop_below(pos) else {
                return;
            };
            let name = d.name;
            let text = if d.delivered {
                format!("item {name} delivered into bucket {name}")
            } else {
                format!("item {name} dropped at ({})", point(d.at))
            };
            p.note(text);
        }
    }
}

fn point(p: V3) -> String {
    format!("{:.2}, {:.2}, {:.2}", p.x, p.y, p.z)
}
