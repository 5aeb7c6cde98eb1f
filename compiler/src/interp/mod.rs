//! The reference interpreter: the IR executed step by step against an environment, slowly and
//! plainly, exactly as `docs/semantics.md` says (rules are cited as `S1`...). It is the oracle the
//! optimizer and the bytecode VM are tested against, so it favours being obviously right over
//! being fast; the one shortcut it takes (S3, skipping the remaining runs of a state whose whole
//! run, begun at its first child, requested nothing within one step) is exact.
//!
//! [`script`] is the scripted environment (its format is in the document), [`trace`] what a run
//! shows. `tests/semantics/` holds a case per rule, run by `tests/semantics.rs`.

mod machine;
pub mod timeline;
pub mod trace;

pub use timeline::{Environment, Observation, ParamValue, Status, Timeline, TimelineError};
pub use trace::{By, End, Entry, Trace};

use crate::ir::Module;
use crate::profile::Profile;

/// The step limit used when none is given.
pub const DEFAULT_MAX_STEPS: u64 = 100_000;

/// Runs the mission against a script, for at most `max_steps` steps after step 0.
pub fn run(module: &Module, profile: &Profile, script: &Timeline, max_steps: u64) -> Trace {
    let mut env = script.environment(profile);
    run_in(module, profile, &mut env, max_steps)
}

/// Runs the mission against a script with a detailed trace: the states entered, left and
/// skipped, the skills switched, the actions' ends and the labels written beside the requests,
/// events and end (for holding the VM to the interpreter event by event; the optimizer keeps
/// only what [`run`] shows).
pub fn run_detailed(
    module: &Module,
    profile: &Profile,
    script: &Timeline,
    max_steps: u64,
) -> Trace {
    let mut env = script.environment(profile);
    machine::Machine::new(module, profile)
        .detailed()
        .run(&mut env, max_steps)
}

/// Runs the mission against any environment.
pub fn run_in(
    module: &Module,
    profile: &Profile,
    env: &mut dyn Environment,
    max_steps: u64,
) -> Trace {
    machine::Machine::new(module, profile).run(env, max_steps)
}
