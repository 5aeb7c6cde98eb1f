//! The script format on a hand-made vocabulary: binding errors with their place, replies by
//! action and by request, parameter changes over time, the battery and the kinematics.

use super::Script;
use crate::behavior::{Behavior, Role};
use crate::program::{
    Action, ArgValue, Argument, ArgumentDef, Call, Debug, NONE, ParamType, Parameter, Program,
    Range, Source, Vocabulary,
};
use crate::vm::{CallRef, ParamRef, Status, Vehicle};

/// An action of the built-in profile's, with its behaviour and roles as that profile gives them.
fn action(name: &str, arguments: &[&str]) -> Action {
    let behavior = match name {
        "TAKE_OFF" => Behavior::TakeOff,
        "LAND" => Behavior::Land,
        "GO_TO_POINT" => Behavior::GoToPoint,
        "MEMORIZE_POINT" => Behavior::Memorize,
        "WAIT" => Behavior::Hover,
        _ => Behavior::Stabilize,
    };
    let role = |argument: &str| match (behavior, argument) {
        (Behavior::GoToPoint, "coordinates") => Role::Point,
        (Behavior::GoToPoint, "relative coordinates") => Role::Offset,
        (Behavior::Hover, "duration") => Role::Duration,
        _ => Role::Other,
    };
    Action {
        name: name.into(),
        behavior,
        arguments: arguments
            .iter()
            .map(|a| ArgumentDef {
                name: (*a).into(),
                writes_label: name == "MEMORIZE_POINT",
                role: role(a),
                values: Vec::new(),
            })
            .collect(),
    }
}

fn parameter(name: &str, ty: ParamType, source: Source, values: &[&str]) -> Parameter {
    Parameter {
        name: name.into(),
        ty,
        source,
        skill: NONE,
        values: values.iter().map(|v| (*v).into()).collect(),
    }
}

/// Calls: 0 TAKE_OFF, 1 GO_TO_POINT (2, 0, 1), 2 GO_TO_POINT relative (0, 3, 0), 3 LAND.
fn program() -> Program {
    Program {
        vocabulary: Vocabulary {
            actions: vec![
                action("TAKE_OFF", &[]),
                action("GO_TO_POINT", &["coordinates", "relative coordinates"]),
                action("LAND", &[]),
            ],
            skills: vec![],
            parameters: vec![
                parameter(
                    "BATTERY_CHARGE_PERCENTAGE",
                    ParamType::Number,
                    Source::Vehicle,
                    &[],
                ),
                parameter(
                    "RECOGNIZED_ARUCO_MARKERS",
                    ParamType::Set,
                    Source::Vehicle,
                    &[],
                ),
                parameter(
                    "observed_color",
                    ParamType::Enum,
                    Source::Vehicle,
                    &["red", "green"],
                ),
                parameter("Item A found", ParamType::Bool, Source::Vehicle, &[]),
                parameter(
                    "ACTION_FAILURE",
                    ParamType::Enum,
                    Source::ActionFailure,
                    &["timeout", "general"],
                ),
            ],
        },
        points: vec![[2.0, 0.0, 1.0], [0.0, 3.0, 0.0]],
        calls: vec![
            Call {
                action: 0,
                arguments: Range::EMPTY,
            },
            Call {
                action: 1,
                arguments: Range::new(0, 1),
            },
            Call {
                action: 1,
                arguments: Range::new(1, 1),
            },
            Call {
                action: 2,
                arguments: Range::EMPTY,
            },
        ],
        arguments: vec![
            Argument {
                index: 0,
                value: ArgValue::Point(0),
            },
            Argument {
                index: 1,
                value: ArgValue::Point(1),
            },
        ],
        debug: Some(Debug {
            task_paths: vec!["a".into(), "a/b".into()],
            event_names: vec!["Low battery".into()],
            ..Debug::default()
        }),
        ..Program::default()
    }
}

fn fails(text: &str) -> String {
    Script::parse(text, &program())
        .expect_err("the script is refused")
        .to_string()
}

/// Requests `call`, then advances until it ends: the step it ended at and its status.
fn run(vehicle: &mut super::ScriptedVehicle<'_>, program: &Program, call: u32) -> (u64, Status) {
    let start = vehicle.step();
    vehicle.request(CallRef::new(program, call, &[]));
    for step in start + 1..start + 10_000 {
        vehicle.advance(step);
        let status = vehicle.status();
        if status != Status::Running {
            return (step, status);
        }
    }
    panic!("call {call} never ends");
}

#[test]
fn unknown_names_are_placed_and_the_closest_named() {
    let e = fails("[action.GO_TO_PIONT]\nduration = 2\n");
    assert!(e.starts_with("1:9:"), "{e}");
    assert!(
        e.contains("`GO_TO_PIONT`") && e.contains("did you mean `GO_TO_POINT`?"),
        "{e}"
    );
    // A name close to none the mission has is named alone.
    let e = fails("[action.FLY]\nduration = 2\n");
    assert!(
        e.starts_with("1:9:") && e.ends_with("no action `FLY`, nor one spelt close to it"),
        "{e}"
    );
    let e = fails("[[at]]\nt = 1\nset = { BATERY_CHARGE_PERCENTAGE = 3 }\n");
    assert!(
        e.starts_with("3:9:") && e.contains("`BATTERY_CHARGE_PERCENTAGE`"),
        "{e}"
    );
    let e = fails("[[request]]\ntask = \"a/c\"\n");
    assert!(e.starts_with("2:8:") && e.contains("`a/b`"), "{e}");
    let e = fails("[[at]]\nt = 0\nset = { ACTION_FAILURE = \"timeout\" }\n");
    assert!(e.contains("given by the runtime"), "{e}");
}

#[test]
fn bad_values_and_syntax_are_placed() {
    for (text, at, wanted) in [
        ("step = 0\n", "1:8:", "`step`"),
        ("step = \"x\"\n", "1:8:", "invalid script"),
        ("[defaults]\nduration = -1\n", "2:12:", "`duration`"),
        (
            "[defaults]\noutcome = \"lost\"\n",
            "2:11:",
            "unknown outcome",
        ),
        ("[defaults]\nreason = \"timeout\"\n", "2:10:", "only with"),
        ("[[request]]\nnth = 0\n", "2:7:", "counts from 1"),
        (
            "[[at]]\nt = 1\nset = { observed_color = \"blue\" }\n",
            "3:26:",
            "one of: red, green",
        ),
        (
            "[[at]]\nt = 1\nset = { BATTERY_CHARGE_PERCENTAGE = 120 }\n",
            "3:37:",
            "percentage",
        ),
        (
            "[[at]]\nt = 1\nset = { \"Item A found\" = 3 }\n",
            "3:26:",
            "`yes` or `no`",
        ),
        ("[vehicle]\nspeed = 3\n", "2:1:", "unknown field"),
        ("[[at]\n", "1:", "invalid script"),
    ] {
        let e = fails(text);
        assert!(e.starts_with(at) && e.contains(wanted), "{text:?}: {e}");
    }
}

#[test]
fn replies_by_action_then_by_request() {
    let p = program();
    let script = Script::parse(
        "step = 0.5\n[defaults]\nduration = 1\n[action.GO_TO_POINT]\nduration = 2\n\
         [[request]]\naction = \"GO_TO_POINT\"\nnth = 2\noutcome = \"failed\"\nreason = \"Timeout\"\nduration = 0.5\n",
        &p,
    )
    .expect("valid");
    let mut v = script.vehicle();
    assert_eq!(run(&mut v, &p, 0), (2, Status::Done));
    assert_eq!(run(&mut v, &p, 1), (6, Status::Done));
    assert_eq!(run(&mut v, &p, 2), (7, Status::Failed(0)));
    assert_eq!(v.failure_reason(), "Timeout");
    assert_eq!(run(&mut v, &p, 1), (11, Status::Done));
}

#[test]
fn the_vehicle_moves_toward_its_targets() {
    let p = program();
    let script = Script::parse(
        "[vehicle]\nstart = [1, 1, 0]\ntake_off_altitude = 2\n[defaults]\nduration = 1\n",
        &p,
    )
    .expect("valid");
    let mut v = script.vehicle();
    v.request(CallRef::new(&p, 0, &[]));
    v.advance(5);
    assert_eq!(v.here(), [1.0, 1.0, 1.0], "half-way up");
    assert_eq!(v.status(), Status::Running);
    v.advance(10);
    assert_eq!(v.status(), Status::Done);
    assert_eq!(v.position(), [1.0, 1.0, 2.0]);
    run(&mut v, &p, 1);
    assert_eq!(v.position(), [2.0, 0.0, 1.0]);
    run(&mut v, &p, 2);
    assert_eq!(v.position(), [2.0, 3.0, 1.0]);
    run(&mut v, &p, 3);
    assert_eq!(v.position(), [2.0, 3.0, 0.0]);
}

#[test]
fn values_change_over_time_and_the_battery_drains() {
    let p = program();
    let script = Script::parse(
        "step = 1\n[battery]\nstart = 50\ndrain = 2\n\
         [[at]]\nt = 3\nset = { RECOGNIZED_ARUCO_MARKERS = [4, 1, 4], observed_color = \"GREEN\", \"Item A found\" = \"yes\" }\n\
         [[at]]\nt = 5\nset = { BATTERY_CHARGE_PERCENTAGE = 80, observed_color = \"none\" }\n",
        &p,
    )
    .expect("valid");
    let mut v = script.vehicle();
    assert_eq!(v.parameter(0), Some(ParamRef::Number(50.0)));
    assert_eq!(v.parameter(1), None);
    v.advance(3);
    assert_eq!(v.parameter(0), Some(ParamRef::Number(44.0)));
    assert_eq!(v.parameter(1), Some(ParamRef::Set(&[1.0, 4.0])));
    assert_eq!(v.parameter(2), Some(ParamRef::Enum(1)));
    assert_eq!(v.parameter(3), Some(ParamRef::Bool(true)));
    v.advance(6);
    assert_eq!(v.parameter(0), Some(ParamRef::Number(78.0)));
    assert_eq!(v.parameter(2), None);
    v.advance(1000);
    assert_eq!(v.battery(), Some(0.0));
}

#[test]
fn every_prefix_of_the_shipped_scripts_is_read_or_refused() {
    let p = program();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../missions/scripts");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("missions/scripts")
        .map(|e| e.expect("an entry").path())
        .collect();
    files.sort();
    assert!(!files.is_empty());
    for path in files {
        let text = std::fs::read_to_string(&path).expect("a script");
        for end in (0..=text.len()).filter(|&i| text.is_char_boundary(i)) {
            if let Err(e) = Script::parse(&text[..end], &p) {
                assert!(e.line >= 1 && e.column >= 1, "{}: {e}", path.display());
            }
        }
    }
}
