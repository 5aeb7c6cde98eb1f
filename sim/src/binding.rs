//! The program bound once, at `Sim::new`, to what the simulator knows: actions by their
//! behaviour and their arguments by role (never by name: every behaviour is one the simulator
//! flies), skills and parameters to sensed values by the profile's names, failure reasons.
//! Only the vocabulary's lookup methods are used (names may be stored hashed). A skill or
//! parameter the simulator does not know stays unbound: such a parameter has no value.

use std::sync::Arc;
use tml_runtime::Program;
use tml_runtime::behavior::{Behavior, Direction, Role};
use tml_runtime::program::NONE;
use tml_vehicle::world::World;

/// An action the simulator knows: every behaviour is one.
#[derive(Debug, Clone)]
pub(crate) struct Bound {
    /// The action's name for notes: its text, or `#` and its hash in a stripped program.
    pub name: Arc<str>,
    pub kind: Behavior,
    /// By position in the behaviour's roles (`Behavior::roles`): the argument's index, or
    /// [`NONE`].
    pub args: [u32; 3],
    /// A direction argument's words: the direction of each, by word index.
    pub directions: Vec<Option<Direction>>,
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
        for (a, def) in v.actions.iter().enumerate() {
            let kind = def.behavior;
            let mut args = [NONE; 3];
            for (slot, &role) in args.iter_mut().zip(kind.roles()) {
                *slot = def.argument_for(role).unwrap_or(NONE);
            }
            let directions = match def.argument_for(Role::Direction) {
                Some(d) => def.arguments[d as usize]
                    .values
                    .iter()
                    .map(Direction::of)
                    .collect(),
                None => Vec::new(),
            };
            if let Some(f) = def.argument_for(Role::FrameColor) {
                let d = &def.arguments[f as usize];
                frame_words = world.frames.iter().map(|f| d.value(&f.color)).collect();
            }
            actions[a] = Some(Bound {
                name: def.name.to_string().into(),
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
