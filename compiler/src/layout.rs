//! The layout a file already has: where its lines start, what indents them and what ends them.
//! The quick fixes insert lines that look like their neighbours through it, and the formatter
//! keeps the file's line breaks by it, so that both read a file's layout by the same rules.

/// A source file's line layout: where lines start, what indents them and what ends them.
pub struct Layout<'s> {
    source: &'s str,
    unit: String,
    eol: &'static str,
}

impl<'s> Layout<'s> {
    /// Reads the layout of `source`: tabs when more lines start with a tab than with spaces, else
    /// the step most often seen between a line and a deeper one after it (2 when none is); the
    /// line break of [`line_ending`].
    pub fn of(source: &'s str) -> Layout<'s> {
        let (mut tabs, mut spaced) = (0usize, 0usize);
        let mut steps = [0usize; 9];
        let mut previous: Option<usize> = None;
        for line in source.split_inclusive('\n') {
            if line.trim().is_empty() {
                continue;
            }
            let indent = &line[..line.len() - line.trim_start().len()];
            if indent.starts_with('\t') {
                tabs += 1;
                previous = None;
                continue;
            }
            let width = indent.chars().count();
            spaced += usize::from(width > 0);
            if let Some(p) = previous
                && width > p
                && width - p < steps.len()
            {
                steps[width - p] += 1;
            }
            previous = Some(width);
        }
        let unit = if tabs > spaced {
            "\t".to_string()
        } else {
            let step = (1..steps.len())
                .filter(|&s| steps[s] > 0)
                .max_by_key(|&s| (steps[s], std::cmp::Reverse(s)))
                .unwrap_or(2);
            " ".repeat(step)
        };
        Layout {
            source,
            unit,
            eol: line_ending(source),
        }
    }

    pub fn source(&self) -> &'s str {
        self.source
    }

    /// The file's line ending.
    pub fn eol(&self) -> &'static str {
        self.eol
    }

    /// One level of indentation.
    pub fn unit(&self) -> &str {
        &self.unit
    }

    /// `indent` one level deeper.
    pub fn deeper(&self, indent: &str) -> String {
        format!("{indent}{}", self.unit)
    }

    /// Where the line holding `offset` starts.
    pub fn line_start(&self, offset: usize) -> usize {
        self.source[..offset].rfind('\n').map_or(0, |i| i + 1)
    }

    /// Where the line holding `offset` ends: at its line break, or the end of the text.
    pub fn line_end(&self, offset: usize) -> usize {
        let end = self.source[offset..]
            .find('\n')
            .map_or(self.source.len(), |i| offset + i);
        if end > offset && self.source[..end].ends_with('\r') {
            end - 1
        } else {
            end
        }
    }

    /// The white space that starts the line holding `offset`.
    pub fn indent_of(&self, offset: usize) -> &'s str {
        let start = self.line_start(offset);
        let line = &self.source[start..self.line_end(start)];
        &line[..line.len() - line.trim_start().len()]
    }

    /// Whether only white space stands before `offset` on its line.
    pub fn begins_line(&self, offset: usize) -> bool {
        self.source[self.line_start(offset)..offset]
            .chars()
            .all(char::is_whitespace)
    }

    /// Whether only white space stands after `offset` on its line.
    pub fn ends_line(&self, offset: usize) -> bool {
        self.source[offset..self.line_end(offset)]
            .chars()
            .all(char::is_whitespace)
    }

    /// The start of each line from the one after `offset`'s to the one holding `end`, that holds
    /// more than white space.
    pub fn lines_after(&self, offset: usize, end: usize) -> impl Iterator<Item = usize> + '_ {
        let first = self.line_end(offset);
        self.source[first..end.max(first)]
            .match_indices('\n')
            .map(move |(i, _)| first + i + 1)
            .filter(move |&start| !self.source[start..self.line_end(start)].trim().is_empty())
    }
}

/// The line break the file uses: the one that ends its first line (`"\r\n"` or `"\n"`), as
/// rustfmt's `newline_style = "Auto"` decides; `"\n"` for a file of one line.
pub fn line_ending(text: &str) -> &'static str {
    match text.find('\n') {
        Some(i) if text[..i].ends_with('\r') => "\r\n",
        _ => "\n",
    }
}
