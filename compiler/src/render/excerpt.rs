//! A diagnostic's own view of the source, which codespan-reporting renders instead of the file.
//!
//! codespan-reporting prints every line a label touches whole, and counts a column from the start
//! of its line: on a line of a megabyte, every diagnostic costs and prints the megabyte. An
//! [`Excerpt`] holds only the lines codespan-reporting will show for one diagnostic, each cut by
//! [`window`] around the labels on it; two empty lines stand for any run of lines left out, so
//! that codespan-reporting still draws its `·` break there. Line numbers and the header's
//! `file:line:column` stay the file's own. Building one costs a few binary searches per label in
//! the file's [`LineIndex`] and the columns it shows; the file is never scanned.

use super::window::{self, Shown};
use crate::{LineIndex, Span};
use codespan_reporting::files::{Error, Files, Location};
use codespan_reporting::term::Config;
use std::ops::Range;

pub struct Excerpt<'a> {
    name: &'a str,
    text: String,
    lines: Vec<Line>,
    /// Each label's start in `text`, and where it is in the file.
    starts: Vec<(usize, Location)>,
    /// The width of the line numbers codespan-reporting will print.
    pub gutter: usize,
}

struct Line {
    /// The line in `text`, with its `\n`.
    range: Range<usize>,
    /// Its 1-based number in the file.
    number: usize,
}

/// A label's span clamped to the text and to character boundaries, as both renderings place it.
pub fn clamp(index: &LineIndex, span: Span) -> Range<usize> {
    let start = index.floor(span.start as usize);
    start..index.floor(span.end as usize).max(start)
}

impl<'a> Excerpt<'a> {
    /// The excerpt of `source` (indexed by `index`) for labels on `spans`, lines cut to fit
    /// `width` columns with the gutter; and each span's range in the excerpt.
    pub fn new(
        name: &'a str,
        source: &str,
        index: &LineIndex,
        spans: &[Span],
        width: usize,
        config: &Config,
    ) -> (Excerpt<'a>, Vec<Range<usize>>) {
        let spans: Vec<Range<usize>> = spans.iter().map(|&s| clamp(index, s)).collect();
        let lines_of: Vec<(usize, usize)> = spans
            .iter()
            .map(|s| (index.line_index(s.start), index.line_index(s.end)))
            .collect();

        // The lines codespan-reporting shows: each label's first and last, the context it keeps
        // inside a multi-line label and around every label, and any single line between two of
        // these (which it shows rather than a break).
        let count = index.line_count();
        let mut visible: Vec<usize> = Vec::new();
        for &(first, last) in &lines_of {
            visible.push(first);
            visible.push(last);
            if last > first {
                visible.extend(first + 1..=(first + config.start_context_lines).min(last - 1));
                visible
                    .extend((last.saturating_sub(config.end_context_lines)).max(first + 1)..last);
            }
            visible.extend(first.saturating_sub(config.before_label_lines)..first);
            visible.extend(last + 1..=(last + config.after_label_lines).min(count - 1));
        }
        visible.sort_unstable();
        visible.dedup();
        let between: Vec<usize> = visible
            .windows(2)
            .filter(|w| w[1] - w[0] == 2)
            .map(|w| w[0] + 1)
            .collect();
        visible.extend(between);
        visible.sort_unstable();

        let last_number = lines_of
            .iter()
            .map(|&(_, last)| last + 1)
            .max()
            .unwrap_or(1);
        let gutter = last_number.ilog10() as usize + 1;
        let multi = lines_of.iter().filter(|(f, l)| l > f).count();
        let budget = width.saturating_sub(gutter + 3 + 2 * multi);

        let mut excerpt = Excerpt {
            name,
            text: String::new(),
            lines: Vec::with_capacity(visible.len() + 2),
            starts: Vec::with_capacity(spans.len()),
            gutter,
        };
        let mut ranges = vec![0..0; spans.len()];
        let mut previous: Option<usize> = None;
        for &line in &visible {
            if let Some(p) = previous.filter(|&p| line > p + 1) {
                for _ in 0..2 {
                    excerpt.push_line("", p + 1);
                }
            }
            previous = Some(line);

            let bytes = index.line_range(line);
            let text = source[bytes.clone()]
                .strip_suffix('\r')
                .unwrap_or(&source[bytes.clone()]);
            let local = |offset: usize| offset.saturating_sub(bytes.start);
            let mut marks = Vec::new();
            for (s, &(first, last)) in spans.iter().zip(&lines_of) {
                if first == line && last == line {
                    marks.push(local(s.start)..local(s.end));
                } else if first == line {
                    marks.push(local(s.start)..local(s.start));
                } else if last == line {
                    marks.push(local(s.end)..local(s.end));
                }
            }
            let shown = Shown::new(text, &window::window(text, &marks, budget));
            let at = excerpt.text.len();
            for ((s, &(first, last)), range) in spans.iter().zip(&lines_of).zip(&mut ranges) {
                if first == line {
                    range.start = at + shown.offset(text, local(s.start));
                }
                if last == line {
                    range.end = at + shown.offset(text, local(s.end));
                }
            }
            excerpt.push_line(&shown.text, line + 1);
        }
        if excerpt.lines.is_empty() {
            excerpt.push_line("", 1);
        }
        for (s, range) in spans.iter().zip(&ranges) {
            let (line_number, column_number) = index.line_col(s.start);
            excerpt.starts.push((
                range.start,
                Location {
                    line_number,
                    column_number,
                },
            ));
        }
        (excerpt, ranges)
    }

    fn push_line(&mut self, text: &str, number: usize) {
        let start = self.text.len();
        self.text.push_str(text);
        self.text.push('\n');
        self.lines.push(Line {
            range: start..self.text.len(),
            number,
        });
    }
}

impl<'f, 'a: 'f> Files<'f> for Excerpt<'a> {
    type FileId = ();
    type Name = &'a str;
    type Source = &'f str;

    fn name(&'f self, (): ()) -> Result<&'a str, Error> {
        Ok(self.name)
    }

    fn source(&'f self, (): ()) -> Result<&'f str, Error> {
        Ok(&self.text)
    }

    fn line_index(&'f self, (): (), byte_index: usize) -> Result<usize, Error> {
        Ok(self
            .lines
            .partition_point(|l| l.range.start <= byte_index)
            .saturating_sub(1))
    }

    fn line_number(&'f self, (): (), line_index: usize) -> Result<usize, Error> {
        self.lines
            .get(line_index)
            .map(|l| l.number)
            .ok_or(Error::LineTooLarge {
                given: line_index,
                max: self.lines.len() - 1,
            })
    }

    fn line_range(&'f self, (): (), line_index: usize) -> Result<Range<usize>, Error> {
        self.lines
            .get(line_index)
            .map(|l| l.range.clone())
            .ok_or(Error::LineTooLarge {
                given: line_index,
                max: self.lines.len() - 1,
            })
    }

    /// The file's own line and column of a label's start.
    fn location(&'f self, (): (), byte_index: usize) -> Result<Location, Error> {
        if let Some((_, location)) = self.starts.iter().find(|(at, _)| *at == byte_index) {
            return Ok(*location);
        }
        let line = self.line_index((), byte_index)?;
        let start = self.lines[line].range.start;
        let column = self
            .text
            .get(start..byte_index.clamp(start, self.text.len()))
            .map_or(0, |t| t.chars().count());
        Ok(Location {
            line_number: self.lines[line].number,
            column_number: column + 1,
        })
    }
}
