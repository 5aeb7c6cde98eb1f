//! Memory labels: which are written (by MEMORIZE_POINT, in tasks or handlers) and which are
//! read, and whether a read can find its label unset.

use super::{Checker, Site};
use crate::codes;
use crate::diagnostic::{Applicability, Diagnostic};
use crate::mission::{self, Condition, LabelId, TaskId};
use crate::profile::{self, ArgType};
use crate::span::Span;
use crate::value;

#[derive(Debug, Clone)]
pub(crate) struct LabelUse<'d> {
    pub label: LabelId,
    /// The label's value.
    pub span: Span,
    /// The `label` attribute's name.
    pub attr_span: Span,
    pub kind: UseKind<'d>,
    pub site: Site,
}

#[derive(Debug, Clone)]
pub(crate) enum UseKind<'d> {
    Write,
    Read,
    /// A label on an argument that cannot be read from memory (the paper's `label="90"`).
    ReadForbidden(&'d profile::Argument),
    Known,
}

/// Per label: where it is first written, and by what.
#[derive(Clone, Copy, Default)]
struct Writes {
    first: Option<Span>,
    first_task: Option<TaskId>,
    in_event: bool,
    read: bool,
}

pub(super) fn analyse(checker: &mut Checker) {
    let uses = std::mem::take(&mut checker.label_uses);
    let labels = std::mem::take(&mut checker.labels);
    let mut writes = vec![Writes::default(); labels.len()];
    for u in &uses {
        let w = &mut writes[u.label.0 as usize];
        match (&u.kind, u.site) {
            (UseKind::Write, site) => {
                w.first.get_or_insert(u.span);
                match site {
                    Site::Task(t) => w.first_task = Some(w.first_task.map_or(t, |f| f.min(t))),
                    Site::Event(_) => w.in_event = true,
                }
            }
            _ => w.read = true,
        }
    }
    for u in &uses {
        let w = writes[u.label.0 as usize];
        let label = labels[u.label.0 as usize].name.as_str();
        if w.first.is_none() {
            if !matches!(u.kind, UseKind::Write) {
                let written = labels
                    .iter()
                    .zip(&writes)
                    .filter(|(_, w)| w.first.is_some())
                    .map(|(l, _)| l.name.as_str());
                checker.report(never_written(u, label, written));
            }
            continue;
        }
        match u.kind {
            UseKind::Write | UseKind::Known => {}
            UseKind::ReadForbidden(arg) => checker.report(read_forbidden(u, arg)),
            UseKind::Read => {
                if let Some((why, help)) = unset(checker, u, w, label) {
                    let mut d = Diagnostic::new(
                        codes::LABEL_MAYBE_UNSET,
                        format!("label `{label}` may be unset when it is read"),
                        u.span,
                    )
                    .with_note(why)
                    .with_help(help);
                    if let Some(first) = w.first {
                        d = d.with_label(first, "memorized here");
                    }
                    checker.report(d);
                }
            }
        }
    }
    for (label, w) in labels.iter().zip(&writes) {
        if let (Some(span), false) = (w.first, w.read) {
            checker.report(
                Diagnostic::new(
                    codes::LABEL_NEVER_READ,
                    format!("label `{}` is memorized but never read", label.name),
                    span,
                )
                .with_help(
                    "read it (for example in GO_TO_POINT's `coordinates`) or remove the MEMORIZE_POINT",
                ),
            );
        }
    }
    checker.label_uses = uses;
    checker.labels = labels;
}

/// Why a read may find its label unset, and what to do about it; none when it cannot.
fn unset(
    checker: &Checker,
    u: &LabelUse,
    w: Writes,
    label: &str,
) -> Option<(&'static str, String)> {
    if guarded(checker, u.site, u.label) {
        return None;
    }
    let guard = || {
        format!(
            "guard the task with <condition label=\"{label}\" comparison=\"known\" value=\"yes\"/>"
        )
    };
    match (u.site, w.first_task) {
        (_, None) => Some((
            "it is memorized only by event handlers, which may not have fired",
            guard(),
        )),
        (Site::Task(t), Some(first)) if !w.in_event && first > t => Some((
            "this task runs before any task that memorizes it",
            "move this task after the task that memorizes it".to_string(),
        )),
        _ => None,
    }
}

fn read_forbidden(u: &LabelUse, arg: &profile::Argument) -> Diagnostic {
    let why = if arg.ty == ArgType::Point {
        "this argument takes a written point, not a memorized one"
    } else {
        "memory holds points; this argument is not one"
    };
    Diagnostic::new(
        codes::LABEL_NOT_ALLOWED,
        format!("`{}` cannot be read from memory", arg.name),
        u.attr_span,
    )
    .with_label(u.span, why)
    .with_help("give the argument with `value=\"...\"`")
}

fn never_written<'l>(
    u: &LabelUse,
    label: &str,
    written: impl Iterator<Item = &'l str>,
) -> Diagnostic {
    let mut d = Diagnostic::new(
        codes::LABEL_NEVER_WRITTEN,
        format!("label `{label}` is never memorized"),
        u.span,
    )
    .with_primary_message("no MEMORIZE_POINT writes this label");
    let as_value = match &u.kind {
        UseKind::ReadForbidden(arg) => match arg.ty {
            ArgType::Number | ArgType::Integer => value::parse_number(label).is_ok(),
            ArgType::Bool => value::parse_yes_no(label).is_some(),
            ArgType::Enum => value::match_enum(&arg.values, label).is_some(),
            ArgType::Point => value::parse_point(label).is_ok(),
            ArgType::Text => true,
        },
        UseKind::Read => value::parse_point(label).is_ok(),
        _ => false,
    };
    if as_value {
        d = d.with_replacement(
            format!("`{label}` reads as a value: write value=\"{label}\""),
            u.attr_span,
            "value",
            Applicability::MachineApplicable,
        );
    } else if let Some(better) = crate::suggest::closest(label, written) {
        d = d.with_replacement(
            format!("did you mean `{better}`?"),
            u.span,
            better,
            Applicability::MaybeIncorrect,
        );
    } else {
        d = d.with_help(format!("memorize it first: <action name=\"MEMORIZE_POINT\"><argument name=\"coordinates\" label=\"{label}\"/></action>"));
    }
    d
}

/// Whether a `known yes` condition on the label guards the read.
fn guarded(checker: &Checker, site: Site, label: LabelId) -> bool {
    let holds = |conditions: &[Condition]| {
        conditions
            .iter()
            .any(|c| matches!(c, Condition::Known { label: l, known: true, .. } if *l == label))
    };
    match site {
        Site::Task(t) => mission::ancestry(&checker.tasks, t)
            .any(|id| holds(&checker.tasks[id.0 as usize].conditions)),
        Site::Event(e) => checker
            .events
            .get(e)
            .is_some_and(|ev| holds(&ev.conditions)),
    }
}
