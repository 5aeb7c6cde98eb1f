//! What an action asks of the vehicle, from its category and arguments: the `Motion` the
//! section 3 model checks, and what the action does to what the walk knows (the heading, the
//! memorized points, the carried item). Actions are told apart by their behaviour and their
//! arguments by their role (`tml_runtime::behavior`), as the simulator and the scripted vehicle
//! tell them apart: never by name.

use crate::ir::ActionCall;
use crate::mission::{ArgValue, LabelId};
use crate::profile::{Action, Behavior, Direction, Profile, Role};
use std::rc::Rc;
use tml_vehicle::feasibility::{Motion, State};
use tml_vehicle::world::World;

// How long STABILIZE holds at most and FLIP takes, and how far GO_TO_RECTANGLE flies through its
// frame: the simulator's own figures.
use tml_vehicle::physics::{
    FLIP_TIME as FLIP_SECONDS, STABILIZE_MAX as STABILIZE_SECONDS, THROUGH, TURN_MIN,
};

/// What the walk knows of the vehicle at a point of the mission.
#[derive(Debug, Clone)]
pub struct WalkState {
    pub state: State,
    /// Degrees, counter-clockwise from +x.
    pub heading: f64,
    /// The point each label holds on this path, by [`LabelId`]; shared until a path memorizes,
    /// as the walk keeps the flight before and after every action.
    pub labels: Rc<Vec<Option<[f64; 3]>>>,
    /// Where the last take-off ended: "return and land" goes there.
    pub home: Option<[f64; 3]>,
    /// The position, and so the battery, is no longer known (after EXPLORE_SPACE, a label not
    /// memorized on this path, a frame the world does not have): only the destinations given
    /// absolutely are checked from here on.
    pub lost: bool,
}

/// One action as the walk sees it.
#[derive(Debug, Clone, PartialEq)]
pub enum Stage {
    /// A motion; `face`: the heading turns along the flight (GO_TO_POINT); `carry`: the item is
    /// picked up or dropped; `absolute`: the destination does not depend on where the vehicle
    /// is (checked even when that is not known).
    Move {
        motion: Motion,
        face: bool,
        carry: Option<bool>,
        absolute: bool,
    },
    Rotate {
        heading: f64,
    },
    /// GO_TO_RECTANGLE: to a point in line before the frame (planned when AVOID_OBSTACLES is
    /// on), then straight through its centre to the point beyond.
    Through {
        before: [f64; 3],
        beyond: [f64; 3],
    },
    Memorize(Vec<LabelId>),
    /// Where the action ends is not known.
    Lose,
    Nothing,
}

/// The step `call` is, from `flight`: by the action's behaviour and its arguments' roles,
/// never by its name.
pub fn stage(profile: &Profile, world: &World, call: &ActionCall, flight: &WalkState) -> Stage {
    let Some(def) = profile.actions.get(call.action.0 as usize) else {
        return Stage::Nothing;
    };
    let args = Args { def, call };
    let at = flight.state.position;
    let hover = |seconds| plain(Motion::Hover { seconds });
    // A flight to a point faces along it; moves by an offset keep the heading.
    let go = |to: [f64; 3], absolute: bool| Stage::Move {
        motion: Motion::GoTo {
            to,
            arrive_by: None,
        },
        face: true,
        carry: None,
        absolute,
    };
    let by = |d: [f64; 3]| Stage::Move {
        motion: Motion::GoTo {
            to: add(at, d),
            arrive_by: None,
        },
        face: false,
        carry: None,
        absolute: false,
    };
    let handle = |carry| Stage::Move {
        motion: Motion::Manipulate,
        face: false,
        absolute: false,
        carry,
    };
    match def.behavior {
        Behavior::TakeOff => plain(Motion::TakeOff),
        Behavior::Land => plain(Motion::Land),
        Behavior::Stabilize => hover(STABILIZE_SECONDS),
        Behavior::Hover => hover(args.number(Role::Duration).unwrap_or(0.0)),
        Behavior::Flip => hover(FLIP_SECONDS),
        Behavior::Turn => Stage::Rotate {
            heading: match (args.number(Role::Heading), args.number(Role::Angle)) {
                (Some(a), _) => a,
                (_, Some(a)) => flight.heading + a,
                _ => flight.heading,
            },
        },
        Behavior::PickUp => handle(Some(true)),
        Behavior::Drop => handle(Some(false)),
        Behavior::Memorize => Stage::Memorize(call.written_labels(profile).collect()),
        Behavior::GoToPoint => match (args.get(Role::Point), args.point(Role::Offset)) {
            (Some(ArgValue::Point(p)), _) => go(*p, true),
            (Some(ArgValue::Label(l)), _) => match flight.labels.get(l.0 as usize) {
                Some(Some(p)) => go(*p, true),
                _ => Stage::Lose,
            },
            (_, Some(d)) => go(add(at, d), false),
            _ => Stage::Lose,
        },
        Behavior::Move => {
            let offset = match (args.point(Role::Offset), args.word(Role::Direction)) {
                (Some(d), _) => Some(d),
                (_, Some(word)) => Direction::from_word(word).map(|u| {
                    let distance = args.number(Role::Distance).unwrap_or(0.0);
                    u.world(flight.heading).map(|c| c * distance)
                }),
                _ => None,
            };
            offset.map_or(Stage::Lose, by)
        }
        Behavior::MoveForwards => {
            let d = args.number(Role::Distance).unwrap_or(0.0);
            by(Direction::Forward.world(flight.heading).map(|c| c * d))
        }
        Behavior::FlyThroughFrame => args
            .word(Role::FrameColor)
            .and_then(|colour| through(world, colour, at))
            .unwrap_or(Stage::Lose),
        // Where an exploration ends is not known before flying.
        Behavior::Explore => Stage::Lose,
    }
}

fn plain(motion: Motion) -> Stage {
    Stage::Move {
        motion,
        face: false,
        carry: None,
        absolute: false,
    }
}

/// The nearest frame of `colour`, flown through from the side the vehicle is on.
fn through(world: &World, colour: &str, at: [f64; 3]) -> Option<Stage> {
    let d2 = |c: [f64; 3]| (c[0] - at[0]).powi(2) + (c[1] - at[1]).powi(2) + (c[2] - at[2]).powi(2);
    let frame = world
        .frames
        .iter()
        .filter(|f| f.color == colour)
        .min_by(|a, b| d2(a.center.into()).total_cmp(&d2(b.center.into())))?;
    let centre: [f64; 3] = frame.center.into();
    let (s, c) = frame.facing_deg.to_radians().sin_cos();
    let ahead = (at[0] - centre[0]) * c + (at[1] - centre[1]) * s > 0.0;
    let sign = if ahead { -1.0 } else { 1.0 };
    let off = [sign * c * THROUGH, sign * s * THROUGH, 0.0];
    Some(Stage::Through {
        before: [centre[0] - off[0], centre[1] - off[1], centre[2]],
        beyond: add(centre, off),
    })
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// The heading after flying `trajectory` facing along it: its last segment long enough to
/// turn to (`TURN_MIN`), else `heading`.
pub fn facing(trajectory: &[[f64; 3]], heading: f64) -> f64 {
    trajectory
        .windows(2)
        .rev()
        .map(|w| (w[1][0] - w[0][0], w[1][1] - w[0][1]))
        .find(|(dx, dy)| dx.hypot(*dy) > TURN_MIN)
        .map_or(heading, |(dx, dy)| dy.atan2(dx).to_degrees())
}

/// An action's arguments by the role they play.
struct Args<'a> {
    def: &'a Action,
    call: &'a ActionCall,
}

impl<'a> Args<'a> {
    fn get(&self, role: Role) -> Option<&'a ArgValue> {
        let index = self.def.argument_for(role)?;
        self.call
            .arguments
            .iter()
            .find(|a| a.index == index)
            .map(|a| &a.value)
    }

    fn number(&self, role: Role) -> Option<f64> {
        match self.get(role)? {
            ArgValue::Number(x) => Some(*x),
            _ => None,
        }
    }

    fn point(&self, role: Role) -> Option<[f64; 3]> {
        match self.get(role)? {
            ArgValue::Point(p) => Some(*p),
            _ => None,
        }
    }

    fn word(&self, role: Role) -> Option<&'a str> {
        let ArgValue::Enum(i) = self.get(role)? else {
            return None;
        };
        let arg = &self.def.arguments[self.def.argument_for(role)?];
        arg.values.get(*i).map(String::as_str)
    }
}
