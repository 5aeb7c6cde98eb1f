//! Checking: the element tree to a [`Mission`], reporting every problem on the way.
//!
//! Like rust-analyzer's front end, checking never stops at the first problem: each check
//! reports and recovers, so one run shows everything that is wrong. Names are resolved against
//! the vehicle profile; task references are resolved after all tasks are known (the task tree is
//! collected first); memory labels are analysed last, over the whole mission.

mod actions;
mod conditions;
mod dialect;
mod events;
mod labels;
pub mod references;
pub mod schema;
mod tasks;

use crate::codes;
use crate::diagnostic::{self, Applicability, Diagnostic, Edit};
use crate::layout::Layout;
use crate::limits::InputLimits;
use crate::mission::{Event, Label, LabelId, Mission, Task, TaskId};
use crate::profile::Profile;
use crate::span::Span;
use crate::suggest;
use crate::syntax::{self, Attribute, Document, ElementId};
use std::collections::HashMap;

/// What checking gives: the mission when there were no errors, and every diagnostic in source
/// order.
pub struct Checked {
    pub mission: Option<Mission>,
    pub diagnostics: Vec<Diagnostic>,
}

impl Checked {
    /// Sorts the diagnostics by position and keeps the mission only when none is an error.
    fn new(mission: Option<Mission>, mut diagnostics: Vec<Diagnostic>) -> Checked {
        diagnostic::sort(&mut diagnostics);
        let has_errors = diagnostics.iter().any(Diagnostic::is_error);
        Checked {
            mission: mission.filter(|_| !has_errors),
            diagnostics,
        }
    }

    pub fn error_count(&self) -> usize {
        self.diagnostics.iter().filter(|d| d.is_error()).count()
    }
}

/// Reads, parses and checks raw bytes.
pub fn check_bytes(bytes: &[u8], profile: &Profile, limits: &InputLimits) -> Checked {
    match syntax::decode(bytes, limits) {
        Ok(source) => check_source(source, profile, limits),
        Err(d) => Checked::new(None, vec![*d]),
    }
}

pub fn check_source(source: &str, profile: &Profile, limits: &InputLimits) -> Checked {
    let (doc, mut diagnostics) = syntax::parse(source, limits);
    let mut mission = None;
    if doc.well_formed {
        let (checked, mut more) = check_tree(&doc, profile);
        mission = checked;
        diagnostics.append(&mut more);
    }
    Checked::new(mission, diagnostics)
}

pub fn check_document(doc: &Document, profile: &Profile) -> Checked {
    let (mission, diagnostics) = check_tree(doc, profile);
    Checked::new(mission, diagnostics)
}

/// The mission and the diagnostics in the order the checks found them.
fn check_tree(doc: &Document, profile: &Profile) -> (Option<Mission>, Vec<Diagnostic>) {
    let Some(root) = doc.root else {
        return (None, Vec::new());
    };
    if let Some(refusal) = dialect::refuse(doc, root) {
        return (None, vec![refusal]);
    }
    let mut checker = Checker::new(doc, profile);
    let head = checker.mission(root);
    checker.inside_leaves();
    labels::analyse(&mut checker);
    let mission = checker.finish(head);
    (Some(mission), checker.diagnostics)
}

/// Child elements of one element: inline, since most elements have a handful.
pub(crate) type Elements = smallvec::SmallVec<[ElementId; 16]>;
/// Arguments standing after a self-closed action (the paper's Appendix A slip).
pub(crate) type Adopted = smallvec::SmallVec<[ElementId; 2]>;

/// Where a condition or an action stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Site {
    Task(TaskId),
    Event(usize),
}

pub(crate) struct Checker<'d, 'a> {
    doc: &'d Document<'a>,
    profile: &'d Profile,
    diagnostics: Vec<Diagnostic>,
    tasks: Vec<Task>,
    /// The task built from each `<task>` element, by element index.
    task_of_element: Vec<u32>,
    tasks_by_name: Option<references::TaskNames>,
    labels: Vec<Label>,
    label_ids: HashMap<String, LabelId>,
    label_uses: Vec<labels::LabelUse<'d>>,
    events: Vec<Event>,
    /// Spans of attributes reported as empty, start to end.
    empty_values: std::collections::BTreeMap<u32, u32>,
    /// The file's indentation, read once a suggestion inserts lines.
    layout: std::cell::OnceCell<Layout<'a>>,
}

impl<'d, 'a> Checker<'d, 'a> {
    fn new(doc: &'d Document<'a>, profile: &'d Profile) -> Self {
        Checker {
            doc,
            profile,
            diagnostics: Vec::new(),
            tasks: Vec::new(),
            task_of_element: vec![u32::MAX; doc.elements.len()],
            tasks_by_name: None,
            labels: Vec::new(),
            label_ids: HashMap::new(),
            label_uses: Vec::new(),
            events: Vec::new(),
            empty_values: Default::default(),
            layout: std::cell::OnceCell::new(),
        }
    }

    fn layout(&self) -> &Layout<'a> {
        self.layout.get_or_init(|| Layout::of(self.doc.source))
    }

    /// The name in the end tag of an element that is not self-closed.
    fn end_name_span(&self, el: ElementId) -> Option<Span> {
        let element = self.doc.element(el);
        if element.self_closing {
            return None;
        }
        let end = element.span.end as usize;
        let open = self.doc.source[..end].rfind("</")? + 2;
        let span = Span::new(open, open + element.name.len());
        (self.doc.text(span) == element.name).then_some(span)
    }

    /// Records a diagnostic, unless it falls inside an attribute already reported as empty:
    /// an empty value draws one diagnostic, not one from every check that reads it.
    fn report(&mut self, d: Diagnostic) {
        let span = d.primary.span;
        let inside_empty = self
            .empty_values
            .range(..=span.start)
            .next_back()
            .is_some_and(|(_, &end)| span.end <= end);
        if !inside_empty {
            self.diagnostics.push(d);
        }
    }

    fn name(&self, el: ElementId) -> &'a str {
        self.doc.element(el).name
    }

    fn attr(&self, el: ElementId, name: &str) -> Option<&'d Attribute<'a>> {
        self.doc.attribute(el, name)
    }

    /// Checks an element's attributes against its spec: unknown, missing, empty.
    fn check_attributes(&mut self, el: ElementId) {
        let element = self.doc.element(el);
        let Some(spec) = schema::spec(element.name) else {
            return;
        };

        // Required attributes that a misspelt one stands for: "did you mean" says they are
        // missing already.
        let mut meant: Vec<&str> = Vec::new();
        for attr in self.doc.attributes(el) {
            if is_schema_machinery(attr.name) {
                continue;
            }
            if !spec.attributes.contains(&attr.name) {
                let mut d = Diagnostic::new(
                    codes::UNKNOWN_ATTRIBUTE,
                    format!("`<{}>` has no attribute `{}`", element.name, attr.name),
                    attr.name_span,
                );
                let known = spec
                    .attributes
                    .iter()
                    .filter(|a| self.attr(el, a).is_none());
                if let Some(better) = suggest::closest(attr.name, known.copied()) {
                    meant.push(better);
                    d = d.with_replacement(
                        format!("did you mean `{better}`?"),
                        attr.name_span,
                        better,
                        Applicability::MaybeIncorrect,
                    );
                }
                d = d.with_note(if spec.attributes.is_empty() {
                    format!("`<{}>` takes no attributes", element.name)
                } else {
                    format!("`<{}>` takes: {}", element.name, list(spec.attributes))
                });
                self.report(d);
            } else if attr.value.trim().is_empty() && attr.name != "value" {
                self.report(
                    Diagnostic::new(
                        codes::EMPTY_VALUE,
                        format!("`{}` of `<{}>` is empty", attr.name, element.name),
                        attr.span(),
                    )
                    .with_primary_message("write a value between the quotes"),
                );
                self.empty_values.insert(attr.span().start, attr.span().end);
            }
        }
        for required in spec.required {
            if self.attr(el, required).is_none() && !meant.contains(required) {
                self.missing_attribute(el, required, "");
            }
        }
    }

    fn missing_attribute(&mut self, el: ElementId, attribute: &str, example: &str) {
        let element = self.doc.element(el);
        let at = Span::new(
            element.name_span.end as usize,
            element.name_span.end as usize,
        );
        // Without an example the value is the author's to write: a placeholder.
        let unknown = example.is_empty() || example == "...";
        let example = if unknown { "..." } else { example };
        let text = format!(" {attribute}=\"{example}\"");
        let mut edit = diagnostic::Edit::new(at, text);
        let applicability = if unknown {
            let value = attribute.len() + 3;
            edit.placeholders.push(value..value + example.len());
            Applicability::HasPlaceholders
        } else {
            Applicability::MaybeIncorrect
        };
        self.report(
            Diagnostic::new(
                codes::MISSING_ATTRIBUTE,
                format!("`<{}>` needs a `{attribute}` attribute", element.name),
                element.name_span,
            )
            .with_suggestion(
                format!("add `{attribute}=\"{example}\"`"),
                vec![edit],
                applicability,
            ),
        );
    }

    /// Elements inside the elements that hold none (`<skill>`, `<condition>`, ...), which no
    /// other pass reads inside.
    fn inside_leaves(&mut self) {
        for i in 0..self.doc.elements.len() {
            let el = ElementId(i as u32);
            let leaf = schema::spec(self.name(el)).is_some_and(|s| s.children.is_empty());
            if leaf && self.doc.children(el).next().is_some() {
                let _ = self.children(el);
            }
        }
    }

    /// Child elements, with unknown and misplaced ones reported and left out.
    fn children(&mut self, el: ElementId) -> Elements {
        let parent = self.name(el);
        let allowed = schema::spec(parent).map(|s| s.children).unwrap_or(&[]);
        let mut out = Elements::new();
        let doc = self.doc;
        for child in doc.children(el) {
            let element = self.doc.element(child);
            if allowed.contains(&element.name) {
                out.push(child);
            } else if schema::spec(element.name).is_some() {
                let parents = schema::parents_of(element.name);
                let mut d = Diagnostic::new(
                    codes::MISPLACED_ELEMENT,
                    format!("`<{}>` cannot stand inside `<{parent}>`", element.name),
                    element.name_span,
                );
                if !parents.is_empty() {
                    d = d.with_help(format!(
                        "`<{}>` belongs in {}",
                        element.name,
                        parents
                            .iter()
                            .map(|p| format!("<{p}>"))
                            .collect::<Vec<_>>()
                            .join(" or ")
                    ));
                }
                self.report(d.with_label(
                    self.doc.element(el).name_span,
                    format!("inside this `<{parent}>`"),
                ));
            } else {
                let mut d = Diagnostic::new(
                    codes::UNKNOWN_ELEMENT,
                    format!("TML has no element `<{}>`", element.name),
                    element.name_span,
                );
                if let Some(better) = suggest::closest(element.name, allowed.iter().copied()) {
                    // Both tags, so that the fix keeps the XML well formed.
                    let mut edits = vec![Edit::new(element.name_span, better)];
                    edits.extend(self.end_name_span(child).map(|s| Edit::new(s, better)));
                    d = d.with_suggestion(
                        format!("did you mean `<{better}>`?"),
                        edits,
                        Applicability::MaybeIncorrect,
                    );
                }
                if !allowed.is_empty() {
                    d = d.with_note(format!(
                        "`<{parent}>` may hold: {}",
                        allowed
                            .iter()
                            .filter(|a| !matches!(**a, "behavior" | "ending"))
                            .filter(|a| **a != "argument" || parent == "action")
                            .map(|a| format!("<{a}>"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ));
                }
                self.report(d);
            }
        }
        out
    }

    fn label(&mut self, name: &str, span: Span) -> LabelId {
        let key = name.trim();
        if let Some(&id) = self.label_ids.get(key) {
            return id;
        }
        let id = LabelId(self.labels.len() as u32);
        self.labels.push(Label {
            name: key.to_string(),
            span,
        });
        self.label_ids.insert(key.to_string(), id);
        id
    }
}

pub(crate) fn list(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Namespace declarations and `xsi:` attributes, which point XML editors at a schema (`tmlc
/// schema`, `docs/schema.md`) and mean nothing to the mission; every XSD validator allows them.
fn is_schema_machinery(name: &str) -> bool {
    name == "xmlns" || name.starts_with("xmlns:") || name.starts_with("xsi:")
}
