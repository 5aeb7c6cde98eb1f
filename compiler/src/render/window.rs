//! Cutting a long line down to the columns around the places a diagnostic points at.
//!
//! A mission may be one line of a megabyte. Printing that line whole under every diagnostic makes
//! the output as large as the input times the diagnostics, and quadratic to produce; rustc instead
//! shows a window of the line around the span, with `…` where text was cut. Here a line keeps
//! every place it is asked to show (each label's span, or its head and tail when the span itself
//! is too long), as many of the gaps between them as fit, then context on every side. The work is
//! bounded by the width and the number of places, never by the line: nothing reads more of the
//! line than a few widths around each place.

use std::ops::Range;
use unicode_width::UnicodeWidthChar;

/// What stands where text was cut.
pub const ELLIPSIS: char = '…';

/// The tab stops of the human rendering (codespan-reporting's default).
pub const TAB_WIDTH: usize = 4;

/// The fewest columns a line is ever cut to, however narrow the width asked for.
pub const MIN_COLUMNS: usize = 16;

/// The columns a character may take: a tab as wide as a tab stop, and every character at least
/// one, so that a window of `n` columns holds at most `n` characters.
pub fn columns(c: char) -> usize {
    match c {
        '\t' => TAB_WIDTH,
        c => shown(c).unwrap_or(c).width().unwrap_or(1).max(1),
    }
}

/// The character shown instead of `c`, when `c` would corrupt a terminal or not be seen: control
/// characters as their control pictures; bidirectional overrides (which reorder what a reader
/// sees) and invisible characters of no width (U+200B, U+200E, U+200F, U+2060..U+2064, U+FEFF
/// inside a file), under which a caret would have no column, as `�`.
pub fn shown(c: char) -> Option<char> {
    match c {
        '\t' | '\n' => None,
        '\0'..='\x1f' => char::from_u32(0x2400 + c as u32),
        '\x7f' => Some('\u{2421}'),
        '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' => Some('\u{fffd}'),
        '\u{200b}' | '\u{200e}' | '\u{200f}' | '\u{2060}'..='\u{2064}' | '\u{feff}' => {
            Some('\u{fffd}')
        }
        _ => None,
    }
}

/// Whether no character of `text` is shown as another, looked for byte by byte: the characters
/// [`shown`] replaces are C0 controls, DEL, the overrides `E2 80 AA..=AE`, `E2 81 A6..=A9` and
/// the invisible `E2 80 8B`, `E2 80 8E..=8F`, `E2 81 A0..=A4`, `EF BB BF`.
pub fn shown_as_is(text: &str) -> bool {
    let bytes = text.as_bytes();
    // Printable ASCII, tabs and newlines: one pass with no branch, which vectorizes.
    let unusual = |b: u8| u8::from(!((b' '..=b'~').contains(&b) || b == b'\t' || b == b'\n'));
    if bytes.iter().fold(0, |any, &b| any | unusual(b)) == 0 {
        return true;
    }
    bytes.iter().enumerate().all(|(i, &b)| match b {
        b'\t' | b'\n' => true,
        0..0x20 | 0x7f => false,
        0xe2 => !matches!(
            (bytes.get(i + 1), bytes.get(i + 2)),
            (Some(0x80), Some(0xaa..=0xae | 0x8b | 0x8e | 0x8f))
                | (Some(0x81), Some(0xa6..=0xa9 | 0xa0..=0xa4))
        ),
        0xef => !matches!(
            (bytes.get(i + 1), bytes.get(i + 2)),
            (Some(0xbb), Some(0xbf))
        ),
        _ => true,
    })
}

/// The bytes `text` takes once shown.
fn shown_len(text: &str) -> usize {
    text.chars().map(|c| shown(c).unwrap_or(c).len_utf8()).sum()
}

/// `text` with its tabs as spaces to the next tab stop, as codespan-reporting prints source lines.
pub fn expand_tabs(text: String) -> String {
    if !text.contains('\t') {
        return text;
    }
    let mut out = String::with_capacity(text.len());
    let mut column = 0;
    for c in text.chars() {
        if c == '\t' {
            let stop = TAB_WIDTH - column % TAB_WIDTH;
            out.extend(std::iter::repeat_n(' ', stop));
            column += stop;
        } else {
            out.push(c);
            column += c.width().unwrap_or(0);
        }
    }
    out
}

/// The end of the longest run of `line[from..to]` that fits in `budget` columns, and its columns.
pub fn forward(line: &str, from: usize, to: usize, budget: usize) -> (usize, usize) {
    let bytes = line.as_bytes();
    let (mut at, mut spent) = (from, 0);
    while at < to {
        let (cost, len) = match bytes[at] {
            b' '..=b'~' => (1, 1),
            _ => line[at..]
                .chars()
                .next()
                .map_or((1, 1), |c| (columns(c), c.len_utf8())),
        };
        if spent + cost > budget {
            break;
        }
        spent += cost;
        at += len;
    }
    (at, spent)
}

/// The start of the longest run of `line[from..to]` ending at `to` that fits in `budget` columns,
/// and its columns.
pub fn backward(line: &str, from: usize, to: usize, budget: usize) -> (usize, usize) {
    let bytes = line.as_bytes();
    let (mut at, mut spent) = (to, 0);
    while at > from {
        let (cost, len) = match bytes[at - 1] {
            b' '..=b'~' => (1, 1),
            _ => line[..at]
                .chars()
                .next_back()
                .map_or((1, 1), |c| (columns(c), c.len_utf8())),
        };
        if spent + cost > budget {
            break;
        }
        spent += cost;
        at -= len;
    }
    (at, spent)
}

/// `offset` clamped to `line` and moved back to a character boundary.
fn floor(line: &str, offset: usize) -> usize {
    let mut offset = offset.min(line.len());
    while !line.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

/// The parts of a line that are shown, in order; `…` stands before the first if it does not
/// start the line, between any two, and after the last if it does not end the line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Window {
    pub pieces: Vec<Range<usize>>,
}

/// Chooses what of `line` to show in `budget` columns (at least [`MIN_COLUMNS`]) so that every
/// range of `marks` is visible: whole when it fits in its share of the budget, else its first and
/// last columns, with `…` between them. An empty mark shows the character after it, where its
/// caret stands. A line that fits is shown whole; an unmarked line from its start.
pub fn window(line: &str, marks: &[Range<usize>], budget: usize) -> Window {
    let len = line.len();
    let budget = budget.max(MIN_COLUMNS);
    // No character takes more than four columns, nor less than a byte.
    if 4 * len <= budget || forward(line, 0, len, budget).0 == len {
        return Window {
            pieces: std::iter::once(0..len).collect(),
        };
    }
    let mut marks: Vec<Range<usize>> = marks
        .iter()
        .map(|m| {
            let start = floor(line, m.start);
            let end = floor(line, m.end).max(start);
            if start == end && start < len {
                let next = line[start..].chars().next().map_or(0, char::len_utf8);
                start..start + next
            } else {
                start..end
            }
        })
        .collect();
    if marks.is_empty() {
        marks.push(0..0);
    }
    marks.sort_by_key(|m| (m.start, m.end));

    // What must show: each mark, or its head and tail.
    let cap = (budget * 3 / 4 / marks.len()).max(MIN_COLUMNS / 2);
    let mut keep: Vec<Range<usize>> = Vec::with_capacity(marks.len() * 2);
    for m in &marks {
        if forward(line, m.start, m.end, cap).0 == m.end {
            keep.push(m.clone());
        } else {
            let head = forward(line, m.start, m.end, cap / 2).0;
            let tail = backward(line, head, m.end, cap / 2).0;
            keep.push(m.start..head);
            keep.push(tail..m.end);
        }
    }
    keep.sort_by_key(|r| (r.start, r.end));
    let mut pieces = merge(keep);

    let cost = |r: &Range<usize>| forward(line, r.start, r.end, usize::MAX).1;
    let required: usize = pieces.iter().map(cost).sum::<usize>() + pieces.len() + 1;
    let mut remaining = budget.saturating_sub(required);

    // Join the pieces whose gaps cost least, while the budget allows.
    let mut gaps: Vec<(usize, usize)> = pieces
        .windows(2)
        .enumerate()
        .filter_map(|(i, w)| {
            let (end, spent) = forward(line, w[0].end, w[1].start, remaining + 1);
            (end == w[1].start).then_some((spent, i))
        })
        .collect();
    gaps.sort();
    let mut joined = vec![false; pieces.len()];
    for (spent, i) in gaps {
        // A joined gap no longer needs its `…`.
        if spent <= remaining + 1 {
            remaining = (remaining + 1) - spent;
            joined[i] = true;
        }
    }
    let mut rejoined: Vec<Range<usize>> = Vec::with_capacity(pieces.len());
    for (i, piece) in pieces.drain(..).enumerate() {
        match rejoined.last_mut() {
            Some(last) if i > 0 && joined[i - 1] => last.end = piece.end,
            _ => rejoined.push(piece),
        }
    }
    let mut pieces = rejoined;

    // Context: the line's start if it is close, then equal shares on every side of every piece.
    let first = pieces[0].start;
    let (to_start, before) = backward(line, 0, first, remaining);
    if to_start == 0 && before <= remaining * 3 / 4 {
        pieces[0].start = 0;
        remaining = remaining - before + 1;
    }
    let sides = 2 * pieces.len();
    let available: Vec<usize> = (0..sides)
        .map(|side| {
            let piece = &pieces[side / 2];
            if side % 2 == 0 {
                let from = if side == 0 {
                    0
                } else {
                    pieces[side / 2 - 1].end
                };
                backward(line, from, piece.start, remaining).1
            } else {
                let to = pieces.get(side / 2 + 1).map_or(len, |next| next.start);
                forward(line, piece.end, to, remaining).1
            }
        })
        .collect();
    let given = share(&available, remaining);
    for side in (0..sides).rev() {
        let i = side / 2;
        if side % 2 == 0 {
            let from = if i == 0 { 0 } else { pieces[i - 1].end };
            pieces[i].start = backward(line, from, pieces[i].start, given[side]).0;
        } else {
            let to = pieces.get(i + 1).map_or(len, |next| next.start);
            pieces[i].end = forward(line, pieces[i].end, to, given[side]).0;
        }
    }
    Window {
        pieces: merge(pieces),
    }
}

/// Sorted ranges with the overlapping and touching ones joined.
fn merge(sorted: Vec<Range<usize>>) -> Vec<Range<usize>> {
    let mut out: Vec<Range<usize>> = Vec::with_capacity(sorted.len());
    for r in sorted {
        match out.last_mut() {
            Some(last) if r.start <= last.end => last.end = last.end.max(r.end),
            _ => out.push(r),
        }
    }
    out
}

/// `total` split as evenly as `available` allows, what one side cannot take going to the others.
fn share(available: &[usize], total: usize) -> Vec<usize> {
    let mut given = vec![0; available.len()];
    let mut left = total;
    let mut open: Vec<usize> = (0..available.len()).filter(|&i| available[i] > 0).collect();
    while left > 0 && !open.is_empty() {
        let each = (left / open.len()).max(1);
        open.retain(|&i| {
            let take = each.min(available[i] - given[i]).min(left);
            given[i] += take;
            left -= take;
            given[i] < available[i]
        });
    }
    given
}

/// A window written out: the text shown, and where each shown byte of the line went.
pub struct Shown {
    pub text: String,
    /// Each piece: its range in the line and where it starts in `text`.
    map: Vec<(Range<usize>, usize)>,
    /// Whether every character is shown as itself, so that offsets within a piece are kept.
    as_is: bool,
}

impl Shown {
    pub fn new(line: &str, window: &Window) -> Shown {
        let mut text = String::new();
        let mut map = Vec::with_capacity(window.pieces.len());
        let mut as_is = true;
        for (i, piece) in window.pieces.iter().enumerate() {
            if i > 0 || piece.start > 0 {
                text.push(ELLIPSIS);
            }
            map.push((piece.clone(), text.len()));
            let part = &line[piece.clone()];
            if shown_as_is(part) {
                text.push_str(part);
            } else {
                as_is = false;
                text.extend(part.chars().map(|c| shown(c).unwrap_or(c)));
            }
        }
        if window.pieces.last().is_some_and(|p| p.end < line.len()) {
            text.push(ELLIPSIS);
        }
        Shown { text, map, as_is }
    }

    /// Where `offset` of the line stands in the text shown; an offset that was cut goes to the
    /// nearest shown place before it.
    pub fn offset(&self, line: &str, offset: usize) -> usize {
        let offset = floor(line, offset);
        let i = self.map.partition_point(|(r, _)| r.start <= offset);
        match i.checked_sub(1).map(|i| &self.map[i]) {
            None => 0,
            Some((r, at)) if self.as_is => at + offset.min(r.end) - r.start,
            Some((r, at)) => at + shown_len(&line[r.start..offset.min(r.end)]),
        }
    }
}

#[cfg(test)]
// A list of one range is what these tests mean.
#[allow(clippy::single_range_in_vec_init)]
mod tests {
    use super::*;

    fn show(line: &str, marks: &[Range<usize>], budget: usize) -> String {
        Shown::new(line, &window(line, marks, budget)).text
    }

    fn width(text: &str) -> usize {
        text.chars().map(columns).sum()
    }

    #[test]
    fn a_line_that_fits_is_whole() {
        assert_eq!(
            show("<task name=\"x\"/>", &[6..10], 40),
            "<task name=\"x\"/>"
        );
        assert_eq!(show("", &[0..0], 40), "");
    }

    #[test]
    fn a_long_line_is_cut_around_its_mark() {
        let line = "a".repeat(500) + "MARK" + &"b".repeat(500);
        let shown = show(&line, &[500..504], 60);
        assert!(shown.starts_with('…') && shown.ends_with('…'), "{shown}");
        assert!(shown.contains("aMARKb"), "{shown}");
        assert!(width(&shown) <= 60, "{shown}");
    }

    #[test]
    fn near_the_start_the_line_shows_from_its_start() {
        let line = "ab MARK ".to_string() + &"c".repeat(500);
        let shown = show(&line, &[3..7], 60);
        assert!(shown.starts_with("ab MARK"), "{shown}");
        assert!(shown.ends_with('…'));
    }

    #[test]
    fn at_the_end_an_empty_mark_is_kept() {
        let line = "x".repeat(1000);
        let w = window(&line, &[1000..1000], 40);
        assert_eq!(w.pieces.last().unwrap().end, 1000);
        assert!(show(&line, &[1000..1000], 40).starts_with('…'));
    }

    #[test]
    fn marks_far_apart_each_show() {
        let line = "A".to_string() + &"x".repeat(10_000) + "B" + &"y".repeat(10_000) + "C";
        let marks = [0..1, 10_001..10_002, 20_002..20_003];
        let shown = show(&line, &marks, 60);
        assert_eq!(shown.matches(['A', 'B', 'C']).count(), 3, "{shown}");
        assert!(width(&shown) <= 60, "{shown}");
    }

    #[test]
    fn a_mark_too_long_shows_its_ends() {
        let line = "<".to_string() + &"z".repeat(100_000) + ">";
        let shown = show(&line, &[0..line.len()], 60);
        assert!(
            shown.starts_with("<zz") && shown.ends_with("zz>"),
            "{shown}"
        );
        assert_eq!(shown.matches('…').count(), 1);
    }

    #[test]
    fn offsets_map_into_the_pieces() {
        let line = "a".repeat(500) + "\u{1}MARK" + &"b".repeat(500);
        let w = window(&line, &[501..505], 40);
        let shown = Shown::new(&line, &w);
        let at = shown.offset(&line, 501);
        assert!(shown.text[at..].starts_with("MARK"), "{}", shown.text);
        assert!(
            shown.text[..at].ends_with('\u{2401}'),
            "a control character shows"
        );
        assert_eq!(shown.offset(&line, 0), 0, "cut: to the place before it");
    }

    #[test]
    fn what_is_shown_as_is_is_looked_for_byte_by_byte() {
        for c in (0..0x3000).filter_map(char::from_u32) {
            let text = format!("a{c}b");
            assert_eq!(shown_as_is(&text), shown(c).is_none(), "{:x}", c as u32);
        }
    }

    #[test]
    fn wide_characters_and_tabs_count_their_columns() {
        let line = "日本".repeat(300) + "\t\tX" + &"\t".repeat(300);
        let shown = show(&line, &[1802..1803], 40);
        assert!(shown.contains('X'));
        assert!(width(&shown) <= 40, "{shown}");
    }

    #[test]
    fn offsets_inside_characters_and_past_the_end_are_clamped() {
        let line = "é".repeat(1000);
        let shown = show(&line, &[3..9999], 40);
        assert!(width(&shown) <= 40, "{shown}");
    }
}
