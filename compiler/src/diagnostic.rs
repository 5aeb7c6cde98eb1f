//! The one diagnostic type of the whole compiler.
//!
//! Every pass reports problems as [`Diagnostic`] values and goes on; nothing prints. A diagnostic
//! has a code, whose level (error or warning) the registry gives ([`crate::codes`]) and no call
//! site chooses, one primary span (the exact element, attribute name or attribute value at
//! fault), secondary labels, notes, help lines and suggestions (edits, with how sure they are).
//! The renderers in [`crate::render`] turn them into text for people and JSON lines for tools;
//! [`crate::fix`] applies the sure ones.

use crate::codes::Code;
use crate::{Level, Span};
use serde::Serialize;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Label {
    pub span: Span,
    pub message: String,
}

/// How sure a suggestion is, as in rustc.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Applicability {
    /// Applying it gives the meaning the author most likely intended; tools may apply it unasked.
    MachineApplicable,
    /// The edits leave something for the author to write, such as the value of an argument
    /// added for them: each such part is an edit's `placeholder`. Never applied unasked.
    HasPlaceholders,
    /// A likely fix that a person should confirm (for example a "did you mean" name).
    MaybeIncorrect,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Edit {
    pub span: Span,
    pub replacement: String,
    /// The parts of `replacement` the author is to write, in order, as byte offsets into
    /// `replacement` (not into the file); what each holds now is a default, often nothing.
    pub placeholders: Vec<std::ops::Range<usize>>,
}

impl Edit {
    /// Replaces the text under `span` (inserts at it when it is empty).
    pub fn new(span: Span, replacement: impl Into<String>) -> Edit {
        Edit {
            span,
            replacement: replacement.into(),
            placeholders: Vec::new(),
        }
    }

    /// Inserts `text` at the byte offset `at`.
    pub fn insert(at: usize, text: impl Into<String>) -> Edit {
        Edit::new(Span::new(at, at), text)
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Suggestion {
    pub message: String,
    pub applicability: Applicability,
    pub edits: Vec<Edit>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// The code's level ([`Code::level`]), unless the command line changed it.
    pub level: Level,
    pub code: Code,
    pub message: String,
    pub primary: Label,
    pub labels: Vec<Label>,
    pub notes: Vec<String>,
    pub help: Vec<String>,
    pub suggestions: Vec<Suggestion>,
}

impl Diagnostic {
    /// A diagnostic of `code` at `span`, at the code's level.
    pub fn new(code: Code, message: impl Into<String>, span: Span) -> Self {
        Diagnostic {
            level: code.level(),
            code,
            message: message.into(),
            primary: Label {
                span,
                message: String::new(),
            },
            labels: Vec::new(),
            notes: Vec::new(),
            help: Vec::new(),
            suggestions: Vec::new(),
        }
    }

    /// The text under the primary span.
    pub fn with_primary_message(mut self, message: impl Into<String>) -> Self {
        self.primary.message = message.into();
        self
    }

    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Self {
        self.labels.push(Label {
            span,
            message: message.into(),
        });
        self
    }

    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }

    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help.push(help.into());
        self
    }

    /// A suggestion that replaces the text under `span`.
    pub fn with_replacement(
        self,
        message: impl Into<String>,
        span: Span,
        replacement: impl Into<String>,
        applicability: Applicability,
    ) -> Self {
        self.with_suggestion(message, vec![Edit::new(span, replacement)], applicability)
    }

    pub fn with_suggestion(
        mut self,
        message: impl Into<String>,
        edits: Vec<Edit>,
        applicability: Applicability,
    ) -> Self {
        self.suggestions.push(Suggestion {
            message: message.into(),
            applicability,
            edits,
        });
        self
    }

    pub fn is_error(&self) -> bool {
        self.level == Level::Error
    }
}

/// Orders diagnostics by position, then code, so output never depends on the order passes ran in.
pub fn sort(diagnostics: &mut [Diagnostic]) {
    diagnostics.sort_by(|a, b| {
        (a.primary.span.start, a.primary.span.end, a.code).cmp(&(
            b.primary.span.start,
            b.primary.span.end,
            b.code,
        ))
    });
}
