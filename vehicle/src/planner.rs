//! AVOID_OBSTACLES's path planner: A* on a grid of `grid_cell` metres
//! over the bounds, 8-connected with integer costs (10 straight, 14 diagonal, no corner cutting),
//! then shortened by line-of-sight shortcuts. The search is deterministic: the same world and
//! endpoints always give the same path.
//!
//! A cell is free when its centre keeps `radius + clearance` from every obstacle that reaches
//! within that distance of the flight altitude, and from the walls. When the start or the goal
//! is itself closer than that, the path keeps at least as much as the nearer of the two (so that
//! a vehicle near a wall can leave it); a goal closer than `radius` has no path.

use crate::geometry::{V2, V3, footprint_distance};
use crate::world::World;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The horizontal clearance field at one altitude.
pub struct Field<'w> {
    world: &'w World,
    present: &'w [bool],
    /// Obstacles whose top is below this altitude minus the margin are ignored.
    z: f64,
}

impl<'w> Field<'w> {
    pub fn new(world: &'w World, present: &'w [bool], z: f64) -> Self {
        Field { world, present, z }
    }

    /// The wanted distance from obstacles and walls: `radius + clearance`.
    pub fn margin(&self) -> f64 {
        self.world.vehicle.radius + self.world.vehicle.clearance
    }

    /// The horizontal distance from `p` to the nearest obstacle that matters or wall.
    pub fn distance(&self, p: V2) -> f64 {
        let b = &self.world.bounds;
        let mut d = (p.x - b.min.x)
            .min(b.max.x - p.x)
            .min(p.y - b.min.y)
            .min(b.max.y - p.y);
        let margin = self.margin();
        for (o, &present) in self.world.obstacles.iter().zip(self.present) {
            if present && o.height + margin > self.z {
                d = d.min(footprint_distance(&o.shape, p));
            }
        }
        d
    }

    /// Whether the segment keeps at least `keep` everywhere (sampled at a quarter cell).
    pub fn segment_keeps(&self, a: V2, b: V2, keep: f64) -> bool {
        let step = self.world.vehicle.grid_cell / 4.0;
        let n = ((b - a).norm() / step).ceil().max(1.0) as usize;
        (0..=n).all(|k| self.distance(a + (b - a) * (k as f64 / n as f64)) >= keep)
    }
}

/// The grid over the bounds.
struct Grid {
    min: V2,
    cell: f64,
    nx: i32,
    ny: i32,
}

impl Grid {
    fn new(world: &World) -> Grid {
        let b = &world.bounds;
        let cell = world.vehicle.grid_cell;
        Grid {
            min: b.min.coords,
            cell,
            nx: (((b.max.x - b.min.x) / cell).ceil() as i32).max(1),
            ny: (((b.max.y - b.min.y) / cell).ceil() as i32).max(1),
        }
    }

    fn cell_of(&self, p: V2) -> (i32, i32) {
        let i = ((p.x - self.min.x) / self.cell).floor() as i32;
        let j = ((p.y - self.min.y) / self.cell).floor() as i32;
        (i.clamp(0, self.nx - 1), j.clamp(0, self.ny - 1))
    }

    fn centre(&self, (i, j): (i32, i32)) -> V2 {
        self.min + V2::new(i as f64 + 0.5, j as f64 + 0.5) * self.cell
    }

    fn index(&self, (i, j): (i32, i32)) -> usize {
        j as usize * self.nx as usize + i as usize
    }
}

const STRAIGHT: u32 = 10;
const DIAGONAL: u32 = 14;
/// The neighbours in the fixed order the search expands them (the tie-break).
const STEPS: [(i32, i32); 8] = [
    (1, 0),
    (0, 1),
    (-1, 0),
    (0, -1),
    (1, 1),
    (-1, 1),
    (-1, -1),
    (1, -1),
];

/// A collision-free path from `from` to `to`: the waypoints after `from`, ending at `to`, with
/// the altitude changing linearly along the way; `None` when there is none.
pub fn plan(world: &World, present: &[bool], from: V3, to: V3) -> Option<Vec<V3>> {
    let field = Field::new(world, present, from.z.min(to.z));
    let (a, b) = (from.xy(), to.xy());
    let (d_from, d_to) = (field.distance(a), field.distance(b));
    if d_to < world.vehicle.radius {
        return None;
    }
    let keep = field.margin().min(d_from).min(d_to) - 1e-9;
    if (b - a).norm() < 1e-9 {
        return Some(vec![to]);
    }
    let flat = if field.segment_keeps(a, b, keep) {
        vec![a, b]
    } else {
        shortcut(&field, &search(world, &field, a, b, keep)?, keep)
    };
    Some(with_altitude(&flat, from.z, to.z))
}

/// The grid path from `a` to `b`, as points: `a`, the cells' centres, `b`.
fn search(world: &World, field: &Field<'_>, a: V2, b: V2, keep: f64) -> Option<Vec<V2>> {
    let grid = Grid::new(world);
    let free: Vec<bool> = (0..grid.ny)
        .flat_map(|j| (0..grid.nx).map(move |i| (i, j)))
        .map(|c| field.distance(grid.centre(c)) >= keep)
        .collect();
    let (start, goal) = (grid.cell_of(a), grid.cell_of(b));
    let open = |c: (i32, i32)| {
        c == goal || (c.0 >= 0 && c.1 >= 0 && c.0 < grid.nx && c.1 < grid.ny && free[grid.index(c)])
    };
    let successors = |&(i, j): &(i32, i32)| {
        STEPS.iter().filter_map(move |&(di, dj)| {
            let next = (i + di, j + dj);
            let diagonal = di != 0 && dj != 0;
            let allowed = open(next) && (!diagonal || (open((i + di, j)) && open((i, j + dj))));
            allowed.then_some((next, if diagonal { DIAGONAL } else { STRAIGHT }))
        })
    };
    let heuristic = |&(i, j): &(i32, i32)| {
        let (dx, dy) = ((i - goal.0).unsigned_abs(), (j - goal.1).unsigned_abs());
        STRAIGHT * dx.max(dy) + (DIAGONAL - STRAIGHT) * dx.min(dy)
    };
    let cells = astar(&grid, start, goal, successors, heuristic)?;
    let mut points = Vec::with_capacity(cells.len() + 1);
    points.push(a);
    points.extend(
        cells[1..cells.len().saturating_sub(1)]
            .iter()
            .map(|&c| grid.centre(c)),
    );
    points.push(b);
    Some(points)
}

/// A cell waiting to be expanded: ordered by the smallest estimate, then the largest cost so far
/// (the deeper of two equal estimates first); `seen` is the cell's place in [`astar`]'s tables
/// and takes no part in the order.
struct Open {
    estimate: u32,
    cost: u32,
    seen: usize,
}

impl PartialEq for Open {
    fn eq(&self, other: &Self) -> bool {
        (self.estimate, self.cost) == (other.estimate, other.cost)
    }
}

impl Eq for Open {}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .estimate
            .cmp(&self.estimate)
            .then(self.cost.cmp(&other.cost))
    }
}

/// The cheapest path of cells from `start` to `goal` (both included). A cell is entered in the
/// tables when first reached and its entry improved when reached more cheaply; a popped entry
/// that is no longer the cell's best is skipped. The tables are indexed by the grid, so a
/// search costs no hashing, and the order of expansion (hence the path among equals) depends
/// only on the grid and the order of `successors`.
fn astar<I>(
    grid: &Grid,
    start: (i32, i32),
    goal: (i32, i32),
    successors: impl Fn(&(i32, i32)) -> I,
    heuristic: impl Fn(&(i32, i32)) -> u32,
) -> Option<Vec<(i32, i32)>>
where
    I: Iterator<Item = ((i32, i32), u32)>,
{
    const UNSEEN: usize = usize::MAX;
    let mut place = vec![UNSEEN; grid.nx as usize * grid.ny as usize];
    // Per cell reached, in the order reached: the cell, its parent's place and its best cost.
    let mut seen: Vec<((i32, i32), usize, u32)> = vec![(start, UNSEEN, 0)];
    place[grid.index(start)] = 0;
    let mut open = BinaryHeap::new();
    open.push(Open {
        estimate: 0,
        cost: 0,
        seen: 0,
    });
    while let Some(Open { cost, seen: at, .. }) = open.pop() {
        let (cell, _, best) = seen[at];
        if cell == goal {
            let mut path = vec![cell];
            let mut parent = seen[at].1;
            while parent != UNSEEN {
                path.push(seen[parent].0);
                parent = seen[parent].1;
            }
            path.reverse();
            return Some(path);
        }
        if cost > best {
            continue;
        }
        for (next, step) in successors(&cell) {
            let cost = cost + step;
            let slot = &mut place[grid.index(next)];
            let n = if *slot == UNSEEN {
                *slot = seen.len();
                seen.push((next, at, cost));
                *slot
            } else if seen[*slot].2 > cost {
                seen[*slot] = (next, at, cost);
                *slot
            } else {
                continue;
            };
            open.push(Open {
                estimate: cost + heuristic(&next),
                cost,
                seen: n,
            });
        }
    }
    None
}

/// Greedy line-of-sight simplification: from each kept point, the farthest one in view.
fn shortcut(field: &Field<'_>, points: &[V2], keep: f64) -> Vec<V2> {
    let mut kept = vec![points[0]];
    let mut i = 0;
    while i + 1 < points.len() {
        let j = (i + 2..points.len())
            .rev()
            .find(|&j| field.segment_keeps(points[i], points[j], keep))
            .unwrap_or(i + 1);
        kept.push(points[j]);
        i = j;
    }
    kept
}

/// The waypoints after the first point, the altitude interpolated by the distance flown.
fn with_altitude(flat: &[V2], z0: f64, z1: f64) -> Vec<V3> {
    let lengths: Vec<f64> = flat.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let total: f64 = lengths.iter().sum();
    let mut run = 0.0;
    flat[1..]
        .iter()
        .zip(&lengths)
        .map(|(p, l)| {
            run += l;
            let z = if total > 0.0 {
                z0 + (z1 - z0) * run / total
            } else {
                z1
            };
            V3::new(p.x, p.y, z)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_world::room;
    use crate::world::{Obstacle, Shape};
    use nalgebra::{Point2, Vector2};

    fn min_distance(field: &Field<'_>, from: V3, path: &[V3]) -> f64 {
        let mut prev = from.xy();
        let mut least = f64::INFINITY;
        for p in path {
            let (a, b) = (prev, p.xy());
            for k in 0..=100 {
                least = least.min(field.distance(a + (b - a) * (k as f64 / 100.0)));
            }
            prev = b;
        }
        least
    }

    #[test]
    fn a_clear_leg_is_one_segment() {
        let w = room();
        let present = vec![true; w.obstacles.len()];
        let path = plan(&w, &present, V3::new(4.0, 6.0, 1.0), V3::new(6.0, 6.0, 1.0)).unwrap();
        assert_eq!(path, vec![V3::new(6.0, 6.0, 1.0)]);
    }

    #[test]
    fn the_path_past_the_pole_keeps_radius_and_clearance() {
        let w = room();
        let present = vec![true; w.obstacles.len()];
        let (from, to) = (V3::new(4.0, 4.0, 1.0), V3::new(6.0, 4.0, 1.0));
        let path = plan(&w, &present, from, to).unwrap();
        assert!(path.len() >= 2, "a detour: {path:?}");
        assert_eq!(*path.last().unwrap(), to);
        let field = Field::new(&w, &present, 1.0);
        let least = min_distance(&field, from, &path);
        assert!(least >= field.margin() - 1e-6, "{least}");
        assert!(path.iter().all(|p| (p.z - 1.0).abs() < 1e-12));
    }

    #[test]
    fn over_a_low_obstacle_no_detour() {
        let w = room();
        let present = vec![true; w.obstacles.len()];
        let path = plan(&w, &present, V3::new(4.0, 3.8, 2.0), V3::new(6.0, 3.8, 2.0)).unwrap();
        assert_eq!(path.len(), 1);
    }

    #[test]
    fn no_path_into_a_wall_or_through_a_closed_wall() {
        let mut w = room();
        let present = vec![true; w.obstacles.len() + 1];
        assert!(plan(&w, &present, V3::new(4.0, 4.0, 1.0), V3::new(5.0, 3.8, 1.0)).is_none());
        w.obstacles.push(Obstacle {
            name: "wall".into(),
            shape: Shape::Box {
                center: Point2::new(4.5, 8.0),
                size: Vector2::new(9.0, 0.2),
            },
            height: 3.0,
            appears_at: None,
        });
        assert!(
            plan(
                &w,
                &present,
                V3::new(4.0, 4.0, 1.0),
                V3::new(4.0, 10.0, 1.0)
            )
            .is_none()
        );
    }

    #[test]
    fn planning_is_deterministic() {
        let w = room();
        let present = vec![true; w.obstacles.len()];
        let (from, to) = (V3::new(3.0, 2.0, 1.0), V3::new(7.0, 5.5, 1.5));
        let first = plan(&w, &present, from, to);
        assert_eq!(first, plan(&w, &present, from, to));
    }
}
