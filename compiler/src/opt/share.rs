//! Sharing identical handler bodies: events whose actions are the same, in the same order, with
//! the same arguments ([`ActionCall::same_as`]) point at one [`HandlerBody`], the first in event
//! order; the others (and their actions) are dropped. A body is only data the handler reads
//! (S9), and a request names its event, not its body, so nothing observable changes.
//!
//! Bodies are grouped by a hash of their actions and compared exactly within a group, so the
//! pass is linear; `-0` and `0` hash alike, as `same_as` finds them equal.

use super::remap;
use crate::ir::{ActionCall, Handle, HandlerBody, Module};
use crate::mission::ArgValue;
use crate::profile::Profile;
use rustc_hash::{FxHashMap, FxHasher};
use std::hash::{Hash, Hasher};

/// Makes events with identical bodies share one; true when some body was dropped.
pub fn run(module: &mut Module, _profile: &Profile) -> bool {
    let mut groups: FxHashMap<u64, Vec<Handle<HandlerBody>>> = FxHashMap::default();
    let mut shared_with: Vec<Option<Handle<HandlerBody>>> = vec![None; module.bodies.len()];
    let mut any = false;
    for e in module.events.handles() {
        let body = module.events[e].body;
        if shared_with[body.index()].is_some() {
            continue;
        }
        let key = hash_body(module, &module.bodies[body]);
        let group = groups.entry(key).or_default();
        match group
            .iter()
            .find(|b| **b == body || same_body(module, **b, body))
        {
            Some(&first) => {
                shared_with[body.index()] = Some(first);
                if first != body {
                    any = true;
                }
            }
            None => {
                group.push(body);
                shared_with[body.index()] = Some(body);
            }
        }
    }
    if !any {
        return false;
    }
    for (_, event) in module.events.iter_mut() {
        if let Some(first) = shared_with[event.body.index()] {
            event.body = first;
        }
    }
    remap::compact(module);
    true
}

fn same_body(module: &Module, a: Handle<HandlerBody>, b: Handle<HandlerBody>) -> bool {
    let (a, b) = (&module.bodies[a].actions, &module.bodies[b].actions);
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| module.actions[*x].same_as(&module.actions[*y]))
}

fn hash_body(module: &Module, body: &HandlerBody) -> u64 {
    let mut h = FxHasher::default();
    body.actions.len().hash(&mut h);
    for &a in &body.actions {
        hash_call(&module.actions[a], &mut h);
    }
    h.finish()
}

fn hash_call(call: &ActionCall, h: &mut FxHasher) {
    let number = |x: f64, h: &mut FxHasher| (if x == 0.0 { 0.0f64 } else { x }).to_bits().hash(h);
    call.action.0.hash(h);
    call.arguments.len().hash(h);
    for argument in &call.arguments {
        argument.index.hash(h);
        match &argument.value {
            ArgValue::Number(x) => {
                0u8.hash(h);
                number(*x, h);
            }
            ArgValue::Point(p) => {
                1u8.hash(h);
                p.iter().for_each(|x| number(*x, h));
            }
            ArgValue::Enum(i) => (2u8, *i).hash(h),
            ArgValue::Bool(b) => (3u8, *b).hash(h),
            ArgValue::Text(t) => (4u8, t).hash(h),
            ArgValue::Label(l) => (5u8, l.0).hash(h),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::testing::{check_pass, compile};

    const MISSION: &str = r#"<mission name="m">
      <task name="Take off"><action name="TAKE_OFF"/></task>
      <task name="Go"><action name="MOVE_FORWARDS"><argument name="distance" value="3"/></action></task>
      <task name="Land"><action name="LAND"/></task>
      <event_handling>
        <event name="Low">
          <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="20"/>
          <action name="GO_TO_POINT"><argument name="coordinates" value="(0, 0, 1)"/></action>
          <action name="LAND"/>
          <termination mode="ABORT_MISSION"/>
        </event>
        <event name="Red">
          <condition parameter="observed_color" comparison="equal" value="red"/>
          <action name="FLIP"/>
          <termination mode="CONTINUE"/>
        </event>
        <event name="Very low">
          <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="10"/>
          <action name="GO_TO_POINT"><argument name="coordinates" value="(0, 0, 1.0)"/></action>
          <action name="LAND"/>
          <termination mode="END_MISSION"/>
        </event>
        <event name="Other point">
          <condition parameter="observed_color" comparison="equal" value="blue"/>
          <action name="GO_TO_POINT"><argument name="coordinates" value="(0, 0, 2)"/></action>
          <action name="LAND"/>
          <termination mode="END_MISSION"/>
        </event>
        <event name="Front flip">
          <condition parameter="observed_color" comparison="equal" value="green"/>
          <action name="FLIP"/>
          <termination mode="CONTINUE"/>
        </event>
      </event_handling>
    </mission>"#;

    const SCRIPTS: &[&str] = &[
        "[[step]]\n[[step]]\naction = \"running\"\nset = { BATTERY_CHARGE_PERCENTAGE = 15 }\n[[step]]\naction = \"running\"\nset = { BATTERY_CHARGE_PERCENTAGE = 5 }",
        "[[step]]\n[[step]]\naction = \"running\"\nset = { observed_color = \"red\" }\n[[step]]\naction = \"running\"\nset = { observed_color = \"green\" }\n[[step]]\nset = { observed_color = \"blue\" }",
    ];

    #[test]
    fn identical_bodies_are_shared_and_the_rest_dropped() {
        let (module, profile) = compile(MISSION);
        let after = check_pass(&module, &profile, run, SCRIPTS);
        let body = |i: u32| after.events[Handle::new(i)].body;
        assert_eq!(body(0), body(2));
        assert_ne!(body(0), body(3), "another point is another body");
        assert_eq!(body(1), body(4));
        assert_eq!(after.bodies.len(), 3);
        assert_eq!(after.actions.len(), module.actions.len() - 3);
    }

    #[test]
    fn a_second_run_changes_nothing() {
        let (mut module, profile) = compile(MISSION);
        assert!(run(&mut module, &profile));
        assert!(!run(&mut module, &profile));
    }
}
