//! EXPLORE_SPACE's coverage: a lawnmower sweep of the area the vehicle is in (the smallest zone
//! containing it, else the bounds) at its altitude. Rows run along x, `2 * footprint_radius`
//! apart, inset by the larger of the footprint radius and `radius + clearance`; each row is cut
//! where it passes within `radius + clearance` of an obstacle, and its free runs are flown in
//! turn, alternating direction, starting from the corner nearest the vehicle.

use tml_vehicle::geometry::{V2, V3};
use tml_vehicle::planner::Field;
use tml_vehicle::world::World;

/// The points to fly through, in order: each free run's two ends.
pub(crate) fn sweep(world: &World, present: &[bool], from: V3) -> Vec<V3> {
    let (min, max) = area(world, from.xy());
    let field = Field::new(world, present, from.z);
    let keep = field.margin();
    let inset = world.sensors.footprint_radius.max(keep);
    let spacing = 2.0 * world.sensors.footprint_radius;
    let span = |lo: f64, hi: f64| {
        if lo + 2.0 * inset <= hi {
            (lo + inset, hi - inset)
        } else {
            ((lo + hi) / 2.0, (lo + hi) / 2.0)
        }
    };
    let (x0, x1) = span(min.x, max.x);
    let (y0, y1) = span(min.y, max.y);
    let mut rows = Vec::new();
    let mut y = y0;
    while y <= y1 + 1e-9 {
        rows.push(y);
        y += spacing;
    }
    if rows.last().is_some_and(|&last| last < y1 - 1e-9) {
        rows.push(y1);
    }
    if (from.y - y1).abs() < (from.y - y0).abs() {
        rows.reverse();
    }
    let mut east = (from.x - x0).abs() <= (from.x - x1).abs();
    let step = world.vehicle.grid_cell;
    let n = ((x1 - x0) / step).ceil().max(1.0) as usize;
    let mut points = Vec::new();
    for y in rows {
        let xs = (0..=n).map(|k| x0 + (x1 - x0) * k as f64 / n as f64);
        let free: Vec<(f64, bool)> = xs
            .map(|x| (x, field.distance(V2::new(x, y)) >= keep))
            .collect();
        let mut runs = Vec::new();
        let mut start = None;
        for (k, &(x, ok)) in free.iter().enumerate() {
            match (ok, start) {
                (true, None) => start = Some(x),
                (false, Some(s)) => {
                    runs.push((s, free[k - 1].0));
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            runs.push((s, x1));
        }
        if !east {
            runs.reverse();
            runs.iter_mut().for_each(|r| *r = (r.1, r.0));
        }
        for (a, b) in runs {
            points.push(V3::new(a, y, from.z));
            if (b - a).abs() > 1e-9 {
                points.push(V3::new(b, y, from.z));
            }
        }
        east = !east;
    }
    points
}

/// The smallest zone containing `p`, else the bounds.
fn area(world: &World, p: V2) -> (V2, V2) {
    world
        .zones
        .iter()
        .filter(|z| z.min.x <= p.x && p.x <= z.max.x && z.min.y <= p.y && p.y <= z.max.y)
        .min_by(|a, b| {
            let size = |z: &tml_vehicle::world::Zone| (z.max.x - z.min.x) * (z.max.y - z.min.y);
            size(a).total_cmp(&size(b))
        })
        .map_or((world.bounds.min.coords, world.bounds.max.coords), |z| {
            (z.min.coords, z.max.coords)
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use tml_vehicle::test_world::room;
    use tml_vehicle::world::Zone;

    #[test]
    fn rows_cover_a_zone_and_skip_the_pole() {
        let mut w = room();
        w.zones.push(Zone {
            name: "square".into(),
            min: Point2::new(3.0, 2.0),
            max: Point2::new(7.0, 6.0),
        });
        let present = vec![true];
        let pts = sweep(&w, &present, V3::new(3.6, 2.6, 1.0));
        // Rows at y = 2.5, 3.5, 4.5, 5.5; x from 3.5 to 6.5; the row at 3.5 is cut by the pole.
        let ys: Vec<f64> = pts.iter().map(|p| p.y).collect();
        assert_eq!(ys.first(), Some(&2.5));
        assert_eq!(ys.last(), Some(&5.5));
        assert_eq!(pts[0].x, 3.5);
        assert_eq!(pts[1].x, 6.5);
        let row = pts.iter().filter(|p| p.y == 3.5).count();
        assert_eq!(row, 4, "{pts:?}");
        let field = Field::new(&w, &present, 1.0);
        assert!(pts.iter().all(|p| field.distance(p.xy()) >= field.margin()));
    }
}
