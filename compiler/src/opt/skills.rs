//! Merging redundant skill switching: a state that switches on a skill one of its ancestors (or
//! the mission) already switches on drops that on/off pair, and so does a state that switches one
//! skill on twice.
//!
//! Exactness (S4): a skill is active while at least one active state has switched it on. An
//! ancestor is entered before and left after the state, and its entry effects are on whenever
//! the state is active (a jump runs the entry effects of the ancestors it enters), so the skill
//! is active exactly when it was; the state's own guard is evaluated before its entry effects
//! either way. A module where some state switches a skill *off* on entry (lowering makes none)
//! is left alone.

use crate::ir::{Effect, Module, StateKind};
use crate::profile::Profile;

/// Drops redundant skill switching; true when some state changed.
pub fn run(module: &mut Module, profile: &Profile) -> bool {
    let tree = module.tree();
    let only_on = tree.iter().all(|s| {
        module.states[*s]
            .entry
            .iter()
            .all(|e| matches!(e, Effect::SkillOn(_)))
    });
    if !only_on {
        return false;
    }
    // Depth-first with an explicit stack: `on[k]` counts the states on the current path that
    // switch skill `k` on.
    let mut on = vec![0u32; profile.skills.len()];
    let mut changed = false;
    let mut stack = vec![(module.root, false)];
    while let Some((s, leaving)) = stack.pop() {
        if leaving {
            for e in &module.states[s].entry {
                if let Effect::SkillOn(k) = *e {
                    on[k.0 as usize] -= 1;
                }
            }
            continue;
        }
        let state = &mut module.states[s];
        let before = state.entry.len();
        state.entry.retain(|e| match *e {
            Effect::SkillOn(k) if on[k.0 as usize] > 0 => false,
            Effect::SkillOn(k) => {
                on[k.0 as usize] += 1;
                true
            }
            Effect::SkillOff(_) => true,
        });
        if state.entry.len() != before {
            changed = true;
            state.exit = state
                .entry
                .iter()
                .rev()
                .map(|e| match *e {
                    Effect::SkillOn(k) | Effect::SkillOff(k) => Effect::SkillOff(k),
                })
                .collect();
        }
        stack.push((s, true));
        if let StateKind::Compound(children) = &module.states[s].kind {
            stack.extend(children.iter().rev().map(|c| (*c, false)));
        }
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::testing::{check_pass, compile, states_named};
    use crate::profile::SkillId;

    const MISSION: &str = r#"<mission name="m">
      <skill name="AVOID_OBSTACLES"/>
      <task name="Take off"><action name="TAKE_OFF"/></task>
      <task name="Search">
        <skill name="RECOGNIZE_ARUCO_MARKERS"/>
        <skill name="AVOID_OBSTACLES"/>
        <task name="Look">
          <skill name="RECOGNIZE_ARUCO_MARKERS"/>
          <skill name="RECOGNIZE_ITEMS"/>
          <action name="STABILIZE"/>
        </task>
        <task name="Go">
          <skill name="AVOID_OBSTACLES"/>
          <action name="MOVE_FORWARDS"><argument name="distance" value="2"/></action>
        </task>
      </task>
      <task name="Look again">
        <skill name="RECOGNIZE_ARUCO_MARKERS"/>
        <action name="STABILIZE"/>
      </task>
      <task name="Land"><action name="LAND"/></task>
      <event_handling>
        <event name="Marker">
          <condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="includes" value="1"/>
          <action name="FLIP"/>
          <termination mode="REPEAT_TASK"/>
        </event>
      </event_handling>
    </mission>"#;

    const SCRIPTS: &[&str] = &[
        "[[step]]\n[[step]]\naction = \"running\"\nset = { RECOGNIZED_ARUCO_MARKERS = [1] }\n[[step]]\nset = { RECOGNIZED_ARUCO_MARKERS = [] }\n[[step]]\naction = \"running\"\nset = { RECOGNIZED_ARUCO_MARKERS = [1] }",
    ];

    fn skills(module: &Module, path: &str) -> Vec<Effect> {
        let [s] = states_named(module, [path]);
        module.states[s].entry.clone()
    }

    #[test]
    fn skills_an_ancestor_has_on_are_dropped() {
        let (module, profile) = compile(MISSION);
        let after = check_pass(&module, &profile, run, SCRIPTS);
        let id = |name: &str| SkillId(profile.find_skill(name).unwrap().id());
        assert_eq!(
            skills(&after, "Search"),
            [Effect::SkillOn(id("RECOGNIZE_ARUCO_MARKERS"))]
        );
        assert_eq!(
            skills(&after, "Search/Look"),
            [Effect::SkillOn(id("RECOGNIZE_ITEMS"))]
        );
        assert_eq!(skills(&after, "Search/Go"), []);
        assert_eq!(
            skills(&after, "Look again"),
            [Effect::SkillOn(id("RECOGNIZE_ARUCO_MARKERS"))],
            "a sibling's skill is not an ancestor's"
        );
        let [look] = states_named(&after, ["Search/Look"]);
        assert_eq!(
            after.states[look].exit,
            [Effect::SkillOff(id("RECOGNIZE_ITEMS"))]
        );
    }

    #[test]
    fn a_second_run_changes_nothing() {
        let (mut module, profile) = compile(MISSION);
        assert!(run(&mut module, &profile));
        assert!(!run(&mut module, &profile));
    }
}
