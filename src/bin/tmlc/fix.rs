//! `tmlc --fix FILE...`: every machine-applicable suggestion applied in place, as `cargo fix`
//! applies rustc's, by `tml_compiler::fix::fix` (which the language server's "fix all" calls
//! too). Each file is checked with the profile and world `tmlc FILE --check` would use, and
//! rewritten only when it changed, through `common::rewrite`: atomically, never over a file that
//! changed while it was fixed, and through a symbolic link to the file it names. Then what was
//! fixed and what remains are reported on standard error. `--dry-run` prints a unified diff on
//! standard output instead and writes nothing; `-` reads standard input and writes the fixed
//! text to standard output.

use super::{CLEAN, Cli, ERRORS, ErrorFormat, Session, Stop, common, read_input, stdin_once};
use crate::common::report::Level;
use crate::{diff, folders};
use std::io::Write;
use std::path::Path;
use tml_compiler::codes::Code;
use tml_compiler::compile::Feasibility;
use tml_compiler::fix;
use tml_compiler::levels::Levels;
use tml_compiler::render::SourceFile;

pub fn run(cli: &Cli, levels: Levels) -> Result<u8, Stop> {
    if cli.files.is_empty() {
        return Err("no mission file given; try `tmlc --fix mission.xml`".into());
    }
    stdin_once(&cli.files)?;
    let Some(mut session) = Session::new(cli, levels)? else {
        return Ok(ERRORS);
    };
    // A folder stands for the missions under it, as for `tmlc fmt`.
    let mut files: Vec<Result<String, String>> = Vec::new();
    for file in &cli.files {
        match file != "-" && Path::new(file).is_dir() {
            true => files.extend(
                folders::missions(Path::new(file))
                    .into_iter()
                    .map(|p| p.map(|p| p.display().to_string())),
            ),
            false => files.push(Ok(file.clone())),
        }
    }
    let files = files.iter().map(|f| match f {
        Ok(file) => (file.as_str(), None),
        Err(problem) => ("", Some(problem.as_str())),
    });
    session.each(files, |session, file, problem| match problem {
        Some(problem) => Err(problem.to_string().into()),
        None => fix_file(session, file),
    })
}

/// Fixes one file and reports what was fixed and what is left; its exit status.
fn fix_file(session: &mut Session, file: &str) -> Result<u8, Stop> {
    let cli = session.cli;
    // The file itself, through any link: the link stays, what it names is rewritten.
    let target = match file {
        "-" => None,
        _ => Some(common::in_place_target(file)?),
    };
    let Some((profile, world)) = session.setup(file) else {
        return Ok(ERRORS);
    };
    let limits = session.limits;
    let (name, bytes) = read_input(file, &limits)?;
    let text = match tml_compiler::syntax::decode(&bytes, &limits) {
        Ok(text) => text,
        Err(d) => {
            let lossy = String::from_utf8_lossy(&bytes);
            let source = SourceFile {
                name: &name,
                text: &lossy,
            };
            session.reporter.diagnostics(&source, &[*d]);
            return Ok(ERRORS);
        }
    };
    let feasibility = world
        .as_deref()
        .map_or(Feasibility::WithoutWorld, Feasibility::In);
    let fixed = fix::fix_with_levels(text, &profile, &limits, feasibility, &session.levels);
    let changed = fixed.text != text;
    if cli.dry_run {
        if changed {
            common::write_stdout(
                diff::unified(&name, "original", text, "fixed", &fixed.text).as_bytes(),
            )?;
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
    let reporter = &mut session.reporter;
    // As cargo fix says it; JSON lines hold diagnostics only, as for `--check`.
    if changed && cli.error_format == ErrorFormat::Human {
        let verb = if cli.dry_run { "Would fix" } else { "Fixed" };
        let line = format!("{verb} {name} ({})\n", counts(&fixed.applied));
        let _ = std::io::stderr().write_all(line.as_bytes());
    }
    for refused in &fixed.refused {
        reporter.problem(Level::Warning, &format!("{name}: {refused}"));
    }
    if let Some(stopped) = &fixed.stopped {
        reporter.problem(Level::Warning, &format!("{name}: {stopped}"));
    }
    // With --dry-run the fixed text is nowhere on disk: its positions are not the file's.
    let left_in = match cli.dry_run && changed {
        true => format!("{name} (fixed)"),
        false => name.clone(),
    };
    let left = session.as_reported(&fixed.diagnostics);
    let reporter = &mut session.reporter;
    reporter.diagnostics(
        &SourceFile {
            name: &left_in,
            text: &fixed.text,
        },
        &left,
    );
    let errors = left.iter().filter(|d| d.is_error()).count();
    let warnings = left.iter().filter(|d| d.level == Level::Warning).count();
    if errors > 0 || warnings > 0 {
        let (level, text) = remaining(&name, errors, warnings);
        reporter.message(level, &text);
    }
    // Denied warnings (`-D`) are errors by now.
    Ok(if errors > 0 { ERRORS } else { CLEAN })
}

/// "3 fixes: 2 TML0206, 1 TML0113".
fn counts(applied: &std::collections::BTreeMap<Code, usize>) -> String {
    let total: usize = applied.values().sum();
    let each: Vec<String> = applied.iter().map(|(c, n)| format!("{n} {c}")).collect();
    let plural = if total == 1 { "" } else { "es" };
    format!("{total} fix{plural}: {}", each.join(", "))
}

fn remaining(name: &str, errors: usize, warnings: usize) -> (Level, String) {
    let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    match (errors, warnings) {
        (0, w) => (
            Level::Warning,
            format!("{name}: {} left", plural(w, "warning")),
        ),
        (e, 0) => (Level::Error, format!("{name}: {} left", plural(e, "error"))),
        (e, w) => (
            Level::Error,
            format!(
                "{name}: {} and {} left",
                plural(e, "error"),
                plural(w, "warning")
            ),
        ),
    }
}

/// For the tests only: `TMLC_FIX_TEST_CHANGE` set, the file is changed after it was read and
/// fixed and before it is rewritten, as an editor saving it would.
#[cfg(debug_assertions)]
fn test_hook(path: &std::path::Path) {
    if std::env::var_os("TMLC_FIX_TEST_CHANGE").is_some()
        && let Ok(mut f) = std::fs::OpenOptions::new().append(true).open(path)
    {
        let _ = f.write_all(b"<!-- saved meanwhile -->\n");
    }
}
