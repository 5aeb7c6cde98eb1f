//! `tmlrt`: the TML runtime's command line. It loads a compiled mission (`tmlc -o`), refusing
//! any file the verifier does not accept, and runs it on the VM against a scripted vehicle
//! (`--script`, `docs/script.md`) or the drone simulator (`--sim`, `docs/simulator.md`),
//! printing a summary and, with `--trace`, one JSON line per event; `--disasm` prints a
//! verified file's disassembly.
//!
//! Exit codes: 0 completed, 3 aborted by the mission, 4 failed, faulted, crashed or stopped at
//! the step or time limit, 1 the file refused, 2 usage or I/O (a bad script or world included).

mod activity;
mod record;
mod sim;
mod world;

use common::report::{Level, Reporter};
use common::{ColorArg, Output, OutputError, write_stdout};
use tml::common::{self, generate};

use activity::Activity;
use clap::{ArgGroup, CommandFactory, Parser, ValueHint};
use record::Record;
use std::io::{Read, Write};
use std::path::Path;
use std::process::ExitCode;
use tml_runtime::behavior::refuse_unsupported;
use tml_runtime::flight::{self, Finish, Limit, Observer};
use tml_runtime::program::Outcome;
use tml_runtime::script::{Script, ScriptedVehicle};
use tml_runtime::trace::{Here, round};
use tml_runtime::vm::{CallRef, Machine, Status, Vehicle, VmEvent};
use tml_sim::plot::Format;

/// The largest mission binary or script read.
const MAX_FILE_BYTES: u64 = 64 << 20;

#[derive(Parser)]
#[command(
    name = "tmlrt",
    version,
    about = "The TML mission runtime",
    long_about = None,
    override_usage = "tmlrt <MISSION> --script <FILE> [OPTIONS]\n       \
                      tmlrt <MISSION> --sim [OPTIONS]\n       \
                      tmlrt <MISSION> --disasm\n       \
                      tmlrt --generate <KIND>"
)]
#[command(group(
    ArgGroup::new("mode")
        .required(true)
        .args(["script", "sim", "disasm", "generate"])
))]
struct Cli {
    /// The compiled mission (`tmlc mission.xml -o mission.bin`).
    #[arg(
        value_name = "MISSION",
        required_unless_present = "generate",
        value_hint = ValueHint::FilePath
    )]
    file: Option<String>,
    /// Run against the scripted vehicle of FILE (TOML, docs/script.md).
    #[arg(long, value_name = "FILE", value_hint = ValueHint::FilePath)]
    script: Option<String>,
    /// Write the run's events as JSON lines to FILE (atomically, or as they happen through a
    /// device or pipe); `-` is standard output (the summary then goes to standard error).
    #[arg(
        long,
        value_name = "FILE",
        value_hint = ValueHint::FilePath,
        conflicts_with = "disasm"
    )]
    trace: Option<String>,
    /// With `--script`: stop after N steps if the mission has not ended (exit 4).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 100_000,
        conflicts_with_all = ["sim", "disasm"]
    )]
    max_steps: u64,
    /// Print the disassembly of the verified file instead of running it.
    #[arg(long, conflicts_with_all = ["script", "sim"])]
    disasm: bool,
    /// Fly in the drone simulator (docs/simulator.md), in the default world unless `--world`.
    #[arg(long, conflicts_with = "script")]
    sim: bool,
    /// With `--sim`: the world to fly in (TOML, docs/world.md).
    #[arg(
        long,
        value_name = "FILE",
        value_hint = ValueHint::FilePath,
        requires = "sim",
        conflicts_with_all = ["script", "disasm"]
    )]
    world: Option<String>,
    /// With `--sim`: the seed of the simulator's randomness.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 0,
        requires = "sim",
        conflicts_with_all = ["script", "disasm"],
        allow_negative_numbers = true
    )]
    seed: u64,
    /// With `--sim`: draw the flight from above into FILE, an SVG (`.svg`) or a PNG image
    /// (`.png`), as its extension says.
    #[arg(
        long,
        value_name = "FILE",
        value_hint = ValueHint::FilePath,
        requires = "sim",
        conflicts_with_all = ["script", "disasm"]
    )]
    plot: Option<String>,
    /// With `--sim`: fly at wall-clock speed (the output is the same).
    #[arg(long, requires = "sim", conflicts_with_all = ["script", "disasm"])]
    realtime: bool,
    /// With `--sim`: stop after this many simulated seconds if the mission has not ended (exit 4).
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = 3600.0,
        requires = "sim",
        conflicts_with_all = ["script", "disasm"],
        allow_negative_numbers = true
    )]
    max_time: f64,
    /// With `--sim` and `--trace`: simulated seconds between `sample` lines.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = 0.1,
        requires = "sim",
        conflicts_with_all = ["script", "disasm"],
        allow_negative_numbers = true
    )]
    sample_every: f64,
    /// With `--sim`: start every action, feasible or not (no feasibility checks in flight).
    #[arg(long, requires = "sim", conflicts_with_all = ["script", "disasm"])]
    no_flight_checks: bool,
    #[command(flatten)]
    color: ColorArg,
    /// Print tmlrt's man page or a shell's completions, made from these options.
    #[arg(long, value_enum, value_name = "KIND", exclusive = true)]
    generate: Option<generate::Kind>,
}

fn main() -> ExitCode {
    let cli: Cli = match common::parse_args() {
        Ok((cli, _)) => cli,
        Err(code) => return code,
    };
    let color = cli.color.when.on_stderr();
    match run(&cli) {
        Ok(code) => code,
        Err(Failure::Usage(message)) => {
            common::report::message(color, Level::Error, &message);
            ExitCode::from(2)
        }
        Err(Failure::Refused(message)) => {
            common::report::message(color, Level::Error, &message);
            ExitCode::from(1)
        }
        Err(Failure::Reported) => ExitCode::from(2),
        Err(Failure::Closed) => ExitCode::SUCCESS,
    }
}

enum Failure {
    /// Usage or I/O: exit 2.
    Usage(String),
    /// The bytecode refused, or a program the vehicle cannot fly: exit 1.
    Refused(String),
    /// A broken input whose diagnostics are written already: exit 2.
    Reported,
    /// The reader of an output went away (a broken pipe): a quiet end, exit 0.
    Closed,
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::Usage(message)
    }
}

impl From<OutputError> for Failure {
    fn from(e: OutputError) -> Self {
        match e {
            OutputError::Closed => Failure::Closed,
            OutputError::Failed(message) => Failure::Usage(message),
        }
    }
}

fn run(cli: &Cli) -> Result<ExitCode, Failure> {
    if let Some(kind) = cli.generate {
        write_stdout(&generate::generate(kind, Cli::command()))?;
        return Ok(ExitCode::SUCCESS);
    }
    let file = cli.file.as_deref().ok_or("no mission given".to_string())?;
    // Every output is checked before the work starts.
    let mut inputs = vec![file];
    inputs.extend(cli.script.as_deref());
    inputs.extend(cli.world.as_deref());
    let trace = cli
        .trace
        .as_deref()
        .map(|t| Output::prepare(t, &inputs))
        .transpose()?;
    let plot = cli
        .plot
        .as_deref()
        .map(|p| plot_output(p, &inputs))
        .transpose()?;
    if let (Some(t), Some((p, _))) = (&trace, &plot)
        && t.same_as(p)
    {
        return Err("`--trace` and `--plot` name the same file"
            .to_string()
            .into());
    }
    let bytes = read(file, "mission binary")?;
    let verified = tml_runtime::load(&bytes).map_err(|e| {
        Failure::Refused(format!(
            "`{file}` refused at byte offset {}: {}",
            e.offset, e.reason
        ))
    })?;
    if cli.disasm {
        write_stdout(tml_runtime::disasm::print(&verified).as_bytes())?;
        return Ok(ExitCode::SUCCESS);
    }
    if cli.sim {
        return fly(cli, &verified, sim::Outputs { trace, plot });
    }
    let Some(script_path) = cli.script.as_deref() else {
        return Err("nothing to run against: give `--script FILE` or `--sim`"
            .to_string()
            .into());
    };
    let text = read(script_path, "script")?;
    let text = String::from_utf8(text)
        .map_err(|e| format!("cannot read script `{script_path}`: not UTF-8: {e}"))?;
    let program = verified.program();
    let script = Script::parse(&text, program).map_err(|e| format!("{script_path}:{e}"))?;

    let mut trace = trace;
    let mut vehicle = script.vehicle();
    refuse_unsupported(program, "the scripted vehicle", vehicle.behaviors())
        .map_err(Failure::Refused)?;
    let mut machine = Machine::new(&verified);
    let mut sinks = ScriptSinks {
        record: Record::new(program, trace.is_some(), false),
        trace: trace.as_mut(),
    };
    let limit = Limit::Steps(cli.max_steps);
    let finish = flight::fly(&mut machine, &mut vehicle, limit, &mut sinks)?;
    let Record { tracer, activity } = sinks.record;
    let trace_on_stdout = trace.as_ref().is_some_and(Output::is_stdout);
    if let (Some(mut out), Some(mut tracer)) = (trace, tracer) {
        tracer.flush(&mut out).map_err(|e| out.error(e))?;
        out.finish()?;
    }
    let summary = summary(finish, &activity, &script, &vehicle);
    if trace_on_stdout {
        let _ = std::io::stderr().write_all(summary.as_bytes());
    } else {
        write_stdout(summary.as_bytes())?;
    }
    Ok(ExitCode::from(exit_code(finish)))
}

/// The exit code of a run: 0 completed, 3 aborted, 4 anything else.
fn exit_code(finish: Finish) -> u8 {
    match finish {
        Finish::Outcome(Outcome::Completed) => 0,
        Finish::Outcome(Outcome::Aborted) => 3,
        Finish::Outcome(Outcome::Failed)
        | Finish::Budget
        | Finish::StepLimit
        | Finish::TimeLimit
        | Finish::Vehicle(_) => 4,
    }
}

/// `--script`'s sinks: the trace (when asked for, written step by step) and the summary's counts.
struct ScriptSinks<'p, 'o> {
    record: Record<'p>,
    trace: Option<&'o mut Output>,
}

impl<'s> Observer<ScriptedVehicle<'s>> for ScriptSinks<'_, '_> {
    type Error = Failure;

    fn begin(&mut self, vehicle: &mut ScriptedVehicle<'s>) -> Result<(), Failure> {
        self.record.begin(Here::of(vehicle));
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

    fn status(&mut self, vehicle: &ScriptedVehicle<'s>, status: Status) {
        if let Status::Failed(_) = status {
            self.record.failed(vehicle.failure_reason());
        }
    }

    fn stepped(&mut self, _: &mut ScriptedVehicle<'s>) -> Result<(), Failure> {
        self.record.flush(self.trace.as_deref_mut())
    }

    fn end(&mut self, _: &mut ScriptedVehicle<'s>, finish: Finish) -> Result<(), Failure> {
        self.record.end(finish, None);
        Ok(())
    }
}

/// `--plot FILE`: its format from its extension, and the output prepared.
fn plot_output(path: &str, inputs: &[&str]) -> Result<(Output, Format), Failure> {
    let extension = Path::new(path)
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("");
    let format = Format::of_extension(extension).ok_or_else(|| {
        format!(
            "`--plot {path}`: the plot is an SVG (`.svg`) or a PNG image (`.png`), by its extension"
        )
    })?;
    Ok((Output::prepare(path, inputs)?, format))
}

/// `--sim`: reads the world and the options, then flies.
fn fly(
    cli: &Cli,
    verified: &tml_runtime::Verified,
    outputs: sim::Outputs,
) -> Result<ExitCode, Failure> {
    let world = match world::load(cli.world.as_deref()) {
        Ok(w) => w,
        Err(world::Refusal::Unreadable(message)) => return Err(Failure::Usage(message)),
        Err(world::Refusal::Broken { text, errors }) => {
            let mut reporter = Reporter::new(false, cli.color.when);
            world::report(
                &mut reporter,
                cli.world.as_deref().unwrap_or(""),
                &text,
                &errors,
            );
            reporter.finish();
            return Err(Failure::Reported);
        }
    };
    let opts = sim::Options {
        seed: cli.seed,
        realtime: cli.realtime,
        max_ticks: sim::ticks(cli.max_time, "`--max-time`")?,
        sample_ticks: sim::ticks(cli.sample_every, "`--sample-every`")?,
        flight_checks: !cli.no_flight_checks,
    };
    sim::run(verified, &world, &opts, outputs).map(ExitCode::from)
}

/// A number as people read it: at most three decimals, no trailing zeros.
fn num(x: f64) -> String {
    let s = format!("{:.3}", round(x, 1e3));
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

fn summary(
    finish: Finish,
    activity: &Activity<'_>,
    script: &Script,
    vehicle: &ScriptedVehicle<'_>,
) -> String {
    let step = vehicle.step();
    let mut s = String::new();
    let mission = activity.names().mission().unwrap_or("(stripped)");
    s += &format!("mission: {mission}\n");
    let outcome = match finish {
        Finish::Outcome(Outcome::Completed) => "completed".to_string(),
        Finish::Outcome(Outcome::Aborted) => "aborted".to_string(),
        Finish::Outcome(Outcome::Failed) => "failed".to_string(),
        Finish::Budget => format!("faulted: the instruction budget ran out at step {step}"),
        Finish::StepLimit | Finish::TimeLimit | Finish::Vehicle(_) => {
            format!("stopped: the step limit ({step} steps) was reached before the mission ended")
        }
    };
    s += &format!("outcome: {outcome}\n");
    s += &format!(
        "simulated time: {} s ({step} steps of {} s)\n",
        num(script.time(step)),
        num(script.step_seconds())
    );
    s += &activity.summary();
    let p = vehicle.here();
    s += &format!(
        "final position: ({}, {}, {})\n",
        num(p[0]),
        num(p[1]),
        num(p[2])
    );
    match vehicle.battery() {
        Some(b) => s += &format!("battery: {} %\n", num(b)),
        None => s += "battery: unknown\n",
    }
    s
}

/// Reads a file, refusing more than [`MAX_FILE_BYTES`] without reading it all.
fn read(path: &str, what: &str) -> Result<Vec<u8>, String> {
    let f = std::fs::File::open(path).map_err(|e| format!("cannot read {what} `{path}`: {e}"))?;
    let mut bytes = Vec::new();
    f.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read {what} `{path}`: {e}"))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(format!("{what} `{path}` is larger than 64 MiB"));
    }
    Ok(bytes)
}
