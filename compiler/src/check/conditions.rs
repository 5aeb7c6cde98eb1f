//! Conditions: a parameter compared with a value, a memory label tested with `known`, or the
//! task that is running (`currentTask`).

use super::labels::{LabelUse, UseKind};
use super::{Checker, Site};
use crate::codes;
use crate::diagnostic::{Applicability, Diagnostic, Edit};
use crate::mission::{Comparison, CondValue, Condition};
use crate::profile::{Found, ParamType, ParameterId};
use crate::span::Span;
use crate::syntax::{Attribute, ElementId};
use crate::value;

/// A comparison as written: a current one, D0's `less`, or `known`.
enum Written {
    Compare(Comparison),
    Legacy(Comparison),
    Known,
}

fn comparison(text: &str) -> Option<Written> {
    let folded = crate::profile::names_fold(text);
    if folded == "known" {
        return Some(Written::Known);
    }
    if folded == "less" {
        return Some(Written::Legacy(Comparison::Less));
    }
    Comparison::ALL
        .iter()
        .find(|(_, s)| *s == folded)
        .map(|(c, _)| Written::Compare(*c))
}

impl<'a> Checker<'_, 'a> {
    pub(super) fn condition(&mut self, el: ElementId, site: Site) -> Option<Condition> {
        self.check_attributes(el);
        let current = self
            .attr(el, "currentTask")
            .or_else(|| self.attr(el, "current_task"));
        let parameter = self.attr(el, "parameter");
        let label = self.attr(el, "label");
        let forms = [current.is_some(), parameter.is_some(), label.is_some()];
        let span = self.doc.element(el).name_span;
        if forms.iter().filter(|f| **f).count() != 1 {
            let message = if forms.iter().any(|f| *f) {
                "a condition mixes forms: give one of `parameter`, `label` and `currentTask`"
            } else {
                "a condition without `parameter`, `label` or `currentTask`"
            };
            self.report(
                Diagnostic::new(codes::MALFORMED_CONDITION, message, span)
                    .with_note("a condition is parameter=\"...\" comparison=\"...\" value=\"...\", or label=\"...\" comparison=\"known\" value=\"yes|no\", or currentTask=\"a/b\""),
            );
            return None;
        }
        if let Some(current) = current {
            return self.current_task(current, site);
        }
        if let Some(label) = label {
            return self.known(el, label, site);
        }
        self.compare(el, parameter?, site)
    }

    fn current_task(&mut self, attr: &Attribute<'a>, site: Site) -> Option<Condition> {
        if let Site::Task(_) = site {
            self.report(
                Diagnostic::new(codes::CURRENT_TASK_IN_TASK, "`currentTask` is a condition of events, not of tasks", attr.name_span)
                    .with_note("a task's conditions are tested when the task starts, when it is always the current task")
                    .with_help("to run a task only in some situations, test a parameter or a label"),
            );
            return None;
        }
        let task = self.resolve(&attr.value, attr.value_span)?;
        Some(Condition::CurrentTask {
            task,
            span: attr.value_span,
        })
    }

    fn known(&mut self, el: ElementId, label: &Attribute<'a>, site: Site) -> Option<Condition> {
        let comparison_attr = self.attr(el, "comparison");
        let Some(c) = comparison_attr else {
            self.missing_attribute(el, "comparison", "known");
            return None;
        };
        // A label tested with another comparison is read as the `known` the fix writes, when
        // its value is yes or no, so that the label's use is not reported again.
        let wrong = !matches!(comparison(&c.value), Some(Written::Known));
        if wrong {
            self.report(
                Diagnostic::new(
                    codes::LABEL_NEEDS_KNOWN,
                    format!("a label is tested with `known`, not `{}`", c.value.trim()),
                    c.value_span,
                )
                .with_replacement(
                    "write `known`",
                    c.value_span,
                    "known",
                    Applicability::MachineApplicable,
                ),
            );
        }
        let Some(v) = self.attr(el, "value") else {
            if !wrong {
                self.missing_attribute(el, "value", "yes");
            }
            return None;
        };
        let Some(known) = value::parse_yes_no(&v.value) else {
            if wrong {
                return None;
            }
            self.report(Diagnostic::new(
                codes::EXPECTED_YES_NO,
                format!("`known` takes `yes` or `no`, not `{}`", v.value.trim()),
                v.value_span,
            ));
            return None;
        };
        let id = self.label(&label.value, label.value_span);
        self.label_uses.push(LabelUse {
            label: id,
            span: label.value_span,
            attr_span: label.name_span,
            kind: UseKind::Known,
            site,
        });
        Some(Condition::Known {
            label: id,
            known,
            span: label.value_span,
        })
    }

    fn compare(
        &mut self,
        el: ElementId,
        parameter: &Attribute<'a>,
        site: Site,
    ) -> Option<Condition> {
        let written = parameter.value.trim();
        let pspan = parameter.value_span;
        let comparison_attr = self.attr(el, "comparison");
        let value_attr = self.attr(el, "value");
        let found = self.profile.find_parameter(written);
        if let Some(c) = comparison_attr
            && matches!(comparison(&c.value), Some(Written::Known))
        {
            self.known_on_parameter(parameter, c, found.is_some());
            // A name the profile does not have is the label the author meant: read it as one.
            return match found {
                None => self.known(el, parameter, site),
                Some(_) => None,
            };
        }
        let Some(found) = found else {
            let mut d = Diagnostic::new(
                codes::UNKNOWN_PARAMETER,
                format!("the vehicle profile has no parameter `{written}`"),
                pspan,
            );
            if let Some(better) = self.profile.parameter_names.closest(written) {
                d = d.with_replacement(
                    format!("did you mean `{better}`?"),
                    pspan,
                    better,
                    Applicability::MaybeIncorrect,
                );
            }
            self.report(d.with_note(format!(
                    "the profile `{}` has: {}",
                    self.profile.name,
                    self.profile
                        .parameters
                        .iter()
                        .map(|p| format!("`{}`", p.name))
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            return None;
        };
        let id = ParameterId(found.id());
        let def = self.profile.parameter(id);
        let mut remapped: Option<(String, String)> = None;
        match found {
            Found::Case(..) => self.report(
                Diagnostic::new(
                    codes::NAME_CASE,
                    format!("parameter `{written}` is spelt `{}`", def.name),
                    pspan,
                )
                .with_replacement(
                    format!("write `{}`", def.name),
                    pspan,
                    def.name.clone(),
                    Applicability::MachineApplicable,
                ),
            ),
            Found::Legacy(_, l) => {
                let legacy = &def.legacy[l];
                let mut edits = vec![Edit::new(pspan, def.name.clone())];
                let mut form = format!("`{}`", def.name);
                if let Some(c) = comparison_attr {
                    let folded = crate::profile::names_fold(&c.value);
                    if let Some((old, new)) =
                        legacy.comparisons.iter().find(|(old, _)| *old == folded)
                    {
                        edits.push(Edit::new(c.value_span, new.clone()));
                        form = format!("`{}` with comparison `{new}`", def.name);
                        remapped = Some((old.clone(), new.clone()));
                    }
                }
                self.report(
                    Diagnostic::new(
                        codes::DEPRECATED_D0,
                        format!("parameter `{written}` is the D0 form of {form}"),
                        pspan,
                    )
                    .with_suggestion(
                        format!("write {form}"),
                        edits,
                        Applicability::MachineApplicable,
                    ),
                );
            }
            Found::Current(_) => {}
        }
        let Some(c) = comparison_attr else {
            self.missing_attribute(el, "comparison", "equal");
            return None;
        };
        let comparison = match (comparison(&c.value), &remapped) {
            (_, Some((_, new))) => match comparison(new) {
                Some(Written::Compare(cmp)) => cmp,
                _ => return None,
            },
            (Some(Written::Compare(cmp)), None) => cmp,
            (Some(Written::Legacy(cmp)), None) => {
                self.report(
                    Diagnostic::new(
                        codes::DEPRECATED_D0,
                        format!(
                            "comparison `{}` is the D0 form of `{}`",
                            c.value.trim(),
                            cmp.spelling()
                        ),
                        c.value_span,
                    )
                    .with_replacement(
                        format!("write `{}`", cmp.spelling()),
                        c.value_span,
                        cmp.spelling(),
                        Applicability::MachineApplicable,
                    ),
                );
                cmp
            }
            // Reported by `known_on_parameter` above.
            (Some(Written::Known), None) => return None,
            (None, None) => {
                let mut d = Diagnostic::new(
                    codes::UNKNOWN_COMPARISON,
                    format!("TML has no comparison `{}`", c.value.trim()),
                    c.value_span,
                );
                let all = Comparison::ALL.iter().map(|(_, s)| *s).chain(["known"]);
                if let Some(better) = crate::suggest::closest(&c.value, all) {
                    d = d.with_replacement(
                        format!("did you mean `{better}`?"),
                        c.value_span,
                        better,
                        Applicability::MaybeIncorrect,
                    );
                }
                self.report(d.with_note(format!(
                        "comparisons: {}, `known`",
                        Comparison::ALL
                            .iter()
                            .map(|(_, s)| format!("`{s}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                return None;
            }
        };
        if !self.comparison_fits(def.ty, comparison, c, &def.name, remapped.is_some()) {
            return None;
        }
        let Some(v) = value_attr else {
            self.missing_attribute(el, "value", "...");
            return None;
        };
        let value = self.condition_value(id, &v.value, v.value_span)?;
        Some(Condition::Compare {
            parameter: id,
            comparison,
            value,
            span: pspan.to(v.value_span),
        })
    }

    fn known_on_parameter(
        &mut self,
        parameter: &Attribute<'a>,
        c: &Attribute<'a>,
        in_profile: bool,
    ) {
        let written = parameter.value.trim();
        let (label, applicability) = if in_profile {
            ("a parameter is always known", Applicability::MaybeIncorrect)
        } else {
            (
                "the profile has no such parameter: this names a memory label",
                Applicability::MachineApplicable,
            )
        };
        self.report(
            Diagnostic::new(
                codes::KNOWN_ON_PARAMETER,
                "`known` tests a memory label, not a parameter",
                c.value_span,
            )
            .with_label(parameter.name_span, label)
            .with_replacement(
                format!("to test the label `{written}`, write `label`"),
                parameter.name_span,
                "label",
                applicability,
            ),
        );
    }

    fn comparison_fits(
        &mut self,
        ty: ParamType,
        cmp: Comparison,
        c: &Attribute<'a>,
        name: &str,
        remapped: bool,
    ) -> bool {
        use Comparison::*;
        let ordering = matches!(cmp, Less | LessOrEqual | Greater | GreaterOrEqual);
        let (fits, allowed) = match ty {
            ParamType::Number => (
                cmp != Includes,
                "equal, not equal to, less than, less than or equal to, greater than, greater than or equal to",
            ),
            ParamType::Set => (!ordering, "includes"),
            ParamType::Enum | ParamType::Bool | ParamType::Task => {
                (matches!(cmp, Equal | NotEqual), "equal, not equal to")
            }
        };
        if !fits {
            let kind = match ty {
                ParamType::Number => "a number",
                ParamType::Set => "a set of numbers",
                ParamType::Enum => "a word from a list",
                ParamType::Bool => "yes or no",
                ParamType::Task => "a task path",
            };
            let mut d = Diagnostic::new(
                codes::COMPARISON_TYPE,
                format!(
                    "`{name}` is {kind}: it cannot be compared with `{}`",
                    cmp.spelling()
                ),
                c.value_span,
            )
            .with_note(format!("`{name}` takes: {allowed}"));
            if ty != ParamType::Number && cmp == Includes {
                d = d.with_replacement(
                    "write `equal`",
                    c.value_span,
                    "equal",
                    Applicability::MaybeIncorrect,
                );
            }
            self.report(d);
            return false;
        }
        if ty == ParamType::Set && matches!(cmp, Equal | NotEqual) && !remapped {
            self.report(
                Diagnostic::new(codes::SET_EQUAL, format!("`{name}` is a set: `{}` compares the whole set with one value", cmp.spelling()), c.value_span)
                    .with_note("this holds only while exactly one marker is in view; `includes` holds whenever the value is among them".to_string())
                    .with_replacement("to test membership, write `includes`", c.value_span, "includes", Applicability::MaybeIncorrect),
            );
        }
        true
    }

    fn condition_value(&mut self, id: ParameterId, text: &str, span: Span) -> Option<CondValue> {
        let def = self.profile.parameter(id);
        match def.ty {
            ParamType::Number | ParamType::Set => match value::parse_number(text) {
                Ok(v) => {
                    self.range(def.min, def.max, v, span, || format!("`{}`", def.name));
                    Some(CondValue::Number(v))
                }
                Err(e) => {
                    self.report(
                        Diagnostic::new(
                            codes::EXPECTED_NUMBER,
                            format!(
                                "`{}` is compared with a number, not `{}`",
                                def.name,
                                text.trim()
                            ),
                            span,
                        )
                        .with_primary_message(e.describe()),
                    );
                    None
                }
            },
            ParamType::Enum => match value::match_enum(&def.values, text) {
                Some(i) => Some(CondValue::Enum(i)),
                None => {
                    self.enum_error(&def.name, &def.values, text, span);
                    None
                }
            },
            ParamType::Bool => match value::parse_yes_no(text) {
                Some(b) => Some(CondValue::Bool(b)),
                None => {
                    self.report(Diagnostic::new(
                        codes::EXPECTED_YES_NO,
                        format!("`{}` is `yes` or `no`, not `{}`", def.name, text.trim()),
                        span,
                    ));
                    None
                }
            },
            ParamType::Task => self.resolve(text, span).map(CondValue::Task),
        }
    }
}
