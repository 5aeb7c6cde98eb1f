//! Each constraint violated and satisfied, with the numbers, in the paper's room.

use super::*;
use crate::world::default_world;

fn room() -> (World, Vec<bool>, Limits) {
    let w = default_world();
    let present = vec![true; w.obstacles.len()];
    let limits = Limits::of_world(&w);
    (w, present, limits)
}

fn at(x: f64, y: f64, z: f64) -> State {
    State {
        position: [x, y, z],
        battery: 100.0,
        airborne: z > 0.0,
        time: 0.0,
        avoid_obstacles: false,
        active_skills: 0,
        carrying: false,
    }
}

fn go(x: f64, y: f64, z: f64) -> Motion {
    Motion::GoTo {
        to: [x, y, z],
        arrive_by: None,
    }
}

fn violations(state: &State, motion: Motion) -> Vec<Violation> {
    let (w, p, l) = room();
    check(&w, &p, &l, state, &motion).expect_err("infeasible")
}

fn only(state: &State, motion: Motion, constraint: Constraint) -> Violation {
    let v = violations(state, motion);
    assert_eq!(v.len(), 1, "{v:#?}");
    assert_eq!(v[0].constraint, constraint, "{v:#?}");
    v[0].clone()
}

fn feasible(state: &State, motion: Motion) -> Prediction {
    let (w, p, l) = room();
    check(&w, &p, &l, state, &motion).expect("feasible")
}

#[test]
fn the_first_leg_without_avoidance_passes_the_pole() {
    let v = only(
        &at(4.0, 4.0, 1.0),
        go(6.0, 4.0, 1.0),
        Constraint::PathClearance,
    );
    assert!((v.available + 0.2).abs() < 1e-9, "{v:?}");
    assert_eq!(v.needed, 0.2);
    assert!(
        v.message.contains("0.10 m from obstacle pole"),
        "{}",
        v.message
    );
}

#[test]
fn the_first_leg_with_avoidance_is_feasible_and_longer() {
    let state = State {
        avoid_obstacles: true,
        ..at(4.0, 4.0, 1.0)
    };
    let p = feasible(&state, go(6.0, 4.0, 1.0));
    assert!(p.length > 2.0 + 1e-3, "{}", p.length);
    assert!(p.trajectory.len() > 2);
    assert_eq!(p.end.position, [6.0, 4.0, 1.0]);
    assert!(p.end.battery < 100.0 && p.end.time > p.length);
    // The straight legs of the square are clear.
    assert_eq!(feasible(&at(6.0, 4.0, 1.0), go(6.0, 6.0, 1.0)).length, 2.0);
}

#[test]
fn a_destination_in_or_near_the_pole_breaks_clearance() {
    let state = State {
        avoid_obstacles: true,
        ..at(4.0, 4.0, 1.0)
    };
    let inside = violations(&state, go(5.0, 3.8, 1.0));
    let kinds: Vec<_> = inside.iter().map(|v| v.constraint).collect();
    assert_eq!(
        kinds,
        [Constraint::Clearance, Constraint::NoPath],
        "{inside:#?}"
    );
    assert!(inside[0].available < 0.0);
    // 0.55 m from the pole's face: the body 0.25 m from it, 0.2 m kept, feasible; 0.45: not.
    feasible(&state, go(4.35, 3.8, 1.0));
    let near = only(&state, go(4.45, 3.8, 1.0), Constraint::Clearance);
    assert!(
        (near.available - 0.15).abs() < 1e-9 && near.needed == 0.2,
        "{near:?}"
    );
    // Above the pole's top by more than radius and clearance, it is clear.
    feasible(&at(4.0, 4.0, 2.0), go(5.0, 3.8, 2.0));
}

#[test]
fn a_long_leg_on_little_battery_breaks_the_battery_constraint() {
    let low = State {
        battery: 0.5,
        ..at(1.0, 0.0, 1.0)
    };
    let v = only(&low, go(8.0, 12.0, 1.0), Constraint::Battery);
    assert_eq!(v.available, 0.5);
    // 13.9 m: 0.05 %/m * 1.05 plus 0.03 %/s over at least 13.9 s.
    assert!(v.needed > 13.9 * (0.05 * 1.05 + 0.03), "{v:?}");
    assert!(v.message.contains("a range of 6.25 m"), "{}", v.message);
    let enough = State {
        battery: v.needed + 0.01,
        ..low
    };
    feasible(&enough, go(8.0, 12.0, 1.0));
    let reserve = Limits {
        reserve: 20.0,
        ..room().2
    };
    let (w, p, _) = room();
    let kept = State {
        battery: 20.5,
        ..low
    };
    let e = check(&w, &p, &reserve, &kept, &go(8.0, 12.0, 1.0)).unwrap_err();
    assert_eq!(e[0].constraint, Constraint::Battery);
    assert!((e[0].available - 0.5).abs() < 1e-12);
}

#[test]
fn an_arrival_too_soon_breaks_the_speed_constraint() {
    let soon = |t: f64| Motion::GoTo {
        to: [6.0, 6.0, 1.0],
        arrive_by: Some(t),
    };
    let state = State {
        time: 10.0,
        ..at(6.0, 4.0, 1.0)
    };
    let v = only(&state, soon(12.0), Constraint::Speed);
    assert_eq!(v.available, 2.0);
    assert!(
        v.needed > 2.0 && v.message.contains("planned arrival"),
        "{v:?}"
    );
    let p = feasible(&state, soon(20.0));
    assert!(p.end.time <= 20.0);
    // No planned arrival: the action's timeout (120 s) bounds it.
    let (w, pr, l) = room();
    let short = Limits {
        action_timeout: 3.0,
        ..l
    };
    let e = check(&w, &pr, &short, &state, &go(6.0, 6.0, 1.0)).unwrap_err();
    assert_eq!((e[0].constraint, e[0].available), (Constraint::Speed, 3.0));
    assert!(e[0].message.contains("timeout"));
}

#[test]
fn outside_the_fence_or_above_the_ceiling_breaks_the_geofence() {
    let s = at(4.0, 6.0, 1.0);
    let x = only(&s, go(9.5, 6.0, 1.0), Constraint::Geofence);
    assert_eq!((x.needed, x.available), (9.5, 8.5));
    let y = only(&s, go(4.0, -0.8, 1.0), Constraint::Geofence);
    assert_eq!((y.needed, y.available), (-0.8, -0.5));
    let high = only(&s, go(4.0, 6.0, 2.8), Constraint::Geofence);
    assert!((high.needed - 3.1).abs() < 1e-12 && (high.available - 2.95).abs() < 1e-12);
    assert!(
        high.message.contains("maximum altitude"),
        "{}",
        high.message
    );
    let low = only(&s, go(4.0, 6.0, 0.05), Constraint::Geofence);
    assert_eq!(low.available, GROUND_MARGIN);
    feasible(&s, go(8.45, 12.45, 2.6));
    let (w, p, l) = room();
    let open = Limits {
        geofence: None,
        ..l
    };
    assert!(check(&w, &p, &open, &s, &go(8.9, 6.0, 1.0)).is_ok());
}

#[test]
fn take_off_needs_the_ground_and_room_above() {
    let ground = at(4.0, 4.0, 0.0);
    let p = feasible(&ground, Motion::TakeOff);
    assert!(p.end.airborne && (p.end.position[2] - 0.7).abs() < 1e-12);
    assert!(p.seconds >= 3.0, "{}", p.seconds);
    only(&at(4.0, 4.0, 1.0), Motion::TakeOff, Constraint::Ground);
    let (w, pr, l) = room();
    let low_ceiling = Limits {
        max_altitude: 0.5,
        ..l
    };
    let e = check(&w, &pr, &low_ceiling, &ground, &Motion::TakeOff).unwrap_err();
    assert_eq!(e[0].constraint, Constraint::Geofence);
    // Beside the pole: the body would touch it on the way up.
    only(&at(4.6, 3.8, 0.0), Motion::TakeOff, Constraint::Clearance);
}

#[test]
fn landing_needs_the_air_and_a_clear_spot() {
    let p = feasible(&at(4.0, 4.0, 1.0), Motion::Land);
    assert!(!p.end.airborne && p.end.position == [4.0, 4.0, 0.0]);
    assert!(p.seconds >= 2.0);
    only(&at(4.0, 4.0, 0.0), Motion::Land, Constraint::Ground);
    // Over the pole's top: it would land on it.
    only(&at(5.0, 3.8, 2.0), Motion::Land, Constraint::Clearance);
}

#[test]
fn rotation_and_manipulation_need_the_air_and_manipulation_a_low_altitude() {
    only(&at(4.0, 4.0, 0.0), Motion::Rotate, Constraint::Ground);
    assert_eq!(feasible(&at(4.0, 4.0, 1.0), Motion::Rotate).seconds, 0.0);
    let p = feasible(&at(4.0, 4.0, 1.0), Motion::Manipulate);
    assert!(p.seconds >= MANIPULATION_SECONDS && p.drain > 0.0);
    let high = only(&at(4.0, 4.0, 1.6), Motion::Manipulate, Constraint::Geofence);
    assert_eq!((high.needed, high.available), (1.6, 1.5));
    only(&at(4.0, 4.0, 0.0), Motion::Manipulate, Constraint::Ground);
}

#[test]
fn hovering_drains_over_its_seconds_on_the_ground_too() {
    let p = feasible(&at(4.0, 4.0, 1.0), Motion::Hover { seconds: 10.0 });
    assert!((p.drain - 0.03 * 10.02).abs() < 1e-9, "{}", p.drain);
    let on_ground = State {
        active_skills: 2,
        ..at(4.0, 4.0, 0.0)
    };
    let g = feasible(&on_ground, Motion::Hover { seconds: 10.0 });
    assert!((g.drain - 0.01 * 10.02).abs() < 1e-9, "{}", g.drain);
    let flat = State {
        battery: 0.2,
        ..at(4.0, 4.0, 1.0)
    };
    let v = only(&flat, Motion::Hover { seconds: 10.0 }, Constraint::Battery);
    assert_eq!(v.available, 0.2);
}

#[test]
fn only_the_motions_category_is_checked() {
    // Deep in the pole and on no battery: rotating checks only that it is airborne.
    let s = State {
        battery: 0.0,
        ..at(5.0, 3.8, 1.0)
    };
    assert!(check(&room().0, &[true], &room().2, &s, &Motion::Rotate).is_ok());
}

#[test]
fn return_drain_flies_home_and_lands() {
    let (w, p, l) = room();
    let s = at(6.0, 6.0, 1.0);
    let home = [4.0, 4.0, 1.0];
    let d = return_drain(&w, &p, &l, &s, home).unwrap();
    let leg = feasible(&s, go(4.0, 4.0, 1.0));
    let land = feasible(&leg.end, Motion::Land);
    assert!((d - (leg.drain + land.drain)).abs() < 1e-9, "{d}");
    assert_eq!(
        return_drain(&w, &p, &l, &at(4.0, 4.0, 0.0), home),
        Some(0.0)
    );
    let planned = State {
        avoid_obstacles: true,
        ..s
    };
    assert_eq!(return_drain(&w, &p, &l, &planned, [5.0, 3.8, 1.0]), None);
}
