//! A broken world file's diagnostics, shaped like the compiler's so that the binaries render
//! both alike: a code, a message, the byte range it is about, secondary labels and a fix.

use std::ops::Range;

/// The world file codes, `TML0900` on.
pub mod codes {
    /// The text is not TOML (or is too large to read).
    pub const SYNTAX: &str = "TML0900";
    /// A key or section the world format does not have.
    pub const UNKNOWN_KEY: &str = "TML0901";
    /// A value of the wrong kind: a string for a number, a point with three coordinates for two.
    pub const WRONG_TYPE: &str = "TML0902";
    /// A required key or section is missing.
    pub const MISSING_KEY: &str = "TML0903";
    /// A number outside what it may be: a negative size, a field of view of 200 degrees.
    pub const OUT_OF_RANGE: &str = "TML0904";
    /// Parts that do not fit together: the start inside an obstacle, a marker id used twice.
    pub const GEOMETRY: &str = "TML0905";
    /// A word outside its vocabulary: a frame colour, a fault kind.
    pub const UNKNOWN_WORD: &str = "TML0906";

    pub const ALL: [&str; 7] = [
        SYNTAX,
        UNKNOWN_KEY,
        WRONG_TYPE,
        MISSING_KEY,
        OUT_OF_RANGE,
        GEOMETRY,
        UNKNOWN_WORD,
    ];
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{code}: {message}")]
pub struct WorldError {
    pub code: &'static str,
    pub message: String,
    /// The primary span: a byte range in the world file's text.
    pub span: Range<usize>,
    /// Secondary spans, each with what it shows.
    pub labels: Vec<(Range<usize>, String)>,
    pub help: Option<String>,
}

impl WorldError {
    pub fn new(code: &'static str, message: impl Into<String>, span: Range<usize>) -> Self {
        WorldError {
            code,
            message: message.into(),
            span,
            labels: Vec::new(),
            help: None,
        }
    }

    pub fn with_label(mut self, span: Range<usize>, text: impl Into<String>) -> Self {
        self.labels.push((span, text.into()));
        self
    }

    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// The 1-based line and column (in characters) where the primary span starts.
    pub fn line_col(&self, text: &str) -> (u32, u32) {
        let (line, column) = tml_diagnostics::LineIndex::new(text).line_col(self.span.start);
        (saturate(line), saturate(column))
    }
}

fn saturate(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_characters_from_one() {
        let text = "a = 1\nbé = [2, 3]\n";
        let at = text.find('[').unwrap();
        let e = WorldError::new(codes::WRONG_TYPE, "x", at..at + 1);
        assert_eq!(e.line_col(text), (2, 6));
        assert_eq!(
            WorldError::new(codes::SYNTAX, "x", 0..0).line_col(text),
            (1, 1)
        );
        let past = WorldError::new(codes::SYNTAX, "x", 999..999);
        assert_eq!(past.line_col(text), (3, 1));
    }

    #[test]
    fn codes_are_distinct_and_in_the_world_range() {
        let mut all = codes::ALL.to_vec();
        all.sort();
        all.dedup();
        assert_eq!(all.len(), codes::ALL.len());
        assert!(all.iter().all(|c| c.starts_with("TML09")));
    }
}
