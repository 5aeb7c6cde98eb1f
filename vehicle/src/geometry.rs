//! Distances and intersections between the vehicle (a point or a sphere), segments and the
//! world's solids: obstacles are vertical prisms (a box or a cylinder) from the ground up to their
//! height. Everything the planner, the sensors and the collision check measure comes from here.

use crate::world::{Obstacle, Shape};
use nalgebra::{Vector2, Vector3};

pub type V3 = Vector3<f64>;
pub type V2 = Vector2<f64>;

/// The horizontal distance from `p` to the shape's footprint; negative inside.
pub fn footprint_distance(shape: &Shape, p: V2) -> f64 {
    match *shape {
        Shape::Box { center, size } => {
            let dx = (p.x - center.x).abs() - size.x / 2.0;
            let dy = (p.y - center.y).abs() - size.y / 2.0;
            if dx <= 0.0 && dy <= 0.0 {
                dx.max(dy)
            } else {
                dx.max(0.0).hypot(dy.max(0.0))
            }
        }
        Shape::Cylinder { center, radius } => (p - center.coords).norm() - radius,
    }
}

/// The distance from `p` to the solid (0 inside).
pub fn solid_distance(obstacle: &Obstacle, p: V3) -> f64 {
    let h = footprint_distance(&obstacle.shape, p.xy()).max(0.0);
    let v = if p.z > obstacle.height {
        p.z - obstacle.height
    } else if p.z < 0.0 {
        -p.z
    } else {
        0.0
    };
    h.hypot(v)
}

/// Whether the segment from `a` to `b` passes through the solid.
pub fn segment_hits(obstacle: &Obstacle, a: V3, b: V3) -> bool {
    let d = b - a;
    // The parameter range in [0, 1] inside the height slab, then inside the footprint.
    let Some((t0, t1)) = slab(a.z, d.z, 0.0, obstacle.height, (0.0, 1.0)) else {
        return false;
    };
    match obstacle.shape {
        Shape::Box { center, size } => {
            let (hx, hy) = (size.x / 2.0, size.y / 2.0);
            slab(a.x, d.x, center.x - hx, center.x + hx, (t0, t1))
                .and_then(|r| slab(a.y, d.y, center.y - hy, center.y + hy, r))
                .is_some()
        }
        Shape::Cylinder { center, radius } => {
            let o = a.xy() - center.coords;
            let dd = d.xy();
            let qa = dd.norm_squared();
            let qc = o.norm_squared() - radius * radius;
            if qa < 1e-18 {
                return qc <= 0.0;
            }
            let qb = 2.0 * o.dot(&dd);
            let disc = qb * qb - 4.0 * qa * qc;
            if disc < 0.0 {
                return false;
            }
            let s = disc.sqrt();
            let (c0, c1) = ((-qb - s) / (2.0 * qa), (-qb + s) / (2.0 * qa));
            c0.max(t0) <= c1.min(t1)
        }
    }
}

/// Narrows `range` of `t` to where `start + t * delta` lies in `[lo, hi]`.
fn slab(start: f64, delta: f64, lo: f64, hi: f64, range: (f64, f64)) -> Option<(f64, f64)> {
    let (mut t0, mut t1) = range;
    if delta.abs() < 1e-12 {
        return (lo..=hi).contains(&start).then_some(range);
    }
    let (mut u0, mut u1) = ((lo - start) / delta, (hi - start) / delta);
    if u0 > u1 {
        std::mem::swap(&mut u0, &mut u1);
    }
    t0 = t0.max(u0);
    t1 = t1.min(u1);
    (t0 <= t1).then_some((t0, t1))
}

/// An angle in degrees brought into (-180, 180].
pub fn wrap_deg(a: f64) -> f64 {
    let r = a.rem_euclid(360.0);
    if r > 180.0 { r - 360.0 } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point2, Vector2};

    fn pole() -> Obstacle {
        Obstacle {
            name: "pole".into(),
            shape: Shape::Box {
                center: Point2::new(5.0, 3.8),
                size: Vector2::new(0.2, 0.2),
            },
            height: 1.3,
            appears_at: None,
        }
    }

    fn column() -> Obstacle {
        Obstacle {
            name: "column".into(),
            shape: Shape::Cylinder {
                center: Point2::new(0.0, 0.0),
                radius: 1.0,
            },
            height: 2.0,
            appears_at: None,
        }
    }

    #[test]
    fn distances_to_a_box() {
        let p = pole();
        assert!((solid_distance(&p, V3::new(4.0, 3.8, 1.0)) - 0.9).abs() < 1e-12);
        assert!((solid_distance(&p, V3::new(5.0, 3.8, 2.3)) - 1.0).abs() < 1e-12);
        assert_eq!(solid_distance(&p, V3::new(5.0, 3.8, 1.0)), 0.0);
        assert!((footprint_distance(&p.shape, V2::new(5.0, 3.8)) + 0.1).abs() < 1e-12);
        let corner = footprint_distance(&p.shape, V2::new(5.4, 4.2));
        assert!((corner - 0.3 * 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn segments_through_a_box_and_over_it() {
        let p = pole();
        assert!(segment_hits(
            &p,
            V3::new(4.0, 3.8, 1.0),
            V3::new(6.0, 3.8, 1.0)
        ));
        assert!(!segment_hits(
            &p,
            V3::new(4.0, 4.0, 1.0),
            V3::new(6.0, 4.0, 1.0)
        ));
        assert!(!segment_hits(
            &p,
            V3::new(4.0, 3.8, 1.5),
            V3::new(6.0, 3.8, 1.5)
        ));
        assert!(!segment_hits(
            &p,
            V3::new(4.0, 3.8, 1.0),
            V3::new(4.8, 3.8, 1.0)
        ));
        assert!(segment_hits(
            &p,
            V3::new(4.0, 3.8, 2.0),
            V3::new(6.0, 3.8, 0.5)
        ));
    }

    #[test]
    fn segments_and_a_cylinder() {
        let c = column();
        assert!(segment_hits(
            &c,
            V3::new(-2.0, 0.5, 1.0),
            V3::new(2.0, 0.5, 1.0)
        ));
        assert!(!segment_hits(
            &c,
            V3::new(-2.0, 1.1, 1.0),
            V3::new(2.0, 1.1, 1.0)
        ));
        assert!(!segment_hits(
            &c,
            V3::new(-2.0, 0.0, 1.0),
            V3::new(-1.5, 0.0, 1.0)
        ));
        assert!(!segment_hits(
            &c,
            V3::new(-2.0, 0.0, 2.5),
            V3::new(2.0, 0.0, 2.5)
        ));
        assert!(segment_hits(
            &c,
            V3::new(0.0, 0.0, 3.0),
            V3::new(0.0, 0.0, 1.0)
        ));
        assert!((solid_distance(&c, V3::new(3.0, 0.0, 1.0)) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn angles_wrap() {
        assert_eq!(wrap_deg(270.0), -90.0);
        assert_eq!(wrap_deg(-180.0), 180.0);
        assert_eq!(wrap_deg(540.0), 180.0);
        assert_eq!(wrap_deg(10.0), 10.0);
    }
}
