//! The scripted environment: a vehicle made of a TOML script, the way to test a mission without a
//! simulator (`tmlrt mission.bin --script FILE`; the format is `docs/script.md`).
//!
//! Time is counted in whole steps of a fixed length, so a run is deterministic: the same program
//! and script always give the same observations. A script says how long each action takes and
//! how it ends (by action, or for particular requests: a task's, an event's, the n-th of an
//! action), which parameter values the vehicle reports from which time on, and how the battery
//! drains; a simple kinematic model moves the vehicle toward its targets so that MEMORIZE_POINT
//! stores a real point.
//!
//! [`Script::parse`] reads a script and binds every name in it to the program's vocabulary once
//! (an unknown name is an error with its line and column and the closest name the mission uses);
//! [`Script::vehicle`] gives a [`ScriptedVehicle`], the [`crate::vm::Vehicle`] the VM runs against.

mod format;
mod motion;
mod vehicle;

pub use vehicle::ScriptedVehicle;

/// A script bound to one program's vocabulary.
#[derive(Debug, Clone)]
pub struct Script {
    step_seconds: f64,
    start: [f64; 3],
    yaw: f64,
    take_off_altitude: f64,
    motion: bool,
    battery: f64,
    /// Percent per second.
    drain: f64,
    /// The vocabulary's `BATTERY_CHARGE_PERCENTAGE`, if the mission uses it.
    battery_parameter: Option<u32>,
    fallback: Reply,
    /// By action index.
    actions: Vec<Reply>,
    requests: Vec<Override>,
    /// In the order they apply (by step, then as written).
    changes: Vec<Change>,
    /// By call index: who makes the request.
    sites: Vec<Site>,
    /// By action index: its behaviour and what each argument means to it.
    motions: Vec<motion::Bound>,
    /// The task paths of the debug section (by task index), for overrides by task.
    task_paths: Vec<String>,
    /// How many parameters the vocabulary has.
    parameters: usize,
}

/// How a request ends, and when.
#[derive(Debug, Clone, PartialEq)]
struct Reply {
    /// Steps from the request to the end; [`NEVER`] for an action that runs forever.
    steps: u64,
    outcome: Ending,
}

/// An action that never ends.
const NEVER: u64 = u64::MAX;

#[derive(Debug, Clone, PartialEq)]
enum Ending {
    Done,
    /// The reason as written, and its index in the `ACTION_FAILURE` values (or `NONE`).
    Failed {
        reason: String,
        index: u32,
    },
}

/// A `[[request]]`: which requests it is for, and what it changes of their reply.
#[derive(Debug, Clone)]
struct Override {
    action: Option<u32>,
    /// A task index: requests by this task's leaves and those under it.
    task: Option<u32>,
    event: Option<u32>,
    /// From 1: only the n-th request matching the rest.
    nth: Option<u64>,
    steps: Option<u64>,
    outcome: Option<Ending>,
}

/// Who requests a call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Site {
    /// The source task of the leaf state.
    Task(u32),
    Event(u32),
    Unused,
}

/// A parameter value set from a step on.
#[derive(Debug, Clone)]
struct Change {
    step: u64,
    parameter: u32,
    value: Option<Value>,
}

/// A parameter's value, as the vehicle reports it.
#[derive(Debug, Clone, PartialEq)]
enum Value {
    Number(f64),
    /// Sorted, without duplicates.
    Set(Vec<f64>),
    /// Index into the parameter's `values`.
    Enum(u32),
    Bool(bool),
}

/// A script that cannot be read or does not fit the program, with where (lines and columns from
/// 1, columns in characters).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScriptError {
    pub line: u32,
    pub column: u32,
    pub message: String,
}

impl std::fmt::Display for ScriptError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

impl std::error::Error for ScriptError {}

impl Script {
    /// Reads a script and binds it to the program's vocabulary and debug names.
    pub fn parse(text: &str, program: &crate::Program) -> Result<Script, ScriptError> {
        format::parse(text, program)
    }

    /// The length of a step, in seconds.
    pub fn step_seconds(&self) -> f64 {
        self.step_seconds
    }

    /// The simulated time at a step, in seconds.
    pub fn time(&self, step: u64) -> f64 {
        step as f64 * self.step_seconds
    }

    /// Whether `task` is `ancestor` or inside it (by their paths).
    fn within(&self, task: u32, ancestor: u32) -> bool {
        let (Some(path), Some(prefix)) = (
            self.task_paths.get(task as usize),
            self.task_paths.get(ancestor as usize),
        ) else {
            return false;
        };
        path == prefix
            || path
                .strip_prefix(prefix.as_str())
                .is_some_and(|r| r.starts_with('/'))
    }

    /// A vehicle at step 0, where the script starts it.
    pub fn vehicle(&self) -> ScriptedVehicle<'_> {
        ScriptedVehicle::new(self)
    }
}

#[cfg(test)]
mod tests;
