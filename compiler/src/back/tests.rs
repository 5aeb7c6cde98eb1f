use super::{DebugInput, emit};
use crate::LineIndex;
use crate::compile::{Options, compile_source};
use crate::ir::{self, Module, StateKind};
use crate::limits::InputLimits;
use crate::profile::Profile;
use tml_runtime::program::{self as rt, NONE, Program};

const SEARCH: &str = include_str!("../../../missions/search_5_1.xml");
const IMAV: &str = include_str!("../../../missions/imav2016.xml");

/// Repeated constants, a shared body once the optimizer has run, an outcome and a failure test.
const CONSTANTS: &str = r#"<mission name="Constants">
  <task name="Up"><action name="TAKE_OFF"/></task>
  <task name="A"><action name="GO_TO_POINT"><argument name="coordinates" value="(1, 2, 3)"/></action></task>
  <task name="B"><action name="GO_TO_POINT"><argument name="coordinates" value="(1, 2, 3)"/></action></task>
  <task name="C"><action name="MOVE_FORWARDS"><argument name="distance" value="2"/></action></task>
  <task name="D"><action name="MOVE_FORWARDS"><argument name="distance" value="-0"/></action></task>
  <task name="E"><action name="MOVE_FORWARDS"><argument name="distance" value="0"/></action></task>
  <task name="Down"><action name="LAND"/></task>
  <event_handling>
    <event name="Low">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="2"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
    <event name="Lower">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="1"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
    <event name="Failed">
      <condition currentTask="C"/>
      <condition parameter="ACTION_FAILURE" comparison="equal" value="general"/>
      <termination mode="NEXT_TASK"/>
    </event>
  </event_handling>
</mission>"#;

fn module(source: &str, optimize: bool, profile: &Profile) -> Module {
    let compiled = compile_source(
        source,
        profile,
        &InputLimits::default(),
        Options { optimize },
    );
    compiled.module.expect("the mission compiles")
}

fn with_debug(source: &str, module: &Module, profile: &Profile) -> Program {
    let input = DebugInput {
        file: "m.xml",
        source,
    };
    emit(module, profile, Some(&input))
}

/// Names as a program without its debug section keeps them: by hash.
fn names<'a>(items: impl IntoIterator<Item = &'a rt::Name>) -> Vec<u32> {
    items.into_iter().map(|n| n.hash).collect()
}

fn hashes<const N: usize>(words: [&str; N]) -> Vec<u32> {
    words.iter().map(|w| rt::Name::hash_of(w)).collect()
}

#[test]
fn the_vocabulary_names_only_what_is_used_in_first_use_order() {
    let profile = Profile::builtin();
    let program = emit(&module(SEARCH, true, &profile), &profile, None);
    let v = &program.vocabulary;
    assert_eq!(
        names(v.actions.iter().map(|a| &a.name)),
        hashes([
            "TAKE_OFF",
            "STABILIZE",
            "MEMORIZE_POINT",
            "GO_TO_POINT",
            "LAND",
            "FLIP"
        ])
    );
    assert_eq!(
        names(&v.skills),
        hashes(["AVOID_OBSTACLES", "RECOGNIZE_ARUCO_MARKERS"])
    );
    assert_eq!(
        names(v.parameters.iter().map(|p| &p.name)),
        hashes(["RECOGNIZED_ARUCO_MARKERS", "BATTERY_CHARGE_PERCENTAGE"])
    );
    let memorize = &v.actions[2];
    assert!(!memorize.commands_vehicle());
    assert!(memorize.arguments.iter().any(|a| a.writes_label));
    assert!(v.actions[3].commands_vehicle());
    assert!(!v.actions[3].arguments.iter().any(|a| a.writes_label));
    let flip = &v.actions[5];
    assert_eq!(flip.arguments[0].value("front"), Some(0));
    let markers = &v.parameters[0];
    assert_eq!(
        (markers.ty, markers.source),
        (rt::ParamType::Set, rt::Source::Vehicle)
    );
    assert_eq!(markers.skill, 1, "fed by RECOGNIZE_ARUCO_MARKERS");
    assert_eq!(v.parameters[1].skill, NONE);
    assert_eq!(program.labels, 1);
    assert!(program.debug.is_none());
}

#[test]
fn constants_are_pooled_by_value() {
    let profile = Profile::builtin();
    let program = emit(&module(CONSTANTS, false, &profile), &profile, None);
    assert_eq!(program.points, [[1.0, 2.0, 3.0]]);
    let bits: Vec<u64> = program.numbers.iter().map(|x| x.to_bits()).collect();
    assert_eq!(
        bits,
        [2.0f64, -0.0, 0.0, 1.0].map(f64::to_bits),
        "one per bit pattern, in first-use order"
    );
    let failure = program
        .vocabulary
        .parameters
        .iter()
        .find(|p| p.source == rt::Source::ActionFailure)
        .expect("ACTION_FAILURE is used");
    assert_eq!(
        names(&failure.values),
        hashes(["timeout", "general", "infeasible"])
    );
    let ends: Vec<rt::Termination> = program.events.iter().map(|e| e.termination).collect();
    assert_eq!(
        ends,
        [
            rt::Termination::End(rt::Outcome::Aborted),
            rt::Termination::End(rt::Outcome::Aborted),
            rt::Termination::Next
        ]
    );
}

#[test]
fn states_follow_the_tree_and_agree_with_the_module() {
    let profile = Profile::builtin();
    for source in [SEARCH, IMAV, CONSTANTS] {
        for optimize in [false, true] {
            let module = module(source, optimize, &profile);
            let program = emit(&module, &profile, None);
            let tree = module.tree();
            assert_eq!(program.states.len(), tree.len());
            let index =
                |h: ir::Handle<ir::State>| tree.iter().position(|&s| s == h).unwrap() as u32;
            for (i, (&h, state)) in tree.iter().zip(&program.states).enumerate() {
                let ir = &module.states[h];
                assert_eq!(state.parent, ir.parent.map_or(NONE, index), "state {i}");
                assert_eq!(state.next, ir.next.map_or(NONE, index), "state {i}");
                assert_eq!(state.repeat, ir.repeat);
                assert_eq!(state.guard.len as usize, ir.guard.len());
                assert_eq!(state.entry.len as usize, ir.entry.len());
                match (&ir.kind, state.kind) {
                    (StateKind::Compound(children), rt::StateKind::Compound(range)) => {
                        let emitted = &program.children[range.indices()];
                        let expected: Vec<u32> = children.iter().map(|&c| index(c)).collect();
                        assert_eq!(emitted, expected.as_slice());
                    }
                    (StateKind::Leaf(a), rt::StateKind::Leaf(call)) => {
                        let call = program.calls[call as usize];
                        let name = &program.vocabulary.actions[call.action as usize].name;
                        assert!(name.is(&profile.action(module.actions[*a].action).name));
                        assert_eq!(
                            call.arguments.len as usize,
                            module.actions[*a].arguments.len()
                        );
                    }
                    other => panic!("state {i}: {other:?}"),
                }
            }
            assert_eq!(program.states[0].parent, NONE);
            assert_eq!(program.events.len(), module.events.len());
            assert_eq!(program, emit(&module, &profile, None), "deterministic");
        }
    }
}

#[test]
fn shared_bodies_share_their_calls() {
    let profile = Profile::builtin();
    let mut module = module(CONSTANTS, false, &profile);
    let first = module.events.handles().next().unwrap();
    let second = module.events.handles().nth(1).unwrap();
    module.events[second].body = module.events[first].body;
    let program = emit(&module, &profile, None);
    let body = |p: &Program, e: usize| p.body_calls[p.events[e].body.indices()].to_vec();
    assert_eq!(body(&program, 0), body(&program, 1));
    assert_eq!(program.body_calls.len(), 2, "a body list per event");
    let optimized = emit(&self::module(CONSTANTS, true, &profile), &profile, None);
    assert_eq!(
        body(&optimized, 0),
        body(&optimized, 1),
        "the optimizer shares equal bodies and the program keeps their calls shared"
    );
}

#[test]
fn the_debug_section_locates_every_record() {
    let profile = Profile::builtin();
    let module = module(SEARCH, true, &profile);
    let program = with_debug(SEARCH, &module, &profile);
    let debug = program.debug.as_ref().expect("asked for");
    assert_eq!(debug.file, "m.xml");
    assert_eq!(debug.mission, "Search for a subject (section 5.1)");
    assert_eq!(debug.task_paths, module.task_paths);
    assert_eq!(debug.event_names, ["Subject found", "Low battery"]);
    assert_eq!(debug.labels, ["start"]);
    assert_eq!(debug.state_locations.len(), program.states.len());
    assert_eq!(debug.call_locations.len(), program.calls.len());
    assert_eq!(debug.condition_locations.len(), program.conditions.len());
    assert_eq!(debug.event_locations.len(), program.events.len());
    let index = LineIndex::new(SEARCH);
    let at = |needle: &str| {
        let (line, column) =
            index.line_col(SEARCH.find(needle).unwrap() + needle.find('"').unwrap() + 1);
        rt::Location {
            line: line as u32,
            column: column as u32,
        }
    };
    let take_off = program
        .states
        .iter()
        .enumerate()
        .position(|(i, _)| debug.task_of(i as u32) == Some("Preparation/Take off"))
        .unwrap();
    assert_eq!(debug.state_locations[take_off], at("name=\"Take off\""));
    assert_eq!(debug.state_locations[0], at("<mission name=\"Search"));
    assert_eq!(debug.event_locations[1], at("event name=\"Low battery\""));
    assert!(
        debug.condition_locations.iter().all(|l| l.line > 1),
        "{:?}",
        debug.condition_locations
    );
    let stripped = emit(&module, &profile, None);
    assert_eq!(tml_runtime::binary::strip(&program), stripped);
}

#[test]
fn columns_count_characters() {
    let source = "<mission name=\"m\">\n  <task name=\"é\"><task name=\"ü\"><action name=\"LAND\"/></task></task>\n</mission>\n";
    let profile = Profile::builtin();
    let module = module(source, false, &profile);
    let program = with_debug(source, &module, &profile);
    let debug = program.debug.unwrap();
    assert_eq!(
        debug.state_locations[2],
        rt::Location {
            line: 2,
            column: 30
        }
    );
}
