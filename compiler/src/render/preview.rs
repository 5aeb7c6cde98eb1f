//! A suggestion shown as the source lines it touches with its edits applied, every line cut
//! around the edited text the way [`window`](super::window) cuts the source lines above it.

use super::window::{self, ELLIPSIS, Shown};
use crate::LineIndex;
use crate::diagnostic::{Edit, Suggestion};
use std::ops::Range;

/// The most lines a preview shows; a suggestion that spans more is shown by its message alone.
pub const MAX_LINES: usize = 6;

/// The lines `s` touches with its edits applied, indented for a note and each cut to `budget`
/// columns; none when the edits span more than [`MAX_LINES`] lines, only delete whole lines,
/// overlap, or fall outside the text.
pub fn preview(text: &str, index: &LineIndex, s: &Suggestion, budget: usize) -> Option<String> {
    let mut edits: Vec<&Edit> = s.edits.iter().collect();
    edits.sort_by_key(|e| (e.span.start, e.span.end));
    let valid = |e: &&Edit| {
        let (a, b) = (e.span.start as usize, e.span.end as usize);
        a <= b && b <= text.len() && text.is_char_boundary(a) && text.is_char_boundary(b)
    };
    if !edits.iter().all(valid) || edits.windows(2).any(|w| w[0].span.end > w[1].span.start) {
        return None;
    }
    let start = edits.first()?.span.start as usize;
    let end = edits.iter().map(|e| e.span.end as usize).max()?;

    // Deleting whole lines leaves nothing to show but the lines around them.
    let whole_lines = |e: &&Edit| {
        let (a, b) = (e.span.start as usize, e.span.end as usize);
        e.replacement.is_empty()
            && (a == 0 || text.as_bytes()[a - 1] == b'\n')
            && b > a
            && text.as_bytes()[b - 1] == b'\n'
    };
    if edits.iter().all(whole_lines) {
        return None;
    }

    // Count the lines before building any of them: the edits may span the whole file.
    let (first, last) = (index.line_index(start), index.line_index(end));
    let removed: usize = edits
        .iter()
        .map(|e| index.line_index(e.span.end as usize) - index.line_index(e.span.start as usize))
        .sum();
    let added: usize = edits
        .iter()
        .map(|e| e.replacement.matches('\n').count())
        .sum();
    if last - first - removed + added > MAX_LINES {
        return None;
    }

    // The edited lines, each stretch of text or replacement cut short when it alone is wider
    // than twice the budget; where the replacements went.
    let mut fixed = String::new();
    let mut marks: Vec<Range<usize>> = Vec::with_capacity(edits.len());
    // From the line's start (after a BOM), or from an edit that begins before it.
    let mut at = index
        .line_range(first)
        .start
        .min(edits.first().map_or(usize::MAX, |e| e.span.start as usize));
    for e in &edits {
        push_original(&mut fixed, text, index, at..e.span.start as usize, budget);
        let from = fixed.len();
        for (i, part) in e.replacement.split('\n').enumerate() {
            if i > 0 {
                fixed.push('\n');
            }
            push_cut(&mut fixed, part, budget);
        }
        marks.push(from..fixed.len());
        at = e.span.end as usize;
    }
    push_original(
        &mut fixed,
        text,
        index,
        at..index.line_range(last).end,
        budget,
    );

    let mut lines: Vec<String> = Vec::new();
    let mut line_start = 0;
    for line in fixed.lines() {
        let line = line.strip_suffix('\r').unwrap_or(line);
        let line_end = line_start + line.len();
        let here: Vec<Range<usize>> = marks
            .iter()
            .filter(|m| m.start <= line_end && m.end >= line_start)
            .map(|m| m.start.max(line_start) - line_start..m.end.min(line_end) - line_start)
            .collect();
        let shown = Shown::new(line, &window::window(line, &here, budget)).text;
        lines.push(window::expand_tabs(shown));
        line_start = fixed[line_start..]
            .find('\n')
            .map_or(fixed.len(), |i| line_start + i + 1);
    }
    if lines.len() > MAX_LINES || lines.iter().all(|l| l.trim().is_empty()) {
        return None;
    }
    let indent = lines
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.len() - l.trim_start().len())
        .min()
        .unwrap_or(0);
    Some(
        lines
            .iter()
            .map(|l| format!("    {}", l.get(indent..).unwrap_or(l.trim_start())))
            .collect::<Vec<_>>()
            .join("\n"),
    )
}

/// `text[range]`, its lines cut as [`push_cut`] cuts them.
fn push_original(
    out: &mut String,
    text: &str,
    index: &LineIndex,
    range: Range<usize>,
    budget: usize,
) {
    let (first, last) = (index.line_index(range.start), index.line_index(range.end));
    for line in first..=last {
        let bytes = index.line_range(line);
        push_cut(
            out,
            &text[range.start.max(bytes.start)..range.end.min(bytes.end)],
            budget,
        );
        if line < last {
            out.push('\n');
        }
    }
}

/// `part` (one line's worth), or its first and last `budget` columns around `…` when it is
/// wider than twice that: the window chosen later never shows more.
fn push_cut(out: &mut String, part: &str, budget: usize) {
    let budget = budget.max(window::MIN_COLUMNS);
    if 2 * part.len() <= budget || window::forward(part, 0, part.len(), 2 * budget).0 == part.len()
    {
        out.push_str(part);
        return;
    }
    let head = window::forward(part, 0, part.len(), budget).0;
    let tail = window::backward(part, head, part.len(), budget).0;
    out.push_str(&part[..head]);
    out.push(ELLIPSIS);
    out.push_str(&part[tail..]);
}
