//! Physical feasibility at compile time (`tmlc --world W`): can the mission be flown
//! at all, in this world, by the vehicle of the profile? The mission is walked as it flies
//! ([`walk`]: the main line from the world's start, repeats multiplied; then every event handler
//! from the worst state in its scope, and the flight on from where each handler's termination
//! leads, [`handlers`]), each action asked of the section 3 model
//! that the runtime asks in flight (`tml_vehicle::feasibility`), and every violation reported on
//! the action with the numbers. `docs/feasibility.md` ("At compile time") describes the checks.
//!
//! A constraint is one code: TML1000 clearance at the destination (c1), TML1001 battery (c2),
//! TML1002 speed (c3), TML1003 geofence, TML1004 no path, TML1005 a straight leg through an
//! obstacle without AVOID_OBSTACLES (the contextual check), TML1007 "cannot return and land"
//! (the temporal check, a warning). An event testing a parameter whose skill is off is the
//! graph checks' TML0801 already: it has no code here.

mod action;
mod fixes;
mod handlers;
mod limits;
mod motion;
mod report;
mod walk;
pub mod world;

#[cfg(test)]
mod tests;

pub use fixes::attach as attach_fixes;
pub use limits::limits;

use crate::diagnostic::{self, Diagnostic};
use crate::ir::Module;
use crate::profile::Profile;
use action::Checker;
use motion::WalkState;
use tml_vehicle::feasibility::State;
use tml_vehicle::world::World;

/// Every feasibility finding for the (unoptimized) mission in `world`, in source order.
pub fn check(module: &Module, profile: &Profile, world: &World) -> Vec<Diagnostic> {
    let limits = limits(&profile.vehicle, Some(world));
    let cx = Checker::new(module, profile, world, limits);
    let start = WalkState {
        state: State {
            position: world.start.position.into(),
            battery: world.battery.initial,
            airborne: false,
            time: 0.0,
            avoid_obstacles: false,
            active_skills: 0,
            carrying: false,
        },
        heading: world.start.yaw_deg,
        labels: std::rc::Rc::new(vec![None; module.labels.len()]),
        home: None,
        lost: false,
    };
    run(&cx, start)
}

/// The checks that need no world: the destinations given absolutely against the profile's
/// fence and ceiling. Where the vehicle starts, and what stands in the room, are not known.
pub fn check_without_world(module: &Module, profile: &Profile) -> Vec<Diagnostic> {
    let mut world = tml_vehicle::world::default_world();
    world.obstacles.clear();
    let cx = Checker::new(module, profile, &world, limits(&profile.vehicle, None));
    let start = WalkState {
        state: State {
            position: [0.0; 3],
            battery: 100.0,
            airborne: false,
            time: 0.0,
            avoid_obstacles: false,
            active_skills: 0,
            carrying: false,
        },
        heading: 0.0,
        labels: std::rc::Rc::new(vec![None; module.labels.len()]),
        home: None,
        lost: true,
    };
    run(&cx, start)
}

fn run(cx: &Checker<'_>, start: WalkState) -> Vec<Diagnostic> {
    let mut walk = walk::Walk::new(cx, start);
    walk.run();
    handlers::check(cx, &walk.records, &mut walk.report);
    let skipped = handlers::follow(cx, &walk.records, &mut walk.report);
    let mut out = walk.report.out;
    diagnostic::sort(&mut out);
    if skipped > 0
        && let Some(first) = out.first_mut()
    {
        first.notes.push(format!(
            "the checks followed the flight after the handlers for {} actions; {skipped} of \
             the paths after them were not followed to the end",
            handlers::BUDGET
        ));
    }
    out
}
