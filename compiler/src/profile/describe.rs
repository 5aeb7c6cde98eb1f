//! The profile's actions, arguments and parameters in words, for the tools that explain them to
//! an author: hover and completion in the language server, the annotations of `tmlc schema`.
//! One wording, so that the editor and the schema never tell two stories.

use super::{
    ArgType, Argument, Category, FlightClass, LabelUse, ParamType, Parameter, Profile, Source,
};

/// How a name or a value is set apart in the text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// In backticks, for Markdown.
    Markdown,
    /// As it is, for plain text.
    Plain,
}

impl Style {
    pub fn code(self, text: &str) -> String {
        match self {
            Style::Markdown => format!("`{text}`"),
            Style::Plain => text.to_string(),
        }
    }

    fn list(self, values: &[String]) -> String {
        values
            .iter()
            .map(|v| self.code(v))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

pub fn category(c: Category) -> &'static str {
    match c {
        Category::Translation => "translation",
        Category::Rotation => "rotation",
        Category::TakeoffLanding => "take-off and landing",
        Category::Manipulation => "manipulation",
        Category::Hover => "hovering",
        Category::Memory => "memory",
    }
}

pub fn flight(f: FlightClass) -> &'static str {
    match f {
        FlightClass::TakeOff => "takes off",
        FlightClass::Land => "lands",
        FlightClass::Airborne => "needs the vehicle in the air",
        FlightClass::Any => "on the ground or in the air",
    }
}

pub fn arg_type(t: ArgType) -> &'static str {
    match t {
        ArgType::Number => "number",
        ArgType::Integer => "whole number",
        ArgType::Point => "point (x, y, z)",
        ArgType::Enum => "word",
        ArgType::Bool => "yes or no",
        ArgType::Text => "text",
    }
}

pub fn param_type(t: ParamType) -> &'static str {
    match t {
        ParamType::Number => "number",
        ParamType::Set => "set of numbers",
        ParamType::Enum => "word",
        ParamType::Bool => "yes or no",
        ParamType::Task => "task path",
    }
}

pub fn source(s: Source) -> &'static str {
    match s {
        Source::Vehicle => "the vehicle",
        Source::CurrentTask => "the runtime: the task that is running",
        Source::ActionOutcome => "the runtime: the outcome, at the step an action ends",
        Source::ActionFailure => "the runtime: the reason, at the step an action fails",
    }
}

pub fn range(min: Option<f64>, max: Option<f64>) -> Option<String> {
    match (min, max) {
        (Some(a), Some(b)) => Some(format!("from {a} to {b}")),
        (Some(a), None) => Some(format!("at least {a}")),
        (None, Some(b)) => Some(format!("at most {b}")),
        (None, None) => None,
    }
}

/// An argument on one line: type, unit, required or default, values, range, memory.
pub fn argument_facts(arg: &Argument, style: Style) -> String {
    let mut facts = vec![arg_type(arg.ty).to_string()];
    if let Some(unit) = &arg.unit {
        facts.push(format!("in {unit}"));
    }
    if arg.required && arg.default.is_none() {
        facts.push("required".to_string());
    }
    if let Some(default) = &arg.default {
        facts.push(format!("default {}", style.code(default)));
    }
    if !arg.values.is_empty() {
        facts.push(format!("one of {}", style.list(&arg.values)));
    }
    facts.extend(range(arg.min, arg.max));
    match arg.label {
        LabelUse::Read => facts.push(format!("or a memory label ({})", style.code("label="))),
        LabelUse::Write => facts.push(format!(
            "memorizes under a label ({})",
            style.code("label=")
        )),
        LabelUse::None => {}
    }
    facts.join(", ")
}

/// A parameter on one line: type, unit, range, values, source, the skill that feeds it.
pub fn parameter_facts(profile: &Profile, p: &Parameter, style: Style) -> String {
    let mut facts = vec![param_type(p.ty).to_string()];
    if let Some(unit) = &p.unit {
        facts.push(format!("in {unit}"));
    }
    facts.extend(range(p.min, p.max));
    if !p.values.is_empty() {
        facts.push(format!("one of {}", style.list(&p.values)));
    }
    facts.push(format!("given by {}", source(p.source)));
    if let Some(skill) = p.skill {
        let name = &profile.skill(skill).name;
        facts.push(format!("fed by the skill {}", style.code(name)));
    }
    facts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn facts_read_the_same_in_both_styles_but_for_the_quotes() {
        let profile = Profile::builtin();
        let go = profile.action(super::super::ActionId(
            profile.find_action("GO_TO_POINT").unwrap().id(),
        ));
        let coordinates = &go.arguments[0];
        let markdown = argument_facts(coordinates, Style::Markdown);
        assert_eq!(
            markdown.replace('`', ""),
            argument_facts(coordinates, Style::Plain)
        );
        assert!(markdown.starts_with("point (x, y, z)"), "{markdown}");
        for p in &profile.parameters {
            let markdown = parameter_facts(&profile, p, Style::Markdown);
            assert_eq!(
                markdown.replace('`', ""),
                parameter_facts(&profile, p, Style::Plain)
            );
        }
    }
}
