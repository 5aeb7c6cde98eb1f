//! The world `--sim` flies in: the file given with `--world`, or the embedded default. A broken
//! file is reported like a broken mission (codespan-reporting's format: the code, the line and
//! column, the labels and the help), so users fix both the same way.

use crate::common::read_text;
use codespan_reporting::term::termcolor::NoColor;
use tml_compiler::feasibility;
use tml_compiler::render::{self, SourceFile};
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
    let text = read_text(path, MAX_BYTES, "world").map_err(Refusal::Unreadable)?;
    world::parse(&text).map_err(|errors| Refusal::Broken(render(path, &text, &errors)))
}

/// The diagnostics as text, as `tmlc` renders a mission's, then a line counting them.
pub fn render(name: &str, text: &str, errors: &[WorldError]) -> String {
    let mut out = NoColor::new(Vec::new());
    let file = SourceFile { name, text };
    let diagnostics = feasibility::world::diagnostics(errors);
    if let Err(e) = render::write_human(&mut out, &file, &diagnostics) {
        return format!("error: could not render the world's errors: {e}\n");
    }
    let mut out = String::from_utf8_lossy(&out.into_inner()).into_owned();
    let n = errors.len();
    let plural = if n == 1 { "" } else { "s" };
    out.push_str(&format!(
        "error: could not read the world `{name}`: {n} error{plural}\n"
    ));
    out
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
