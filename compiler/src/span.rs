//! Byte spans into one source file.
//!
//! As in naga, a span is a pair of byte offsets and `0..0` means "unknown". Lines and columns are
//! computed only when a diagnostic is rendered, so the front end never pays for them.

use std::ops::Range;
use std::sync::OnceLock;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Span {
    pub start: u32,
    pub end: u32,
}

impl Span {
    pub const UNKNOWN: Span = Span { start: 0, end: 0 };

    pub fn new(start: usize, end: usize) -> Span {
        let clamp = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
        Span {
            start: clamp(start),
            end: clamp(end.max(start)),
        }
    }

    pub fn range(self) -> Range<usize> {
        self.start as usize..self.end as usize
    }

    pub fn len(self) -> usize {
        (self.end - self.start) as usize
    }

    pub fn is_empty(self) -> bool {
        self.start == self.end
    }

    /// The smallest span covering both.
    pub fn to(self, other: Span) -> Span {
        Span {
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }

    /// An empty span at this span's end, where an insertion goes.
    pub fn end_point(self) -> Span {
        Span {
            start: self.end,
            end: self.end,
        }
    }
}

/// Line starts of a text, for turning byte offsets into 1-based lines and character columns.
///
/// Every query costs a binary search plus at most [`LineIndex::BLOCK`] bytes of counting, however
/// long the line: the first column asked for further than that from its line's start counts the
/// characters before every block of the text once, so that a column on a line of a megabyte is
/// found as fast as on a short one.
pub struct LineIndex<'a> {
    text: &'a str,
    starts: Vec<usize>,
    /// `chars[i]`: the characters in `text[..i * BLOCK]`.
    chars: OnceLock<Vec<usize>>,
}

impl<'a> LineIndex<'a> {
    /// The stride, in bytes, of the character counts kept.
    pub const BLOCK: usize = 256;

    pub fn new(text: &'a str) -> Self {
        let starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        LineIndex {
            text,
            starts,
            chars: OnceLock::new(),
        }
    }

    /// 1-based line and 1-based column counted in characters; the file's BOM is no character of
    /// its first line (an editor never shows it).
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = self.floor(offset);
        let line = self.line_index(offset);
        let start = self.line_range(line).start.min(offset);
        let column = if offset - start <= Self::BLOCK {
            count_chars(&self.text.as_bytes()[start..offset])
        } else {
            self.chars_before(offset) - self.chars_before(start)
        };
        (line + 1, column + 1)
    }

    /// The 0-based line holding `offset` (the last line past the end).
    pub fn line_index(&self, offset: usize) -> usize {
        self.starts.partition_point(|&s| s <= offset) - 1
    }

    /// The number of lines (one more than the newlines).
    pub fn line_count(&self) -> usize {
        self.starts.len()
    }

    /// The bytes of a 0-based line, without its `\n` (nor, for the first, the file's BOM).
    pub fn line_range(&self, line: usize) -> Range<usize> {
        let start = match line == 0 && self.text.starts_with('\u{feff}') {
            true => '\u{feff}'.len_utf8(),
            false => self.starts[line],
        };
        let end = self
            .starts
            .get(line + 1)
            .map_or(self.text.len(), |next| next - 1);
        start..end
    }

    /// `offset` clamped to the text and moved back to a character boundary.
    pub fn floor(&self, offset: usize) -> usize {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        offset
    }

    fn chars_before(&self, offset: usize) -> usize {
        let chars = self.chars.get_or_init(|| {
            let mut chars = Vec::with_capacity(self.text.len() / Self::BLOCK + 1);
            let mut count = 0;
            chars.push(0);
            for block in self.text.as_bytes().chunks(Self::BLOCK) {
                count += count_chars(block);
                chars.push(count);
            }
            chars
        });
        let block = offset / Self::BLOCK;
        chars[block] + count_chars(&self.text.as_bytes()[block * Self::BLOCK..offset])
    }
}

/// The characters starting in `bytes` (those that are not UTF-8 continuation bytes), counted in
/// chunks small enough for a byte-sized counter, which the compiler turns into vector code.
fn count_chars(bytes: &[u8]) -> usize {
    bytes
        .chunks(255)
        .map(|chunk| {
            let starts = chunk
                .iter()
                .fold(0u8, |n, &b| n + u8::from((b as i8) >= -0x40));
            usize::from(starts)
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::LineIndex;

    #[test]
    fn columns_count_characters_across_blocks() {
        let text = "é".repeat(1000) + "x\n" + &"ab".repeat(300) + "\u{1F30F}z";
        let index = LineIndex::new(&text);
        for offset in (0..=text.len()).filter(|&o| text.is_char_boundary(o)) {
            let before = &text[..offset];
            let expected_line = before.matches('\n').count() + 1;
            let start = before.rfind('\n').map_or(0, |i| i + 1);
            let expected = (expected_line, text[start..offset].chars().count() + 1);
            assert_eq!(index.line_col(offset), expected, "at {offset}");
        }
        assert_eq!(index.line_col(1), (1, 1), "inside a character: its start");
        assert_eq!(index.line_col(usize::MAX), index.line_col(text.len()));
        assert_eq!(index.line_count(), 2);
        assert_eq!(index.line_range(0), 0..2001);
        assert_eq!(index.line_range(1), 2002..text.len());
    }

    #[test]
    fn the_files_bom_is_no_column_of_its_first_line() {
        let text = "\u{feff}".to_string() + &"é".repeat(600) + "x\ny";
        let index = LineIndex::new(&text);
        assert_eq!(index.line_col(0), (1, 1));
        assert_eq!(index.line_col(3), (1, 1));
        assert_eq!(index.line_col(5), (1, 2));
        assert_eq!(index.line_col(3 + 1200), (1, 601), "past a block");
        assert_eq!(index.line_col(text.len()), (2, 2));
        assert_eq!(index.line_range(0).start, 3);
        let inside = "a\u{feff}b";
        assert_eq!(
            LineIndex::new(inside).line_col(4),
            (1, 3),
            "a BOM inside counts"
        );
    }
}
