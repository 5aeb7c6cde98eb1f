//! `tmlc`: the TML compiler's command line.

use clap::{Parser, ValueEnum};
use codespan_reporting::term::termcolor::{ColorChoice, StandardStream};
use std::io::{IsTerminal, Read, Write};
use std::path::Path;
use std::process::ExitCode;
use tml_compiler::codes;
use tml_compiler::compile::{self, Options};
use tml_compiler::diagnostic::{Diagnostic, Severity};
use tml_compiler::ir;
use tml_compiler::limits::Limits;
use tml_compiler::profile::{self, Profile};
use tml_compiler::render::{self, SourceFile};

#[derive(Parser)]
#[command(name = "tmlc", version, about = "The TML mission compiler", long_about = None)]
struct Cli {
    /// The mission file; `-` reads standard input.
    file: Option<String>,
    /// Check the mission, graph checks included, and report every problem; write nothing.
    #[arg(long, conflicts_with = "emit")]
    check: bool,
    /// Write the compiled state machine: `ir` as text, `dot` as a Graphviz graph.
    #[arg(long, value_enum, value_name = "FORM")]
    emit: Option<Emit>,
    /// `-O0` turns the optimizer off (`-O1`, the default, runs it).
    #[arg(
        short = 'O',
        value_name = "LEVEL",
        value_parser = ["0", "1"],
        requires = "emit",
        conflicts_with = "check"
    )]
    opt_level: Option<String>,
    /// Write the output to FILE (atomically); `-` is standard output, the default.
    #[arg(
        short = 'o',
        value_name = "FILE",
        requires = "emit",
        conflicts_with = "check"
    )]
    output: Option<String>,
    /// A vehicle profile (TOML) to use instead of the built-in one.
    #[arg(long, value_name = "FILE")]
    profile: Option<String>,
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
    #[arg(long, value_name = "CODE", conflicts_with_all = ["file", "print_profile"])]
    explain: Option<String>,
    /// Print the built-in vehicle profile (a starting point for `--profile`).
    #[arg(long, conflicts_with = "file")]
    print_profile: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum Emit {
    /// The state machine as readable text.
    Ir,
    /// The state machine as a Graphviz graph.
    Dot,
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
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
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
    if let Some(code) = &cli.explain {
        let info = codes::lookup(code)
            .ok_or_else(|| format!("no diagnostic code `{code}`; codes look like TML0001"))?;
        write_stdout(info.explanation)?;
        return Ok(ExitCode::SUCCESS);
    }
    if cli.print_profile {
        write_stdout(profile::BUILTIN_SOURCE)?;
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
    let file = cli
        .file
        .as_deref()
        .ok_or("no mission file given; try `tmlc mission.xml --check`")?;
    let profile = match &cli.profile {
        None => Profile::builtin(),
        Some(path) => {
            let text =
                std::fs::read(path).map_err(|e| format!("cannot read profile `{path}`: {e}"))?;
            let text = String::from_utf8_lossy(&text).into_owned();
            match profile::load(&text) {
                Ok(p) => p,
                Err(diagnostics) => {
                    emit(
                        cli,
                        &SourceFile {
                            name: path,
                            text: &text,
                        },
                        &diagnostics,
                    )?;
                    return Ok(ExitCode::from(1));
                }
            }
        }
    };
    let limits = Limits::default();
    if let Some(output) = &cli.output
        && file != "-"
        && output != "-"
        && same_file(Path::new(file), Path::new(output))
    {
        return Err(format!(
            "`{output}` is the mission file itself; refusing to overwrite it"
        ));
    }
    let (name, bytes) = read_input(file, &limits)?;
    // Checking runs the graph checks, which read the unoptimized machine.
    let options = Options {
        optimize: cli.emit.is_some() && cli.opt_level.as_deref() != Some("0"),
    };
    let compiled = compile::compile_bytes(&bytes, &profile, &limits, options);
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
    let verb = if cli.emit.is_some() {
        "compile"
    } else {
        "check"
    };
    if matches!(cli.error_format, ErrorFormat::Human) && (errors > 0 || warnings > 0) {
        let _ = writeln!(std::io::stderr(), "{}", summary(verb, errors, warnings));
    }
    if errors > 0 || (deny_warnings && warnings > 0) {
        return Ok(ExitCode::from(1));
    }
    if let (Some(form), Some(module)) = (cli.emit, &compiled.module) {
        let out = match form {
            Emit::Ir => ir::text::print(module, &profile),
            Emit::Dot => ir::dot::print(module, &profile),
        };
        match cli.output.as_deref() {
            Some(path) if path != "-" => write_file(path, &out)?,
            _ => write_stdout(&out)?,
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Whether two paths name one file (through symbolic or hard links); false when either is absent.
fn same_file(a: &Path, b: &Path) -> bool {
    if let (Ok(x), Ok(y)) = (std::fs::canonicalize(a), std::fs::canonicalize(b))
        && x == y
    {
        return true;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    false
}

/// Writes `text` to `path` atomically: into a new file beside it, then renamed over it, so that
/// a reader never sees half a file and a failure leaves the old one in place.
fn write_file(path: &str, text: &str) -> Result<(), String> {
    let target = Path::new(path);
    let fail = |e: std::io::Error| format!("cannot write `{path}`: {e}");
    let file_name = target
        .file_name()
        .ok_or_else(|| format!("cannot write `{path}`: not a file name"))?;
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let (temp, mut file) = (0..100)
        .find_map(|n| {
            let temp = dir.join(format!(
                ".{}.{}-{n}.tmp",
                file_name.to_string_lossy(),
                std::process::id()
            ));
            match std::fs::File::create_new(&temp) {
                Ok(f) => Some(Ok((temp, f))),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => None,
                Err(e) => Some(Err(e)),
            }
        })
        .unwrap_or_else(|| Err(std::io::ErrorKind::AlreadyExists.into()))
        .map_err(fail)?;
    let written = file
        .write_all(text.as_bytes())
        .and_then(|()| file.sync_all())
        .and_then(|()| {
            drop(file);
            std::fs::rename(&temp, target)
        });
    if let Err(e) = written {
        let _ = std::fs::remove_file(&temp);
        return Err(fail(e));
    }
    Ok(())
}

/// Writes to standard output; a closed pipe is an I/O problem (exit 2), never a panic.
fn write_stdout(text: &str) -> Result<(), String> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| format!("cannot write to standard output: {e}"))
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
