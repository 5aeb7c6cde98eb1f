//! The world `--sim` flies in: the file given with `--world`, or the embedded default. A broken
//! file is reported like a broken mission (codespan-reporting's format: the code, the line and
//! column, the labels and the help, then `tmlc --explain`'s line), so users fix both the same way.

use crate::common::read_text;
use crate::common::report::{Level, Reporter};
use tml_compiler::feasibility;
use tml_compiler::render::SourceFile;
use tml_vehicle::world::{self, MAX_BYTES, World, WorldError};

/// Why the world could not be had.
pub enum Refusal {
    /// The file cannot be read.
    Unreadable(String),
    /// It was read and is broken.
    Broken {
        text: String,
        errors: Vec<WorldError>,
    },
}

/// Reads the world of `path`, or the default world when there is none.
pub fn load(path: Option<&str>) -> Result<World, Refusal> {
    let Some(path) = path else {
        return Ok(world::default_world());
    };
    let text = read_text(path, MAX_BYTES, "world").map_err(Refusal::Unreadable)?;
    match world::parse(&text) {
        Ok(w) => Ok(w),
        Err(errors) => Err(Refusal::Broken { text, errors }),
    }
}

/// Writes the diagnostics of the broken world `name`, as `tmlc` writes a mission's, then a line
/// counting them.
pub fn report(reporter: &mut Reporter, name: &str, text: &str, errors: &[WorldError]) {
    let file = SourceFile { name, text };
    reporter.diagnostics(&file, &feasibility::world::diagnostics(errors));
    let n = errors.len();
    let plural = if n == 1 { "" } else { "s" };
    reporter.message(
        Level::Error,
        &format!("could not read the world `{name}`: {n} error{plural}"),
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use tml_compiler::render::render_human;

    #[test]
    fn a_broken_world_has_its_code_line_and_help() {
        let text = "[world]\nname = \"x\"\n[bounds]\nx = [0.0, 9.0]\ny = [0.0, 9.0]\n\
                    ceiling = 3.0\n[start]\nposition = [4.0, 4.0, 0.0]\n[vehicle]\nmax_sped = 1.0\n";
        let errors = world::parse(text).expect_err("a misspelt key");
        let file = SourceFile {
            name: "w.toml",
            text,
        };
        let out = render_human(&file, &feasibility::world::diagnostics(&errors));
        assert!(out.contains("error[TML09"), "{out}");
        assert!(out.contains("w.toml:10:1"), "{out}");
        assert!(out.contains("help: "), "{out}");
    }

    #[test]
    fn a_span_past_the_end_is_clamped() {
        let e = WorldError::new("TML0900", "x", 50..90);
        let file = SourceFile {
            name: "w.toml",
            text: "abc",
        };
        let out = render_human(&file, &feasibility::world::diagnostics(&[e]));
        assert!(out.contains("TML0900"), "{out}");
    }
}
