//! One test per verifier rule: each case breaks exactly that rule in a program that verifies,
//! and checks the reason, the table and the record the refusal names.

mod programs;

use tml_runtime::behavior::{Behavior, Role};
use tml_runtime::program::{
    Action, ArgValue, Argument, ArgumentDef, Call, Condition, Effect, NONE, Name, Program, Range,
    StateKind, Termination, Value,
};
use tml_runtime::{MAX_REFERENCES, Table, binary, load, verify};

type Break = fn(&mut Program);

fn check(name: &str, breaking: Break, reason: &str, table: Table, index: Option<usize>) {
    let mut p = programs::imav();
    breaking(&mut p);
    let e = verify(p).expect_err(name);
    assert!(
        e.reason.contains(reason),
        "{name}: {:?} does not contain {reason:?}",
        e.reason
    );
    assert_eq!((e.table, e.index), (table, index), "{name}: {}", e.reason);
}

#[test]
fn the_base_program_verifies() {
    verify(programs::imav()).unwrap();
}

#[test]
fn the_tree_rules() {
    let cases: &[(&str, Break, &str, Table, Option<usize>)] = &[
        (
            "no states",
            |p| p.states.clear(),
            "there are no states",
            Table::States,
            None,
        ),
        (
            "root parent",
            |p| p.states[0].parent = 3,
            "the root (state 0) has parent 3",
            Table::States,
            Some(0),
        ),
        (
            "root leaf",
            |p| p.states[0].kind = StateKind::Leaf(0),
            "the root (state 0) is not compound",
            Table::States,
            Some(0),
        ),
        (
            "root next",
            |p| p.states[0].next = 1,
            "the root (state 0) has a sequence transition",
            Table::States,
            Some(0),
        ),
        (
            "root task",
            |p| p.debug.as_mut().unwrap().state_tasks[0] = 0,
            "the root (state 0) stands for task 0",
            Table::Debug,
            None,
        ),
        (
            "empty compound",
            |p| p.states[7].kind = StateKind::Compound(Range::EMPTY),
            "compound state 7 has no children",
            Table::States,
            Some(7),
        ),
        (
            "children outside",
            |p| {
                p.states[7].kind = StateKind::Compound(Range {
                    start: u32::MAX,
                    len: 2,
                })
            },
            "state 7's child list 4294967295..4294967297 is outside the children table",
            Table::States,
            Some(7),
        ),
        (
            "child out of range",
            |p| p.children[0] = 99,
            "names state 99, but there are 12 states",
            Table::Children,
            Some(0),
        ),
        (
            "state twice",
            |p| {
                let StateKind::Compound(root) = p.states[0].kind else {
                    unreachable!()
                };
                p.children[root.start as usize + 1] = 1;
                p.states[1].next = 1;
            },
            "state 1 appears twice in the task tree",
            Table::States,
            Some(1),
        ),
        (
            "not depth-first",
            |p| {
                let StateKind::Compound(root) = p.states[0].kind else {
                    unreachable!()
                };
                p.children
                    .swap(root.start as usize, root.start as usize + 1);
            },
            "state 2 is reached where depth-first order puts state 1",
            Table::States,
            Some(2),
        ),
        (
            "parent disagrees",
            |p| p.states[5].parent = 0,
            "state 5 is a child of state 3 but names 0 as its parent",
            Table::States,
            Some(5),
        ),
        (
            "next disagrees",
            |p| p.states[5].next = 7,
            "state 5's sequence transition is 7, not its next sibling 6",
            Table::States,
            Some(5),
        ),
        (
            "last has next",
            |p| p.states[11].next = 1,
            "state 11's sequence transition is 1, not its next sibling (none)",
            Table::States,
            Some(11),
        ),
        (
            "unreached state",
            |p| {
                let mut s = p.states[11];
                s.next = NONE;
                p.states.push(s);
                p.debug
                    .as_mut()
                    .unwrap()
                    .state_locations
                    .push(Default::default());
            },
            "state 12 is not in the task tree",
            Table::States,
            Some(12),
        ),
        (
            "repeat 0",
            |p| p.states[3].repeat = 0,
            "state 3 repeats 0 times",
            Table::States,
            Some(3),
        ),
        (
            "guard outside",
            |p| p.states[6].guard = Range { start: 40, len: 1 },
            "state 6's guard 40..41 is outside the guards table",
            Table::States,
            Some(6),
        ),
        (
            "entry outside",
            |p| p.states[7].entry = Range { start: 1, len: 9 },
            "state 7's entry effects 1..10 is outside the effects table",
            Table::States,
            Some(7),
        ),
        (
            "exit outside",
            |p| p.states[7].exit = Range { start: 9, len: 1 },
            "state 7's exit effects 9..10 is outside",
            Table::States,
            Some(7),
        ),
        (
            "leaf call",
            |p| p.states[1].kind = StateKind::Leaf(13),
            "leaf state 1 requests call 13, but there are 13 calls",
            Table::States,
            Some(1),
        ),
        (
            "leaf without task",
            |p| p.debug.as_mut().unwrap().state_tasks[2] = NONE,
            "leaf state 2 stands for no task",
            Table::Debug,
            None,
        ),
        (
            "task past debug",
            |p| p.debug.as_mut().unwrap().state_tasks[3] = 11,
            "state 3 stands for task 11, but the debug section names 11 tasks",
            Table::Debug,
            None,
        ),
        (
            "exit does not undo",
            |p| p.effects[3] = Effect::SkillOn(1),
            "state 7's exit effects 3..4 do not undo its entry effects 2..3",
            Table::States,
            Some(7),
        ),
        (
            "exit missing",
            |p| p.states[7].exit = Range::EMPTY,
            "state 7's exit effects 0..0 do not undo",
            Table::States,
            Some(7),
        ),
    ];
    for (name, breaking, reason, table, index) in cases {
        check(name, *breaking, reason, *table, *index);
    }
}

#[test]
fn the_depth_limit() {
    let deep = |n: usize| {
        let mut task = programs::leaf("leaf", "LAND", vec![]);
        for i in 0..n {
            task = programs::compound(&format!("c{i}"), vec![task]);
        }
        let mut b = programs::Builder::new();
        b.tree(&[], vec![task]);
        b.finish(false)
    };
    // The root, 126 compounds and a leaf: 128 states on the path.
    assert_eq!(verify(deep(126)).unwrap().max_depth(), 128);
    let e = verify(deep(127)).unwrap_err();
    assert_eq!(
        e.reason,
        "state 128 is at depth 129, deeper than the limit of 128"
    );
}

#[test]
fn the_table_rules() {
    let cases: &[(&str, Break, &str, Table, Option<usize>)] = &[
        (
            "guard condition",
            |p| p.guards[2] = 12,
            "guard entry 2 names condition 12, but there are 12 conditions",
            Table::Guards,
            Some(2),
        ),
        (
            "effect skill",
            |p| {
                p.effects[2] = Effect::SkillOn(2);
                p.effects[3] = Effect::SkillOff(2);
            },
            "effect 2 switches skill 2, but there are 2 skills",
            Table::Effects,
            Some(2),
        ),
        (
            "number",
            |p| p.numbers[1] = f64::NAN,
            "number 1 is not finite",
            Table::Numbers,
            Some(1),
        ),
        (
            "point",
            |p| p.points[2][1] = f64::INFINITY,
            "point 2 has a coordinate that is not finite",
            Table::Points,
            Some(2),
        ),
        (
            "labels limit",
            |p| p.labels = (1 << 24) + 1,
            "16777217 labels: more than the limit of 16777216",
            Table::Labels,
            None,
        ),
        (
            "duplicate action",
            |p| p.vocabulary.actions[1].name = "TAKE_OFF".into(),
            "action name `TAKE_OFF` appears twice",
            Table::Vocabulary,
            None,
        ),
        (
            "duplicate skill",
            |p| p.vocabulary.skills[1] = "AVOID_OBSTACLES".into(),
            "skill name `AVOID_OBSTACLES` appears twice",
            Table::Vocabulary,
            None,
        ),
        (
            "duplicate parameter",
            |p| p.vocabulary.parameters[1].name = "emergency".into(),
            "parameter name `emergency` appears twice",
            Table::Vocabulary,
            None,
        ),
        (
            "duplicate argument",
            |p| p.vocabulary.actions[2].arguments[1].name = "coordinates".into(),
            "argument of action `GO_TO_POINT` name `coordinates` appears twice",
            Table::Vocabulary,
            None,
        ),
        (
            "parameter skill",
            |p| p.vocabulary.parameters[1].skill = 2,
            "parameter `aruco_visual_markers` is fed by skill 2, but there are 2 skills",
            Table::Vocabulary,
            None,
        ),
    ];
    for (name, breaking, reason, table, index) in cases {
        check(name, *breaking, reason, *table, *index);
    }
}

#[test]
fn the_condition_rules() {
    fn set(p: &mut Program, i: usize, c: Condition) {
        p.conditions[i] = c;
    }
    let cases: &[(&str, Break, &str, Table, Option<usize>)] = &[
        (
            "parameter",
            |p| {
                set(
                    p,
                    1,
                    Condition::Compare {
                        parameter: 6,
                        comparison: tml_runtime::program::Comparison::Less,
                        value: Value::Number(0),
                    },
                )
            },
            "condition 1 tests parameter 6, but there are 6 parameters",
            Table::Conditions,
            Some(1),
        ),
        (
            "number index",
            |p| {
                set(
                    p,
                    1,
                    Condition::Compare {
                        parameter: 0,
                        comparison: tml_runtime::program::Comparison::Less,
                        value: Value::Number(4),
                    },
                )
            },
            "condition 1 compares with number 4, but there are 4 numbers",
            Table::Conditions,
            Some(1),
        ),
        (
            "number with enum",
            |p| {
                set(
                    p,
                    4,
                    Condition::Compare {
                        parameter: 3,
                        comparison: tml_runtime::program::Comparison::Equal,
                        value: Value::Number(0),
                    },
                )
            },
            "condition 4 compares parameter `action_failure` (Enum) with a number",
            Table::Conditions,
            Some(4),
        ),
        (
            "enum value",
            |p| {
                set(
                    p,
                    4,
                    Condition::Compare {
                        parameter: 3,
                        comparison: tml_runtime::program::Comparison::Equal,
                        value: Value::Enum(2),
                    },
                )
            },
            "condition 4 compares parameter `action_failure` with value 2, but it has 2 values",
            Table::Conditions,
            Some(4),
        ),
        (
            "enum with number",
            |p| {
                set(
                    p,
                    1,
                    Condition::Compare {
                        parameter: 0,
                        comparison: tml_runtime::program::Comparison::Equal,
                        value: Value::Enum(0),
                    },
                )
            },
            "condition 1 compares parameter `battery_charge_percentage` (Number) with an enumeration value",
            Table::Conditions,
            Some(1),
        ),
        (
            "bool with number",
            |p| {
                set(
                    p,
                    1,
                    Condition::Compare {
                        parameter: 0,
                        comparison: tml_runtime::program::Comparison::Equal,
                        value: Value::Bool(true),
                    },
                )
            },
            "condition 1 compares parameter `battery_charge_percentage` (Number) with yes or no",
            Table::Conditions,
            Some(1),
        ),
        (
            "task parameter",
            |p| {
                set(
                    p,
                    1,
                    Condition::Compare {
                        parameter: 5,
                        comparison: tml_runtime::program::Comparison::Equal,
                        value: Value::Number(0),
                    },
                )
            },
            "condition 1 compares parameter `current_task` (Task) with a number",
            Table::Conditions,
            Some(1),
        ),
        (
            "label",
            |p| {
                set(
                    p,
                    0,
                    Condition::Known {
                        label: 2,
                        known: true,
                    },
                )
            },
            "condition 0 tests label 2, but there are 2 labels",
            Table::Conditions,
            Some(0),
        ),
        (
            "state",
            |p| {
                set(
                    p,
                    6,
                    Condition::InState {
                        state: 12,
                        negated: false,
                    },
                )
            },
            "condition 6 tests state 12, but there are 12 states",
            Table::Conditions,
            Some(6),
        ),
    ];
    for (name, breaking, reason, table, index) in cases {
        check(name, *breaking, reason, *table, *index);
    }
}

#[test]
fn the_call_rules() {
    let cases: &[(&str, Break, &str, Table, Option<usize>)] = &[
        (
            "action",
            |p| p.calls[0].action = 7,
            "call 0 performs action 7, but there are 7 actions",
            Table::Calls,
            Some(0),
        ),
        (
            "arguments outside",
            |p| p.calls[0].arguments = Range { start: 12, len: 1 },
            "call 0's arguments 12..13 are outside the arguments table (12 entries)",
            Table::Calls,
            Some(0),
        ),
        (
            "argument index",
            |p| p.arguments[0].index = 1,
            "argument 0 of call 1 is argument 1 of `MEMORIZE_POINT`, which has 1",
            Table::Arguments,
            Some(0),
        ),
        (
            "argument twice",
            |p| {
                p.arguments[4] = Argument {
                    index: 0,
                    value: ArgValue::Point(0),
                }
            },
            "call 3 gives argument `coordinates` of `GO_TO_POINT` twice",
            Table::Arguments,
            Some(4),
        ),
        (
            "number",
            |p| p.arguments[4].value = ArgValue::Number(4),
            "argument 4 (`speed`) is number 4, but there are 4 numbers",
            Table::Arguments,
            Some(4),
        ),
        (
            "point",
            |p| p.arguments[3].value = ArgValue::Point(3),
            "argument 3 (`coordinates`) is point 3, but there are 3 points",
            Table::Arguments,
            Some(3),
        ),
        (
            "enum",
            |p| p.arguments[6].value = ArgValue::Enum(4),
            "argument 6 (`direction`) is value 4, but `direction` has 4 values",
            Table::Arguments,
            Some(6),
        ),
        (
            "text",
            |p| p.arguments[1].value = ArgValue::Text(1),
            "argument 1 (`message`) is text 1, but there are 1 texts",
            Table::Arguments,
            Some(1),
        ),
        (
            "label",
            |p| p.arguments[8].value = ArgValue::Label(2),
            "argument 8 (`coordinates`) is label 2, but there are 2 labels",
            Table::Arguments,
            Some(8),
        ),
        (
            "label writer",
            |p| p.arguments[0].value = ArgValue::Point(0),
            "argument 0 (`label` of `MEMORIZE_POINT`) writes a label but is not given one",
            Table::Arguments,
            Some(0),
        ),
        (
            "body call",
            |p| p.body_calls[1] = 13,
            "body call entry 1 names call 13, but there are 13 calls",
            Table::BodyCalls,
            Some(1),
        ),
    ];
    for (name, breaking, reason, table, index) in cases {
        check(name, *breaking, reason, *table, *index);
    }
}

#[test]
fn the_event_rules() {
    let cases: &[(&str, Break, &str, Table, Option<usize>)] = &[
        (
            "scope",
            |p| p.events[1].scope = 12,
            "event 1 is scoped in state 12, but there are 12 states",
            Table::Events,
            Some(1),
        ),
        (
            "guard",
            |p| p.events[1].guard = Range { start: 12, len: 1 },
            "event 1's guard 12..13 is outside the guards table (12 entries)",
            Table::Events,
            Some(1),
        ),
        (
            "body",
            |p| p.events[0].body = Range { start: 4, len: 2 },
            "event 0's body 4..6 is outside the body calls table (5 entries)",
            Table::Events,
            Some(0),
        ),
        (
            "repeat root",
            |p| p.events[2].termination = Termination::Repeat(0),
            "event 2's termination targets the root (state 0)",
            Table::Events,
            Some(2),
        ),
        (
            "abort past",
            |p| p.events[1].termination = Termination::Abort(12),
            "event 1's termination targets state 12, but there are 12 states",
            Table::Events,
            Some(1),
        ),
        (
            "jump root",
            |p| p.events[7].termination = Termination::Jump(0),
            "event 7's termination targets the root",
            Table::Events,
            Some(7),
        ),
        (
            "jump none",
            |p| p.events[7].termination = Termination::Jump(NONE),
            "event 7's termination targets state 4294967295",
            Table::Events,
            Some(7),
        ),
    ];
    for (name, breaking, reason, table, index) in cases {
        check(name, *breaking, reason, *table, *index);
    }
}

#[test]
fn the_debug_rules() {
    let cases: &[(&str, Break, &str, Table, Option<usize>)] = &[
        (
            "event names",
            |p| {
                p.debug.as_mut().unwrap().event_names.pop();
            },
            "the debug section has 8 event names for 9 events",
            Table::Debug,
            None,
        ),
        (
            "labels",
            |p| {
                p.debug.as_mut().unwrap().labels.push("x".into());
            },
            "the debug section has 3 label names for 2 labels",
            Table::Debug,
            None,
        ),
        (
            "state locations",
            |p| {
                p.debug.as_mut().unwrap().state_locations.pop();
            },
            "the debug section has 11 state locations for 12 states",
            Table::Debug,
            None,
        ),
        (
            "call locations",
            |p| {
                p.debug.as_mut().unwrap().call_locations.clear();
            },
            "the debug section has 0 call locations for 13 calls",
            Table::Debug,
            None,
        ),
        (
            "condition locations",
            |p| {
                p.debug.as_mut().unwrap().condition_locations.pop();
            },
            "the debug section has 11 condition locations for 12 conditions",
            Table::Debug,
            None,
        ),
        (
            "event locations",
            |p| {
                p.debug.as_mut().unwrap().event_locations.pop();
            },
            "the debug section has 8 event locations for 9 events",
            Table::Debug,
            None,
        ),
    ];
    for (name, breaking, reason, table, index) in cases {
        check(name, *breaking, reason, *table, *index);
    }
}

#[test]
fn a_refusal_names_the_offset_of_the_record() {
    let mut p = programs::imav();
    p.states[3].repeat = 0;
    let bytes = binary::write(&p);
    // State 3 is a compound of 4 repeated 3 times: its head byte and child count come right
    // before the repeat count, the first byte that changes.
    let original = binary::write(&programs::imav());
    let states = programs::section_at(&bytes, 7);
    let changed = (states..bytes.len())
        .find(|&i| bytes[i] != original[i])
        .unwrap();
    let state_at = changed - 2;
    let e = load(&bytes).unwrap_err();
    assert_eq!(e.offset, state_at, "{e}");
    assert_eq!(e.reason, "state 3 repeats 0 times (at least 1)");
    assert_eq!(
        e.to_string(),
        format!("at byte {}: state 3 repeats 0 times (at least 1)", state_at)
    );

    let mut p = programs::imav();
    p.vocabulary.skills[1] = "AVOID_OBSTACLES".into();
    let bytes = binary::write(&p);
    let vocabulary_at = programs::section_at(&bytes, 1);
    assert_eq!(load(&bytes).unwrap_err().offset, vocabulary_at);
}

/// The vocabulary refusals a file can carry come at the vocabulary section's offset.
fn refused_at_the_vocabulary(p: &Program, reason: &str) {
    let bytes = binary::write(p);
    let e = load(&bytes).unwrap_err();
    assert_eq!(e.offset, programs::section_at(&bytes, 1), "{e}");
    assert!(e.reason.contains(reason), "{e} does not say {reason:?}");
}

#[test]
fn two_names_with_one_hash() {
    // A known CRC-32 collision.
    assert_eq!(Name::hash_of("plumless"), Name::hash_of("buckeroo"));
    let mut p = programs::imav();
    p.vocabulary.skills = vec!["plumless".into(), "buckeroo".into()];
    let e = verify(p.clone()).unwrap_err();
    assert_eq!((e.table, e.index), (Table::Vocabulary, None), "{e}");
    let (a, b) = if e.reason.starts_with("skill names `buckeroo`") {
        ("buckeroo", "plumless")
    } else {
        ("plumless", "buckeroo")
    };
    assert_eq!(
        e.reason,
        format!(
            "skill names `{a}` and `{b}` have the same hash, so a vehicle cannot tell them apart"
        )
    );
    refused_at_the_vocabulary(&p, "have the same hash");
    // Stripped, the two are told apart by nothing at all.
    let e = verify(binary::strip(&p)).unwrap_err();
    let hash = format!("#{:08x}", Name::hash_of("plumless"));
    assert_eq!(e.reason, format!("skill name `{hash}` appears twice"));
}

#[test]
fn duplicate_words() {
    check(
        "argument word",
        |p| {
            let values = &mut p.vocabulary.actions[5].arguments[0].values;
            values[2] = values[0].clone();
        },
        "word of argument `direction` of `FLIP` name `front` appears twice",
        Table::Vocabulary,
        None,
    );
    check(
        "parameter word",
        |p| p.vocabulary.parameters[3].values[1] = "timeout".into(),
        "word of parameter `action_failure` name `timeout` appears twice",
        Table::Vocabulary,
        None,
    );
    let mut p = programs::imav();
    p.vocabulary.parameters[3].values[1] = "timeout".into();
    refused_at_the_vocabulary(&p, "word of parameter `action_failure` name `timeout`");
}

#[test]
fn a_name_whose_hash_is_not_its_texts() {
    let mut p = programs::imav();
    let name = &mut p.vocabulary.actions[2].name;
    name.hash ^= 1;
    let reason = format!(
        "the name `GO_TO_POINT` does not have its hash {:#010x}",
        name.hash
    );
    let e = verify(p).unwrap_err();
    assert_eq!((e.table, e.index), (Table::Vocabulary, None), "{e}");
    assert_eq!(e.reason, reason);
}

#[test]
fn a_name_without_its_text_beside_a_debug_section() {
    let mut p = programs::imav();
    p.vocabulary.skills[1].text = None;
    let e = verify(p.clone()).unwrap_err();
    assert_eq!((e.table, e.index), (Table::Vocabulary, None), "{e}");
    assert_eq!(
        e.reason,
        format!(
            "the name #{:08x} has no text although the debug section is there",
            Name::hash_of("RECOGNIZE_ARUCO_MARKERS")
        )
    );
    // Without the debug section a name needs no text.
    p.debug = None;
    verify(p).unwrap();
}

/// `n` leaves under the root, every state switching skill 0 on with the same `per_state`
/// entry effects (and their exit effects): the states' entries add up to `n + 1` times it.
fn entries(n: usize, per_state: usize) -> Program {
    let mut b = programs::Builder::new();
    let leaves = (0..n)
        .map(|i| programs::leaf(&format!("t{i}"), "LAND", vec![]))
        .collect();
    b.tree(&[], leaves);
    let mut p = b.finish(false);
    p.effects = vec![Effect::SkillOn(0); per_state];
    p.effects.extend(vec![Effect::SkillOff(0); per_state]);
    for state in &mut p.states {
        state.entry = Range::new(0, per_state);
        state.exit = Range::new(per_state, per_state);
    }
    p
}

#[test]
fn the_entry_effect_budget() {
    // 4096 states of 4096 entry effects each: exactly the limit.
    assert_eq!(4096 * 4096, MAX_REFERENCES);
    verify(entries(4095, 4096)).unwrap();
    let e = verify(entries(4096, 4096)).unwrap_err();
    assert_eq!((e.table, e.index), (Table::States, Some(4096)), "{e}");
    assert_eq!(
        e.reason,
        "the states' entry effects add up to more than the limit of 16777216"
    );
}

/// The program with an action of 4096 arguments (stripped names: hashes 0 to 4095) and
/// `calls` calls of it, each giving all of them (one shared range), the last only `last` of
/// them.
fn wide_calls(calls: usize, last: usize) -> Program {
    let mut p = binary::strip(&programs::imav());
    let action = p.vocabulary.actions.len() as u32;
    p.vocabulary.actions.push(Action {
        name: Name::new("WIDE"),
        behavior: Behavior::Stabilize,
        arguments: (0..4096)
            .map(|i| ArgumentDef {
                name: Name {
                    hash: i,
                    text: None,
                },
                writes_label: false,
                role: Role::Other,
                values: Vec::new(),
            })
            .collect(),
    });
    let start = p.arguments.len();
    p.arguments.extend((0..4096).map(|index| Argument {
        index,
        value: ArgValue::Bool(true),
    }));
    for k in 0..calls {
        let len = if k + 1 == calls { last } else { 4096 };
        p.calls.push(Call {
            action,
            arguments: Range::new(start, len),
        });
    }
    p
}

#[test]
fn the_argument_budget() {
    let given = programs::imav().arguments.len();
    let calls = programs::imav().calls.len();
    // 4096 calls of 4096 arguments, with those of the program's own calls: the last one over.
    let fits = MAX_REFERENCES - given - 4095 * 4096;
    verify(wide_calls(4096, fits)).unwrap();
    let e = verify(wide_calls(4096, fits + 1)).unwrap_err();
    assert_eq!(
        (e.table, e.index),
        (Table::Calls, Some(calls + 4095)),
        "{e}"
    );
    assert_eq!(
        e.reason,
        "the calls' arguments add up to more than the limit of 16777216"
    );
}
