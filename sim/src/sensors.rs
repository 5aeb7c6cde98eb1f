//! What the vehicle's sensors see from its true pose: markers and frames through the front camera
//! (field of view, range, the marker's facing, occlusion by obstacles), items and buckets through
//! the downward footprint.

use tml_vehicle::geometry::{V3, segment_hits, wrap_deg};
use tml_vehicle::world::{Frame, Marker, World};

/// The camera's pose: the vehicle's true position and heading.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Camera {
    pub pos: V3,
    pub yaw_deg: f64,
}

/// The line of sight stops this short of its target, m (a marker on an obstacle's face).
const SIGHT_GAP: f64 = 0.02;

/// The distance to `target` if it is inside the camera's field of view.
fn in_view(world: &World, cam: Camera, target: V3) -> Option<f64> {
    let d = target - cam.pos;
    let h = d.xy().norm();
    let bearing = wrap_deg(d.y.atan2(d.x).to_degrees() - cam.yaw_deg);
    let elevation = d.z.atan2(h).to_degrees();
    let s = &world.sensors;
    (bearing.abs() <= s.camera_h_fov_deg / 2.0 && elevation.abs() <= s.camera_v_fov_deg / 2.0)
        .then(|| d.norm())
}

/// Whether an obstacle present cuts the line of sight from `from` to `to`.
pub(crate) fn occluded(world: &World, present: &[bool], from: V3, to: V3) -> bool {
    let d = to - from;
    let len = d.norm();
    if len <= SIGHT_GAP {
        return false;
    }
    let end = from + d * ((len - SIGHT_GAP) / len);
    world
        .obstacles
        .iter()
        .zip(present)
        .any(|(o, &p)| p && segment_hits(o, from, end))
}

pub(crate) fn marker_visible(world: &World, present: &[bool], cam: Camera, m: &Marker) -> bool {
    let s = &world.sensors;
    let target = m.position.coords;
    let Some(range) = in_view(world, cam, target) else {
        return false;
    };
    if range < s.marker_min_range || range > s.marker_max_range {
        return false;
    }
    let facing = m.facing_deg.to_radians();
    let normal = V3::new(facing.cos(), facing.sin(), 0.0);
    let incidence = normal
        .dot(&((cam.pos - target) / range))
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees();
    incidence <= s.marker_max_incidence_deg && !occluded(world, present, cam.pos, target)
}

/// A frame is an opening, recognized from either side, but not seen nearly edge-on: the camera
/// must be within this angle of its normal, deg.
const FRAME_MAX_INCIDENCE: f64 = 75.0;
/// Nor when its opening, as the camera sees it, is narrower than this angle, deg.
const FRAME_MIN_ANGLE: f64 = 2.0;

/// The distance to the frame's centre, if the camera sees it.
pub(crate) fn frame_seen(world: &World, present: &[bool], cam: Camera, f: &Frame) -> Option<f64> {
    let target = f.center.coords;
    let range = in_view(world, cam, target)?;
    if range > world.sensors.frame_max_range || range == 0.0 {
        return None;
    }
    let facing = f.facing_deg.to_radians();
    let normal = V3::new(facing.cos(), facing.sin(), 0.0);
    let cos_incidence = normal.dot(&((cam.pos - target) / range)).abs().min(1.0);
    let apparent = 2.0 * (f.width * cos_incidence / 2.0 / range).atan().to_degrees();
    let face_on = cos_incidence.acos().to_degrees() <= FRAME_MAX_INCIDENCE;
    (face_on && apparent >= FRAME_MIN_ANGLE && !occluded(world, present, cam.pos, target))
        .then_some(range)
}

/// The nearest frame the camera sees among those `wanted` (by index).
pub(crate) fn nearest_frame(
    world: &World,
    present: &[bool],
    cam: Camera,
    wanted: impl Fn(usize) -> bool,
) -> Option<usize> {
    let mut best: Option<(f64, usize)> = None;
    for (i, f) in world.frames.iter().enumerate() {
        if !wanted(i) {
            continue;
        }
        if let Some(d) = frame_seen(world, present, cam, f)
            && best.is_none_or(|(b, _)| d < b)
        {
            best = Some((d, i));
        }
    }
    best.map(|(_, i)| i)
}

/// Whether a point on the ground lies in the downward footprint, `extra` m widened.
pub(crate) fn below(world: &World, pos: V3, target: V3, extra: f64) -> bool {
    target.z < pos.z && (target.xy() - pos.xy()).norm() <= world.sensors.footprint_radius + extra
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;
    use tml_vehicle::test_world::room;

    fn marker(x: f64, y: f64, facing: f64) -> Marker {
        Marker {
            id: 0,
            position: Point3::new(x, y, 1.0),
            facing_deg: facing,
        }
    }

    fn seen(m: &Marker, cam: V3, yaw: f64) -> bool {
        let w = room();
        let present = vec![true; w.obstacles.len()];
        marker_visible(
            &w,
            &present,
            Camera {
                pos: cam,
                yaw_deg: yaw,
            },
            m,
        )
    }

    #[test]
    fn a_marker_ahead_facing_the_camera_is_seen() {
        assert!(seen(&marker(7.0, 6.0, 180.0), V3::new(4.0, 6.0, 1.0), 0.0));
    }

    #[test]
    fn outside_the_field_of_view_it_is_not() {
        let m = marker(7.0, 6.0, 180.0);
        assert!(!seen(&m, V3::new(4.0, 6.0, 1.0), 90.0));
        assert!(seen(&m, V3::new(4.0, 6.0, 1.0), 34.0));
        assert!(!seen(&m, V3::new(4.0, 6.0, 1.0), 36.0));
        // 1 m above: elevation atan(1/3) = 18.4 deg, inside the 19 deg half angle; 1.2 m is not.
        assert!(seen(&m, V3::new(4.0, 6.0, 2.0), 0.0));
        assert!(!seen(&m, V3::new(4.0, 6.0, 2.2), 0.0));
    }

    #[test]
    fn too_near_or_too_far_it_is_not() {
        let m = marker(7.0, 6.0, 180.0);
        assert!(!seen(&m, V3::new(6.5, 6.0, 1.0), 0.0));
        assert!(!seen(&m, V3::new(1.0, 6.0, 1.0), 0.0));
        assert!(seen(&m, V3::new(1.6, 6.0, 1.0), 0.0));
    }

    #[test]
    fn a_marker_facing_away_or_edge_on_is_not_seen() {
        assert!(!seen(&marker(7.0, 6.0, 0.0), V3::new(4.0, 6.0, 1.0), 0.0));
        assert!(!seen(&marker(7.0, 6.0, 110.0), V3::new(4.0, 6.0, 1.0), 0.0));
        assert!(seen(&marker(7.0, 6.0, 130.0), V3::new(4.0, 6.0, 1.0), 0.0));
    }

    fn frame(width: f64, facing: f64) -> Frame {
        Frame {
            color: "red".into(),
            center: Point3::new(7.0, 6.0, 1.0),
            width,
            height: 1.0,
            facing_deg: facing,
        }
    }

    fn frame_seen_from(f: &Frame, cam: V3, yaw: f64) -> bool {
        let w = room();
        let present = vec![true; w.obstacles.len()];
        let cam = Camera {
            pos: cam,
            yaw_deg: yaw,
        };
        frame_seen(&w, &present, cam, f).is_some()
    }

    #[test]
    fn a_frame_is_seen_from_either_side_but_not_edge_on() {
        let here = V3::new(4.0, 6.0, 1.0);
        assert!(
            frame_seen_from(&frame(1.0, 180.0), here, 0.0),
            "facing the camera"
        );
        assert!(
            frame_seen_from(&frame(1.0, 0.0), here, 0.0),
            "from behind: an opening"
        );
        assert!(!frame_seen_from(&frame(1.0, 90.0), here, 0.0), "edge-on");
        assert!(
            !frame_seen_from(&frame(1.0, 100.0), here, 0.0),
            "10 deg from edge-on"
        );
        assert!(
            frame_seen_from(&frame(1.0, 120.0), here, 0.0),
            "60 deg off its normal"
        );
    }

    #[test]
    fn a_narrow_frame_far_away_is_not_seen() {
        // 3 m away: a 0.1 m opening spans 1.9 deg, a 0.2 m one 3.8 deg.
        let here = V3::new(4.0, 6.0, 1.0);
        assert!(!frame_seen_from(&frame(0.1, 180.0), here, 0.0));
        assert!(frame_seen_from(&frame(0.2, 180.0), here, 0.0));
    }

    #[test]
    fn the_pole_hides_a_marker_behind_it() {
        let m = marker(6.5, 3.8, 180.0);
        assert!(!seen(&m, V3::new(3.5, 3.8, 1.0), 0.0));
        assert!(seen(&m, V3::new(3.5, 4.3, 1.0), 0.0));
        // Above the pole's top the line of sight is clear.
        let high = Marker {
            position: Point3::new(6.5, 3.8, 1.6),
            ..m
        };
        assert!(seen(&high, V3::new(3.5, 3.8, 1.6), 0.0));
    }

    #[test]
    fn the_footprint_sees_below_only() {
        let w = room();
        let item = V3::new(2.0, 2.0, 0.0);
        assert!(below(&w, V3::new(2.3, 2.3, 1.0), item, 0.0));
        assert!(!below(&w, V3::new(2.4, 2.4, 1.0), item, 0.0));
        assert!(below(&w, V3::new(2.4, 2.4, 1.0), item, 0.2));
        assert!(!below(&w, V3::new(2.0, 2.0, 0.0), item, 0.0));
    }
}
