//! Quick fixes: every suggestion of every diagnostic as a code action, and "fix all"
//! (`source.fixAll.tml`), which is `tmlc --fix`: [`tml_compiler::fix::fix`] on the document,
//! answered as the line edits from its text to the fixed one.
//!
//! A suggestion with placeholders (the value of an argument added for the author) goes to the
//! client as a snippet where it takes snippet edits (LSP 3.18's `snippetEditSupport`, or
//! rust-analyzer's `experimental.snippetTextEdit`), so that the cursor lands in the value; else
//! as plain text with a command, [`SELECT`], that asks the client to show the document with the
//! first placeholder selected (`window/showDocument`), where the client can.

use crate::setup::Setup;
use crate::text::{Encoding, Text};
use lsp_types as lsp;
use serde_json::{Value, json};
use tml_compiler::Span;
use tml_compiler::compile::Feasibility;
use tml_compiler::diagnostic::{Applicability, Diagnostic, Edit, Suggestion};
use tml_compiler::fix;
use tml_compiler::levels::Levels;
use tml_compiler::limits::InputLimits;

pub const FIX_ALL: lsp::CodeActionKind = lsp::CodeActionKind::new("source.fixAll.tml");

/// The command that selects a placeholder once its edit is applied: arguments the document's
/// URI and the range to select.
pub const SELECT: &str = "tml.selectPlaceholder";

/// How the client takes an edit with placeholders.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Client {
    pub snippets: Option<Snippets>,
    /// It answers `window/showDocument` (LSP 3.16), which can set the selection.
    pub show_document: bool,
    /// It resolves a code action's edit when it is chosen (`codeAction/resolve`): "fix all",
    /// which checks the file once per round, is then computed only when it is wanted.
    pub resolves_edits: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Snippets {
    /// LSP 3.18: a `SnippetTextEdit` (`{range, snippet: {kind: "snippet", value}}`).
    Standard,
    /// rust-analyzer's extension: a text edit with `insertTextFormat: 2`.
    Experimental,
}

impl Client {
    /// Reads what the client can do from its raw `initialize` capabilities (lsp-types 0.97
    /// knows neither kind of snippet edit).
    pub fn from_capabilities(capabilities: &Value) -> Client {
        let standard = capabilities["workspace"]["workspaceEdit"]["snippetEditSupport"] == true;
        let experimental = capabilities["experimental"]["snippetTextEdit"] == true;
        Client {
            snippets: if standard {
                Some(Snippets::Standard)
            } else if experimental {
                Some(Snippets::Experimental)
            } else {
                None
            },
            show_document: capabilities["window"]["showDocument"]["support"] == true,
            resolves_edits:
                capabilities["textDocument"]["codeAction"]["resolveSupport"]["properties"]
                    .as_array()
                    .is_some_and(|p| p.iter().any(|p| p == "edit")),
        }
    }
}

pub struct Request<'a> {
    pub uri: &'a lsp::Uri,
    pub version: i32,
    pub text: &'a Text,
    pub encoding: Encoding,
    /// The diagnostics as the compiler gave them and as they were published, in pairs.
    pub diagnostics: &'a [(Diagnostic, lsp::Diagnostic)],
    /// What the document was checked with.
    pub setup: &'a Setup,
    /// The levels of the settings: no fix of an allowed code.
    pub levels: &'a Levels,
    pub client: Client,
    pub range: Span,
    pub only: Option<&'a [lsp::CodeActionKind]>,
    /// The document's "fix all", kept until its next check: a code action is asked for at
    /// every move of the cursor, and fixing runs the checker round after round.
    pub fix_all: &'a FixAll,
}

/// "Fix all" of one checked text: how many fixes, and the edit; none when nothing changes.
pub type FixAll = std::cell::OnceCell<Option<(usize, lsp::WorkspaceEdit)>>;

pub fn code_actions(r: &Request) -> Vec<Value> {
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
                let action = lsp::CodeAction {
                    title: s.message.clone(),
                    kind: Some(lsp::CodeActionKind::QUICKFIX),
                    diagnostics: Some(vec![published.clone()]),
                    is_preferred: Some(
                        s.applicability == Applicability::MachineApplicable && sure == 1,
                    ),
                    ..Default::default()
                };
                actions.push(with_edit(r, action, s));
            }
        }
    }
    if wants(&FIX_ALL)
        && let Some(action) = fix_all(r)
    {
        actions.push(action);
    }
    actions
}

/// "Fix all", when a sure fix is there to apply: with its edit, or for a client that resolves
/// edits, with what [`resolve_fix_all`] needs to compute it.
fn fix_all(r: &Request) -> Option<Value> {
    let sure = r.diagnostics.iter().any(|(d, _)| {
        d.suggestions
            .iter()
            .any(|s| s.applicability == Applicability::MachineApplicable)
    });
    if !sure {
        return None;
    }
    if r.client.resolves_edits {
        let action = lsp::CodeAction {
            title: "Apply every sure fix in the file".to_string(),
            kind: Some(FIX_ALL),
            data: Some(json!({"uri": r.uri, "version": r.version})),
            ..Default::default()
        };
        return serde_json::to_value(action).ok();
    }
    let (n, edit) = fixed(r)?;
    let action = lsp::CodeAction {
        title: format!(
            "Apply every sure fix in the file ({n} fix{})",
            if n == 1 { "" } else { "es" }
        ),
        kind: Some(FIX_ALL),
        edit: Some(edit),
        ..Default::default()
    };
    serde_json::to_value(action).ok()
}

/// `tmlc --fix` on the document: how many fixes, and the edit from its text to the fixed one;
/// none when nothing changes. Computed once per check.
fn fixed(r: &Request) -> Option<(usize, lsp::WorkspaceEdit)> {
    r.fix_all.get_or_init(|| fix_document(r)).clone()
}

fn fix_document(r: &Request) -> Option<(usize, lsp::WorkspaceEdit)> {
    let feasibility = r
        .setup
        .world
        .as_ref()
        .map_or(Feasibility::WithoutWorld, Feasibility::In);
    let text = r.text.as_str();
    let limits = InputLimits::default();
    let fixed = fix::fix_with_levels(text, &r.setup.profile, &limits, feasibility, r.levels);
    if fixed.text == text {
        return None;
    }
    let edit = changes(r, &fix::edits_between(text, &fixed.text));
    Some((fixed.count(), edit))
}

/// The document a "fix all" to resolve was offered for, and its version then.
pub fn fix_all_target(action: &lsp::CodeAction) -> Option<(lsp::Uri, i32)> {
    let data = action.data.as_ref()?;
    let uri = serde_json::from_value(data["uri"].clone()).ok()?;
    let version = data["version"].as_i64()? as i32;
    Some((uri, version))
}

/// The edit of a "fix all" offered without one (an empty one when nothing is left to fix).
pub fn resolve_fix_all(r: &Request, mut action: lsp::CodeAction) -> lsp::CodeAction {
    action.edit = Some(fixed(r).map_or_else(|| changes(r, &[]), |(_, edit)| edit));
    action
}

/// A span overlaps a range, or touches it when either is empty (a cursor).
fn overlaps(a: Span, b: Span) -> bool {
    a.start <= b.end && b.start <= a.end
}

/// The action with the suggestion's edits: as a snippet, or as text with the command that
/// selects the first placeholder, when it has placeholders and the client can.
fn with_edit(r: &Request, mut action: lsp::CodeAction, s: &Suggestion) -> Value {
    let placeholders = s.edits.iter().any(|e| !e.placeholders.is_empty());
    match r.client.snippets {
        Some(kind) if placeholders => {
            let mut value = serde_json::to_value(&action).unwrap_or(Value::Null);
            value["edit"] = snippet_edit(r, kind, &s.edits);
            value
        }
        _ => {
            action.edit = Some(changes(r, &s.edits));
            if placeholders && r.client.show_document {
                action.command = select_command(r, &s.edits);
            }
            serde_json::to_value(&action).unwrap_or(Value::Null)
        }
    }
}

fn changes(r: &Request, edits: &[Edit]) -> lsp::WorkspaceEdit {
    let edits = edits
        .iter()
        .map(|e| crate::to_lsp::text_edit(e, r.text, r.encoding))
        .collect();
    crate::to_lsp::workspace_edit(r.uri, r.version, edits, false)
}

/// A workspace edit whose edits are snippets: `$1`, `$2`... at the placeholders, with what they
/// hold as their default.
fn snippet_edit(r: &Request, kind: Snippets, edits: &[Edit]) -> Value {
    let mut tabstop = 0;
    let edits: Vec<Value> = edits
        .iter()
        .map(|e| {
            let mut snippet = String::new();
            let mut at = 0;
            for p in &e.placeholders {
                tabstop += 1;
                snippet.push_str(&escape(&e.replacement[at..p.start]));
                let default = escape(&e.replacement[p.clone()]);
                if default.is_empty() {
                    snippet.push_str(&format!("${tabstop}"));
                } else {
                    snippet.push_str(&format!("${{{tabstop}:{default}}}"));
                }
                at = p.end;
            }
            snippet.push_str(&escape(&e.replacement[at..]));
            let range = r.text.range(e.span, r.encoding);
            match kind {
                Snippets::Standard => json!({
                    "range": range,
                    "snippet": {"kind": "snippet", "value": snippet},
                }),
                Snippets::Experimental => json!({
                    "range": range,
                    "newText": snippet,
                    "insertTextFormat": 2,
                }),
            }
        })
        .collect();
    json!({
        "documentChanges": [{
            "textDocument": {"uri": r.uri, "version": r.version},
            "edits": edits,
        }]
    })
}

/// Text as a snippet's literal part.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if matches!(c, '$' | '}' | '\\') {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

/// The command that selects the first placeholder of `edits` in the text they give.
fn select_command(r: &Request, edits: &[Edit]) -> Option<lsp::Command> {
    let mut sorted: Vec<&Edit> = edits.iter().collect();
    sorted.sort_by_key(|e| e.span.start);
    let mut shift: isize = 0;
    let mut first = None;
    for e in &sorted {
        if first.is_none()
            && let Some(p) = e.placeholders.first()
        {
            let at = (e.span.start as isize + shift) as usize;
            first = Some(Span::new(at + p.start, at + p.end));
        }
        shift += e.replacement.len() as isize - e.span.len() as isize;
    }
    let owned: Vec<Edit> = sorted.into_iter().cloned().collect();
    let after = Text::new(fix::apply(r.text.as_str(), &owned));
    let range = after.range(first?, r.encoding);
    Some(lsp::Command {
        title: "Select the value to write".to_string(),
        command: SELECT.to_string(),
        arguments: Some(vec![json!(r.uri), json!(range)]),
    })
}

/// What the client is asked to show for [`SELECT`]: the document with the range selected.
pub fn select(p: &lsp::ExecuteCommandParams) -> Result<lsp::ShowDocumentParams, String> {
    if p.command != SELECT {
        return Err(format!("`{}` is not a command of this server", p.command));
    }
    let [uri, range] = p.arguments.as_slice() else {
        return Err(format!("`{SELECT}` takes a URI and a range"));
    };
    let uri: lsp::Uri = serde_json::from_value(uri.clone()).map_err(|e| e.to_string())?;
    let range: lsp::Range = serde_json::from_value(range.clone()).map_err(|e| e.to_string())?;
    Ok(lsp::ShowDocumentParams {
        uri,
        external: Some(false),
        take_focus: Some(true),
        selection: Some(range),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_which_snippet_edits_the_client_takes() {
        let standard = json!({"workspace": {"workspaceEdit": {"snippetEditSupport": true}},
                              "experimental": {"snippetTextEdit": true}});
        assert_eq!(
            Client::from_capabilities(&standard).snippets,
            Some(Snippets::Standard)
        );
        let ra = json!({"experimental": {"snippetTextEdit": true}, "window": {"showDocument": {"support": true}}});
        assert_eq!(
            Client::from_capabilities(&ra),
            Client {
                snippets: Some(Snippets::Experimental),
                show_document: true,
                resolves_edits: false,
            }
        );
        let resolves =
            json!({"textDocument": {"codeAction": {"resolveSupport": {"properties": ["edit"]}}}});
        assert!(Client::from_capabilities(&resolves).resolves_edits);
        assert_eq!(Client::from_capabilities(&json!({})), Client::default());
    }

    #[test]
    fn snippet_text_is_escaped() {
        assert_eq!(escape("a$b}c\\d"), "a\\$b\\}c\\\\d");
    }
}
