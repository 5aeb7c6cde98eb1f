//! What every result of `check_bytes` must satisfy, whatever the input: shared by the property
//! tests and the fuzz target, so both hold the front end to the same contract.

use tml_compiler::check::Checked;
use tml_compiler::codes;
use tml_compiler::render::{self, SourceFile};
use tml_compiler::span::Span;

/// Every span a diagnostic carries: primary, labels, suggestion edits.
pub fn spans(checked: &Checked) -> impl Iterator<Item = Span> + '_ {
    checked.diagnostics.iter().flat_map(|d| {
        std::iter::once(d.primary.span)
            .chain(d.labels.iter().map(|l| l.span))
            .chain(
                d.suggestions
                    .iter()
                    .flat_map(|s| s.edits.iter().map(|e| e.span)),
            )
    })
}

/// The first broken invariant, if any: spans within the input and on character boundaries;
/// invalid UTF-8 as exactly one diagnostic; the edits of one suggestion apart; diagnostics
/// sorted by position; a mission exactly when there is no error; both renderers accept it.
pub fn violation(input: &[u8], checked: &Checked) -> Option<String> {
    let text = std::str::from_utf8(input).ok();
    for span in spans(checked) {
        if span.start > span.end {
            return Some(format!("span {span:?} is reversed"));
        }
        if span.end as usize > input.len() {
            return Some(format!(
                "span {span:?} ends past the input's {} bytes",
                input.len()
            ));
        }
        if let Some(text) = text
            && !(text.is_char_boundary(span.start as usize)
                && text.is_char_boundary(span.end as usize))
        {
            return Some(format!("span {span:?} cuts a character"));
        }
    }
    if text.is_none()
        && (checked.diagnostics.len() != 1 || checked.diagnostics[0].code != codes::INVALID_UTF8)
    {
        return Some("invalid UTF-8 is one TML0003 diagnostic".to_string());
    }
    for d in &checked.diagnostics {
        for s in &d.suggestions {
            let mut edits: Vec<Span> = s.edits.iter().map(|e| e.span).collect();
            edits.sort();
            if edits.windows(2).any(|pair| pair[0].end > pair[1].start) {
                return Some(format!("{}: the edits of `{}` overlap", d.code, s.message));
            }
        }
    }
    let keys: Vec<_> = checked
        .diagnostics
        .iter()
        .map(|d| (d.primary.span.start, d.primary.span.end, d.code))
        .collect();
    if !keys.windows(2).all(|w| w[0] <= w[1]) {
        return Some(format!("diagnostics are not sorted: {keys:?}"));
    }
    if checked.mission.is_some() != (checked.error_count() == 0) {
        return Some("a mission is given exactly when there is no error".to_string());
    }
    if let Some(text) = text {
        let file = SourceFile {
            name: "fuzz.xml",
            text,
        };
        if checked.diagnostics.is_empty()
            != render::render_human(&file, &checked.diagnostics).is_empty()
        {
            return Some(
                "the human rendering is empty exactly when there is no diagnostic".to_string(),
            );
        }
        if render::json_line(&file, &checked.diagnostics)
            .lines()
            .count()
            != checked.diagnostics.len()
        {
            return Some("one JSON line per diagnostic".to_string());
        }
    }
    None
}
