//! Folding constant guards: a condition whose value is the same at every evaluation is removed
//! (always true) or made `Const(false)`, and a conjunction that can never hold becomes the one
//! condition `Const(false)`, which `dead` then removes. A folded condition is a new `Const` node
//! with the span of the condition it replaces, so diagnostics can still point at the source.
//!
//! What is decided, and why it is exact (rules of `docs/semantics.md`):
//! - `known` on a label no action in the tree or in any event writes: memory starts empty and
//!   only a writing action fills it (S5, S9), so `known yes` is false and `known no` true.
//! - A comparison on a parameter that never has a value is false (S6): `CURRENT_TASK` compared
//!   as a value, a parameter fed by a skill nothing ever switches on, and in a task's guard the
//!   action outcome and failure parameters (they have a value only while events are evaluated,
//!   and guards are evaluated only while the tree is walked). Ordered comparisons on sets,
//!   enumerations and yes/no are false for every value.
//! - A comparison outside the parameter's profile range, `BATTERY_CHARGE_PERCENTAGE less than 0`:
//!   false, as the profile promises the vehicle reports values within the range (a script
//!   refuses others). A comparison is never folded to true: a vehicle parameter may have no
//!   value. So an event keeps its `action confirmation` and `ACTION_FAILURE` comparisons until
//!   its whole guard is false, and with them S8d's new occurrence at each action's end.
//! - `InState` in a task's guard: the active path when a guard is evaluated is exactly the state
//!   and its ancestors (S2, S11's jump enters the ancestors first), so it is decided. In an
//!   event's guard, evaluated only while the scope is active: true for the scope and its
//!   ancestors, false for a state neither inside nor around the scope.
//! - Contradictions in one conjunction, as the graph checks find them
//!   ([`crate::analysis::satisfiable`]): bounds on one number that leave no value, two different
//!   values of one parameter, `known yes` with `known no`, `currentTask` states that do not nest.

use crate::analysis::satisfiable;
use crate::ir::{Arena, Condition, EventTransition, Handle, Module, State, StateKind, Value};
use crate::mission::Comparison;
use crate::profile::{ParamType, ParameterId, Profile, Source};

/// Folds every guard in the task tree and every event guard; true when one changed.
pub fn run(module: &mut Module, profile: &Profile) -> bool {
    let tree = module.tree();
    let facts = Facts::of(module, profile, &tree);
    let mut folds = Vec::new();
    for s in tree {
        let folder = Folder {
            module,
            profile,
            facts: &facts,
            context: Context::State(s),
        };
        if let Some(folded) = folder.fold(&module.states[s].guard, None) {
            folds.push((Guarded::State(s), folded));
        }
    }
    for (e, event) in module.events.iter() {
        let folder = Folder {
            module,
            profile,
            facts: &facts,
            context: Context::Event(event.scope),
        };
        if let Some(folded) = folder.fold(&event.guard, event.scope_condition) {
            folds.push((Guarded::Event(e), folded));
        }
    }
    let changed = !folds.is_empty();
    for (guarded, Folded { mut kept, never }) in folds {
        if let Some(c) = never {
            kept = vec![falsified(&mut module.conditions, c)];
        }
        match guarded {
            Guarded::State(s) => module.states[s].guard = kept,
            Guarded::Event(e) => module.events[e].guard = kept,
        }
    }
    changed
}

enum Guarded {
    State(Handle<State>),
    Event(Handle<EventTransition>),
}

/// A guard's folded form: the conditions kept, or the one that makes it never hold.
struct Folded {
    kept: Vec<Handle<Condition>>,
    never: Option<Handle<Condition>>,
}

/// What the whole module tells about every evaluation.
struct Facts {
    /// By label: whether some action in the tree or in an event writes it.
    written: Vec<bool>,
    /// By skill: whether some state of the tree switches it on.
    switched_on: Vec<bool>,
}

impl Facts {
    fn of(module: &Module, profile: &Profile, tree: &[Handle<State>]) -> Facts {
        let mut written = vec![false; module.labels.len()];
        let mut switched_on = vec![false; profile.skills.len()];
        let mut note_writes = |a: Handle<crate::ir::ActionCall>| {
            for label in module.actions[a].written_labels(profile) {
                written[label.0 as usize] = true;
            }
        };
        for &s in tree {
            let state = &module.states[s];
            if let StateKind::Leaf(a) = state.kind {
                note_writes(a);
            }
            for effect in &state.entry {
                if let crate::ir::Effect::SkillOn(k) = *effect {
                    switched_on[k.0 as usize] = true;
                }
            }
        }
        for (_, event) in module.events.iter() {
            for &a in &module.bodies[event.body].actions {
                note_writes(a);
            }
        }
        Facts {
            written,
            switched_on,
        }
    }
}

#[derive(Clone, Copy)]
enum Context {
    /// The guard of this state.
    State(Handle<State>),
    /// The guard of an event scoped in this state.
    Event(Handle<State>),
}

struct Folder<'a> {
    module: &'a Module,
    profile: &'a Profile,
    facts: &'a Facts,
    context: Context,
}

impl Folder<'_> {
    /// The folded guard, when it differs from `guard`. An event's scope condition counts for
    /// contradictions (a `currentTask` outside it never holds) but is not part of the guard.
    fn fold(
        &self,
        guard: &[Handle<Condition>],
        scope: Option<Handle<Condition>>,
    ) -> Option<Folded> {
        let conditions = &self.module.conditions;
        let mut kept = Vec::with_capacity(guard.len());
        let mut never = None;
        for &c in guard {
            match self.decide(&conditions[c]) {
                Some(true) => {}
                Some(false) => {
                    never = Some(c);
                    break;
                }
                None => kept.push(c),
            }
        }
        if never.is_none() && kept.len() > 1 {
            let all = scope.into_iter().chain(kept.iter().copied());
            never = satisfiable::contradiction(self.module, self.profile, all).map(|c| c.primary());
        }
        if never.is_some_and(|c| conditions[c] == Condition::Const(false)) && guard.len() == 1 {
            return None;
        }
        (never.is_some() || kept.len() != guard.len()).then_some(Folded { kept, never })
    }

    /// The condition's value when it is the same at every evaluation.
    fn decide(&self, condition: &Condition) -> Option<bool> {
        match *condition {
            Condition::Const(b) => Some(b),
            Condition::Known { label, known } => {
                (!self.facts.written[label.0 as usize]).then_some(!known)
            }
            Condition::InState { state, negated } => {
                let active = match self.context {
                    Context::State(s) => self.module.is_within(s, state),
                    Context::Event(scope) if self.module.is_within(scope, state) => true,
                    Context::Event(scope) if !self.module.is_within(state, scope) => false,
                    Context::Event(_) => return None,
                };
                Some(active != negated)
            }
            Condition::Compare {
                parameter,
                comparison,
                value,
            } => self.compare(parameter, comparison, value),
        }
    }

    /// `Some(false)` for a comparison that can never hold; never `Some(true)` (S6).
    fn compare(
        &self,
        parameter: ParameterId,
        comparison: Comparison,
        value: Value,
    ) -> Option<bool> {
        use Comparison::*;
        let def = self.profile.parameter(parameter);
        let valueless = match def.source {
            Source::Vehicle => def
                .skill
                .is_some_and(|k| !self.facts.switched_on[k.0 as usize]),
            Source::CurrentTask => true,
            Source::ActionOutcome => matches!(self.context, Context::State(_)),
            Source::ActionFailure => {
                matches!(self.context, Context::State(_)) || def.ty != ParamType::Enum
            }
        };
        let ordering = matches!(comparison, Less | LessOrEqual | Greater | GreaterOrEqual);
        let never = valueless
            || match (def.ty, value) {
                (ParamType::Number, Value::Number(v)) => {
                    v.is_nan() || out_of_range(def.min, def.max, comparison, v)
                }
                (ParamType::Set, Value::Number(v)) => v.is_nan() || ordering,
                (ParamType::Enum, Value::Enum(_)) | (ParamType::Bool, Value::Bool(_)) => ordering,
                // A value of another type than the parameter's.
                (ParamType::Number | ParamType::Set, Value::Enum(_) | Value::Bool(_))
                | (ParamType::Enum, Value::Number(_) | Value::Bool(_))
                | (ParamType::Bool, Value::Number(_) | Value::Enum(_))
                | (ParamType::Task, Value::Number(_) | Value::Enum(_) | Value::Bool(_)) => true,
            };
        never.then_some(false)
    }
}

/// Whether a comparison with `v` can hold for no value in `[min, max]`.
fn out_of_range(min: Option<f64>, max: Option<f64>, comparison: Comparison, v: f64) -> bool {
    use Comparison::*;
    let below_min = |strict: bool| min.is_some_and(|m| if strict { v <= m } else { v < m });
    let above_max = |strict: bool| max.is_some_and(|m| if strict { v >= m } else { v > m });
    match comparison {
        Less => below_min(true),
        LessOrEqual => below_min(false),
        Greater => above_max(true),
        GreaterOrEqual => above_max(false),
        Equal | Includes => below_min(false) || above_max(false),
        NotEqual => false,
    }
}

/// A `Const(false)` at the span of `c` (`c` itself when it is one).
fn falsified(conditions: &mut Arena<Condition>, c: Handle<Condition>) -> Handle<Condition> {
    if conditions[c] == Condition::Const(false) {
        return c;
    }
    let span = conditions.span(c);
    conditions.append(Condition::Const(false), span)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::testing::{check_pass, compile, states_named};

    fn battery(comparison: &str, value: &str) -> String {
        format!(
            r#"<condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="{comparison}" value="{value}"/>"#
        )
    }

    /// A mission whose task `T` (inside `Outer`) has `conditions`, with an event scoped in `T`
    /// with `event`.
    fn mission(conditions: &str, event: &str) -> String {
        format!(
            r#"<mission name="m">
              <task name="Take off"><action name="TAKE_OFF"/></task>
              <task name="Outer">
                <skill name="RECOGNIZE_ARUCO_MARKERS"/>
                <task name="T">
                  {conditions}
                  <task name="Inner"><action name="STABILIZE"/></task>
                </task>
              </task>
              <task name="Other"><action name="MEMORIZE_POINT"><argument name="coordinates" label="p"/></action></task>
              <task name="Land"><action name="GO_TO_POINT"><argument name="coordinates" label="p"/></action></task>
              <event_handling>
                <event name="E">
                  <condition currentTask="Outer/T"/>
                  {event}
                  <action name="LAND"/>
                  <termination mode="END_MISSION"/>
                </event>
              </event_handling>
            </mission>"#
        )
    }

    const SCRIPTS: &[&str] = &[
        "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 50, observed_color = \"red\" }\n[[step]]\n[[step]]\naction = \"running\"\nset = { BATTERY_CHARGE_PERCENTAGE = 15, RECOGNIZED_ARUCO_MARKERS = [1] }\n[[step]]\naction = \"failed\"",
        "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 0 }\n[[step]]\n[[step]]\naction = \"running\"\nset = { BATTERY_CHARGE_PERCENTAGE = 100 }",
    ];

    /// The guards of task `Outer/T` and of the event after folding.
    fn folded(conditions: &str, event: &str) -> (Vec<Condition>, Vec<Condition>) {
        let (module, profile) = compile(&mission(conditions, event));
        let after = check_pass(&module, &profile, run, SCRIPTS);
        let [t] = states_named(&after, ["Outer/T"]);
        let of = |guard: &[Handle<Condition>]| {
            guard.iter().map(|c| after.conditions[*c].clone()).collect()
        };
        (
            of(&after.states[t].guard),
            of(&after.events[Handle::new(0)].guard),
        )
    }

    const FALSE: [Condition; 1] = [Condition::Const(false)];

    #[test]
    fn comparisons_outside_the_range_are_false_and_inside_kept() {
        assert_eq!(folded(&battery("less than", "0"), "").0, FALSE);
        assert_eq!(folded(&battery("greater than", "100"), "").0, FALSE);
        assert_eq!(
            folded(&battery("greater than or equal to", "0"), "")
                .0
                .len(),
            1
        );
        assert_eq!(
            folded(&battery("less than or equal to", "100"), "").0.len(),
            1,
            "no value is possible"
        );
        assert_eq!(folded("", &battery("less than", "0")).1, FALSE);
    }

    #[test]
    fn parameters_without_a_value_are_false() {
        let outcome =
            r#"<condition parameter="action confirmation" comparison="equal" value="success"/>"#;
        assert_eq!(
            folded(outcome, "").0,
            FALSE,
            "no outcome while the tree is walked"
        );
        assert_eq!(folded("", outcome).1.len(), 1, "events see it");
        let items = r#"<condition parameter="Item A found" comparison="equal" value="yes"/>"#;
        assert_eq!(
            folded("", items).1,
            FALSE,
            "nothing switches RECOGNIZE_ITEMS on"
        );
        let markers =
            r#"<condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="includes" value="1"/>"#;
        assert_eq!(folded("", markers).1.len(), 1);
    }

    #[test]
    fn current_task_in_a_task_guard_is_decided() {
        let task = |cmp: &str, path: &str| {
            format!(r#"<condition parameter="CURRENT_TASK" comparison="{cmp}" value="{path}"/>"#)
        };
        assert!(folded(&task("equal", "Outer"), "").0.is_empty());
        assert!(folded(&task("equal", "Outer/T"), "").0.is_empty());
        assert_eq!(folded(&task("equal", "Outer/T/Inner"), "").0, FALSE);
        assert_eq!(folded(&task("not equal to", "Outer"), "").0, FALSE);
        assert!(folded(&task("not equal to", "Land"), "").0.is_empty());
        // In the event scoped in T: an ancestor holds, a disjoint task cannot, T's child is open.
        assert!(folded("", &task("equal", "Outer")).1.is_empty());
        assert_eq!(folded("", &task("equal", "Land")).1, FALSE);
        assert_eq!(
            folded("", &task("not equal to", "Outer/T/Inner")).1.len(),
            1
        );
        assert_eq!(folded("", &task("not equal to", "Outer")).1, FALSE);
        let both = task("equal", "Outer/T/Inner") + &task("not equal to", "Outer/T/Inner");
        assert_eq!(folded("", &both).1, FALSE);
    }

    #[test]
    fn contradictions_are_false() {
        let pair = battery("less than", "10") + &battery("greater than", "20");
        assert_eq!(folded(&pair, "").0, FALSE);
        let pair =
            battery("less than or equal to", "10") + &battery("greater than or equal to", "10");
        assert_eq!(folded(&pair, "").0.len(), 2, "10 satisfies both");
        let pair = battery("less than", "10") + &battery("greater than or equal to", "10");
        assert_eq!(folded(&pair, "").0, FALSE);
        let pair = battery("equal", "10") + &battery("not equal to", "10");
        assert_eq!(folded("", &pair).1, FALSE);
        let color = |cmp: &str, v: &str| {
            format!(r#"<condition parameter="observed_color" comparison="{cmp}" value="{v}"/>"#)
        };
        assert_eq!(
            folded(&(color("equal", "red") + &color("equal", "blue")), "").0,
            FALSE
        );
        assert_eq!(
            folded(&(color("equal", "red") + &color("not equal to", "red")), "").0,
            FALSE
        );
        assert_eq!(
            folded(
                &(color("equal", "red") + &color("not equal to", "blue")),
                ""
            )
            .0
            .len(),
            2
        );
        let markers = |cmp: &str, v: &str| {
            format!(
                r#"<condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="{cmp}" value="{v}"/>"#
            )
        };
        assert_eq!(
            folded("", &(markers("equal", "1") + &markers("includes", "2"))).1,
            FALSE
        );
        assert_eq!(
            folded("", &(markers("includes", "1") + &markers("includes", "2")))
                .1
                .len(),
            2
        );
        let known = |v: &str| format!(r#"<condition label="p" comparison="known" value="{v}"/>"#);
        assert_eq!(folded(&(known("yes") + &known("no")), "").0, FALSE);
        assert_eq!(folded(&(known("yes") + &known("yes")), "").0.len(), 2);
    }

    #[test]
    fn labels_nothing_writes_are_never_known() {
        let known = |v: &str| format!(r#"<condition label="p" comparison="known" value="{v}"/>"#);
        for (value, expected) in [("yes", FALSE.to_vec()), ("no", vec![])] {
            let (mut module, profile) = compile(&mission(&known(value), ""));
            // The only writer turns into a wait, as if it had been removed.
            let [other] = states_named(&module, ["Other"]);
            let StateKind::Leaf(a) = module.states[other].kind else {
                unreachable!()
            };
            let wait = profile.find_action("WAIT").unwrap().id();
            module.actions[a] = crate::ir::ActionCall {
                action: crate::profile::ActionId(wait),
                arguments: Default::default(),
            };
            assert!(run(&mut module, &profile));
            let [t] = states_named(&module, ["Outer/T"]);
            let guard: Vec<Condition> = module.states[t]
                .guard
                .iter()
                .map(|c| module.conditions[*c].clone())
                .collect();
            assert_eq!(guard, expected);
        }
    }

    #[test]
    fn a_folded_condition_keeps_its_span_and_folding_is_idempotent() {
        let (mut module, profile) = compile(&mission(&battery("greater than", "100"), ""));
        let [t] = states_named(&module, ["Outer/T"]);
        let span = module.conditions.span(module.states[t].guard[0]);
        assert!(run(&mut module, &profile));
        assert_eq!(module.conditions.span(module.states[t].guard[0]), span);
        assert!(!run(&mut module, &profile));
    }
}
