//! What a request asks of the vehicle: its task, worked out at the request from the arguments
//! and the state then (`begin`, which moves nothing), and how the vehicle is set going on it
//! (`engage`, once the checks let it through).

use super::{DROP_TIME, Failure, PICK_REACH, Parts};
use crate::binding::Bound;
use crate::body::Body;
use crate::clock::ticks;
use crate::explore;
use crate::state::FlightMode;
use tml_runtime::behavior::Behavior;
use tml_runtime::program::NONE;
use tml_runtime::vm::{ArgRef, CallRef};
use tml_vehicle::geometry::{V3, wrap_deg};
use tml_vehicle::physics::{FLIP_MIN_ALTITUDE, FLIP_TIME, PICK_MAX_ALTITUDE, THROUGH};
use tml_vehicle::world::World;

#[derive(Debug, Clone)]
pub(super) enum Task {
    Instant,
    TakeOff {
        end: u64,
        z: f64,
    },
    Land,
    Stabilize {
        steady: u64,
    },
    /// Hold still until `end`, then do `then`.
    Hold {
        end: u64,
        then: Then,
    },
    Route(Route),
    /// Turn in place to the yaw.
    Rotate {
        yaw: f64,
    },
    Search {
        word: u32,
        turned: f64,
        last: f64,
    },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Then {
    Done,
    PickUp(usize),
    Drop,
}

#[derive(Debug, Clone)]
pub(super) struct Route {
    pub legs: Vec<Leg>,
    /// The leg being flown.
    pub next: usize,
    /// Whether the leg `next` is being flown (its path set).
    pub begun: bool,
    pub face: bool,
    /// A leg without a path is skipped (EXPLORE_SPACE) rather than failing the action.
    pub skip_unreachable: bool,
    pub then: Then,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Leg {
    pub to: V3,
    pub plan: bool,
}

impl Route {
    fn new(legs: Vec<Leg>, face: bool, then: Then) -> Route {
        Route {
            legs,
            next: 0,
            begun: false,
            face,
            skip_unreachable: false,
            then,
        }
    }
}

/// Checks the request against the state now and works out its task.
pub(super) fn begin(bound: &Bound, call: &CallRef<'_>, p: &Parts<'_>) -> Result<Task, Failure> {
    let kind = bound.kind;
    let arg = |slot: usize| {
        let index = bound.args[slot];
        call.arguments()
            .find(|&(i, _)| index != NONE && i == index)
            .map(|(_, v)| v)
    };
    let number = |slot: usize| match arg(slot) {
        Some(ArgRef::Number(x)) => Some(x),
        _ => None,
    };
    let body = &*p.body;
    if airborne_only(kind) && !body.airborne() {
        return Err(p.fail("the vehicle is not flying"));
    }
    let (est, pos, yaw, tick) = (body.estimate(), body.position(), body.yaw(), p.tick);
    let avoid = p.avoid();
    let heading = V3::new(yaw.to_radians().cos(), yaw.to_radians().sin(), 0.0);
    let route = |to: V3, face: bool| {
        Task::Route(Route::new(vec![Leg { to, plan: avoid }], face, Then::Done))
    };
    let world = p.around.world();
    Ok(match kind {
        Behavior::Memorize => Task::Instant,
        Behavior::TakeOff => {
            if body.mode() != FlightMode::Landed {
                return Err(p.fail("the vehicle is already airborne"));
            }
            let spec = world.vehicle;
            Task::TakeOff {
                end: tick + ticks(spec.takeoff_time),
                z: pos.z + spec.takeoff_altitude,
            }
        }
        Behavior::Land => Task::Land,
        Behavior::Stabilize => Task::Stabilize { steady: 0 },
        Behavior::Hover => Task::Hold {
            end: tick + ticks(number(0).unwrap_or(0.0)),
            then: Then::Done,
        },
        Behavior::GoToPoint => {
            let to = match (arg(0), arg(1)) {
                (Some(ArgRef::Point(at)), _) => V3::from(at),
                (
                    Some(ArgRef::Label {
                        point: Some(at), ..
                    }),
                    _,
                ) => V3::from(at),
                (Some(ArgRef::Label { point: None, .. }), _) => {
                    return Err(p.fail("the label holds no point yet"));
                }
                (_, Some(ArgRef::Point(d))) => est + V3::from(d),
                _ => return Err(p.fail("no destination given")),
            };
            route(to, true)
        }
        Behavior::Move => {
            let to = match (arg(0), arg(1), number(2)) {
                (Some(ArgRef::Point(d)), _, _) => est + V3::from(d),
                (_, Some(ArgRef::Enum(w)), Some(dist)) => {
                    let Some(dir) = bound.directions.get(w as usize).copied().flatten() else {
                        return Err(p.fail("an unknown direction"));
                    };
                    est + V3::from(dir.world(yaw)) * dist
                }
                _ => return Err(p.fail("no displacement given")),
            };
            route(to, false)
        }
        Behavior::MoveForwards => {
            let Some(dist) = number(0) else {
                return Err(p.fail("no distance given"));
            };
            route(est + heading * dist, false)
        }
        Behavior::Turn => {
            let target = match (number(0), number(1)) {
                (Some(a), _) => yaw + wrap_deg(a - yaw),
                (_, Some(a)) => yaw + a,
                _ => return Err(p.fail("no angle given")),
            };
            Task::Rotate { yaw: target }
        }
        Behavior::Flip => {
            if pos.z < FLIP_MIN_ALTITUDE {
                return Err(p.fail("too low to flip"));
            }
            Task::Hold {
                end: tick + ticks(FLIP_TIME),
                then: Then::Done,
            }
        }
        Behavior::FlyThroughFrame => {
            let Some(ArgRef::Enum(word)) = arg(0) else {
                return Err(p.fail("no frame colour given"));
            };
            Task::Search {
                word,
                turned: 0.0,
                last: yaw,
            }
        }
        Behavior::Explore => {
            let legs = explore::sweep(world, p.around.present(), est);
            if legs.is_empty() {
                return Err(p.fail("no free space to explore"));
            }
            let legs = legs.into_iter().map(|to| Leg { to, plan: avoid }).collect();
            Task::Route(Route {
                skip_unreachable: true,
                ..Route::new(legs, true, Then::Done)
            })
        }
        Behavior::PickUp => {
            if p.around.carrying().is_some() {
                return Err(p.fail("already carrying an item"));
            }
            if pos.z >= PICK_MAX_ALTITUDE {
                return Err(p.fail("too high to pick up an item"));
            }
            let Some(i) = p.around.item_below(pos, PICK_REACH) else {
                return Err(p.fail("nothing to pick up below"));
            };
            let at = V3::from(p.around.items()[i].position);
            centre_over(body, at, Then::PickUp(i))
        }
        Behavior::Drop => {
            if p.around.carrying().is_none() {
                return Err(p.fail("carrying nothing"));
            }
            match p.around.bucket_below(pos) {
                Some(b) => centre_over(body, world.buckets[b].position.coords, Then::Drop),
                None => Task::Hold {
                    end: tick + ticks(DROP_TIME),
                    then: Then::Drop,
                },
            }
        }
    })
}

/// An airborne action requested while taking off or landing takes over, even if it then
/// fails or is refused: the vehicle is flying.
pub(super) fn take_over(body: &mut Body, kind: Behavior) {
    if airborne_only(kind) && kind != Behavior::Land {
        body.level_off();
    }
}

/// Sets the vehicle going on a task `begin` worked out and the checks let through.
pub(super) fn engage(task: &Task, body: &mut Body) {
    match *task {
        Task::TakeOff { z, .. } => body.take_off(z),
        Task::Land => body.land(),
        Task::Rotate { yaw } => body.turn_to(yaw),
        Task::Stabilize { .. } | Task::Hold { .. } | Task::Search { .. } => {
            if body.airborne() {
                body.hold_here();
            }
        }
        Task::Instant | Task::Route(_) => {}
    }
}

/// Moves over `at` (seen below: the offset is measured, not estimated), then `then`.
fn centre_over(body: &Body, at: V3, then: Then) -> Task {
    let (est, pos) = (body.estimate(), body.position());
    let to = V3::new(est.x + at.x - pos.x, est.y + at.y - pos.y, est.z);
    Task::Route(Route::new(vec![Leg { to, plan: false }], false, then))
}

/// GO_TO_RECTANGLE's route through frame `f`: in line before it, its centre, beyond it.
pub(super) fn through(world: &World, body: &Body, avoid: bool, f: usize) -> Route {
    let frame = &world.frames[f];
    let facing = frame.facing_deg.to_radians();
    let normal = V3::new(facing.cos(), facing.sin(), 0.0);
    // The frame is seen, so its place relative to the vehicle is known: in the estimate's
    // terms it lies `offset` away from where the world has it.
    let centre = frame.center.coords + body.offset();
    let dir = if (body.position() - frame.center.coords).dot(&normal) > 0.0 {
        -normal
    } else {
        normal
    };
    let legs = vec![
        Leg {
            to: centre - dir * THROUGH,
            plan: avoid,
        },
        Leg {
            to: centre,
            plan: false,
        },
        Leg {
            to: centre + dir * THROUGH,
            plan: false,
        },
    ];
    Route::new(legs, true, Then::Done)
}

/// MEMORIZE_POINT, WAIT and TAKE_OFF work on the ground; every other action needs the air.
fn airborne_only(kind: Behavior) -> bool {
    !matches!(
        kind,
        Behavior::TakeOff | Behavior::Hover | Behavior::Memorize
    )
}
