//! Reading a script (`docs/script.md`): the TOML is deserialized with the span of every name and
//! value kept, then each name is bound to the program's vocabulary (actions, parameters, enum
//! words) or debug section (task paths, event names). Every error carries the line and column
//! of the offending text; an unknown name also names the closest one the mission has.

use super::motion;
use super::{Change, Ending, NEVER, Override, Reply, Script, ScriptError, Site, Value};
use crate::program::{self, NONE, Name, ParamType, Program, Source, StateKind};
use serde::Deserialize;
use std::collections::BTreeMap;
use tml_diagnostics::{LineIndex, suggest};
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    step: Option<Spanned<f64>>,
    #[serde(default)]
    vehicle: VehicleDef,
    #[serde(default)]
    battery: BatteryDef,
    #[serde(default)]
    defaults: ReplyDef,
    #[serde(default)]
    action: BTreeMap<Spanned<String>, ReplyDef>,
    #[serde(default)]
    request: Vec<RequestDef>,
    #[serde(default)]
    at: Vec<AtDef>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct VehicleDef {
    start: Option<Spanned<[f64; 3]>>,
    yaw: Option<Spanned<f64>>,
    take_off_altitude: Option<Spanned<f64>>,
    motion: Option<bool>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct BatteryDef {
    start: Option<Spanned<f64>>,
    drain: Option<Spanned<f64>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ReplyDef {
    duration: Option<Spanned<f64>>,
    outcome: Option<Spanned<String>>,
    reason: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RequestDef {
    action: Option<Spanned<String>>,
    task: Option<Spanned<String>>,
    event: Option<Spanned<String>>,
    nth: Option<Spanned<i64>>,
    duration: Option<Spanned<f64>>,
    outcome: Option<Spanned<String>>,
    reason: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AtDef {
    t: Spanned<f64>,
    #[serde(default)]
    set: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
}

/// Where a problem is, as a byte range of the script.
type Span = std::ops::Range<usize>;

struct Binder<'a> {
    text: &'a str,
    program: &'a Program,
    step: f64,
}

pub(super) fn parse(text: &str, program: &Program) -> Result<Script, ScriptError> {
    let binder = Binder {
        text,
        program,
        step: 0.1,
    };
    let file: File = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        binder.error(span, format!("invalid script: {}", e.message().trim_end()))
    })?;
    let step = match &file.step {
        Some(s) if !(s.get_ref().is_finite() && *s.get_ref() >= 1e-6 && *s.get_ref() <= 3600.0) => {
            return Err(binder.error(
                s.span(),
                "`step` must be a number of seconds from 0.000001 to 3600",
            ));
        }
        Some(s) => *s.get_ref(),
        None => 0.1,
    };
    let b = Binder { step, ..binder };
    let v = &program.vocabulary;
    let fallback = b.reply(
        &file.defaults,
        &Reply {
            steps: b.steps(1.0),
            outcome: Ending::Done,
        },
    )?;
    let mut actions: Vec<Reply> = v
        .actions
        .iter()
        .map(|a| {
            if a.commands_vehicle() {
                fallback.clone()
            } else {
                // Memory actions take no time of their own.
                Reply {
                    steps: 1,
                    outcome: Ending::Done,
                }
            }
        })
        .collect();
    for (name, def) in &file.action {
        let a = b.action(name)?;
        actions[a as usize] = b.reply(def, &actions[a as usize])?;
    }
    let mut requests = Vec::with_capacity(file.request.len());
    for def in &file.request {
        requests.push(b.request(def)?);
    }
    let mut changes = Vec::new();
    for at in &file.at {
        let t = *at.t.get_ref();
        if !(t.is_finite() && t >= 0.0) {
            return Err(b.error(at.t.span(), "`t` must be a time in seconds, at least 0"));
        }
        let step = b.steps(t);
        for (name, value) in &at.set {
            let parameter = b.parameter(name)?;
            changes.push(Change {
                step,
                parameter,
                value: b.value(parameter, value)?,
            });
        }
    }
    changes.sort_by_key(|c| c.step);
    let battery_parameter = v
        .parameters
        .iter()
        .position(|p| {
            p.name.is("BATTERY_CHARGE_PERCENTAGE")
                && p.source == Source::Vehicle
                && p.ty == ParamType::Number
        })
        .map(|i| i as u32);
    let vehicle = &file.vehicle;
    let finite = |value: &Option<Spanned<f64>>, default: f64, what: &str| match value {
        Some(x) if !x.get_ref().is_finite() => {
            Err(b.error(x.span(), format!("`{what}` must be a finite number")))
        }
        Some(x) => Ok(*x.get_ref()),
        None => Ok(default),
    };
    let start = match &vehicle.start {
        Some(p) if p.get_ref().iter().any(|x| !x.is_finite()) => {
            return Err(b.error(p.span(), "`start` must be a point of finite numbers"));
        }
        Some(p) => *p.get_ref(),
        None => [0.0; 3],
    };
    let battery = finite(&file.battery.start, 100.0, "start")?;
    if !(0.0..=100.0).contains(&battery)
        && let Some(s) = &file.battery.start
    {
        return Err(b.error(
            s.span(),
            "the battery's `start` is a percentage, from 0 to 100",
        ));
    }
    let drain = finite(&file.battery.drain, 0.0, "drain")?;
    if drain < 0.0
        && let Some(s) = &file.battery.drain
    {
        return Err(b.error(s.span(), "`drain` is in percent per second, at least 0"));
    }
    Ok(Script {
        step_seconds: step,
        start,
        yaw: finite(&vehicle.yaw, 0.0, "yaw")?.rem_euclid(360.0),
        take_off_altitude: finite(&vehicle.take_off_altitude, 1.0, "take_off_altitude")?,
        motion: vehicle.motion.unwrap_or(true),
        battery,
        drain,
        battery_parameter,
        fallback,
        actions,
        requests,
        changes,
        sites: sites(program),
        motions: v.actions.iter().map(motion::bind).collect(),
        task_paths: program
            .debug
            .as_ref()
            .map_or_else(Vec::new, |d| d.task_paths.clone()),
        parameters: v.parameters.len(),
    })
}

/// Who requests each call: a leaf's task or an event's handler.
fn sites(program: &Program) -> Vec<Site> {
    let mut sites = vec![Site::Unused; program.calls.len()];
    for (e, event) in program.events.iter().enumerate().rev() {
        for &call in program.body_calls.get(event.body.indices()).unwrap_or(&[]) {
            if let Some(site) = sites.get_mut(call as usize) {
                *site = Site::Event(e as u32);
            }
        }
    }
    for (s, state) in program.states.iter().enumerate().rev() {
        if let StateKind::Leaf(call) = state.kind
            && let Some(site) = sites.get_mut(call as usize)
        {
            let task = program.debug.as_ref().and_then(|d| d.state_tasks.get(s));
            *site = Site::Task(task.copied().unwrap_or(NONE));
        }
    }
    sites
}

impl Binder<'_> {
    fn error(&self, span: Span, message: impl Into<String>) -> ScriptError {
        let (line, column) = LineIndex::new(self.text).line_col(span.start);
        let saturate = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
        ScriptError {
            line: saturate(line),
            column: saturate(column),
            message: message.into(),
        }
    }

    /// Steps from 0 to `seconds` (rounded up, within a millionth of a step).
    fn steps(&self, seconds: f64) -> u64 {
        let n = (seconds / self.step - 1e-6).ceil();
        if n.is_nan() || n <= 0.0 {
            0
        } else if n >= 1e15 {
            NEVER
        } else {
            n as u64
        }
    }

    /// A reply: `base` with what `def` says changed.
    fn reply(&self, def: &ReplyDef, base: &Reply) -> Result<Reply, ScriptError> {
        Ok(Reply {
            steps: self.duration(&def.duration)?.unwrap_or(base.steps),
            outcome: self
                .ending(&def.outcome, &def.reason)?
                .unwrap_or_else(|| base.outcome.clone()),
        })
    }

    fn duration(&self, d: &Option<Spanned<f64>>) -> Result<Option<u64>, ScriptError> {
        let Some(d) = d else { return Ok(None) };
        let seconds = *d.get_ref();
        if seconds.is_nan() || seconds < 0.0 {
            return Err(self.error(
                d.span(),
                "`duration` is in seconds, at least 0 (`inf`: never ends)",
            ));
        }
        // Even an instant action ends at the next step: the VM reads a status once per step.
        Ok(Some(if seconds.is_infinite() {
            NEVER
        } else {
            self.steps(seconds).max(1)
        }))
    }

    fn ending(
        &self,
        outcome: &Option<Spanned<String>>,
        reason: &Option<Spanned<String>>,
    ) -> Result<Option<Ending>, ScriptError> {
        match (
            outcome.as_ref().map(|o| (o.get_ref().as_str(), o.span())),
            reason,
        ) {
            (None, None) => Ok(None),
            (Some(("done", _)), None) => Ok(Some(Ending::Done)),
            (Some(("failed", _)), _) => {
                let word = reason.as_ref().map_or("general", |r| r.get_ref().as_str());
                let index = self
                    .program
                    .vocabulary
                    .parameters
                    .iter()
                    .find(|p| p.source == Source::ActionFailure)
                    .and_then(|p| p.values.iter().position(|v| v.matches(word)))
                    .map_or(NONE, |i| i as u32);
                Ok(Some(Ending::Failed {
                    reason: word.to_string(),
                    index,
                }))
            }
            (Some((other, span)), _) if other != "done" => Err(self.error(
                span,
                format!("unknown outcome `{other}`: expected `done` or `failed`"),
            )),
            (_, Some(r)) => Err(self.error(
                r.span(),
                "`reason` is given only with `outcome = \"failed\"`",
            )),
            _ => Ok(None),
        }
    }

    fn request(&self, def: &RequestDef) -> Result<Override, ScriptError> {
        let action = def.action.as_ref().map(|a| self.action(a)).transpose()?;
        let (task, event) = match (&def.task, &def.event) {
            (Some(_), Some(e)) => {
                return Err(self.error(
                    e.span(),
                    "a request is a task's or an event's: give `task` or `event`, not both",
                ));
            }
            (task, event) => (
                task.as_ref().map(|t| self.task(t)).transpose()?,
                event.as_ref().map(|e| self.event(e)).transpose()?,
            ),
        };
        let nth = match &def.nth {
            Some(n) if *n.get_ref() < 1 => {
                return Err(self.error(n.span(), "`nth` counts from 1"));
            }
            n => n.as_ref().map(|n| *n.get_ref() as u64),
        };
        Ok(Override {
            action,
            task,
            event,
            nth,
            steps: self.duration(&def.duration)?,
            outcome: self.ending(&def.outcome, &def.reason)?,
        })
    }

    fn action(&self, name: &Spanned<String>) -> Result<u32, ScriptError> {
        let names: Vec<&Name> = self
            .program
            .vocabulary
            .actions
            .iter()
            .map(|a| &a.name)
            .collect();
        self.find_name(name, &names, "action")
    }

    fn parameter(&self, name: &Spanned<String>) -> Result<u32, ScriptError> {
        let parameters = &self.program.vocabulary.parameters;
        let names: Vec<&Name> = parameters.iter().map(|p| &p.name).collect();
        let p = self.find_name(name, &names, "parameter")?;
        if parameters[p as usize].source != Source::Vehicle {
            return Err(self.error(
                name.span(),
                format!(
                    "`{}` is given by the runtime, not by the vehicle: a script cannot set it",
                    name.get_ref()
                ),
            ));
        }
        Ok(p)
    }

    /// A task path as the debug section writes it (`a/b/c`), or `#N` (the task's index).
    fn task(&self, path: &Spanned<String>) -> Result<u32, ScriptError> {
        let debug = self.program.debug.as_ref();
        let count = debug.map_or(0, |d| d.task_paths.len());
        if let Some(n) = path
            .get_ref()
            .strip_prefix('#')
            .and_then(|n| n.parse::<u32>().ok())
            && (n as usize) < count
        {
            return Ok(n);
        }
        let Some(debug) = debug else {
            return Err(self.error(
                path.span(),
                "the program has no debug section (it was stripped): tasks have no names to match",
            ));
        };
        let names: Vec<&str> = debug.task_paths.iter().map(String::as_str).collect();
        self.find(path, &names, "task")
    }

    fn event(&self, name: &Spanned<String>) -> Result<u32, ScriptError> {
        let Some(debug) = self.program.debug.as_ref() else {
            if let Some(n) = name
                .get_ref()
                .strip_prefix('#')
                .and_then(|n| n.parse::<u32>().ok())
                && (n as usize) < self.program.events.len()
            {
                return Ok(n);
            }
            return Err(self.error(
                name.span(),
                "the program has no debug section (it was stripped): events have no names to match",
            ));
        };
        let names: Vec<&str> = debug.event_names.iter().map(String::as_str).collect();
        self.find(name, &names, "event")
    }

    /// A vocabulary name's index among `names` (by hash, so a stripped program's too), or an
    /// error naming the closest one when the program has the names' texts.
    fn find_name(
        &self,
        name: &Spanned<String>,
        names: &[&Name],
        what: &str,
    ) -> Result<u32, ScriptError> {
        if let Some(i) = names.iter().position(|n| n.is(name.get_ref())) {
            return Ok(i as u32);
        }
        let texts: Option<Vec<&str>> = names.iter().map(|n| n.text.as_deref()).collect();
        match texts {
            Some(texts) => self.find(name, &texts, what),
            None => Err(self.error(
                name.span(),
                format!(
                    "the mission has no {what} `{}` (its program is stripped, so no closer name can be suggested)",
                    name.get_ref()
                ),
            )),
        }
    }

    /// A name's index among `names`, or an error naming the closest one if it is a plausible
    /// slip (the one rule of `tml_diagnostics::suggest`).
    fn find(&self, name: &Spanned<String>, names: &[&str], what: &str) -> Result<u32, ScriptError> {
        let wanted = name.get_ref().as_str();
        if let Some(i) = names.iter().position(|n| *n == wanted) {
            return Ok(i as u32);
        }
        let message = match suggest::closest(wanted, names.iter().copied()) {
            Some(c) => format!("the mission has no {what} `{wanted}`; did you mean `{c}`?"),
            None if names.is_empty() => {
                format!("the mission has no {what} `{wanted}`: it uses none")
            }
            None => format!("the mission has no {what} `{wanted}`, nor one spelt close to it"),
        };
        Err(self.error(name.span(), message))
    }

    /// A value for a parameter, by its type; `"none"` clears it.
    fn value(
        &self,
        parameter: u32,
        value: &Spanned<toml::Value>,
    ) -> Result<Option<Value>, ScriptError> {
        use toml::Value as V;
        let def = &self.program.vocabulary.parameters[parameter as usize];
        let raw = value.get_ref();
        if raw.as_str() == Some("none") {
            return Ok(None);
        }
        let wrong =
            |expected: &str| self.error(value.span(), format!("`{}` takes {expected}", def.name));
        let number = |v: &V| match v {
            V::Integer(i) => Some(*i as f64),
            V::Float(f) if f.is_finite() => Some(*f),
            _ => None,
        };
        let v = match def.ty {
            ParamType::Number => {
                let x = number(raw).ok_or_else(|| wrong("a number"))?;
                if Some(parameter) == self.battery_index() && !(0.0..=100.0).contains(&x) {
                    return Err(wrong("a percentage, from 0 to 100"));
                }
                Value::Number(x)
            }
            ParamType::Set => {
                let items = match raw {
                    V::Array(items) => items.iter().map(number).collect::<Option<Vec<f64>>>(),
                    other => number(other).map(|x| vec![x]),
                };
                let mut items = items.ok_or_else(|| wrong("an array of numbers"))?;
                items.sort_by(f64::total_cmp);
                items.dedup();
                Value::Set(items)
            }
            ParamType::Bool => match raw {
                V::Boolean(b) => Value::Bool(*b),
                V::String(s) if s.eq_ignore_ascii_case("yes") => Value::Bool(true),
                V::String(s) if s.eq_ignore_ascii_case("no") => Value::Bool(false),
                _ => return Err(wrong("`yes` or `no`")),
            },
            ParamType::Enum => {
                let word = raw.as_str().ok_or_else(|| wrong("a word"))?;
                let index = def
                    .values
                    .iter()
                    .position(|v| v.matches(word))
                    .ok_or_else(|| {
                        wrong(&format!("one of: {}", program::join(&def.values, ", ")))
                    })?;
                Value::Enum(index as u32)
            }
            ParamType::Task => return Err(wrong("no value from a script")),
        };
        Ok(Some(v))
    }

    fn battery_index(&self) -> Option<u32> {
        self.program
            .vocabulary
            .parameters
            .iter()
            .position(|p| p.name.is("BATTERY_CHARGE_PERCENTAGE"))
            .map(|i| i as u32)
    }
}
