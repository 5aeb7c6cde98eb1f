//! The interpreter's timeline: for each step, the status of the running action and the parameter
//! values the vehicle reports (the reference's environment; `tmlrt`'s scripts of docs/script.md
//! are another format, for the VM). A timeline is TOML, so tests read as data:
//!
//! ```toml
//! [[step]]                      # step 0: the mission starts
//! set = { BATTERY_CHARGE_PERCENTAGE = 90 }
//! [[step]]
//! action = "running"
//! repeat = 3                    # steps 1, 2, 3
//! [[step]]
//! action = "failed"
//! reason = "timeout"
//! set = { RECOGNIZED_ARUCO_MARKERS = [1, 4], "Item A found" = "yes" }
//! ```
//!
//! Values persist until set again (`"none"` clears one). After the last step every action is
//! `done` and the values stay as they were. The full format is in `docs/semantics.md`
//! ("The scripted environment"). A script is checked against the profile: an unknown parameter,
//! a value of the wrong type or outside the parameter's range, a parameter the runtime gives
//! (`CURRENT_TASK`, `action confirmation`, `ACTION_FAILURE`), an unknown status, a `reason`
//! without `failed`, and `repeat = 0` are errors with the span of the offending text.

use crate::profile::{ParamType, ParameterId, Profile, Source};
use crate::span::Span;
use crate::value;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt;

/// The status of the running action, as the vehicle reports it at a step.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Status {
    Running,
    Done,
    /// Failed, with the vehicle's reason (matched against `action_failure` parameters' values).
    Failed(String),
}

/// A parameter's value.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    Number(f64),
    /// Sorted, without duplicates.
    Set(Vec<f64>),
    /// Index into the parameter's `values`.
    Enum(usize),
    Bool(bool),
}

/// One scripted step (or `repeat` identical steps).
#[derive(Debug, Clone)]
pub struct Step {
    pub status: Status,
    /// Assignments made at this step; `None` clears the value.
    pub set: Vec<(ParameterId, Option<ParamValue>)>,
    pub repeat: u32,
}

#[derive(Debug, Clone, Default)]
pub struct Timeline {
    pub steps: Vec<Step>,
}

/// What the environment reports at one step.
pub struct Observation<'a> {
    pub status: &'a Status,
    /// By parameter id; `None` for no value.
    pub values: &'a [Option<ParamValue>],
}

/// An environment the interpreter can run against: the script, or (later) a simulator.
pub trait Environment {
    fn observe(&mut self, step: u64) -> Observation<'_>;
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TimelineError {
    pub message: String,
    /// Bytes in the script's text.
    pub span: Span,
}

impl fmt::Display for TimelineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for TimelineError {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScriptFile {
    #[serde(default)]
    step: Vec<StepDef>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StepDef {
    #[serde(default)]
    action: Option<toml::Spanned<String>>,
    #[serde(default)]
    reason: Option<toml::Spanned<String>>,
    #[serde(default)]
    set: BTreeMap<toml::Spanned<String>, toml::Spanned<toml::Value>>,
    #[serde(default)]
    repeat: Option<toml::Spanned<u32>>,
}

fn span_of<T>(s: &toml::Spanned<T>) -> Span {
    let r = s.span();
    Span::new(r.start, r.end)
}

fn error(message: impl Into<String>, span: Span) -> TimelineError {
    TimelineError {
        message: message.into(),
        span,
    }
}

impl Timeline {
    /// Reads a script, naming parameters and values by the profile's vocabulary.
    pub fn parse(text: &str, profile: &Profile) -> Result<Timeline, TimelineError> {
        let file: ScriptFile = toml::from_str(text).map_err(|e| {
            let span = e
                .span()
                .map_or(Span::default(), |r| Span::new(r.start, r.end));
            error(format!("invalid script: {}", e.message()), span)
        })?;
        let mut steps = Vec::with_capacity(file.step.len());
        for def in file.step {
            steps.push(step(def, profile)?);
        }
        Ok(Timeline { steps })
    }

    /// The script as an environment.
    pub fn environment(&self, profile: &Profile) -> Scripted<'_> {
        Scripted {
            script: self,
            values: vec![None; profile.parameters.len()],
            index: 0,
            left: self.steps.first().map_or(0, |s| s.repeat),
            done: Status::Done,
        }
    }
}

fn step(def: StepDef, profile: &Profile) -> Result<Step, TimelineError> {
    let status = match def
        .action
        .as_ref()
        .map(|a| (a.get_ref().as_str(), span_of(a)))
    {
        None | Some(("done", _)) => Status::Done,
        Some(("running", _)) => Status::Running,
        Some(("failed", _)) => Status::Failed(reason(def.reason.as_ref(), profile)),
        Some((other, span)) => {
            return Err(error(
                format!("unknown action status `{other}`: expected `running`, `done` or `failed`"),
                span,
            ));
        }
    };
    if let (Some(reason), false) = (&def.reason, matches!(status, Status::Failed(_))) {
        return Err(error(
            "`reason` is given only with `action = \"failed\"`",
            span_of(reason),
        ));
    }
    let repeat = match &def.repeat {
        Some(r) if *r.get_ref() == 0 => {
            return Err(error("`repeat` must be at least 1", span_of(r)));
        }
        Some(r) => *r.get_ref(),
        None => 1,
    };
    let mut set = Vec::with_capacity(def.set.len());
    for (name, value) in &def.set {
        let id = profile
            .find_parameter(name.get_ref())
            .ok_or_else(|| {
                error(
                    format!("unknown parameter `{}`", name.get_ref()),
                    span_of(name),
                )
            })?
            .id();
        let parameter = profile.parameter(ParameterId(id));
        if parameter.source != Source::Vehicle {
            return Err(error(
                format!(
                    "`{}` is given by the runtime, not by the vehicle: a script cannot set it",
                    parameter.name
                ),
                span_of(name),
            ));
        }
        let v = param_value(parameter, value.get_ref()).map_err(|m| error(m, span_of(value)))?;
        set.push((ParameterId(id), v));
    }
    Ok(Step {
        status,
        set,
        repeat,
    })
}

/// A failure's reason, `general` when none is given; spelt as the profile's `action_failure`
/// parameter spells it when it is one of its values. Any other word is kept: the vehicle may give
/// a reason the profile does not know, and `ACTION_FAILURE` then has no value (S6d).
fn reason(given: Option<&toml::Spanned<String>>, profile: &Profile) -> String {
    let word = given.map_or("general", |r| r.get_ref().as_str());
    profile
        .parameters
        .iter()
        .filter(|p| p.source == Source::ActionFailure)
        .find_map(|p| value::match_enum(&p.values, word).map(|i| p.values[i].clone()))
        .unwrap_or_else(|| word.to_string())
}

fn param_value(
    parameter: &crate::profile::Parameter,
    value: &toml::Value,
) -> Result<Option<ParamValue>, String> {
    use toml::Value as V;
    if value.as_str() == Some("none") {
        return Ok(None);
    }
    let number = |v: &V| match v {
        V::Integer(i) => Some(*i as f64),
        V::Float(f) if f.is_finite() => Some(*f),
        V::String(s) => value::parse_number(s).ok(),
        _ => None,
    };
    let wrong = |expected: &str| format!("`{}` takes {expected}", parameter.name);
    let in_range = |x: f64| {
        let low = parameter.min.is_none_or(|min| x >= min);
        let high = parameter.max.is_none_or(|max| x <= max);
        if low && high {
            Ok(x)
        } else {
            Err(format!(
                "{x} is outside the range of `{}`: {} to {}",
                parameter.name,
                parameter.min.map_or("any".into(), |m| m.to_string()),
                parameter.max.map_or("any".into(), |m| m.to_string())
            ))
        }
    };
    let v = match parameter.ty {
        ParamType::Number => {
            ParamValue::Number(in_range(number(value).ok_or_else(|| wrong("a number"))?)?)
        }
        ParamType::Set => {
            let items = match value {
                V::Array(items) => items.iter().map(number).collect::<Option<Vec<f64>>>(),
                other => number(other).map(|x| vec![x]),
            };
            let mut items = items.ok_or_else(|| wrong("an array of numbers"))?;
            for x in &items {
                in_range(*x)?;
            }
            items.sort_by(f64::total_cmp);
            items.dedup();
            ParamValue::Set(items)
        }
        ParamType::Bool => match value {
            V::Boolean(b) => ParamValue::Bool(*b),
            V::String(s) => {
                ParamValue::Bool(value::parse_yes_no(s).ok_or_else(|| wrong("`yes` or `no`"))?)
            }
            _ => return Err(wrong("`yes` or `no`")),
        },
        ParamType::Enum => {
            let word = value.as_str().ok_or_else(|| wrong("a word"))?;
            let index = value::match_enum(&parameter.values, word).ok_or_else(|| {
                format!(
                    "`{}` takes one of: {}",
                    parameter.name,
                    parameter.values.join(", ")
                )
            })?;
            ParamValue::Enum(index)
        }
        ParamType::Task => return Err(wrong("no value from a script")),
    };
    Ok(Some(v))
}

/// A script being played.
pub struct Scripted<'a> {
    script: &'a Timeline,
    values: Vec<Option<ParamValue>>,
    index: usize,
    /// Repetitions left of `script.steps[index]`, including the current one.
    left: u32,
    done: Status,
}

impl Environment for Scripted<'_> {
    fn observe(&mut self, _step: u64) -> Observation<'_> {
        let Some(step) = self.script.steps.get(self.index) else {
            return Observation {
                status: &self.done,
                values: &self.values,
            };
        };
        if self.left == step.repeat {
            for (id, v) in &step.set {
                self.values[id.0 as usize] = v.clone();
            }
        }
        self.left -= 1;
        let status = &step.status;
        if self.left == 0 {
            self.index += 1;
            self.left = self.script.steps.get(self.index).map_or(0, |s| s.repeat);
        }
        Observation {
            status,
            values: &self.values,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Timeline, TimelineError> {
        Timeline::parse(text, &Profile::builtin())
    }

    /// The error, with the text its span covers.
    fn fails(text: &str) -> (String, &str) {
        let e = parse(text).expect_err("the script is invalid");
        let (start, end) = (e.span.start as usize, e.span.end as usize);
        assert!(
            start <= end && end <= text.len(),
            "span {start}..{end} in {text:?}"
        );
        (e.message, &text[start..end])
    }

    #[test]
    fn a_valid_script_is_read_by_the_profile() {
        let script = parse(
            "[[step]]\nset = { percentageBatteryCharge = 40.5, observed_color = \"Green\", \
             \"Item A found\" = \"yes\", RECOGNIZED_ARUCO_MARKERS = [4, 1, 4] }\n\
             [[step]]\naction = \"failed\"\nreason = \"Timeout\"\nrepeat = 2\n\
             [[step]]\naction = \"running\"\nset = { observed_color = \"none\" }\n",
        )
        .expect("valid");
        assert_eq!(script.steps.len(), 3);
        let values: Vec<_> = script.steps[0].set.iter().map(|(_, v)| v.clone()).collect();
        assert!(values.contains(&Some(ParamValue::Number(40.5))));
        assert!(values.contains(&Some(ParamValue::Enum(1))));
        assert!(values.contains(&Some(ParamValue::Bool(true))));
        assert!(values.contains(&Some(ParamValue::Set(vec![1.0, 4.0]))));
        assert_eq!(script.steps[1].status, Status::Failed("timeout".into()));
        assert_eq!(script.steps[1].repeat, 2);
        assert_eq!(script.steps[2].set[0].1, None);
        assert_eq!(parse("").expect("empty").steps.len(), 0);
    }

    #[test]
    fn a_failure_without_a_reason_is_general() {
        let script = parse("[[step]]\naction = \"failed\"\n").expect("valid");
        assert_eq!(script.steps[0].status, Status::Failed("general".into()));
    }

    #[test]
    fn unknown_parameter() {
        let (message, at) = fails("[[step]]\nset = { BATTERY = 3 }\n");
        assert!(message.contains("unknown parameter `BATTERY`"), "{message}");
        assert_eq!(at, "BATTERY");
    }

    #[test]
    fn bad_values() {
        for (text, wanted, at) in [
            (
                "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = \"full\" }\n",
                "takes a number",
                "\"full\"",
            ),
            (
                "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 150 }\n",
                "outside the range",
                "150",
            ),
            (
                "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = -1 }\n",
                "outside the range",
                "-1",
            ),
            (
                "[[step]]\nset = { observed_color = \"purple\" }\n",
                "takes one of: red,",
                "\"purple\"",
            ),
            (
                "[[step]]\nset = { observed_color = 3 }\n",
                "takes a word",
                "3",
            ),
            (
                "[[step]]\nset = { \"Item A found\" = \"maybe\" }\n",
                "`yes` or `no`",
                "\"maybe\"",
            ),
            (
                "[[step]]\nset = { RECOGNIZED_ARUCO_MARKERS = [1, \"x\"] }\n",
                "an array of numbers",
                "[1, \"x\"]",
            ),
        ] {
            let (message, span) = fails(text);
            assert!(message.contains(wanted), "{text}: {message}");
            assert_eq!(span, at, "{text}");
        }
    }

    #[test]
    fn runtime_parameters_cannot_be_scripted() {
        for name in ["CURRENT_TASK", "\"action confirmation\"", "ACTION_FAILURE"] {
            let text = format!("[[step]]\nset = {{ {name} = \"x\" }}\n");
            let (message, at) = fails(&text);
            assert!(message.contains("given by the runtime"), "{message}");
            assert_eq!(at, name);
        }
    }

    #[test]
    fn repeat_must_be_positive() {
        let (message, at) = fails("[[step]]\nrepeat = 0\n");
        assert!(message.contains("at least 1"), "{message}");
        assert_eq!(at, "0");
        let (message, _) = fails("[[step]]\nrepeat = -2\n");
        assert!(message.starts_with("invalid script"), "{message}");
    }

    #[test]
    fn statuses_and_reasons() {
        let (message, at) = fails("[[step]]\naction = \"flying\"\n");
        assert!(
            message.contains("unknown action status `flying`"),
            "{message}"
        );
        assert_eq!(at, "\"flying\"");
        let script = parse("[[step]]\naction = \"failed\"\nreason = \"battery\"\n").expect("valid");
        assert_eq!(script.steps[0].status, Status::Failed("battery".into()));
        let (message, at) = fails("[[step]]\naction = \"done\"\nreason = \"timeout\"\n");
        assert!(message.contains("only with"), "{message}");
        assert_eq!(at, "\"timeout\"");
    }

    #[test]
    fn malformed_scripts() {
        for (text, at) in [
            ("[[step]]\nstatus = \"done\"\n", "status"),
            ("[[steps]]\n", "steps"),
            ("[[step]]\nset = 3\n", "3"),
            (
                "[[step]]\nset = { observed_color = \"red\", observed_color = \"blue\" }\n",
                "observed_color",
            ),
            ("[[step]\n", ""),
        ] {
            let (message, span) = fails(text);
            assert!(message.starts_with("invalid script"), "{text}: {message}");
            assert_eq!(span, at, "{text}: {message}");
        }
    }

    #[test]
    fn the_environment_plays_the_steps_then_reports_done() {
        let profile = Profile::builtin();
        let script = Timeline::parse(
            "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 80 }\n\
             [[step]]\naction = \"running\"\nrepeat = 2\n\
             [[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = \"none\" }\naction = \"failed\"\n",
            &profile,
        )
        .expect("valid");
        let battery = profile
            .find_parameter("BATTERY_CHARGE_PERCENTAGE")
            .expect("a parameter")
            .id() as usize;
        let mut env = script.environment(&profile);
        let mut seen = Vec::new();
        for step in 0..6 {
            let o = env.observe(step);
            seen.push((o.status.clone(), o.values[battery].clone()));
        }
        let full = Some(ParamValue::Number(80.0));
        assert_eq!(
            seen,
            [
                (Status::Done, full.clone()),
                (Status::Running, full.clone()),
                (Status::Running, full),
                (Status::Failed("general".into()), None),
                (Status::Done, None),
                (Status::Done, None),
            ]
        );
    }
}
