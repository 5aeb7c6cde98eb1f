//! How the vehicle follows a path or holds a point: the velocity it commands, from where it
//! believes it is. Along a segment it flies at the speed that still lets it slow to the next
//! corner's speed at `BRAKE` of its acceleration, steering back onto the segment; a corner's
//! speed is low enough for its turn and for braking to every later corner and to a stop at the
//! last waypoint, so a short last segment is not overshot; at the last waypoint it closes in
//! proportionally. It has arrived when it is there, slow, and (when it turns to face its legs)
//! facing the way it was going. Limits are applied by scaling the whole vector, so that
//! straight legs stay straight.

use tml_vehicle::geometry::{V3, wrap_deg};
use tml_vehicle::physics::{ARRIVE_DIST, ARRIVE_SPEED, ARRIVE_YAW, TURN_MIN};
use tml_vehicle::world::VehicleSpec;

/// Position gain near the target, 1/s.
const KP: f64 = 1.5;
/// Cross-track gain, 1/s.
const KC: f64 = 2.0;
/// The share of the acceleration limit planned for braking.
const BRAKE: f64 = 0.8;
/// A waypoint is passed when this close along the segment, m.
const PASS: f64 = 0.02;
/// The last waypoint is closed in proportionally from this distance, m.
const CLOSE: f64 = 0.1;

#[derive(Debug, Clone)]
pub(crate) struct Guide {
    /// Waypoints; those from `next` on remain.
    path: Vec<V3>,
    next: usize,
    /// The start of the current segment.
    from: V3,
    /// The point held once the path is flown (its last waypoint).
    hold: V3,
    /// The heading wanted, degrees (not wrapped: a relative turn of 360 is a full turn).
    yaw: f64,
    /// Turn to face each segment.
    face: bool,
    /// By waypoint: the speed to pass it at (0 at the last).
    corners: Vec<f64>,
}

impl Guide {
    pub(crate) fn holding(at: V3, yaw: f64) -> Guide {
        Guide {
            path: Vec::new(),
            next: 0,
            from: at,
            hold: at,
            yaw,
            face: false,
            corners: Vec::new(),
        }
    }

    /// The heading wanted, degrees.
    pub(crate) fn yaw(&self) -> f64 {
        self.yaw
    }

    pub(crate) fn set_yaw(&mut self, yaw: f64) {
        self.yaw = yaw;
    }

    /// Holds its point at altitude `z`.
    pub(crate) fn hold_altitude(&mut self, z: f64) {
        self.hold.z = z;
    }

    /// Holds where the vehicle can stop from `vel`, at its current heading.
    pub(crate) fn stop(&mut self, est: V3, vel: V3, yaw: f64, spec: &VehicleSpec) {
        let ahead = vel * (vel.norm() / (2.0 * spec.max_acceleration));
        *self = Guide::holding(est + ahead, yaw);
    }

    /// Follows `path` (non-empty) from `est`.
    pub(crate) fn follow(
        &mut self,
        est: V3,
        path: Vec<V3>,
        face: bool,
        yaw: f64,
        spec: &VehicleSpec,
    ) {
        self.hold = *path.last().expect("a path");
        self.corners = corner_speeds(est, &path, spec);
        self.path = path;
        self.next = 0;
        self.from = est;
        self.face = face;
        self.yaw = yaw;
        self.turn_to_segment();
    }

    pub(crate) fn arrived(&self, est: V3, vel: V3, yaw: f64) -> bool {
        self.next >= self.path.len()
            && (self.hold - est).norm() < ARRIVE_DIST
            && vel.norm() < ARRIVE_SPEED
            && (!self.face || wrap_deg(self.yaw - yaw).abs() < ARRIVE_YAW)
    }

    /// Moves on past the waypoints reached, then gives the velocity to command.
    pub(crate) fn command(&mut self, est: V3, spec: &VehicleSpec) -> V3 {
        while self.next < self.path.len() {
            let to = self.path[self.next];
            let seg = to - self.from;
            let len = seg.norm();
            let last = self.next + 1 == self.path.len();
            let left = if len < 1e-9 {
                0.0
            } else {
                (to - est).dot(&seg) / len
            };
            if left > if last { CLOSE } else { PASS } {
                return limit(self.along(est, seg / len, left, spec), spec);
            }
            self.from = to;
            self.next += 1;
            self.turn_to_segment();
        }
        let d = self.hold - est;
        let dist = d.norm();
        if dist < 1e-12 {
            return V3::zeros();
        }
        let speed = (2.0 * spec.max_acceleration * BRAKE * dist)
            .sqrt()
            .min(KP * dist)
            .min(top_speed(d / dist, spec));
        limit(d * (speed / dist), spec)
    }

    fn along(&self, est: V3, dir: V3, left: f64, spec: &VehicleSpec) -> V3 {
        let corner = self.corners.get(self.next).copied().unwrap_or(0.0);
        let speed = (corner * corner + 2.0 * spec.max_acceleration * BRAKE * left)
            .sqrt()
            .min(top_speed(dir, spec));
        let off = est - self.from;
        let cross = off - dir * off.dot(&dir);
        dir * speed - cross * KC
    }

    fn turn_to_segment(&mut self) {
        let Some(to) = self.path.get(self.next) else {
            return;
        };
        let seg = to - self.from;
        if self.face && seg.xy().norm() > TURN_MIN {
            let heading = seg.y.atan2(seg.x).to_degrees();
            self.yaw += wrap_deg(heading - self.yaw);
        }
    }
}

/// The fastest speed along the unit vector `dir` within the limits.
/// By waypoint of `path` flown from `from`: the speed to pass it at. A turn from one segment to
/// the next allows `max_speed * cos^2` of the angle; and from the last waypoint (a stop) back,
/// each is no faster than braking at `BRAKE` over the segment after it allows.
fn corner_speeds(from: V3, path: &[V3], spec: &VehicleSpec) -> Vec<f64> {
    let mut speeds = vec![0.0_f64; path.len()];
    for i in (0..path.len().saturating_sub(1)).rev() {
        let before = if i == 0 { from } else { path[i - 1] };
        let (into, out) = (path[i] - before, path[i + 1] - path[i]);
        let turn = if into.norm() < 1e-9 || out.norm() < 1e-9 {
            0.0
        } else {
            spec.max_speed
                * (into / into.norm())
                    .dot(&(out / out.norm()))
                    .max(0.0)
                    .powi(2)
        };
        let brake =
            (speeds[i + 1].powi(2) + 2.0 * spec.max_acceleration * BRAKE * out.norm()).sqrt();
        speeds[i] = turn.min(brake);
    }
    speeds
}

fn top_speed(dir: V3, spec: &VehicleSpec) -> f64 {
    limit(dir * 1e6, spec).norm()
}

/// Scales `v` to the speed, climb and descent limits.
fn limit(v: V3, spec: &VehicleSpec) -> V3 {
    let mut k: f64 = 1.0;
    let h = v.xy().norm();
    if h > spec.max_speed {
        k = k.min(spec.max_speed / h);
    }
    if v.z > spec.max_climb_rate {
        k = k.min(spec.max_climb_rate / v.z);
    }
    if -v.z > spec.max_descent_rate {
        k = k.min(spec.max_descent_rate / -v.z);
    }
    v * k
}

#[cfg(test)]
mod tests {
    use super::*;
    use tml_vehicle::test_world::room;

    #[test]
    fn commands_respect_the_limits() {
        let spec = room().vehicle;
        let mut g = Guide::holding(V3::zeros(), 0.0);
        g.follow(
            V3::zeros(),
            vec![V3::new(10.0, 0.0, 10.0)],
            true,
            0.0,
            &spec,
        );
        let v = g.command(V3::zeros(), &spec);
        assert!(v.xy().norm() <= spec.max_speed + 1e-12);
        assert!(v.z <= spec.max_climb_rate + 1e-12);
        assert!((v.x - v.z).abs() < 1e-12, "straight: {v:?}");
    }

    #[test]
    fn facing_the_travel_takes_the_short_way_round() {
        let mut g = Guide::holding(V3::zeros(), 170.0);
        g.follow(
            V3::zeros(),
            vec![V3::new(0.0, -2.0, 0.0)],
            true,
            170.0,
            &room().vehicle,
        );
        assert_eq!(g.yaw, 270.0);
    }

    #[test]
    fn a_corner_before_a_short_last_segment_is_taken_slowly_enough_to_stop() {
        let spec = room().vehicle;
        // Straight on, then 0.2 m more: no turn, but only 0.2 m to brake in.
        let path = [V3::new(3.0, 0.0, 0.0), V3::new(3.2, 0.0, 0.0)];
        let speeds = corner_speeds(V3::zeros(), &path, &spec);
        let brake = (2.0 * spec.max_acceleration * BRAKE * 0.2_f64).sqrt();
        assert_eq!(speeds[1], 0.0);
        assert!((speeds[0] - brake).abs() < 1e-12, "{speeds:?}");
        assert!(speeds[0] < spec.max_speed);
    }

    #[test]
    fn a_held_point_pulls_back() {
        let spec = room().vehicle;
        let mut g = Guide::holding(V3::zeros(), 0.0);
        let v = g.command(V3::new(0.1, 0.0, 0.0), &spec);
        assert!(v.x < 0.0 && v.y == 0.0);
    }
}
