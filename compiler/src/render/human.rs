//! Human rendering: codespan-reporting's rich format, with help, notes and suggestions.

use super::SourceFile;
use crate::diagnostic::{Diagnostic, Severity};
use codespan_reporting::diagnostic::{
    Diagnostic as CsDiagnostic, Label as CsLabel, Severity as CsSeverity,
};
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term::{self, termcolor::WriteColor};

fn convert(d: &Diagnostic, text: &str) -> CsDiagnostic<()> {
    let text_len = text.len();
    let clamp = |s: crate::span::Span| {
        let end = (s.end as usize).min(text_len);
        (s.start as usize).min(end)..end
    };
    let severity = match d.severity {
        Severity::Error => CsSeverity::Error,
        Severity::Warning => CsSeverity::Warning,
        Severity::Note => CsSeverity::Note,
    };
    let mut labels =
        vec![CsLabel::primary((), clamp(d.primary.span)).with_message(d.primary.message.clone())];
    labels.extend(
        d.labels
            .iter()
            .map(|l| CsLabel::secondary((), clamp(l.span)).with_message(l.message.clone())),
    );
    let mut notes: Vec<String> = d.notes.iter().map(|n| format!("note: {n}")).collect();
    notes.extend(d.help.iter().map(|h| format!("help: {h}")));
    for s in &d.suggestions {
        match preview(text, s) {
            Some(fixed) => {
                let colon = if s.message.ends_with('?') { "" } else { ":" };
                notes.push(format!("help: {}{colon}\n{fixed}", s.message))
            }
            None => notes.push(format!("help: {}", s.message)),
        }
    }
    CsDiagnostic::new(severity)
        .with_code(d.code.to_string())
        .with_message(d.message.clone())
        .with_labels(labels)
        .with_notes(notes)
}

/// Writes diagnostics to a terminal or any colour-capable writer.
pub fn write_human(
    out: &mut dyn WriteColor,
    file: &SourceFile,
    diagnostics: &[Diagnostic],
) -> std::io::Result<()> {
    let files = SimpleFile::new(file.name, file.text);
    let config = term::Config::default();
    for d in diagnostics {
        term::emit_to_write_style(out, &config, &files, &convert(d, file.text))
            .map_err(std::io::Error::other)?;
    }
    Ok(())
}

/// Renders diagnostics as plain text (no colour), as the snapshot tests keep them.
pub fn render_human(file: &SourceFile, diagnostics: &[Diagnostic]) -> String {
    let files = SimpleFile::new(file.name, file.text);
    let config = term::Config::default();
    let mut out = String::new();
    for d in diagnostics {
        if let Err(e) = term::emit_to_string(&mut out, &config, &files, &convert(d, file.text)) {
            out.push_str(&format!("<could not render {}: {e}>\n", d.code));
        }
    }
    out
}

/// The source lines a suggestion touches, with its edits applied, indented for a note; none
/// when the edits span more than a few lines or fall outside the text.
fn preview(text: &str, s: &crate::diagnostic::Suggestion) -> Option<String> {
    let start = s.edits.iter().map(|e| e.span.start as usize).min()?;
    let end = s.edits.iter().map(|e| e.span.end as usize).max()?;
    if end > text.len() || !text.is_char_boundary(start) || !text.is_char_boundary(end) {
        return None;
    }
    // Deleting whole lines leaves nothing to show but the lines around them.
    let whole_lines = |e: &crate::diagnostic::Edit| {
        let (a, b) = (e.span.start as usize, e.span.end as usize);
        e.replacement.is_empty()
            && (a == 0 || text.as_bytes()[a - 1] == b'\n')
            && b > a
            && text.as_bytes()[b - 1] == b'\n'
    };
    if s.edits.iter().all(whole_lines) {
        return None;
    }
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[end..].find('\n').map_or(text.len(), |i| end + i);
    let mut edits: Vec<_> = s.edits.iter().collect();
    edits.sort_by_key(|e| std::cmp::Reverse(e.span.start));
    let mut fixed = text[line_start..line_end].to_string();
    for e in edits {
        let (a, b) = (
            e.span.start as usize - line_start,
            e.span.end as usize - line_start,
        );
        if !fixed.is_char_boundary(a) || !fixed.is_char_boundary(b) || a > b {
            return None;
        }
        fixed.replace_range(a..b, &e.replacement);
    }
    let lines: Vec<&str> = fixed.lines().collect();
    if lines.len() > 6 || lines.iter().all(|l| l.trim().is_empty()) {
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
