//! An open document's text with its line index, and positions in the encoding the client
//! negotiated.
//!
//! The compiler speaks byte offsets; LSP speaks lines and columns counted in UTF-16 code units
//! (or UTF-8 bytes when the client offers it). The base's [`LineIndex`], the one the compiler renders
//! with, does the counting, in constant time on lines of any length. Positions from the client are
//! clamped as the protocol asks: a column past the end of its line means the end of the line, a
//! line past the end the end of the text.

use lsp_types::{Position, Range, TextDocumentContentChangeEvent};
use tml_compiler::Span;
use tml_diagnostics::{LineIndex, Unit};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    Utf8,
    Utf16,
}

impl Encoding {
    fn unit(self) -> Unit {
        match self {
            Encoding::Utf8 => Unit::Byte,
            Encoding::Utf16 => Unit::Utf16,
        }
    }
}

pub struct Text {
    index: LineIndex<'static>,
}

impl Text {
    pub fn new(text: String) -> Text {
        Text {
            index: LineIndex::owned(text).counting_bom(),
        }
    }

    pub fn as_str(&self) -> &str {
        self.index.text()
    }

    /// The byte offset of a client position.
    pub fn offset(&self, position: Position, encoding: Encoding) -> usize {
        let (line, column) = (position.line as usize, position.character as usize);
        self.index.offset(line, column, encoding.unit())
    }

    /// The client position of a byte offset (clamped to the text and down to a character).
    pub fn position(&self, offset: usize, encoding: Encoding) -> Position {
        let (line, column) = self.index.position(offset, encoding.unit());
        let saturate = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
        Position {
            line: saturate(line),
            character: saturate(column),
        }
    }

    pub fn range(&self, span: Span, encoding: Encoding) -> Range {
        Range {
            start: self.position(span.start as usize, encoding),
            end: self.position(span.end as usize, encoding),
        }
    }

    pub fn span(&self, range: Range, encoding: Encoding) -> Span {
        let start = self.offset(range.start, encoding);
        let end = self.offset(range.end, encoding);
        Span::new(start.min(end), end.max(start))
    }

    /// Applies the changes of one `didChange`, in order.
    pub fn apply(&mut self, changes: Vec<TextDocumentContentChangeEvent>, encoding: Encoding) {
        for change in changes {
            match change.range {
                None => *self = Text::new(change.text),
                Some(range) => {
                    let span = self.span(range, encoding);
                    let old = std::mem::replace(&mut self.index, LineIndex::owned(String::new()));
                    let mut text = old.into_text();
                    text.replace_range(span.range(), &change.text);
                    *self = Text::new(text);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pos(line: u32, character: u32) -> Position {
        Position { line, character }
    }

    #[test]
    fn utf16_columns_count_surrogate_pairs_as_two() {
        let text = Text::new("<a x=\"é🚁\"/>\nline two".to_string());
        let after_drone = "<a x=\"é🚁".len();
        assert_eq!(text.position(after_drone, Encoding::Utf16), pos(0, 9));
        assert_eq!(text.position(after_drone, Encoding::Utf8), pos(0, 12));
        assert_eq!(text.offset(pos(0, 9), Encoding::Utf16), after_drone);
        assert_eq!(
            text.offset(pos(1, 4), Encoding::Utf16),
            "<a x=\"é🚁\"/>\nline".len()
        );
    }

    #[test]
    fn positions_past_the_end_are_clamped() {
        let text = Text::new("ab\r\ncd".to_string());
        assert_eq!(text.offset(pos(0, 99), Encoding::Utf16), 2);
        assert_eq!(text.offset(pos(9, 0), Encoding::Utf16), 6);
        // Inside a surrogate pair: the start of the character.
        let text = Text::new("🚁x".to_string());
        assert_eq!(text.offset(pos(0, 1), Encoding::Utf16), 0);
        assert_eq!(text.position(2, Encoding::Utf16), pos(0, 0));
    }

    #[test]
    fn a_bom_the_client_sent_is_a_character_of_the_first_line() {
        let text = Text::new("\u{feff}<a/>".to_string());
        assert_eq!(text.position(3, Encoding::Utf16), pos(0, 1));
        assert_eq!(text.offset(pos(0, 0), Encoding::Utf16), 0);
        assert_eq!(
            text.offset(pos(0, 1), Encoding::Utf8),
            0,
            "inside the BOM's bytes"
        );
    }

    #[test]
    fn columns_far_along_a_long_line_count_every_character_before_them() {
        let line = "é🚁".repeat(100_000);
        let text = Text::new(format!("x\n{line}y"));
        let y = text.as_str().len() - 1;
        assert_eq!(text.position(y, Encoding::Utf16), pos(1, 300_000));
        assert_eq!(text.position(y, Encoding::Utf8), pos(1, 600_000));
        assert_eq!(text.offset(pos(1, 300_000), Encoding::Utf16), y);
        assert_eq!(
            text.offset(pos(1, 299_999), Encoding::Utf16),
            y - 4,
            "inside the last pair"
        );
    }

    #[test]
    fn incremental_changes_apply_in_order() {
        let mut text = Text::new("<mission>\n</mission>".to_string());
        let change = |l0, c0, l1, c1, s: &str| TextDocumentContentChangeEvent {
            range: Some(Range {
                start: pos(l0, c0),
                end: pos(l1, c1),
            }),
            range_length: None,
            text: s.to_string(),
        };
        text.apply(
            vec![
                change(1, 0, 1, 0, "  <task/>\n"),
                change(0, 1, 0, 8, "misión"),
            ],
            Encoding::Utf16,
        );
        assert_eq!(text.as_str(), "<misión>\n  <task/>\n</mission>");
        assert_eq!(
            text.position(text.as_str().len(), Encoding::Utf16),
            pos(2, 10)
        );
    }
}
