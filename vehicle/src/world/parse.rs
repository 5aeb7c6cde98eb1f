//! From a world file's text to a checked [`World`]: TOML syntax, then each section, then the
//! geometry; every error found on the way is kept, sorted by where it is.

use super::draft::Draft;
use super::error::{WorldError, codes};
use super::model::World;
use super::read::{Report, Section};
use super::{check, faults, sections, things};
use toml::de::DeTable;

/// World files larger than this are refused unread.
pub const MAX_BYTES: usize = 1 << 20;

const TOP_KEYS: [&str; 13] = [
    "world", "bounds", "start", "vehicle", "battery", "sensors", "obstacle", "marker", "item",
    "bucket", "frame", "zone", "fault",
];

/// Reads a world file. Never panics: anything wrong is an error with a code and a span.
pub fn parse(text: &str) -> Result<World, Vec<WorldError>> {
    if text.len() > MAX_BYTES {
        return Err(vec![
            WorldError::new(
                codes::SYNTAX,
                format!(
                    "the world file has {} bytes, more than {MAX_BYTES}",
                    text.len()
                ),
                0..0,
            )
            .with_help("a world is a room: a few hundred obstacles at most"),
        ]);
    }
    let (table, syntax) = DeTable::parse_recoverable(text);
    if !syntax.is_empty() {
        return Err(syntax_errors(text, &syntax));
    }
    let mut report = Report {
        text,
        errors: Vec::new(),
    };
    let root = Section::new(
        &mut report,
        table.get_ref(),
        0..0,
        "the world file",
        &TOP_KEYS,
    );
    let mut draft = Draft::default();
    sections::world(&mut report, &root, &mut draft);
    sections::bounds(&mut report, &root, &mut draft);
    sections::start(&mut report, &root, &mut draft);
    sections::vehicle(&mut report, &root, &mut draft);
    sections::battery(&mut report, &root, &mut draft);
    sections::sensors(&mut report, &root, &mut draft);
    things::read_all(&mut report, &root, &mut draft);
    faults::read_all(&mut report, &root, &mut draft);
    name_obstacles(&mut draft);
    check::all(&mut report, &draft);
    let mut errors = report.errors;
    if errors.is_empty() {
        if let Some(world) = build(draft) {
            return Ok(world);
        }
        errors.push(WorldError::new(
            codes::MISSING_KEY,
            "the world is incomplete",
            0..0,
        ));
    }
    errors.sort_by_key(|e| (e.span.start, e.span.end));
    Err(errors)
}

/// The first syntax error by position, alone. The TOML reader recovers and reads on, but what it
/// finds past a broken line is mostly that line's consequence: after an unclosed `[`, every later
/// line is a malformed array element (an unclosed string in a copy of `missions/imav_world.toml`
/// gave 180 errors, each rendered). The profile and script readers, like Cargo, report the first
/// one too.
fn syntax_errors(text: &str, found: &[toml::de::Error]) -> Vec<WorldError> {
    let first = found
        .iter()
        .map(|e| (e.span().unwrap_or(text.len()..text.len()), e))
        .min_by_key(|(span, _)| (span.start, span.end));
    first
        .map(|(span, e)| {
            WorldError::new(codes::SYNTAX, e.message().trim().to_string(), span)
                .with_help("the world file is TOML: docs/world.md shows its sections")
        })
        .into_iter()
        .collect()
}

/// Unnamed obstacles are `obstacle 1`, `obstacle 2`, ... by their place in the list.
fn name_obstacles(draft: &mut Draft) {
    for (i, o) in draft.obstacles.iter_mut().enumerate() {
        if o.value.name.is_empty() {
            o.value.name = format!("obstacle {}", i + 1);
        }
    }
}

fn build(draft: Draft) -> Option<World> {
    let mut faults: Vec<_> = draft.faults.into_iter().map(|f| f.value).collect();
    faults.sort_by(|a, b| a.at.total_cmp(&b.at));
    Some(World {
        name: draft.name,
        bounds: draft.bounds?.value,
        start: draft.start?.value,
        vehicle: draft.vehicle,
        battery: draft.battery,
        sensors: draft.sensors,
        obstacles: draft.obstacles.into_iter().map(|o| o.value).collect(),
        markers: draft.markers.into_iter().map(|m| m.value).collect(),
        items: draft.items.into_iter().map(|i| i.value).collect(),
        buckets: draft.buckets.into_iter().map(|b| b.value).collect(),
        frames: draft.frames.into_iter().map(|f| f.value).collect(),
        zones: draft.zones.into_iter().map(|z| z.value).collect(),
        faults,
    })
}

#[cfg(test)]
mod tests {
    use super::super::model::{FaultKind, Shape, VehicleSpec};
    use super::super::{BatterySpec, DEFAULT_WORLD, SensorSpec, codes, default_world};
    use super::*;

    const MINIMAL: &str =
        "[bounds]\nx = [0, 9]\ny = [-1, 13]\nceiling = 3\n\n[start]\nposition = [4, 4]\n";

    fn errors(text: &str) -> Vec<(&'static str, String)> {
        match parse(text) {
            Ok(_) => Vec::new(),
            Err(errors) => errors
                .iter()
                .map(|e| (e.code, text[e.span.clone()].to_string()))
                .collect(),
        }
    }

    #[test]
    fn the_default_world_is_the_section_5_1_room() {
        let w = default_world();
        assert_eq!(w.name, "Section 5.1 room");
        assert_eq!((w.bounds.min.x, w.bounds.max.x), (0.0, 9.0));
        assert_eq!((w.bounds.min.y, w.bounds.max.y), (-1.0, 13.0));
        assert_eq!(w.start.position, Point3::new(4.0, 4.0, 0.0));
        assert_eq!(w.obstacles.len(), 1);
        assert_eq!(w.obstacles[0].name, "pole");
        assert_eq!(
            w.obstacles[0].shape,
            Shape::Box {
                center: Point2::new(5.0, 3.8),
                size: Vector2::new(0.2, 0.2)
            }
        );
        assert!(w.markers.is_empty() && w.faults.is_empty());
        // The file spells out the defaults, so that a copy shows them.
        assert_eq!(w.vehicle, VehicleSpec::default());
        assert_eq!(w.battery, BatterySpec::default());
        assert_eq!(w.sensors, SensorSpec::default());
        assert!(DEFAULT_WORLD.contains("[vehicle]"));
    }

    use nalgebra::{Point2, Point3, Vector2};

    #[test]
    fn a_minimal_world_takes_every_default() {
        let w = parse(MINIMAL).unwrap();
        assert_eq!(w.name, "world");
        assert_eq!(w.start.position, Point3::new(4.0, 4.0, 0.0));
        assert_eq!(w.start.yaw_deg, 0.0);
        assert_eq!(w.vehicle, VehicleSpec::default());
    }

    #[test]
    fn faults_are_sorted_by_time_and_obstacles_appear() {
        let text = format!(
            "{MINIMAL}\n[[fault]]\nat = 9\nkind = \"battery_drop\"\npercent = 80\n\
             [[fault]]\nat = 2.5\nkind = \"action_failure\"\naction = \"TAKE_OFF\"\n\
             [[fault]]\nat = 4\nkind = \"obstacle\"\ncenter = [2, 2]\nradius = 0.5\nheight = 2\n"
        );
        let w = parse(&text).unwrap();
        let times: Vec<f64> = w.faults.iter().map(|f| f.at).collect();
        assert_eq!(times, [2.5, 9.0]);
        assert_eq!(
            w.faults[0].kind,
            FaultKind::ActionFailure {
                action: Some("TAKE_OFF".into()),
                reason: "general".into()
            }
        );
        assert_eq!(w.obstacles.len(), 1);
        assert_eq!(w.obstacles[0].appears_at, Some(4.0));
        assert_eq!(w.obstacles[0].name, "obstacle 1");
    }

    #[test]
    fn the_noise_keys_default_to_none_and_are_range_checked() {
        let w = parse(MINIMAL).unwrap();
        let s = w.sensors;
        assert_eq!(
            (s.position_noise, s.marker_miss, s.item_miss),
            (0.0, 0.0, 0.0)
        );
        let noisy = "[sensors]\nposition_noise = 0.02\nmarker_miss = 0.3\nitem_miss = 1\n";
        let s = parse(&format!("{MINIMAL}{noisy}")).unwrap().sensors;
        assert_eq!(
            (s.position_noise, s.marker_miss, s.item_miss),
            (0.02, 0.3, 1.0)
        );
        let broken = "[sensors]\nposition_noise = 1.5\nmarker_miss = -0.1\nitem_miss = 2\n";
        assert_eq!(
            errors(&format!("{MINIMAL}{broken}")),
            [
                (codes::OUT_OF_RANGE, "1.5".to_string()),
                (codes::OUT_OF_RANGE, "-0.1".to_string()),
                (codes::OUT_OF_RANGE, "2".to_string()),
            ]
        );
    }

    /// Each key into its own field, written out here apart from `crate::spec`'s table.
    #[test]
    fn every_vehicle_and_battery_key_is_read() {
        let text = format!(
            "{MINIMAL}[vehicle]\nmax_speed = 1.5\nmax_climb_rate = 0.6\nmax_descent_rate = 0.4\n\
             max_acceleration = 2.0\nmax_yaw_rate = 45\ntakeoff_altitude = 1.0\ntakeoff_time = 2\n\
             landing_speed = 0.3\nradius = 0.25\nclearance = 0\ngrid_cell = 0.2\n\
             action_timeout = 60\n[battery]\ninitial = 80\ndrain_per_second = 0.02\n\
             drain_per_metre = 0.1\ndrain_per_skill_second = 0.001\ndrain_per_item_second = 0.5\n"
        );
        let w = parse(&text).unwrap();
        let vehicle = VehicleSpec {
            max_speed: 1.5,
            max_climb_rate: 0.6,
            max_descent_rate: 0.4,
            max_acceleration: 2.0,
            max_yaw_rate_deg: 45.0,
            takeoff_altitude: 1.0,
            takeoff_time: 2.0,
            landing_speed: 0.3,
            radius: 0.25,
            clearance: 0.0,
            grid_cell: 0.2,
            action_timeout: 60.0,
        };
        let battery = BatterySpec {
            initial: 80.0,
            per_second_airborne: 0.02,
            per_metre: 0.1,
            per_second_per_skill: 0.001,
            per_second_per_item: 0.5,
        };
        assert_eq!((w.vehicle, w.battery), (vehicle, battery));
        let wrong = format!("{MINIMAL}[vehicle]\nreserve = 10\n[battery]\nmax_speed = 1\n");
        assert_eq!(
            errors(&wrong),
            [
                (codes::UNKNOWN_KEY, "reserve".to_string()),
                (codes::UNKNOWN_KEY, "max_speed".to_string()),
            ]
        );
    }

    #[test]
    fn every_error_is_reported_not_just_the_first() {
        let text = "[bounds]\nx = [0, 9]\ny = [-1, 13]\nceiling = -3\n\n[start]\nposition = [4, 4]\n\
                    [vehicle]\nmax_sped = 2\nradius = \"big\"\n";
        let found = errors(text);
        assert_eq!(
            found,
            [
                (codes::OUT_OF_RANGE, "-3".to_string()),
                (codes::UNKNOWN_KEY, "max_sped".to_string()),
                (codes::WRONG_TYPE, "\"big\"".to_string()),
            ]
        );
        let e = parse(text).unwrap_err();
        assert_eq!(e[1].help.as_deref(), Some("did you mean `max_speed`?"));
        assert_eq!(e[1].line_col(text), (9, 1));
    }

    #[test]
    fn missing_sections_and_keys() {
        assert_eq!(
            errors("[start]\nposition = [4, 4]\n"),
            [(codes::MISSING_KEY, String::new())]
        );
        let text = format!("{MINIMAL}[[obstacle]]\ncenter = [1, 1]\nsize = [1, 1]\n");
        assert_eq!(
            errors(&text),
            [(codes::MISSING_KEY, "[[obstacle]]".to_string())]
        );
    }

    #[test]
    fn words_outside_their_vocabulary_suggest_the_closest() {
        let text = format!(
            "{MINIMAL}[[frame]]\ncolor = \"rde\"\ncenter = [4, 6, 1]\nwidth = 1\nheight = 1\nfacing = 0\n"
        );
        let e = parse(&text).unwrap_err();
        assert_eq!(
            (e[0].code, &text[e[0].span.clone()]),
            (codes::UNKNOWN_WORD, "rde")
        );
        assert!(
            e[0].help
                .as_ref()
                .unwrap()
                .starts_with("did you mean `red`?")
        );
    }

    #[test]
    fn geometry_that_does_not_fit() {
        let pole =
            "[[obstacle]]\nname = \"pole\"\ncenter = [4.1, 4]\nsize = [0.2, 0.2]\nheight = 1\n";
        assert_eq!(
            errors(&format!("{MINIMAL}{pole}")),
            [(codes::GEOMETRY, "[4, 4]".to_string())]
        );
        let twice = "[[marker]]\nid = 1\nposition = [7, 5, 1]\nfacing = 180\n\
                     [[marker]]\nid = 1\nposition = [7, 6, 1]\nfacing = 180\n";
        let found = errors(&format!("{MINIMAL}{twice}"));
        assert_eq!(found, [(codes::GEOMETRY, "1".to_string())]);
        let text = format!("{MINIMAL}[[item]]\nname = \"A\"\nposition = [10, 1]\n");
        assert_eq!(errors(&text), [(codes::GEOMETRY, "[10, 1]".to_string())]);
    }

    #[test]
    fn a_dropout_names_a_marker_of_the_world() {
        let fault = "[[fault]]\nat = 1\nkind = \"marker_dropout\"\nid = 4\nduration = 2\n";
        let found = errors(&format!("{MINIMAL}{fault}"));
        assert_eq!(found, [(codes::GEOMETRY, "4".to_string())]);
        let every = fault.replace("id = 4\n", "");
        assert!(parse(&format!("{MINIMAL}{every}")).is_ok());
    }

    #[test]
    fn syntax_errors_come_alone() {
        let found = errors("[bounds]\nx = [0, 9\n[start]\n");
        assert!(!found.is_empty());
        assert!(found.iter().all(|(code, _)| *code == codes::SYNTAX));
    }

    /// One unclosed array early in a world makes every later line an error to the TOML reader;
    /// only the first, where the file went wrong, is reported.
    #[test]
    fn a_syntax_error_is_reported_once_not_with_its_consequences() {
        let at = DEFAULT_WORLD.find("x = [0.0, 9.0]").expect("the bounds' x") + 13;
        let text = format!("{}{}", &DEFAULT_WORLD[..at], &DEFAULT_WORLD[at + 1..]);
        let (_, all) = DeTable::parse_recoverable(&text);
        assert!(
            all.len() > 5,
            "the TOML reader recovers and finds {}",
            all.len()
        );
        let e = parse(&text).unwrap_err();
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!(e[0].code, codes::SYNTAX);
        let line = text[..e[0].span.start].lines().count();
        let bounds = text[..at].lines().count();
        assert!(
            line <= bounds + 1,
            "{e:?} at line {line}, the bounds' x at {bounds}"
        );
    }

    #[test]
    fn numbers_in_any_toml_spelling_and_none_infinite() {
        let text = "[bounds]\nx = [0x0, 9]\ny = [-1_0, 1_3.0]\nceiling = 3e0\n[start]\nposition = [4, 4]\n";
        let w = parse(text).unwrap();
        assert_eq!((w.bounds.min.y, w.bounds.max.y), (-10.0, 13.0));
        let text = text.replace("3e0", "inf");
        assert_eq!(errors(&text), [(codes::OUT_OF_RANGE, "inf".to_string())]);
    }

    #[test]
    fn a_huge_file_is_refused_unread() {
        let text = " ".repeat(MAX_BYTES + 1);
        assert_eq!(parse(&text).unwrap_err()[0].code, codes::SYNTAX);
    }

    #[test]
    fn no_truncation_of_the_default_world_panics() {
        for end in (0..DEFAULT_WORLD.len()).filter(|&i| DEFAULT_WORLD.is_char_boundary(i)) {
            let cut = &DEFAULT_WORLD[..end];
            if let Err(errors) = parse(cut) {
                for e in &errors {
                    assert!(
                        e.span.end <= cut.len() && e.span.start <= e.span.end,
                        "{e:?}"
                    );
                    e.line_col(cut);
                }
            }
        }
    }
}
