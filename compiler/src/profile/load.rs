//! Loading a profile from TOML text, with diagnostics like a mission's: a syntax error, a key
//! or value of the wrong kind, or a contradiction (a name declared twice, a default that does
//! not fit its type) each point at the exact place in the file.

use super::file::{self, ArgType, ParamType, ProfileFile, Source};
use super::names::NameIndex;
use super::{
    Action, Argument, Behavior, LegacyAction, LegacyArgument, LegacyParameter, Parameter, Profile,
    Role, Skill, SkillId, behavior_load,
};
use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::span::Span;
use crate::value;
use toml::Spanned;

pub fn load(text: &str) -> Result<Profile, Vec<Diagnostic>> {
    if let Err(e) = text.parse::<toml::Table>() {
        return Err(vec![toml_error(codes::PROFILE_SYNTAX, text, &e)]);
    }
    let parsed: ProfileFile = match toml::from_str(text) {
        Ok(parsed) => parsed,
        Err(e) => return Err(vec![toml_error(codes::PROFILE_SCHEMA, text, &e)]),
    };
    let mut builder = Builder::default();
    let profile = builder.build(parsed);
    if builder.diagnostics.is_empty() {
        Ok(profile)
    } else {
        // Contradictions are about names and values: point inside their quotes.
        for d in &mut builder.diagnostics {
            d.primary.span = unquoted(text, d.primary.span);
        }
        Err(builder.diagnostics)
    }
}

/// A string's span without its quotes, as mission diagnostics point at attribute values.
fn unquoted(text: &str, span: Span) -> Span {
    let inner = text.get(span.range()).unwrap_or("");
    let quoted = inner.len() >= 2
        && [('"', '"'), ('\'', '\'')]
            .iter()
            .any(|&(a, b)| inner.starts_with(a) && inner.ends_with(b));
    if quoted {
        Span::new(span.start as usize + 1, span.end as usize - 1)
    } else {
        span
    }
}

fn toml_error(code: codes::Code, text: &str, e: &toml::de::Error) -> Diagnostic {
    let span = e
        .span()
        .map(|r| Span::new(r.start, r.end))
        .unwrap_or(Span::new(0, text.len().min(1)));
    let message = e.message().trim().to_string();
    let headline = if code == codes::PROFILE_SYNTAX {
        "the profile is not valid TOML"
    } else {
        "the profile has a key or value of the wrong kind"
    };
    Diagnostic::new(code, headline, span)
        .with_primary_message(message)
        .with_help("compare with the built-in profile: `tmlc --print-profile` writes it out")
}

pub(super) fn span_of<T>(s: &Spanned<T>) -> Span {
    let r = s.span();
    Span::new(r.start, r.end)
}

#[derive(Default)]
struct Builder {
    diagnostics: Vec<Diagnostic>,
}

impl Builder {
    fn invalid(&mut self, span: Span, message: String) {
        self.diagnostics
            .push(Diagnostic::new(codes::PROFILE_INVALID, message, span));
    }

    fn add_name(&mut self, index: &mut NameIndex, what: &str, name: &Spanned<String>, id: u32) {
        if name.get_ref().trim().is_empty() {
            self.invalid(span_of(name), format!("{what} name is empty"));
        } else if !index.add_current(name.get_ref().trim(), id) {
            self.invalid(
                span_of(name),
                format!("{what} `{}` is declared twice", name.get_ref()),
            );
        }
    }

    fn add_legacy(
        &mut self,
        index: &mut NameIndex,
        what: &str,
        name: &Spanned<String>,
        id: u32,
        legacy: usize,
    ) {
        if !index.add_legacy(name.get_ref().trim(), id, legacy) {
            self.invalid(
                span_of(name),
                format!("{what} `{}` is declared twice", name.get_ref()),
            );
        }
    }

    fn build(&mut self, parsed: ProfileFile) -> Profile {
        let vehicle = super::vehicle_load::vehicle(parsed.vehicle, &mut self.diagnostics);
        let mut skill_names = NameIndex::default();
        let mut skills = Vec::new();
        for (i, def) in parsed.skill.into_iter().enumerate() {
            let id = i as u32;
            self.add_name(&mut skill_names, "skill", &def.name, id);
            for alias in &def.aliases {
                self.add_name(&mut skill_names, "skill", alias, id);
            }
            for (l, legacy) in def.legacy.iter().enumerate() {
                self.add_legacy(&mut skill_names, "skill", legacy, id, l);
            }
            skills.push(Skill {
                name: def.name.into_inner().trim().to_string(),
                aliases: strings(def.aliases),
                legacy: strings(def.legacy),
                doc: def.doc,
            });
        }

        let mut parameter_names = NameIndex::default();
        let mut parameters = Vec::new();
        for (i, def) in parsed.parameter.into_iter().enumerate() {
            let id = i as u32;
            self.add_name(&mut parameter_names, "parameter", &def.name, id);
            for alias in &def.aliases {
                self.add_name(&mut parameter_names, "parameter", alias, id);
            }
            for (l, legacy) in def.legacy.iter().enumerate() {
                self.add_legacy(&mut parameter_names, "parameter", &legacy.name, id, l);
            }
            let ty = *def.ty.get_ref();
            if ty == ParamType::Enum && def.values.is_empty() {
                self.invalid(
                    span_of(&def.ty),
                    format!("enum parameter `{}` lists no `values`", def.name.get_ref()),
                );
            }
            self.check_range(def.min.as_ref(), def.max.as_ref());
            let source = self.source(&def);
            let skill = def
                .skill
                .as_ref()
                .and_then(|s| match skill_names.find(s.get_ref()) {
                    Some(super::Found::Current(id)) => Some(SkillId(id)),
                    _ => {
                        self.invalid(span_of(s), format!("unknown skill `{}`", s.get_ref()));
                        None
                    }
                });
            parameters.push(Parameter {
                name: def.name.into_inner().trim().to_string(),
                aliases: strings(def.aliases),
                legacy: def
                    .legacy
                    .into_iter()
                    .map(|l| LegacyParameter {
                        name: l.name.into_inner(),
                        comparisons: l.comparisons.into_iter().collect(),
                    })
                    .collect(),
                ty,
                values: def.values,
                unit: def.unit,
                min: def.min.map(Spanned::into_inner),
                max: def.max.map(Spanned::into_inner),
                skill,
                source,
                doc: def.doc,
            });
        }

        let mut action_names = NameIndex::default();
        let mut actions = Vec::new();
        for (i, def) in parsed.action.into_iter().enumerate() {
            let id = i as u32;
            self.add_name(&mut action_names, "action", &def.name, id);
            for alias in &def.aliases {
                self.add_name(&mut action_names, "action", alias, id);
            }
            for (l, legacy) in def.legacy.iter().enumerate() {
                self.add_legacy(&mut action_names, "action", &legacy.name, id, l);
            }
            actions.push(self.action(def));
        }

        Profile {
            name: parsed.profile.name,
            description: parsed.profile.description,
            actions,
            skills,
            parameters,
            vehicle,
            action_names,
            skill_names,
            parameter_names,
        }
    }

    fn action(&mut self, def: file::ActionDef) -> Action {
        let (known, category, default_flight) =
            behavior_load::behavior(&def, &mut self.diagnostics);
        // An unknown behaviour is reported; the action is read on as one that reads nothing.
        let behavior = known.unwrap_or(Behavior::Stabilize);
        let mut argument_names = NameIndex::default();
        let mut arguments = Vec::new();
        let mut role_spans = Vec::new();
        for (i, arg) in def.argument.into_iter().enumerate() {
            let id = i as u32;
            self.add_name(&mut argument_names, "argument", &arg.name, id);
            for alias in &arg.aliases {
                self.add_name(&mut argument_names, "argument", alias, id);
            }
            for (l, legacy) in arg.legacy.iter().enumerate() {
                self.add_legacy(&mut argument_names, "argument", &legacy.name, id, l);
            }
            let role = behavior_load::role(known, def.name.get_ref(), &arg, &mut self.diagnostics);
            role_spans.push(arg.role.as_ref().map(span_of));
            let mut argument = self.argument(arg);
            argument.role = role;
            arguments.push(argument);
        }
        if let Some(behavior) = known {
            behavior_load::complete(
                behavior,
                &def.name,
                &arguments,
                &role_spans,
                &mut self.diagnostics,
            );
        }
        let mut one_of = Vec::new();
        for group in def.one_of {
            let mut indices = Vec::new();
            for name in group {
                match argument_names.find(name.get_ref()) {
                    Some(super::Found::Current(id)) => indices.push(id as usize),
                    _ => self.invalid(
                        span_of(&name),
                        format!(
                            "`one_of` of action `{}` names unknown argument `{}`",
                            def.name.get_ref(),
                            name.get_ref()
                        ),
                    ),
                }
            }
            one_of.push(indices);
        }
        let mut legacy = Vec::new();
        for l in def.legacy {
            let mut set = Vec::new();
            for (name, value) in l.set {
                match argument_names.find(&name) {
                    Some(super::Found::Current(id)) => {
                        let arg = &arguments[id as usize];
                        if let Err(why) = check_value(arg, value.get_ref()) {
                            self.invalid(span_of(&value), why);
                        }
                        set.push((id as usize, value.into_inner()));
                    }
                    _ => self.invalid(
                        span_of(&l.name),
                        format!(
                            "legacy action `{}` sets unknown argument `{name}`",
                            l.name.get_ref()
                        ),
                    ),
                }
            }
            legacy.push(LegacyAction {
                name: l.name.into_inner(),
                set,
            });
        }
        Action {
            name: def.name.into_inner().trim().to_string(),
            aliases: strings(def.aliases),
            legacy,
            doc: def.doc,
            behavior,
            category,
            flight: def.flight.unwrap_or(default_flight),
            arguments,
            one_of,
            argument_names,
        }
    }

    /// A parameter's source, checked against its type: the runtime can only give values it has.
    fn source(&mut self, def: &file::ParameterDef) -> Source {
        let Some(source) = &def.source else {
            return Source::Vehicle;
        };
        let ty = *def.ty.get_ref();
        let has = |v: &str| def.values.iter().any(|x| x == v);
        let problem = match *source.get_ref() {
            Source::Vehicle => None,
            Source::CurrentTask if ty != ParamType::Task => Some("needs `type = \"task\"`"),
            Source::ActionOutcome
                if ty != ParamType::Enum || !has("success") || !has("failure") =>
            {
                Some("needs `type = \"enum\"` with the values `success` and `failure`")
            }
            Source::ActionFailure if ty != ParamType::Enum => Some("needs `type = \"enum\"`"),
            _ => None,
        };
        if let Some(problem) = problem {
            self.invalid(
                span_of(source),
                format!("parameter `{}`: this source {problem}", def.name.get_ref()),
            );
        }
        *source.get_ref()
    }

    fn argument(&mut self, def: file::ArgumentDef) -> Argument {
        let ty = *def.ty.get_ref();
        if ty == ArgType::Enum && def.values.is_empty() {
            self.invalid(
                span_of(&def.ty),
                format!("enum argument `{}` lists no `values`", def.name.get_ref()),
            );
        }
        self.check_range(def.min.as_ref(), def.max.as_ref());
        let mut argument = Argument {
            name: def.name.into_inner().trim().to_string(),
            aliases: strings(def.aliases),
            legacy: def
                .legacy
                .into_iter()
                .map(|l| LegacyArgument {
                    name: l.name.into_inner(),
                    value_is_label: l.value_is_label,
                })
                .collect(),
            ty,
            values: def.values,
            unit: def.unit,
            default: None,
            required: def.required,
            label: def.label,
            role: Role::Other,
            min: def.min.map(Spanned::into_inner),
            max: def.max.map(Spanned::into_inner),
            doc: def.doc,
        };
        // An enum without values is reported above: its default cannot be checked.
        if let Some(default) = def.default
            && !(ty == ArgType::Enum && argument.values.is_empty())
        {
            match check_value(&argument, default.get_ref()) {
                Ok(()) => argument.default = Some(default.into_inner()),
                Err(why) => self.invalid(span_of(&default), why),
            }
        }
        argument
    }

    /// `min` above `max`: shown at the `min` value, with the `max` value beside it.
    fn check_range(&mut self, min: Option<&Spanned<f64>>, max: Option<&Spanned<f64>>) {
        if let (Some(min), Some(max)) = (min, max)
            && min.get_ref() > max.get_ref()
        {
            let (low, high) = (min.get_ref(), max.get_ref());
            self.diagnostics.push(
                Diagnostic::new(
                    codes::PROFILE_INVALID,
                    format!("`min` ({low}) is greater than `max` ({high})"),
                    span_of(min),
                )
                .with_label(span_of(max), "`max` is here"),
            );
        }
    }
}

/// Whether a value text (a default, a legacy setting) fits an argument.
fn check_value(arg: &Argument, text: &str) -> Result<(), String> {
    let fits = match arg.ty {
        ArgType::Number => value::parse_number(text).is_ok(),
        ArgType::Integer => value::parse_number(text).is_ok_and(|v| v.fract() == 0.0),
        ArgType::Point => value::parse_point(text).is_ok(),
        ArgType::Enum => value::match_enum(&arg.values, text).is_some(),
        ArgType::Bool => value::parse_yes_no(text).is_some(),
        ArgType::Text => true,
    };
    if fits {
        Ok(())
    } else if arg.ty == ArgType::Enum {
        Err(format!(
            "`{text}` is not a value of argument `{}`, which takes one of: {}",
            arg.name,
            arg.values.join(", ")
        ))
    } else {
        let ty = format!("{:?}", arg.ty).to_lowercase();
        Err(format!(
            "`{text}` does not fit argument `{}` of type `{ty}`",
            arg.name
        ))
    }
}

fn strings(names: Vec<Spanned<String>>) -> Vec<String> {
    names.into_iter().map(Spanned::into_inner).collect()
}
