//! The tags of the format (`docs/bytecode.md`): each set of numbers that says what a section, a
//! record or a field is, as one enum whose discriminants are the stored values. The writer
//! stores `tag as u8`, the reader turns a byte back with `TryFrom<u8>` (a value that is no tag of
//! the set is an [`UnknownTag`] naming the set), and the disassembler writes a tag's `name`.
//!
//! The program's own enums whose discriminants are tags (`Behavior`, `Role`, `ParamType`,
//! `Source`, `Comparison`, `Outcome`) get their conversions here; the kinds of the records whose variants carry data
//! (conditions, values, arguments, terminations) are enums of their own.

use super::Section;
use crate::behavior::{Behavior, Role};
use crate::program::{
    ArgValue, Comparison, Condition, Outcome, ParamType, Source, Termination, Value,
};
use std::fmt;

/// A byte that is none of the tags of its set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnknownTag {
    /// The set, in words: `termination kind`, `comparison`...
    pub set: &'static str,
    pub tag: u8,
}

impl fmt::Display for UnknownTag {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {} {}", self.set, self.tag)
    }
}

impl std::error::Error for UnknownTag {}

/// `ALL` and `TryFrom<u8>` for a tag enum, and `name` when names are given. A variant left out
/// of the list does not compile (the list is matched against the enum).
macro_rules! tags {
    ($ty:ident, $set:literal, [$($variant:ident),+ $(,)?]) => {
        const _: () = {
            #[allow(dead_code)]
            fn every_variant_is_listed(t: $ty) {
                match t {
                    $($ty::$variant => {}),+
                }
            }
        };

        impl $ty {
            /// Every tag, in the order of their values.
            pub const ALL: [$ty; <[&str]>::len(&[$(stringify!($variant)),+])] =
                [$($ty::$variant),+];
        }

        impl TryFrom<u8> for $ty {
            type Error = UnknownTag;

            fn try_from(tag: u8) -> Result<$ty, UnknownTag> {
                $ty::ALL
                    .into_iter()
                    .find(|t| *t as u8 == tag)
                    .ok_or(UnknownTag { set: $set, tag })
            }
        }
    };
    ($ty:ident, $set:literal, [$($variant:ident => $name:literal),+ $(,)?]) => {
        tags!($ty, $set, [$($variant),+]);

        impl $ty {
            /// The tag in words, as the disassembler writes it.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }
        }
    };
}

tags!(Behavior, "action behaviour", [
    TakeOff => "take_off",
    Land => "land",
    Stabilize => "stabilize",
    Hover => "hover",
    GoToPoint => "go_to_point",
    Move => "move",
    MoveForwards => "move_forwards",
    Turn => "turn",
    Flip => "flip",
    FlyThroughFrame => "fly_through_frame",
    Explore => "explore",
    PickUp => "pick_up",
    Drop => "drop",
    Memorize => "memorize",
]);

tags!(Role, "argument role", [
    Other => "other",
    Point => "point",
    Offset => "offset",
    Direction => "direction",
    Distance => "distance",
    Duration => "duration",
    Heading => "heading",
    Angle => "angle",
    FrameColor => "frame_color",
]);

tags!(Section, "section kind", [
    Vocabulary => "vocabulary",
    Numbers => "numbers",
    Points => "points",
    Texts => "texts",
    Conditions => "conditions",
    Calls => "calls",
    States => "states",
    Events => "events",
    Labels => "labels",
    Debug => "debug",
]);

tags!(ParamType, "parameter type", [
    Number => "number",
    Set => "set of numbers",
    Enum => "enumeration",
    Bool => "yes/no",
    Task => "task",
]);

tags!(Source, "parameter source", [
    Vehicle => "the vehicle",
    CurrentTask => "the current task",
    ActionOutcome => "the action's outcome",
    ActionFailure => "the action's failure",
]);

tags!(Comparison, "comparison", [
    Equal => "=",
    NotEqual => "!=",
    Less => "<",
    LessOrEqual => "<=",
    Greater => ">",
    GreaterOrEqual => ">=",
    Includes => "includes",
]);

tags!(Outcome, "outcome", [
    Completed => "completed",
    Aborted => "aborted",
    Failed => "failed",
]);

/// What a condition record is: the low two bits of its head byte.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum ConditionKind {
    Compare = 0,
    Known = 1,
    InState = 2,
    Const = 3,
}

tags!(
    ConditionKind,
    "condition kind",
    [Compare, Known, InState, Const]
);

impl ConditionKind {
    pub fn of(condition: &Condition) -> ConditionKind {
        match condition {
            Condition::Compare { .. } => ConditionKind::Compare,
            Condition::Known { .. } => ConditionKind::Known,
            Condition::InState { .. } => ConditionKind::InState,
            Condition::Const(_) => ConditionKind::Const,
        }
    }
}

/// What a comparison's constant is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum ValueKind {
    Number = 0,
    Enum = 1,
    Bool = 2,
}

tags!(ValueKind, "value kind", [Number, Enum, Bool]);

impl ValueKind {
    pub fn of(value: &Value) -> ValueKind {
        match value {
            Value::Number(_) => ValueKind::Number,
            Value::Enum(_) => ValueKind::Enum,
            Value::Bool(_) => ValueKind::Bool,
        }
    }
}

/// What an argument's value is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum ArgKind {
    Number = 0,
    Point = 1,
    Enum = 2,
    Bool = 3,
    Text = 4,
    Label = 5,
}

tags!(
    ArgKind,
    "argument kind",
    [Number, Point, Enum, Bool, Text, Label]
);

impl ArgKind {
    pub fn of(value: &ArgValue) -> ArgKind {
        match value {
            ArgValue::Number(_) => ArgKind::Number,
            ArgValue::Point(_) => ArgKind::Point,
            ArgValue::Enum(_) => ArgKind::Enum,
            ArgValue::Bool(_) => ArgKind::Bool,
            ArgValue::Text(_) => ArgKind::Text,
            ArgValue::Label(_) => ArgKind::Label,
        }
    }
}

/// How the mission goes on after an event's handler.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum TerminationKind {
    Next = 0,
    Continue = 1,
    Repeat = 2,
    Abort = 3,
    Jump = 4,
    End = 5,
}

tags!(TerminationKind, "termination kind", [
    Next => "next",
    Continue => "continue",
    Repeat => "repeat",
    Abort => "abort",
    Jump => "jump to",
    End => "end",
]);

impl TerminationKind {
    pub fn of(termination: &Termination) -> TerminationKind {
        match termination {
            Termination::Next => TerminationKind::Next,
            Termination::Continue => TerminationKind::Continue,
            Termination::Repeat(_) => TerminationKind::Repeat,
            Termination::Abort(_) => TerminationKind::Abort,
            Termination::Jump(_) => TerminationKind::Jump,
            Termination::End(_) => TerminationKind::End,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every tag converts back to itself, and the byte after the last is refused.
    #[test]
    fn every_tag_reads_back_and_the_next_byte_is_unknown() {
        fn check<T: Copy + PartialEq + std::fmt::Debug + TryFrom<u8, Error = UnknownTag>>(
            all: &[T],
            to_u8: impl Fn(T) -> u8,
            first: u8,
            set: &str,
        ) {
            for (i, &t) in all.iter().enumerate() {
                assert_eq!(to_u8(t), first + i as u8, "{t:?}: tags are consecutive");
                assert_eq!(T::try_from(to_u8(t)), Ok(t));
            }
            let next = first + all.len() as u8;
            let e = T::try_from(next).unwrap_err();
            assert_eq!(e.to_string(), format!("unknown {set} {next}"));
        }
        check(&Section::ALL, |t| t as u8, 1, "section kind");
        check(&ParamType::ALL, |t| t as u8, 0, "parameter type");
        check(&Source::ALL, |t| t as u8, 0, "parameter source");
        check(&Comparison::ALL, |t| t as u8, 0, "comparison");
        check(&Outcome::ALL, |t| t as u8, 0, "outcome");
        check(&ConditionKind::ALL, |t| t as u8, 0, "condition kind");
        check(&ValueKind::ALL, |t| t as u8, 0, "value kind");
        check(&ArgKind::ALL, |t| t as u8, 0, "argument kind");
        check(&TerminationKind::ALL, |t| t as u8, 0, "termination kind");
    }
}
