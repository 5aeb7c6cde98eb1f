//! The functions of the paper's Table 2, small and pure. Points are `[x, y, z]` in metres; a
//! trajectory is its points in order, the first where it starts. `present` says which of the
//! world's obstacles exist (by index); an obstacle it does not cover counts as present.

use super::Limits;
use crate::geometry::{V3, solid_distance};
use crate::planner;
use crate::world::{Bounds, Obstacle, World};
use std::borrow::Cow;
use std::cell::RefCell;
use std::collections::BTreeMap;

/// Distance(x1, x2): the straight-line distance from `a` to `b`, m.
pub fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (V3::from(b) - V3::from(a)).norm()
}

/// DistanceBattery(x1, x2): the farthest the vehicle flies on `charge` % at
/// `drain_per_metre_effective` % per metre, m (0 without charge).
pub fn distance_battery(charge: f64, drain_per_metre_effective: f64) -> f64 {
    if charge <= 0.0 {
        0.0
    } else if drain_per_metre_effective <= 0.0 {
        f64::INFINITY
    } else {
        charge / drain_per_metre_effective
    }
}

/// DistanceObstacle(x1): from the surface of the body (a sphere of `radius` at `point`) to the
/// nearest obstacle present, m; negative when they overlap, infinite without obstacles.
/// Heights count: the distance to an obstacle lower than the point is measured over its top.
pub fn distance_obstacle(world: &World, present: &[bool], point: [f64; 3], radius: f64) -> f64 {
    nearest_obstacle(world, present, point, radius).map_or(f64::INFINITY, |(_, d)| d)
}

/// The nearest obstacle present to the body at `point` and [`distance_obstacle`] to it.
pub fn nearest_obstacle(
    world: &World,
    present: &[bool],
    point: [f64; 3],
    radius: f64,
) -> Option<(usize, f64)> {
    let p = V3::from(point);
    obstacles_present(world, present)
        .map(|i| (i, solid_distance(&world.obstacles[i], p) - radius))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// Where a segment comes nearest to an obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    /// Index into `World::obstacles`.
    pub obstacle: usize,
    /// [`distance_obstacle`] there, m.
    pub distance: f64,
    pub point: [f64; 3],
}

/// The least [`distance_obstacle`] along the segment from `a` to `b`, exact: the distance to a
/// solid (a convex prism) is convex along a segment, so a golden-section search finds its minimum.
pub fn segment_distance_obstacle(
    world: &World,
    present: &[bool],
    a: [f64; 3],
    b: [f64; 3],
    radius: f64,
) -> Option<Closest> {
    let (a, b) = (V3::from(a), V3::from(b));
    obstacles_present(world, present)
        .map(|i| {
            let o = &world.obstacles[i];
            let (t, d) = convex_minimum(|t| solid_distance(o, a + (b - a) * t));
            Closest {
                obstacle: i,
                distance: d - radius,
                point: (a + (b - a) * t).into(),
            }
        })
        .min_by(|x, y| x.distance.total_cmp(&y.distance))
}

/// Length(x1): the length of a trajectory, m.
pub fn length(trajectory: &[[f64; 3]]) -> f64 {
    trajectory.windows(2).map(|w| distance(w[0], w[1])).sum()
}

/// Speed(x1, x2, x3): the mean speed needed to leave `from` now and be at `to` in `time_left`
/// seconds, m/s (infinite when no time is left).
pub fn speed(from: [f64; 3], to: [f64; 3], time_left: f64) -> f64 {
    if time_left <= 0.0 {
        f64::INFINITY
    } else {
        distance(from, to) / time_left
    }
}

/// Trajectory(x1, x2): the way the simulator flies from `from` to `to`: with AVOID_OBSTACLES
/// (`avoid`) its planner's path (keeping the limits' radius and clearance), `None` when there is
/// none; without, the straight segment.
///
/// Planned paths are remembered, one cache per thread: a long mission flies the same legs again
/// and again, and planning is most of a check's cost.
pub fn trajectory(
    world: &World,
    present: &[bool],
    limits: &Limits,
    from: [f64; 3],
    to: [f64; 3],
    avoid: bool,
) -> Option<Vec<[f64; 3]>> {
    if !avoid {
        return Some(vec![from, to]);
    }
    let key = leg_key(from, to);
    PLANS.with(|p| {
        let mut plans = p.borrow_mut();
        let paths = plans.scene(world, present, limits);
        if let Some(path) = paths.get(&key) {
            return path.clone();
        }
        let path = planned(world, present, limits, from, to);
        if paths.len() >= MAX_PLANS {
            paths.clear();
        }
        paths.insert(key, path.clone());
        path
    })
}

/// The planner's path, computed.
fn planned(
    world: &World,
    present: &[bool],
    limits: &Limits,
    from: [f64; 3],
    to: [f64; 3],
) -> Option<Vec<[f64; 3]>> {
    let world = planning_world(world, limits);
    let present: Vec<bool> = (0..world.obstacles.len())
        .map(|i| present.get(i).copied().unwrap_or(true))
        .collect();
    let path = planner::plan(&world, &present, V3::from(from), V3::from(to))?;
    Some(
        std::iter::once(from)
            .chain(path.into_iter().map(Into::into))
            .collect(),
    )
}

/// Planned paths kept per scene at most, and scenes kept at most (the compiler asks in two:
/// the world's obstacles, and none when it steps past an infeasible action).
const MAX_PLANS: usize = 4096;
const MAX_SCENES: usize = 4;

thread_local! {
    static PLANS: RefCell<Plans> = const { RefCell::new(Plans(Vec::new())) };
}

/// Planned paths by scene, then by the leg's exact endpoints (their bits: the planner's path
/// starts and ends at them, and its shortcuts and margins depend on them, so a key rounded to
/// the grid would return another leg's path). What it gives is what planning anew gives.
struct Plans(Vec<(Scene, BTreeMap<[u64; 6], Path>)>);

type Path = Option<Vec<[f64; 3]>>;

/// All that the planner reads: the walls, the grid, the margins, the obstacles present.
struct Scene {
    bounds: Bounds,
    cell: f64,
    radius: f64,
    clearance: f64,
    obstacles: Vec<Obstacle>,
}

impl Scene {
    fn of(world: &World, present: &[bool], limits: &Limits) -> Scene {
        Scene {
            bounds: world.bounds,
            cell: world.vehicle.grid_cell,
            radius: limits.radius,
            clearance: limits.clearance,
            obstacles: obstacles_present(world, present)
                .map(|i| world.obstacles[i].clone())
                .collect(),
        }
    }

    fn is(&self, world: &World, present: &[bool], limits: &Limits) -> bool {
        self.bounds == world.bounds
            && self.cell == world.vehicle.grid_cell
            && self.radius == limits.radius
            && self.clearance == limits.clearance
            && self
                .obstacles
                .iter()
                .eq(obstacles_present(world, present).map(|i| &world.obstacles[i]))
    }
}

impl Plans {
    /// The paths of this scene, made the most recent; a new scene forgets the oldest.
    fn scene(
        &mut self,
        world: &World,
        present: &[bool],
        limits: &Limits,
    ) -> &mut BTreeMap<[u64; 6], Path> {
        let found = self
            .0
            .iter()
            .position(|(s, _)| s.is(world, present, limits));
        let entry = match found {
            Some(i) => self.0.remove(i),
            None => {
                if self.0.len() >= MAX_SCENES {
                    self.0.remove(0);
                }
                (Scene::of(world, present, limits), BTreeMap::new())
            }
        };
        self.0.push(entry);
        &mut self.0.last_mut().expect("just pushed").1
    }
}

fn leg_key(from: [f64; 3], to: [f64; 3]) -> [u64; 6] {
    let [a, b, c] = from.map(f64::to_bits);
    let [d, e, f] = to.map(f64::to_bits);
    [a, b, c, d, e, f]
}

/// The world as the planner should see it: with the limits' radius and clearance.
fn planning_world<'w>(world: &'w World, limits: &Limits) -> Cow<'w, World> {
    let v = &world.vehicle;
    if v.radius == limits.radius && v.clearance == limits.clearance {
        return Cow::Borrowed(world);
    }
    let mut w = world.clone();
    w.vehicle.radius = limits.radius;
    w.vehicle.clearance = limits.clearance;
    Cow::Owned(w)
}

fn obstacles_present<'a>(
    world: &'a World,
    present: &'a [bool],
) -> impl Iterator<Item = usize> + 'a {
    (0..world.obstacles.len()).filter(|&i| present.get(i).copied().unwrap_or(true))
}

/// The minimum of a convex function on [0, 1]: (where, value).
fn convex_minimum(f: impl Fn(f64) -> f64) -> (f64, f64) {
    const G: f64 = 0.618_033_988_749_894_8;
    let (mut lo, mut hi) = (0.0, 1.0);
    let (mut x1, mut x2) = (hi - G * (hi - lo), lo + G * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..64 {
        if f1 <= f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - G * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + G * (hi - lo);
            f2 = f(x2);
        }
    }
    [(0.0, f(0.0)), (1.0, f(1.0)), (x1, f1), (x2, f2)]
        .into_iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("four candidates")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::default_world;

    fn all(world: &World) -> Vec<bool> {
        vec![true; world.obstacles.len()]
    }

    #[test]
    fn distance_and_length() {
        assert_eq!(distance([0.0, 0.0, 0.0], [3.0, 4.0, 12.0]), 13.0);
        let t = [[0.0, 0.0, 1.0], [3.0, 4.0, 1.0], [3.0, 4.0, 2.0]];
        assert_eq!(length(&t), 6.0);
        assert_eq!(length(&t[..1]), 0.0);
    }

    #[test]
    fn distance_battery_is_charge_over_drain() {
        assert_eq!(distance_battery(10.0, 0.08), 125.0);
        assert_eq!(distance_battery(-1.0, 0.08), 0.0);
        assert_eq!(distance_battery(5.0, 0.0), f64::INFINITY);
    }

    #[test]
    fn speed_is_distance_over_time_left() {
        assert_eq!(speed([0.0; 3], [6.0, 8.0, 0.0], 5.0), 2.0);
        assert_eq!(speed([0.0; 3], [1.0, 0.0, 0.0], 0.0), f64::INFINITY);
    }

    #[test]
    fn distance_obstacle_is_from_the_body_and_heights_count() {
        let w = default_world();
        let p = all(&w);
        // The pole's face is at x = 4.9: 0.9 m from (4, 3.8), 0.6 m from a body of 0.3 m.
        let d = distance_obstacle(&w, &p, [4.0, 3.8, 1.0], 0.3);
        assert!((d - 0.6).abs() < 1e-12, "{d}");
        // 1 m above its top (1.3 m): over it, not beside it.
        let over = distance_obstacle(&w, &p, [5.0, 3.8, 2.3], 0.3);
        assert!((over - 0.7).abs() < 1e-12, "{over}");
        assert!(distance_obstacle(&w, &p, [5.0, 3.8, 1.0], 0.3) < 0.0);
        assert_eq!(
            distance_obstacle(&w, &[false], [5.0, 3.8, 1.0], 0.3),
            f64::INFINITY
        );
        assert_eq!(nearest_obstacle(&w, &p, [5.0, 5.0, 1.0], 0.3).unwrap().0, 0);
    }

    #[test]
    fn the_first_leg_passes_a_tenth_of_a_metre_from_the_pole() {
        let w = default_world();
        let c = segment_distance_obstacle(&w, &all(&w), [4.0, 4.0, 1.0], [6.0, 4.0, 1.0], 0.3);
        let c = c.unwrap();
        assert!((c.distance + 0.2).abs() < 1e-9, "{c:?}");
        assert!(c.point[0] > 4.89 && c.point[0] < 5.11, "{c:?}");
        let above = segment_distance_obstacle(&w, &all(&w), [4.0, 4.0, 2.0], [6.0, 4.0, 2.0], 0.3);
        assert!((above.unwrap().distance - (0.1f64.hypot(0.7) - 0.3)).abs() < 1e-9);
    }

    #[test]
    fn trajectories_straight_and_planned() {
        let w = default_world();
        let l = Limits::of_world(&w);
        let (a, b) = ([4.0, 4.0, 1.0], [6.0, 4.0, 1.0]);
        assert_eq!(trajectory(&w, &all(&w), &l, a, b, false), Some(vec![a, b]));
        let planned = trajectory(&w, &all(&w), &l, a, b, true).unwrap();
        assert!(planned.len() > 2, "a detour: {planned:?}");
        assert_eq!((planned[0], *planned.last().unwrap()), (a, b));
        assert!(length(&planned) > 2.0);
        // A larger clearance makes a longer detour; the pole itself has no path into it.
        let wide = Limits {
            clearance: 0.5,
            ..l
        };
        let detour = trajectory(&w, &all(&w), &wide, a, b, true).unwrap();
        assert!(length(&detour) > length(&planned));
        assert_eq!(trajectory(&w, &all(&w), &l, a, [5.0, 3.8, 1.0], true), None);
    }

    fn remembered(from: [f64; 3], to: [f64; 3]) -> bool {
        PLANS.with(|p| {
            p.borrow()
                .0
                .last()
                .is_some_and(|(_, paths)| paths.contains_key(&leg_key(from, to)))
        })
    }

    #[test]
    fn remembered_paths_are_the_planners_own() {
        let mut w = default_world();
        let l = Limits::of_world(&w);
        let legs = [
            ([4.0, 4.0, 1.0], [6.0, 4.0, 1.0]),
            ([6.0, 4.0, 1.0], [4.0, 4.0, 1.0]),
            ([3.5, 3.6, 1.5], [6.0, 3.5, 1.0]),
            ([4.0, 4.0, 1.0], [5.0, 3.8, 1.0]),
            ([1.5, 6.0, 2.0], [7.5, 6.0, 1.0]),
        ];
        let p = all(&w);
        for _ in 0..2 {
            for (a, b) in legs {
                assert_eq!(
                    trajectory(&w, &p, &l, a, b, true),
                    planned(&w, &p, &l, a, b)
                );
                assert!(remembered(a, b));
            }
        }
        // Another scene is planned anew: the pole gone, moved, or a wider clearance.
        let (a, b) = legs[0];
        let around = trajectory(&w, &p, &l, a, b, true);
        assert_eq!(trajectory(&w, &[false], &l, a, b, true), Some(vec![a, b]));
        let wide = Limits {
            clearance: 0.5,
            ..l
        };
        assert_eq!(
            trajectory(&w, &p, &wide, a, b, true),
            planned(&w, &p, &wide, a, b)
        );
        assert_eq!(trajectory(&w, &p, &l, a, b, true), around);
        let crate::world::Shape::Box { center, .. } = &mut w.obstacles[0].shape else {
            panic!("the pole is a box");
        };
        center.y += 3.0;
        let moved = trajectory(&w, &p, &l, a, b, true);
        assert_eq!(moved, Some(vec![a, b]));
        assert_ne!(moved, around);
    }
}
