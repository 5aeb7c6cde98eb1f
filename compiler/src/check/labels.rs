//! Memory labels: which are written (by MEMORIZE_POINT, in tasks or handlers) and which are
//! read, and whether a read can find its label unset.

use super::{Checker, Site};
use crate::codes;
use crate::diagnostic::{Applicability, Diagnostic};
use crate::mission::{Condition, LabelId, TaskId};
use crate::profile::ArgType;
use crate::span::Span;
use crate::value;

#[derive(Debug, Clone)]
pub(crate) struct LabelUse {
    pub label: LabelId,
    /// The label's value.
    pub span: Span,
    /// The `label` attribute's name.
    pub attr_span: Span,
    pub kind: UseKind,
    pub site: Site,
}

#[derive(Debug, Clone)]
pub(crate) enum UseKind {
    Write,
    Read,
    /// A label on an argument that cannot be read from memory (the paper's `label="90"`).
    ReadForbidden {
        argument: String,
        ty: ArgType,
        values: Vec<String>,
    },
    Known,
}

pub(super) fn analyse(checker: &mut Checker) {
    let count = checker.labels.len().max(
        checker
            .label_uses
            .iter()
            .map(|u| u.label.0 as usize + 1)
            .max()
            .unwrap_or(0),
    );
    let mut written = vec![false; count];
    let mut read = vec![false; count];
    let mut written_in_task = vec![false; count];
    let mut written_in_event = vec![false; count];
    let mut first_task_writer: Vec<Option<TaskId>> = vec![None; count];
    let mut first_write: Vec<Option<Span>> = vec![None; count];
    for u in &checker.label_uses {
        let l = u.label.0 as usize;
        match u.kind {
            UseKind::Write => {
                written[l] = true;
                first_write[l].get_or_insert(u.span);
                match u.site {
                    Site::Task(t) => {
                        written_in_task[l] = true;
                        if first_task_writer[l].is_none_or(|f| t < f) {
                            first_task_writer[l] = Some(t);
                        }
                    }
                    Site::Event(_) => written_in_event[l] = true,
                }
            }
            _ => read[l] = true,
        }
    }
    let uses = std::mem::take(&mut checker.label_uses);
    let written_names: Vec<String> = (0..count)
        .filter(|&l| written[l])
        .map(|l| name(checker, l))
        .collect();
    for u in &uses {
        let l = u.label.0 as usize;
        let label = name(checker, l);
        if matches!(u.kind, UseKind::Write) {
            continue;
        }
        if !written[l] {
            checker.report(never_written(u, &label, &written_names));
            continue;
        }
        if let UseKind::ReadForbidden { argument, ty, .. } = &u.kind {
            let why = if *ty == ArgType::Point {
                "this argument takes a written point, not a memorized one"
            } else {
                "memory holds points; this argument is not one"
            };
            checker.report(
                Diagnostic::error(
                    codes::LABEL_NOT_ALLOWED,
                    format!("`{argument}` cannot be read from memory"),
                    u.attr_span,
                )
                .with_label(u.span, why)
                .with_help("give the argument with `value=\"...\"`"),
            );
            continue;
        }
        if matches!(u.kind, UseKind::Known) {
            continue;
        }
        let guarded = guarded(checker, u.site, u.label);
        let unset_why = match u.site {
            Site::Task(_) if !guarded && !written_in_task[l] => {
                Some("it is memorized only by event handlers, which may not have fired")
            }
            Site::Task(t)
                if !guarded
                    && !written_in_event[l]
                    && first_task_writer[l].is_some_and(|w| w > t) =>
            {
                Some("this task runs before any task that memorizes it")
            }
            Site::Event(_) if !guarded && !written_in_task[l] => {
                Some("it is memorized only by event handlers, which may not have fired")
            }
            _ => None,
        };
        if let Some(why) = unset_why {
            let help = if why.starts_with("this task runs before") {
                "move this task after the task that memorizes it".to_string()
            } else {
                format!(
                    "guard the task with <condition label=\"{label}\" comparison=\"known\" value=\"yes\"/>"
                )
            };
            let mut d = Diagnostic::warning(
                codes::LABEL_MAYBE_UNSET,
                format!("label `{label}` may be unset when it is read"),
                u.span,
            )
            .with_note(why.to_string())
            .with_help(help);
            if let Some(w) = first_write[l] {
                d = d.with_label(w, "memorized here");
            }
            checker.report(d);
        }
    }
    for l in 0..count {
        if written[l]
            && !read[l]
            && let Some(span) = first_write[l]
        {
            checker.report(
                    Diagnostic::warning(codes::LABEL_NEVER_READ, format!("label `{}` is memorized but never read", name(checker, l)), span)
                        .with_help("read it (for example in GO_TO_POINT's `coordinates`) or remove the MEMORIZE_POINT"),
                );
        }
    }
    checker.label_uses = uses;
}

fn name(checker: &Checker, l: usize) -> String {
    checker
        .labels
        .get(l)
        .map(|x| x.name.clone())
        .unwrap_or_default()
}

fn never_written(u: &LabelUse, label: &str, written: &[String]) -> Diagnostic {
    let mut d = Diagnostic::error(
        codes::LABEL_NEVER_WRITTEN,
        format!("label `{label}` is never memorized"),
        u.span,
    )
    .with_primary_message("no MEMORIZE_POINT writes this label");
    let as_value = match &u.kind {
        UseKind::ReadForbidden { ty, values, .. } => match ty {
            ArgType::Number | ArgType::Integer => value::parse_number(label).is_ok(),
            ArgType::Bool => value::parse_yes_no(label).is_some(),
            ArgType::Enum => value::match_enum(values, label).is_some(),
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
    } else if let Some(better) = crate::suggest::closest(label, written.iter().map(String::as_str))
    {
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
        Site::Task(t) => {
            let mut at = Some(t);
            while let Some(id) = at {
                let task = &checker.tasks[id.0 as usize];
                if holds(&task.conditions) {
                    return true;
                }
                at = task.parent;
            }
            false
        }
        Site::Event(e) => checker
            .events
            .get(e)
            .is_some_and(|ev| holds(&ev.conditions)),
    }
}
