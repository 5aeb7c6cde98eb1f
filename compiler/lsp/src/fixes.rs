//! Quick fixes: every suggestion of every diagnostic as a code action, and one action that
//! applies all the machine-applicable ones at once.

use crate::text::{Encoding, Text};
use lsp_types as lsp;
use std::collections::HashMap;
use tml_compiler::Span;
use tml_compiler::diagnostic::{Applicability, Diagnostic, Edit};

pub const FIX_ALL: lsp::CodeActionKind = lsp::CodeActionKind::new("source.fixAll.tml");

pub struct Request<'a> {
    pub uri: &'a lsp::Uri,
    pub text: &'a Text,
    pub encoding: Encoding,
    /// The diagnostics as the compiler gave them and as they were published, in pairs.
    pub diagnostics: &'a [(Diagnostic, lsp::Diagnostic)],
    pub range: Span,
    pub only: Option<&'a [lsp::CodeActionKind]>,
}

pub fn code_actions(r: &Request) -> Vec<lsp::CodeAction> {
    let wants = |kind: &lsp::CodeActionKind| {
        r.only.is_none_or(|only| {
            only.iter().any(|o| {
                kind.as_str() == o.as_str()
                    || kind.as_str().starts_with(&format!("{}.", o.as_str()))
            })
        })
    };
    let mut actions = Vec::new();
    if wants(&lsp::CodeActionKind::QUICKFIX) {
        for (d, published) in r.diagnostics {
            if !overlaps(d.primary.span, r.range) {
                continue;
            }
            let sure = d
                .suggestions
                .iter()
                .filter(|s| s.applicability == Applicability::MachineApplicable)
                .count();
            for s in &d.suggestions {
                actions.push(lsp::CodeAction {
                    title: s.message.clone(),
                    kind: Some(lsp::CodeActionKind::QUICKFIX),
                    diagnostics: Some(vec![published.clone()]),
                    edit: Some(workspace_edit(r, &s.edits)),
                    is_preferred: Some(
                        s.applicability == Applicability::MachineApplicable && sure == 1,
                    ),
                    ..Default::default()
                });
            }
        }
    }
    if wants(&FIX_ALL) {
        let edits = machine_applicable(r.diagnostics.iter().map(|(d, _)| d));
        if !edits.is_empty() {
            actions.push(lsp::CodeAction {
                title: "Apply every sure fix in the file".to_string(),
                kind: Some(FIX_ALL),
                edit: Some(workspace_edit(r, &edits)),
                ..Default::default()
            });
        }
    }
    actions
}

/// A span overlaps a range, or touches it when either is empty (a cursor).
fn overlaps(a: Span, b: Span) -> bool {
    a.start <= b.end && b.start <= a.end
}

/// The edits of every machine-applicable suggestion (the first of each diagnostic) that do not
/// overlap one taken before, in text order.
fn machine_applicable<'a>(diagnostics: impl Iterator<Item = &'a Diagnostic>) -> Vec<Edit> {
    let mut taken: Vec<Edit> = Vec::new();
    for d in diagnostics {
        let Some(s) = d
            .suggestions
            .iter()
            .find(|s| s.applicability == Applicability::MachineApplicable)
        else {
            continue;
        };
        let clashes = s.edits.iter().any(|e| {
            taken
                .iter()
                .any(|t| e.span.start < t.span.end && t.span.start < e.span.end || e.span == t.span)
        });
        if !clashes {
            taken.extend(s.edits.iter().cloned());
        }
    }
    taken.sort_by_key(|e| (e.span.start, e.span.end));
    taken
}

fn workspace_edit(r: &Request, edits: &[Edit]) -> lsp::WorkspaceEdit {
    let edits = edits
        .iter()
        .map(|e| lsp::TextEdit {
            range: r.text.range(e.span, r.encoding),
            new_text: e.replacement.clone(),
        })
        .collect();
    lsp::WorkspaceEdit {
        changes: Some(HashMap::from([(r.uri.clone(), edits)])),
        ..Default::default()
    }
}
