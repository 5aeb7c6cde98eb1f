//! The compiler's diagnostics and the IDE answers as LSP types.

use crate::explain::Explanations;
use crate::ide;
use crate::text::{Encoding, Text};
use lsp_types as lsp;
use std::collections::HashMap;
use tml_compiler::Level;
use tml_compiler::codes;
use tml_compiler::diagnostic::{Diagnostic, Edit};

pub fn diagnostic(
    d: &Diagnostic,
    text: &Text,
    encoding: Encoding,
    uri: &lsp::Uri,
    explanations: &mut Explanations,
) -> lsp::Diagnostic {
    let related: Vec<_> = d
        .labels
        .iter()
        .map(|label| lsp::DiagnosticRelatedInformation {
            location: lsp::Location {
                uri: uri.clone(),
                range: text.range(label.span, encoding),
            },
            message: if label.message.is_empty() {
                "related".to_string()
            } else {
                label.message.clone()
            },
        })
        .collect();
    lsp::Diagnostic {
        range: text.range(d.primary.span, encoding),
        severity: Some(match d.level {
            Level::Error => lsp::DiagnosticSeverity::ERROR,
            Level::Warning => lsp::DiagnosticSeverity::WARNING,
            Level::Note => lsp::DiagnosticSeverity::INFORMATION,
        }),
        code: Some(lsp::NumberOrString::String(d.code.to_string())),
        code_description: explanations
            .link(d.code)
            .map(|href| lsp::CodeDescription { href }),
        source: Some("tmlc".to_string()),
        message: message(d),
        related_information: (!related.is_empty()).then_some(related),
        tags: tag(d.code).map(|t| vec![t]),
        data: None,
    }
}

/// The headline, then what the primary label, the notes and the help lines say.
fn message(d: &Diagnostic) -> String {
    let mut out = d.message.clone();
    if !d.primary.message.is_empty() {
        out.push_str(": ");
        out.push_str(&d.primary.message);
    }
    for note in &d.notes {
        out.push_str("\nnote: ");
        out.push_str(note);
    }
    for help in &d.help {
        out.push_str("\nhelp: ");
        out.push_str(help);
    }
    out
}

fn tag(code: codes::Code) -> Option<lsp::DiagnosticTag> {
    match code {
        codes::DEPRECATED_D0 => Some(lsp::DiagnosticTag::DEPRECATED),
        codes::DEAD_TASK | codes::LABEL_NEVER_READ => Some(lsp::DiagnosticTag::UNNECESSARY),
        _ => None,
    }
}

/// A completion item, the `index`-th the IDE gives; an attribute name comes with `="…"` and the
/// cursor between the quotes when the client takes snippets and no `=` follows already. Its
/// `sortText` puts current names before D0 ones, each in the IDE's order: editors show items by
/// it when their own ranking ties (Neovim's omnifunc always), and by label otherwise, which
/// put `<behavior` first after `<`.
#[allow(deprecated)]
pub fn completion(
    c: ide::Completion,
    index: usize,
    text: &Text,
    encoding: Encoding,
    snippets: bool,
) -> lsp::CompletionItem {
    use ide::CompletionKind as K;
    let after = &text.as_str()[(c.replace.end as usize).min(text.as_str().len())..];
    let snippet = snippets && c.kind == K::Attribute && !after.trim_start().starts_with('=');
    let (new_text, format) = if snippet {
        (
            format!("{}=\"$1\"", c.insert.replace('$', "\\$")),
            Some(lsp::InsertTextFormat::SNIPPET),
        )
    } else {
        (c.insert, None)
    };
    let kind = match c.kind {
        K::Action => lsp::CompletionItemKind::FUNCTION,
        K::Skill => lsp::CompletionItemKind::MODULE,
        K::Argument => lsp::CompletionItemKind::FIELD,
        K::Parameter => lsp::CompletionItemKind::VARIABLE,
        K::Comparison => lsp::CompletionItemKind::OPERATOR,
        K::Termination => lsp::CompletionItemKind::KEYWORD,
        K::Value => lsp::CompletionItemKind::ENUM_MEMBER,
        K::Task => lsp::CompletionItemKind::REFERENCE,
        K::Label => lsp::CompletionItemKind::CONSTANT,
        K::Element => lsp::CompletionItemKind::CLASS,
        K::Attribute => lsp::CompletionItemKind::PROPERTY,
    };
    lsp::CompletionItem {
        label: c.label,
        kind: Some(kind),
        detail: c.detail,
        documentation: c.documentation.map(markdown_doc),
        tags: c
            .deprecated
            .then(|| vec![lsp::CompletionItemTag::DEPRECATED]),
        // The tag's older form, for clients before LSP 3.15.
        deprecated: c.deprecated.then_some(true),
        sort_text: Some(format!("{}{index:05}", u8::from(c.deprecated))),
        text_edit: Some(lsp::CompletionTextEdit::Edit(lsp::TextEdit {
            range: text.range(c.replace, encoding),
            new_text,
        })),
        insert_text_format: format,
        ..Default::default()
    }
}

fn markdown_doc(value: String) -> lsp::Documentation {
    lsp::Documentation::MarkupContent(lsp::MarkupContent {
        kind: lsp::MarkupKind::Markdown,
        value,
    })
}

pub fn hover(h: ide::Hover, text: &Text, encoding: Encoding) -> lsp::Hover {
    lsp::Hover {
        contents: lsp::HoverContents::Markup(lsp::MarkupContent {
            kind: lsp::MarkupKind::Markdown,
            value: h.markdown,
        }),
        range: Some(text.range(h.span, encoding)),
    }
}

#[allow(deprecated)]
pub fn symbol(s: ide::Symbol, text: &Text, encoding: Encoding) -> lsp::DocumentSymbol {
    use ide::SymbolKind as K;
    let kind = match s.kind {
        K::Mission => lsp::SymbolKind::MODULE,
        K::Task => lsp::SymbolKind::NAMESPACE,
        K::Action => lsp::SymbolKind::FUNCTION,
        K::EventHandling => lsp::SymbolKind::PACKAGE,
        K::Event => lsp::SymbolKind::EVENT,
    };
    let range = text.range(s.span, encoding);
    let selection = text.range(s.selection, encoding);
    let children: Vec<_> = s
        .children
        .into_iter()
        .map(|c| symbol(c, text, encoding))
        .collect();
    lsp::DocumentSymbol {
        // Editors refuse empty names.
        name: if s.name.trim().is_empty() {
            "(unnamed)".to_string()
        } else {
            s.name
        },
        detail: s.detail,
        kind,
        tags: None,
        deprecated: None,
        range,
        // Must lie inside the range.
        selection_range: if contains(range, selection) {
            selection
        } else {
            range
        },
        children: (!children.is_empty()).then_some(children),
    }
}

fn contains(outer: lsp::Range, inner: lsp::Range) -> bool {
    let key = |p: lsp::Position| (p.line, p.character);
    key(outer.start) <= key(inner.start) && key(inner.end) <= key(outer.end)
}

pub fn highlight(r: ide::Reference, text: &Text, encoding: Encoding) -> lsp::DocumentHighlight {
    lsp::DocumentHighlight {
        range: text.range(r.span, encoding),
        kind: Some(match r.kind {
            ide::ReferenceKind::Text => lsp::DocumentHighlightKind::TEXT,
            ide::ReferenceKind::Read => lsp::DocumentHighlightKind::READ,
            ide::ReferenceKind::Write => lsp::DocumentHighlightKind::WRITE,
        }),
    }
}

pub fn folding_range(f: ide::Fold) -> lsp::FoldingRange {
    lsp::FoldingRange {
        start_line: f.start_line,
        start_character: None,
        end_line: f.end_line,
        end_character: None,
        kind: match f.kind {
            ide::FoldKind::Comment => Some(lsp::FoldingRangeKind::Comment),
            ide::FoldKind::Element => None,
        },
        collapsed_text: None,
    }
}

pub fn text_edit(e: &Edit, text: &Text, encoding: Encoding) -> lsp::TextEdit {
    lsp::TextEdit {
        range: text.range(e.span, encoding),
        new_text: e.replacement.clone(),
    }
}

/// Edits of one document: as a change of its `version` when the client takes versioned
/// changes (it then refuses them if the document changed meanwhile), else by URI.
pub fn workspace_edit(
    uri: &lsp::Uri,
    version: i32,
    edits: Vec<lsp::TextEdit>,
    versioned: bool,
) -> lsp::WorkspaceEdit {
    if versioned {
        let change = lsp::TextDocumentEdit {
            text_document: lsp::OptionalVersionedTextDocumentIdentifier {
                uri: uri.clone(),
                version: Some(version),
            },
            edits: edits.into_iter().map(lsp::OneOf::Left).collect(),
        };
        lsp::WorkspaceEdit {
            document_changes: Some(lsp::DocumentChanges::Edits(vec![change])),
            ..Default::default()
        }
    } else {
        lsp::WorkspaceEdit {
            changes: Some(HashMap::from([(uri.clone(), edits)])),
            ..Default::default()
        }
    }
}
