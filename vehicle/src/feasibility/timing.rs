//! How long a motion takes and how much battery it drains, predicted on the safe side: never
//! less than the simulator spends (a test flies legs to check). The margins, each where it is:
//! - speeding up and braking both at [`ACCELERATION_SHARE`] of `max_acceleration` (the
//!   simulator speeds up at all of it and plans its braking at 0.8 of it), along a speed
//!   profile that takes each corner at the simulator's corner speed, `max_speed * cos(turn)^2`,
//!   or slower;
//! - at each corner, the time to turn the velocity at that share of the acceleration, as if
//!   the vehicle made no way meanwhile;
//! - [`SETTLE`] seconds at the end of each leg to close in and arrive;
//! - every duration times [`TIME_FACTOR`] and every length times [`LENGTH_FACTOR`], as PX4's
//!   return-time estimate multiplies by a safety factor.

use super::{Limits, State};
use crate::geometry::V3;

/// The share of `max_acceleration` assumed for speeding up, braking and turning.
pub const ACCELERATION_SHARE: f64 = 0.8;
/// Seconds to close in on the last point: the simulator's proportional approach (1.5/s from
/// 0.1 m) arrives within 0.05 m and under 0.05 m/s after about 0.75 s.
pub const SETTLE: f64 = 1.0;
/// The safety factor on durations.
pub const TIME_FACTOR: f64 = 1.1;
/// The factor on lengths: the flown path is a little longer than the planned one.
pub const LENGTH_FACTOR: f64 = 1.05;
/// Two ticks of the simulator, s: an action ends on a tick and is read at the next step.
pub const TICKS: f64 = 0.02;

/// The seconds to fly `trajectory` from rest to rest.
pub fn leg_seconds(limits: &Limits, trajectory: &[[f64; 3]]) -> f64 {
    let segments: Vec<V3> = trajectory
        .windows(2)
        .map(|w| V3::from(w[1]) - V3::from(w[0]))
        .filter(|d| d.norm() > 1e-12)
        .collect();
    let accel = limits.max_acceleration * ACCELERATION_SHARE;
    let tops: Vec<f64> = segments.iter().map(|&d| top_speed(limits, d)).collect();
    let flying = if segments.is_empty() {
        0.0
    } else if accel <= 0.0 || tops.iter().any(|&t| t <= 0.0) {
        f64::INFINITY
    } else {
        let speeds = corner_speeds(limits, &segments, &tops, accel);
        let cruise: f64 = segments
            .iter()
            .enumerate()
            .map(|(i, d)| segment_seconds(d.norm(), tops[i], speeds[i], speeds[i + 1], accel))
            .sum();
        let turns: f64 = segments
            .windows(2)
            .zip(&speeds[1..])
            .map(|(w, &v)| v * (w[1].normalize() - w[0].normalize()).norm() / accel)
            .sum();
        cruise + turns
    };
    (flying + SETTLE) * TIME_FACTOR + TICKS
}

/// The seconds to climb (`dz > 0`) or descend at the constant rates of take-off and landing.
pub fn vertical_seconds(limits: &Limits, dz: f64) -> f64 {
    let rate = if dz >= 0.0 {
        limits.climb_rate
    } else {
        limits.descent_rate
    };
    ratio(dz.abs(), rate) * TIME_FACTOR + TICKS
}

/// The drain of moving `length` metres in `seconds` in `state` (airborne or not).
pub fn drain(limits: &Limits, state: &State, airborne: bool, length: f64, seconds: f64) -> f64 {
    limits.drain_per_metre * length * LENGTH_FACTOR + limits.drain_rate(state, airborne) * seconds
}

/// The fastest speed along `d` that the horizontal, climb and descent limits allow.
fn top_speed(limits: &Limits, d: V3) -> f64 {
    let cruise = ratio(d.xy().norm(), limits.max_speed)
        .max(ratio(d.z.max(0.0), limits.climb_rate))
        .max(ratio((-d.z).max(0.0), limits.descent_rate));
    if cruise.is_finite() {
        d.norm() / cruise
    } else {
        0.0
    }
}

/// The speed at each point of the trajectory: 0 at both ends, at most the simulator's corner
/// speed and both segments' top speeds at each corner, and no more than speeding up from the
/// point before or braking to the point after allows.
fn corner_speeds(limits: &Limits, segments: &[V3], tops: &[f64], accel: f64) -> Vec<f64> {
    let n = segments.len();
    let mut v = vec![0.0; n + 1];
    for j in 1..n {
        let turn = segments[j - 1]
            .normalize()
            .dot(&segments[j].normalize())
            .max(0.0);
        v[j] = (limits.max_speed * turn * turn)
            .min(tops[j - 1])
            .min(tops[j]);
    }
    for j in 1..n {
        v[j] = v[j].min((v[j - 1].powi(2) + 2.0 * accel * segments[j - 1].norm()).sqrt());
    }
    for j in (1..n).rev() {
        v[j] = v[j].min((v[j + 1].powi(2) + 2.0 * accel * segments[j].norm()).sqrt());
    }
    v
}

/// A segment of `len` from speed `a` to speed `b` with top speed `top`: a trapezoidal profile
/// (a triangular one when it is too short to reach the top).
fn segment_seconds(len: f64, top: f64, a: f64, b: f64, accel: f64) -> f64 {
    let up = (top * top - a * a) / (2.0 * accel);
    let down = (top * top - b * b) / (2.0 * accel);
    if up + down <= len {
        (top - a) / accel + (top - b) / accel + (len - up - down) / top
    } else {
        let peak = ((2.0 * accel * len + a * a + b * b) / 2.0).sqrt();
        (peak - a) / accel + (peak - b) / accel
    }
}

/// `a / b` for a length over a rate: 0 for no length, infinite for no rate.
fn ratio(a: f64, b: f64) -> f64 {
    if a <= 0.0 {
        0.0
    } else if b <= 0.0 {
        f64::INFINITY
    } else {
        a / b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::default_world;

    fn limits() -> Limits {
        Limits::of_world(&default_world())
    }

    #[test]
    fn a_long_leg_cruises_and_pays_the_speeding_up_and_braking() {
        // 10 m at 1 m/s, 0.8 m/s^2 both ways: 10 s + 1.25 s, then settling, with the factor.
        let s = leg_seconds(&limits(), &[[0.0, 0.0, 1.0], [10.0, 0.0, 1.0]]);
        assert!(
            (s - ((11.25 + SETTLE) * TIME_FACTOR + TICKS)).abs() < 1e-9,
            "{s}"
        );
    }

    #[test]
    fn a_short_leg_never_reaches_top_speed() {
        // 0.2 m: 2 * sqrt(0.2 / 0.8) = 1 s.
        let s = leg_seconds(&limits(), &[[0.0, 0.0, 1.0], [0.2, 0.0, 1.0]]);
        assert!(
            (s - ((1.0 + SETTLE) * TIME_FACTOR + TICKS)).abs() < 1e-9,
            "{s}"
        );
    }

    #[test]
    fn climbing_is_limited_by_the_climb_rate_and_corners_slow_down() {
        let l = limits();
        let climb = leg_seconds(&l, &[[0.0, 0.0, 1.0], [0.0, 0.0, 2.4]]);
        let straight = leg_seconds(&l, &[[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]]);
        assert!(
            climb - straight > 1.4 / l.climb_rate * TIME_FACTOR,
            "{climb}"
        );
        let one = leg_seconds(&l, &[[0.0, 0.0, 1.0], [4.0, 0.0, 1.0]]);
        let two = leg_seconds(&l, &[[0.0, 0.0, 1.0], [2.0, 0.0, 1.0], [4.0, 0.0, 1.0]]);
        assert!((two - one).abs() < 1e-9, "no turn, no stop: {one} {two}");
        // A right angle is a stop: 2 * (2 + 1.25) s, no turning at speed 0.
        let square = leg_seconds(&l, &[[0.0, 0.0, 1.0], [2.0, 0.0, 1.0], [2.0, 2.0, 1.0]]);
        assert!(
            (square - ((6.5 + SETTLE) * TIME_FACTOR + TICKS)).abs() < 1e-9,
            "{square}"
        );
        // 45 degrees: through at 0.5 m/s, turning the velocity by 0.38 m/s.
        let r = 2f64.sqrt();
        let bend = leg_seconds(&l, &[[0.0, 0.0, 1.0], [2.0, 0.0, 1.0], [2.0 + r, r, 1.0]]);
        assert!(bend < square && bend > one, "{one} {bend} {square}");
        assert!((vertical_seconds(&l, -1.0) - (2.0 * TIME_FACTOR + TICKS)).abs() < 1e-9);
    }

    #[test]
    fn the_drain_is_per_metre_and_per_second() {
        let l = limits();
        let s = State {
            position: [0.0; 3],
            battery: 50.0,
            airborne: true,
            time: 0.0,
            avoid_obstacles: false,
            active_skills: 2,
            carrying: false,
        };
        let d = drain(&l, &s, true, 10.0, 20.0);
        assert!(
            (d - (0.05 * 10.0 * LENGTH_FACTOR + 0.04 * 20.0)).abs() < 1e-12,
            "{d}"
        );
        assert!((drain(&l, &s, false, 0.0, 20.0) - 0.2).abs() < 1e-12);
    }
}
