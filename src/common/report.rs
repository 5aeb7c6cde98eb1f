//! What the binaries tell people on standard error: diagnostics (codespan-reporting's rendering,
//! or JSON lines for tools), one-line messages (`error: ...`), and after errors the line that
//! points at `tmlc --explain`, as rustc does. Colour follows `--color`, and by default the
//! conventions clap's own output follows too (`NO_COLOR`, `CLICOLOR_FORCE`, `CLICOLOR`, a
//! terminal), so that help, usage errors and diagnostics are coloured alike.

use clap::ValueEnum;
use codespan_reporting::term::termcolor::{self, ColorSpec, StandardStream, WriteColor};
use std::ffi::OsString;
use std::io::{IsTerminal, Write};
use tml_compiler::codes::Code;
use tml_compiler::diagnostic::Diagnostic;
use tml_compiler::render::{self, HumanOptions, SourceFile};

/// `--color WHEN`, the same option in every command.
#[derive(clap::Args, Clone, Copy, Debug)]
pub struct ColorArg {
    /// When to colour diagnostics, messages and help.
    #[arg(
        long = "color",
        id = "color",
        value_enum,
        value_name = "WHEN",
        default_value_t = Color::Auto,
        overrides_with = "color"
    )]
    pub when: Color,
}

/// When to colour what is written for people.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default, ValueEnum)]
pub enum Color {
    /// On a terminal unless `NO_COLOR` is set (or `CLICOLOR=0`); always with `CLICOLOR_FORCE`.
    #[default]
    Auto,
    /// Always, whatever the environment says.
    Always,
    /// Never.
    Never,
}

impl Color {
    /// The last `--color` the raw arguments give (before `--`), for clap's own help and errors,
    /// which are written before the arguments are parsed; `Auto` when none or a bad one.
    pub fn given(args: &[OsString]) -> Color {
        let mut color = Color::Auto;
        for value in given_values(args, "--color") {
            if let Ok(c) = Color::from_str(value, false) {
                color = c;
            }
        }
        color
    }

    pub fn clap(self) -> clap::ColorChoice {
        match self {
            Color::Auto => clap::ColorChoice::Auto,
            Color::Always => clap::ColorChoice::Always,
            Color::Never => clap::ColorChoice::Never,
        }
    }

    /// Whether to colour a stream that is (or is not) a terminal: `--color always|never` as
    /// given; `auto` as clap decides (anstream's rules), so both agree.
    pub fn colours(self, terminal: bool) -> bool {
        match self {
            Color::Always => true,
            Color::Never => false,
            Color::Auto => {
                let clicolor = anstyle_query::clicolor();
                if anstyle_query::no_color() {
                    false
                } else if anstyle_query::clicolor_force() {
                    true
                } else if clicolor == Some(false) {
                    false
                } else {
                    terminal
                        && (anstyle_query::term_supports_color()
                            || clicolor == Some(true)
                            || anstyle_query::is_ci())
                }
            }
        }
    }

    /// Whether standard error is coloured.
    pub fn on_stderr(self) -> bool {
        self.colours(std::io::stderr().is_terminal())
    }
}

/// The values the raw arguments give an option (`--name V` or `--name=V`, before `--`), read
/// before clap parses them.
fn given_values<'a>(args: &'a [OsString], name: &'a str) -> impl Iterator<Item = &'a str> {
    let mut args = args.iter().skip(1).map(|a| a.to_str().unwrap_or(""));
    std::iter::from_fn(move || {
        loop {
            let arg = args.next()?;
            if arg == "--" {
                return None;
            }
            if arg == name {
                return Some(args.next().unwrap_or(""));
            }
            if let Some(value) = arg.strip_prefix(name).and_then(|r| r.strip_prefix('=')) {
                return Some(value);
            }
        }
    })
}

/// Whether the raw arguments ask for JSON diagnostics (the last `--error-format` given), for the
/// errors clap finds in them.
pub fn json_given(args: &[OsString]) -> bool {
    given_values(args, "--error-format").last() == Some("json")
}

/// A usage error of clap's as a JSON line: its first line the message, the others notes.
pub fn clap_error_json(rendered: &str) -> String {
    let mut lines = rendered.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next().unwrap_or("");
    let message = first.strip_prefix("error: ").unwrap_or(first);
    let notes: Vec<String> = lines.map(str::to_string).collect();
    render::json_message(Level::Error, message, &notes)
}

/// The kind of a one-line message, which colours its prefix as codespan-reporting colours a
/// diagnostic's header.
pub use tml_compiler::Level;

/// A problem to tell whoever reads standard error, people or tools: `level: text`, or in JSON
/// mode a JSON line of the diagnostics' schema.
pub fn problem(json: bool, color: bool, level: Level, text: &str) {
    if json {
        let line = render::json_message(level, text, &[]);
        let _ = std::io::stderr().lock().write_all(line.as_bytes());
    } else {
        message(color, level, text);
    }
}

/// Writes `level: text` on standard error.
pub fn message(color: bool, level: Level, text: &str) {
    let (word, fg) = match level {
        Level::Error => ("error", termcolor::Color::Red),
        Level::Warning => ("warning", termcolor::Color::Yellow),
        Level::Note => ("note", termcolor::Color::Green),
    };
    let mut err = stderr(color);
    let spec = ColorSpec::new()
        .set_fg(Some(fg))
        .set_bold(true)
        .set_intense(true)
        .clone();
    let _ = err.set_color(&spec);
    let _ = write!(err, "{word}");
    let _ = err.reset();
    let _ = writeln!(err, ": {text}");
}

fn stderr(color: bool) -> StandardStream {
    StandardStream::stderr(if color {
        termcolor::ColorChoice::Always
    } else {
        termcolor::ColorChoice::Never
    })
}

/// The width to show source lines in: standard error's when it is a terminal (at least 60
/// columns, so that a narrow window still shows a line's labels), else 140 columns, so that what
/// is written to a file or a pipe does not depend on a window.
fn human_options() -> HumanOptions {
    let width = terminal_size::terminal_size_of(std::io::stderr())
        .map_or(HumanOptions::DEFAULT_WIDTH, |(w, _)| {
            usize::from(w.0).max(60)
        });
    HumanOptions { width }
}

/// Renders the diagnostics of a run, for people or as JSON lines, and remembers the codes of
/// its errors for the closing line that [`Reporter::finish`] writes.
pub struct Reporter {
    json: bool,
    color: bool,
    /// How wide source lines are shown: the terminal's, as rustc does, else its default.
    human: HumanOptions,
    /// The code of every error reported, in order of first appearance.
    codes: Vec<Code>,
}

impl Reporter {
    pub fn new(json: bool, color: Color) -> Reporter {
        Reporter {
            json,
            color: !json && color.on_stderr(),
            human: human_options(),
            codes: Vec::new(),
        }
    }

    /// Writes the diagnostics found in `file`.
    pub fn diagnostics(&mut self, file: &SourceFile, diagnostics: &[Diagnostic]) {
        for d in diagnostics.iter().filter(|d| d.is_error()) {
            if !self.codes.contains(&d.code) {
                self.codes.push(d.code);
            }
        }
        if self.json {
            let _ = std::io::stderr()
                .lock()
                .write_all(render::json_line(file, diagnostics).as_bytes());
        } else {
            let mut err = stderr(self.color);
            let _ = render::write_human_with(&mut err, file, diagnostics, &self.human);
        }
    }

    /// A one-line message, for people only (a summary, a note).
    pub fn message(&self, level: Level, text: &str) {
        if !self.json {
            message(self.color, level, text);
        }
    }

    /// A problem, for people and tools alike (see [`problem`]).
    pub fn problem(&self, level: Level, text: &str) {
        problem(self.json, self.color, level, text);
    }

    /// After errors, for people: where to read more about the first error's code.
    pub fn finish(&self) {
        let Some(first) = self.codes.first().filter(|_| !self.json) else {
            return;
        };
        let which = if self.codes.len() == 1 {
            "this error"
        } else {
            "an error"
        };
        let mut err = stderr(self.color);
        let _ = err.set_color(ColorSpec::new().set_bold(true));
        let _ = write!(err, "for more about {which}, try `tmlc --explain {first}`");
        let _ = err.reset();
        let _ = writeln!(err);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn given(args: &[&str]) -> Color {
        let args: Vec<OsString> = std::iter::once("tmlc")
            .chain(args.iter().copied())
            .map(OsString::from)
            .collect();
        Color::given(&args)
    }

    #[test]
    fn the_last_color_before_a_double_dash_is_given() {
        assert_eq!(given(&[]), Color::Auto);
        assert_eq!(given(&["--color=always"]), Color::Always);
        assert_eq!(given(&["--color", "never", "m.xml"]), Color::Never);
        assert_eq!(given(&["--color=never", "--color=always"]), Color::Always);
        assert_eq!(given(&["--color=purple"]), Color::Auto);
        assert_eq!(given(&["--color"]), Color::Auto);
        assert_eq!(given(&["--", "--color=always"]), Color::Auto);
        assert_eq!(given(&["--colorful"]), Color::Auto);
    }

    #[test]
    fn always_and_never_ignore_the_terminal() {
        for terminal in [false, true] {
            assert!(Color::Always.colours(terminal));
            assert!(!Color::Never.colours(terminal));
        }
    }
}
