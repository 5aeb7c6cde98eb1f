//! `tmlc --fix FILE...`: every machine-applicable suggestion applied in place, as `cargo fix`
//! applies rustc's, by `tml_compiler::fix::fix` (which the language server's "fix all" calls
//! too). Each file is checked with the profile and world `tmlc FILE --check` would use, and
//! rewritten only when it changed, through `common::rewrite`: atomically, never over a file that
//! changed while it was fixed, and through a symbolic link to the file it names. Then what was
//! fixed and what remains are reported on standard error. `--dry-run` prints a unified diff on
//! standard output instead and writes nothing; `-` reads standard input and writes the fixed
//! text to standard output.

use super::{Cli, ErrorFormat, common, emit, load_profile, load_world, read_input, report_project};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tml_compiler::codes::Code;
use tml_compiler::compile::Feasibility;
use tml_compiler::diagnostic::Severity;
use tml_compiler::fix;
use tml_compiler::limits::Limits;
use tml_compiler::profile::Profile;
use tml_compiler::project;
use tml_compiler::render::SourceFile;
use tml_sim::world::World;

/// What became of one file.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    Clean,
    /// Errors remain (or warnings, under `-D warnings`).
    Errors,
    /// It could not be read or written.
    Failed,
}

pub fn run(cli: &Cli, deny_warnings: bool) -> Result<ExitCode, String> {
    if cli.files.is_empty() {
        return Err("no mission file given; try `tmlc --fix mission.xml`".to_string());
    }
    if cli.files.iter().filter(|f| *f == "-").count() > 1 {
        return Err("standard input (`-`) can be given once".to_string());
    }
    let mut worst = Outcome::Clean;
    for file in &cli.files {
        let outcome = match fix_file(cli, file, deny_warnings) {
            Ok(outcome) => outcome,
            Err(message) => {
                let _ = writeln!(std::io::stderr(), "error: {message}");
                Outcome::Failed
            }
        };
        worst = worst.max(outcome);
    }
    Ok(match worst {
        Outcome::Clean => ExitCode::SUCCESS,
        Outcome::Errors => ExitCode::from(1),
        Outcome::Failed => ExitCode::from(2),
    })
}

fn fix_file(cli: &Cli, file: &str, deny_warnings: bool) -> Result<Outcome, String> {
    let limits = Limits::default();
    // The file itself, through any link: the link stays, what it names is rewritten.
    let target = match file {
        "-" => None,
        _ => Some(regular_file(file)?),
    };
    let Some((profile, world)) = setup(cli, file)? else {
        return Ok(Outcome::Errors);
    };
    let (name, bytes) = read_input(file, &limits)?;
    let text = match tml_compiler::syntax::decode(&bytes, &limits) {
        Ok(text) => text,
        Err(d) => {
            let lossy = String::from_utf8_lossy(&bytes);
            let source = SourceFile {
                name: &name,
                text: &lossy,
            };
            emit(cli, &source, &[*d])?;
            return Ok(Outcome::Errors);
        }
    };
    let feasibility = world
        .as_ref()
        .map_or(Feasibility::WithoutWorld, Feasibility::In);
    let fixed = fix::fix(text, &profile, &limits, feasibility);
    let changed = fixed.text != text;
    if cli.dry_run {
        if changed {
            common::write_stdout(unified_diff(&name, text, &fixed.text).as_bytes())?;
        }
    } else {
        match &target {
            None => common::write_stdout(fixed.text.as_bytes())?,
            Some(path) if changed => {
                #[cfg(debug_assertions)]
                test_hook(path);
                common::rewrite(path, &bytes, fixed.text.as_bytes())?;
            }
            Some(_) => {}
        }
    }
    // JSON lines hold diagnostics only, as for `--check`.
    let human = matches!(cli.error_format, ErrorFormat::Human);
    let mut err = std::io::stderr();
    if changed && human {
        let verb = if cli.dry_run { "Would fix" } else { "Fixed" };
        let _ = writeln!(err, "{verb} {name} ({})", counts(&fixed.applied));
    }
    if let (Some(stopped), true) = (&fixed.stopped, human) {
        let _ = writeln!(err, "warning: {name}: {stopped}");
    }
    emit(
        cli,
        &SourceFile {
            name: &name,
            text: &fixed.text,
        },
        &fixed.diagnostics,
    )?;
    let errors = fixed.diagnostics.iter().filter(|d| d.is_error()).count();
    let warnings = fixed
        .diagnostics
        .iter()
        .filter(|d| d.severity == Severity::Warning)
        .count();
    if human && (errors > 0 || warnings > 0) {
        let _ = writeln!(err, "{}", remaining(&name, errors, warnings));
    }
    Ok(if errors > 0 || (deny_warnings && warnings > 0) {
        Outcome::Errors
    } else {
        Outcome::Clean
    })
}

/// The file `file` names, through symbolic links; refused unless it is a regular file, which
/// alone can be rewritten in place.
fn regular_file(file: &str) -> Result<PathBuf, String> {
    let path = std::fs::canonicalize(file).map_err(|e| format!("cannot read `{file}`: {e}"))?;
    let metadata = std::fs::metadata(&path).map_err(|e| format!("cannot read `{file}`: {e}"))?;
    if !metadata.is_file() {
        return Err(format!(
            "`{file}` is not a regular file: `--fix` rewrites files in place"
        ));
    }
    Ok(path)
}

/// The profile and world the file is checked with, as `tmlc FILE --check` picks them; `None`
/// once the problems of a project file or profile that cannot be used are reported.
fn setup(cli: &Cli, file: &str) -> Result<Option<(Profile, Option<World>)>, String> {
    let dir = match file {
        "-" => std::env::current_dir().ok(),
        _ => std::fs::canonicalize(file)
            .ok()
            .and_then(|p| p.parent().map(Path::to_path_buf)),
    };
    let project = match (&cli.profile, &cli.world, dir) {
        (None, _, Some(dir)) | (_, None, Some(dir)) => {
            project::find(&dir).map(|p| project::load(&p))
        }
        _ => None,
    };
    if let Some(loaded) = project.as_ref().filter(|p| p.has_problems()) {
        report_project(cli, loaded)?;
        return Ok(None);
    }
    let (project_profile, project_world) =
        project.map_or((None, None), |p| (Some(p.profile), p.world));
    let profile = match (&cli.profile, project_profile) {
        (None, Some(profile)) => profile,
        (path, _) => match load_profile(cli, path.as_deref())? {
            Some(profile) => profile,
            None => return Ok(None),
        },
    };
    let world = match &cli.world {
        None => project_world,
        Some(path) => match load_world(cli, path)? {
            Some(w) => Some(w),
            None => return Ok(None),
        },
    };
    Ok(Some((profile, world)))
}

/// "3 fixes: 2 TML0206, 1 TML0113".
fn counts(applied: &std::collections::BTreeMap<Code, usize>) -> String {
    let total: usize = applied.values().sum();
    let each: Vec<String> = applied.iter().map(|(c, n)| format!("{n} {c}")).collect();
    let plural = if total == 1 { "" } else { "es" };
    format!("{total} fix{plural}: {}", each.join(", "))
}

fn remaining(name: &str, errors: usize, warnings: usize) -> String {
    let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    match (errors, warnings) {
        (0, w) => format!("warning: {name}: {} left", plural(w, "warning")),
        (e, 0) => format!("error: {name}: {} left", plural(e, "error")),
        (e, w) => format!(
            "error: {name}: {} and {} left",
            plural(e, "error"),
            plural(w, "warning")
        ),
    }
}

fn unified_diff(name: &str, old: &str, new: &str) -> String {
    similar::TextDiff::configure()
        .algorithm(similar::Algorithm::Patience)
        .diff_lines(old, new)
        .unified_diff()
        .context_radius(3)
        .header(&format!("a/{name}"), &format!("b/{name}"))
        .to_string()
}

/// For the tests only: `TMLC_FIX_TEST_CHANGE` set, the file is changed after it was read and
/// fixed and before it is rewritten, as an editor saving it would.
#[cfg(debug_assertions)]
fn test_hook(path: &Path) {
    if std::env::var_os("TMLC_FIX_TEST_CHANGE").is_some()
        && let Ok(mut f) = std::fs::OpenOptions::new().append(true).open(path)
    {
        let _ = f.write_all(b"<!-- saved meanwhile -->\n");
    }
}
