//! The world `--sim` flies in: the file given with `--world`, or the embedded default. A broken
//! file is reported like a broken mission (codespan-reporting's format: the code, the line and
//! column, the labels and the help), so users fix both the same way.

use codespan_reporting::diagnostic::{Diagnostic, Label};
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term;
use std::io::Read;
use tml_sim::world::{self, MAX_BYTES, World, WorldError};

/// Why the world could not be had.
pub enum Refusal {
    /// The file cannot be read.
    Unreadable(String),
    /// It was read and is broken: its diagnostics, rendered.
    Broken(String),
}

/// Reads the world of `path`, or the default world when there is none.
pub fn load(path: Option<&str>) -> Result<World, Refusal> {
    let Some(path) = path else {
        return Ok(world::default_world());
    };
    let text = read(path).map_err(Refusal::Unreadable)?;
    world::parse(&text).map_err(|errors| Refusal::Broken(render(path, &text, &errors)))
}

/// Reads a world file, refusing more than [`MAX_BYTES`] without reading it all.
fn read(path: &str) -> Result<String, String> {
    let fail = |e: std::io::Error| format!("cannot read world `{path}`: {e}");
    let f = std::fs::File::open(path).map_err(fail)?;
    let mut bytes = Vec::new();
    f.take(MAX_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(fail)?;
    if bytes.len() > MAX_BYTES {
        return Err(format!(
            "world `{path}` is larger than {} KiB",
            MAX_BYTES >> 10
        ));
    }
    String::from_utf8(bytes).map_err(|e| format!("cannot read world `{path}`: not UTF-8: {e}"))
}

/// The diagnostics as text, then a line counting them.
pub fn render(name: &str, text: &str, errors: &[WorldError]) -> String {
    let files = SimpleFile::new(name, text);
    let config = term::Config::default();
    let mut out = String::new();
    for e in errors {
        if let Err(err) = term::emit_to_string(&mut out, &config, &files, &diagnostic(e, text)) {
            out.push_str(&format!("error[{}]: {} ({err})\n", e.code, e.message));
        }
    }
    let n = errors.len();
    let plural = if n == 1 { "" } else { "s" };
    out.push_str(&format!(
        "error: could not read the world `{name}`: {n} error{plural}\n"
    ));
    out
}

fn diagnostic(e: &WorldError, text: &str) -> Diagnostic<()> {
    let clamp = |r: &std::ops::Range<usize>| {
        let end = r.end.min(text.len());
        r.start.min(end)..end
    };
    let mut labels = vec![Label::primary((), clamp(&e.span))];
    labels.extend(
        e.labels
            .iter()
            .map(|(span, message)| Label::secondary((), clamp(span)).with_message(message)),
    );
    Diagnostic::error()
        .with_code(e.code)
        .with_message(&e.message)
        .with_labels(labels)
        .with_notes(e.help.iter().map(|h| format!("help: {h}")).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_broken_world_is_rendered_with_code_line_and_help() {
        let text = "[world]\nname = \"x\"\n[bounds]\nx = [0.0, 9.0]\ny = [0.0, 9.0]\n\
                    ceiling = 3.0\n[start]\nposition = [4.0, 4.0, 0.0]\n[vehicle]\nmax_sped = 1.0\n";
        let errors = world::parse(text).expect_err("a misspelt key");
        let out = render("w.toml", text, &errors);
        assert!(out.contains("error[TML09"), "{out}");
        assert!(out.contains("w.toml:10:1"), "{out}");
        assert!(out.contains("help: "), "{out}");
        assert!(
            out.ends_with("could not read the world `w.toml`: 1 error\n"),
            "{out}"
        );
    }

    #[test]
    fn a_span_past_the_end_is_clamped() {
        let e = WorldError::new("TML0900", "x", 50..90);
        let out = render("w.toml", "abc", &[e]);
        assert!(out.contains("TML0900"), "{out}");
    }
}
