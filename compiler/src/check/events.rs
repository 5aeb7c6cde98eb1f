//! Event handlers: conditions, actions and the termination mode.

use super::{Checker, Site};
use crate::codes;
use crate::diagnostic::{Applicability, Diagnostic, Edit};
use crate::fix::indent::{self, Child, Place};
use crate::mission::{Event, Mode, Termination};
use crate::span::Span;
use crate::syntax::ElementId;

fn rank(name: &str) -> u8 {
    match name {
        "condition" => 0,
        "action" => 1,
        _ => 2,
    }
}

impl<'a> Checker<'_, 'a> {
    pub(super) fn event_handling(&mut self, el: ElementId) {
        self.check_attributes(el);
        for event in self.children(el) {
            self.event(event);
        }
    }

    fn event(&mut self, el: ElementId) {
        self.check_attributes(el);
        let index = self.events.len();
        let site = Site::Event(index);
        let children = self.children(el);
        let groups = self.group_arguments(&children);
        let mut conditions = Vec::new();
        let mut actions = Vec::new();
        let mut termination: Option<(ElementId, Option<Termination>)> = None;
        let mut highest: Option<ElementId> = None;
        for (child, adopted) in groups {
            let name = self.name(child);
            if let Some(high) = highest
                && rank(name) < rank(self.name(high))
            {
                self.out_of_order(child, high);
            }
            if highest.is_none_or(|h| rank(name) > rank(self.name(h))) {
                highest = Some(child);
            }
            match name {
                "condition" => conditions.extend(self.condition(child, site)),
                "action" => actions.extend(self.action(child, &adopted, site)),
                "termination" | "ending" => {
                    if let Some((first, _)) = termination {
                        self.duplicate(child, first);
                    } else {
                        termination = Some((child, self.termination(child)));
                    }
                }
                _ => {}
            }
        }
        let element = self.doc.element(el);
        let (name, name_span) = match self.attr(el, "name") {
            Some(a) => (a.value.trim().to_string(), a.value_span),
            None => (String::new(), element.name_span),
        };
        if conditions.is_empty() && !children.iter().any(|c| self.name(*c) == "condition") {
            self.report(
                Diagnostic::new(codes::EVENT_WITHOUT_CONDITION, format!("event `{name}` has no condition"), name_span)
                    .with_note("an empty conjunction always holds: the handler fires once, as soon as the mission starts")
                    .with_help("add the <condition> that should trigger it"),
            );
        }
        // An unknown or misplaced child (a misspelt `<termination>`) was reported already.
        let dropped = self.doc.children(el).count() > children.len();
        let termination = match termination {
            Some((_, t)) => t,
            None if dropped => None,
            None => {
                let edit = self.termination_edit(el);
                self.report(
                    Diagnostic::new(
                        codes::NO_TERMINATION,
                        format!("event `{name}` has no <termination>"),
                        name_span,
                    )
                    .with_note("after its actions a handler must say how the mission goes on")
                    .with_suggestion(
                        "to resume the interrupted action, end with CONTINUE",
                        vec![edit],
                        Applicability::MaybeIncorrect,
                    ),
                );
                None
            }
        };
        self.events.push(Event {
            name,
            name_span,
            span: element.span,
            conditions,
            actions,
            termination: termination.unwrap_or(Termination {
                mode: Mode::AbortMission,
                target: None,
                span: element.name_span,
            }),
        });
    }

    /// Adds `<termination mode="CONTINUE"/>` as the event's last child.
    fn termination_edit(&self, el: ElementId) -> Edit {
        let termination = Child::new("<termination mode=\"CONTINUE\"/>");
        indent::insert_children(self.doc, self.layout(), el, Place::Last, &[termination])
    }

    fn termination(&mut self, el: ElementId) -> Option<Termination> {
        self.check_attributes(el);
        let legacy = self.name(el) == "ending";
        let attr = self.attr(el, if legacy { "step" } else { "mode" })?;
        let written = attr.value.trim();
        let span = attr.value_span;
        let mode = match Mode::ALL.iter().find(|(_, s)| *s == written) {
            Some((m, _)) => *m,
            None => match Mode::ALL
                .iter()
                .find(|(_, s)| crate::profile::names_fold(s) == crate::profile::names_fold(written))
            {
                Some((m, s)) => {
                    self.report(
                        Diagnostic::new(
                            codes::NAME_CASE,
                            format!("termination mode `{written}` is spelt `{s}`"),
                            span,
                        )
                        .with_replacement(
                            format!("write `{s}`"),
                            span,
                            *s,
                            Applicability::MachineApplicable,
                        ),
                    );
                    *m
                }
                None => {
                    let mut d = Diagnostic::new(
                        codes::UNKNOWN_MODE,
                        format!("TML has no termination mode `{written}`"),
                        span,
                    );
                    if let Some(better) =
                        crate::suggest::closest(written, Mode::ALL.iter().map(|(_, s)| *s))
                    {
                        d = d.with_replacement(
                            format!("did you mean `{better}`?"),
                            span,
                            better,
                            Applicability::MaybeIncorrect,
                        );
                    }
                    self.report(d.with_note(format!(
                            "modes: {}",
                            Mode::ALL
                                .iter()
                                .map(|(_, s)| *s)
                                .collect::<Vec<_>>()
                                .join(", ")
                        )));
                    return None;
                }
            },
        };
        if legacy {
            let element = self.doc.element(el);
            let spelling = Mode::ALL
                .iter()
                .find(|(m, _)| *m == mode)
                .map(|(_, s)| *s)
                .unwrap_or(written);
            // The element and `step` renamed; the mode (its case fixed by TML0205) and any
            // `task` stay as written.
            let mut edits = vec![
                Edit::new(element.name_span, "termination"),
                Edit::new(attr.name_span, "mode"),
            ];
            edits.extend(self.end_name_span(el).map(|s| Edit::new(s, "termination")));
            let replacement = format!("<termination mode=\"{spelling}\"/>");
            self.report(
                Diagnostic::new(
                    codes::DEPRECATED_D0,
                    format!("`<ending step=\"{written}\">` is the D0 form of `{replacement}`"),
                    element.name_span,
                )
                .with_suggestion(
                    format!("write `{replacement}`"),
                    edits,
                    Applicability::MachineApplicable,
                ),
            );
        }
        let task_attr = self.attr(el, "task");
        let target = match (mode, task_attr) {
            (Mode::JumpToTask, Some(t)) => Some(self.resolve(&t.value, t.value_span)?),
            (Mode::JumpToTask, None) => {
                self.missing_attribute(el, "task", "path/of/task");
                return None;
            }
            (_, Some(t)) => {
                self.report(
                    Diagnostic::new(
                        codes::TARGET_IGNORED,
                        format!("`{written}` takes no `task`: it is ignored"),
                        t.name_span,
                    )
                    .with_note("only JUMP_TO_TASK goes to a named task")
                    .with_replacement(
                        "remove it",
                        {
                            // With the space before it.
                            let span = t.span();
                            let before = &self.doc.source[..span.start as usize];
                            let start = before.trim_end().len();
                            Span::new(start, span.end as usize)
                        },
                        "",
                        Applicability::MachineApplicable,
                    ),
                );
                None
            }
            (_, None) => None,
        };
        Some(Termination { mode, target, span })
    }
}
