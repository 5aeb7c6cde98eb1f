//! The world file's lists of things: `[[obstacle]]`, `[[marker]]`, `[[item]]`, `[[bucket]]`,
//! `[[frame]]` and `[[zone]]`, each read into the model with the spans the checks need.

use super::draft::{Draft, Placed};
use super::error::{WorldError, codes};
use super::model::{Bucket, Frame, Item, Marker, Obstacle, Shape, Zone};
use super::range::{self, Rule};
use super::read::{Coords, Report, Section, Span};
use super::sections::point3;
use nalgebra::{Point2, Point3, Vector2};

/// The colours a frame may have: the profile's `frame color` words.
pub(super) const FRAME_COLORS: [&str; 7] =
    ["red", "green", "blue", "yellow", "orange", "white", "black"];

/// A bucket's radius when the file gives none, m.
pub(super) const BUCKET_RADIUS: f64 = 0.3;

pub(super) const OBSTACLE_KEYS: [&str; 5] = ["name", "center", "size", "radius", "height"];

pub(super) fn read_all(report: &mut Report, root: &Section, draft: &mut Draft) {
    for s in root.tables(report, "obstacle", "[[obstacle]]", &OBSTACLE_KEYS) {
        draft.obstacles.extend(obstacle(report, &s, None));
    }
    let marker_keys = ["id", "position", "facing"];
    for s in root.tables(report, "marker", "[[marker]]", &marker_keys) {
        draft.markers.extend(marker(report, &s));
    }
    for s in root.tables(report, "item", "[[item]]", &["name", "position"]) {
        draft.items.extend(item(report, &s));
    }
    let bucket_keys = ["name", "position", "radius"];
    for s in root.tables(report, "bucket", "[[bucket]]", &bucket_keys) {
        draft.buckets.extend(bucket(report, &s));
    }
    let frame_keys = ["color", "center", "width", "height", "facing"];
    for s in root.tables(report, "frame", "[[frame]]", &frame_keys) {
        draft.frames.extend(frame(report, &s));
    }
    for s in root.tables(report, "zone", "[[zone]]", &["name", "min", "max"]) {
        draft.zones.extend(zone(report, &s));
    }
}

/// An obstacle, there from the start or (a fault's) from `appears_at`. Unnamed ones get their
/// name later, from their place in the list.
pub(super) fn obstacle(
    report: &mut Report,
    s: &Section,
    appears_at: Option<f64>,
) -> Option<Placed<Obstacle>> {
    let name = optional_name(report, s);
    let center = s.required_coords(report, "center", 2..=2, "[5.0, 3.8]");
    let height = range::required(s, report, "height", Rule::Positive, "1.3");
    let shape = shape(report, s, center.as_ref())?;
    let (center, height) = (center?, height?);
    Some(Placed {
        value: Obstacle {
            name: name.as_ref().map_or(String::new(), |n| n.0.clone()),
            shape,
            height: height.value,
            appears_at,
        },
        name: name.map_or(s.span.clone(), |n| n.1),
        at: center.span,
    })
}

fn shape(report: &mut Report, s: &Section, center: Option<&Coords>) -> Option<Shape> {
    match (s.has("size"), s.has("radius")) {
        (true, true) => {
            report.push(
                WorldError::new(
                    codes::GEOMETRY,
                    format!("`{}` has both `size` and `radius`", s.name),
                    s.span_of("radius"),
                )
                .with_label(s.span_of("size"), "a box's size")
                .with_help("keep `size = [x, y]` for a box or `radius` for a cylinder"),
            );
            None
        }
        (false, false) => {
            report.push(
                WorldError::new(
                    codes::MISSING_KEY,
                    format!("`{}` needs `size` (a box) or `radius` (a cylinder)", s.name),
                    s.span.clone(),
                )
                .with_help("add `size = [0.2, 0.2]` for a box or `radius = 0.1` for a cylinder"),
            );
            None
        }
        (true, false) => {
            let size = positive_pair(report, s, "size")?;
            let c = center?;
            Some(Shape::Box {
                center: Point2::new(c.value[0], c.value[1]),
                size: Vector2::new(size[0], size[1]),
            })
        }
        (false, true) => {
            let radius = range::number(s, report, "radius", Rule::Positive)?;
            let c = center?;
            Some(Shape::Cylinder {
                center: Point2::new(c.value[0], c.value[1]),
                radius: radius.value,
            })
        }
    }
}

fn positive_pair(report: &mut Report, s: &Section, key: &str) -> Option<[f64; 2]> {
    let c = s.coords(report, key, 2..=2)?;
    let mut ok = true;
    for (n, span) in c.value.iter().zip(&c.parts) {
        ok &= range::check(report, key, *n, span, Rule::Positive);
    }
    ok.then_some([c.value[0], c.value[1]])
}

fn marker(report: &mut Report, s: &Section) -> Option<Placed<Marker>> {
    if !s.has("id") {
        s.missing(report, "id", "0");
    }
    let id = s.id(report, "id");
    let position = s.required_coords(report, "position", 3..=3, "[7.0, 5.0, 1.0]");
    let facing = s.required_number(report, "facing", "180.0");
    let (id, position, facing) = (id?, position?, facing?);
    Some(Placed {
        value: Marker {
            id: id.value,
            position: point3(&position.value),
            facing_deg: facing.value,
        },
        name: id.span,
        at: position.span,
    })
}

fn item(report: &mut Report, s: &Section) -> Option<Placed<Item>> {
    let name = required_name(report, s, "\"A\"");
    let position = s.required_coords(report, "position", 2..=3, "[2.0, 3.0]");
    let ((name, name_span), position) = (name?, position?);
    Some(Placed {
        value: Item {
            name,
            position: point3(&position.value),
        },
        name: name_span,
        at: position.span,
    })
}

fn bucket(report: &mut Report, s: &Section) -> Option<Placed<Bucket>> {
    let name = required_name(report, s, "\"A\"");
    let position = s.required_coords(report, "position", 2..=3, "[2.0, 3.0]");
    let radius = match s.has("radius") {
        true => Some(range::number(s, report, "radius", Rule::Positive)?.value),
        false => None,
    };
    let ((name, name_span), position) = (name?, position?);
    Some(Placed {
        value: Bucket {
            name,
            position: point3(&position.value),
            radius: radius.unwrap_or(BUCKET_RADIUS),
        },
        name: name_span,
        at: position.span,
    })
}

fn frame(report: &mut Report, s: &Section) -> Option<Placed<Frame>> {
    if !s.has("color") {
        s.missing(report, "color", "\"red\"");
    }
    let color = s.word(report, "color", &FRAME_COLORS);
    let center = s.required_coords(report, "center", 3..=3, "[4.5, 7.0, 1.0]");
    let width = range::required(s, report, "width", Rule::Positive, "1.6");
    let height = range::required(s, report, "height", Rule::Positive, "2.0");
    let facing = s.required_number(report, "facing", "270.0");
    let (color, center) = (color?, center?);
    Some(Placed {
        value: Frame {
            color: color.value.to_string(),
            center: point3(&center.value),
            width: width?.value,
            height: height?.value,
            facing_deg: facing?.value,
        },
        name: color.span,
        at: center.span,
    })
}

fn zone(report: &mut Report, s: &Section) -> Option<Placed<Zone>> {
    let name = required_name(report, s, "\"operating zone\"");
    let min = s.required_coords(report, "min", 2..=2, "[3.0, 8.0]");
    let max = s.required_coords(report, "max", 2..=2, "[6.0, 11.0]");
    let ((name, name_span), min, max) = (name?, min?, max?);
    if min.value[0] >= max.value[0] || min.value[1] >= max.value[1] {
        report.push(
            WorldError::new(
                codes::OUT_OF_RANGE,
                format!("zone `{name}` has its `max` not above its `min` in x and y"),
                max.span.clone(),
            )
            .with_label(min.span.clone(), "the corner with the smaller x and y")
            .with_help("`min` is the south-west corner, `max` the north-east one"),
        );
        return None;
    }
    let span = min.span.start..max.span.end.max(min.span.end);
    Some(Placed {
        value: Zone {
            name,
            min: Point2::new(min.value[0], min.value[1]),
            max: Point2::new(max.value[0], max.value[1]),
        },
        name: name_span,
        at: span,
    })
}

/// A `name` that must be there and not be empty, with its span inside the quotes.
fn required_name(report: &mut Report, s: &Section, example: &str) -> Option<(String, Span)> {
    if !s.has("name") {
        s.missing(report, "name", example);
        return None;
    }
    optional_name(report, s)
}

fn optional_name(report: &mut Report, s: &Section) -> Option<(String, Span)> {
    let name = s.string(report, "name")?;
    let span = report.unquoted(&name.span);
    if name.value.trim().is_empty() {
        report.push(
            WorldError::new(codes::OUT_OF_RANGE, "a name cannot be empty", name.span)
                .with_help("write a name, e.g. `name = \"pole\"`"),
        );
        return None;
    }
    Some((name.value, span))
}

/// Where a point read as `[x, y]` or `[x, y, z]` is, for checks.
pub(super) fn plan(p: &Point3<f64>) -> Point2<f64> {
    Point2::new(p.x, p.y)
}
