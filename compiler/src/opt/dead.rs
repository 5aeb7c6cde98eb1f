//! Removing dead states and events: a state whose guard holds `Const(false)` is skipped on every
//! entry with no effect at all (S2), so its parent may as well not have it; a compound whose
//! children are all removed requests nothing either; an event whose guard holds `Const(false)`,
//! or whose scope is removed, never fires.
//!
//! Exactness. Skipping a child takes its sequence transition (S1), which is what the parent's
//! list without it does. A jump enters a target's ancestors without their guards (S11), so a
//! jump target and every state around it is kept; a `REPEAT_TASK` or `ABORT_TASK` target is its
//! event's scope and dies with it, and is kept only when it is not. A removed state is never
//! active while a guard outside it is evaluated or an action runs, so `InState` conditions on it
//! become constants (false, or true when negated). A compound that must stay but would lose all
//! its children keeps its first one (never entered, or entered only to be skipped). Events keep
//! their relative order, so priorities are unchanged (S8: a never-holding event takes part in no
//! rising edge). [`super::remap::compact`] then drops the unreachable nodes.

use super::remap;
use crate::ir::{Condition, Handle, Module, State, StateKind, Termination};
use crate::profile::Profile;

/// Removes dead states and events; true when something was removed.
pub fn run(module: &mut Module, _profile: &Profile) -> bool {
    let n = module.states.len();
    let never = |module: &Module, guard: &[Handle<Condition>]| {
        guard
            .iter()
            .any(|c| module.conditions[*c] == Condition::Const(false))
    };
    let live_events: Vec<bool> = module
        .events
        .iter()
        .map(|(_, e)| !never(module, &e.guard))
        .collect();

    let pinned = pinned(module, &live_events);
    // Post-order over the tree: a state is removable when it is not pinned and either never
    // passes its guard or has only removable children.
    let order = module.tree();
    let mut removable = vec![false; n];
    for &s in order.iter().rev() {
        if s == module.root || pinned[s.index()] {
            continue;
        }
        let state = &module.states[s];
        removable[s.index()] = never(module, &state.guard)
            || matches!(&state.kind, StateKind::Compound(c) if c.iter().all(|c| removable[c.index()]));
    }

    // Pre-order: detach the removable children of the states that stay.
    let mut removed = vec![false; n];
    let mut any = false;
    for &s in &order {
        if removed[s.index()] {
            for &c in module.children(s) {
                removed[c.index()] = true;
            }
            continue;
        }
        let StateKind::Compound(children) = &module.states[s].kind else {
            continue;
        };
        if !children.iter().any(|c| removable[c.index()]) {
            continue;
        }
        let mut kept: Vec<Handle<State>> = children
            .iter()
            .copied()
            .filter(|c| !removable[c.index()])
            .collect();
        if kept.is_empty() {
            kept.push(children[0]);
        }
        for &c in children {
            if removable[c.index()] && c != kept[0] {
                removed[c.index()] = true;
                any = true;
            }
        }
        for (i, &c) in kept.iter().enumerate() {
            module.states[c].next = kept.get(i + 1).copied();
        }
        module.states[s].kind = StateKind::Compound(kept);
    }
    if !any && live_events.iter().all(|l| *l) {
        return false;
    }

    // Conditions on removed states are constants; events in removed scopes or never holding go.
    for (_, condition) in module.conditions.iter_mut() {
        if let Condition::InState { state, negated } = *condition
            && removed[state.index()]
        {
            *condition = Condition::Const(negated);
        }
    }
    let keep: Vec<bool> = module
        .events
        .iter()
        .map(|(e, event)| {
            live_events[e.index()] && !removed[event.scope.index()] && !never(module, &event.guard)
        })
        .collect();
    remap::retain_events(module, &keep);
    remap::compact(module);
    true
}

/// The states that must stay in the tree: those a live event's termination enters without
/// their guard (jump targets and everything around them), or that an event targets when it is
/// not the event's own scope.
fn pinned(module: &Module, live_events: &[bool]) -> Vec<bool> {
    let mut pinned = vec![false; module.states.len()];
    for (e, event) in module.events.iter() {
        if !live_events[e.index()] {
            continue;
        }
        let target = match event.termination {
            Termination::Jump(t) => Some(t),
            Termination::Repeat(Some(t)) | Termination::Abort(Some(t)) if t != event.scope => {
                Some(t)
            }
            Termination::Repeat(_)
            | Termination::Abort(_)
            | Termination::Next
            | Termination::Continue
            | Termination::Final(_) => None,
        };
        let mut at = target;
        while let Some(s) = at {
            if pinned[s.index()] {
                break;
            }
            pinned[s.index()] = true;
            at = module.states[s].parent;
        }
    }
    pinned
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::testing::{check_pass, compile, states_named, tree_size};

    fn dead(module: &mut Module, profile: &Profile) -> bool {
        run(module, profile)
    }

    /// Makes the guard of the state of `path` false, as `guards` would.
    fn kill(module: &mut Module, path: &str) {
        let [s] = states_named(module, [path]);
        let c = module
            .conditions
            .append(Condition::Const(false), Default::default());
        module.states[s].guard = vec![c];
    }

    const SEQUENCE: &str = r#"<mission name="m">
      <task name="Take off"><action name="TAKE_OFF"/></task>
      <task name="Leg">
        <task name="A"><action name="STABILIZE"/></task>
        <task name="B">
          <task name="B1"><action name="MOVE_FORWARDS"><argument name="distance" value="1"/></action></task>
          <task name="B2"><action name="WAIT"><argument name="duration" value="2"/></action></task>
        </task>
        <task name="C"><action name="FLIP"/></task>
      </task>
      <task name="Land"><action name="LAND"/></task>
      <event_handling>
        <event name="In B">
          <condition currentTask="B"/>
          <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="50"/>
          <action name="STABILIZE"/>
          <termination mode="NEXT_TASK"/>
        </event>
        <event name="Not in B1">
          <condition parameter="CURRENT_TASK" comparison="not equal to" value="B1"/>
          <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="20"/>
          <action name="LAND"/>
          <termination mode="ABORT_MISSION"/>
        </event>
      </event_handling>
    </mission>"#;

    const SCRIPTS: &[&str] = &[
        "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 90 }\n[[step]]\n[[step]]\naction = \"running\"\nset = { BATTERY_CHARGE_PERCENTAGE = 40 }\n[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 10 }",
        "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 30 }\n[[step]]\naction = \"running\"\nrepeat = 3\n[[step]]\naction = \"failed\"",
    ];

    #[test]
    fn a_false_guard_removes_the_state_and_relinks_its_siblings() {
        let (mut module, profile) = compile(SEQUENCE);
        kill(&mut module, "Leg/B");
        let before = tree_size(&module);
        let after = check_pass(&module, &profile, dead, SCRIPTS);
        assert_eq!(tree_size(&after), before - 3);
        let [a, c] = states_named(&after, ["Leg/A", "Leg/C"]);
        assert_eq!(after.states[a].next, Some(c));
        assert_eq!(after.events.len(), 1, "the event scoped in B is gone");
        // `CURRENT_TASK not equal to B1` became `true` (B1 is never active).
        let guard = &after.events[Handle::new(0)].guard;
        assert!(
            guard
                .iter()
                .any(|c| after.conditions[*c] == Condition::Const(true))
        );
    }

    #[test]
    fn a_compound_left_empty_goes_too_but_never_the_root() {
        let (mut module, profile) = compile(SEQUENCE);
        for path in ["Leg/A", "Leg/B", "Leg/C"] {
            kill(&mut module, path);
        }
        let after = check_pass(&module, &profile, dead, SCRIPTS);
        assert_eq!(after.children(after.root).len(), 2, "Take off and Land");

        let (mut module, profile) = compile(SEQUENCE);
        for path in ["Take off", "Leg", "Land"] {
            kill(&mut module, path);
        }
        let after = check_pass(&module, &profile, dead, SCRIPTS);
        assert_eq!(
            after.children(after.root).len(),
            1,
            "the root keeps one child"
        );
    }

    #[test]
    fn jump_targets_and_their_ancestors_stay() {
        let source = SEQUENCE.replace(
            r#"<termination mode="NEXT_TASK"/>"#,
            r#"<termination mode="JUMP_TO_TASK" task="C"/>"#,
        );
        let source = source.replace(r#"currentTask="B""#, r#"currentTask="Take off""#);
        let (mut module, profile) = compile(&source);
        for path in ["Leg", "Leg/A", "Leg/B", "Leg/C"] {
            kill(&mut module, path);
        }
        let before = tree_size(&module);
        let after = check_pass(&module, &profile, dead, SCRIPTS);
        // A and B (with B1, B2) go; Leg and C, on the jump's way, stay.
        assert_eq!(tree_size(&after), before - 4);
        states_named(&after, ["Leg", "Leg/C"]);
    }

    #[test]
    fn never_holding_events_are_removed_in_order() {
        let (mut module, profile) = compile(SEQUENCE);
        let c = module
            .conditions
            .append(Condition::Const(false), Default::default());
        module.events[Handle::new(0)].guard.push(c);
        let after = check_pass(&module, &profile, dead, SCRIPTS);
        assert_eq!(after.events.len(), 1);
        assert_eq!(after.events[Handle::new(0)].name, "Not in B1");
        assert_eq!(after.bodies.len(), 1);
    }

    #[test]
    fn nothing_dead_changes_nothing() {
        let (mut module, profile) = compile(SEQUENCE);
        let before = format!("{module:?}");
        assert!(!run(&mut module, &profile));
        assert_eq!(format!("{module:?}"), before);
    }
}
