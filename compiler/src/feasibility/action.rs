//! One action checked from one point of the walk: its step asked of the section 3 model
//! (`tml_vehicle::feasibility::check`), each violation reported, and the flight advanced, by the
//! prediction when the action is feasible, else as if it had flown (so that one finding does
//! not cascade into the actions after it).

use super::motion::{Stage, WalkState, facing, stage};
use super::report::{self, Context, Place, Reporter, Site, Start};
use crate::ir::{ActionCall, Handle, Module};
use crate::profile::{Profile, SkillId};
use tml_vehicle::feasibility::{self as model, Constraint, Limits, Motion, Prediction, State};
use tml_vehicle::world::World;

/// What the checks run against: the mission, the world and the limits.
pub struct Checker<'a> {
    pub module: &'a Module,
    pub profile: &'a Profile,
    pub world: &'a World,
    /// Which obstacles exist: those there from the start (one that appears in flight is the
    /// runtime's to check).
    pub present: Vec<bool>,
    pub limits: Limits,
    pub avoid: Option<SkillId>,
    /// For advancing past an infeasible action: no obstacle, no fence, no timeout.
    relaxed: (Vec<bool>, Limits),
}

/// The profile's obstacle-avoiding skill, the one that plans legs around obstacles.
pub fn avoidance(profile: &Profile) -> Option<SkillId> {
    profile
        .skills
        .iter()
        .position(|s| s.name == "AVOID_OBSTACLES")
        .map(|i| SkillId(i as u32))
}

/// Which findings an action may draw.
#[derive(Debug, Clone, Copy)]
pub struct Checks {
    /// Battery findings (off once the battery has run out on this line: every later action
    /// would say so again).
    pub battery: bool,
}

impl<'a> Checker<'a> {
    pub fn new(module: &'a Module, profile: &'a Profile, world: &'a World, limits: Limits) -> Self {
        let present: Vec<bool> = world
            .obstacles
            .iter()
            .map(|o| o.appears_at.is_none())
            .collect();
        let relaxed = Limits {
            geofence: None,
            max_altitude: f64::INFINITY,
            action_timeout: f64::INFINITY,
            ..limits
        };
        Checker {
            module,
            profile,
            world,
            relaxed: (vec![false; present.len()], relaxed),
            present,
            limits,
            avoid: avoidance(profile),
        }
    }

    /// Checks `call` from `flight` and advances it; true when a battery finding was reported.
    pub fn perform(
        &self,
        flight: &mut WalkState,
        call: Handle<ActionCall>,
        place: Place,
        checks: Checks,
        out: &mut Reporter,
    ) -> bool {
        let action = &self.module.actions[call];
        let name = self
            .profile
            .actions
            .get(action.action.0 as usize)
            .map_or("?", |a| a.name.as_str());
        let site = Site {
            name,
            span: self.module.actions.span(call),
            place,
            state: if flight.lost {
                Start::Unknown
            } else {
                Start::Before {
                    state: flight.state,
                    lowest: matches!(place, Place::Handler { .. }),
                }
            },
        };
        match stage(self.profile, self.world, action, flight) {
            Stage::Nothing => false,
            Stage::Lose => {
                flight.lost = true;
                false
            }
            Stage::Memorize(labels) => {
                let at = (!flight.lost).then_some(flight.state.position);
                for l in labels {
                    if let Some(slot) =
                        std::rc::Rc::make_mut(&mut flight.labels).get_mut(l.0 as usize)
                    {
                        *slot = at;
                    }
                }
                false
            }
            Stage::Rotate { heading } => {
                flight.heading = heading;
                false
            }
            Stage::Move {
                motion,
                face,
                carry,
                absolute,
            } => {
                if flight.lost && !absolute {
                    return false;
                }
                let failed = self.fly(flight, &motion, face, &site, checks, out, |_| true);
                if let Some(c) = carry {
                    flight.state.carrying = c;
                }
                failed
            }
            Stage::Through { .. } if flight.lost => false,
            Stage::Through { before, beyond } => {
                let to = |to| Motion::GoTo {
                    to,
                    arrive_by: None,
                };
                let mut failed = self.fly(flight, &to(before), true, &site, checks, out, |_| true);
                let avoid = flight.state.avoid_obstacles;
                flight.state.avoid_obstacles = false;
                // Through the opening: its edges are no obstacle to keep clear of.
                let through = |c| !matches!(c, Constraint::Clearance | Constraint::PathClearance);
                failed |= self.fly(flight, &to(beyond), true, &site, checks, out, through);
                flight.state.avoid_obstacles = avoid;
                failed
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn fly(
        &self,
        flight: &mut WalkState,
        motion: &Motion,
        face: bool,
        site: &Site<'_>,
        checks: Checks,
        out: &mut Reporter,
        keep: impl Fn(Constraint) -> bool,
    ) -> bool {
        if flight.lost {
            if let Motion::GoTo { to, .. } = *motion {
                self.destination_only(to, site, out);
            }
            return false;
        }
        let state = flight.state;
        match model::check(self.world, &self.present, &self.limits, &state, motion) {
            Ok(p) => {
                advance(flight, motion, &p, face);
                false
            }
            Err(found) => {
                // TML0803 and TML0804 report flying from the ground and taking off in the air.
                let grounded = found.iter().any(|v| v.constraint == Constraint::Ground);
                let mut failed = false;
                if !grounded {
                    let cx = self.context(c1_point(&state, motion));
                    for v in found.iter().filter(|v| keep(v.constraint)) {
                        if v.constraint == Constraint::Battery && !checks.battery {
                            continue;
                        }
                        failed |= v.constraint == Constraint::Battery;
                        out.extend(report::violation(&cx, site, v));
                    }
                }
                self.fly_anyway(flight, motion, face);
                failed
            }
        }
    }

    /// Where the position is not known: the destination's own constraints (c1, the fence).
    fn destination_only(&self, to: [f64; 3], site: &Site<'_>, out: &mut Reporter) {
        let state = State {
            position: to,
            battery: 100.0,
            airborne: true,
            time: 0.0,
            avoid_obstacles: false,
            active_skills: 0,
            carrying: false,
        };
        let motion = Motion::GoTo {
            to,
            arrive_by: None,
        };
        let Err(found) = model::check(self.world, &self.present, &self.limits, &state, &motion)
        else {
            return;
        };
        let cx = self.context(to);
        for v in found
            .iter()
            .filter(|v| matches!(v.constraint, Constraint::Clearance | Constraint::Geofence))
        {
            out.extend(report::violation(&cx, site, v));
        }
    }

    /// Advances past an infeasible action as if it had flown: the prediction without obstacles,
    /// fence or battery limit, else straight to where it was going.
    fn fly_anyway(&self, flight: &mut WalkState, motion: &Motion, face: bool) {
        let mut state = flight.state;
        match motion {
            Motion::TakeOff if state.airborne => return,
            Motion::Land if !state.airborne => return,
            Motion::TakeOff => state.airborne = false,
            Motion::Land
            | Motion::GoTo { .. }
            | Motion::Rotate
            | Motion::Hover { .. }
            | Motion::Manipulate => state.airborne = true,
        }
        state.battery = f64::MAX / 4.0;
        let (present, limits) = &self.relaxed;
        match model::check(self.world, present, limits, &state, motion) {
            Ok(p) => {
                let battery = flight.state.battery - p.drain;
                advance(flight, motion, &p, face);
                flight.state.battery = battery;
            }
            Err(_) => {
                if let Motion::GoTo { to, .. } = *motion {
                    flight.state.position = to;
                    flight.state.airborne = true;
                }
            }
        }
    }

    fn context(&self, point: [f64; 3]) -> Context<'_> {
        Context {
            module: self.module,
            world: self.world,
            present: &self.present,
            radius: self.limits.radius,
            point,
        }
    }

    /// The active skills' effect on the model's state: AVOID_OBSTACLES and the count.
    pub fn set_skills(&self, state: &mut State, on: &[u32]) {
        state.active_skills = on.iter().filter(|&&n| n > 0).count() as u32;
        state.avoid_obstacles = self
            .avoid
            .is_some_and(|s| on.get(s.0 as usize).is_some_and(|&n| n > 0));
    }
}

fn advance(flight: &mut WalkState, motion: &Motion, p: &Prediction, face: bool) {
    if face {
        flight.heading = facing(&p.trajectory, flight.heading);
    }
    if *motion == Motion::TakeOff {
        flight.home = Some(p.end.position);
    }
    flight.state = p.end;
}

/// Where c1 is measured for `motion`: the destination, the ground below, the take-off point.
fn c1_point(state: &State, motion: &Motion) -> [f64; 3] {
    let [x, y, _] = state.position;
    match *motion {
        Motion::GoTo { to, .. } => to,
        Motion::Land => [x, y, 0.0],
        Motion::TakeOff | Motion::Rotate | Motion::Hover { .. } | Motion::Manipulate => {
            state.position
        }
    }
}
