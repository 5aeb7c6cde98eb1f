//! What a run shows, as it happens: the VM reports each observable event to a [`Sink`] by index
//! (calls, events, states, labels, skills), never by name, so that reporting allocates nothing;
//! a trace writer or a test resolves the names through the program (and its debug section).

use super::vehicle::Status;
use crate::program::Outcome;

/// Who requested an action.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum By {
    /// The leaf state (index into `Program::states`; its `task` names the source task).
    Task(u32),
    /// The event (index into `Program::events`) whose handler runs.
    Event(u32),
}

/// Why a run stopped without an outcome of the mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fault {
    /// A step did more work than the machine's instruction budget allows
    /// ([`crate::vm::Machine::set_budget`]).
    Budget,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    Outcome(Outcome),
    Fault(Fault),
}

/// The active skills, as a view of the machine's counters (a skill is active when at least one
/// active state switched it on, S4).
#[derive(Clone, Copy)]
pub struct Skills<'a>(pub(crate) &'a [u32]);

impl<'a> Skills<'a> {
    pub fn contains(&self, skill: u32) -> bool {
        self.0.get(skill as usize).is_some_and(|&n| n > 0)
    }

    /// The active skills by index, ascending (the profile's order).
    pub fn iter(&self) -> impl Iterator<Item = u32> + 'a {
        self.0
            .iter()
            .enumerate()
            .filter(|(_, n)| **n > 0)
            .map(|(s, _)| s as u32)
    }
}

impl std::fmt::Debug for Skills<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

/// One observable event of a step.
#[derive(Debug, Clone, Copy)]
pub enum VmEvent<'a> {
    /// An action was requested (index into `Program::calls`), with the skills active then. Every
    /// request is reported, those the VM performs itself in a handler (S9a) included.
    Request {
        call: u32,
        by: By,
        skills: Skills<'a>,
    },
    /// The action requested by `call` ended: the vehicle reported it done or failed, or (for
    /// one the VM performs itself) at once.
    ActionEnd { call: u32, status: Status },
    /// An event fired (index into `Program::events`).
    Fire { event: u32 },
    /// A run of a state began: its guard held (or was not evaluated, for the ancestors a jump
    /// enters, S11e) and its skills are on. `run` counts from 1.
    TaskEnter { state: u32, run: u32 },
    /// A run of a state ended: its skills are off.
    TaskExit { state: u32 },
    /// A state's guard was false on entry: nothing of it happens (S2).
    TaskSkip { state: u32 },
    /// A skill was switched on or off (the first active state listing it entered, the last left).
    Skill { skill: u32, on: bool },
    /// A label was written with the vehicle's position (S5, S9a).
    Memorize { label: u32, point: [f64; 3] },
    /// The run ended; it is the last event.
    End { end: End },
}

/// Receives the events of a run, each with the step it happened at.
pub trait Sink {
    fn event(&mut self, step: u64, event: VmEvent<'_>);
}

/// No one listens.
impl Sink for () {
    fn event(&mut self, _: u64, _: VmEvent<'_>) {}
}

impl<F: FnMut(u64, VmEvent<'_>)> Sink for F {
    fn event(&mut self, step: u64, event: VmEvent<'_>) {
        self(step, event)
    }
}
