//! The world file's single sections: `[world]`, `[bounds]`, `[start]`, and the optional
//! `[vehicle]`, `[battery]` and `[sensors]` whose keys each default: the first two by
//! `crate::spec`'s table, which a profile's `[vehicle]` shares, the sensors by super::defaults.

use super::draft::Draft;
use super::error::{WorldError, codes};
use super::model::{BatterySpec, Bounds, Pose, SensorSpec, VehicleSpec};
use super::range::{self, Rule};
use super::read::{At, Report, Section};
use crate::spec::{self, WorldField};
use nalgebra::{Point2, Point3};

/// Bounds wider than this are refused: the planning grid covers them.
pub(super) const MAX_EXTENT: f64 = 1000.0;

pub(super) fn world(report: &mut Report, root: &Section, draft: &mut Draft) {
    draft.name = "world".to_string();
    let section = root.table(report, "world", "[world]", &["name"]);
    if let Some(name) = section.and_then(|s| s.string(report, "name")) {
        draft.name = name.value;
    }
}

pub(super) fn bounds(report: &mut Report, root: &Section, draft: &mut Draft) {
    let Some(s) = root.table(report, "bounds", "[bounds]", &["x", "y", "ceiling"]) else {
        if !root.has("bounds") {
            missing_section(
                report,
                "[bounds]",
                "x = [0.0, 9.0]\ny = [-1.0, 13.0]\nceiling = 3.0",
            );
        }
        return;
    };
    let x = extent(report, &s, "x", "[0.0, 9.0]");
    let y = extent(report, &s, "y", "[-1.0, 13.0]");
    let ceiling = range::required(&s, report, "ceiling", Rule::Positive, "3.0");
    if let Some(c) = &ceiling {
        draft.ceiling = c.span.clone();
    }
    if let (Some(x), Some(y), Some(ceiling)) = (x, y, ceiling) {
        draft.bounds = Some(At {
            value: Bounds {
                min: Point2::new(x[0], y[0]),
                max: Point2::new(x[1], y[1]),
                ceiling: ceiling.value,
            },
            span: s.span.clone(),
        });
    }
}

/// A required section that is not there: reported at the file's start.
fn missing_section(report: &mut Report, header: &str, example: &str) {
    report.push(
        WorldError::new(
            codes::MISSING_KEY,
            format!("the world file has no `{header}` section"),
            0..0,
        )
        .with_help(format!("add\n{header}\n{example}")),
    );
}

/// `[min, max]` with min below max, at most [`MAX_EXTENT`] apart.
fn extent(report: &mut Report, s: &Section, key: &str, example: &str) -> Option<[f64; 2]> {
    let c = s.required_coords(report, key, 2..=2, example)?;
    let (lo, hi) = (c.value[0], c.value[1]);
    let problem = if lo >= hi {
        Some(format!(
            "`{key}` runs from {lo} to {hi}: the first must be the smaller"
        ))
    } else if hi - lo > MAX_EXTENT {
        Some(format!(
            "`{key}` spans {} m, more than {MAX_EXTENT} m",
            hi - lo
        ))
    } else {
        None
    };
    if let Some(message) = problem {
        report.push(
            WorldError::new(codes::OUT_OF_RANGE, message, c.span).with_help(format!(
                "write `{key} = [min, max]` in metres, e.g. `{example}`"
            )),
        );
        return None;
    }
    Some([lo, hi])
}

pub(super) fn start(report: &mut Report, root: &Section, draft: &mut Draft) {
    let Some(s) = root.table(report, "start", "[start]", &["position", "yaw"]) else {
        if !root.has("start") {
            missing_section(report, "[start]", "position = [4.0, 4.0, 0.0]\nyaw = 0.0");
        }
        return;
    };
    let yaw = s.number(report, "yaw").map_or(0.0, |a| a.value);
    if let Some(p) = s.required_coords(report, "position", 2..=3, "[4.0, 4.0, 0.0]") {
        draft.start = Some(At {
            value: Pose {
                position: point3(&p.value),
                yaw_deg: yaw,
            },
            span: p.span,
        });
    }
}

/// `[x, y]` is on the ground.
pub(super) fn point3(v: &[f64]) -> Point3<f64> {
    Point3::new(v[0], v[1], v.get(2).copied().unwrap_or(0.0))
}

/// `[vehicle]` and `[battery]`: their keys, rules and defaults are `crate::spec`'s.
pub(super) fn vehicle(report: &mut Report, root: &Section, draft: &mut Draft) {
    let mut v = VehicleSpec::default();
    if let Some(s) = spec_table(report, root, spec::Section::Vehicle) {
        for (key, n) in spec::numbers() {
            if let Some(WorldField::Vehicle(field)) = n.place.world() {
                range::set(&s, report, key.name, n.rule, field(&mut v));
            }
        }
        draft.takeoff_altitude = s
            .has("takeoff_altitude")
            .then(|| s.span_of("takeoff_altitude"));
        draft.radius = s.has("radius").then(|| s.span_of("radius"));
        draft.grid_cell = s.has("grid_cell").then(|| s.span_of("grid_cell"));
    }
    draft.vehicle = v;
}

pub(super) fn battery(report: &mut Report, root: &Section, draft: &mut Draft) {
    let mut b = BatterySpec::default();
    if let Some(s) = spec_table(report, root, spec::Section::Battery) {
        for (key, n) in spec::numbers() {
            if let Some(WorldField::Battery(field)) = n.place.world() {
                range::set(&s, report, key.name, n.rule, field(&mut b));
            }
        }
    }
    draft.battery = b;
}

/// A world's `section`, with `crate::spec`'s keys for it.
fn spec_table<'a, 'i>(
    report: &mut Report,
    root: &Section<'a, 'i>,
    section: spec::Section,
) -> Option<Section<'a, 'i>> {
    let known = spec::world_names(section);
    root.table(report, section.name(), section.header(), &known)
}

pub(super) fn sensors(report: &mut Report, root: &Section, draft: &mut Draft) {
    let keys = [
        "camera_h_fov",
        "camera_v_fov",
        "marker_min_range",
        "marker_max_range",
        "marker_max_incidence",
        "footprint_radius",
        "frame_max_range",
        "position_noise",
        "marker_miss",
        "item_miss",
    ];
    let mut v = SensorSpec::default();
    if let Some(s) = root.table(report, "sensors", "[sensors]", &keys) {
        let fov = Rule::Between(0.0, 180.0);
        range::set(&s, report, "camera_h_fov", fov, &mut v.camera_h_fov_deg);
        range::set(&s, report, "camera_v_fov", fov, &mut v.camera_v_fov_deg);
        let n = Rule::NonNegative;
        range::set(&s, report, "marker_min_range", n, &mut v.marker_min_range);
        range::set(
            &s,
            report,
            "marker_max_range",
            Rule::Positive,
            &mut v.marker_max_range,
        );
        let incidence = Rule::UpTo(90.0);
        range::set(
            &s,
            report,
            "marker_max_incidence",
            incidence,
            &mut v.marker_max_incidence_deg,
        );
        range::set(
            &s,
            report,
            "footprint_radius",
            Rule::Positive,
            &mut v.footprint_radius,
        );
        range::set(
            &s,
            report,
            "frame_max_range",
            Rule::Positive,
            &mut v.frame_max_range,
        );
        noise(report, &s, &mut v);
        if v.marker_min_range >= v.marker_max_range {
            report.push(
                WorldError::new(
                    codes::OUT_OF_RANGE,
                    format!(
                        "markers are seen from {} m to {} m: the nearest must be below the farthest",
                        v.marker_min_range, v.marker_max_range
                    ),
                    s.span_of("marker_max_range"),
                )
                .with_label(s.span_of("marker_min_range"), "the nearest")
                .with_help("make `marker_min_range` smaller than `marker_max_range`"),
            );
        }
    }
    draft.sensors = v;
}

/// The largest `position_noise`, m: beyond it the estimate is no estimate.
pub(super) const MAX_POSITION_NOISE: f64 = 1.0;

/// `[sensors]`' noise keys: all 0 (noise-free) by default.
fn noise(report: &mut Report, s: &Section, v: &mut SensorSpec) {
    let metres = Rule::Within(0.0, MAX_POSITION_NOISE);
    range::set(s, report, "position_noise", metres, &mut v.position_noise);
    let probability = Rule::Within(0.0, 1.0);
    range::set(s, report, "marker_miss", probability, &mut v.marker_miss);
    range::set(s, report, "item_miss", probability, &mut v.item_miss);
}
