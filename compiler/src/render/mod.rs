//! Rendering diagnostics: for people through codespan-reporting, for tools as JSON lines.

mod human;
mod json;

pub use human::{render_human, write_human};
pub use json::{json_line, to_json};

/// A source file as the renderers see it.
pub struct SourceFile<'a> {
    pub name: &'a str,
    pub text: &'a str,
}
