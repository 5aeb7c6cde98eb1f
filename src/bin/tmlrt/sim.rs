//! `tmlrt --sim`: the VM and the drone simulator in lockstep (`tml_runtime::flight`), one VM step
//! per simulator tick (100 Hz). The run prints its progress task by task, writes the trace of the
//! script mode with `sample` and `note` lines added, and can plot the flight from above.
//!
//! Everything shown is a function of the binary, the world and the seed: the wall clock is read
//! only to pace `--realtime`, which changes no output.

use super::{Failure, exit_code, num};
use crate::activity::Activity;
use crate::common::{Output, write_stdout};
use crate::record::Record;
use std::io::Write;
use std::time::{Duration, Instant};
use tml_runtime::Verified;
use tml_runtime::behavior::refuse_unsupported;
use tml_runtime::flight::{self, Finish, Limit, Observer, VehicleFault};
use tml_runtime::program::Outcome;
use tml_runtime::trace::{Here, SampleState};
use tml_runtime::vm::{CallRef, Machine, Status, Vehicle, VmEvent};
use tml_sim::Sim;
use tml_sim::plot::{self, Mark, MarkKind, Scene};
use tml_vehicle::world::World;

/// How to fly.
pub struct Options {
    pub seed: u64,
    pub realtime: bool,
    /// Ticks after which a mission that has not ended is stopped.
    pub max_ticks: u64,
    /// Ticks between `sample` lines (and points of the plotted path).
    pub sample_ticks: u64,
    /// Whether the simulator refuses infeasible actions before they start.
    pub flight_checks: bool,
}

/// What the flight writes besides its progress and summary, prepared before it starts.
pub struct Outputs {
    /// The trace, written as the flight goes (held until the end for a regular file).
    pub trace: Option<Output>,
    pub plot: Option<(Output, plot::Format)>,
}

/// Simulated seconds as whole ticks: `what` must be a positive, finite duration of at least
/// one tick.
pub fn ticks(seconds: f64, what: &str) -> Result<u64, String> {
    let most = 1e7;
    if !seconds.is_finite() || seconds <= 0.0 || seconds > most {
        // As written, not as 301 digits.
        let given = match seconds.is_finite() && seconds.abs() >= most {
            true => format!("{seconds:e}"),
            false => seconds.to_string(),
        };
        return Err(format!(
            "{what} must be a number of seconds above 0 and at most {most}, not {given}"
        ));
    }
    let n = (seconds * Sim::HZ as f64).round() as u64;
    if n == 0 {
        return Err(format!(
            "{what} must be at least one tick ({} s), not {seconds}",
            1.0 / Sim::HZ as f64
        ));
    }
    Ok(n)
}

/// Flies the mission; the exit code is the script mode's (0 completed, 3 aborted, 4 anything
/// else).
pub fn run(
    verified: &Verified,
    world: &World,
    opts: &Options,
    outputs: Outputs,
) -> Result<u8, Failure> {
    let Outputs { mut trace, plot } = outputs;
    // The progress goes where the summary goes: beside a trace on standard output, to stderr.
    let streaming = trace.as_ref().is_some_and(Output::is_stdout);
    let progress = Progress {
        on_stderr: streaming,
        files: plot.is_some() || trace.as_ref().is_some_and(|t| !t.is_stdout()),
        closed: std::cell::Cell::new(false),
    };
    let program = verified.program();
    let mut sim = Sim::new(world, program, opts.seed);
    refuse_unsupported(program, "the simulator", sim.behaviors()).map_err(Failure::Refused)?;
    sim.set_flight_checks(opts.flight_checks);
    let mut machine = Machine::new(verified);
    let mut sinks = SimSinks {
        record: Record::new(program, trace.is_some(), true),
        trace: trace.as_mut(),
        progress: &progress,
        reasons: Reasons::of(verified),
        sample_ticks: opts.sample_ticks,
        clock: opts.realtime.then(Instant::now),
        at: [0.0; 2],
        fired: 0,
        path: Vec::new(),
        marks: Vec::new(),
    };
    let limit = Limit::Until(opts.max_ticks);
    let finish = flight::fly(&mut machine, &mut sim, limit, &mut sinks)?;
    let SimSinks {
        record: Record { tracer, activity },
        mut path,
        marks,
        ..
    } = sinks;
    let end = [sim.state().pos[0], sim.state().pos[1]];
    if path.last() != Some(&end) {
        path.push(end);
    }
    progress.write(b"")?;
    if let (Some(mut out), Some(mut tracer)) = (trace, tracer) {
        tracer.flush(&mut out).map_err(|e| out.error(e))?;
        out.finish()?;
    }
    if let Some((out, format)) = plot {
        let scene = Scene {
            world,
            title: title(finish, world),
            path,
            marks: merge(marks),
        };
        let bytes =
            plot::draw(&scene, format).map_err(|e| format!("cannot plot the flight: {e}"))?;
        out.commit(&bytes)?;
    }
    let summary = summary(finish, &activity, &sim);
    if streaming {
        let _ = std::io::stderr().write_all(summary.as_bytes());
    } else {
        write_stdout(summary.as_bytes())?;
    }
    Ok(exit_code(finish))
}

/// `--sim`'s sinks: the trace with its samples and notes, the summary's counts, the progress
/// lines, the plot's path and marks; and the pace of `--realtime`.
struct SimSinks<'p, 'o> {
    record: Record<'p>,
    /// The trace, written tick by tick (held until the end for a regular file).
    trace: Option<&'o mut Output>,
    progress: &'o Progress,
    reasons: Reasons,
    /// Ticks between `sample` lines (and points of the plotted path).
    sample_ticks: u64,
    /// The wall clock at the start, with `--realtime`.
    clock: Option<Instant>,
    /// Where the vehicle is this tick, seen from above.
    at: [f64; 2],
    /// The events fired before this tick's step.
    fired: usize,
    path: Vec<[f64; 2]>,
    marks: Vec<Mark>,
}

impl SimSinks<'_, '_> {
    /// Writes the progress gathered (most ticks start no task: nothing to write then, nor to
    /// flush) and the trace's lines.
    fn write(&mut self) -> Result<(), Failure> {
        let progress = self.record.activity.progress.as_mut();
        if let Some(p) = progress.filter(|p| !p.is_empty()) {
            self.progress.write(p.as_bytes())?;
            p.clear();
        }
        self.record.flush(self.trace.as_deref_mut())
    }
}

/// Per tick: the simulator's notes and a sample when due, then the VM's step.
impl Observer<Sim> for SimSinks<'_, '_> {
    type Error = Failure;

    fn begin(&mut self, sim: &mut Sim) -> Result<(), Failure> {
        if let Some(start) = self.clock {
            pace(start, sim.time());
        }
        let tick = sim.ticks();
        let state = sim.state();
        self.at = [state.pos[0], state.pos[1]];
        let here = Here {
            step: tick,
            t: state.t,
            pos: state.pos,
            battery: Some(state.battery),
        };
        self.record.begin(here);
        for note in sim.take_notes() {
            if let Some((_, why)) = note.text.split_once(" fails: ") {
                self.reasons.why = why.to_string();
            }
            if let Some(t) = &mut self.record.tracer {
                t.note(note.t, &note.text);
            }
            self.record.activity.note(&note.text);
            self.marks.extend(note_mark(&note.text, self.at));
        }
        if tick.is_multiple_of(self.sample_ticks) {
            if let Some(t) = &mut self.record.tracer {
                let carrying = state.carrying.map(|i| sim.items()[i].name.as_str());
                t.sample(&SampleState {
                    vel: state.vel,
                    yaw: state.yaw_deg,
                    mode: state.mode.as_str(),
                    carrying,
                    estimate: (state.estimate != state.pos).then_some(state.estimate),
                });
            }
            self.path.push(self.at);
        }
        self.fired = self.record.activity.fired.len();
        Ok(())
    }

    fn event(&mut self, _: u64, event: VmEvent<'_>) {
        self.record.event(event);
    }

    fn request(&mut self, call: CallRef<'_>) {
        self.record.requested(call.call());
    }

    fn cancel(&mut self) {
        self.record.cancelled();
    }

    fn status(&mut self, _: &Sim, status: Status) {
        // The reason in words is for the trace only.
        if let Status::Failed(reason) = status
            && self.record.tracer.is_some()
        {
            self.record.failed(&self.reasons.word(reason));
        }
    }

    fn stepped(&mut self, _: &mut Sim) -> Result<(), Failure> {
        let names = self.record.activity.names();
        for &(event, _) in &self.record.activity.fired[self.fired..] {
            self.marks
                .push(mark(self.at, &names.event(event), MarkKind::Event));
        }
        self.write()
    }

    fn end(&mut self, sim: &mut Sim, finish: Finish) -> Result<(), Failure> {
        let fault = match finish {
            Finish::Vehicle(_) => sim.fault(),
            Finish::Outcome(_) | Finish::Budget | Finish::StepLimit | Finish::TimeLimit => None,
        };
        if let Some(fault) = fault {
            self.record.activity.vehicle_fault(&fault.message);
            self.marks
                .push(mark(self.at, &fault.message, MarkKind::Fault));
        }
        let reason = fault.map(|f| f.message.as_str());
        self.record.end(finish, reason);
        self.write()
    }
}

/// Where the progress lines go: standard output, or standard error beside a trace on standard
/// output (where a failed write does not stop the flight).
struct Progress {
    on_stderr: bool,
    /// A trace or a plot goes to a file: a reader of the progress that goes away (`| head`)
    /// does not stop the flight, whose files are still written.
    files: bool,
    /// Standard output was closed by its reader.
    closed: std::cell::Cell<bool>,
}

impl Progress {
    /// Writes and flushes `text`.
    fn write(&self, text: &[u8]) -> Result<(), Failure> {
        if self.on_stderr {
            let _ = std::io::stderr().write_all(text);
            return Ok(());
        }
        if self.closed.get() {
            return Ok(());
        }
        let mut out = Output::stdout();
        match out.write_all(text).and_then(|()| out.flush()) {
            Ok(()) => Ok(()),
            Err(e) => match Failure::from(out.error(e)) {
                Failure::Closed if self.files => {
                    self.closed.set(true);
                    Ok(())
                }
                failure => Err(failure),
            },
        }
    }
}

/// Sleeps until `simulated` seconds of wall-clock time have passed since `start`.
fn pace(start: Instant, simulated: f64) {
    let due = start + Duration::from_secs_f64(simulated);
    let now = Instant::now();
    if due > now {
        std::thread::sleep(due - now);
    }
}

fn mark(at: [f64; 2], label: &str, kind: MarkKind) -> Mark {
    Mark {
        at,
        label: label.to_string(),
        kind,
    }
}

/// The plot's mark for a note worth pointing at: a scripted fault, a failure, a first sighting,
/// an item picked up or delivered.
fn note_mark(text: &str, at: [f64; 2]) -> Option<Mark> {
    if let Some(fault) = text.strip_prefix("fault: ") {
        return Some(mark(at, fault, MarkKind::Fault));
    }
    if text.contains(" fails: ") {
        return Some(mark(at, short_refusal(text), MarkKind::Fault));
    }
    let noted =
        text.ends_with(" seen") || text.contains(" picked up") || text.contains(" delivered");
    noted.then(|| mark(at, text, MarkKind::Note))
}

/// A refusal by the checks in flight, up to its first constraint's name (the note has the
/// numbers): `GO_TO_POINT fails: infeasible: c1 path clearance`.
fn short_refusal(text: &str) -> &str {
    const REFUSED: &str = " fails: infeasible: ";
    let Some(i) = text.find(REFUSED) else {
        return text;
    };
    let rest = i + REFUSED.len();
    text[rest..].find(" (").map_or(text, |j| &text[..rest + j])
}

/// The trace's `reason` for a failure: its `ACTION_FAILURE` word, or when the program has none,
/// why the simulator noted it failed.
struct Reasons {
    words: Vec<String>,
    why: String,
}

impl Reasons {
    fn of(verified: &Verified) -> Reasons {
        let v = &verified.program().vocabulary;
        let words = v
            .parameter("ACTION_FAILURE")
            .map(|p| {
                v.parameters[p as usize]
                    .values
                    .iter()
                    .map(|w| w.to_string())
                    .collect()
            })
            .unwrap_or_default();
        Reasons {
            words,
            why: String::new(),
        }
    }

    fn word(&self, reason: u32) -> String {
        match self.words.get(reason as usize) {
            Some(word) => word.clone(),
            None if self.why.is_empty() => "general".to_string(),
            None => self.why.clone(),
        }
    }
}

fn outcome(finish: Finish, sim: &Sim) -> String {
    match finish {
        Finish::Outcome(Outcome::Completed) => "completed".to_string(),
        Finish::Outcome(Outcome::Aborted) => "aborted".to_string(),
        Finish::Outcome(Outcome::Failed) => "failed".to_string(),
        Finish::Budget => "faulted: the VM's instruction budget ran out".to_string(),
        Finish::Vehicle(_) => match sim.fault() {
            Some(f) => {
                let [x, y, z] = f.pos;
                format!(
                    "failed: {} at ({}, {}, {})",
                    f.message,
                    num(x),
                    num(y),
                    num(z)
                )
            }
            None => "failed".to_string(),
        },
        Finish::TimeLimit | Finish::StepLimit => {
            let seconds = num(sim.time());
            let unit = if seconds == "1" { "second" } else { "seconds" };
            format!("stopped: the mission did not end within {seconds} simulated {unit}")
        }
    }
}

/// The plot's title: the world and how the flight ended, when that fits the plot's width.
fn title(finish: Finish, world: &World) -> String {
    let end = match finish {
        Finish::Outcome(Outcome::Completed) => "completed",
        Finish::Outcome(Outcome::Aborted) => "aborted",
        Finish::Vehicle(VehicleFault::Collision) => "crashed",
        Finish::Vehicle(VehicleFault::BatteryEmpty) => "battery empty",
        Finish::TimeLimit => "did not end",
        Finish::Outcome(Outcome::Failed) | Finish::Budget | Finish::StepLimit => "failed",
    };
    let full = format!("{}: {end}", world.name);
    if full.chars().count() <= TITLE_CHARS {
        full
    } else {
        world.name.clone()
    }
}

/// What the plot's title shows in full.
const TITLE_CHARS: usize = 60;

/// One mark per place: what happened at one tick is listed in one label, in order; a note
/// there is left out when an event or a fault is there too. The colour is the fault's, else
/// the event's.
fn merge(marks: Vec<Mark>) -> Vec<Mark> {
    let mut out: Vec<(Mark, Vec<Mark>)> = Vec::new();
    for m in marks {
        match out.iter_mut().find(|(first, _)| first.at == m.at) {
            Some((_, same)) => same.push(m),
            None => out.push((m.clone(), vec![m])),
        }
    }
    out.into_iter()
        .map(|(first, same)| {
            let rank = |k: MarkKind| match k {
                MarkKind::Fault => 2,
                MarkKind::Event => 1,
                MarkKind::Note => 0,
            };
            let kind = same.iter().map(|m| m.kind).max_by_key(|&k| rank(k));
            let kind = kind.unwrap_or(first.kind);
            let shown: Vec<&str> = same
                .iter()
                .filter(|m| kind == MarkKind::Note || m.kind != MarkKind::Note)
                .map(|m| m.label.as_str())
                .collect();
            mark(first.at, &shown.join(", "), kind)
        })
        .collect()
}

fn summary(finish: Finish, activity: &Activity<'_>, sim: &Sim) -> String {
    let mut s = String::new();
    let mission = activity.names().mission().unwrap_or("(stripped)");
    s += &format!("mission: {mission}\n");
    s += &format!("world: {}\n", sim.world().name);
    s += &format!("outcome: {}\n", outcome(finish, sim));
    s += &format!(
        "simulated time: {} s ({} ticks of {} s)\n",
        num(sim.time()),
        sim.ticks(),
        num(1.0 / Sim::HZ as f64)
    );
    s += &activity.summary();
    let state = sim.state();
    let [x, y, z] = state.pos;
    s += &format!(
        "final position: ({}, {}, {}), {}\n",
        num(x),
        num(y),
        num(z),
        state.mode.as_str()
    );
    s += &format!("battery: {} %\n", num(state.battery));
    s += &items(sim);
    s
}

fn items(sim: &Sim) -> String {
    let items = sim.items();
    if items.is_empty() {
        return "items: none in the world\n".to_string();
    }
    let delivered: Vec<&str> = items
        .iter()
        .filter(|i| i.delivered)
        .map(|i| i.name.as_str())
        .collect();
    let names = if delivered.is_empty() {
        String::new()
    } else {
        format!(" ({})", delivered.join(", "))
    };
    format!(
        "items delivered: {} of {}{names}\n",
        delivered.len(),
        items.len()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_become_whole_ticks() {
        assert_eq!(ticks(0.1, "x"), Ok(10));
        assert_eq!(ticks(3600.0, "x"), Ok(360_000));
        assert_eq!(ticks(0.014, "x"), Ok(1));
        assert!(ticks(0.001, "x").is_err());
        assert!(ticks(0.0, "x").is_err());
        assert!(ticks(-1.0, "x").is_err());
        assert!(ticks(f64::NAN, "x").is_err());
        assert!(ticks(f64::INFINITY, "x").is_err());
    }

    #[test]
    fn marks_at_one_place_are_one_label() {
        let at = |x: f64, label: &str, kind| mark([x, 0.0], label, kind);
        let merged = merge(vec![
            at(1.0, "marker 1 seen", MarkKind::Note),
            at(1.0, "Subject found", MarkKind::Event),
            at(2.0, "the battery drops", MarkKind::Fault),
            at(2.0, "Low battery", MarkKind::Event),
            at(3.0, "item A picked up", MarkKind::Note),
        ]);
        let got: Vec<(&str, MarkKind)> =
            merged.iter().map(|m| (m.label.as_str(), m.kind)).collect();
        assert_eq!(
            got,
            [
                ("Subject found", MarkKind::Event),
                ("the battery drops, Low battery", MarkKind::Fault),
                ("item A picked up", MarkKind::Note),
            ]
        );
    }

    #[test]
    fn notes_worth_a_mark() {
        let kind = |t: &str| note_mark(t, [0.0, 0.0]).map(|m| m.kind);
        assert_eq!(
            kind("fault: the battery drops by 85.0 %"),
            Some(MarkKind::Fault)
        );
        assert_eq!(kind("TAKE_OFF fails: not landed"), Some(MarkKind::Fault));
        let refused = "MOVE fails: infeasible: c2 battery (needs 9.00, has 1.00): needs 9.00 %";
        assert_eq!(
            note_mark(refused, [0.0, 0.0]).map(|m| m.label),
            Some("MOVE fails: infeasible: c2 battery".to_string())
        );
        assert_eq!(kind("marker 1 seen"), Some(MarkKind::Note));
        assert_eq!(kind("item A picked up"), Some(MarkKind::Note));
        assert_eq!(kind("landed at (4.00, 4.00)"), None);
        assert_eq!(
            note_mark("fault: x", [1.0, 2.0]).map(|m| m.label),
            Some("x".to_string())
        );
    }
}
