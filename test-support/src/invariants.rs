//! What every result of `check_bytes` must satisfy, whatever the input: shared by the property
//! tests (`tests/robustness.rs`) and the fuzz target, so both hold the compiler to the same
//! contract. A checked mission
//! is also taken through the middle end: lowering, validation, the graph checks, the optimizer
//! and the reference interpreter.

use tml_compiler::check::Checked;
use tml_compiler::codes;
use tml_compiler::interp::{self, Timeline};
use tml_compiler::profile::Profile;
use tml_compiler::render::{self, SourceFile};
use tml_compiler::span::Span;
use tml_compiler::{analysis, ir, opt};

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
/// sorted by position; a mission exactly when there is no error; both renderers accept it; and
/// for a mission, [`middle_violation`].
pub fn violation(input: &[u8], checked: &Checked, profile: &Profile) -> Option<String> {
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
    checked
        .mission
        .as_ref()
        .and_then(|mission| middle_violation(input.len(), mission, profile))
}

/// The middle end's contract on a checked mission: the lowered IR and the optimized IR validate,
/// graph findings point inside the input, and the interpreter ends (within its step limit) with
/// the same trace on both.
pub fn middle_violation(
    input_len: usize,
    mission: &tml_compiler::mission::Mission,
    profile: &Profile,
) -> Option<String> {
    let module = ir::lower(mission, profile);
    if let Err(e) = ir::validate(&module, profile) {
        return Some(format!("lowering: {e}"));
    }
    for d in analysis::analyse(
        &module,
        profile,
        &tml_compiler::limits::InputLimits::default(),
    ) {
        if d.primary.span.end as usize > input_len {
            return Some(format!("{} points past the input", d.code));
        }
    }
    let mut optimized = module.clone();
    opt::optimize(&mut optimized, profile);
    if let Err(e) = ir::validate(&optimized, profile) {
        return Some(format!("after optimizing: {e}"));
    }
    let script = Timeline::default();
    let before = interp::run(&module, profile, &script, 10_000);
    let after = interp::run(&optimized, profile, &script, 10_000);
    if before.end().is_none() {
        return Some("the interpreter stopped without an end".to_string());
    }
    if before != after {
        return Some(format!(
            "the optimizer changed the behaviour:\n{}\nbecame\n{}",
            before.render(&module, profile),
            after.render(&optimized, profile)
        ));
    }
    None
}
