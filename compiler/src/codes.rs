//! Diagnostic codes: one per kind of problem, never reused or renumbered.
//!
//! Each code has a level (error or warning), which every diagnostic of the code is reported at,
//! and a long explanation in `compiler/explain/TMLnnnn.md` (what it means, a failing
//! example, the fixed one), printed by `tmlc --explain`.

use crate::Level;
use serde::{Serialize, Serializer};
use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Code(pub u16);

impl Code {
    /// The code's entry in the registry; None for a number no code has.
    pub fn info(self) -> Option<&'static CodeInfo> {
        ALL.binary_search_by_key(&self, |info| info.code)
            .ok()
            .map(|i| &ALL[i])
    }

    /// The level the code's diagnostics are reported at: the registry's (an error for a
    /// number no code has).
    pub fn level(self) -> Level {
        self.info().map_or(Level::Error, |info| info.level)
    }
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "TML{:04}", self.0)
    }
}

impl Serialize for Code {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

pub struct CodeInfo {
    pub code: Code,
    pub name: &'static str,
    /// The level its diagnostics are reported at, unless the command line (`-A`, `-W`, `-D`)
    /// says otherwise for a warning.
    pub level: Level,
    pub summary: &'static str,
    pub explanation: &'static str,
}

macro_rules! codes {
    ($($name:ident = $num:literal, $file:literal, $level:ident, $summary:literal;)*) => {
        $(pub const $name: Code = Code($num);)*

        /// Every code, in numeric order.
        pub static ALL: &[CodeInfo] = &[
            $(CodeInfo {
                code: $name,
                name: stringify!($name),
                level: Level::$level,
                summary: $summary,
                explanation: include_str!(concat!("../explain/", $file, ".md")),
            },)*
        ];
    };
}

codes! {
    // Reading the file and its XML.
    XML_SYNTAX = 1, "TML0001", Error, "the file is not well-formed XML";
    UNEXPECTED_EOF = 2, "TML0002", Error, "the file ends inside an element";
    INVALID_UTF8 = 3, "TML0003", Error, "the file is not valid UTF-8";
    DOCTYPE_REFUSED = 4, "TML0004", Error, "a DOCTYPE or entity declaration is refused";
    UNKNOWN_ENTITY = 5, "TML0005", Error, "an entity reference is not one of XML's five";
    TOO_DEEP = 6, "TML0006", Error, "elements nest deeper than the limit";
    TOO_LARGE = 7, "TML0007", Error, "the file is larger than the limit";
    EMPTY_DOCUMENT = 8, "TML0008", Error, "the file holds no element";
    UNEXPECTED_TEXT = 9, "TML0009", Error, "text stands where only elements belong";
    DUPLICATE_ATTRIBUTE = 10, "TML0010", Error, "an attribute is given twice";
    CONTENT_AFTER_ROOT = 11, "TML0011", Error, "something follows the root element";
    TOO_MANY = 12, "TML0012", Error, "an element has more attributes than the limit";
    MISMATCHED_END_TAG = 13, "TML0013", Error, "a closing tag does not match the open element";
    // Dialects and structure.
    ROOT_NOT_MISSION = 100, "TML0100", Error, "the root element is not <mission>";
    DIALECT_D2 = 101, "TML0101", Error, "a D2 (macro task) file";
    DIALECT_D3 = 102, "TML0102", Error, "a D3 (behaviours and beliefs) file";
    UNKNOWN_ELEMENT = 103, "TML0103", Error, "an element TML does not have";
    MISPLACED_ELEMENT = 104, "TML0104", Error, "an element stands where it is not allowed";
    UNKNOWN_ATTRIBUTE = 105, "TML0105", Error, "an attribute the element does not have";
    MISSING_ATTRIBUTE = 106, "TML0106", Error, "a required attribute is missing";
    SEVERAL_ACTIONS = 107, "TML0107", Error, "a task has more than one action";
    EMPTY_TASK = 108, "TML0108", Error, "a task has neither an action nor subtasks";
    ACTION_AND_SUBTASKS = 109, "TML0109", Error, "a task has both an action and subtasks";
    DUPLICATE_ELEMENT = 110, "TML0110", Error, "an element that may appear once appears again";
    NO_TASKS = 111, "TML0111", Error, "the mission has no task";
    NO_TERMINATION = 112, "TML0112", Error, "an event has no <termination>";
    ARGUMENT_AFTER_ACTION = 113, "TML0113", Warning, "an <argument> stands after a self-closed <action/>";
    ELEMENT_ORDER = 114, "TML0114", Warning, "an element stands after one that should follow it";
    EMPTY_VALUE = 115, "TML0115", Error, "an attribute value is empty";
    STRAY_ARGUMENT = 116, "TML0116", Error, "an <argument> outside any action";
    EVENT_WITHOUT_CONDITION = 117, "TML0117", Warning, "an event has no condition";
    // Names from the vehicle profile and the language.
    UNKNOWN_ACTION = 200, "TML0200", Error, "an action the vehicle profile does not have";
    UNKNOWN_SKILL = 201, "TML0201", Error, "a skill the vehicle profile does not have";
    UNKNOWN_PARAMETER = 202, "TML0202", Error, "a parameter the vehicle profile does not have";
    UNKNOWN_COMPARISON = 203, "TML0203", Error, "a comparison TML does not have";
    UNKNOWN_MODE = 204, "TML0204", Error, "a termination mode TML does not have";
    NAME_CASE = 205, "TML0205", Warning, "a name differs from the profile's only in case";
    DEPRECATED_D0 = 206, "TML0206", Warning, "a D0 (first release) form, deprecated";
    // Arguments.
    UNKNOWN_ARGUMENT = 300, "TML0300", Error, "an argument the action does not take";
    MISSING_ARGUMENT = 301, "TML0301", Error, "a required argument is missing";
    DUPLICATE_ARGUMENT = 302, "TML0302", Error, "an argument is given twice";
    EXPECTED_NUMBER = 303, "TML0303", Error, "a value is not a number";
    MALFORMED_POINT = 304, "TML0304", Error, "a value is not a point (x, y, z)";
    INVALID_ENUM = 305, "TML0305", Error, "a value is not one of the allowed words";
    EXPECTED_YES_NO = 306, "TML0306", Error, "a value is not yes or no";
    VALUE_AND_LABEL = 307, "TML0307", Error, "an argument needs exactly one of value and label";
    LABEL_NOT_ALLOWED = 308, "TML0308", Error, "an argument that cannot be read from memory has a label";
    OUT_OF_RANGE = 309, "TML0309", Error, "a number is outside the allowed range";
    CONFLICTING_ARGUMENTS = 310, "TML0310", Error, "arguments that exclude each other are both given";
    EXPECTED_LABEL = 311, "TML0311", Error, "an argument that writes memory has no label";
    // Conditions and repeat.
    COMPARISON_TYPE = 400, "TML0400", Error, "the comparison does not fit the parameter's type";
    KNOWN_ON_PARAMETER = 401, "TML0401", Error, "`known` is used on a parameter";
    LABEL_NEEDS_KNOWN = 402, "TML0402", Error, "a label condition uses a comparison other than `known`";
    MALFORMED_CONDITION = 403, "TML0403", Error, "a condition has no form TML knows";
    SET_EQUAL = 404, "TML0404", Warning, "a set parameter is compared with `equal`";
    CURRENT_TASK_IN_TASK = 405, "TML0405", Error, "`currentTask` used in a task's condition";
    INVALID_REPEAT = 410, "TML0410", Error, "`repeat times` is not a positive integer";
    // Task references.
    UNKNOWN_TASK = 500, "TML0500", Error, "a task reference matches no task";
    AMBIGUOUS_TASK = 501, "TML0501", Error, "a task reference matches several tasks";
    TASK_CASE = 502, "TML0502", Warning, "a task reference differs from the task's name only in case";
    TARGET_IGNORED = 503, "TML0503", Warning, "a `task` attribute on a termination mode that takes none";
    // Memory labels.
    LABEL_NEVER_WRITTEN = 600, "TML0600", Error, "a label is read but never memorized";
    LABEL_MAYBE_UNSET = 601, "TML0601", Warning, "a label may be unset when it is read";
    LABEL_NEVER_READ = 602, "TML0602", Warning, "a label is memorized but never read";
    // The vehicle profile.
    PROFILE_SYNTAX = 700, "TML0700", Error, "the profile is not valid TOML";
    PROFILE_SCHEMA = 701, "TML0701", Error, "the profile has a key or value of the wrong kind";
    PROFILE_INVALID = 702, "TML0702", Error, "the profile contradicts itself";
    // Graph checks over the state machine.
    DEAD_TASK = 800, "TML0800", Warning, "a task can never run";
    DEAD_EVENT = 801, "TML0801", Warning, "an event can never fire";
    IDLE_LOOP = 802, "TML0802", Warning, "a jump or repeat can loop without moving the vehicle";
    ENDS_AIRBORNE = 803, "TML0803", Warning, "the mission may complete with the vehicle in the air";
    GROUNDED_MOVE = 804, "TML0804", Warning, "an action that needs the air may run on the ground";
    ANALYSIS_SKIPPED = 805, "TML0805", Warning, "the graph checks were skipped: too many events watch too many tasks";

    // World files of the simulator (`tmlrt --sim --world`, `docs/world.md`): found by
    // `tml_vehicle::world`, listed here so that `tmlc --explain` explains every code.
    WORLD_SYNTAX = 900, "TML0900", Error, "the world file is not TOML";
    WORLD_UNKNOWN_KEY = 901, "TML0901", Error, "the world file has a key or section the format does not have";
    WORLD_WRONG_TYPE = 902, "TML0902", Error, "a world file value is of the wrong kind";
    WORLD_MISSING_KEY = 903, "TML0903", Error, "a world file lacks a required section or key";
    WORLD_OUT_OF_RANGE = 904, "TML0904", Error, "a world file number is out of range";
    WORLD_GEOMETRY = 905, "TML0905", Error, "the parts of a world do not fit together";
    WORLD_UNKNOWN_WORD = 906, "TML0906", Error, "a world file word is not one the format knows";

    // Physical feasibility (`tmlc --world W`, `docs/feasibility.md`): the mission walked as it
    // flies through the world, each action against the vehicle's limits.
    TOO_CLOSE = 1000, "TML1000", Error, "an action takes the vehicle too close to an obstacle";
    BATTERY_SHORT = 1001, "TML1001", Error, "the battery does not last through an action";
    TOO_SLOW = 1002, "TML1002", Error, "a leg cannot be flown in the time it has";
    OUTSIDE_FENCE = 1003, "TML1003", Error, "an action leaves the geofence or goes above the ceiling";
    NO_PATH = 1004, "TML1004", Error, "AVOID_OBSTACLES finds no path to the destination";
    STRAIGHT_INTO_OBSTACLE = 1005, "TML1005", Error, "a straight leg without AVOID_OBSTACLES passes too close to an obstacle";
    NO_RETURN = 1007, "TML1007", Warning, "after an action the vehicle cannot return to its take-off point and land";

    // The project file `tml.toml` (`docs/editors.md`), read by `tmlc` and the language server.
    PROJECT_INVALID = 1100, "TML1100", Error, "the project file `tml.toml` is not valid";
    PROJECT_FILE = 1101, "TML1101", Error, "a file the project file names cannot be used";
}

/// The code `text` names: `TML0600`, `tml0600`, `0600` or `600`.
pub fn lookup(text: &str) -> Option<&'static CodeInfo> {
    number(text).and_then(|n| Code(n).info())
}

/// The number `text` writes a code with, registered or not.
pub fn number(text: &str) -> Option<u16> {
    let digits = text
        .trim()
        .strip_prefix("TML")
        .or_else(|| text.trim().strip_prefix("tml"))
        .unwrap_or(text.trim());
    digits.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_in_order_once_and_named_by_their_file() {
        for pair in ALL.windows(2) {
            assert!(
                pair[0].code < pair[1].code,
                "{} then {}",
                pair[0].code,
                pair[1].code
            );
        }
        for info in ALL {
            assert_eq!(info.code.info().map(|i| i.code), Some(info.code));
            assert!(info.explanation.starts_with(&format!("# {}: ", info.code)));
        }
        assert!(Code(9999).info().is_none());
        assert_eq!(Code(9999).level(), Level::Error);
        assert_eq!(LABEL_NEVER_READ.level(), Level::Warning);
        assert_eq!(UNKNOWN_ACTION.level(), Level::Error);
    }
}
