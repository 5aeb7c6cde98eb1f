//! Lines and columns of a text, from byte offsets and back.
//!
//! People and tools read 1-based lines and columns counted in characters; the language server
//! speaks 0-based ones counted in UTF-16 units or bytes, as the client negotiated. One index
//! answers all of them, in constant time on lines of any length: a binary search for the line,
//! then at most [`LineIndex::BLOCK`] bytes of counting, since the characters and UTF-16 units
//! before every block of the text are counted once, the first time a column is asked for further
//! than a block from its line's start. (`line-index`, rust-analyzer's crate, walks every wide
//! character of the line before the column instead: on a line of a megabyte of `é` that is a
//! megabyte per query.)

use std::borrow::Cow;
use std::ops::Range;
use std::sync::OnceLock;

/// What a column counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// UTF-8 bytes.
    Byte,
    /// Unicode characters (scalar values), as people and the JSON diagnostics count.
    Char,
    /// UTF-16 code units, as most language clients count.
    Utf16,
}

/// Line starts of a text, and its character and UTF-16 counts per block, made when first needed.
pub struct LineIndex<'a> {
    text: Cow<'a, str>,
    starts: Vec<usize>,
    /// The bytes of the file's BOM, which is no column of the first line (none when counted).
    bom: usize,
    /// `blocks[i]`: the counts in `text[..i * BLOCK]`.
    blocks: OnceLock<Vec<Counts>>,
}

/// Bytes, characters and UTF-16 units.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Counts {
    bytes: usize,
    chars: usize,
    utf16: usize,
}

impl Counts {
    fn of(self, unit: Unit) -> usize {
        match unit {
            Unit::Byte => self.bytes,
            Unit::Char => self.chars,
            Unit::Utf16 => self.utf16,
        }
    }

    fn add(self, other: Counts) -> Counts {
        Counts {
            bytes: self.bytes + other.bytes,
            chars: self.chars + other.chars,
            utf16: self.utf16 + other.utf16,
        }
    }
}

impl<'a> LineIndex<'a> {
    /// The stride, in bytes, of the counts kept.
    pub const BLOCK: usize = 256;

    pub fn new(text: &'a str) -> Self {
        Self::of(Cow::Borrowed(text))
    }

    /// An index that owns its text (the language server keeps one per open document).
    pub fn owned(text: String) -> LineIndex<'static> {
        LineIndex::of(Cow::Owned(text))
    }

    fn of(text: Cow<'a, str>) -> Self {
        let starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        let bom = match text.starts_with('\u{feff}') {
            true => '\u{feff}'.len_utf8(),
            false => 0,
        };
        LineIndex {
            text,
            starts,
            bom,
            blocks: OnceLock::new(),
        }
    }

    /// The same index with a leading BOM counted as a character of the first line, as the text's
    /// own: a language client counts every character of the text it sent.
    pub fn counting_bom(self) -> Self {
        LineIndex { bom: 0, ..self }
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    pub fn into_text(self) -> String {
        self.text.into_owned()
    }

    /// 1-based line and 1-based column counted in characters; the file's BOM is no character of
    /// its first line (an editor never shows it).
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let (line, column) = self.position(offset, Unit::Char);
        (line + 1, column + 1)
    }

    /// 0-based line and 0-based column in `unit` of `offset` (clamped to the text and moved back
    /// to a character boundary); the BOM is no column unless counted.
    pub fn position(&self, offset: usize, unit: Unit) -> (usize, usize) {
        let offset = self.floor(offset);
        let line = self.line_index(offset);
        let start = self.line_range(line).start.min(offset);
        let column = match unit {
            Unit::Byte => offset - start,
            Unit::Char | Unit::Utf16 if offset - start <= Self::BLOCK => {
                count(&self.text.as_bytes()[start..offset]).of(unit)
            }
            Unit::Char | Unit::Utf16 => self.before(offset).of(unit) - self.before(start).of(unit),
        };
        (line, column)
    }

    /// The byte offset of a 0-based line and column in `unit`, clamped as the language server
    /// protocol asks: a line past the last is the end of the text, a column past the end of its
    /// line (its `\r` and `\n` not in it) the end of the line, a column inside a character (such
    /// as between the halves of a surrogate pair) that character's start.
    pub fn offset(&self, line: usize, column: usize, unit: Unit) -> usize {
        if line >= self.line_count() {
            return self.text.len();
        }
        let range = self.line_range(line);
        let content = self.text[range.clone()].trim_end_matches('\r');
        let (start, end) = (range.start, range.start + content.len());
        let (mut at, mut counted, target) = match unit {
            Unit::Byte => return self.floor(start + column.min(end - start)),
            Unit::Char | Unit::Utf16 if end - start <= Self::BLOCK => (start, 0, column),
            Unit::Char | Unit::Utf16 => {
                let target = self.before(start).of(unit) + column;
                let blocks = self.blocks();
                // The last block boundary inside the line with no more than `target` before it.
                let first = start.div_ceil(Self::BLOCK);
                let last = end / Self::BLOCK;
                let found = first + blocks[first..=last].partition_point(|c| c.of(unit) <= target);
                match found.checked_sub(1).filter(|&b| b >= first) {
                    Some(b) => (b * Self::BLOCK, blocks[b].of(unit), target),
                    None => (start, self.before(start).of(unit), target),
                }
            }
        };
        // A block boundary may fall inside a character, whose start was counted before it.
        while !self.text.is_char_boundary(at) {
            at += 1;
        }
        for c in self.text[at..end].chars() {
            let width = match unit {
                Unit::Byte => c.len_utf8(),
                Unit::Char => 1,
                Unit::Utf16 => c.len_utf16(),
            };
            if counted + width > target {
                break;
            }
            counted += width;
            at += c.len_utf8();
        }
        at
    }

    /// The 0-based line holding `offset` (the last line past the end).
    pub fn line_index(&self, offset: usize) -> usize {
        self.starts.partition_point(|&s| s <= offset) - 1
    }

    /// The number of lines (one more than the newlines).
    pub fn line_count(&self) -> usize {
        self.starts.len()
    }

    /// The bytes of a 0-based line, without its `\n` (nor, for the first, the file's BOM unless
    /// counted).
    pub fn line_range(&self, line: usize) -> Range<usize> {
        let start = match line {
            0 => self.bom,
            _ => self.starts[line],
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

    fn blocks(&self) -> &[Counts] {
        self.blocks.get_or_init(|| {
            let mut blocks = Vec::with_capacity(self.text.len() / Self::BLOCK + 2);
            let mut total = Counts::default();
            blocks.push(total);
            for block in self.text.as_bytes().chunks(Self::BLOCK) {
                total = total.add(count(block));
                blocks.push(total);
            }
            blocks
        })
    }

    /// The counts in `text[..offset]`.
    fn before(&self, offset: usize) -> Counts {
        let block = offset / Self::BLOCK;
        self.blocks()[block].add(count(&self.text.as_bytes()[block * Self::BLOCK..offset]))
    }
}

/// The characters starting in `bytes` (those that are not UTF-8 continuation bytes) and their
/// UTF-16 units (one more for each four-byte character), counted in chunks small enough for
/// byte-sized counters, which the compiler turns into vector code.
fn count(bytes: &[u8]) -> Counts {
    let mut counts = Counts {
        bytes: bytes.len(),
        ..Counts::default()
    };
    for chunk in bytes.chunks(255) {
        let (starts, wide) = chunk.iter().fold((0u8, 0u8), |(n, w), &b| {
            (n + u8::from((b as i8) >= -0x40), w + u8::from(b >= 0xf0))
        });
        counts.chars += usize::from(starts);
        counts.utf16 += usize::from(starts) + usize::from(wide);
    }
    counts
}

#[cfg(test)]
mod tests {
    use super::{LineIndex, Unit};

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
        assert_eq!(index.offset(0, 0, Unit::Utf16), 3);
        let counted = LineIndex::new(&text).counting_bom();
        assert_eq!(counted.line_col(3), (1, 2));
        assert_eq!(counted.position(5, Unit::Utf16), (0, 2));
        assert_eq!(counted.offset(0, 0, Unit::Utf16), 0);
        assert_eq!(counted.line_range(0).start, 0);
        let inside = "a\u{feff}b";
        assert_eq!(
            LineIndex::new(inside).line_col(4),
            (1, 3),
            "a BOM inside counts"
        );
    }

    /// Every column of every unit, on short and long lines of one-, two-, three- and four-byte
    /// characters, both ways, against counting from the line's start.
    #[test]
    fn positions_and_offsets_agree_with_counting() {
        let long: String = ['a', 'é', '€', '🚁'].iter().cycle().take(700).collect();
        let text = format!("ab\r\n{long}\r\n🚁x\n\n{long}");
        let index = LineIndex::owned(text.clone());
        let units = [Unit::Byte, Unit::Char, Unit::Utf16];
        let measure = |s: &str, unit| match unit {
            Unit::Byte => s.len(),
            Unit::Char => s.chars().count(),
            Unit::Utf16 => s.encode_utf16().count(),
        };
        for offset in (0..=text.len()).filter(|&o| text.is_char_boundary(o)) {
            let before = &text[..offset];
            let line = before.matches('\n').count();
            let start = before.rfind('\n').map_or(0, |i| i + 1);
            for unit in units {
                let column = measure(&text[start..offset], unit);
                assert_eq!(
                    index.position(offset, unit),
                    (line, column),
                    "{offset} {unit:?}"
                );
                if !text[offset..].starts_with('\n') {
                    assert_eq!(
                        index.offset(line, column, unit),
                        offset,
                        "{offset} {unit:?}"
                    );
                }
            }
        }
        let ends: Vec<usize> = text.match_indices('\n').map(|(i, _)| i).collect();
        for unit in units {
            // Past the end of a line: before its `\r\n`; past the last line: the end.
            assert_eq!(index.offset(0, 99, unit), 2);
            assert_eq!(index.offset(1, 1 << 20, unit), ends[1] - 1);
            assert_eq!(index.offset(4, 1 << 20, unit), text.len());
            assert_eq!(index.offset(9, 0, unit), text.len());
        }
        // Inside a character: its start.
        let drone = ends[1] + 1;
        assert_eq!(index.offset(2, 1, Unit::Utf16), drone);
        assert_eq!(index.offset(2, 3, Unit::Byte), drone);
        let in_long = text.find(&long).unwrap() + long.find('🚁').unwrap();
        let (line, column) = index.position(in_long, Unit::Utf16);
        assert_eq!(index.offset(line, column + 1, Unit::Utf16), in_long);
        assert_eq!(index.into_text(), text);
    }
}
