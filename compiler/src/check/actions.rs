//! Actions and their arguments: names from the profile, value types, required and exclusive
//! arguments, memory labels.

use super::labels::{LabelUse, UseKind};
use super::{Checker, Site};
use crate::codes;
use crate::diagnostic::{Applicability, Diagnostic, Edit};
use crate::fix::indent::{self, Child, Place};
use crate::mission::{Action, ArgValue, Argument, LabelId};
use crate::profile::{self, ActionId, ArgType, Found, LabelUse as LabelRule};
use crate::span::Span;
use crate::syntax::{Attribute, ElementId};
use crate::value::{self, PointError};

/// The arguments given to one action, valid or not, with where each was named.
type Present = smallvec::SmallVec<[(usize, Span); 4]>;

impl<'d, 'a> Checker<'d, 'a> {
    pub(super) fn action(
        &mut self,
        el: ElementId,
        adopted: &[ElementId],
        site: Site,
    ) -> Option<Action> {
        self.check_attributes(el);
        let name = self.attr(el, "name")?;
        let (written, name_span) = (name.value.trim(), name.value_span);
        let found = match self.profile.find_action(written) {
            Some(found) => found,
            None => {
                let mut d = Diagnostic::new(
                    codes::UNKNOWN_ACTION,
                    format!("the vehicle profile has no action `{written}`"),
                    name_span,
                );
                if let Some(better) = self.profile.action_names.closest(written) {
                    d = d.with_replacement(
                        format!("did you mean `{better}`?"),
                        name_span,
                        better,
                        Applicability::MaybeIncorrect,
                    );
                }
                self.report(d.with_note(format!(
                        "the profile `{}` has: {}",
                        self.profile.name,
                        self.profile
                            .actions
                            .iter()
                            .map(|a| a.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                return None;
            }
        };
        let id = ActionId(found.id());
        let def = self.profile.action(id);
        let mut arguments: smallvec::SmallVec<[Argument; 2]> = smallvec::SmallVec::new();
        match found {
            Found::Case(..) => self.report(
                Diagnostic::new(
                    codes::NAME_CASE,
                    format!("action `{written}` is spelt `{}`", def.name),
                    name_span,
                )
                .with_replacement(
                    format!("write `{}`", def.name),
                    name_span,
                    def.name.clone(),
                    Applicability::MachineApplicable,
                ),
            ),
            Found::Legacy(_, l) => {
                let legacy = &def.legacy[l];
                for (index, text) in &legacy.set {
                    if let Some(value) = self.implied_value(&def.arguments[*index], text) {
                        arguments.push(Argument {
                            index: *index,
                            value,
                            span: name_span,
                        });
                    }
                }
                self.legacy_action(el, written, def, l);
            }
            Found::Current(_) => {}
        }
        let mut elements = self.children(el);
        elements.extend_from_slice(adopted);
        let mut present: Present = arguments.iter().map(|a| (a.index, a.span)).collect();
        for arg in elements {
            if let Some(argument) = self.argument(arg, def, &mut present, site) {
                arguments.push(argument);
            }
        }
        self.required_arguments(el, def, &present, name_span);
        Some(Action {
            action: id,
            span: self.doc.element(el).span,
            name_span,
            arguments,
        })
    }

    fn implied_value(&self, arg: &profile::Argument, text: &str) -> Option<ArgValue> {
        match arg.ty {
            ArgType::Enum => value::match_enum(&arg.values, text).map(ArgValue::Enum),
            ArgType::Bool => value::parse_yes_no(text).map(ArgValue::Bool),
            ArgType::Number | ArgType::Integer => {
                value::parse_number(text).ok().map(ArgValue::Number)
            }
            ArgType::Point => value::parse_point(text).ok().map(ArgValue::Point),
            ArgType::Text => Some(ArgValue::Text(text.to_string())),
        }
    }

    /// TML0206 for a D0 action name, with the fix that renames it and adds the arguments the old
    /// name implied (those the action does not give already).
    fn legacy_action(&mut self, el: ElementId, written: &str, def: &profile::Action, l: usize) {
        let name_span = self
            .attr(el, "name")
            .map(|a| a.value_span)
            .unwrap_or(self.doc.element(el).name_span);
        let given: Vec<usize> = self
            .doc
            .children(el)
            .filter(|&c| self.name(c) == "argument")
            .filter_map(|c| self.attr(c, "name"))
            .filter_map(|a| def.find_argument(a.value.trim()))
            .map(|f| f.id() as usize)
            .collect();
        let args: Vec<String> = def.legacy[l]
            .set
            .iter()
            .filter(|(i, _)| !given.contains(i))
            .map(|(i, v)| {
                format!(
                    "<argument name=\"{}\" value=\"{v}\"/>",
                    def.arguments[*i].name
                )
            })
            .collect();
        let mut edits = vec![Edit::new(name_span, def.name.clone())];
        let form = if args.is_empty() {
            format!("`{}`", def.name)
        } else {
            let children: Vec<Child> = args.iter().map(|a| Child::new(a)).collect();
            edits.push(indent::insert_children(
                self.doc,
                self.layout(),
                el,
                Place::First,
                &children,
            ));
            format!("`{}` with `{}`", def.name, args.concat())
        };
        edits.sort_by_key(|e| e.span.start);
        self.report(
            Diagnostic::new(
                codes::DEPRECATED_D0,
                format!("action `{written}` is the D0 form of {form}"),
                name_span,
            )
            .with_suggestion(
                format!("write {form}"),
                edits,
                Applicability::MachineApplicable,
            ),
        );
    }

    fn argument(
        &mut self,
        el: ElementId,
        def: &'d profile::Action,
        present: &mut Present,
        site: Site,
    ) -> Option<Argument> {
        self.check_attributes(el);
        let name = self.attr(el, "name")?;
        let (written, name_span) = (name.value.trim(), name.value_span);
        let Some(found) = def.find_argument(written) else {
            let mut d = Diagnostic::new(
                codes::UNKNOWN_ARGUMENT,
                format!("action `{}` takes no argument `{written}`", def.name),
                name_span,
            );
            if let Some(better) = def.argument_names.closest(written) {
                d = d.with_replacement(
                    format!("did you mean `{better}`?"),
                    name_span,
                    better,
                    Applicability::MaybeIncorrect,
                );
            }
            d = d.with_note(if def.arguments.is_empty() {
                format!("`{}` takes no arguments", def.name)
            } else {
                format!(
                    "`{}` takes: {}",
                    def.name,
                    def.arguments
                        .iter()
                        .map(|a| format!("`{}`", a.name))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            });
            self.report(d);
            return None;
        };
        let index = found.id() as usize;
        let arg = &def.arguments[index];
        let value_attr = self.attr(el, "value");
        let label_attr = self.attr(el, "label");
        let mut value_is_label = false;
        match found {
            Found::Case(..) => self.report(
                Diagnostic::new(
                    codes::NAME_CASE,
                    format!("argument `{written}` is spelt `{}`", arg.name),
                    name_span,
                )
                .with_replacement(
                    format!("write `{}`", arg.name),
                    name_span,
                    arg.name.clone(),
                    Applicability::MachineApplicable,
                ),
            ),
            Found::Legacy(_, l) => {
                value_is_label = arg.legacy[l].value_is_label;
                let mut edits = vec![Edit::new(name_span, arg.name.clone())];
                let mut form = format!("`name=\"{}\"`", arg.name);
                let mut applicability = Applicability::MachineApplicable;
                if value_is_label && let Some(v) = value_attr {
                    edits.push(Edit::new(v.name_span, "label"));
                    form = format!("`name=\"{}\" label=\"{}\"`", arg.name, v.value.trim());
                    // D0 knew no `label`: one written beside it is read as nothing.
                    if label_attr.is_some() {
                        applicability = Applicability::MaybeIncorrect;
                    }
                }
                self.report(
                    Diagnostic::new(
                        codes::DEPRECATED_D0,
                        format!("argument `{written}` is the D0 form of {form}"),
                        name_span,
                    )
                    .with_suggestion(
                        format!("write {form}"),
                        edits,
                        applicability,
                    ),
                );
            }
            Found::Current(_) => {}
        }
        if let Some(&(_, previous)) = present.iter().find(|g| g.0 == index) {
            let mut d = Diagnostic::new(
                codes::DUPLICATE_ARGUMENT,
                format!("argument `{}` is given twice", arg.name),
                name_span,
            )
            .with_label(previous, "first given here")
            .with_replacement(
                "remove this one",
                self.doc.element(el).span,
                "",
                Applicability::MaybeIncorrect,
            );
            if written != arg.name {
                d = d.with_note(format!("`{written}` is another name of `{}`", arg.name));
            }
            self.report(d);
            return None;
        }
        present.push((index, name_span));
        let (label_attr, value_attr) = if value_is_label {
            (value_attr, None)
        } else {
            (label_attr, value_attr)
        };
        match (value_attr, label_attr) {
            (Some(v), Some(l)) => {
                self.report(
                    Diagnostic::new(codes::VALUE_AND_LABEL, "an argument has both `value` and `label`", l.name_span)
                        .with_label(v.name_span, "`value` given here")
                        .with_help("`value` gives the argument itself; `label` names a memorized point: keep one"),
                );
                // The label still counts as used, so that it is not also reported as never read.
                if arg.label != LabelRule::None {
                    self.label_use(arg, l, site);
                }
                None
            }
            (None, None) => {
                self.report(
                    Diagnostic::new(
                        codes::VALUE_AND_LABEL,
                        format!("argument `{}` has neither `value` nor `label`", arg.name),
                        self.doc.element(el).name_span,
                    )
                    .with_help(
                        "add value=\"...\" or, for a memorized point, label=\"...\"".to_string(),
                    ),
                );
                None
            }
            (None, Some(l)) => {
                let label = self.label_use(arg, l, site);
                Some(Argument {
                    index,
                    value: ArgValue::Label(label),
                    span: l.value_span,
                })
            }
            (Some(v), None) => {
                if arg.label == LabelRule::Write {
                    // A value that reads as a name is the label meant (surely); a point or a
                    // number is a value misplaced, and `label` only maybe what is wanted.
                    let name = value::reads_as_name(&v.value);
                    self.report(
                        Diagnostic::new(
                            codes::EXPECTED_LABEL,
                            format!(
                                "`{}` of `{}` stores a point: it takes a `label`",
                                arg.name, def.name
                            ),
                            v.name_span,
                        )
                        .with_replacement(
                            "write `label`",
                            v.name_span,
                            "label",
                            if name {
                                Applicability::MachineApplicable
                            } else {
                                Applicability::MaybeIncorrect
                            },
                        ),
                    );
                    // Read as the label the fix writes, so that its reads are not reported.
                    if name {
                        self.label_use(arg, v, site);
                    }
                    return None;
                }
                let value = self.typed_value(
                    arg,
                    &v.value,
                    v.value_span,
                    matches!(v.value, std::borrow::Cow::Borrowed(_)),
                )?;
                Some(Argument {
                    index,
                    value,
                    span: v.value_span,
                })
            }
        }
    }

    /// Records a `label` attribute as a read or a write of memory, as the argument allows.
    fn label_use(&mut self, arg: &'d profile::Argument, l: &Attribute<'a>, site: Site) -> LabelId {
        let kind = match arg.label {
            LabelRule::Write => UseKind::Write,
            LabelRule::Read => UseKind::Read,
            LabelRule::None => UseKind::ReadForbidden(arg),
        };
        let label = self.label(&l.value, l.value_span);
        self.label_uses.push(LabelUse {
            label,
            span: l.value_span,
            attr_span: l.name_span,
            kind,
            site,
        });
        label
    }

    /// Parses an argument value by its profile type; reports and gives None when it does not fit.
    fn typed_value(
        &mut self,
        arg: &profile::Argument,
        text: &str,
        span: Span,
        exact_offsets: bool,
    ) -> Option<ArgValue> {
        let unit = || {
            arg.unit
                .as_deref()
                .map(|u| format!(" ({u})"))
                .unwrap_or_default()
        };
        match arg.ty {
            ArgType::Number | ArgType::Integer => match value::parse_number(text) {
                Ok(v) if arg.ty == ArgType::Integer && v.fract() != 0.0 => {
                    self.report(Diagnostic::new(
                        codes::EXPECTED_NUMBER,
                        format!("`{}` takes a whole number, not `{}`", arg.name, text.trim()),
                        span,
                    ));
                    None
                }
                Ok(v) => {
                    self.range(arg.min, arg.max, v, span, || {
                        format!("`{}`{}", arg.name, unit())
                    });
                    Some(ArgValue::Number(v))
                }
                Err(e) => {
                    self.report(
                        Diagnostic::new(
                            codes::EXPECTED_NUMBER,
                            format!(
                                "`{}` takes a number{}, not `{}`",
                                arg.name,
                                unit(),
                                text.trim()
                            ),
                            span,
                        )
                        .with_primary_message(e.describe()),
                    );
                    None
                }
            },
            ArgType::Point => match value::parse_point(text) {
                Ok(p) => Some(ArgValue::Point(p)),
                Err(e) => {
                    self.point_error(arg, text, span, e, exact_offsets);
                    None
                }
            },
            ArgType::Enum => match value::match_enum(&arg.values, text) {
                Some(i) => Some(ArgValue::Enum(i)),
                None => {
                    self.enum_error(&arg.name, &arg.values, text, span);
                    None
                }
            },
            ArgType::Bool => match value::parse_yes_no(text) {
                Some(b) => Some(ArgValue::Bool(b)),
                None => {
                    self.report(Diagnostic::new(
                        codes::EXPECTED_YES_NO,
                        format!("`{}` takes `yes` or `no`, not `{}`", arg.name, text.trim()),
                        span,
                    ));
                    None
                }
            },
            ArgType::Text => Some(ArgValue::Text(text.to_string())),
        }
    }

    pub(super) fn range(
        &mut self,
        min: Option<f64>,
        max: Option<f64>,
        v: f64,
        span: Span,
        what: impl FnOnce() -> String,
    ) {
        let below = min.is_some_and(|m| v < m);
        let above = max.is_some_and(|m| v > m);
        if below || above {
            let bounds = match (min, max) {
                (Some(a), Some(b)) => format!("between {a} and {b}"),
                (Some(a), None) => format!("at least {a}"),
                (None, Some(b)) => format!("at most {b}"),
                (None, None) => unreachable!("a bound was crossed"),
            };
            self.report(
                Diagnostic::new(
                    codes::OUT_OF_RANGE,
                    format!("{} must be {bounds}, not {v}", what()),
                    span,
                )
                .with_primary_message(if below {
                    "too small"
                } else {
                    "too large"
                }),
            );
        }
    }

    pub(super) fn enum_error(&mut self, what: &str, values: &[String], text: &str, span: Span) {
        let mut d = Diagnostic::new(
            codes::INVALID_ENUM,
            format!("`{}` is not a value of `{what}`", text.trim()),
            span,
        );
        if let Some(better) = crate::suggest::closest(text, values.iter().map(String::as_str)) {
            d = d.with_replacement(
                format!("did you mean `{better}`?"),
                span,
                better,
                Applicability::MaybeIncorrect,
            );
        }
        self.report(d.with_note(format!("`{what}` takes one of: {}", values.join(", "))));
    }

    fn point_error(
        &mut self,
        arg: &profile::Argument,
        text: &str,
        span: Span,
        e: PointError,
        exact: bool,
    ) {
        let what = format!("`{}` takes a point (x, y, z)", arg.name);
        let d = match e {
            PointError::Brackets => {
                let trimmed = text.trim();
                let d = Diagnostic::new(
                    codes::MALFORMED_POINT,
                    format!("{what}, written in parentheses"),
                    span,
                )
                .with_primary_message("brackets, as D3 wrote points");
                with_point_fix(d, format!("({})", &trimmed[1..trimmed.len() - 1]), span)
            }
            PointError::NotParenthesized => {
                let d = Diagnostic::new(
                    codes::MALFORMED_POINT,
                    format!("{what}, not `{}`", text.trim()),
                    span,
                );
                with_point_fix(d, format!("({})", text.trim()), span)
            }
            PointError::Arity(n) => Diagnostic::new(
                codes::MALFORMED_POINT,
                format!("{what}: three numbers, not {n}"),
                span,
            )
            .with_primary_message(format!("{n} component{}", if n == 1 { "" } else { "s" }))
            .with_help("a point has x, y and z, in metres"),
            PointError::Component(i, range, err) => {
                let sub = if exact {
                    Span::new(
                        span.start as usize + range.start,
                        span.start as usize + range.end,
                    )
                } else {
                    span
                };
                Diagnostic::new(
                    codes::MALFORMED_POINT,
                    format!(
                        "{what}: its {} component is not a number",
                        ["x", "y", "z"][i]
                    ),
                    sub,
                )
                .with_primary_message(err.describe())
            }
        };
        self.report(d);
    }

    fn required_arguments(
        &mut self,
        el: ElementId,
        def: &profile::Action,
        given: &[(usize, Span)],
        span: Span,
    ) {
        let has = |i: usize| given.iter().any(|g| g.0 == i);
        for (i, arg) in def.arguments.iter().enumerate() {
            if arg.required && arg.default.is_none() && !has(i) {
                let d = Diagnostic::new(
                    codes::MISSING_ARGUMENT,
                    format!("action `{}` needs the argument `{}`", def.name, arg.name),
                    span,
                );
                let d = self.with_arguments(d, el, def, &[i]);
                self.report(d);
            }
        }
        self.one_of(el, def, given, span);
    }

    /// `d` with the suggestion that adds the arguments `args` to the action `el`, each with its
    /// value (or label) left for the author to write.
    fn with_arguments(
        &self,
        d: Diagnostic,
        el: ElementId,
        def: &profile::Action,
        args: &[usize],
    ) -> Diagnostic {
        let texts: Vec<(String, usize)> = args
            .iter()
            .map(|&i| {
                let arg = &def.arguments[i];
                let attribute = if arg.label == LabelRule::Write {
                    "label"
                } else {
                    "value"
                };
                let text = format!("<argument name=\"{}\" {attribute}=\"\"/>", arg.name);
                let value = text.len() - "\"/>".len();
                (text, value)
            })
            .collect();
        let children: Vec<Child> = texts
            .iter()
            .map(|(text, value)| Child {
                text,
                placeholders: std::iter::once(*value..*value).collect(),
            })
            .collect();
        let edit = indent::insert_children(self.doc, self.layout(), el, Place::Last, &children);
        let names: Vec<String> = args
            .iter()
            .map(|&i| {
                let arg = &def.arguments[i];
                let unit = arg.unit.as_deref().map(|u| format!(" (in {u})"));
                format!("`{}`{}", arg.name, unit.unwrap_or_default())
            })
            .collect();
        let what = if args.len() == 1 {
            "its value"
        } else {
            "their values"
        };
        d.with_suggestion(
            format!("add {} and write {what}", names.join(" and ")),
            vec![edit],
            Applicability::HasPlaceholders,
        )
    }

    fn one_of(
        &mut self,
        el: ElementId,
        def: &profile::Action,
        given: &[(usize, Span)],
        span: Span,
    ) {
        if def.one_of.is_empty() {
            return;
        }
        let alternative_of = |index: usize| def.one_of.iter().position(|alt| alt.contains(&index));
        let mut first: Option<&(usize, Span)> = None;
        for g in given {
            let Some(alt) = alternative_of(g.0) else {
                continue;
            };
            match first {
                None => first = Some(g),
                Some(f) if alternative_of(f.0) != Some(alt) => {
                    self.report(
                        Diagnostic::new(
                            codes::CONFLICTING_ARGUMENTS,
                            format!(
                                "`{}` and `{}` of `{}` exclude each other",
                                def.arguments[f.0].name, def.arguments[g.0].name, def.name
                            ),
                            g.1,
                        )
                        .with_label(f.1, "given here first")
                        .with_help("keep one of them"),
                    );
                    return;
                }
                _ => {}
            }
        }
        let describe = |alt: &Vec<usize>| {
            alt.iter()
                .map(|&i| format!("`{}`", def.arguments[i].name))
                .collect::<Vec<_>>()
                .join(" with ")
        };
        match first.and_then(|f| alternative_of(f.0)) {
            // An alternative of no argument (`one_of = [[], ["coordinates"]]`, which the profile
            // reader lets through) is the one taken when none of the others is given.
            None if def.one_of.iter().any(Vec::is_empty) => {}
            None => {
                let options = def
                    .one_of
                    .iter()
                    .map(describe)
                    .collect::<Vec<_>>()
                    .join(", or ");
                let mut d = Diagnostic::new(
                    codes::MISSING_ARGUMENT,
                    format!("action `{}` needs {options}", def.name),
                    span,
                );
                // One suggestion per alternative, of the arguments it cannot do without.
                for alt in &def.one_of {
                    let needed: Vec<usize> = alt
                        .iter()
                        .copied()
                        .filter(|&i| def.arguments[i].default.is_none())
                        .collect();
                    let args = if needed.is_empty() {
                        &alt[..1]
                    } else {
                        &needed
                    };
                    d = self.with_arguments(d, el, def, args);
                }
                self.report(d);
            }
            Some(alt) => {
                for &i in &def.one_of[alt] {
                    if !given.iter().any(|g| g.0 == i) && def.arguments[i].default.is_none() {
                        let d = Diagnostic::new(
                            codes::MISSING_ARGUMENT,
                            format!(
                                "action `{}` needs `{}` together with {}",
                                def.name,
                                def.arguments[i].name,
                                describe(&def.one_of[alt])
                            ),
                            span,
                        );
                        let d = self.with_arguments(d, el, def, &[i]);
                        self.report(d);
                    }
                }
            }
        }
    }
}

/// Offers `fixed` as the replacement when it is a valid point, and a general help otherwise.
fn with_point_fix(d: Diagnostic, fixed: String, span: Span) -> Diagnostic {
    if value::parse_point(&fixed).is_ok() {
        d.with_replacement(
            format!("write `{fixed}`"),
            span,
            fixed,
            Applicability::MachineApplicable,
        )
    } else {
        d.with_help("write three numbers in parentheses, as in (1.0, 2.0, 1.5)")
    }
}

#[cfg(test)]
mod tests {
    use crate::check::check_source;
    use crate::limits::InputLimits;
    use crate::profile;

    /// Found by the `profile_values` fuzz target: a profile whose `one_of` has an alternative of
    /// no argument loads, and a mission giving none of the arguments made the checker panic
    /// building the suggestion for that alternative (`&alt[..1]` of an empty list).
    #[test]
    fn a_one_of_alternative_of_no_argument_is_taken_when_nothing_is_given() {
        let profile = profile::load(
            "[profile]\nname = \"one-of\"\n\n[[action]]\nname = \"GO_TO_POINT\"\n\
             behavior = \"go_to_point\"\none_of = [[], [\"coordinates\"]]\n\n\
             [[action.argument]]\nname = \"coordinates\"\ntype = \"point\"\nrole = \"point\"\n",
        )
        .expect("the profile loads");
        let mission = "<mission name=\"m\"><task name=\"t\"><action name=\"GO_TO_POINT\"/>\
                       </task></mission>";
        let checked = check_source(mission, &profile, &InputLimits::default());
        let codes: Vec<String> = checked
            .diagnostics
            .iter()
            .map(|d| d.code.to_string())
            .collect();
        assert!(checked.mission.is_some(), "{codes:?}");
        // Given, the other alternative's argument is checked as ever.
        let given = mission.replace(
            "<action name=\"GO_TO_POINT\"/>",
            "<action name=\"GO_TO_POINT\"><argument name=\"coordinates\" value=\"(1, 2, 1)\"/></action>",
        );
        let checked = check_source(&given, &profile, &InputLimits::default());
        assert!(checked.mission.is_some(), "{:?}", checked.diagnostics);
    }
}
