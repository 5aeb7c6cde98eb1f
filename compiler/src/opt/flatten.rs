//! Flattening single-child compounds: a compound C whose only child is X becomes one state M
//! that stands for both tasks (`tasks` = C's then X's, so the requesting task and `currentTask`
//! stay right), with C's guard then X's, C's entry effects then X's (exit reversed), X's body,
//! and C's place in the tree. References to X are redirected to M.
//!
//! When it is exact (S2-S4, S11), with Rc and Rx the repeat counts:
//! - Always needed: X's guard does not read a parameter fed by a skill C switches (M evaluates
//!   X's conditions before C's entry effects, the original after), and C's guard does not test
//!   `InState` X (false when C's guard is evaluated, but M is then active).
//! - Rc = 1 and C has no guard: M repeats Rx times, its guard is X's. Entering C is entering X.
//! - Or Rx = 1: M repeats Rc times with both guards: each run of C evaluated C's guard and
//!   then, in the same step, X's; a false one skips the run, and with it the remaining runs (S3:
//!   they would be identical). But a termination that enters or leaves X alone does not enter or
//!   leave C: a jump to X (skips C's guard), a `REPEAT_TASK` of X, or of the interrupted leaf
//!   when X is a leaf (keeps C's run count, skips C's guard), and unless Rc = 1 an `ABORT_TASK`
//!   of X or of the interrupted leaf X (C would go on with its next run); so these rule it out.
//!   Otherwise C is active exactly while X is whenever an action runs or a guard outside C is
//!   evaluated, so `InState` conditions and event scopes on C or X mean the same on M.
//!
//! The root is never merged into its child. Chains of single children merge bottom-up, the
//! merged state standing for X in the next merge. Skills switched on twice are left for `skills`.

use super::remap;
use crate::ir::{Condition, Effect, Handle, Module, State, StateKind, Termination};
use crate::profile::Profile;

/// Merges single-child compounds into their child; true when one was merged.
pub fn run(module: &mut Module, profile: &Profile) -> bool {
    let n = module.states.len();
    let mut targets = vec![Targets::default(); n];
    let (mut repeat_leaf, mut abort_leaf) = (false, false);
    for (_, event) in module.events.iter() {
        match event.termination {
            Termination::Jump(t) => targets[t.index()].jump = true,
            Termination::Repeat(Some(t)) => targets[t.index()].repeat = true,
            Termination::Abort(Some(t)) => targets[t.index()].abort = true,
            Termination::Repeat(None) => repeat_leaf = true,
            Termination::Abort(None) => abort_leaf = true,
            Termination::Next | Termination::Continue | Termination::Final(_) => {}
        }
    }
    let order = module.tree();
    let mut merged_into: Vec<Option<Handle<State>>> = vec![None; n];
    let resolve = |merged_into: &[Option<Handle<State>>], mut s: Handle<State>| {
        while let Some(to) = merged_into[s.index()] {
            s = to;
        }
        s
    };
    let mut any = false;
    for &c in order.iter().rev() {
        let x = match module.children(c) {
            [x] if c != module.root => *x,
            _ => continue,
        };
        let (outer, inner) = (&module.states[c], &module.states[x]);
        let x_leaf = matches!(inner.kind, StateKind::Leaf(_));
        let t = targets[x.index()];
        let skill_fed = inner.guard.iter().any(|g| match module.conditions[*g] {
            Condition::Compare { parameter, .. } => {
                profile.parameter(parameter).skill.is_some_and(|k| {
                    outer
                        .entry
                        .iter()
                        .any(|e| matches!(*e, Effect::SkillOn(j) | Effect::SkillOff(j) if j == k))
                })
            }
            Condition::Known { .. } | Condition::InState { .. } | Condition::Const(_) => false,
        });
        let tests_x = outer.guard.iter().any(|g| {
            matches!(module.conditions[*g],
                Condition::InState { state, .. } if resolve(&merged_into, state) == x)
        });
        let whole = outer.repeat == 1 && outer.guard.is_empty();
        // Terminations that enter X without C, or leave X and let C go on.
        let enters_x_alone = t.jump || t.repeat || (x_leaf && repeat_leaf);
        let leaves_x_alone = t.abort || (x_leaf && abort_leaf);
        let inner_once =
            inner.repeat == 1 && !enters_x_alone && (outer.repeat == 1 || !leaves_x_alone);
        if skill_fed || tests_x || !(whole || inner_once) {
            continue;
        }
        merge(module, c, x);
        merged_into[x.index()] = Some(c);
        let tc = &mut targets[c.index()];
        tc.jump |= t.jump;
        tc.repeat |= t.repeat;
        tc.abort |= t.abort;
        any = true;
    }
    if !any {
        return false;
    }
    // `order` lists parents first, so each state's representative is final before its children's.
    let mut to: Vec<Handle<State>> = (0..n as u32).map(Handle::new).collect();
    for &s in &order {
        if let Some(c) = merged_into[s.index()] {
            to[s.index()] = to[c.index()];
        }
    }
    remap::redirect_states(module, |s| to[s.index()]);
    remap::compact(module);
    true
}

#[derive(Clone, Copy, Default)]
struct Targets {
    jump: bool,
    repeat: bool,
    abort: bool,
}

/// Moves X into C: C keeps its place, X's slot leaves the tree.
fn merge(module: &mut Module, c: Handle<State>, x: Handle<State>) {
    let inner = std::mem::replace(&mut module.states[x], super::remap::vacant_state());
    if let StateKind::Compound(children) = &inner.kind {
        for &child in children {
            module.states[child].parent = Some(c);
        }
    }
    let outer = &mut module.states[c];
    outer.name = format!("{}/{}", outer.name, inner.name);
    outer.tasks.extend(inner.tasks);
    outer.guard.extend(inner.guard);
    outer.repeat = outer.repeat.max(inner.repeat);
    outer.entry.extend(inner.entry);
    let mut exit = inner.exit;
    exit.append(&mut outer.exit);
    outer.exit = exit;
    outer.kind = inner.kind;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::testing::{check_pass, compile, states_named, tree_size};

    fn mission(outer: &str, inner: &str, events: &str) -> String {
        format!(
            r#"<mission name="m">
              <task name="Take off"><action name="TAKE_OFF"/></task>
              <task name="C">
                <skill name="RECOGNIZE_ITEMS"/>
                {outer}
                <task name="X">
                  {inner}
                  <action name="MOVE_FORWARDS"><argument name="distance" value="1"/></action>
                </task>
              </task>
              <task name="Land"><action name="LAND"/></task>
              <event_handling>
                <event name="Low">
                  <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="50"/>
                  {events}
                </event>
              </event_handling>
            </mission>"#
        )
    }

    const SCRIPTS: &[&str] = &[
        "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 90 }\n[[step]]\n[[step]]\naction = \"running\"\nset = { BATTERY_CHARGE_PERCENTAGE = 40 }\n[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 60 }\n[[step]]\naction = \"running\"\nset = { BATTERY_CHARGE_PERCENTAGE = 45 }\n[[step]]\n[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 80 }",
        "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 70 }\n[[step]]\naction = \"running\"\n[[step]]\naction = \"running\"\nset = { BATTERY_CHARGE_PERCENTAGE = 30 }\n[[step]]\naction = \"failed\"",
    ];

    const GUARD: &str = r#"<condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="greater than" value="55"/>"#;

    fn flattens(source: &str) -> bool {
        let (module, profile) = compile(source);
        let after = check_pass(&module, &profile, run, SCRIPTS);
        tree_size(&after) < tree_size(&module)
    }

    #[test]
    fn a_single_child_merges_with_both_tasks_kept() {
        let source = mission("", "", r#"<termination mode="NEXT_TASK"/>"#);
        let (module, profile) = compile(&source);
        let after = check_pass(&module, &profile, run, SCRIPTS);
        assert_eq!(tree_size(&after), tree_size(&module) - 1);
        let [m] = states_named(&after, ["C/X"]);
        assert_eq!(after.states[m].tasks.len(), 2);
        assert_eq!(after.state_path(m), "C/X");
        assert!(matches!(after.states[m].kind, StateKind::Leaf(_)));
    }

    #[test]
    fn repeat_and_guard_combinations() {
        let next = r#"<termination mode="NEXT_TASK"/>"#;
        let twice = r#"<repeat times="2"/>"#;
        let guarded_twice = format!("{twice}{GUARD}");
        // C repeated with X once: fine, with both guards.
        assert!(flattens(&mission(&guarded_twice, GUARD, next)));
        // C once without a guard absorbs X's repeat.
        assert!(flattens(&mission("", &guarded_twice, next)));
        // Both repeated, or C guarded and X repeated: not merged.
        assert!(!flattens(&mission(twice, twice, next)));
        assert!(!flattens(&mission(GUARD, &guarded_twice, next)));
    }

    #[test]
    fn terminations_that_enter_or_leave_x_alone_prevent_it() {
        let twice = r#"<repeat times="2"/>"#;
        let jump = r#"<termination mode="JUMP_TO_TASK" task="X"/>"#;
        let repeat = r#"<termination mode="REPEAT_TASK"/>"#;
        let abort = r#"<termination mode="ABORT_TASK"/>"#;
        assert!(!flattens(&mission(GUARD, "", jump)));
        assert!(flattens(&mission("", "", jump)));
        assert!(!flattens(&mission(twice, "", repeat)));
        assert!(flattens(&mission("", twice, repeat)));
        assert!(!flattens(&mission(twice, "", abort)));
        assert!(flattens(&mission(GUARD, "", abort)));
    }

    #[test]
    fn a_guard_on_a_skill_of_c_prevents_it() {
        let seen = r#"<condition parameter="Item A found" comparison="equal" value="yes"/>"#;
        let next = r#"<termination mode="NEXT_TASK"/>"#;
        assert!(!flattens(&mission("", seen, next)));
    }

    #[test]
    fn a_guard_of_c_on_x_being_active_prevents_it() {
        let in_x = r#"<condition parameter="CURRENT_TASK" comparison="equal" value="X"/>"#;
        let next = r#"<termination mode="NEXT_TASK"/>"#;
        assert!(!flattens(&mission(in_x, "", next)));
        let in_c = r#"<condition parameter="CURRENT_TASK" comparison="equal" value="C"/>"#;
        assert!(flattens(&mission(in_c, in_c, next)));
    }

    #[test]
    fn chains_merge_and_references_follow() {
        let source = r#"<mission name="m">
          <task name="A"><task name="B"><task name="C">
            <task name="D"><action name="TAKE_OFF"/></task>
          </task></task></task>
          <task name="E"><action name="LAND"/></task>
          <event_handling>
            <event name="In C">
              <condition currentTask="A/B/C"/>
              <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="50"/>
              <termination mode="JUMP_TO_TASK" task="A/B/C/D"/>
            </event>
          </event_handling>
        </mission>"#;
        let (module, profile) = compile(source);
        let after = check_pass(&module, &profile, run, SCRIPTS);
        assert_eq!(tree_size(&after), 3, "the root, A/B/C/D and E");
        let [m] = states_named(&after, ["A/B/C/D"]);
        let event = &after.events[Handle::new(0)];
        assert_eq!((event.scope, event.termination), (m, Termination::Jump(m)));
    }
}
