//! The program's names bound once, at `Sim::new`, to what the simulator knows: actions to
//! behaviours with their argument indices, skills, parameters to sensed values, failure reasons.
//! Only the vocabulary's lookup methods are used (names may be stored hashed). A name the program
//! uses and the simulator does not know stays unbound: such an action fails when requested,
//! such a parameter has no value.

use tml_runtime::Program;
use tml_runtime::program::NONE;
use tml_vehicle::world::World;

/// The behaviours the simulator carries out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    TakeOff,
    Land,
    Stabilize,
    Wait,
    GoToPoint,
    Move,
    MoveForwards,
    RotateYaw,
    Flip,
    GoToRectangle,
    ExploreSpace,
    PickUp,
    Drop,
    Memorize,
}

/// The actions by profile name, with the names of the arguments the simulator reads.
const ACTIONS: [(&str, Kind, &[&str]); 14] = [
    ("TAKE_OFF", Kind::TakeOff, &[]),
    ("LAND", Kind::Land, &[]),
    ("STABILIZE", Kind::Stabilize, &[]),
    ("WAIT", Kind::Wait, &["duration"]),
    (
        "GO_TO_POINT",
        Kind::GoToPoint,
        &["coordinates", "relative coordinates"],
    ),
    (
        "MOVE",
        Kind::Move,
        &["coordinates", "direction", "distance"],
    ),
    ("MOVE_FORWARDS", Kind::MoveForwards, &["distance"]),
    (
        "ROTATE_YAW",
        Kind::RotateYaw,
        &["orientation angle", "rotation angle"],
    ),
    ("FLIP", Kind::Flip, &["direction"]),
    ("GO_TO_RECTANGLE", Kind::GoToRectangle, &["frame color"]),
    ("EXPLORE_SPACE", Kind::ExploreSpace, &[]),
    ("PICK_UP_ITEM", Kind::PickUp, &[]),
    ("DROP_ITEM", Kind::Drop, &[]),
    ("MEMORIZE_POINT", Kind::Memorize, &[]),
];

/// MOVE's directions, relative to the heading.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Direction {
    Forward,
    Backward,
    Left,
    Right,
    Up,
    Down,
}

const DIRECTIONS: [(&str, Direction); 6] = [
    ("forward", Direction::Forward),
    ("backward", Direction::Backward),
    ("left", Direction::Left),
    ("right", Direction::Right),
    ("up", Direction::Up),
    ("down", Direction::Down),
];

/// An action the simulator knows.
#[derive(Debug, Clone)]
pub(crate) struct Bound {
    pub name: &'static str,
    pub kind: Kind,
    /// By position in `ACTIONS`' argument list: the argument's index, or [`NONE`].
    pub args: [u32; 3],
    /// MOVE: (word index, direction).
    pub directions: Vec<(u32, Direction)>,
}

/// What a vocabulary parameter reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Feed {
    Unknown,
    Battery,
    Aruco,
    Visual,
    /// By index into `World::items` / `World::buckets`.
    Item(usize),
    Bucket(usize),
    Color,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Skills {
    pub avoid: Option<u32>,
    pub aruco: Option<u32>,
    pub visual: Option<u32>,
    pub self_locate: [Option<u32>; 2],
    pub items: Option<u32>,
    pub buckets: Option<u32>,
}

#[derive(Debug, Clone)]
pub(crate) struct Names {
    /// By vocabulary action.
    pub actions: Vec<Option<Bound>>,
    pub skills: Skills,
    /// By world frame: its colour's word in GO_TO_RECTANGLE's `frame color`.
    pub frame_words: Vec<Option<u32>>,
    /// By vocabulary parameter.
    pub feeds: Vec<Feed>,
    /// By world frame: its colour's word in `observed_color`.
    pub color_words: Vec<Option<u32>>,
    /// `ACTION_FAILURE`'s words, or [`NONE`].
    pub timeout: u32,
    pub general: u32,
    pub infeasible: u32,
}

impl Names {
    pub(crate) fn bind(world: &World, program: &Program) -> Names {
        let v = &program.vocabulary;
        let mut actions = vec![None; v.actions.len()];
        let mut frame_words = vec![None; world.frames.len()];
        for (name, kind, arguments) in ACTIONS {
            let Some(a) = v.action(name) else { continue };
            let def = &v.actions[a as usize];
            let mut args = [NONE; 3];
            for (slot, arg) in args.iter_mut().zip(arguments) {
                *slot = def.argument(arg).unwrap_or(NONE);
            }
            let words = |slot: usize| args[slot] != NONE;
            let directions = if kind == Kind::Move && words(1) {
                let d = &def.arguments[args[1] as usize];
                DIRECTIONS
                    .iter()
                    .filter_map(|&(w, dir)| d.value(w).map(|i| (i, dir)))
                    .collect()
            } else {
                Vec::new()
            };
            if kind == Kind::GoToRectangle && words(0) {
                let d = &def.arguments[args[0] as usize];
                frame_words = world.frames.iter().map(|f| d.value(&f.color)).collect();
            }
            actions[a as usize] = Some(Bound {
                name,
                kind,
                args,
                directions,
            });
        }
        let mut feeds = vec![Feed::Unknown; v.parameters.len()];
        let mut feed = |name: &str, f: Feed| {
            if let Some(p) = v.parameter(name) {
                feeds[p as usize] = f;
            }
        };
        feed("BATTERY_CHARGE_PERCENTAGE", Feed::Battery);
        feed("RECOGNIZED_ARUCO_MARKERS", Feed::Aruco);
        feed("visualMarker", Feed::Visual);
        feed("observed_color", Feed::Color);
        for (i, item) in world.items.iter().enumerate() {
            feed(&format!("Item {} found", item.name), Feed::Item(i));
        }
        for (i, bucket) in world.buckets.iter().enumerate() {
            feed(&format!("Bucket {} found", bucket.name), Feed::Bucket(i));
        }
        let color_words = match v.parameter("observed_color") {
            Some(p) => {
                let p = &v.parameters[p as usize];
                world.frames.iter().map(|f| p.value(&f.color)).collect()
            }
            None => vec![None; world.frames.len()],
        };
        Names {
            actions,
            skills: Skills {
                avoid: v.skill("AVOID_OBSTACLES"),
                aruco: v.skill("RECOGNIZE_ARUCO_MARKERS"),
                visual: v.skill("RECOGNIZE_VISUAL_MARKERS"),
                self_locate: [
                    v.skill("SELF_LOCATE_BY_MARKERS"),
                    v.skill("SELF_LOCALIZE_BY_ARUCO_MARKERS"),
                ],
                items: v.skill("RECOGNIZE_ITEMS"),
                buckets: v.skill("RECOGNIZE_BUCKETS"),
            },
            frame_words,
            feeds,
            color_words,
            timeout: reason(program, "timeout"),
            general: reason(program, "general"),
            infeasible: reason(program, "infeasible"),
        }
    }
}

/// The index of `word` in `ACTION_FAILURE`'s values, or [`NONE`].
pub(crate) fn reason(program: &Program, word: &str) -> u32 {
    let v = &program.vocabulary;
    v.parameter("ACTION_FAILURE")
        .and_then(|p| v.parameters[p as usize].value(word))
        .unwrap_or(NONE)
}
