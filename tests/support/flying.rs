//! Flying compiled missions in the simulator, as the integration's driver will.

use std::convert::Infallible;
use tml_compiler::compile::{Options, compile_source};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_runtime::Verified;
use tml_runtime::flight::{self, Finish, Limit, Observer};
use tml_runtime::program::Outcome;
use tml_runtime::vm::{Machine, Status, VmEvent};
use tml_sim::{Note, Sample, Sim, SimFault};
use tml_vehicle::world::World;

/// A mission of tasks (each `(name, action xml)`) and event handlers, compiled and verified.
pub fn compile(xml: &str) -> Verified {
    let profile = Profile::builtin();
    let compiled = compile_source(xml, &profile, &InputLimits::default(), Options::default());
    let Some(module) = compiled.module else {
        panic!("does not compile: {:#?}\n{xml}", compiled.diagnostics);
    };
    // With the debug section: the simulator's notes name the actions.
    let debug = tml_compiler::back::DebugInput {
        file: "test.xml",
        source: xml,
    };
    let program = tml_compiler::back::emit(&module, &profile, Some(&debug));
    tml_runtime::verify(program).expect("verifies")
}

/// `<mission>` around tasks `body` (already XML) and `events`.
pub fn mission(body: &str, events: &str) -> String {
    let events = if events.is_empty() {
        String::new()
    } else {
        format!("<event_handling>{events}</event_handling>")
    };
    format!("<mission name=\"test\">{body}{events}</mission>")
}

/// One task per action, named t1, t2, ... in order.
pub fn tasks(actions: &[&str]) -> String {
    actions
        .iter()
        .enumerate()
        .map(|(i, a)| format!("<task name=\"t{}\">{a}</task>", i + 1))
        .collect()
}

pub struct Run {
    pub samples: Vec<Sample>,
    pub outcome: Option<Outcome>,
    pub fault: Option<SimFault>,
    pub notes: Vec<Note>,
    /// Each action's end, by call index, in order.
    pub ends: Vec<(u32, Status)>,
    pub fired: Vec<u32>,
    pub sim: Sim,
}

impl Run {
    pub fn last(&self) -> Sample {
        *self.samples.last().expect("a sample")
    }

    pub fn noted(&self, text: &str) -> bool {
        self.notes.iter().any(|n| n.text.contains(text))
    }

    pub fn statuses(&self) -> Vec<Status> {
        self.ends.iter().map(|e| e.1).collect()
    }
}

/// Flies to the mission's end, a fault or `seconds`.
pub fn fly(world: &World, verified: &Verified, seed: u64, seconds: f64) -> Run {
    fly_checked(world, verified, seed, seconds, true)
}

/// [`fly`] without the feasibility checks in flight: to see what the physics does with a
/// request the checks would refuse (a crash, an empty battery, a timeout).
pub fn fly_unchecked(world: &World, verified: &Verified, seed: u64, seconds: f64) -> Run {
    fly_checked(world, verified, seed, seconds, false)
}

fn fly_checked(world: &World, verified: &Verified, seed: u64, seconds: f64, checks: bool) -> Run {
    let mut sim = Sim::new(world, verified.program(), seed);
    sim.set_flight_checks(checks);
    let mut machine = Machine::new(verified);
    let mut record = Record::default();
    let limit = Limit::Until((seconds * Sim::HZ as f64) as u64);
    let Ok(finish) = flight::fly(&mut machine, &mut sim, limit, &mut record);
    let outcome = match finish {
        Finish::Outcome(o) => Some(o),
        Finish::Budget => panic!("VM fault: the instruction budget"),
        Finish::StepLimit | Finish::TimeLimit | Finish::Vehicle(_) => None,
    };
    record.notes.extend(sim.take_notes());
    Run {
        samples: record.samples,
        outcome,
        fault: sim.fault().cloned(),
        notes: record.notes,
        ends: record.ends,
        fired: record.fired,
        sim,
    }
}

/// What a test looks at: the state at every tick, the notes, the actions' ends, the events.
#[derive(Default)]
struct Record {
    samples: Vec<Sample>,
    notes: Vec<Note>,
    ends: Vec<(u32, Status)>,
    fired: Vec<u32>,
}

impl Observer<Sim> for Record {
    type Error = Infallible;

    fn begin(&mut self, sim: &mut Sim) -> Result<(), Infallible> {
        self.samples.push(sim.state());
        self.notes.extend(sim.take_notes());
        Ok(())
    }

    fn event(&mut self, _: u64, event: VmEvent<'_>) {
        match event {
            VmEvent::ActionEnd { call, status } => self.ends.push((call, status)),
            VmEvent::Fire { event } => self.fired.push(event),
            _ => {}
        }
    }
}

/// The index of `word` in ACTION_FAILURE's values; `NONE` when the program has no such
/// parameter (it lists only what the mission uses).
pub fn reason(verified: &Verified, word: &str) -> u32 {
    let v = &verified.program().vocabulary;
    v.parameter("ACTION_FAILURE")
        .and_then(|p| v.parameters[p as usize].value(word))
        .unwrap_or(tml_runtime::program::NONE)
}
