//! The world file's `[[fault]]` sections: what goes wrong, and when. Each kind has its own
//! keys; an `obstacle` fault is an obstacle that appears, so it joins the obstacles.

use super::draft::{Draft, Placed};
use super::model::{Fault, FaultKind};
use super::range::{self, Rule};
use super::read::{Report, Section};
use super::things::{OBSTACLE_KEYS, obstacle};
use nalgebra::Vector2;

pub(super) const KINDS: [&str; 7] = [
    "action_failure",
    "battery_drop",
    "battery_drain",
    "wind_gust",
    "localization_loss",
    "marker_dropout",
    "obstacle",
];

/// `ACTION_FAILURE`'s words: what a failed action reports.
pub(super) const REASONS: [&str; 2] = ["general", "timeout"];

fn keys(kind: &str) -> &'static [&'static str] {
    match kind {
        "action_failure" => &["at", "kind", "action", "reason"],
        "battery_drop" => &["at", "kind", "percent"],
        "battery_drain" => &["at", "kind", "factor"],
        "wind_gust" => &["at", "kind", "velocity", "duration"],
        "localization_loss" => &["at", "kind", "drift", "duration"],
        "marker_dropout" => &["at", "kind", "id", "duration"],
        _ => &["at", "kind", "name", "center", "size", "radius", "height"],
    }
}

pub(super) fn read_all(report: &mut Report, root: &Section, draft: &mut Draft) {
    for s in root.tables_unchecked(report, "fault", "[[fault]]") {
        // The kind says which keys the section may have.
        let Some(kind) = s.peek_word("kind", &KINDS) else {
            s.check_keys(report, &all_keys());
            read_kind_only(report, &s);
            continue;
        };
        let mut s = s;
        s.name = title(kind);
        s.check_keys(report, keys(kind));
        let at = range::required(&s, report, "at", Rule::NonNegative, "8.0");
        if kind == "obstacle" {
            let appears = at.as_ref().map(|a| a.value);
            if let (Some(_), Some(o)) = (&at, obstacle(report, &s, appears)) {
                draft.obstacles.push(o);
            }
            continue;
        }
        let fault = self::kind(report, &s, kind);
        if let (Some(at), Some(kind)) = (at, fault) {
            draft.faults.push(Placed {
                value: Fault { at: at.value, kind },
                name: s.span_of("id"),
                at: at.span,
            });
        }
    }
}

/// A fault whose kind is missing or misspelt: report that, and the time if it is broken.
fn read_kind_only(report: &mut Report, s: &Section) {
    if !s.has("kind") {
        s.missing(report, "kind", "\"battery_drop\"");
    }
    s.word(report, "kind", &KINDS);
    range::required(s, report, "at", Rule::NonNegative, "8.0");
}

/// How messages name a fault of `kind`.
fn title(kind: &str) -> &'static str {
    match kind {
        "action_failure" => "an `action_failure` fault",
        "battery_drop" => "a `battery_drop` fault",
        "battery_drain" => "a `battery_drain` fault",
        "wind_gust" => "a `wind_gust` fault",
        "localization_loss" => "a `localization_loss` fault",
        "marker_dropout" => "a `marker_dropout` fault",
        _ => "an `obstacle` fault",
    }
}

fn all_keys() -> Vec<&'static str> {
    let mut all: Vec<&str> = KINDS.iter().flat_map(|k| keys(k).iter().copied()).collect();
    all.extend(OBSTACLE_KEYS);
    all.sort_unstable();
    all.dedup();
    all
}

fn kind(report: &mut Report, s: &Section, kind: &str) -> Option<FaultKind> {
    let p = Rule::Positive;
    Some(match kind {
        "action_failure" => {
            let action = s.string(report, "action").map(|a| a.value);
            let reason = match s.has("reason") {
                true => s.word(report, "reason", &REASONS)?.value,
                false => "general",
            };
            FaultKind::ActionFailure {
                action,
                reason: reason.to_string(),
            }
        }
        "battery_drop" => FaultKind::BatteryDrop {
            percent: range::required(s, report, "percent", Rule::UpTo(100.0), "85.0")?.value,
        },
        "battery_drain" => FaultKind::BatteryDrain {
            factor: range::required(s, report, "factor", Rule::NonNegative, "3.0")?.value,
        },
        "wind_gust" => {
            let velocity = s.required_coords(report, "velocity", 2..=2, "[0.5, 0.0]");
            let duration = range::required(s, report, "duration", p, "2.0");
            let v = velocity?.value;
            FaultKind::WindGust {
                velocity: Vector2::new(v[0], v[1]),
                duration: duration?.value,
            }
        }
        "localization_loss" => {
            let drift = s.required_coords(report, "drift", 2..=2, "[0.1, 0.0]");
            let duration = range::required(s, report, "duration", p, "5.0");
            let d = drift?.value;
            FaultKind::LocalizationLoss {
                drift: Vector2::new(d[0], d[1]),
                duration: duration?.value,
            }
        }
        _ => {
            let id = s.id(report, "id").map(|i| i.value);
            let duration = range::required(s, report, "duration", p, "5.0")?.value;
            if s.has("id") && id.is_none() {
                return None;
            }
            FaultKind::MarkerDropout { id, duration }
        }
    })
}
