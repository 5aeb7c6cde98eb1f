//! Rendering diagnostics: for people through codespan-reporting, for tools as JSON lines.
//!
//! The human rendering fits a width: long source lines are cut around the labels (`excerpt`,
//! `window`), quoted text in messages is shortened (`shorten`), and so are the lines of a
//! suggestion's preview (`preview`). The JSON rendering keeps every position and text exact.

mod excerpt;
mod human;
mod json;
mod preview;
mod shorten;
mod window;

pub use human::{render_human, render_human_with, write_human, write_human_with};
pub use json::{json_line, json_message, to_json};

/// A source file as the renderers see it.
pub struct SourceFile<'a> {
    pub name: &'a str,
    pub text: &'a str,
}

/// How the human rendering is laid out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HumanOptions {
    /// The columns a source line, with its gutter, is cut to: the terminal's width when the
    /// output is one, else [`HumanOptions::DEFAULT_WIDTH`]. A line is never cut below 16
    /// columns of source, nor so far that a label's start and end are hidden.
    pub width: usize,
}

impl HumanOptions {
    /// rustc's width when its output is not a terminal.
    pub const DEFAULT_WIDTH: usize = 140;
}

impl Default for HumanOptions {
    fn default() -> Self {
        HumanOptions {
            width: Self::DEFAULT_WIDTH,
        }
    }
}
