//! The actions carried out: each request becomes a task the vehicle works at tick by tick until it
//! is done or fails for a physical reason (`docs/simulator.md` lists them). A failure found at
//! the request is reported at the next status read, like any other.

use crate::binding::Bound;
use crate::explore;
use crate::faults::ticks;
use crate::flight_checks::Step;
use crate::sensors;
use crate::sim::Sim;
use crate::state::FlightMode;
use std::sync::Arc;
use tml_runtime::behavior::Behavior;
use tml_runtime::program::NONE;
use tml_runtime::vm::{ArgRef, CallRef, Status};
use tml_vehicle::feasibility::Motion;
use tml_vehicle::geometry::{V3, wrap_deg};
use tml_vehicle::physics::{
    ARRIVE_SPEED, ARRIVE_YAW, FLIP_MIN_ALTITUDE, FLIP_TIME, PICK_MAX_ALTITUDE, STABILIZE_MAX,
    THROUGH,
};
use tml_vehicle::planner;

/// PICK_UP_ITEM reaches this far beyond the recognition footprint, m: a point memorized when an
/// item came into the footprint is reached only to within the arrival tolerance.
const PICK_REACH: f64 = 0.1;
/// Picking up and dropping take these times, s.
const PICK_TIME: f64 = 1.0;
const DROP_TIME: f64 = 0.5;
/// STABILIZE: steady below `ARRIVE_SPEED` for this long, s, or done anyway after `STABILIZE_MAX`.
const STEADY_TIME: f64 = 0.5;

/// The action the vehicle is running.
#[derive(Debug, Clone)]
pub(crate) struct Running {
    pub name: Arc<str>,
    pub started: u64,
    /// Set once it ended; reported at the next status read.
    pub outcome: Option<Status>,
    task: Task,
    /// Whether `action_timeout` applies.
    timed: bool,
}

#[derive(Debug, Clone)]
enum Task {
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
enum Then {
    Done,
    PickUp(usize),
    Drop,
}

#[derive(Debug, Clone)]
struct Route {
    legs: Vec<Leg>,
    /// The leg being flown.
    next: usize,
    /// Whether the leg `next` is being flown (its path set).
    begun: bool,
    face: bool,
    /// A leg without a path is skipped (EXPLORE_SPACE) rather than failing the action.
    skip_unreachable: bool,
    then: Then,
}

#[derive(Debug, Clone, Copy)]
struct Leg {
    to: V3,
    plan: bool,
}

/// Why an action cannot go on, with the reason word's index.
struct Failure {
    reason: u32,
    why: String,
}

impl Sim {
    pub(crate) fn start_action(&mut self, call: CallRef<'_>) {
        let action = call.action() as usize;
        let general = self.names.general;
        let Some(bound) = self.names.actions.get(action).cloned().flatten() else {
            self.note("an action the simulator does not know fails".into());
            self.action = Some(Running {
                name: "?".into(),
                started: self.tick,
                outcome: Some(Status::Failed(general)),
                task: Task::Instant,
                timed: false,
            });
            return;
        };
        let mut run = Running {
            name: bound.name.clone(),
            started: self.tick,
            outcome: None,
            task: Task::Instant,
            timed: !matches!(
                bound.kind,
                Behavior::Hover | Behavior::Explore | Behavior::Stabilize | Behavior::Memorize
            ),
        };
        let started = if self.fault.is_some() {
            Err(self.fail("the vehicle is down"))
        } else if let Some(armed) = self.faults.take_failure(action as u32) {
            Err(Failure {
                reason: armed.reason,
                why: format!("scripted fault: {}", armed.text),
            })
        } else {
            self.take_over(bound.kind);
            self.begin(&bound, &call)
                .and_then(|task| self.check_flight(&task).map(|()| task))
        };
        match started {
            Ok(task) => {
                self.engage(&task);
                run.task = task;
                run.outcome = match run.task {
                    Task::Instant => Some(Status::Done),
                    Task::Route(_) => self.outcome_of(&mut run),
                    _ => None,
                };
            }
            Err(f) => {
                self.note(format!("{} fails: {}", bound.name, f.why));
                run.outcome = Some(Status::Failed(f.reason));
            }
        }
        self.action = Some(run);
    }

    pub(crate) fn cancel_action(&mut self) {
        self.action = None;
        if matches!(self.mode, FlightMode::TakingOff | FlightMode::Landing) {
            self.mode = FlightMode::Flying;
        }
        self.hold_here();
    }

    pub(crate) fn status_now(&mut self) -> Status {
        match &self.action {
            Some(run) => match run.outcome {
                Some(s) => {
                    self.last = s;
                    self.action = None;
                    s
                }
                None => Status::Running,
            },
            None => self.last,
        }
    }

    fn fail(&self, why: &str) -> Failure {
        Failure {
            reason: self.names.general,
            why: why.to_string(),
        }
    }

    fn hold_here(&mut self) {
        let (est, vel, yaw) = (self.estimate(), self.vel, self.yaw);
        self.guide.stop(est, vel, yaw, &self.world.vehicle);
    }

    /// Checks the request and works out its task, moving nothing yet (`engage` does).
    fn begin(&self, bound: &Bound, call: &CallRef<'_>) -> Result<Task, Failure> {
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
        if airborne_only(kind) && !self.mode.airborne() {
            return Err(self.fail("the vehicle is not flying"));
        }
        let est = self.estimate();
        let avoid = self.skill_on(self.names.skills.avoid);
        let heading = V3::new(
            self.yaw.to_radians().cos(),
            self.yaw.to_radians().sin(),
            0.0,
        );
        let route = |to: V3, face: bool| {
            Task::Route(Route {
                legs: vec![Leg { to, plan: avoid }],
                next: 0,
                begun: false,
                face,
                skip_unreachable: false,
                then: Then::Done,
            })
        };
        Ok(match kind {
            Behavior::Memorize => Task::Instant,
            Behavior::TakeOff => {
                if self.mode != FlightMode::Landed {
                    return Err(self.fail("the vehicle is already airborne"));
                }
                let spec = self.world.vehicle;
                let z = self.pos.z + spec.takeoff_altitude;
                Task::TakeOff {
                    end: self.tick + ticks(spec.takeoff_time),
                    z,
                }
            }
            Behavior::Land => Task::Land,
            Behavior::Stabilize => Task::Stabilize { steady: 0 },
            Behavior::Hover => Task::Hold {
                end: self.tick + ticks(number(0).unwrap_or(0.0)),
                then: Then::Done,
            },
            Behavior::GoToPoint => {
                let to = match (arg(0), arg(1)) {
                    (Some(ArgRef::Point(p)), _) => V3::from(p),
                    (Some(ArgRef::Label { point: Some(p), .. }), _) => V3::from(p),
                    (Some(ArgRef::Label { point: None, .. }), _) => {
                        return Err(self.fail("the label holds no point yet"));
                    }
                    (_, Some(ArgRef::Point(d))) => est + V3::from(d),
                    _ => return Err(self.fail("no destination given")),
                };
                route(to, true)
            }
            Behavior::Move => {
                let to = match (arg(0), arg(1), number(2)) {
                    (Some(ArgRef::Point(d)), _, _) => est + V3::from(d),
                    (_, Some(ArgRef::Enum(w)), Some(dist)) => {
                        let Some(dir) = bound.directions.get(w as usize).copied().flatten() else {
                            return Err(self.fail("an unknown direction"));
                        };
                        est + V3::from(dir.world(self.yaw)) * dist
                    }
                    _ => return Err(self.fail("no displacement given")),
                };
                route(to, false)
            }
            Behavior::MoveForwards => {
                let Some(dist) = number(0) else {
                    return Err(self.fail("no distance given"));
                };
                route(est + heading * dist, false)
            }
            Behavior::Turn => {
                let target = match (number(0), number(1)) {
                    (Some(a), _) => self.yaw + wrap_deg(a - self.yaw),
                    (_, Some(a)) => self.yaw + a,
                    _ => return Err(self.fail("no angle given")),
                };
                Task::Rotate { yaw: target }
            }
            Behavior::Flip => {
                if self.pos.z < FLIP_MIN_ALTITUDE {
                    return Err(self.fail("too low to flip"));
                }
                Task::Hold {
                    end: self.tick + ticks(FLIP_TIME),
                    then: Then::Done,
                }
            }
            Behavior::FlyThroughFrame => {
                let Some(ArgRef::Enum(word)) = arg(0) else {
                    return Err(self.fail("no frame colour given"));
                };
                Task::Search {
                    word,
                    turned: 0.0,
                    last: self.yaw,
                }
            }
            Behavior::Explore => {
                let legs = explore::sweep(&self.world, &self.present, est);
                if legs.is_empty() {
                    return Err(self.fail("no free space to explore"));
                }
                Task::Route(Route {
                    legs: legs.into_iter().map(|to| Leg { to, plan: avoid }).collect(),
                    next: 0,
                    begun: false,
                    face: true,
                    skip_unreachable: true,
                    then: Then::Done,
                })
            }
            Behavior::PickUp => {
                if self.carrying.is_some() {
                    return Err(self.fail("already carrying an item"));
                }
                if self.pos.z >= PICK_MAX_ALTITUDE {
                    return Err(self.fail("too high to pick up an item"));
                }
                let Some(i) = self.item_below() else {
                    return Err(self.fail("nothing to pick up below"));
                };
                let at = V3::from(self.items[i].position);
                self.centre_over(at, Then::PickUp(i))
            }
            Behavior::Drop => {
                if self.carrying.is_none() {
                    return Err(self.fail("carrying nothing"));
                }
                match self.bucket_below() {
                    Some(b) => self.centre_over(self.world.buckets[b].position.coords, Then::Drop),
                    None => Task::Hold {
                        end: self.tick + ticks(DROP_TIME),
                        then: Then::Drop,
                    },
                }
            }
        })
    }

    /// An airborne action requested while taking off or landing takes over, even if it then
    /// fails or is refused: the vehicle is flying.
    fn take_over(&mut self, kind: Behavior) {
        let taken = matches!(self.mode, FlightMode::TakingOff | FlightMode::Landing);
        if airborne_only(kind) && kind != Behavior::Land && taken {
            self.mode = FlightMode::Flying;
        }
    }

    /// Sets the vehicle going on a task `begin` worked out and the checks let through.
    fn engage(&mut self, task: &Task) {
        match *task {
            Task::TakeOff { z, .. } => {
                let est = self.estimate();
                self.mode = FlightMode::TakingOff;
                self.guide = crate::guidance::Guide::holding(V3::new(est.x, est.y, z), self.yaw);
            }
            Task::Land => {
                self.mode = FlightMode::Landing;
                self.hold_here();
            }
            Task::Rotate { yaw } => {
                self.hold_here();
                self.guide.yaw = yaw;
            }
            Task::Stabilize { .. } | Task::Hold { .. } | Task::Search { .. } => {
                if self.mode.airborne() {
                    self.hold_here();
                }
            }
            Task::Instant | Task::Route(_) => {}
        }
    }

    /// The checks in flight (`flight_checks`): the task's motions from the state now.
    fn check_flight(&self, task: &Task) -> Result<(), Failure> {
        let avoid = self.skill_on(self.names.skills.avoid);
        let step = |motion| Step {
            motion,
            planned: avoid,
        };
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
                seconds: end.saturating_sub(self.tick) as f64 / Sim::HZ as f64,
            })],
            // Turning on the spot until a frame is seen; the way through it is checked then.
            Task::Rotate { .. } | Task::Search { .. } => vec![step(Motion::Rotate)],
            Task::Route(route) => route_steps(route),
        };
        self.refuse(&steps)
    }

    fn refuse(&self, steps: &[Step]) -> Result<(), Failure> {
        match self.refusal(steps) {
            Some(why) => Err(Failure {
                reason: self.names.infeasible,
                why,
            }),
            None => Ok(()),
        }
    }

    /// Moves over `at` (seen below: the offset is measured, not estimated), then `then`.
    fn centre_over(&self, at: V3, then: Then) -> Task {
        let est = self.estimate();
        let to = V3::new(est.x + at.x - self.pos.x, est.y + at.y - self.pos.y, est.z);
        Task::Route(Route {
            legs: vec![Leg { to, plan: false }],
            next: 0,
            begun: false,
            face: false,
            skip_unreachable: false,
            then,
        })
    }

    fn item_below(&self) -> Option<usize> {
        self.nearest_below(
            self.items
                .iter()
                .enumerate()
                .filter(|(_, s)| !s.carried)
                .map(|(i, s)| (i, V3::from(s.position), PICK_REACH)),
        )
    }

    fn bucket_below(&self) -> Option<usize> {
        let carried = self.carrying.map(|i| self.items[i].name.as_str());
        let of_name = |b: &tml_vehicle::world::Bucket| Some(b.name.as_str()) == carried;
        let below = |same: bool| {
            self.nearest_below(
                self.world
                    .buckets
                    .iter()
                    .enumerate()
                    .filter(|(_, b)| of_name(b) == same)
                    .map(|(i, b)| (i, b.position.coords, b.radius)),
            )
        };
        below(true).or_else(|| below(false))
    }

    fn nearest_below(&self, things: impl Iterator<Item = (usize, V3, f64)>) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        for (i, at, extra) in things {
            let d = (at.xy() - self.pos.xy()).norm();
            if sensors::below(&self.world, self.pos, at, extra) && best.is_none_or(|(b, _)| d < b) {
                best = Some((d, i));
            }
        }
        best.map(|(_, i)| i)
    }

    /// One tick of the running action, after the vehicle moved and sensed.
    pub(crate) fn advance_action(&mut self) {
        let Some(mut run) = self.action.take() else {
            return;
        };
        if run.outcome.is_none() {
            let limit = ticks(self.world.vehicle.action_timeout);
            run.outcome = if run.timed && self.tick - run.started > limit {
                self.note(format!("{} fails: timed out", run.name));
                self.hold_here();
                Some(Status::Failed(self.names.timeout))
            } else {
                self.outcome_of(&mut run)
            };
        }
        self.action = Some(run);
    }

    fn outcome_of(&mut self, run: &mut Running) -> Option<Status> {
        match self.work(run) {
            Ok(done) => done.then_some(Status::Done),
            Err(f) => {
                self.note(format!("{} fails: {}", run.name, f.why));
                self.hold_here();
                Some(Status::Failed(f.reason))
            }
        }
    }

    /// Works at the task; `Ok(true)` once it is done.
    fn work(&mut self, run: &mut Running) -> Result<bool, Failure> {
        let speed = (self.vel + self.wind).norm();
        let elapsed = self.tick - run.started;
        let then = match &mut run.task {
            Task::Instant => return Ok(true),
            Task::TakeOff { end, z } => {
                if self.tick < *end {
                    return Ok(false);
                }
                self.pos.z = *z;
                self.vel.z = 0.0;
                self.mode = FlightMode::Flying;
                self.guide.hold.z = *z + self.offset.z;
                return Ok(true);
            }
            Task::Land => {
                let landed = self.mode == FlightMode::Landed;
                if landed {
                    let [x, y, _]: [f64; 3] = self.pos.into();
                    self.note(format!("landed at ({x:.2}, {y:.2})"));
                }
                return Ok(landed);
            }
            Task::Stabilize { steady } => {
                *steady = if speed < ARRIVE_SPEED { *steady + 1 } else { 0 };
                return Ok(*steady >= ticks(STEADY_TIME) || elapsed >= ticks(STABILIZE_MAX));
            }
            Task::Hold { end, then } => {
                if self.tick < *end {
                    return Ok(false);
                }
                let then = *then;
                self.finish(then);
                return Ok(true);
            }
            Task::Rotate { .. } => {
                let arrived = self
                    .guide
                    .arrived(self.estimate(), self.vel + self.wind, self.yaw);
                return Ok(arrived && (self.guide.yaw - self.yaw).abs() < ARRIVE_YAW);
            }
            Task::Search { word, turned, last } => {
                let word = *word;
                let cam = self.camera();
                let words = &self.names.frame_words;
                let Some(f) = self.nearest_frame(cam, |i| words.get(i) == Some(&Some(word))) else {
                    *turned += (self.yaw - *last).abs();
                    *last = self.yaw;
                    if *turned >= 360.0 {
                        return Err(self.fail("no frame of that colour seen in a full turn"));
                    }
                    self.guide.yaw = self.yaw + 90.0;
                    return Ok(false);
                };
                let mut route = self.through(f);
                self.refuse(&route_steps(&route))?;
                if !self.fly_route(&mut route)? {
                    run.task = Task::Route(route);
                    return Ok(false);
                }
                return Ok(true);
            }
            Task::Route(route) => {
                if !self.fly_route(route)? {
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
            end: self.tick + ticks(time),
            then,
        };
        Ok(false)
    }

    /// Flies the route's legs in turn; `Ok(true)` once the last is flown.
    fn fly_route(&mut self, route: &mut Route) -> Result<bool, Failure> {
        loop {
            if route.begun {
                if !self
                    .guide
                    .arrived(self.estimate(), self.vel + self.wind, self.yaw)
                {
                    return Ok(false);
                }
                route.next += 1;
                route.begun = false;
            }
            let Some(&leg) = route.legs.get(route.next) else {
                return Ok(true);
            };
            match self.path_to(leg) {
                Some(path) => {
                    let (est, yaw) = (self.estimate(), self.guide.yaw);
                    self.guide
                        .follow(est, path, route.face, yaw, &self.world.vehicle);
                    route.begun = true;
                    return Ok(false);
                }
                None if route.skip_unreachable => {
                    self.note(format!("no path to ({}), skipped", point(leg.to)));
                    route.next += 1;
                }
                None => return Err(self.fail(&format!("no path to ({})", point(leg.to)))),
            }
        }
    }

    fn path_to(&self, leg: Leg) -> Option<Vec<V3>> {
        if leg.plan {
            planner::plan(&self.world, &self.present, self.estimate(), leg.to)
        } else {
            Some(vec![leg.to])
        }
    }

    /// An obstacle appeared: a planned leg being flown is planned again from here.
    pub(crate) fn replan(&mut self, obstacle: &str) {
        let Some(mut run) = self.action.take() else {
            return;
        };
        if let (Task::Route(route), None) = (&mut run.task, run.outcome)
            && route.begun
            && route.legs[route.next].plan
        {
            let leg = route.legs[route.next];
            match self.path_to(leg) {
                Some(path) => {
                    self.note(format!("replanned around obstacle {obstacle}"));
                    let (est, yaw) = (self.estimate(), self.guide.yaw);
                    self.guide
                        .follow(est, path, route.face, yaw, &self.world.vehicle);
                }
                None if route.skip_unreachable => {
                    self.note(format!("no path to ({}) any more, skipped", point(leg.to)));
                    route.begun = false;
                    route.next += 1;
                    if let Err(f) = self.fly_route(route) {
                        run.outcome = Some(Status::Failed(f.reason));
                    }
                }
                None => {
                    self.note(format!(
                        "{} fails: no path to ({}) after obstacle {obstacle} appeared",
                        run.name,
                        point(leg.to)
                    ));
                    self.hold_here();
                    run.outcome = Some(Status::Failed(self.names.general));
                }
            }
        }
        self.action = Some(run);
    }

    /// GO_TO_RECTANGLE's route through frame `f`: in line before it, its centre, beyond it.
    fn through(&self, f: usize) -> Route {
        let frame = &self.world.frames[f];
        let facing = frame.facing_deg.to_radians();
        let normal = V3::new(facing.cos(), facing.sin(), 0.0);
        // The frame is seen, so its place relative to the vehicle is known: in the estimate's
        // terms it lies `offset` away from where the world has it.
        let centre = frame.center.coords + self.offset;
        let dir = if (self.pos - frame.center.coords).dot(&normal) > 0.0 {
            -normal
        } else {
            normal
        };
        let avoid = self.skill_on(self.names.skills.avoid);
        Route {
            legs: vec![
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
            ],
            next: 0,
            begun: false,
            face: true,
            skip_unreachable: false,
            then: Then::Done,
        }
    }

    /// Picks up or drops at the end of a hold.
    fn finish(&mut self, then: Then) {
        match then {
            Then::Done => {}
            Then::PickUp(i) => {
                self.carrying = Some(i);
                let item = &mut self.items[i];
                item.carried = true;
                item.delivered = false;
                item.position = self.pos.into();
                let name = item.name.clone();
                self.note(format!("item {name} picked up"));
            }
            Then::Drop => {
                let Some(i) = self.carrying.take() else {
                    return;
                };
                let at = V3::new(self.pos.x, self.pos.y, 0.0);
                let name = self.items[i].name.clone();
                let delivered = self.world.buckets.iter().any(|b| {
                    b.name == name && (b.position.coords.xy() - at.xy()).norm() <= b.radius
                });
                let item = &mut self.items[i];
                item.carried = false;
                item.delivered = delivered;
                item.position = at.into();
                let text = if delivered {
                    format!("item {name} delivered into bucket {name}")
                } else {
                    format!("item {name} dropped at ({})", point(at))
                };
                self.note(text);
            }
        }
    }
}

/// MEMORIZE_POINT, WAIT and TAKE_OFF work on the ground; every other action needs the air.
fn airborne_only(kind: Behavior) -> bool {
    !matches!(
        kind,
        Behavior::TakeOff | Behavior::Hover | Behavior::Memorize
    )
}

/// The motions of a route: centring for a manipulation, each leg in turn for a translation.
/// EXPLORE_SPACE's sweep is not checked: its runs are skipped as they prove unreachable.
fn route_steps(route: &Route) -> Vec<Step> {
    if route.then != Then::Done {
        return vec![Step {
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
        .map(|leg| Step {
            motion: Motion::GoTo {
                to: leg.to.into(),
                arrive_by: None,
            },
            planned: leg.plan,
        })
        .collect()
}

fn point(p: V3) -> String {
    format!("{:.2}, {:.2}, {:.2}", p.x, p.y, p.z)
}
