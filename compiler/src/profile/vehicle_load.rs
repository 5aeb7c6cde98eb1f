//! Reading `[vehicle]`: a key left out takes the built-in vehicle's value, and a key given is
//! range-checked, since a zero top speed or a reserve of 120 % would make every feasibility
//! check meaningless. Each value out of range is TML0702 on the value, with the built-in
//! vehicle's value as help. The keys, their rules and defaults are `tml_vehicle::spec`'s, which
//! a world's `[vehicle]` and `[battery]` read too: a key both may give is checked alike.

use super::file::{GeofenceDef, Pair, VehicleDef};
use super::load::span_of;
use super::{Geofence, Limits};
use crate::codes;
use crate::diagnostic::{Applicability, Diagnostic};
use tml_vehicle::spec::{self, Number};
use toml::Spanned;

/// The vehicle a profile describes; diagnostics for its values go to `out`.
pub(super) fn vehicle(def: Option<VehicleDef>, out: &mut Vec<Diagnostic>) -> Limits {
    let def = def.unwrap_or_default();
    let before = out.len();
    let mut vehicle = Limits::default();
    for (key, n) in spec::numbers() {
        let (Some(field), Some(given)) = (n.place.limits(), def.numbers.get(key.name)) else {
            continue;
        };
        if let Some(v) = number(out, key, n, given) {
            *field(&mut vehicle) = v;
        }
    }
    vehicle.geofence = def.geofence.as_ref().and_then(|g| geofence(out, g));
    // A value out of range was replaced by the default: comparing it with others would mislead.
    if out.len() == before {
        ceiling(out, &def, &vehicle);
    }
    vehicle
}

/// One key's value if it is in range; otherwise a diagnostic, and the default stays.
fn number(
    out: &mut Vec<Diagnostic>,
    key: &spec::Key,
    n: &Number,
    given: &Spanned<f64>,
) -> Option<f64> {
    let v = *given.get_ref();
    if n.rule.holds(v) {
        return Some(v);
    }
    let finite = if v.is_finite() {
        ""
    } else {
        "a finite number "
    };
    let (name, default, unit) = (key.name, n.default, key.unit);
    out.push(
        Diagnostic::new(
            codes::PROFILE_INVALID,
            format!(
                "vehicle `{name}` ({v}) must be {finite}{}",
                n.rule.describe()
            ),
            span_of(given),
        )
        .with_help(format!(
            "the built-in vehicle has `{name} = {default:?}` ({unit})"
        )),
    );
    None
}

/// The fence, if both of its ranges run from a minimum to a greater maximum.
fn geofence(out: &mut Vec<Diagnostic>, def: &GeofenceDef) -> Option<Geofence> {
    let x = fence_axis(out, "x", &def.x);
    let y = fence_axis(out, "y", &def.y);
    Some(Geofence { x: x?, y: y? })
}

fn fence_axis(out: &mut Vec<Diagnostic>, axis: &str, given: &Spanned<Pair>) -> Option<[f64; 2]> {
    let [min, max] = given.get_ref().0;
    if min.is_finite() && max.is_finite() && min < max {
        return Some([min, max]);
    }
    let span = span_of(given);
    let mut d = Diagnostic::new(
        codes::PROFILE_INVALID,
        format!("geofence `{axis}` ([{min}, {max}]) must run from a minimum to a greater maximum"),
        span,
    );
    d = if min.is_finite() && max.is_finite() && min > max {
        d.with_replacement(
            "swap the bounds",
            span,
            format!("[{max:?}, {min:?}]"),
            Applicability::MaybeIncorrect,
        )
    } else {
        d.with_help(format!(
            "give `{axis} = [min, max]` finite metres with min < max, or leave `geofence` out for no fence"
        ))
    };
    out.push(d);
    None
}

/// A take-off must end below the geofence's ceiling, with the body's radius to spare.
fn ceiling(out: &mut Vec<Diagnostic>, def: &VehicleDef, v: &Limits) {
    if v.takeoff_altitude + v.radius < v.max_altitude {
        return;
    }
    // The defaults agree, so at least one of the three was given: point at the ceiling first.
    let given = [
        ("max_altitude", "the ceiling"),
        ("takeoff_altitude", "the take-off altitude"),
        ("radius", "the radius"),
    ];
    let mut spans = given
        .iter()
        .filter_map(|(key, what)| def.numbers.get(key).map(|s| (span_of(s), *what)));
    let Some((primary, _)) = spans.next() else {
        return;
    };
    let mut d = Diagnostic::new(
        codes::PROFILE_INVALID,
        format!(
            "taking off to {} m, the vehicle (radius {} m) reaches `max_altitude` ({} m)",
            v.takeoff_altitude, v.radius, v.max_altitude
        ),
        primary,
    )
    .with_help("raise `max_altitude` or lower `takeoff_altitude` in `[vehicle]`");
    for (span, what) in spans {
        d = d.with_label(span, what);
    }
    out.push(d);
}

#[cfg(test)]
mod tests {
    use super::super::{BUILTIN_SOURCE, Profile, load};
    use super::*;
    use crate::codes::Code;

    /// Every number key of `[vehicle]`, with a valid value unlike the default and a bad one.
    const KEYS: [(&str, &str, &str); 14] = [
        ("max_speed", "2.5", "0.0"),
        ("max_acceleration", "2.0", "-1.0"),
        ("max_climb_rate", "0.75", "-0.5"),
        ("max_descent_rate", "0.25", "0"),
        ("radius", "0.4", "-0.3"),
        ("clearance", "0.0", "-0.1"),
        ("takeoff_altitude", "1.2", "0.0"),
        ("drain_per_metre", "0.0", "-0.05"),
        ("drain_per_second", "0.04", "-1.0"),
        ("drain_per_skill_second", "0.0", "-0.005"),
        ("drain_per_item_second", "0.02", "-0.01"),
        ("reserve", "0.0", "100.0"),
        ("max_altitude", "4.0", "-3.0"),
        ("action_timeout", "60.0", "0.0"),
    ];

    fn text(vehicle: &str) -> String {
        format!("[profile]\nname = \"p\"\n\n[vehicle]\n{vehicle}\n")
    }

    fn loaded(vehicle: &str) -> Limits {
        match load(&text(vehicle)) {
            Ok(p) => p.vehicle,
            Err(d) => panic!("{vehicle}: {d:?}"),
        }
    }

    /// Each diagnostic's code and the text its primary span covers.
    fn errors(vehicle: &str) -> Vec<(Code, String, Diagnostic)> {
        let text = text(vehicle);
        let Err(found) = load(&text) else {
            panic!("{vehicle}: loads");
        };
        found
            .into_iter()
            .map(|d| (d.code, text[d.primary.span.range()].to_string(), d))
            .collect()
    }

    fn one_error(vehicle: &str) -> (Code, String, Diagnostic) {
        let mut found = errors(vehicle);
        assert_eq!(found.len(), 1, "{vehicle}: {found:?}");
        found.remove(0)
    }

    #[test]
    fn without_the_table_or_its_keys_the_vehicle_is_the_default() {
        let p = load("[profile]\nname = \"p\"\n").unwrap();
        assert_eq!(p.vehicle, Limits::default());
        assert_eq!(loaded(""), Limits::default());
    }

    #[test]
    fn every_key_is_read() {
        let all: String = KEYS
            .iter()
            .map(|(k, v, _)| format!("{k} = {v}\n"))
            .collect();
        let v = loaded(&format!(
            "{all}geofence = {{ x = [0.0, 9.0], y = [-1.0, 13.0] }}"
        ));
        let expected = Limits {
            max_speed: 2.5,
            max_acceleration: 2.0,
            climb_rate: 0.75,
            descent_rate: 0.25,
            radius: 0.4,
            clearance: 0.0,
            takeoff_altitude: 1.2,
            drain_per_metre: 0.0,
            drain_per_second: 0.04,
            drain_per_skill_second: 0.0,
            drain_per_item_second: 0.02,
            reserve: 0.0,
            max_altitude: 4.0,
            geofence: Some(Geofence {
                x: [0.0, 9.0],
                y: [-1.0, 13.0],
            }),
            action_timeout: 60.0,
        };
        assert_eq!(v, expected);
        for (key, value, _) in KEYS {
            let one = loaded(&format!("{key} = {value}"));
            assert_ne!(one, Limits::default(), "{key} = {value} is not read");
        }
        let numbers: Vec<&str> = spec::numbers()
            .filter(|(_, n)| n.place.limits().is_some())
            .map(|(k, _)| k.name)
            .collect();
        let listed: Vec<&str> = KEYS.iter().map(|(k, _, _)| *k).collect();
        assert_eq!(numbers, listed, "KEYS lists every number a profile gives");
    }

    #[test]
    fn integers_are_numbers() {
        let v = loaded("max_speed = 2\nreserve = 15\ngeofence = { x = [0, 9], y = [-1, 13] }");
        assert_eq!((v.max_speed, v.reserve), (2.0, 15.0));
        assert_eq!(v.geofence.unwrap().y, [-1.0, 13.0]);
    }

    #[test]
    fn each_value_out_of_range_is_refused_on_the_value() {
        for (key, _, bad) in KEYS {
            let (code, span, d) = one_error(&format!("{key} = {bad}"));
            assert_eq!(
                (code, span.as_str()),
                (codes::PROFILE_INVALID, bad),
                "{key}"
            );
            assert!(d.message.contains(&format!("`{key}`")), "{}", d.message);
            assert!(d.help[0].contains(&format!("`{key} = ")), "{:?}", d.help);
        }
    }

    #[test]
    fn non_finite_values_are_refused() {
        for bad in ["inf", "nan", "-inf"] {
            let (code, span, d) = one_error(&format!("drain_per_metre = {bad}"));
            assert_eq!((code, span.as_str()), (codes::PROFILE_INVALID, bad));
            assert!(d.message.contains("finite"), "{}", d.message);
        }
        let (code, span, _) = one_error("geofence = { x = [0.0, inf], y = [0.0, 1.0] }");
        assert_eq!(
            (code, span.as_str()),
            (codes::PROFILE_INVALID, "[0.0, inf]")
        );
    }

    #[test]
    fn the_reserve_is_a_percentage_short_of_full() {
        assert_eq!(loaded("reserve = 99.5").reserve, 99.5);
        for bad in ["100.0", "150.0", "-1.0"] {
            let (_, span, _) = one_error(&format!("reserve = {bad}"));
            assert_eq!(span, bad);
        }
    }

    #[test]
    fn a_fence_must_run_from_min_to_a_greater_max() {
        let (code, span, d) = one_error("geofence = { x = [9.0, 0.0], y = [-1.0, 13.0] }");
        assert_eq!(
            (code, span.as_str()),
            (codes::PROFILE_INVALID, "[9.0, 0.0]")
        );
        assert_eq!(d.suggestions[0].edits[0].replacement, "[0.0, 9.0]");
        let (_, span, d) = one_error("geofence = { x = [0.0, 9.0], y = [2.0, 2.0] }");
        assert_eq!(span, "[2.0, 2.0]");
        assert!(d.suggestions.is_empty() && !d.help.is_empty());
        let found = errors("geofence = { x = [1, 0], y = [1, 0] }");
        assert_eq!(found.len(), 2);
    }

    #[test]
    fn values_of_the_wrong_kind_are_schema_errors() {
        let cases = [
            ("max_speed = \"fast\"", "\"fast\""),
            ("capacity = 100.0", "capacity"),
            (
                "geofence = { x = [0.0, 1.0, 2.0], y = [0.0, 1.0] }",
                "[0.0, 1.0, 2.0]",
            ),
            ("geofence = { x = [0.0, 1.0] }", "{ x = [0.0, 1.0] }"),
            ("geofence = { x = [0.0], y = [0.0, 1.0] }", "[0.0]"),
            ("geofence = { x = [0.0, 1.0], y = \"all\" }", "\"all\""),
            (
                "geofence = { x = [0.0, 1.0], y = [0.0, 1.0], z = [0.0, 1.0] }",
                "z",
            ),
        ];
        for (vehicle, expected) in cases {
            let (code, span, _) = one_error(vehicle);
            assert_eq!(
                (code, span.as_str()),
                (codes::PROFILE_SCHEMA, expected),
                "{vehicle}"
            );
        }
    }

    #[test]
    fn a_take_off_must_end_below_the_ceiling() {
        let (code, span, d) = one_error("max_altitude = 1.0");
        assert_eq!((code, span.as_str()), (codes::PROFILE_INVALID, "1.0"));
        assert!(
            d.message.contains("reaches `max_altitude` (1 m)"),
            "{}",
            d.message
        );
        let (_, span, d) = one_error("takeoff_altitude = 2.7\nradius = 0.5");
        assert_eq!(span, "2.7");
        assert_eq!(d.labels.len(), 1);
        assert_eq!(loaded("max_altitude = 1.01").max_altitude, 1.01);
    }

    #[test]
    fn a_value_out_of_range_is_not_compared_with_others() {
        // The bad radius is replaced by the default, which fits: one error, not two.
        assert_eq!(errors("radius = -5.0\nmax_altitude = 0.9").len(), 1);
    }

    #[test]
    fn the_builtin_profile_spells_out_every_default() {
        assert_eq!(Profile::builtin().vehicle, Limits::default());
        let table: toml::Table = BUILTIN_SOURCE.parse().unwrap();
        let vehicle = table["vehicle"].as_table().expect("a [vehicle] table");
        let mut keys: Vec<&str> = vehicle.keys().map(String::as_str).collect();
        keys.sort();
        let mut expected: Vec<&str> = KEYS.iter().map(|(k, _, _)| *k).collect();
        expected.sort();
        assert_eq!(keys, expected, "every number key, and no fence");
    }
}
