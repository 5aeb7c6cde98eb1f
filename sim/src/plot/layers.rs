//! What is drawn, back to front: zones, obstacles, frames, buckets, items, markers, then the
//! path, the start and end, and the marks; their labels last, over everything, placed in
//! that same order so that none covers another.

use super::canvas::{Chart, fail};
use super::placement::{self, Label, Rect};
use super::style::{self, FONT};
use super::{MarkKind, PlotError, Scene};
use plotters::element::{DashedPathElement, Drawable, PointCollection};
use plotters::prelude::*;
use tml_vehicle::world::{Obstacle, Shape, World};

type Result = std::result::Result<(), PlotError>;

pub fn world<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    world: &World,
    labels: &mut Labels,
) -> Result {
    let b = &world.bounds;
    let outline = [
        (b.min.x, b.min.y),
        (b.max.x, b.min.y),
        (b.max.x, b.max.y),
        (b.min.x, b.max.y),
        (b.min.x, b.min.y),
    ];
    draw(
        chart,
        PathElement::new(outline.to_vec(), style::BOUNDS.stroke_width(2)),
    )?;
    for z in &world.zones {
        let corners = [(z.min.x, z.min.y), (z.max.x, z.max.y)];
        draw(
            chart,
            Rectangle::new(corners, style::ZONE.mix(0.2).filled()),
        )?;
        draw(chart, Rectangle::new(corners, style::ZONE.stroke_width(1)))?;
        labels.add(chart, (z.min.x, z.max.y), &z.name, style::ZONE, (4, 4));
    }
    for o in &world.obstacles {
        obstacle(chart, o, labels)?;
    }
    for f in &world.frames {
        frame(chart, f, labels)?;
    }
    for k in &world.buckets {
        let ring = circle(k.position.x, k.position.y, k.radius);
        draw(chart, PathElement::new(ring, style::BUCKET.stroke_width(2)))?;
        let at = (k.position.x, k.position.y);
        labels.add(
            chart,
            at,
            &format!("bucket {}", k.name),
            style::BUCKET,
            (6, 6),
        );
    }
    for i in &world.items {
        let at = (i.position.x, i.position.y);
        dot(chart, at, 5, style::ITEM)?;
        labels.keep_clear(chart, at, at, 5);
        labels.add(
            chart,
            at,
            &format!("item {}", i.name),
            style::ITEM,
            (7, -16),
        );
    }
    for m in &world.markers {
        let at = (m.position.x, m.position.y);
        let tip = ahead(at, m.facing_deg, 0.4);
        draw(
            chart,
            PathElement::new(vec![at, tip], style::MARKER.stroke_width(2)),
        )?;
        let half = 4;
        let square = EmptyElement::at(at)
            + Rectangle::new([(-half, -half), (half, half)], style::MARKER.filled());
        draw(chart, square)?;
        labels.keep_clear(chart, at, tip, half);
        labels.add(
            chart,
            at,
            &format!("marker {}", m.id),
            style::MARKER,
            (7, 4),
        );
    }
    Ok(())
}

fn obstacle<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    o: &Obstacle,
    labels: &mut Labels,
) -> Result {
    let outline = match o.shape {
        Shape::Box { center, size } => {
            let (x0, y0) = (center.x - size.x / 2.0, center.y - size.y / 2.0);
            let (x1, y1) = (center.x + size.x / 2.0, center.y + size.y / 2.0);
            vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]
        }
        Shape::Cylinder { center, radius } => circle(center.x, center.y, radius),
    };
    let (center, small) = match o.shape {
        Shape::Box { center, size } => (center, size.x.max(size.y) <= 1.0),
        Shape::Cylinder { center, radius } => (center, radius <= 0.5),
    };
    let at = (center.x, center.y);
    match o.appears_at {
        None => {
            draw(chart, Polygon::new(outline, style::OBSTACLE.filled()))?;
            if small {
                let (lo, hi) = corners(&o.shape);
                labels.keep_clear(chart, lo, hi, 0);
                let edge = chart.backend_coord(&(hi.0, at.1)).0 - chart.backend_coord(&at).0;
                labels.add(chart, at, &o.name, style::OBSTACLE, ((edge + 4).max(8), 4));
            }
        }
        Some(t) => {
            draw(
                chart,
                Polygon::new(outline.clone(), style::OBSTACLE.mix(0.3).filled()),
            )?;
            let dashed = DashedPathElement::new(outline, 4, 3, style::OBSTACLE.stroke_width(1));
            draw(chart, dashed)?;
            let text = format!("{} (from {t} s)", o.name);
            labels.add(chart, at, &text, style::OBSTACLE, (8, 4));
        }
    }
    Ok(())
}

/// The lower-left and upper-right corners around a shape.
fn corners(shape: &Shape) -> ((f64, f64), (f64, f64)) {
    let (c, half) = match *shape {
        Shape::Box { center, size } => (center, (size.x / 2.0, size.y / 2.0)),
        Shape::Cylinder { center, radius } => (center, (radius, radius)),
    };
    ((c.x - half.0, c.y - half.1), (c.x + half.0, c.y + half.1))
}

/// A bar across the opening in the frame's colour, and a tick along its facing.
fn frame<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    f: &tml_vehicle::world::Frame,
    labels: &mut Labels,
) -> Result {
    let at = (f.center.x, f.center.y);
    let across = f.facing_deg + 90.0;
    let ends = vec![
        ahead(at, across, f.width / 2.0),
        ahead(at, across, -f.width / 2.0),
    ];
    let color = style::frame_color(&f.color);
    draw(chart, PathElement::new(ends.clone(), BLACK.stroke_width(7)))?;
    draw(chart, PathElement::new(ends, color.stroke_width(5)))?;
    let tick = vec![at, ahead(at, f.facing_deg, 0.4)];
    draw(chart, PathElement::new(tick, BLACK.stroke_width(1)))?;
    labels.add(
        chart,
        at,
        &format!("{} frame", f.color),
        style::TEXT,
        (8, 8),
    );
    Ok(())
}

pub fn flight<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    scene: &Scene,
    labels: &mut Labels,
) -> Result {
    let path: Vec<(f64, f64)> = scene.path.iter().map(|p| (p[0], p[1])).collect();
    if path.len() >= 2 {
        draw(
            chart,
            PathElement::new(path.clone(), style::PATH.stroke_width(2)),
        )?;
    }
    let start = scene.world.start.position;
    let start = (start.x, start.y);
    dot(chart, start, 5, style::START)?;
    labels.keep_clear(chart, start, start, 5);
    labels.add(chart, start, "start", style::START, (-40, 6));
    if let Some(&end) = path.last() {
        let cross = EmptyElement::at(end)
            + PathElement::new(vec![(-5, -5), (5, 5)], style::END.stroke_width(2))
            + PathElement::new(vec![(-5, 5), (5, -5)], style::END.stroke_width(2));
        draw(chart, cross)?;
        labels.keep_clear(chart, end, end, 5);
        labels.add(chart, end, "end", style::END, (7, 6));
    }
    for m in &scene.marks {
        let color = match m.kind {
            MarkKind::Event => style::EVENT,
            MarkKind::Fault => style::FAULT,
            MarkKind::Note => style::NOTE,
        };
        let at = (m.at[0], m.at[1]);
        dot(chart, at, 4, color)?;
        labels.keep_clear(chart, at, at, 4);
        labels.add(chart, at, &m.label, color, (7, -16));
    }
    Ok(())
}

fn draw<DB: DrawingBackend, E>(chart: &mut Chart<DB>, element: E) -> Result
where
    for<'e> &'e E: PointCollection<'e, (f64, f64)>,
    E: Drawable<DB>,
{
    chart.plotting_area().draw(&element).map_err(fail)
}

fn dot<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    at: (f64, f64),
    radius: i32,
    color: RGBColor,
) -> Result {
    draw(chart, Circle::new(at, radius, color.filled()))
}

/// The labels of everything drawn, in the order they are placed, each in its colour, and
/// the small things drawn that no label may cover.
#[derive(Default)]
pub struct Labels {
    list: Vec<Label>,
    colors: Vec<RGBColor>,
    clear: Vec<Rect>,
}

impl Labels {
    /// Text for the point `at`, best `prefer` pixels right and down from it.
    fn add<DB: DrawingBackend>(
        &mut self,
        chart: &Chart<DB>,
        at: (f64, f64),
        text: &str,
        color: RGBColor,
        prefer: (i32, i32),
    ) {
        self.list.push(Label {
            point: chart.backend_coord(&at),
            text: text.to_string(),
            prefer,
        });
        self.colors.push(color);
    }

    /// Keeps labels off the line from `a` to `b` and `margin` pixels around it.
    fn keep_clear<DB: DrawingBackend>(
        &mut self,
        chart: &Chart<DB>,
        a: (f64, f64),
        b: (f64, f64),
        margin: i32,
    ) {
        let (a, b) = (chart.backend_coord(&a), chart.backend_coord(&b));
        self.clear.push(Rect {
            x0: a.0.min(b.0) - margin,
            y0: a.1.min(b.1) - margin,
            x1: a.0.max(b.0) + margin,
            y1: a.1.max(b.1) + margin,
        });
    }
}

/// Every label where [`placement::place`] puts it inside `area`, with a thin
/// line back to its point when it had to go further out.
pub fn labels<DB: DrawingBackend>(chart: &Chart<DB>, labels: &Labels, area: Rect) -> Result {
    let screen = chart.plotting_area().use_screen_coord();
    let placed = placement::place(&labels.list, &labels.clear, area);
    for ((label, &color), p) in labels.list.iter().zip(&labels.colors).zip(placed) {
        if p.leader {
            let line = vec![label.point, p.rect.nearest(label.point)];
            screen
                .draw(&PathElement::new(line, color.mix(0.7).stroke_width(1)))
                .map_err(fail)?;
        }
        let style = TextStyle::from((FONT, style::LABEL_SIZE)).color(&color);
        for (row, line) in (0..).zip(p.lines) {
            let corner = (p.rect.x0, p.rect.y0 + row * placement::line_height());
            screen
                .draw(&Text::new(line, corner, style.clone()))
                .map_err(fail)?;
        }
    }
    Ok(())
}

/// The point `distance` m from `at` along heading `deg`.
fn ahead(at: (f64, f64), deg: f64, distance: f64) -> (f64, f64) {
    let r = deg.to_radians();
    (at.0 + distance * r.cos(), at.1 + distance * r.sin())
}

/// A circle as a closed polygon of 36 sides.
fn circle(x: f64, y: f64, radius: f64) -> Vec<(f64, f64)> {
    (0..=36)
        .map(|i| ahead((x, y), f64::from(i) * 10.0, radius))
        .collect()
}
