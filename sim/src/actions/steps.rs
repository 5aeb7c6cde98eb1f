//! What a task asks of the checks in flight (`flight_checks`): its motions, checked from the
//! state the vehicle is in now.

use super::task::{Route, Task, Then};
use super::{Failure, Parts};
use crate::clock;
use crate::flight_checks::{self, MotionCheck};
use tml_vehicle::feasibility::{Motion, State};
use tml_vehicle::physics::STABILIZE_MAX;

/// Whether the checks let `task` start.
pub(super) fn check(task: &Task, p: &Parts<'_>) -> Result<(), Failure> {
    let planned = p.avoid();
    let step = |motion| MotionCheck { motion, planned };
    let steps = match task {
        Task::Instant => Vec::new(),
        Task::TakeOff { .. } => vec![step(Motion::TakeOff)],
        Task::Land => vec![step(Motion::Land)],
        Task::Stabilize { .. } => vec![step(Motion::Hover {
            seconds: STABILIZE_MAX,
        })],
        Task::Hold {
            then: Then::Drop | Then::PickUp(_),
            ..
        } => vec![step(Motion::Manipulate)],
        Task::Hold { end, .. } => vec![step(Motion::Hover {
            seconds: clock::seconds(end.saturating_sub(p.tick)),
        })],
        // Turning on the spot until a frame is seen; the way through it is checked then.
        Task::Rotate { .. } | Task::Search { .. } => vec![step(Motion::Rotate)],
        Task::Route(route) => route_steps(route),
    };
    refuse(&steps, p)
}

/// Whether the checks let `route` be flown.
pub(super) fn check_route(route: &Route, p: &Parts<'_>) -> Result<(), Failure> {
    refuse(&route_steps(route), p)
}

fn refuse(steps: &[MotionCheck], p: &Parts<'_>) -> Result<(), Failure> {
    let Some(limits) = p.checks else {
        return Ok(());
    };
    let (world, present) = (p.around.world(), p.around.present());
    match flight_checks::refusal(world, present, limits, state(p), steps) {
        Some(why) => Err(Failure {
            reason: p.names.infeasible,
            why,
        }),
        None => Ok(()),
    }
}

/// The variables x_i as the vehicle knows them now: where it believes it is.
fn state(p: &Parts<'_>) -> State {
    State {
        position: p.body.estimate().into(),
        battery: p.battery,
        airborne: p.body.airborne(),
        time: clock::seconds(p.tick),
        avoid_obstacles: p.avoid(),
        active_skills: p.skills.count() as u32,
        carrying: p.around.carrying().is_some(),
    }
}

/// The motions of a route: centring for a manipulation, each leg in turn for a translation.
/// EXPLORE_SPACE's sweep is not checked: its runs are skipped as they prove unreachable.
fn route_steps(route: &Route) -> Vec<MotionCheck> {
    if route.then != Then::Done {
        return vec![MotionCheck {
            motion: Motion::Manipulate,
            planned: false,
        }];
    }
    if route.skip_unreachable {
        return Vec::new();
    }
    route
        .legs
        .iter()
        .map(|leg| MotionCheck {
            motion: Motion::GoTo {
                to: leg.to.into(),
                arrive_by: None,
            },
            planned: leg.plan,
        })
        .collect()
}
