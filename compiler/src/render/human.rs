//! Human rendering: codespan-reporting's rich format, with help, notes and suggestions, fitted to
//! a width.
//!
//! Each diagnostic is rendered against its own [`Excerpt`] of the source, in which every long line
//! it shows is cut around its labels; its messages are [`shorten`]ed and its suggestions'
//! previews cut the same way. So what one diagnostic prints is bounded by the width and its
//! labels, and what it costs by what it prints, whatever the length of the lines or the file.

use super::excerpt::Excerpt;
use super::preview::preview;
use super::shorten::shorten;
use super::{HumanOptions, SourceFile};
use crate::Level;
use crate::diagnostic::Diagnostic;
use crate::{LineIndex, Span};
use codespan_reporting::diagnostic::{
    Diagnostic as CsDiagnostic, Label as CsLabel, Severity as CsSeverity,
};
use codespan_reporting::term::termcolor::{ColorSpec, WriteColor};
use codespan_reporting::term::{self, Config};
use std::io::{self, Write};

fn convert<'a>(
    d: &Diagnostic,
    file: &SourceFile<'a>,
    index: &LineIndex,
    options: &HumanOptions,
    config: &Config,
) -> (Excerpt<'a>, CsDiagnostic<()>) {
    let severity = match d.level {
        Level::Error => CsSeverity::Error,
        Level::Warning => CsSeverity::Warning,
        Level::Note => CsSeverity::Note,
    };
    let spans: Vec<Span> = std::iter::once(d.primary.span)
        .chain(d.labels.iter().map(|l| l.span))
        .collect();
    let (excerpt, ranges) =
        Excerpt::new(file.name, file.text, index, &spans, options.width, config);
    let labels = ranges
        .into_iter()
        .zip(std::iter::once(&d.primary).chain(&d.labels))
        .enumerate()
        .map(|(i, (range, label))| {
            let cs = if i == 0 {
                CsLabel::primary((), range)
            } else {
                CsLabel::secondary((), range)
            };
            cs.with_message(shorten(&label.message))
        })
        .collect();
    let mut notes: Vec<String> = d
        .notes
        .iter()
        .map(|n| format!("note: {}", shorten(n)))
        .collect();
    notes.extend(d.help.iter().map(|h| format!("help: {}", shorten(h))));
    // A preview line stands after the gutter, the note's indent and four spaces.
    let budget = options.width.saturating_sub(excerpt.gutter + 7);
    for s in &d.suggestions {
        let message = shorten(&s.message);
        match preview(file.text, index, s, budget) {
            Some(fixed) => {
                let colon = if s.message.ends_with('?') { "" } else { ":" };
                notes.push(format!("help: {message}{colon}\n{fixed}"))
            }
            None => notes.push(format!("help: {message}")),
        }
    }
    let diagnostic = CsDiagnostic::new(severity)
        .with_code(d.code.to_string())
        .with_message(shorten(&d.message))
        .with_labels(labels)
        .with_notes(notes);
    (excerpt, diagnostic)
}

/// Writes diagnostics to a terminal or any colour-capable writer, fitted to the default width.
pub fn write_human(
    out: &mut dyn WriteColor,
    file: &SourceFile,
    diagnostics: &[Diagnostic],
) -> io::Result<()> {
    write_human_with(out, file, diagnostics, &HumanOptions::default())
}

/// Writes diagnostics to a terminal or any colour-capable writer, fitted to `options.width`.
pub fn write_human_with(
    out: &mut dyn WriteColor,
    file: &SourceFile,
    diagnostics: &[Diagnostic],
    options: &HumanOptions,
) -> io::Result<()> {
    let index = LineIndex::new(file.text);
    let config = Config::default();
    let mut out = Buffered {
        out,
        buffer: Vec::new(),
    };
    for d in diagnostics {
        let (excerpt, cs) = convert(d, file, &index, options, &config);
        term::emit_to_write_style(&mut out, &config, &excerpt, &cs).map_err(io::Error::other)?;
    }
    out.flush()
}

/// Renders diagnostics as plain text (no colour) at the default width, as the snapshot tests
/// keep them.
pub fn render_human(file: &SourceFile, diagnostics: &[Diagnostic]) -> String {
    render_human_with(file, diagnostics, &HumanOptions::default())
}

/// Renders diagnostics as plain text (no colour), fitted to `options.width`.
pub fn render_human_with(
    file: &SourceFile,
    diagnostics: &[Diagnostic],
    options: &HumanOptions,
) -> String {
    let index = LineIndex::new(file.text);
    let config = Config::default();
    let mut out = String::new();
    for d in diagnostics {
        let (excerpt, cs) = convert(d, file, &index, options, &config);
        if let Err(e) = term::emit_to_string(&mut out, &config, &excerpt, &cs) {
            out.push_str(&format!("<could not render {}: {e}>\n", d.code));
        }
    }
    out
}

/// codespan-reporting writes a diagnostic in hundreds of small pieces; an unbuffered stderr
/// would make each a system call. Text is gathered here and written at each change of colour
/// (when the writer has colours), when enough has gathered, and at the end.
struct Buffered<'w> {
    out: &'w mut dyn WriteColor,
    buffer: Vec<u8>,
}

impl Buffered<'_> {
    const CAPACITY: usize = 1 << 16;

    fn drain(&mut self) -> io::Result<()> {
        if !self.buffer.is_empty() {
            self.out.write_all(&self.buffer)?;
            self.buffer.clear();
        }
        Ok(())
    }
}

impl Write for Buffered<'_> {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        self.buffer.extend_from_slice(bytes);
        if self.buffer.len() >= Self::CAPACITY {
            self.drain()?;
        }
        Ok(bytes.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.drain()?;
        self.out.flush()
    }
}

impl WriteColor for Buffered<'_> {
    fn supports_color(&self) -> bool {
        self.out.supports_color()
    }

    fn set_color(&mut self, spec: &ColorSpec) -> io::Result<()> {
        if !self.out.supports_color() {
            return Ok(());
        }
        self.drain()?;
        self.out.set_color(spec)
    }

    fn reset(&mut self) -> io::Result<()> {
        if !self.out.supports_color() {
            return Ok(());
        }
        self.drain()?;
        self.out.reset()
    }

    fn is_synchronous(&self) -> bool {
        self.out.is_synchronous()
    }
}
