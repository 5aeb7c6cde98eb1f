//! The optimizer: small passes over the IR, each keeping the reference interpreter's observable
//! behaviour (the [`crate::interp::Trace`]) identical for every environment, each in its own
//! file with the argument for its exactness in its module docs (and in `docs/optimizer.md`).
//!
//! Every pass is linear (or `n log n`) in the module, returns whether it changed anything and
//! leaves a valid module; passes that delete go through [`remap`], which rebuilds the arenas
//! compactly. Folding and removal feed each other (a removed state may have been a label's only
//! writer; a removal may leave a single child to flatten; a merge joins two guards), so the
//! first four passes repeat while they change something, a few rounds at most.

pub mod dead;
pub mod flatten;
pub mod guards;
pub mod remap;
pub mod share;
pub mod skills;
#[cfg(test)]
mod testing;

use crate::ir::Module;
use crate::profile::Profile;

/// A pass: rewrites the module, true when it changed something.
pub type Pass = fn(&mut Module, &Profile) -> bool;

/// The passes in the order [`optimize`] runs them, by name.
pub const PASSES: [(&str, Pass); 5] = [
    ("guards", guards::run),
    ("dead", dead::run),
    ("skills", skills::run),
    ("flatten", flatten::run),
    ("share", share::run),
];

/// How many times the first four passes may run.
const ROUNDS: usize = 4;

/// Runs every pass in order.
pub fn optimize(module: &mut Module, profile: &Profile) {
    let (repeated, last) = PASSES.split_at(PASSES.len() - 1);
    for _ in 0..ROUNDS {
        let mut changed = false;
        for (name, pass) in repeated {
            changed |= run_pass(name, *pass, module, profile);
        }
        if !changed {
            break;
        }
    }
    for (name, pass) in last {
        run_pass(name, *pass, module, profile);
    }
}

fn run_pass(name: &str, pass: Pass, module: &mut Module, profile: &Profile) -> bool {
    let changed = pass(module, profile);
    debug_assert_eq!(
        crate::ir::validate(module, profile),
        Ok(()),
        "the `{name}` pass left an invalid module"
    );
    changed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::testing::{check_pass, compile, tree_size};

    /// A mission where each pass enables the next: a label written only in a dead task.
    const MISSION: &str = r#"<mission name="m">
      <skill name="AVOID_OBSTACLES"/>
      <task name="Take off"><action name="TAKE_OFF"/></task>
      <task name="Never">
        <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="greater than" value="100"/>
        <action name="MEMORIZE_POINT"><argument name="coordinates" label="p"/></action>
      </task>
      <task name="Outer">
        <skill name="AVOID_OBSTACLES"/>
        <task name="Back">
          <condition label="p" comparison="known" value="yes"/>
          <action name="GO_TO_POINT"><argument name="coordinates" label="p"/></action>
        </task>
        <task name="Inner">
          <task name="Go"><action name="MOVE_FORWARDS"><argument name="distance" value="1"/></action></task>
        </task>
      </task>
      <task name="Land"><action name="LAND"/></task>
      <event_handling>
        <event name="Low">
          <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="20"/>
          <action name="LAND"/>
          <termination mode="ABORT_MISSION"/>
        </event>
        <event name="Very low">
          <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="5"/>
          <action name="LAND"/>
          <termination mode="ABORT_MISSION"/>
        </event>
      </event_handling>
    </mission>"#;

    #[test]
    fn the_shipped_missions_keep_their_traces() {
        let scripts = [
            "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 90 }\n[[step]]\n[[step]]\n[[step]]\naction = \"running\"\nset = { RECOGNIZED_ARUCO_MARKERS = [1], \"Item A found\" = \"yes\" }\n[[step]]\n[[step]]\naction = \"running\"\nset = { BATTERY_CHARGE_PERCENTAGE = 10 }",
            "[[step]]\n[[step]]\naction = \"failed\"\nreason = \"timeout\"",
        ];
        for source in [
            include_str!("../../../missions/search_5_1.xml"),
            include_str!("../../../missions/imav2016.xml"),
        ] {
            let (module, profile) = compile(source);
            check_pass(
                &module,
                &profile,
                |m, p| {
                    optimize(m, p);
                    true
                },
                &scripts,
            );
        }
    }

    #[test]
    fn the_passes_together_reach_a_fixed_point() {
        let (module, profile) = compile(MISSION);
        let scripts = [
            "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 90 }\n[[step]]\n[[step]]\naction = \"running\"\nset = { BATTERY_CHARGE_PERCENTAGE = 15 }",
        ];
        let after = check_pass(
            &module,
            &profile,
            |m, p| {
                optimize(m, p);
                true
            },
            &scripts,
        );
        // Never, Back and (by flattening) Outer/Inner and Inner/Go are gone: root, Take off,
        // the merged Outer/Inner/Go and Land.
        assert_eq!(tree_size(&after), 4, "{after:#?}");
        assert_eq!(after.bodies.len(), 1);
        let mut again = after.clone();
        for (name, pass) in PASSES {
            assert!(
                !pass(&mut again, &profile),
                "`{name}` is not at its fixed point"
            );
        }
    }
}
