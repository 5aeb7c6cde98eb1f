//! The vehicle's physics through whole missions: take-off and landing times, limits, the
//! battery, collisions, avoidance and determinism.

mod support;

use support::flying::{compile, fly, fly_unchecked, mission, tasks};
use tml_runtime::program::Outcome;
use tml_sim::{FlightMode, SimFaultKind};
use tml_vehicle::test_world::{empty_room, room};

const TAKE_OFF: &str = r#"<action name="TAKE_OFF"/>"#;
const LAND: &str = r#"<action name="LAND"/>"#;

fn go(x: f64, y: f64, z: f64) -> String {
    format!(
        r#"<action name="GO_TO_POINT"><argument name="coordinates" value="({x}, {y}, {z})"/></action>"#
    )
}

fn wait(s: f64) -> String {
    format!(r#"<action name="WAIT"><argument name="duration" value="{s}"/></action>"#)
}

#[test]
fn take_off_reaches_the_altitude_in_the_take_off_time_and_lands_at_the_landing_speed() {
    let v = compile(&mission(&tasks(&[TAKE_OFF, LAND]), ""));
    let run = fly(&empty_room(), &v, 0, 20.0);
    assert_eq!(run.outcome, Some(Outcome::Completed));
    let at = |t: f64| run.samples[(t * 100.0).round() as usize];
    assert!((at(1.5).pos[2] - 0.35).abs() < 1e-9, "{:?}", at(1.5));
    assert_eq!(at(1.5).mode, FlightMode::TakingOff);
    assert!((at(3.0).pos[2] - 0.7).abs() < 1e-9);
    // Landing from 0.7 m at 0.5 m/s takes 1.4 s.
    let landed = run
        .samples
        .iter()
        .position(|s| s.mode == FlightMode::Landed && s.t > 1.0);
    let t = run.samples[landed.unwrap()].t;
    assert!((t - 4.41).abs() < 0.021, "landed at {t}");
    assert_eq!(run.last().pos[..2], [4.0, 4.0]);
}

#[test]
fn speed_climb_and_acceleration_stay_within_the_limits() {
    let v = compile(&mission(&tasks(&[TAKE_OFF, &go(8.0, 12.0, 2.5), LAND]), ""));
    let w = empty_room();
    let run = fly(&w, &v, 0, 60.0);
    assert_eq!(run.outcome, Some(Outcome::Completed));
    let spec = w.vehicle;
    for pair in run.samples.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let h = b.vel[0].hypot(b.vel[1]);
        assert!(h <= spec.max_speed + 1e-9, "{b:?}");
        assert!(b.vel[2] <= spec.max_climb_rate + 1e-9);
        assert!(-b.vel[2] <= spec.max_descent_rate.max(spec.landing_speed) + 1e-9);
        if a.mode == FlightMode::Flying && b.mode == FlightMode::Flying {
            let dv: f64 = (0..3)
                .map(|i| (b.vel[i] - a.vel[i]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(dv <= spec.max_acceleration * 0.01 + 1e-9);
        }
    }
    let top = run
        .samples
        .iter()
        .map(|s| s.vel[0].hypot(s.vel[1]))
        .fold(0.0, f64::max);
    assert!(top > 0.99 * spec.max_speed, "cruises at the limit: {top}");
}

#[test]
fn the_battery_drains_per_second_airborne_per_metre_and_per_skill() {
    let w = empty_room();
    let b = w.battery;
    // Hover 10 s: take-off (3 s, 0.7 m) then 10 s still, then land (1.4 s, 0.7 m).
    let v = compile(&mission(&tasks(&[TAKE_OFF, &wait(10.0), LAND]), ""));
    let run = fly(&w, &v, 0, 30.0);
    let used = b.initial - run.last().battery;
    let want = b.per_second_airborne * 14.4 + b.per_metre * 1.4;
    assert!((used - want).abs() < 0.002, "{used} vs {want}");
    // The same with a skill on throughout.
    let body = format!(
        r#"<task name="all"><skill name="RECOGNIZE_ARUCO_MARKERS"/>{}</task>"#,
        tasks(&[TAKE_OFF, &wait(10.0), LAND])
    );
    let run2 = fly(&w, &compile(&mission(&body, "")), 0, 30.0);
    let extra = run.last().battery - run2.last().battery;
    assert!(
        (extra - b.per_second_per_skill * 14.4).abs() < 0.003,
        "{extra}"
    );
}

#[test]
fn flying_straight_into_the_pole_crashes() {
    let v = compile(&mission(
        &tasks(&[TAKE_OFF, &go(4.0, 4.0, 1.0), &go(6.0, 4.0, 1.0), LAND]),
        "",
    ));
    let run = fly_unchecked(&room(), &v, 0, 60.0);
    let fault = run.fault.clone().expect("a crash");
    assert_eq!(
        fault.kind,
        SimFaultKind::Collision {
            obstacle: Some("pole".into())
        }
    );
    assert!(fault.pos[0] > 4.5 && fault.pos[0] < 4.9, "{fault:?}");
    assert_eq!(run.last().mode, FlightMode::Crashed);
    assert!(run.noted("collision with obstacle pole"));
}

#[test]
fn with_avoid_obstacles_the_vehicle_keeps_radius_and_clearance_from_the_pole() {
    let body = format!(
        r#"<task name="fly"><skill name="AVOID_OBSTACLES"/>{}</task>"#,
        tasks(&[
            TAKE_OFF,
            &go(4.0, 4.0, 1.0),
            &go(6.0, 4.0, 1.0),
            &go(4.0, 4.0, 1.0),
            LAND
        ])
    );
    let w = room();
    let run = fly(&w, &compile(&mission(&body, "")), 0, 120.0);
    assert_eq!(run.outcome, Some(Outcome::Completed), "{:?}", run.notes);
    let keep = w.vehicle.radius + w.vehicle.clearance;
    let least = run
        .samples
        .iter()
        .map(|s| {
            let dx = ((s.pos[0] - 5.0).abs() - 0.1).max(0.0);
            let dy = ((s.pos[1] - 3.8).abs() - 0.1).max(0.0);
            dx.hypot(dy)
        })
        .fold(f64::INFINITY, f64::min);
    assert!(least >= keep - 0.02, "came within {least} of the pole");
    eprintln!("least distance from the pole: {least:.3} (keep {keep})");
    assert!(
        run.samples
            .iter()
            .any(|s| (s.pos[0] - 6.0).abs() < 0.05 && (s.pos[1] - 4.0).abs() < 0.05)
    );
}

#[test]
fn the_ceiling_and_the_walls_are_crashes_too() {
    let v = compile(&mission(&tasks(&[TAKE_OFF, &go(4.0, 4.0, 3.5)]), ""));
    let run = fly_unchecked(&empty_room(), &v, 0, 60.0);
    assert_eq!(
        run.fault.clone().unwrap().kind,
        SimFaultKind::Collision { obstacle: None }
    );
    assert!(run.noted("collision with the ceiling"));
    let v = compile(&mission(&tasks(&[TAKE_OFF, &go(-1.0, 4.0, 1.0)]), ""));
    let run = fly_unchecked(&empty_room(), &v, 0, 60.0);
    assert!(run.noted("collision with a wall"));
}

#[test]
fn an_empty_battery_is_a_fault() {
    let mut w = empty_room();
    w.battery.initial = 0.5;
    let v = compile(&mission(&tasks(&[TAKE_OFF, &wait(30.0), LAND]), ""));
    let run = fly_unchecked(&w, &v, 0, 60.0);
    let fault = run.fault.expect("empty");
    assert_eq!(fault.kind, SimFaultKind::BatteryEmpty);
    // 0.5 % at 0.1 %/s airborne plus the climb: about 4.8 s.
    assert!(fault.t > 4.0 && fault.t < 5.0, "{}", fault.t);
}

#[test]
fn two_runs_with_the_same_seed_are_identical() {
    let body = format!(
        r#"<task name="fly"><skill name="AVOID_OBSTACLES"/>{}</task>"#,
        tasks(&[TAKE_OFF, &go(6.0, 4.0, 1.0), &go(6.0, 6.0, 1.2), LAND])
    );
    let v = compile(&mission(&body, ""));
    let a = fly(&room(), &v, 7, 60.0);
    let b = fly(&room(), &v, 7, 60.0);
    assert_eq!(a.samples, b.samples);
    assert_eq!(a.notes, b.notes);
    let c = fly(&room(), &v, 8, 60.0);
    assert_eq!(a.samples, c.samples, "nothing is random yet");
}
