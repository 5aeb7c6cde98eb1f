//! Whether a conjunction of conditions can ever hold, and if not, which conditions clash.
//!
//! The conditions are read in order, keeping per parameter the interval of numbers (starting
//! from the profile's `min`..`max`), the one value required by `equal` and the values excluded
//! by `not equal to`; per label whether it must be known; and the `currentTask` states, which
//! must nest. The first condition that leaves nothing possible is reported with the earlier one
//! it clashes with (none when it cannot hold by itself). Set parameters (`includes`) never
//! clash. A `None` means satisfiable as far as these rules see.

use crate::ir::{Condition, Handle, Module, State, Value};
use crate::mission::{Comparison, LabelId};
use crate::profile::{ParamType, ParameterId, Profile};
use rustc_hash::FxHashMap;
use std::fmt::Write;

#[derive(Debug, Clone, PartialEq)]
pub enum Contradiction {
    /// `second` can never hold together with the earlier `first`.
    Pair {
        first: Handle<Condition>,
        second: Handle<Condition>,
    },
    /// The condition can never hold by itself; `why` says so.
    Alone {
        condition: Handle<Condition>,
        why: String,
    },
}

impl Contradiction {
    /// The condition that made the conjunction impossible.
    pub fn primary(&self) -> Handle<Condition> {
        match self {
            Contradiction::Pair { second, .. } => *second,
            Contradiction::Alone { condition, .. } => *condition,
        }
    }
}

/// The first contradiction among `conditions`, read in order.
pub fn contradiction(
    module: &Module,
    profile: &Profile,
    conditions: impl IntoIterator<Item = Handle<Condition>>,
) -> Option<Contradiction> {
    let mut seen = Seen::default();
    for c in conditions {
        if let Some(found) = seen.add(module, profile, c) {
            return Some(found);
        }
    }
    None
}

#[derive(Clone, Copy)]
struct Bound {
    value: f64,
    strict: bool,
    /// The condition that set it; `None` for the profile's range.
    by: Option<Handle<Condition>>,
}

#[derive(Default)]
struct Numeric {
    lo: Option<Bound>,
    hi: Option<Bound>,
    eq: Option<(f64, Handle<Condition>)>,
    ne: Vec<(f64, Handle<Condition>)>,
}

#[derive(Default)]
struct Discrete {
    eq: Option<(usize, Handle<Condition>)>,
    ne: Vec<(usize, Handle<Condition>)>,
}

#[derive(Default)]
struct Seen {
    numbers: FxHashMap<ParameterId, Numeric>,
    words: FxHashMap<ParameterId, Discrete>,
    labels: FxHashMap<LabelId, (bool, Handle<Condition>)>,
    /// The innermost `currentTask` state required so far.
    inside: Option<(Handle<State>, Handle<Condition>)>,
    outside: Vec<(Handle<State>, Handle<Condition>)>,
}

impl Seen {
    fn add(
        &mut self,
        module: &Module,
        profile: &Profile,
        c: Handle<Condition>,
    ) -> Option<Contradiction> {
        let pair = |first| Some(Contradiction::Pair { first, second: c });
        match module.conditions[c] {
            Condition::Const(false) => Some(Contradiction::Alone {
                condition: c,
                why: "it is always false".to_string(),
            }),
            Condition::Const(true) => None,
            Condition::Known { label, known } => match self.labels.get(&label) {
                Some(&(before, first)) if before != known => pair(first),
                Some(_) => None,
                None => {
                    self.labels.insert(label, (known, c));
                    None
                }
            },
            Condition::InState {
                state,
                negated: false,
            } => {
                if let Some(&(_, first)) = self
                    .outside
                    .iter()
                    .find(|(o, _)| module.is_within(state, *o))
                {
                    return pair(first);
                }
                match self.inside {
                    Some((s, _)) if module.is_within(s, state) => None,
                    Some((s, _)) if module.is_within(state, s) => {
                        self.inside = Some((state, c));
                        None
                    }
                    Some((_, first)) => pair(first),
                    None => {
                        self.inside = Some((state, c));
                        None
                    }
                }
            }
            Condition::InState {
                state,
                negated: true,
            } => match self.inside {
                Some((s, first)) if module.is_within(s, state) => pair(first),
                _ => {
                    self.outside.push((state, c));
                    None
                }
            },
            Condition::Compare {
                parameter,
                comparison,
                value,
            } => {
                let def = profile.parameters.get(parameter.0 as usize)?;
                match (def.ty, value) {
                    (ParamType::Number, Value::Number(v)) => {
                        let numeric = self.numbers.entry(parameter).or_insert_with(|| Numeric {
                            lo: def.min.map(|value| Bound {
                                value,
                                strict: false,
                                by: None,
                            }),
                            hi: def.max.map(|value| Bound {
                                value,
                                strict: false,
                                by: None,
                            }),
                            ..Numeric::default()
                        });
                        numeric.add(comparison, v, c).map(|clash| match clash {
                            Some(first) => Contradiction::Pair { first, second: c },
                            None => Contradiction::Alone {
                                condition: c,
                                why: range_text(def.min, def.max, def.unit.as_deref()),
                            },
                        })
                    }
                    (ParamType::Enum, Value::Enum(k)) => {
                        let count = def.values.len();
                        self.words
                            .entry(parameter)
                            .or_default()
                            .add(comparison, k, count, c)
                            .map(|first| Contradiction::Pair { first, second: c })
                    }
                    (ParamType::Bool, Value::Bool(b)) => self
                        .words
                        .entry(parameter)
                        .or_default()
                        .add(comparison, b as usize, 2, c)
                        .map(|first| Contradiction::Pair { first, second: c }),
                    _ => None,
                }
            }
        }
    }
}

impl Numeric {
    /// `Some(clash)` when the condition cannot hold with what came before: `Some(Some(first))`
    /// for an earlier condition, `Some(None)` for the profile's range.
    fn add(
        &mut self,
        comparison: Comparison,
        v: f64,
        c: Handle<Condition>,
    ) -> Option<Option<Handle<Condition>>> {
        match comparison {
            Comparison::Equal => {
                if let Some(lo) = self
                    .lo
                    .filter(|lo| v < lo.value || (v == lo.value && lo.strict))
                {
                    return Some(lo.by);
                }
                if let Some(hi) = self
                    .hi
                    .filter(|hi| v > hi.value || (v == hi.value && hi.strict))
                {
                    return Some(hi.by);
                }
                if let Some((_, first)) = self.eq.filter(|(e, _)| *e != v) {
                    return Some(Some(first));
                }
                if let Some(&(_, first)) = self.ne.iter().find(|(n, _)| *n == v) {
                    return Some(Some(first));
                }
                self.eq = Some((v, c));
            }
            Comparison::NotEqual => {
                if let Some((_, first)) = self.eq.filter(|(e, _)| *e == v) {
                    return Some(Some(first));
                }
                if let (Some(lo), Some(hi)) = (self.lo, self.hi)
                    && lo.value == v
                    && hi.value == v
                    && !lo.strict
                    && !hi.strict
                {
                    return Some(hi.by.or(lo.by));
                }
                self.ne.push((v, c));
            }
            Comparison::Less | Comparison::LessOrEqual => {
                let strict = comparison == Comparison::Less;
                if let Some(lo) = self
                    .lo
                    .filter(|lo| lo.value > v || (lo.value == v && (strict || lo.strict)))
                {
                    return Some(lo.by);
                }
                if let Some((_, first)) = self.eq.filter(|(e, _)| *e > v || (*e == v && strict)) {
                    return Some(Some(first));
                }
                let tighter = self
                    .hi
                    .is_none_or(|hi| v < hi.value || (v == hi.value && strict));
                if tighter {
                    self.hi = Some(Bound {
                        value: v,
                        strict,
                        by: Some(c),
                    });
                }
                return self.pinned_out();
            }
            Comparison::Greater | Comparison::GreaterOrEqual => {
                let strict = comparison == Comparison::Greater;
                if let Some(hi) = self
                    .hi
                    .filter(|hi| hi.value < v || (hi.value == v && (strict || hi.strict)))
                {
                    return Some(hi.by);
                }
                if let Some((_, first)) = self.eq.filter(|(e, _)| *e < v || (*e == v && strict)) {
                    return Some(Some(first));
                }
                let tighter = self
                    .lo
                    .is_none_or(|lo| v > lo.value || (v == lo.value && strict));
                if tighter {
                    self.lo = Some(Bound {
                        value: v,
                        strict,
                        by: Some(c),
                    });
                }
                return self.pinned_out();
            }
            Comparison::Includes => {}
        }
        None
    }

    /// When the bounds leave a single value that a `not equal to` excludes.
    fn pinned_out(&self) -> Option<Option<Handle<Condition>>> {
        let (lo, hi) = (self.lo?, self.hi?);
        if lo.strict || hi.strict || lo.value != hi.value {
            return None;
        }
        let (_, first) = self.ne.iter().find(|(n, _)| *n == lo.value)?;
        Some(Some(*first))
    }
}

impl Discrete {
    fn add(
        &mut self,
        comparison: Comparison,
        k: usize,
        count: usize,
        c: Handle<Condition>,
    ) -> Option<Handle<Condition>> {
        match comparison {
            Comparison::Equal => {
                if let Some((_, first)) = self.eq.filter(|(e, _)| *e != k) {
                    return Some(first);
                }
                if let Some(&(_, first)) = self.ne.iter().find(|(n, _)| *n == k) {
                    return Some(first);
                }
                self.eq = Some((k, c));
            }
            Comparison::NotEqual => {
                if let Some((_, first)) = self.eq.filter(|(e, _)| *e == k) {
                    return Some(first);
                }
                if !self.ne.iter().any(|(n, _)| *n == k) {
                    self.ne.push((k, c));
                }
                if count > 0 && self.ne.len() >= count {
                    return self.ne.first().map(|(_, first)| *first);
                }
            }
            _ => {}
        }
        None
    }
}

fn range_text(min: Option<f64>, max: Option<f64>, unit: Option<&str>) -> String {
    let unit = unit.map(|u| format!(" {u}")).unwrap_or_default();
    let mut out = String::from("the profile gives it values ");
    let _ = match (min, max) {
        (Some(lo), Some(hi)) => write!(out, "from {lo} to {hi}{unit}"),
        (Some(lo), None) => write!(out, "of at least {lo}{unit}"),
        (None, Some(hi)) => write!(out, "of at most {hi}{unit}"),
        (None, None) => write!(out, "of any size"),
    };
    out
}

/// A condition as a reader would say it, for messages: `BATTERY_CHARGE_PERCENTAGE less than 10`.
pub fn describe(module: &Module, profile: &Profile, c: Handle<Condition>) -> String {
    match &module.conditions[c] {
        Condition::Compare {
            parameter,
            comparison,
            value,
        } => {
            let Some(def) = profile.parameters.get(parameter.0 as usize) else {
                return "this condition".to_string();
            };
            let value = match *value {
                Value::Number(x) => x.to_string(),
                Value::Enum(i) => def.values.get(i).cloned().unwrap_or_default(),
                Value::Bool(b) => if b { "yes" } else { "no" }.to_string(),
            };
            format!("`{} {} {value}`", def.name, comparison.spelling())
        }
        Condition::Known { label, known } => {
            let name = module
                .labels
                .get(label.0 as usize)
                .map_or("?", String::as_str);
            format!("`{name}` known {}", if *known { "yes" } else { "no" })
        }
        Condition::InState { state, negated } => {
            let path = module.state_path(*state);
            if *negated {
                format!("the current task is not `{path}`")
            } else {
                format!("the current task is `{path}`")
            }
        }
        Condition::Const(b) => format!("`{b}`"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check;
    use crate::limits::Limits;

    /// The contradiction in the first task's guard of a mission with these conditions.
    fn found(conditions: &str) -> Option<(String, Option<String>)> {
        let profile = Profile::builtin();
        let text = format!(
            "<mission name=\"m\"><task name=\"t\">{conditions}<action name=\"WAIT\"><argument name=\"duration\" value=\"1\"/></action></task>\
             <task name=\"w\"><action name=\"MEMORIZE_POINT\"><argument name=\"coordinates\" label=\"L\"/></action></task></mission>"
        );
        let checked = check::check_source(&text, &profile, &Limits::default());
        let mission = checked.mission.expect("the test mission checks");
        let module = crate::ir::lower(&mission, &profile);
        let guard = module.states[Handle::new(1)].guard.clone();
        contradiction(&module, &profile, guard).map(|c| match c {
            Contradiction::Pair { first, second } => (
                describe(&module, &profile, second),
                Some(describe(&module, &profile, first)),
            ),
            Contradiction::Alone { condition, .. } => {
                (describe(&module, &profile, condition), None)
            }
        })
    }

    fn cond(parameter: &str, comparison: &str, value: &str) -> String {
        format!(
            "<condition parameter=\"{parameter}\" comparison=\"{comparison}\" value=\"{value}\"/>"
        )
    }

    const B: &str = "BATTERY_CHARGE_PERCENTAGE";

    #[test]
    fn intervals() {
        let both = cond(B, "less than", "10") + &cond(B, "greater than", "20");
        assert_eq!(
            found(&both),
            Some((
                format!("`{B} greater than 20`"),
                Some(format!("`{B} less than 10`"))
            ))
        );
        assert_eq!(
            found(&(cond(B, "less than", "20") + &cond(B, "greater than", "10"))),
            None
        );
        let touching = cond(B, "less than", "10") + &cond(B, "greater than or equal to", "10");
        assert!(found(&touching).is_some());
        let closed =
            cond(B, "less than or equal to", "10") + &cond(B, "greater than or equal to", "10");
        assert_eq!(found(&closed), None);
        let pinned = closed + &cond(B, "not equal to", "10");
        assert!(found(&pinned).is_some());
        assert!(found(&(cond(B, "equal", "3") + &cond(B, "equal", "4"))).is_some());
        assert!(found(&(cond(B, "equal", "3") + &cond(B, "not equal to", "3"))).is_some());
        assert!(found(&(cond(B, "equal", "3") + &cond(B, "greater than", "3"))).is_some());
    }

    #[test]
    fn profile_range() {
        assert_eq!(
            found(&cond(B, "less than", "0")),
            Some((format!("`{B} less than 0`"), None))
        );
        assert_eq!(
            found(&cond(B, "greater than", "100")),
            Some((format!("`{B} greater than 100`"), None))
        );
        assert_eq!(found(&cond(B, "less than or equal to", "0")), None);
        assert_eq!(found(&cond(B, "equal", "100")), None);
    }

    #[test]
    fn words_and_labels() {
        let c = |v| cond("observed_color", "equal", v);
        assert!(found(&(c("red") + &c("blue"))).is_some());
        assert_eq!(found(&(c("red") + &c("red"))), None);
        let known = |v| format!("<condition label=\"L\" comparison=\"known\" value=\"{v}\"/>");
        assert!(found(&(known("yes") + &known("no"))).is_some());
        assert_eq!(found(&(known("yes") + &known("yes"))), None);
        let yes_no =
            cond("Item A found", "equal", "yes") + &cond("Item A found", "not equal to", "yes");
        assert!(found(&yes_no).is_some());
        let neither = cond("Item A found", "not equal to", "yes")
            + &cond("Item A found", "not equal to", "no");
        assert!(found(&neither).is_some());
    }
}
