//! Flying compiled missions in the simulator, as the integration's driver will.

use tml_compiler::compile::{Options, compile_source};
use tml_compiler::limits::Limits;
use tml_compiler::profile::Profile;
use tml_runtime::Verified;
use tml_runtime::program::Outcome;
use tml_runtime::vm::{Machine, Status, StepResult, VmEvent};
use tml_sim::{Note, Sample, Sim, SimFault};
use tml_vehicle::world::World;

/// A mission of tasks (each `(name, action xml)`) and event handlers, compiled and verified.
pub fn compile(xml: &str) -> Verified {
    let profile = Profile::builtin();
    let compiled = compile_source(xml, &profile, &Limits::default(), Options::default());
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

/// The driver loop: step, tick, stop at a fault, at the end or after `seconds`.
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
    let (mut ends, mut fired) = (Vec::new(), Vec::new());
    let mut samples = vec![sim.state()];
    let mut notes = Vec::new();
    let mut outcome = None;
    let limit = (seconds * Sim::HZ as f64) as u64;
    while sim.ticks() < limit {
        let mut sink = |_: u64, e: VmEvent<'_>| match e {
            VmEvent::ActionEnd { call, status } => ends.push((call, status)),
            VmEvent::Fire { event } => fired.push(event),
            _ => {}
        };
        match machine.step(&mut sim, &mut sink) {
            StepResult::Running => {}
            StepResult::Ended(o) => {
                outcome = Some(o);
                break;
            }
            StepResult::Faulted(f) => panic!("VM fault {f:?}"),
        }
        sim.tick();
        samples.push(sim.state());
        notes.extend(sim.take_notes());
        if sim.fault().is_some() {
            break;
        }
    }
    notes.extend(sim.take_notes());
    Run {
        samples,
        outcome,
        fault: sim.fault().cloned(),
        notes,
        ends,
        fired,
        sim,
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
