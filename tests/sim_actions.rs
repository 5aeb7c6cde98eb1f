//! Each action carried out, and each of its failures as the mission sees it.

mod support;

use nalgebra::{Point2, Point3, Vector2};
use support::flying::{compile, fly, fly_unchecked, mission, reason, tasks};
use tml_runtime::program::{NONE, Outcome};
use tml_runtime::vm::Status;
use tml_sim::{FlightMode, SimFaultKind};
use tml_vehicle::test_world::{empty_room, room};
use tml_vehicle::world::{Bucket, Fault, FaultKind, Frame, Item, Marker, Obstacle, Shape, Zone};

const TAKE_OFF: &str = r#"<action name="TAKE_OFF"/>"#;
const LAND: &str = r#"<action name="LAND"/>"#;
/// Makes ACTION_FAILURE part of the program, so that reasons have indices.
const ON_FAILURE: &str = r#"<event name="failed"><condition parameter="ACTION_FAILURE" comparison="equal" value="timeout"/><termination mode="ABORT_MISSION"/></event>"#;

fn act(name: &str, args: &[(&str, &str)]) -> String {
    let a: String = args
        .iter()
        .map(|(n, v)| format!(r#"<argument name="{n}" value="{v}"/>"#))
        .collect();
    format!(r#"<action name="{name}">{a}</action>"#)
}

fn go(x: f64, y: f64, z: f64) -> String {
    act(
        "GO_TO_POINT",
        &[("coordinates", &format!("({x}, {y}, {z})"))],
    )
}

/// The paper's search mission from `../shared`, or `None` (with a notice) where it is absent.
fn search_square() -> Option<String> {
    let path = support::shared_path("corpus/aerostack/d1_search_in_a_square_gregale.xml")?;
    Some(std::fs::read_to_string(path).unwrap())
}

#[test]
fn the_search_mission_flies_the_square_and_lands_home() {
    let Some(mission_text) = search_square() else {
        return;
    };
    let v = compile(&mission_text);
    let run = fly(&empty_room(), &v, 0, 300.0);
    assert_eq!(run.outcome, Some(Outcome::Completed), "{:?}", run.notes);
    let end = run.last();
    assert_eq!(end.mode, FlightMode::Landed);
    assert!((end.pos[0] - 4.0).hypot(end.pos[1] - 4.0) < 0.3, "{end:?}");
    for corner in [(6.0, 4.0), (6.0, 6.0), (4.0, 6.0)] {
        assert!(
            run.samples
                .iter()
                .any(|s| (s.pos[0] - corner.0).hypot(s.pos[1] - corner.1) < 0.06)
        );
    }
}

#[test]
fn the_search_mission_detours_round_the_pole() {
    let Some(mission_text) = search_square() else {
        return;
    };
    let v = compile(&mission_text);
    let run = fly(&room(), &v, 0, 300.0);
    assert_eq!(run.outcome, Some(Outcome::Completed), "{:?}", run.notes);
}

#[test]
fn seeing_the_subjects_marker_returns_home() {
    let Some(mission_text) = search_square() else {
        return;
    };
    let mut w = empty_room();
    // On the second leg's side, facing back at the square.
    w.markers.push(Marker {
        id: 0,
        position: Point3::new(6.0, 8.5, 1.0),
        facing_deg: -90.0,
    });
    let run = fly(&w, &compile(&mission_text), 0, 300.0);
    assert_eq!(run.outcome, Some(Outcome::Aborted), "{:?}", run.notes);
    assert!(run.noted("marker 0 seen"));
    assert_eq!(run.fired.len(), 1);
    let end = run.last();
    assert_eq!(end.mode, FlightMode::Landed);
    assert!((end.pos[0] - 4.0).hypot(end.pos[1] - 4.0) < 0.1, "{end:?}");
}

#[test]
fn a_battery_drop_fires_low_battery() {
    let Some(mission_text) = search_square() else {
        return;
    };
    let mut w = empty_room();
    w.faults.push(Fault {
        at: 8.0,
        kind: FaultKind::BatteryDrop { percent: 80.0 },
    });
    let run = fly(&w, &compile(&mission_text), 0, 300.0);
    assert_eq!(run.outcome, Some(Outcome::Aborted));
    assert!(run.noted("fault: the battery drops by 80.0 %"));
    assert_eq!(run.last().mode, FlightMode::Landed);
}

#[test]
fn a_scripted_take_off_failure_fails_the_take_off() {
    let mut w = empty_room();
    w.faults.push(Fault {
        at: 0.0,
        kind: FaultKind::ActionFailure {
            action: Some("TAKE_OFF".into()),
            reason: "general".into(),
        },
    });
    let v = compile(&mission(&tasks(&[TAKE_OFF, LAND]), ON_FAILURE));
    let run = fly(&w, &v, 0, 10.0);
    assert_eq!(run.ends[0].1, Status::Failed(reason(&v, "general")));
    assert_eq!(run.samples[1].mode, FlightMode::Landed);
}

/// How the last of `actions` ended (those before it must succeed: a failure ends the mission).
fn last_status(world: &tml_vehicle::world::World, actions: &[&str]) -> (Status, u32) {
    let v = compile(&mission(&tasks(actions), ON_FAILURE));
    let run = fly(world, &v, 0, 60.0);
    let statuses = run.statuses();
    assert_eq!(statuses.len(), actions.len(), "{:?}", run.notes);
    assert!(
        statuses[..actions.len() - 1]
            .iter()
            .all(|s| *s == Status::Done)
    );
    (statuses[actions.len() - 1], reason(&v, "general"))
}

fn fails(world: &tml_vehicle::world::World, actions: &[&str], why: &str) {
    let v = compile(&mission(&tasks(actions), ON_FAILURE));
    let run = fly(world, &v, 0, 60.0);
    let (status, general) = last_status(world, actions);
    assert_eq!(status, Status::Failed(general), "{actions:?}");
    assert!(run.noted(why), "{:?}", run.notes);
}

#[test]
fn airborne_actions_fail_on_the_ground_and_take_off_fails_in_the_air() {
    let w = empty_room();
    fails(&w, &[LAND], "not flying");
    fails(&w, &[&go(5.0, 5.0, 1.0)], "not flying");
    fails(&w, &["<action name=\"STABILIZE\"/>"], "not flying");
    fails(&w, &[TAKE_OFF, TAKE_OFF], "already airborne");
    assert_eq!(last_status(&w, &[TAKE_OFF, LAND]).0, Status::Done);
}

#[test]
fn without_action_failure_in_the_program_the_reason_is_none() {
    let v = compile(&mission(&tasks(&[LAND]), ""));
    let run = fly(&empty_room(), &v, 0, 5.0);
    assert_eq!(run.statuses(), [Status::Failed(NONE)]);
}

#[test]
fn a_long_flight_times_out() {
    let mut w = empty_room();
    w.vehicle.action_timeout = 5.0;
    let v = compile(&mission(
        &tasks(&[TAKE_OFF, &go(8.0, 12.0, 1.0), LAND]),
        ON_FAILURE,
    ));
    let run = fly_unchecked(&w, &v, 0, 60.0);
    assert_eq!(run.ends[1].1, Status::Failed(reason(&v, "timeout")));
    assert!(run.noted("GO_TO_POINT fails: timed out"));
}

#[test]
fn move_rotate_and_move_forwards_go_where_the_heading_says() {
    let v = compile(&mission(
        &tasks(&[
            TAKE_OFF,
            &act("ROTATE_YAW", &[("orientation angle", "90")]),
            &act("MOVE_FORWARDS", &[("distance", "2")]),
            &act("ROTATE_YAW", &[("rotation angle", "-90")]),
            &act("MOVE", &[("direction", "left"), ("distance", "1")]),
            &act("MOVE", &[("coordinates", "(1, 0, 0.5)")]),
            &act("GO_TO_POINT", &[("relative coordinates", "(0, -1, 0)")]),
        ]),
        "",
    ));
    let run = fly(&empty_room(), &v, 0, 60.0);
    assert_eq!(run.outcome, Some(Outcome::Completed), "{:?}", run.notes);
    let end = run.last();
    let want = [5.0, 6.0, 1.2];
    for (got, want) in end.pos.iter().zip(want) {
        assert!((got - want).abs() < 0.06, "{end:?}");
    }
    // GO_TO_POINT turned to face its travel (south); the MOVEs kept the heading.
    assert!((end.yaw_deg + 90.0).abs() < 1.0, "{end:?}");
}

#[test]
fn flip_needs_height() {
    let w = empty_room();
    fails(
        &w,
        &[TAKE_OFF, &go(4.0, 4.0, 0.3), "<action name=\"FLIP\"/>"],
        "too low to flip",
    );
    let done = last_status(&w, &[TAKE_OFF, "<action name=\"FLIP\"/>"]);
    assert_eq!(done.0, Status::Done, "at the take-off altitude");
}

fn item_world() -> tml_vehicle::world::World {
    let mut w = empty_room();
    w.items.push(Item {
        name: "A".into(),
        position: Point3::new(2.0, 2.0, 0.0),
    });
    w.buckets.push(Bucket {
        name: "A".into(),
        position: Point3::new(7.0, 2.0, 0.0),
        radius: 0.3,
    });
    w
}

#[test]
fn an_item_is_picked_up_carried_and_delivered() {
    let v = compile(&mission(
        &tasks(&[
            TAKE_OFF,
            &go(2.3, 2.2, 0.7),
            "<action name=\"PICK_UP_ITEM\"/>",
            &go(7.2, 1.7, 1.0),
            "<action name=\"DROP_ITEM\"/>",
            LAND,
        ]),
        "",
    ));
    let run = fly(&item_world(), &v, 0, 60.0);
    assert_eq!(run.outcome, Some(Outcome::Completed), "{:?}", run.notes);
    let item = &run.sim.items()[0];
    assert!(item.delivered && !item.carried, "{item:?}");
    assert!(run.noted("item A picked up") && run.noted("item A delivered into bucket A"));
    assert!(run.samples.iter().any(|s| s.carrying == Some(0)));
}

#[test]
fn pick_up_and_drop_fail_for_physical_reasons() {
    let w = item_world();
    let (pick, drop) = (
        "<action name=\"PICK_UP_ITEM\"/>",
        "<action name=\"DROP_ITEM\"/>",
    );
    fails(&w, &[TAKE_OFF, drop], "carrying nothing");
    fails(&w, &[TAKE_OFF, pick], "nothing to pick up");
    fails(&w, &[TAKE_OFF, &go(2.0, 2.0, 2.0), pick], "too high");
    fails(
        &w,
        &[TAKE_OFF, &go(2.0, 2.0, 1.0), pick, pick],
        "already carrying",
    );
    let v = compile(&mission(
        &tasks(&[TAKE_OFF, &go(2.0, 2.0, 1.0), pick, &go(3.0, 2.0, 1.0), drop]),
        "",
    ));
    let run = fly(&w, &v, 0, 60.0);
    assert_eq!(run.outcome, Some(Outcome::Completed));
    let item = &run.sim.items()[0];
    let [x, y, z] = item.position;
    assert!(
        !item.delivered && (x - 3.0).hypot(y - 2.0) < 0.05 && z == 0.0,
        "{item:?}"
    );
}

#[test]
fn items_and_buckets_are_recognised_below() {
    let events = r#"<event name="item"><condition parameter="Item A found" comparison="equal" value="yes"/><action name="MEMORIZE_POINT"><argument name="coordinates" label="item"/></action><termination mode="CONTINUE"/></event>"#;
    let body = format!(
        r#"<task name="look"><skill name="RECOGNIZE_ITEMS"/>{}</task>{}"#,
        tasks(&[TAKE_OFF, &go(2.0, 5.0, 0.7)]),
        r#"<task name="back"><condition label="item" comparison="known" value="yes"/><action name="GO_TO_POINT"><argument name="coordinates" label="item"/></action></task>"#
    );
    let mut w = item_world();
    w.items[0].position = Point3::new(2.0, 4.5, 0.0);
    let v = compile(&mission(&body, events));
    let run = fly(&w, &v, 0, 60.0);
    assert_eq!(run.outcome, Some(Outcome::Completed), "{:?}", run.notes);
    assert_eq!(run.fired.len(), 1);
}

#[test]
fn go_to_rectangle_searches_for_the_frame_and_flies_through_it() {
    let mut w = empty_room();
    w.frames.push(Frame {
        color: "red".into(),
        center: Point3::new(4.0, 8.0, 0.9),
        width: 1.0,
        height: 1.0,
        facing_deg: -90.0,
    });
    let v = compile(&mission(
        &tasks(&[TAKE_OFF, &act("GO_TO_RECTANGLE", &[("frame color", "red")])]),
        "",
    ));
    let run = fly(&w, &v, 0, 60.0);
    assert_eq!(run.outcome, Some(Outcome::Completed), "{:?}", run.notes);
    let end = run.last();
    assert!(
        (end.pos[0] - 4.0).abs() < 0.06 && (end.pos[1] - 9.0).abs() < 0.06,
        "{end:?}"
    );
    assert!((end.yaw_deg - 90.0).abs() < 1.0);
    let v = compile(&mission(
        &tasks(&[
            TAKE_OFF,
            &act("GO_TO_RECTANGLE", &[("frame color", "blue")]),
        ]),
        ON_FAILURE,
    ));
    let run = fly(&w, &v, 0, 60.0);
    assert_eq!(run.ends[1].1, Status::Failed(reason(&v, "general")));
}

#[test]
fn explore_space_sweeps_the_zone() {
    let mut w = room();
    w.zones.push(Zone {
        name: "square".into(),
        min: Point2::new(3.0, 2.0),
        max: Point2::new(7.0, 6.0),
    });
    let body = format!(
        r#"<task name="all"><skill name="AVOID_OBSTACLES"/>{}</task>"#,
        tasks(&[
            TAKE_OFF,
            &go(3.6, 2.6, 1.0),
            &act("EXPLORE_SPACE", &[("build map", "yes")]),
            LAND
        ])
    );
    let run = fly(&w, &compile(&mission(&body, "")), 0, 200.0);
    assert_eq!(run.outcome, Some(Outcome::Completed), "{:?}", run.notes);
    for (x, y) in [(6.5, 2.5), (3.5, 5.5), (6.5, 5.5)] {
        assert!(
            run.samples
                .iter()
                .any(|s| (s.pos[0] - x).hypot(s.pos[1] - y) < 0.1),
            "{x} {y}"
        );
    }
}

#[test]
fn an_obstacle_that_appears_is_planned_around() {
    let mut w = empty_room();
    w.obstacles.push(Obstacle {
        name: "box".into(),
        shape: Shape::Box {
            center: Point2::new(4.0, 8.0),
            size: Vector2::new(1.0, 1.0),
        },
        height: 2.0,
        appears_at: Some(4.0),
    });
    let body = format!(
        r#"<task name="all"><skill name="AVOID_OBSTACLES"/>{}</task>"#,
        tasks(&[TAKE_OFF, &go(4.0, 11.0, 1.0)])
    );
    let run = fly(&w, &compile(&mission(&body, "")), 0, 60.0);
    assert_eq!(run.outcome, Some(Outcome::Completed), "{:?}", run.notes);
    assert!(run.noted("obstacle box appears") && run.noted("replanned around obstacle box"));
    // Without avoidance it flies into it.
    let run = fly(
        &w,
        &compile(&mission(&tasks(&[TAKE_OFF, &go(4.0, 11.0, 1.0)]), "")),
        0,
        60.0,
    );
    let fault = run.fault.expect("a crash");
    assert_eq!(
        fault.kind,
        SimFaultKind::Collision {
            obstacle: Some("box".into())
        },
        "{fault:?}"
    );
}

#[test]
fn a_localisation_loss_drifts_the_estimate_until_a_marker_corrects_it() {
    let mut w = empty_room();
    w.faults.push(Fault {
        at: 4.0,
        kind: FaultKind::LocalizationLoss {
            drift: Vector2::new(0.2, 0.0),
            duration: 2.0,
        },
    });
    w.markers.push(Marker {
        id: 3,
        position: Point3::new(4.0, 9.0, 1.0),
        facing_deg: -90.0,
    });
    let v = compile(&mission(
        &tasks(&[
            TAKE_OFF,
            &act("WAIT", &[("duration", "3")]),
            &go(4.0, 5.0, 0.7),
        ]),
        "",
    ));
    let run = fly(&w, &v, 0, 60.0);
    let end = run.last();
    // It believes it is at (4, 5) but is 0.4 m west of it.
    assert!(
        (end.estimate[0] - 4.0).abs() < 0.06 && (end.pos[0] - 3.6).abs() < 0.06,
        "{end:?}"
    );
    let body = format!(
        r#"<task name="all"><skill name="SELF_LOCATE_BY_MARKERS"/>{}</task>"#,
        tasks(&[
            TAKE_OFF,
            &act("WAIT", &[("duration", "3")]),
            &go(4.0, 5.0, 0.7),
            &act("ROTATE_YAW", &[("orientation angle", "90")])
        ])
    );
    let run = fly(&w, &compile(&mission(&body, "")), 0, 60.0);
    assert!(run.noted("position corrected by a marker"));
    let end = run.last();
    assert!((end.pos[0] - end.estimate[0]).abs() < 1e-9);
}
