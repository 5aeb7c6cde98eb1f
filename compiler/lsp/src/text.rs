//! An open document's text with its line index, and positions in the encoding the client
//! negotiated.
//!
//! The compiler speaks byte offsets; LSP speaks lines and columns counted in UTF-16 code units
//! (or UTF-8 bytes when the client offers it). `line-index`, rust-analyzer's crate for this, does
//! the counting. Positions from the client are clamped as the protocol asks: a column past the
//! end of its line means the end of the line, a line past the end the end of the text.

use line_index::{LineCol, LineIndex, TextSize, WideEncoding, WideLineCol};
use lsp_types::{Position, Range, TextDocumentContentChangeEvent};
use tml_compiler::Span;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    Utf8,
    Utf16,
}

pub struct Text {
    text: String,
    index: LineIndex,
}

impl Text {
    pub fn new(text: String) -> Text {
        let index = LineIndex::new(&text);
        Text { text, index }
    }

    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The byte offset of a client position.
    pub fn offset(&self, position: Position, encoding: Encoding) -> usize {
        let Some(line) = self.index.line(position.line) else {
            return self.text.len();
        };
        let line_start = usize::from(line.start());
        let content = self.text[line_start..usize::from(line.end())].trim_end_matches(['\n', '\r']);
        let col = match encoding {
            Encoding::Utf8 => position.character,
            Encoding::Utf16 => {
                let wide = WideLineCol {
                    line: position.line,
                    col: position.character,
                };
                match self.index.to_utf8(WideEncoding::Utf16, wide) {
                    Some(lc) => lc.col,
                    None => u32::MAX,
                }
            }
        };
        let mut col = (col as usize).min(content.len());
        while !content.is_char_boundary(col) {
            col -= 1;
        }
        line_start + col
    }

    /// The client position of a byte offset (clamped to the text and down to a character).
    pub fn position(&self, offset: usize, encoding: Encoding) -> Position {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let LineCol { line, col } = self.index.line_col(TextSize::from(offset as u32));
        let character = match encoding {
            Encoding::Utf8 => col,
            Encoding::Utf16 => self
                .index
                .to_wide(WideEncoding::Utf16, LineCol { line, col })
                .map_or(col, |w| w.col),
        };
        Position { line, character }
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
                    let mut text = std::mem::take(&mut self.text);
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
