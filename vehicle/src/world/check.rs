//! The geometry checks: the parts of a world must fit together, so that the simulator never
//! meets a start inside a wall, a marker outside the room or two markers with one id.

use super::draft::{Draft, Placed};
use super::error::{WorldError, codes};
use super::model::{Bounds, FaultKind, Obstacle, Shape};
use super::read::{Report, Span};
use super::things::plan;
use nalgebra::{Point2, Point3};

/// The planning grid may have at most this many cells (a 2000 x 2000 grid).
pub(super) const MAX_GRID_CELLS: f64 = 4_000_000.0;

/// Slack for points written exactly on an edge.
const EPS: f64 = 1e-9;

pub(super) fn all(report: &mut Report, draft: &Draft) {
    let Some(bounds) = &draft.bounds else {
        return;
    };
    let b = &bounds.value;
    start(report, draft, b);
    vehicle(report, draft, b, &bounds.span);
    for o in &draft.obstacles {
        if !shape_inside(&o.value.shape, b) {
            let what = format!("obstacle `{}`", o.value.name);
            report.push(outside(&what, o.at.clone(), b));
        }
    }
    for m in &draft.markers {
        point_inside(
            report,
            &format!("marker {}", m.value.id),
            &m.value.position,
            &m.at,
            b,
        );
    }
    for i in &draft.items {
        let what = format!("item `{}`", i.value.name);
        point_inside(report, &what, &i.value.position, &i.at, b);
        not_buried(report, &what, &i.value.position, &i.at, &draft.obstacles);
    }
    for k in &draft.buckets {
        let what = format!("bucket `{}`", k.value.name);
        point_inside(report, &what, &k.value.position, &k.at, b);
        not_buried(report, &what, &k.value.position, &k.at, &draft.obstacles);
    }
    for f in &draft.frames {
        let what = format!("the {} frame", f.value.color);
        point_inside(report, &what, &f.value.center, &f.at, b);
        not_buried(report, &what, &f.value.center, &f.at, &draft.obstacles);
    }
    for z in &draft.zones {
        if !(inside(&z.value.min, b) && inside(&z.value.max, b)) {
            report.push(outside(
                &format!("zone `{}`", z.value.name),
                z.at.clone(),
                b,
            ));
        }
    }
    let named = "give each its own name: collisions and plots name it";
    duplicates(report, "obstacle", named, &draft.obstacles, |o| {
        o.name.clone()
    });
    let ids = "give each marker its own id: a mission tells them apart by id";
    duplicates(report, "marker id", ids, &draft.markers, |m| {
        m.id.to_string()
    });
    let parameters = "give each its own name: the mission's `Item A found`-like parameters use it";
    duplicates(report, "item", parameters, &draft.items, |i| i.name.clone());
    duplicates(report, "bucket", parameters, &draft.buckets, |k| {
        k.name.clone()
    });
    duplicates(report, "zone", named, &draft.zones, |z| z.name.clone());
    dropouts(report, draft);
}

fn start(report: &mut Report, draft: &Draft, b: &Bounds) {
    let Some(start) = &draft.start else {
        return;
    };
    let p = start.value.position;
    let r = draft.vehicle.radius;
    let room = p.x - r >= b.min.x - EPS
        && p.x + r <= b.max.x + EPS
        && p.y - r >= b.min.y - EPS
        && p.y + r <= b.max.y + EPS;
    if !room || p.z < 0.0 || p.z >= b.ceiling {
        report.push(
            WorldError::new(
                codes::GEOMETRY,
                format!(
                    "the start ({}, {}, {}) is not inside the bounds with the vehicle's \
                     radius ({r} m) to spare",
                    p.x, p.y, p.z
                ),
                start.span.clone(),
            )
            .with_help(bounds_help(b)),
        );
    }
    for o in draft
        .obstacles
        .iter()
        .filter(|o| o.value.appears_at.is_none())
    {
        if p.z < o.value.height && distance(&plan(&p), &o.value.shape) < r {
            report.push(
                WorldError::new(
                    codes::GEOMETRY,
                    format!(
                        "the vehicle starts inside obstacle `{}` (within its radius, {r} m)",
                        o.value.name
                    ),
                    start.span.clone(),
                )
                .with_label(o.at.clone(), "the obstacle")
                .with_help("move the start or the obstacle"),
            );
        }
    }
}

fn vehicle(report: &mut Report, draft: &Draft, b: &Bounds, bounds_span: &Span) {
    let v = &draft.vehicle;
    if v.takeoff_altitude + v.radius >= b.ceiling {
        let mut e = WorldError::new(
            codes::GEOMETRY,
            format!(
                "taking off to {} m, the vehicle (radius {} m) reaches the ceiling at {} m",
                v.takeoff_altitude, v.radius, b.ceiling
            ),
            draft.ceiling.clone(),
        )
        .with_help("raise `ceiling` or lower `takeoff_altitude` in `[vehicle]`");
        if let Some(span) = &draft.takeoff_altitude {
            e = e.with_label(span.clone(), "the take-off altitude");
        }
        report.push(e);
    }
    let cells =
        ((b.max.x - b.min.x) / v.grid_cell).ceil() * ((b.max.y - b.min.y) / v.grid_cell).ceil();
    if cells > MAX_GRID_CELLS {
        let span = draft.grid_cell.clone().unwrap_or(bounds_span.clone());
        report.push(
            WorldError::new(
                codes::OUT_OF_RANGE,
                format!(
                    "the planning grid would have {cells} cells of {} m, more than {MAX_GRID_CELLS}",
                    v.grid_cell
                ),
                span,
            )
            .with_label(bounds_span.clone(), "over these bounds")
            .with_help("make `grid_cell` in `[vehicle]` larger or the bounds smaller"),
        );
    }
}

fn point_inside(report: &mut Report, what: &str, p: &Point3<f64>, span: &Span, b: &Bounds) {
    if !inside(&plan(p), b) || p.z < -EPS || p.z > b.ceiling + EPS {
        report.push(outside(what, span.clone(), b));
    }
}

/// A point resting inside an obstacle that is always there cannot be reached or seen.
fn not_buried(
    report: &mut Report,
    what: &str,
    p: &Point3<f64>,
    span: &Span,
    obstacles: &[Placed<Obstacle>],
) {
    for o in obstacles.iter().filter(|o| o.value.appears_at.is_none()) {
        if p.z < o.value.height && distance(&plan(p), &o.value.shape) <= 0.0 {
            report.push(
                WorldError::new(
                    codes::GEOMETRY,
                    format!("{what} is inside obstacle `{}`", o.value.name),
                    span.clone(),
                )
                .with_label(o.at.clone(), "the obstacle")
                .with_help("move it out of the obstacle, or onto it (z at or above its height)"),
            );
        }
    }
}

fn duplicates<T>(
    report: &mut Report,
    what: &str,
    help: &str,
    all: &[Placed<T>],
    key: impl Fn(&T) -> String,
) {
    for (i, later) in all.iter().enumerate() {
        let k = key(&later.value);
        if let Some(first) = all[..i].iter().find(|e| key(&e.value) == k) {
            report.push(
                WorldError::new(
                    codes::GEOMETRY,
                    format!("{what} `{k}` is used twice"),
                    later.name.clone(),
                )
                .with_label(first.name.clone(), "first used here")
                .with_help(help),
            );
        }
    }
}

fn dropouts(report: &mut Report, draft: &Draft) {
    for f in &draft.faults {
        let FaultKind::MarkerDropout { id: Some(id), .. } = f.value.kind else {
            continue;
        };
        if !draft.markers.iter().any(|m| m.value.id == id) {
            report.push(
                WorldError::new(
                    codes::GEOMETRY,
                    format!("the world has no marker {id} to drop out"),
                    f.name.clone(),
                )
                .with_help("name a marker of this world, or leave `id` out for every marker"),
            );
        }
    }
}

fn outside(what: &str, span: Span, b: &Bounds) -> WorldError {
    WorldError::new(
        codes::GEOMETRY,
        format!("{what} is outside the bounds"),
        span,
    )
    .with_help(bounds_help(b))
}

fn bounds_help(b: &Bounds) -> String {
    format!(
        "the bounds are x {} to {}, y {} to {}, z 0 to {}",
        b.min.x, b.max.x, b.min.y, b.max.y, b.ceiling
    )
}

fn inside(p: &Point2<f64>, b: &Bounds) -> bool {
    p.x >= b.min.x - EPS && p.x <= b.max.x + EPS && p.y >= b.min.y - EPS && p.y <= b.max.y + EPS
}

fn shape_inside(shape: &Shape, b: &Bounds) -> bool {
    let (c, half) = match *shape {
        Shape::Box { center, size } => (center, size / 2.0),
        Shape::Cylinder { center, radius } => (center, nalgebra::Vector2::new(radius, radius)),
    };
    inside(&(c - half), b) && inside(&(c + half), b)
}

/// The horizontal distance from `p` to the shape's footprint, 0 inside it.
pub(super) fn distance(p: &Point2<f64>, shape: &Shape) -> f64 {
    match *shape {
        Shape::Box { center, size } => {
            let dx = ((p.x - center.x).abs() - size.x / 2.0).max(0.0);
            let dy = ((p.y - center.y).abs() - size.y / 2.0).max(0.0);
            dx.hypot(dy)
        }
        Shape::Cylinder { center, radius } => ((p - center).norm() - radius).max(0.0),
    }
}
