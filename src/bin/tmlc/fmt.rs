//! `tmlc fmt`: missions in the canonical layout (`docs/formatting.md`), rewritten in place as
//! rustfmt rewrites Rust; `--check` writes nothing and shows what would change.
//!
//! Only files whose layout changes are rewritten, each atomically and only if it still holds
//! what was read (`common::rewrite`). A file that is not well-formed XML is reported with the
//! checker's diagnostics and left as it is; the others are formatted all the same.

use crate::common::report::{Level, Reporter};
use crate::common::{ColorArg, in_place_target, rewrite, write_stdout};
use crate::{CLEAN, ERRORS, ErrorFormat, Stop, TROUBLE};
use crate::{diff, folders};
use std::io::Read;
use std::path::Path;
use tml_compiler::diagnostic::Diagnostic;
use tml_compiler::format;
use tml_compiler::limits::InputLimits;
use tml_compiler::render::SourceFile;
use tml_compiler::syntax;

#[derive(clap::Args)]
pub struct Args {
    /// Mission files to format in place, or folders: every `.xml` file under them (names that
    /// start with `.` and links inside them are skipped). `-` reads standard input and writes
    /// the formatted mission to standard output.
    #[arg(value_name = "FILE", required = true)]
    files: Vec<String>,
    /// Write nothing: print a unified diff of each file that is not formatted, and exit with 1
    /// if there is one.
    #[arg(long)]
    check: bool,
    /// How diagnostics are written on standard error.
    #[arg(long, value_enum, default_value_t = ErrorFormat::Human)]
    pub error_format: ErrorFormat,
    #[command(flatten)]
    color: ColorArg,
}

/// What became of one file, from the best to the worst; the run's exit code is the worst's.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    /// Formatted already.
    Unchanged,
    /// Rewritten (or, with `--check`, not formatted: a diff was shown).
    Changed,
    /// Not well-formed XML (or too large, or not UTF-8): reported, left as it is.
    Refused,
    /// It could not be read or written.
    Failed,
}

pub fn run(args: &Args) -> Result<u8, Stop> {
    crate::stdin_once(&args.files)?;
    let mut run = Run {
        args,
        reporter: Reporter::new(args.error_format == ErrorFormat::Json, args.color.when),
    };
    let mut worst = Outcome::Unchanged;
    for file in &args.files {
        let outcome = if file == "-" {
            run.stdin()?
        } else {
            let path = Path::new(file);
            if path.is_dir() {
                let mut worst_here = Outcome::Unchanged;
                for path in folders::missions(path) {
                    let outcome = match path {
                        Ok(path) => run.in_place(&path)?,
                        Err(message) => run.failed(&message),
                    };
                    worst_here = worst_here.max(outcome);
                }
                worst_here
            } else {
                run.in_place(path)?
            }
        };
        worst = worst.max(outcome);
    }
    run.reporter.finish();
    Ok(match worst {
        Outcome::Unchanged => CLEAN,
        Outcome::Changed if !args.check => CLEAN,
        Outcome::Changed | Outcome::Refused => ERRORS,
        Outcome::Failed => TROUBLE,
    })
}

/// One `tmlc fmt`: its flags and what it has reported.
struct Run<'a> {
    args: &'a Args,
    reporter: Reporter,
}

impl Run<'_> {
    fn failed(&self, message: &str) -> Outcome {
        self.reporter.problem(Level::Error, message);
        Outcome::Failed
    }

    fn stdin(&mut self) -> Result<Outcome, Stop> {
        let mut bytes = Vec::new();
        let cap = InputLimits::DEFAULT.max_file_bytes as u64 + 1;
        if let Err(e) = std::io::stdin().take(cap).read_to_end(&mut bytes) {
            return Ok(self.failed(&format!("cannot read standard input: {e}")));
        }
        let name = "<stdin>";
        let Some((text, formatted)) = self.formatted(name, &bytes) else {
            return Ok(Outcome::Refused);
        };
        let changed = formatted != text;
        if self.args.check {
            if changed {
                write_stdout(
                    diff::unified(name, "original", text, "formatted", &formatted).as_bytes(),
                )?;
            }
        } else {
            write_stdout(formatted.as_bytes())?;
        }
        Ok(if changed {
            Outcome::Changed
        } else {
            Outcome::Unchanged
        })
    }

    fn in_place(&mut self, path: &Path) -> Result<Outcome, Stop> {
        let name = path.display().to_string();
        let real = match in_place_target(&name) {
            Ok(real) => real,
            Err(message) => return Ok(self.failed(&message)),
        };
        let bytes = match read_capped(&real) {
            Ok(bytes) => bytes,
            Err(e) => return Ok(self.failed(&format!("cannot read `{name}`: {e}"))),
        };
        let Some((text, formatted)) = self.formatted(&name, &bytes) else {
            return Ok(Outcome::Refused);
        };
        if formatted == text {
            return Ok(Outcome::Unchanged);
        }
        if self.args.check {
            write_stdout(
                diff::unified(&name, "original", text, "formatted", &formatted).as_bytes(),
            )?;
            return Ok(Outcome::Changed);
        }
        Ok(match rewrite(&real, &bytes, formatted.as_bytes()) {
            Ok(()) => Outcome::Changed,
            Err(message) => self.failed(&message),
        })
    }

    /// The text and its formatted form, or `None` once the reasons it cannot be formatted are
    /// reported.
    fn formatted<'b>(&mut self, name: &str, bytes: &'b [u8]) -> Option<(&'b str, String)> {
        let result = syntax::decode(bytes, &InputLimits::DEFAULT)
            .map_err(|d| vec![*d])
            .and_then(|text| format::format(text).map(|out| (text, out)));
        match result {
            Ok(done) => Some(done),
            Err(diagnostics) => {
                let text = String::from_utf8_lossy(bytes);
                self.report(name, &text, &diagnostics);
                None
            }
        }
    }

    fn report(&mut self, name: &str, text: &str, diagnostics: &[Diagnostic]) {
        self.reporter
            .diagnostics(&SourceFile { name, text }, diagnostics);
        let n = diagnostics.len();
        let plural = if n == 1 { "" } else { "s" };
        self.reporter.message(
            Level::Error,
            &format!("could not format `{name}`: {n} error{plural}; it is left as it is"),
        );
    }
}

/// The file, refusing more than the size limit without reading it all.
fn read_capped(path: &Path) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(InputLimits::DEFAULT.max_file_bytes as u64 + 1)
        .read_to_end(&mut bytes)?;
    Ok(bytes)
}
