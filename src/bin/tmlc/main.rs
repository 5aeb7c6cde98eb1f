//! `tmlc`: the TML compiler's command line.
//!
//! By default it compiles the mission into the runtime's binary (`docs/bytecode.md`), written
//! beside it as `STEM.bin`; `--check` only reports problems, `--emit` writes a readable form.
//! `--world W` checks that the mission can be flown in the world W (`docs/feasibility.md`).

#[path = "../../common.rs"]
mod common;
mod fix;

use common::{read_text, same_file, write_file, write_stdout};

use clap::{Parser, Subcommand, ValueEnum};
use codespan_reporting::term::termcolor::{ColorChoice, StandardStream};
use std::io::{IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tml_compiler::back::{self, DebugInput};
use tml_compiler::codes;
use tml_compiler::compile::{self, Feasibility, Options};
use tml_compiler::diagnostic::{Diagnostic, Severity};
use tml_compiler::feasibility;
use tml_compiler::ir;
use tml_compiler::limits::Limits;
use tml_compiler::profile::{self, Profile};
use tml_compiler::project;
use tml_compiler::render::{self, SourceFile};
use tml_sim::world::{self, World};

#[derive(Parser)]
#[command(
    name = "tmlc",
    version,
    about = "The TML mission compiler",
    long_about = None,
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// The mission file; `-` reads standard input. Several only with `--fix`.
    #[arg(value_name = "FILE")]
    files: Vec<String>,
    /// Check the mission, graph checks included, and report every problem; write nothing.
    #[arg(long, conflicts_with = "emit")]
    check: bool,
    /// Apply every machine-applicable suggestion to each FILE, in place (`-`: the fixed text to
    /// standard output), and report what was fixed and what is left (`docs/diagnostics.md`).
    #[arg(long, conflicts_with_all = ["check", "emit", "output", "opt_level", "strip"])]
    fix: bool,
    /// With `--fix`: print what would change as a unified diff, and write nothing.
    #[arg(long, requires = "fix")]
    dry_run: bool,
    /// Write a readable form instead of the binary: `ir` (the state machine as text), `dot` (as
    /// a Graphviz graph) or `asm` (the binary's disassembly).
    #[arg(long, value_enum, value_name = "FORM")]
    emit: Option<Emit>,
    /// `-O0` turns the optimizer off (`-O1`, the default, runs it).
    #[arg(
        short = 'O',
        value_name = "LEVEL",
        value_parser = ["0", "1"],
        conflicts_with = "check"
    )]
    opt_level: Option<String>,
    /// Write the output to FILE (atomically); `-` is standard output. By default the binary goes
    /// beside the mission as STEM.bin, and `--emit` forms to standard output.
    #[arg(short = 'o', value_name = "FILE", conflicts_with = "check")]
    output: Option<String>,
    /// Leave the debug section (names and source locations) out of the binary.
    #[arg(long, conflicts_with = "check")]
    strip: bool,
    /// A vehicle profile (TOML) to use instead of the built-in one, or of the one the nearest
    /// `tml.toml` names (in the mission's folder or above it; `docs/editors.md`).
    #[arg(long, value_name = "FILE")]
    profile: Option<String>,
    /// A world file (TOML, `docs/world.md`): check that the mission can be flown there, from its
    /// start (clearance, battery, speed, geofence, paths; `docs/feasibility.md`). Without it only
    /// the destinations given absolutely are checked, against the profile's geofence. By
    /// default, the world the nearest `tml.toml` names, if any.
    #[arg(long, value_name = "FILE")]
    world: Option<String>,
    /// How diagnostics are written on standard error.
    #[arg(long, value_enum, default_value_t = ErrorFormat::Human)]
    error_format: ErrorFormat,
    /// When to colour human-readable diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
    /// `-D warnings` makes warnings count as errors.
    #[arg(short = 'D', value_name = "LINT")]
    deny: Vec<String>,
    /// Print the long explanation of a diagnostic code, such as TML0001.
    #[arg(long, value_name = "CODE", conflicts_with_all = ["files", "print_profile"])]
    explain: Option<String>,
    /// Print the built-in vehicle profile (a starting point for `--profile`).
    #[arg(long, conflicts_with = "files")]
    print_profile: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Run the language server on standard input and output (`docs/editors.md`).
    Lsp,
    /// Write an XML Schema of TML for the vehicle profile, so that generic XML editors validate
    /// missions too (`docs/editors.md`).
    Schema {
        /// A vehicle profile (TOML) to use instead of the built-in one, or of the one the
        /// nearest `tml.toml` (in the current folder or above it) names.
        #[arg(long, value_name = "FILE")]
        profile: Option<String>,
        /// Write the schema to FILE (atomically) instead of standard output.
        #[arg(short = 'o', value_name = "FILE")]
        output: Option<String>,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Emit {
    /// The state machine as readable text.
    Ir,
    /// The state machine as a Graphviz graph.
    Dot,
    /// The binary's disassembly.
    Asm,
}

/// Where the output goes.
enum Destination {
    Stdout,
    File(PathBuf),
}

#[derive(Clone, Copy, ValueEnum)]
enum ErrorFormat {
    Human,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum Color {
    Auto,
    Always,
    Never,
}

fn main() -> ExitCode {
    let cli: Cli = match common::parse_args() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    match run(&cli) {
        Ok(code) => code,
        Err(message) => {
            let _ = writeln!(std::io::stderr(), "error: {message}");
            ExitCode::from(2)
        }
    }
}

fn run(cli: &Cli) -> Result<ExitCode, String> {
    match &cli.command {
        Some(Command::Lsp) => {
            // The protocol's exit codes: 0 after `shutdown`, 1 for `exit` without it.
            return match tml_lsp::run_stdio() {
                Ok(tml_lsp::Outcome::Clean) => Ok(ExitCode::SUCCESS),
                Ok(tml_lsp::Outcome::ExitWithoutShutdown) => Ok(ExitCode::from(1)),
                Err(e) => Err(format!("language server: {e}")),
            };
        }
        Some(Command::Schema { profile, output }) => {
            let project = match profile {
                None => std::env::current_dir()
                    .ok()
                    .and_then(|dir| project::find(&dir))
                    .map(|p| project::load(&p)),
                Some(_) => None,
            };
            if let Some(loaded) = project.as_ref().filter(|p| p.has_problems()) {
                report_project(cli, loaded)?;
                return Ok(ExitCode::from(1));
            }
            let profile = match project {
                Some(loaded) => loaded.profile,
                None => match load_profile(cli, profile.as_deref())? {
                    Some(profile) => profile,
                    None => return Ok(ExitCode::from(1)),
                },
            };
            let schema = tml_compiler::xsd::generate(&profile);
            match output.as_deref() {
                None | Some("-") => write_stdout(schema.as_bytes())?,
                Some(path) => write_file(Path::new(path), schema.as_bytes())?,
            }
            return Ok(ExitCode::SUCCESS);
        }
        None => {}
    }
    if let Some(code) = &cli.explain {
        let info = codes::lookup(code)
            .ok_or_else(|| format!("no diagnostic code `{code}`; codes look like TML0001"))?;
        write_stdout(info.explanation.as_bytes())?;
        return Ok(ExitCode::SUCCESS);
    }
    if cli.print_profile {
        write_stdout(profile::BUILTIN_SOURCE.as_bytes())?;
        return Ok(ExitCode::SUCCESS);
    }
    for lint in &cli.deny {
        if lint != "warnings" {
            return Err(format!(
                "unknown lint group `{lint}`; `-D warnings` is the one there is"
            ));
        }
    }
    let deny_warnings = !cli.deny.is_empty();
    if cli.fix {
        return fix::run(cli, deny_warnings);
    }
    let file = match cli.files.as_slice() {
        [] => return Err("no mission file given; try `tmlc mission.xml --check`".to_string()),
        [file] => file.as_str(),
        _ => return Err("one mission at a time (`--fix` takes several)".to_string()),
    };
    let mission_dir = match file {
        "-" => std::env::current_dir().ok(),
        _ => std::fs::canonicalize(file)
            .ok()
            .and_then(|p| p.parent().map(Path::to_path_buf)),
    };
    let project = match (&cli.profile, &cli.world, mission_dir) {
        (None, _, Some(dir)) | (_, None, Some(dir)) => {
            project::find(&dir).map(|p| project::load(&p))
        }
        _ => None,
    };
    if let Some(loaded) = project.as_ref().filter(|p| p.has_problems()) {
        report_project(cli, loaded)?;
        return Ok(ExitCode::from(1));
    }
    let (project_profile, project_world) =
        project.map_or((None, None), |p| (Some(p.profile), p.world));
    let profile = match (&cli.profile, project_profile) {
        (None, Some(profile)) => profile,
        (path, _) => match load_profile(cli, path.as_deref())? {
            Some(profile) => profile,
            None => return Ok(ExitCode::from(1)),
        },
    };
    let limits = Limits::default();
    let world = match &cli.world {
        None => project_world,
        Some(path) => match load_world(cli, path)? {
            Some(w) => Some(w),
            None => return Ok(ExitCode::from(1)),
        },
    };
    if cli.strip && matches!(cli.emit, Some(Emit::Ir | Emit::Dot)) {
        return Err("`--strip` applies to the binary and `--emit=asm` only".to_string());
    }
    let destination = destination(cli, file)?;
    if let Some(Destination::File(output)) = &destination
        && file != "-"
        && same_file(Path::new(file), output)
    {
        return Err(format!(
            "`{}` is the mission file itself; refusing to overwrite it",
            output.display()
        ));
    }
    let (name, bytes) = read_input(file, &limits)?;
    // Checking runs the graph checks, which read the unoptimized machine.
    let options = Options {
        optimize: !cli.check && cli.opt_level.as_deref() != Some("0"),
    };
    let feasibility = world
        .as_ref()
        .map_or(Feasibility::WithoutWorld, Feasibility::In);
    let compiled = compile::compile_bytes_in(&bytes, &profile, &limits, options, feasibility);
    let text = String::from_utf8_lossy(&bytes);
    emit(
        cli,
        &SourceFile {
            name: &name,
            text: &text,
        },
        &compiled.diagnostics,
    )?;
    let errors = compiled.error_count();
    let warnings = compiled
        .diagnostics
        .iter()
        .filter(|d| d.severity == Severity::Warning)
        .count();
    let verb = if cli.check { "check" } else { "compile" };
    if matches!(cli.error_format, ErrorFormat::Human) && (errors > 0 || warnings > 0) {
        let mut err = std::io::stderr();
        // Said beside other findings only, so that a clean mission stays silent.
        let checked = !compiled
            .diagnostics
            .iter()
            .any(|d| d.is_error() && d.code < codes::TOO_CLOSE);
        if world.is_none() && checked {
            let _ = writeln!(err, "{WITHOUT_WORLD}");
        }
        let _ = writeln!(err, "{}", summary(verb, errors, warnings));
    }
    if errors > 0 || (deny_warnings && warnings > 0) {
        return Ok(ExitCode::from(1));
    }
    let (Some(destination), Some(module)) = (destination, &compiled.module) else {
        return Ok(ExitCode::SUCCESS);
    };
    let out = match cli.emit {
        Some(Emit::Ir) => ir::text::print(module, &profile).into_bytes(),
        Some(Emit::Dot) => ir::dot::print(module, &profile).into_bytes(),
        Some(Emit::Asm) | None => {
            let debug = DebugInput {
                file: &name,
                source: &text,
            };
            let program = back::emit(module, &profile, (!cli.strip).then_some(&debug));
            let binary = tml_runtime::binary::write(&program);
            // The runtime must accept whatever is written; a refusal is a compiler bug.
            let verified = tml_runtime::load(&binary).map_err(|e| {
                format!("internal compiler error: the runtime refuses the emitted program: {e}")
            })?;
            match cli.emit {
                Some(_) => tml_runtime::disasm::print(&verified).into_bytes(),
                None => binary,
            }
        }
    };
    match destination {
        Destination::File(path) => write_file(&path, &out)?,
        Destination::Stdout => write_stdout(&out)?,
    }
    Ok(ExitCode::SUCCESS)
}

const WITHOUT_WORLD: &str = "note: no `--world` given: of the feasibility checks only the \
     geofence and ceiling were checked, at destinations given absolutely; `--world W` checks \
     clearance, battery, speed and paths in the world W";

/// Reports the problems of a project file (`tml.toml`) and of the files it names.
fn report_project(cli: &Cli, loaded: &project::Loaded) -> Result<(), String> {
    for problems in &loaded.problems {
        let name = problems.path.display().to_string();
        let file = SourceFile {
            name: &name,
            text: &problems.text,
        };
        emit(cli, &file, &problems.diagnostics)?;
    }
    Ok(())
}

/// The profile at `path` (the built-in one for none), or `None` once its errors are reported.
fn load_profile(cli: &Cli, path: Option<&str>) -> Result<Option<Profile>, String> {
    let Some(path) = path else {
        return Ok(Some(Profile::builtin()));
    };
    let text = std::fs::read(path).map_err(|e| format!("cannot read profile `{path}`: {e}"))?;
    let text = String::from_utf8_lossy(&text).into_owned();
    match profile::load(&text) {
        Ok(p) => Ok(Some(p)),
        Err(diagnostics) => {
            let file = SourceFile {
                name: path,
                text: &text,
            };
            emit(cli, &file, &diagnostics)?;
            Ok(None)
        }
    }
}

/// The world of `--world`, or `None` once its errors are reported.
fn load_world(cli: &Cli, path: &str) -> Result<Option<World>, String> {
    let text = read_text(path, world::MAX_BYTES, "world")?;
    match world::parse(&text) {
        Ok(w) => Ok(Some(w)),
        Err(errors) => {
            let file = SourceFile {
                name: path,
                text: &text,
            };
            emit(cli, &file, &feasibility::world::diagnostics(&errors))?;
            if matches!(cli.error_format, ErrorFormat::Human) {
                let n = errors.len();
                let plural = if n == 1 { "" } else { "s" };
                let _ = writeln!(
                    std::io::stderr(),
                    "error: could not read the world `{path}`: {n} error{plural}"
                );
            }
            Ok(None)
        }
    }
}

/// Where the output goes, or None for `--check`: `-o`, else standard output for the readable
/// forms and `STEM.bin` beside the mission for the binary, never a terminal for the binary.
fn destination(cli: &Cli, file: &str) -> Result<Option<Destination>, String> {
    if cli.check {
        return Ok(None);
    }
    let binary = cli.emit.is_none();
    let destination = match cli.output.as_deref() {
        Some("-") => Destination::Stdout,
        Some(path) => Destination::File(PathBuf::from(path)),
        None if !binary => Destination::Stdout,
        None if file == "-" => {
            return Err(
                "the mission comes from standard input: name the binary with `-o FILE` \
                 (`-o -` for standard output)"
                    .to_string(),
            );
        }
        None => Destination::File(Path::new(file).with_extension("bin")),
    };
    if binary && matches!(destination, Destination::Stdout) && std::io::stdout().is_terminal() {
        return Err(
            "refusing to write the binary to a terminal; name a file with `-o FILE`".to_string(),
        );
    }
    Ok(Some(destination))
}

fn summary(verb: &str, errors: usize, warnings: usize) -> String {
    let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    match (errors, warnings) {
        (0, w) => format!("warning: {} emitted", plural(w, "warning")),
        (e, 0) => format!(
            "error: could not {verb} the mission: {}",
            plural(e, "error")
        ),
        (e, w) => format!(
            "error: could not {verb} the mission: {}, {}",
            plural(e, "error"),
            plural(w, "warning")
        ),
    }
}

/// Reads the mission, refusing more than the size limit without reading it all.
fn read_input(file: &str, limits: &Limits) -> Result<(String, Vec<u8>), String> {
    let cap = limits.max_file_bytes as u64 + 1;
    let mut bytes = Vec::new();
    if file == "-" {
        std::io::stdin()
            .take(cap)
            .read_to_end(&mut bytes)
            .map_err(|e| format!("cannot read standard input: {e}"))?;
        Ok(("<stdin>".to_string(), bytes))
    } else {
        let f = std::fs::File::open(file).map_err(|e| format!("cannot read `{file}`: {e}"))?;
        f.take(cap)
            .read_to_end(&mut bytes)
            .map_err(|e| format!("cannot read `{file}`: {e}"))?;
        Ok((file.to_string(), bytes))
    }
}

fn emit(cli: &Cli, file: &SourceFile, diagnostics: &[Diagnostic]) -> Result<(), String> {
    match cli.error_format {
        ErrorFormat::Json => {
            let mut err = std::io::stderr().lock();
            err.write_all(render::json_line(file, diagnostics).as_bytes())
                .map_err(|e| e.to_string())
        }
        ErrorFormat::Human => {
            let choice = match cli.color {
                Color::Always => ColorChoice::Always,
                Color::Never => ColorChoice::Never,
                Color::Auto if std::io::stderr().is_terminal() => ColorChoice::Auto,
                Color::Auto => ColorChoice::Never,
            };
            let mut out = StandardStream::stderr(choice);
            render::write_human(&mut out, file, diagnostics).map_err(|e| e.to_string())
        }
    }
}
