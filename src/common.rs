//! What `tmlc` and `tmlrt` share: reading the command line with the exit codes both promise (2
//! for a usage error, never clap's own) and clap's colours following `--color`, reading an input
//! file with a size limit, writing outputs (`output`), reporting diagnostics and messages
//! (`report`), and the shell completions and man pages (`generate`).

pub mod generate;
pub mod output;
pub mod report;

pub use output::{Output, OutputError, in_place_target, rewrite, write_stdout};
pub use report::{Color, ColorArg};

use clap::{ArgMatches, CommandFactory, FromArgMatches};
use std::ffi::OsString;
use std::io::{Read, Write};
use std::process::ExitCode;

/// The parsed command line with clap's matches (which know the order options were given in), or
/// the exit code after clap has printed help, a version or a usage error (2). Help and errors are
/// coloured as `--color` says, before the rest is parsed.
pub fn parse_args<C: CommandFactory + FromArgMatches>() -> Result<(C, ArgMatches), ExitCode> {
    let args: Vec<OsString> = std::env::args_os().collect();
    let mut command = C::command().color(Color::given(&args).clap());
    let parsed = command
        .try_get_matches_from_mut(&args)
        .and_then(|matches| C::from_arg_matches(&matches).map(|c| (c, matches)))
        .map_err(|e| e.format(&mut command));
    parsed.map_err(|e| {
        if e.use_stderr() && report::json_given(&args) {
            let line = report::clap_error_json(&e.render().to_string());
            let _ = std::io::stderr().write_all(line.as_bytes());
            return ExitCode::from(2);
        }
        let _ = e.print();
        if e.use_stderr() {
            ExitCode::from(2)
        } else {
            ExitCode::SUCCESS
        }
    })
}

/// Reads the text of `path` (a `what`: "world"), refusing more than `max` bytes without reading
/// them all, and anything not UTF-8.
pub fn read_text(path: &str, max: usize, what: &str) -> Result<String, String> {
    let fail = |e: std::io::Error| format!("cannot read {what} `{path}`: {e}");
    let f = std::fs::File::open(path).map_err(fail)?;
    let mut bytes = Vec::new();
    f.take(max as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(fail)?;
    if bytes.len() > max {
        return Err(format!("{what} `{path}` is larger than {} KiB", max >> 10));
    }
    String::from_utf8(bytes).map_err(|e| format!("cannot read {what} `{path}`: not UTF-8: {e}"))
}
