//! `tmlrt`: the TML runtime's command line. It loads a compiled mission (`tmlc -o`), refusing
//! any file the verifier does not accept, and runs it on the VM against a scripted vehicle
//! (`--script`, `docs/script.md`) or the drone simulator (`--sim`, `docs/simulator.md`),
//! printing a summary and, with `--trace`, one JSON line per event; `--disasm` prints a
//! verified file's disassembly.
//!
//! Exit codes: 0 completed, 3 aborted by the mission, 4 failed, faulted, crashed or stopped at
//! the step or time limit, 1 the file refused, 2 usage or I/O (a bad script or world included).

#[path = "../../common.rs"]
mod common;
mod observed;

use common::{same_file, write_file, write_stdout};
mod sim;
mod trace;
mod world;

use clap::Parser;
use observed::Observed;
use std::cell::RefCell;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tml_runtime::program::Outcome;
use tml_runtime::script::{Script, ScriptedVehicle};
use tml_runtime::vm::{Machine, StepResult, VmEvent};
use trace::{Finish, Here, Tracer, round};

/// The largest mission binary or script read.
const MAX_FILE_BYTES: u64 = 64 << 20;

#[derive(Parser)]
#[command(name = "tmlrt", version, about = "The TML mission runtime", long_about = None)]
struct Cli {
    /// The compiled mission (`tmlc mission.xml -o mission.bin`).
    file: String,
    /// Run against the scripted vehicle of FILE (TOML, docs/script.md).
    #[arg(long, value_name = "FILE", required_unless_present_any = ["disasm", "sim"])]
    script: Option<String>,
    /// Write the run's events as JSON lines to FILE (atomically); `-` is standard output (the
    /// summary then goes to standard error).
    #[arg(long, value_name = "FILE", conflicts_with = "disasm")]
    trace: Option<String>,
    /// Stop after N steps if the mission has not ended (exit 4).
    #[arg(long, value_name = "N", default_value_t = 100_000, requires = "script")]
    max_steps: u64,
    /// Print the disassembly of the verified file instead of running it.
    #[arg(long, conflicts_with_all = ["script", "sim"])]
    disasm: bool,
    /// Fly in the drone simulator (docs/simulator.md), in the default world unless `--world`.
    #[arg(long, conflicts_with = "script")]
    sim: bool,
    /// With `--sim`: the world to fly in (TOML, docs/world.md).
    #[arg(long, value_name = "FILE", requires = "sim")]
    world: Option<String>,
    /// With `--sim`: the seed of the simulator's randomness.
    #[arg(long, value_name = "N", default_value_t = 0, requires = "sim")]
    seed: u64,
    /// With `--sim`: draw the flight from above into FILE, an SVG (atomically).
    #[arg(long, value_name = "FILE.svg", requires = "sim")]
    plot: Option<String>,
    /// With `--sim`: fly at wall-clock speed (the output is the same).
    #[arg(long, requires = "sim")]
    realtime: bool,
    /// With `--sim`: stop after this many simulated seconds if the mission has not ended (exit 4).
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = 3600.0,
        requires = "sim"
    )]
    max_time: f64,
    /// With `--sim` and `--trace`: simulated seconds between `sample` lines.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.1, requires = "sim")]
    sample_every: f64,
    /// With `--sim`: start every action, feasible or not (no feasibility checks in flight).
    #[arg(long, requires = "sim")]
    no_flight_checks: bool,
}

fn main() -> ExitCode {
    let cli: Cli = match common::parse_args() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    match run(&cli) {
        Ok(code) => code,
        Err(Failure::Usage(message)) => {
            let _ = writeln!(std::io::stderr(), "error: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Refused(message)) => {
            let _ = writeln!(std::io::stderr(), "error: {message}");
            ExitCode::from(1)
        }
        Err(Failure::Diagnosed(rendered)) => {
            let _ = std::io::stderr().write_all(rendered.as_bytes());
            ExitCode::from(2)
        }
    }
}

enum Failure {
    /// Usage or I/O: exit 2.
    Usage(String),
    /// The bytecode refused: exit 1.
    Refused(String),
    /// A broken input whose diagnostics are rendered already: exit 2.
    Diagnosed(String),
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::Usage(message)
    }
}

fn run(cli: &Cli) -> Result<ExitCode, Failure> {
    let bytes = read(&cli.file, "mission binary")?;
    let verified = tml_runtime::load(&bytes).map_err(|e| {
        Failure::Refused(format!(
            "`{}` refused at byte offset {}: {}",
            cli.file, e.offset, e.reason
        ))
    })?;
    if cli.disasm {
        write_stdout(tml_runtime::disasm::print(&verified).as_bytes())?;
        return Ok(ExitCode::SUCCESS);
    }
    if cli.sim {
        return fly(cli, &verified);
    }
    let Some(script_path) = cli.script.as_deref() else {
        return Err("nothing to run against: give `--script FILE`"
            .to_string()
            .into());
    };
    let text = read(script_path, "script")?;
    let text = String::from_utf8(text)
        .map_err(|e| format!("cannot read script `{script_path}`: not UTF-8: {e}"))?;
    let program = verified.program();
    let script = Script::parse(&text, program).map_err(|e| format!("{script_path}:{e}"))?;
    let trace_to = match cli.trace.as_deref() {
        None => None,
        Some("-") => Some(None),
        Some(path) => Some(Some(output(path, "trace", &[&cli.file, script_path])?)),
    };

    let tracer = RefCell::new(Tracer::new(program, trace_to.is_some()));
    let mut inner = script.vehicle();
    let mut stdout = std::io::stdout().lock();
    let streaming = matches!(trace_to, Some(None));
    let mut machine = Machine::new(&verified);
    let mut last = 0;
    for step in 0..=cli.max_steps {
        inner.advance(step);
        last = step;
        tracer.borrow_mut().here = Here {
            step,
            t: inner.time(),
            pos: inner.here(),
            battery: inner.battery(),
        };
        if step == 0 {
            tracer.borrow_mut().mission_start();
        }
        let mut vehicle = Observed {
            inner: &mut inner,
            tracer: &tracer,
            reason: &|v: &ScriptedVehicle<'_>, _| v.failure_reason().to_string(),
        };
        let mut sink = |_: u64, event: VmEvent<'_>| tracer.borrow_mut().event(event);
        let result = machine.step(&mut vehicle, &mut sink);
        if streaming {
            tracer
                .borrow_mut()
                .flush(&mut stdout)
                .map_err(|e| format!("cannot write the trace to standard output: {e}"))?;
        }
        if result != StepResult::Running {
            break;
        }
    }
    let mut tracer = tracer.into_inner();
    if tracer.finish.is_none() {
        tracer.end(Finish::StepLimit);
    }
    match &trace_to {
        Some(None) => tracer
            .flush(&mut stdout)
            .and_then(|()| stdout.flush())
            .map_err(|e| format!("cannot write the trace to standard output: {e}"))?,
        Some(Some(path)) => {
            write_file(path, tracer.out.as_deref().unwrap_or_default())?;
        }
        None => {}
    }
    let summary = summary(&tracer, &script, &inner, last);
    if streaming {
        let _ = std::io::stderr().write_all(summary.as_bytes());
    } else {
        write_stdout(summary.as_bytes())?;
    }
    Ok(ExitCode::from(match tracer.finish {
        Some(Finish::Outcome(Outcome::Completed)) => 0,
        Some(Finish::Outcome(Outcome::Aborted)) => 3,
        _ => 4,
    }))
}

/// An output file's path, refused when it names one of the run's inputs.
fn output(path: &str, what: &str, inputs: &[&str]) -> Result<PathBuf, String> {
    let path = PathBuf::from(path);
    if inputs
        .iter()
        .any(|input| same_file(Path::new(input), &path))
    {
        return Err(format!(
            "`{}` is an input of the run; refusing to write the {what} over it",
            path.display()
        ));
    }
    Ok(path)
}

/// `--sim`: reads the world and the options, then flies.
fn fly(cli: &Cli, verified: &tml_runtime::Verified) -> Result<ExitCode, Failure> {
    let world = world::load(cli.world.as_deref()).map_err(|r| match r {
        world::Refusal::Unreadable(message) => Failure::Usage(message),
        world::Refusal::Broken(rendered) => Failure::Diagnosed(rendered),
    })?;
    let mut inputs = vec![cli.file.as_str()];
    inputs.extend(cli.world.as_deref());
    let trace = match cli.trace.as_deref() {
        None => None,
        Some("-") => Some(None),
        Some(path) => Some(Some(output(path, "trace", &inputs)?)),
    };
    let plot = cli
        .plot
        .as_deref()
        .map(|p| output(p, "plot", &inputs))
        .transpose()?;
    if let (Some(Some(t)), Some(p)) = (&trace, &plot)
        && (t == p || same_file(t, p))
    {
        return Err("`--trace` and `--plot` name the same file"
            .to_string()
            .into());
    }
    let opts = sim::Options {
        seed: cli.seed,
        trace,
        plot,
        realtime: cli.realtime,
        max_ticks: sim::ticks(cli.max_time, "`--max-time`")?,
        sample_ticks: sim::ticks(cli.sample_every, "`--sample-every`")?,
        flight_checks: !cli.no_flight_checks,
    };
    sim::run(verified, &world, &opts).map(ExitCode::from)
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
    tracer: &Tracer<'_>,
    script: &Script,
    vehicle: &ScriptedVehicle<'_>,
    step: u64,
) -> String {
    let program = tracer.program();
    let mut s = String::new();
    let mission = program
        .debug
        .as_ref()
        .map_or("(stripped)", |d| d.mission.as_str());
    s += &format!("mission: {mission}\n");
    let outcome = match tracer.finish {
        Some(Finish::Outcome(Outcome::Completed)) => "completed".to_string(),
        Some(Finish::Outcome(Outcome::Aborted)) => "aborted".to_string(),
        Some(Finish::Outcome(Outcome::Failed)) => "failed".to_string(),
        Some(Finish::Budget) => format!("faulted: the instruction budget ran out at step {step}"),
        Some(Finish::StepLimit | Finish::TimeLimit | Finish::Vehicle(_)) | None => {
            format!("stopped: the step limit ({step} steps) was reached before the mission ended")
        }
    };
    s += &format!("outcome: {outcome}\n");
    s += &format!(
        "simulated time: {} s ({step} steps of {} s)\n",
        num(script.time(step)),
        num(script.step_seconds())
    );
    s += &tracer.activity();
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
