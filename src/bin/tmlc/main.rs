//! `tmlc`: the TML compiler's command line.
//!
//! By default it compiles each mission given into the runtime's binary (`docs/bytecode.md`),
//! written beside it as `STEM.bin`; `--check` only reports problems, `--emit` writes a readable
//! form. `--world W` checks that the mission can be flown in the world W (`docs/feasibility.md`).
//! The missions are a list (`Cli::files`): each goes through [`Session::compile`] and
//! [`Session::report`], and what a flag does with a compiled mission is its own function
//! ([`compile_one`] for checking and compiling).

mod diff;
mod fix;
mod fmt;
mod folders;

use common::report::{Level, Reporter};
use common::{ColorArg, Output, OutputError, read_text, write_stdout};
use tml::common::{self, generate};

use clap::{ArgMatches, CommandFactory, Parser, Subcommand, ValueEnum, ValueHint};
use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::rc::Rc;
use tml_compiler::back::{self, DebugInput};
use tml_compiler::codes;
use tml_compiler::compile::{self, Compiled, Feasibility, Options};
use tml_compiler::diagnostic::Diagnostic;
use tml_compiler::feasibility;
use tml_compiler::ir;
use tml_compiler::levels::{Levels, Setting};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::{self, Profile};
use tml_compiler::project;
use tml_compiler::render::SourceFile;
use tml_vehicle::world::{self, World};

#[derive(Parser)]
#[command(
    name = "tmlc",
    version,
    about = "The TML mission compiler",
    long_about = None,
    args_conflicts_with_subcommands = true,
    disable_help_subcommand = true,
    override_usage = "tmlc <FILE>... [OPTIONS]\n       \
                      tmlc <FILE> -o <OUT> [--emit <FORM>] [OPTIONS]\n       \
                      tmlc <FILE>... --check [OPTIONS]\n       \
                      tmlc --fix [--dry-run] <FILE>... [OPTIONS]\n       \
                      tmlc fmt [--check] <FILE>...\n       \
                      tmlc schema [--profile <FILE>] [-o <OUT>]\n       \
                      tmlc lsp\n       \
                      tmlc --explain <CODE>\n       \
                      tmlc --print-profile\n       \
                      tmlc --generate <KIND>"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// The mission files; `-` reads standard input. Several are checked (`--check`) or compiled
    /// each into its STEM.bin beside it, every one reported under its own name.
    #[arg(value_name = "FILE", value_hint = ValueHint::FilePath)]
    files: Vec<String>,
    /// Check the missions, graph checks included, and report every problem; write nothing.
    #[arg(long, conflicts_with = "emit")]
    check: bool,
    /// Apply every machine-applicable suggestion to each FILE (a folder: the `.xml` files under
    /// it), in place (`-`: the fixed text to standard output), and report what was fixed and
    /// what is left (`docs/diagnostics.md`).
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
    /// Write the output of one mission to FILE (atomically, or through a device or pipe); `-`
    /// is standard output. By default the binary goes beside the mission as STEM.bin, and
    /// `--emit` forms to standard output.
    #[arg(
        short = 'o',
        value_name = "FILE",
        value_hint = ValueHint::FilePath,
        conflicts_with = "check"
    )]
    output: Option<String>,
    /// Leave the debug section (names and source locations) out of the binary.
    #[arg(long, conflicts_with = "check")]
    strip: bool,
    /// A vehicle profile (TOML) to use instead of the built-in one, or of the one the nearest
    /// `tml.toml` names (in the mission's folder or above it; `docs/editors.md`).
    #[arg(long, value_name = "FILE", value_hint = ValueHint::FilePath)]
    profile: Option<String>,
    /// A world file (TOML, `docs/world.md`): check that the mission can be flown there, from its
    /// start (clearance, battery, speed, geofence, paths; `docs/feasibility.md`). Without it only
    /// the destinations given absolutely are checked, against the profile's geofence. By
    /// default, the world the nearest `tml.toml` names, if any.
    #[arg(long, value_name = "FILE", value_hint = ValueHint::FilePath)]
    world: Option<String>,
    /// How diagnostics are written on standard error.
    #[arg(long, value_enum, default_value_t = ErrorFormat::Human)]
    error_format: ErrorFormat,
    #[command(flatten)]
    color: ColorArg,
    /// Hide the warnings of CODE (such as TML0602; `warnings`: every warning). Errors cannot be
    /// hidden. Of `-A`, `-W` and `-D`, the last to name a code wins.
    #[arg(short = 'A', value_name = "CODE")]
    allow: Vec<String>,
    /// Report the warnings of CODE (`warnings`: every warning) as warnings, undoing an `-A` or
    /// `-D` before it. Errors cannot be made warnings.
    #[arg(short = 'W', value_name = "CODE")]
    warn: Vec<String>,
    /// Make the warnings of CODE errors (`-D warnings`: every warning), which fail the run.
    #[arg(short = 'D', value_name = "CODE")]
    deny: Vec<String>,
    /// Print the long explanation of a diagnostic code, such as TML0001.
    #[arg(long, value_name = "CODE", conflicts_with_all = ["files", "print_profile"])]
    explain: Option<String>,
    /// Print the built-in vehicle profile (a starting point for `--profile`).
    #[arg(long, conflicts_with = "files")]
    print_profile: bool,
    /// Print tmlc's man page or a shell's completions, made from these options.
    #[arg(long, value_enum, value_name = "KIND", exclusive = true)]
    generate: Option<generate::Kind>,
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
        #[arg(long, value_name = "FILE", value_hint = ValueHint::FilePath)]
        profile: Option<String>,
        /// Write the schema to FILE (atomically, or through a device or pipe) instead of
        /// standard output.
        #[arg(short = 'o', value_name = "FILE", value_hint = ValueHint::FilePath)]
        output: Option<String>,
    },
    /// Lay missions out in the canonical layout, in place (`docs/formatting.md`).
    Fmt(fmt::Args),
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

#[derive(Clone, Copy, PartialEq, ValueEnum)]
enum ErrorFormat {
    Human,
    Json,
}

/// Why a run stops short.
enum Stop {
    /// A usage or I/O problem: `error: ...`, exit 2.
    Usage(String),
    /// A reader of an output went away: a quiet end, exit 0.
    Closed,
}

impl From<String> for Stop {
    fn from(message: String) -> Stop {
        Stop::Usage(message)
    }
}

impl From<&str> for Stop {
    fn from(message: &str) -> Stop {
        Stop::Usage(message.to_string())
    }
}

impl From<OutputError> for Stop {
    fn from(e: OutputError) -> Stop {
        match e {
            OutputError::Closed => Stop::Closed,
            OutputError::Failed(message) => Stop::Usage(message),
        }
    }
}

/// Exit statuses, the worst of a run's missions winning.
const CLEAN: u8 = 0;
const ERRORS: u8 = 1;
const TROUBLE: u8 = 2;

fn main() -> ExitCode {
    let (cli, matches) = match common::parse_args::<Cli>() {
        Ok(parsed) => parsed,
        Err(code) => return code,
    };
    match run(&cli, &level_flags(&matches)) {
        Ok(code) => ExitCode::from(code),
        Err(Stop::Closed) => ExitCode::SUCCESS,
        Err(Stop::Usage(message)) => {
            let json = match &cli.command {
                Some(Command::Fmt(args)) => args.error_format == ErrorFormat::Json,
                _ => cli.error_format == ErrorFormat::Json,
            };
            let color = cli.color.when.on_stderr();
            common::report::problem(json, color, Level::Error, &message);
            ExitCode::from(TROUBLE)
        }
    }
}

/// `-A`, `-W` and `-D` with their codes, in the order given (clap keeps each option's apart).
fn level_flags(matches: &ArgMatches) -> Vec<(Setting, String)> {
    let mut given = Vec::new();
    for (id, setting) in [
        ("allow", Setting::Allow),
        ("warn", Setting::Warn),
        ("deny", Setting::Deny),
    ] {
        if let (Some(at), Some(values)) = (matches.indices_of(id), matches.get_many::<String>(id)) {
            given.extend(at.zip(values).map(|(i, v)| (i, setting, v.clone())));
        }
    }
    given.sort_by_key(|&(i, _, _)| i);
    given.into_iter().map(|(_, s, v)| (s, v)).collect()
}

fn run(cli: &Cli, levels: &[(Setting, String)]) -> Result<u8, Stop> {
    // clap lets `requires` pass when the required flag conflicts with another one given.
    if cli.dry_run && !cli.fix {
        return Err(
            "`--dry-run` goes with `--fix` (`tmlc --fix --dry-run FILE...`); nothing was written"
                .into(),
        );
    }
    if let Some(kind) = cli.generate {
        write_stdout(&generate::generate(kind, Cli::command()))?;
        return Ok(CLEAN);
    }
    match &cli.command {
        Some(Command::Lsp) => lsp(),
        Some(Command::Schema { profile, output }) => {
            schema(cli, profile.as_deref(), output.as_deref())
        }
        Some(Command::Fmt(args)) => fmt::run(args),
        None => missions(cli, levels),
    }
}

fn lsp() -> Result<u8, Stop> {
    // The protocol's exit codes: 0 after `shutdown`, 1 for `exit` without it.
    match tml_lsp::run_stdio() {
        Ok(tml_lsp::Outcome::Clean) => Ok(CLEAN),
        Ok(tml_lsp::Outcome::ExitWithoutShutdown) => Ok(ERRORS),
        Err(e) => Err(format!("language server: {e}").into()),
    }
}

fn schema(cli: &Cli, profile: Option<&str>, output: Option<&str>) -> Result<u8, Stop> {
    let mut inputs: Vec<&str> = profile.into_iter().collect();
    let project = match profile {
        None => std::env::current_dir()
            .ok()
            .and_then(|dir| project::find(&dir))
            .map(|p| project::load(&p)),
        Some(_) => None,
    };
    let names: Vec<String> = project
        .iter()
        .flat_map(|p| &p.files)
        .map(|f| f.display().to_string())
        .collect();
    inputs.extend(names.iter().map(String::as_str));
    let output = Output::prepare(output.unwrap_or("-"), &inputs)?;
    let mut reporter = Reporter::new(cli.error_format == ErrorFormat::Json, cli.color.when);
    if let Some(loaded) = project.as_ref().filter(|p| p.has_problems()) {
        report_project(&mut reporter, loaded);
        reporter.finish();
        return Ok(ERRORS);
    }
    let profile = match project {
        Some(loaded) => loaded.profile,
        None => match load_profile(&mut reporter, profile)? {
            Some(profile) => profile,
            None => {
                reporter.finish();
                return Ok(ERRORS);
            }
        },
    };
    output.commit(tml_compiler::xsd::generate(&profile).as_bytes())?;
    Ok(CLEAN)
}

/// `tmlc FILE...`: `--explain`, `--print-profile`, or the missions checked or compiled with the
/// levels given.
fn missions(cli: &Cli, given: &[(Setting, String)]) -> Result<u8, Stop> {
    // `tmlc --color=never fmt m.xml`: clap reads a subcommand after an option as a file.
    if let Some(first) = cli.files.first()
        && ["fmt", "schema", "lsp"].contains(&first.as_str())
        && !Path::new(first).exists()
    {
        return Err(format!(
            "`{first}` is a subcommand here, not a file: its options go after it (`tmlc {first} --help`)"
        )
        .into());
    }
    if let Some(code) = &cli.explain {
        let info = codes::lookup(code)
            .ok_or_else(|| format!("no diagnostic code `{code}`; codes look like TML0001"))?;
        write_stdout(info.explanation.as_bytes())?;
        return Ok(CLEAN);
    }
    if cli.print_profile {
        write_stdout(profile::BUILTIN_SOURCE.as_bytes())?;
        return Ok(CLEAN);
    }
    let mut levels = Levels::default();
    for (setting, what) in given {
        levels.set(*setting, what)?;
    }
    if cli.fix {
        return fix::run(cli, levels);
    }
    let files: Vec<&str> = cli.files.iter().map(String::as_str).collect();
    match files.as_slice() {
        [] => return Err("no mission file given; try `tmlc mission.xml --check`".into()),
        [_] => {}
        [_, _, ..] if cli.output.is_some() => {
            return Err(format!(
                "`-o` names the output of one mission, and {} are given; without `-o` each is \
                 compiled into its STEM.bin beside it",
                files.len()
            )
            .into());
        }
        [_, _, ..] if cli.emit.is_some() => {
            return Err(format!(
                "`--emit` writes one mission's form, and {} are given; emit them one at a time",
                files.len()
            )
            .into());
        }
        _ => {}
    }
    stdin_once(&files)?;
    if cli.strip && matches!(cli.emit, Some(Emit::Ir | Emit::Dot)) {
        return Err("`--strip` applies to the binary and `--emit=asm` only".into());
    }
    let Some(mut session) = Session::new(cli, levels)? else {
        return Ok(ERRORS);
    };
    // Every output is checked before any mission is compiled, and none is a file read.
    let read: Vec<String> = files
        .iter()
        .flat_map(|file| session.files_read_for(file))
        .map(|path| path.display().to_string())
        .collect();
    let mut inputs = files.clone();
    inputs.extend(cli.profile.as_deref());
    inputs.extend(cli.world.as_deref());
    inputs.extend(read.iter().map(String::as_str));
    let outputs = files
        .iter()
        .map(|file| destination(cli, file, &inputs))
        .collect::<Result<Vec<_>, Stop>>()?;
    for (i, a) in outputs.iter().enumerate() {
        for (j, b) in outputs.iter().enumerate().skip(i + 1) {
            if let (Some(a), Some(b)) = (a, b)
                && a.same_as(b)
            {
                let real = std::fs::canonicalize(files[i]).ok();
                if real.is_some() && real == std::fs::canonicalize(files[j]).ok() {
                    return Err(format!("`{}` is given more than once", files[j]).into());
                }
                return Err(format!(
                    "`{}` and `{}` would both be compiled into `{}`",
                    files[i],
                    files[j],
                    a.name()
                )
                .into());
            }
        }
    }
    session.each(files.iter().copied().zip(outputs), compile_one)
}

/// The per-mission work of checking and compiling: compile, report, and write the output
/// (prepared already) when there is no error. The exit status of this mission.
fn compile_one(session: &mut Session, file: &str, output: Option<Output>) -> Result<u8, Stop> {
    let cli = session.cli;
    // Checking runs the graph checks, which read the unoptimized machine.
    let optimize = !cli.check && cli.opt_level.as_deref() != Some("0");
    let Some(mission) = session.compile(file, optimize)? else {
        return Ok(ERRORS);
    };
    let verb = if cli.check { "check" } else { "compile" };
    let findings = session.report(&mission, verb);
    // Denied warnings (`-D`) are errors by now.
    if findings.errors > 0 {
        return Ok(ERRORS);
    }
    let (Some(output), Some(module)) = (output, &mission.compiled.module) else {
        return Ok(CLEAN);
    };
    let profile = &mission.profile;
    let out = match cli.emit {
        Some(Emit::Ir) => ir::text::print(module, profile).into_bytes(),
        Some(Emit::Dot) => ir::dot::print(module, profile).into_bytes(),
        Some(Emit::Asm) | None => {
            let debug = DebugInput {
                file: &mission.name,
                source: &mission.text,
            };
            let program = back::emit(module, profile, (!cli.strip).then_some(&debug));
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
    output.commit(&out)?;
    Ok(CLEAN)
}

/// What the run's missions share: how to report, the profile and world the command line
/// gives, and the project files (`tml.toml`) found so far, each read and reported once.
struct Session<'c> {
    cli: &'c Cli,
    reporter: Reporter,
    /// `-A`, `-W` and `-D`, applied to every mission's diagnostics.
    levels: Levels,
    limits: InputLimits,
    profile: Option<Rc<Profile>>,
    world: Option<Rc<World>>,
    /// By project file: its profile and world, or None when it has problems (reported), and
    /// the files it was read from.
    projects: BTreeMap<PathBuf, (Option<Setup>, Vec<PathBuf>)>,
    /// Whether the note on checking without a world was written.
    noted_world: bool,
}

/// The profile and world a mission is compiled with.
type Setup = (Rc<Profile>, Option<Rc<World>>);

/// One mission read and compiled, with the profile it was compiled against.
struct Mission {
    /// The name diagnostics give it: the path as given, or `<stdin>`.
    name: String,
    text: String,
    profile: Rc<Profile>,
    world: Option<Rc<World>>,
    compiled: Compiled,
}

/// How many errors and warnings a mission has.
struct Findings {
    errors: usize,
    warnings: usize,
}

impl<'c> Session<'c> {
    /// The session, or None when the profile or world the command line names has errors
    /// (reported).
    fn new(cli: &'c Cli, levels: Levels) -> Result<Option<Session<'c>>, Stop> {
        let mut reporter = Reporter::new(cli.error_format == ErrorFormat::Json, cli.color.when);
        let profile = match cli.profile.as_deref() {
            None => None,
            Some(path) => match load_profile(&mut reporter, Some(path))? {
                Some(p) => Some(Rc::new(p)),
                None => {
                    reporter.finish();
                    return Ok(None);
                }
            },
        };
        let world = match cli.world.as_deref() {
            None => None,
            Some(path) => match load_world(&mut reporter, path)? {
                Some(w) => Some(Rc::new(w)),
                None => {
                    reporter.finish();
                    return Ok(None);
                }
            },
        };
        Ok(Some(Session {
            cli,
            reporter,
            levels,
            limits: InputLimits::default(),
            profile,
            world,
            projects: BTreeMap::new(),
            noted_world: false,
        }))
    }

    /// Runs `work` on each mission in turn, with what goes with it; the worst exit status. A
    /// usage or I/O problem with one mission is reported and the others go on (2 then wins); an
    /// output whose reader went away ends the run. Then, after errors, the line that points at
    /// `--explain`.
    fn each<'f, T>(
        &mut self,
        missions: impl IntoIterator<Item = (&'f str, T)>,
        mut work: impl FnMut(&mut Session<'c>, &str, T) -> Result<u8, Stop>,
    ) -> Result<u8, Stop> {
        let mut status = CLEAN;
        for (file, with) in missions {
            let code = match work(self, file, with) {
                Ok(code) => code,
                Err(Stop::Closed) => return Err(Stop::Closed),
                Err(Stop::Usage(message)) => {
                    self.reporter.problem(Level::Error, &message);
                    TROUBLE
                }
            };
            status = status.max(code);
        }
        self.reporter.finish();
        Ok(status)
    }

    /// Reads and compiles the mission `file` (`-`: standard input) with the profile and world
    /// that apply to it; None when its project file has problems (reported).
    fn compile(&mut self, file: &str, optimize: bool) -> Result<Option<Mission>, Stop> {
        let Some((profile, world)) = self.setup(file) else {
            return Ok(None);
        };
        let (name, bytes) = read_input(file, &self.limits)?;
        let feasibility = world
            .as_deref()
            .map_or(Feasibility::WithoutWorld, Feasibility::In);
        let compiled = compile::compile_bytes_in(
            &bytes,
            &profile,
            &self.limits,
            Options { optimize },
            feasibility,
        );
        Ok(Some(Mission {
            name,
            text: String::from_utf8_lossy(&bytes).into_owned(),
            profile,
            world,
            compiled,
        }))
    }

    /// The profile and world for `file`: those the command line gives, else those of the
    /// nearest `tml.toml` above the mission, else the built-in profile and no world.
    fn setup(&mut self, file: &str) -> Option<Setup> {
        if let (Some(p), Some(w)) = (&self.profile, &self.world) {
            return Some((p.clone(), Some(w.clone())));
        }
        let (project_profile, project_world) = match self.project(file) {
            None => (None, None),
            Some(path) => {
                let (p, w) = self.projects[&path].0.clone()?;
                (Some(p), w)
            }
        };
        let profile = self
            .profile
            .clone()
            .or(project_profile)
            .unwrap_or_else(|| Rc::new(Profile::builtin()));
        Some((profile, self.world.clone().or(project_world)))
    }

    /// The files that compiling `file` reads besides it: its project file and what that names
    /// (none when the command line gives both the profile and the world).
    fn files_read_for(&mut self, file: &str) -> Vec<PathBuf> {
        if self.profile.is_some() && self.world.is_some() {
            return Vec::new();
        }
        match self.project(file) {
            Some(path) => self.projects[&path].1.clone(),
            None => Vec::new(),
        }
    }

    /// The nearest `tml.toml` above `file`, read (and its problems reported) the first time.
    fn project(&mut self, file: &str) -> Option<PathBuf> {
        // The folder the mission is named in (a link's, not its target's), as an editor names it.
        let folder = match file {
            "-" => std::env::current_dir().ok(),
            _ => std::path::absolute(file)
                .ok()
                .and_then(|p| p.parent().map(Path::to_path_buf)),
        };
        let path = folder.and_then(|dir| project::find(&dir))?;
        if !self.projects.contains_key(&path) {
            let needed = project::Needed {
                profile: self.profile.is_none(),
                world: self.world.is_none(),
            };
            let loaded = project::load_needed(&path, needed);
            let setup = if loaded.has_problems() {
                report_project(&mut self.reporter, &loaded);
                None
            } else {
                Some((Rc::new(loaded.profile), loaded.world.map(Rc::new)))
            };
            self.projects.insert(path.clone(), (setup, loaded.files));
        }
        Some(path)
    }

    /// The diagnostics as they are reported, at the levels `-A`, `-W` and `-D` give.
    fn as_reported<'d>(&self, diagnostics: &'d [Diagnostic]) -> std::borrow::Cow<'d, [Diagnostic]> {
        self.levels.apply(diagnostics)
    }

    /// Writes the mission's diagnostics and, for people, its summary.
    fn report(&mut self, mission: &Mission, verb: &str) -> Findings {
        let diagnostics = &self.as_reported(&mission.compiled.diagnostics);
        let file = SourceFile {
            name: &mission.name,
            text: &mission.text,
        };
        self.reporter.diagnostics(&file, diagnostics);
        let count = |severity| diagnostics.iter().filter(|d| d.level == severity).count();
        let findings = Findings {
            errors: count(Level::Error),
            warnings: count(Level::Warning),
        };
        if findings.errors > 0 || findings.warnings > 0 {
            // Said beside other findings only, so that a clean mission stays silent.
            let checked = !mission
                .compiled
                .diagnostics
                .iter()
                .any(|d| d.is_error() && d.code < codes::TOO_CLOSE);
            if mission.world.is_none() && checked && !self.noted_world {
                self.reporter.message(Level::Note, WITHOUT_WORLD);
                self.noted_world = true;
            }
            let what = match self.cli.files.len() {
                1 => "the mission".to_string(),
                _ => format!("`{}`", mission.name),
            };
            let (level, text) = summary(verb, &what, findings.errors, findings.warnings);
            self.reporter.message(level, &text);
        }
        findings
    }
}

const WITHOUT_WORLD: &str = "no `--world` given: of the feasibility checks only the geofence \
     and ceiling were checked, at destinations given absolutely; `--world W` checks clearance, \
     battery, speed and paths in the world W";

/// Reports the problems of a project file (`tml.toml`) and of the files it names.
fn report_project(reporter: &mut Reporter, loaded: &project::Loaded) {
    for problems in &loaded.problems {
        let name = problems.path.display().to_string();
        let file = SourceFile {
            name: &name,
            text: &problems.text,
        };
        reporter.diagnostics(&file, &problems.diagnostics);
    }
}

/// The profile at `path` (the built-in one for none), or `None` once its errors are reported.
fn load_profile(reporter: &mut Reporter, path: Option<&str>) -> Result<Option<Profile>, Stop> {
    let Some(path) = path else {
        return Ok(Some(Profile::builtin()));
    };
    let text = std::fs::read(path).map_err(|e| format!("cannot read profile `{path}`: {e}"))?;
    let text = String::from_utf8_lossy(&text).into_owned();
    match profile::load(&text) {
        Ok(p) => Ok(Some(p)),
        Err(diagnostics) => {
            report_file(reporter, path, &text, &diagnostics);
            Ok(None)
        }
    }
}

/// The world of `--world`, or `None` once its errors are reported.
fn load_world(reporter: &mut Reporter, path: &str) -> Result<Option<World>, Stop> {
    let text = read_text(path, world::MAX_BYTES, "world")?;
    match world::parse(&text) {
        Ok(w) => Ok(Some(w)),
        Err(errors) => {
            report_file(
                reporter,
                path,
                &text,
                &feasibility::world::diagnostics(&errors),
            );
            let n = errors.len();
            let plural = if n == 1 { "" } else { "s" };
            reporter.message(
                Level::Error,
                &format!("could not read the world `{path}`: {n} error{plural}"),
            );
            Ok(None)
        }
    }
}

fn report_file(reporter: &mut Reporter, name: &str, text: &str, diagnostics: &[Diagnostic]) {
    reporter.diagnostics(&SourceFile { name, text }, diagnostics);
}

/// Where the mission's output goes, prepared before anything is compiled; None for `--check`:
/// `-o`, else standard output for the readable forms and `STEM.bin` beside the mission for the
/// binary, never a terminal for the binary.
fn destination(cli: &Cli, file: &str, inputs: &[&str]) -> Result<Option<Output>, Stop> {
    if cli.check {
        return Ok(None);
    }
    let binary = cli.emit.is_none();
    let output = match cli.output.as_deref() {
        Some(name) => Output::prepare(name, inputs)?,
        None if !binary => Output::stdout(),
        None if file == "-" => {
            return Err(
                "the mission comes from standard input: name the binary with `-o FILE` \
                 (`-o -` for standard output)"
                    .into(),
            );
        }
        None => Output::prepare_path(&Path::new(file).with_extension("bin"), inputs)?,
    };
    if binary && output.is_terminal() {
        return Err(
            "refusing to write the binary to a terminal; name a file with `-o FILE`".into(),
        );
    }
    Ok(Some(output))
}

/// The summary line after a mission's findings: `what` is "the mission" or its name.
fn summary(verb: &str, what: &str, errors: usize, warnings: usize) -> (Level, String) {
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    match (errors, warnings) {
        (0, w) if what == "the mission" => {
            (Level::Warning, format!("{} emitted", plural(w, "warning")))
        }
        (0, w) => (
            Level::Warning,
            format!("{what}: {} emitted", plural(w, "warning")),
        ),
        (e, 0) => (
            Level::Error,
            format!("could not {verb} {what}: {}", plural(e, "error")),
        ),
        (e, w) => (
            Level::Error,
            format!(
                "could not {verb} {what}: {}, {}",
                plural(e, "error"),
                plural(w, "warning")
            ),
        ),
    }
}

/// Refuses standard input (`-`) given more than once among `files`.
fn stdin_once<S: AsRef<str>>(files: &[S]) -> Result<(), Stop> {
    match files.iter().filter(|f| f.as_ref() == "-").count() {
        0 | 1 => Ok(()),
        _ => Err("standard input (`-`) is given more than once".into()),
    }
}

/// Reads the mission, refusing more than the size limit without reading it all.
fn read_input(file: &str, limits: &InputLimits) -> Result<(String, Vec<u8>), Stop> {
    let cap = limits.max_file_bytes as u64 + 1;
    let mut bytes = Vec::new();
    if file == "-" {
        std::io::stdin()
            .take(cap)
            .read_to_end(&mut bytes)
            .map_err(|e| format!("cannot read standard input: {e}"))?;
        Ok(("<stdin>".to_string(), bytes))
    } else {
        if std::fs::metadata(file).is_ok_and(|m| m.is_dir()) {
            return Err(format!("`{file}` is a folder; name the missions in it").into());
        }
        let f = std::fs::File::open(file).map_err(|e| format!("cannot read `{file}`: {e}"))?;
        f.take(cap)
            .read_to_end(&mut bytes)
            .map_err(|e| format!("cannot read `{file}`: {e}"))?;
        Ok((file.to_string(), bytes))
    }
}
