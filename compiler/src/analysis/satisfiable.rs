//! Whether a conjunction of conditions can ever hold, and if not, which conditions clash.
//!
//! The conditions are read in order, keeping per parameter the interval of numbers (starting
//! from the profile's `min`..`max`), the one value required by `equal` and the values excluded
//! by `not equal to`; per label whether it must be known; and the `currentTask` states, which
//! must nest; per set parameter the one set `equal` pins (exactly that element), the elements
//! `includes` requires and the sets `not equal to` excludes. The first condition that leaves
//! nothing possible is reported with the earlier one it clashes with (none when it cannot hold by
//! itself). A `None` means satisfiable as far as these rules see.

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
    /// By value (`key`): the first `not equal to` it.
    ne: FxHashMap<u64, Handle<Condition>>,
}

/// A number as a map key: equal numbers give equal keys (`-0` is `0`).
fn key(v: f64) -> u64 {
    (v + 0.0).to_bits()
}

#[derive(Default)]
struct Discrete {
    eq: Option<(usize, Handle<Condition>)>,
    /// By value: the condition that excluded it.
    excluded: Vec<Option<Handle<Condition>>>,
    excluded_count: usize,
    first_excluded: Option<Handle<Condition>>,
}

/// A set parameter: `equal v` means the set is exactly {v}, `not equal to v` that it is not.
#[derive(Default)]
struct Elements {
    eq: Option<(f64, Handle<Condition>)>,
    ne: Vec<(f64, Handle<Condition>)>,
    includes: Vec<(f64, Handle<Condition>)>,
}

#[derive(Default)]
struct Seen {
    numbers: FxHashMap<ParameterId, Numeric>,
    words: FxHashMap<ParameterId, Discrete>,
    sets: FxHashMap<ParameterId, Elements>,
    labels: FxHashMap<LabelId, (bool, Handle<Condition>)>,
    /// The innermost `currentTask` state required so far.
    inside: Option<(Handle<State>, Handle<Condition>)>,
    /// The states `CURRENT_TASK not equal to` excludes, with the first condition excluding each.
    outside: FxHashMap<Handle<State>, Handle<Condition>>,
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
                if let Some(&first) = module.ancestry(state).find_map(|a| self.outside.get(&a)) {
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
                    self.outside.entry(state).or_insert(c);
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
                    (ParamType::Set, Value::Number(v)) => self
                        .sets
                        .entry(parameter)
                        .or_default()
                        .add(comparison, v, c)
                        .map(|first| Contradiction::Pair { first, second: c }),
                    // A value of another type than the parameter's.
                    (ParamType::Number | ParamType::Set, Value::Enum(_) | Value::Bool(_))
                    | (ParamType::Enum, Value::Number(_) | Value::Bool(_))
                    | (ParamType::Bool, Value::Number(_) | Value::Enum(_))
                    | (ParamType::Task, Value::Number(_) | Value::Enum(_) | Value::Bool(_)) => None,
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
                if let Some(&first) = self.ne.get(&key(v)) {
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
                self.ne.entry(key(v)).or_insert(c);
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
        self.ne.get(&key(lo.value)).map(|first| Some(*first))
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
        if self.excluded.len() < count {
            self.excluded.resize(count, None);
        }
        match comparison {
            Comparison::Equal => {
                if let Some((_, first)) = self.eq.filter(|(e, _)| *e != k) {
                    return Some(first);
                }
                if let Some(first) = self.excluded.get(k).copied().flatten() {
                    return Some(first);
                }
                self.eq = Some((k, c));
            }
            Comparison::NotEqual => {
                if let Some((_, first)) = self.eq.filter(|(e, _)| *e == k) {
                    return Some(first);
                }
                if let Some(slot @ None) = self.excluded.get_mut(k) {
                    *slot = Some(c);
                    self.first_excluded.get_or_insert(c);
                    self.excluded_count += 1;
                }
                if count > 0 && self.excluded_count >= count {
                    return self.first_excluded;
                }
            }
            Comparison::Less
            | Comparison::LessOrEqual
            | Comparison::Greater
            | Comparison::GreaterOrEqual
            | Comparison::Includes => {}
        }
        None
    }
}

impl Elements {
    /// Each condition is compared with the pinned set only, or (once, when it is pinned) with
    /// what came before: linear in the conditions.
    fn add(
        &mut self,
        comparison: Comparison,
        v: f64,
        c: Handle<Condition>,
    ) -> Option<Handle<Condition>> {
        let pinned = self.eq;
        match (comparison, pinned) {
            (Comparison::Equal, Some((e, first))) => (e != v).then_some(first),
            (Comparison::Equal, None) => {
                let clash = self
                    .ne
                    .iter()
                    .find(|(n, _)| *n == v)
                    .or_else(|| self.includes.iter().find(|(i, _)| *i != v))
                    .map(|(_, first)| *first);
                if clash.is_none() {
                    self.eq = Some((v, c));
                }
                clash
            }
            (Comparison::NotEqual, Some((e, first))) => (e == v).then_some(first),
            (Comparison::Includes, Some((e, first))) => (e != v).then_some(first),
            (Comparison::NotEqual, None) => {
                self.ne.push((v, c));
                None
            }
            (Comparison::Includes, None) => {
                self.includes.push((v, c));
                None
            }
            (
                Comparison::Less
                | Comparison::LessOrEqual
                | Comparison::Greater
                | Comparison::GreaterOrEqual,
                _,
            ) => None,
        }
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
    use crate::limits::InputLimits;

    /// The contradiction in the first task's guard of a mission with these conditions.
    fn found(conditions: &str) -> Option<(String, Option<String>)> {
        let profile = Profile::builtin();
        let text = format!(
            "<mission name=\"m\"><task name=\"t\">{conditions}<action name=\"WAIT\"><argument name=\"duration\" value=\"1\"/></action></task>\
             <task name=\"w\"><action name=\"MEMORIZE_POINT\"><argument name=\"coordinates\" label=\"L\"/></action></task></mission>"
        );
        let checked = check::check_source(&text, &profile, &InputLimits::default());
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
