//! The vehicle's keys, written once: a profile's `[vehicle]` describes the vehicle the checker
//! plans for, a world's `[vehicle]` and `[battery]` the one the simulator flies, and where both
//! may give a key it must mean the same, take the same values and default alike, or a mission
//! checked with the built-in profile and flown in the default world would meet two vehicles.
//!
//! [`KEYS`] gives each key's name, unit, rule, default and meaning, and the field it fills:
//! in a profile's [`Limits`], in a world's [`VehicleSpec`] or [`BatterySpec`], or both. Which
//! fields a key has says which files may set it ([`Key::files`]) and, in a world, its section
//! ([`Key::section`]), so the two cannot disagree. Both readers take their known keys, rules and
//! defaults from here, and `Limits`, `VehicleSpec` and `BatterySpec` default to it.

use crate::feasibility::{Geofence, Limits};
use crate::world::{BatterySpec, VehicleSpec};
use std::sync::LazyLock;

/// One key of the vehicle.
#[derive(Debug)]
pub struct Key {
    pub name: &'static str,
    /// As the docs write it, in ASCII: `m/s^2`, `%/s`.
    pub unit: &'static str,
    pub doc: &'static str,
    pub value: Value,
}

#[derive(Debug)]
pub enum Value {
    Number(Number),
    /// The profile's `geofence = { x = [min, max], y = [min, max] }`, into [`Limits::geofence`]:
    /// no fence when left out.
    Fence,
}

/// A number key: what it may be, what it is when left out, and the fields it fills.
#[derive(Debug)]
pub struct Number {
    pub rule: Rule,
    pub default: f64,
    pub place: Place,
}

/// The field of a profile's limits a key fills.
pub type LimitsField = fn(&mut Limits) -> &mut f64;

/// The section of a world a key is written in, and the field it fills.
#[derive(Clone, Copy, Debug)]
pub enum WorldField {
    Vehicle(fn(&mut VehicleSpec) -> &mut f64),
    Battery(fn(&mut BatterySpec) -> &mut f64),
}

/// Where a number key may be given.
#[derive(Clone, Copy, Debug)]
pub enum Place {
    Profile(LimitsField),
    World(WorldField),
    Both(LimitsField, WorldField),
}

impl Place {
    pub fn limits(self) -> Option<LimitsField> {
        match self {
            Place::Profile(f) | Place::Both(f, _) => Some(f),
            Place::World(_) => None,
        }
    }

    pub fn world(self) -> Option<WorldField> {
        match self {
            Place::World(f) | Place::Both(_, f) => Some(f),
            Place::Profile(_) => None,
        }
    }
}

/// The files that may give a key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Files {
    Profile,
    World,
    Both,
}

impl Files {
    pub fn profile(self) -> bool {
        matches!(self, Files::Profile | Files::Both)
    }

    pub fn world(self) -> bool {
        matches!(self, Files::World | Files::Both)
    }
}

/// A world's sections of the vehicle; a profile writes every key in its `[vehicle]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    Vehicle,
    Battery,
}

impl Section {
    /// The section's key in a world file.
    pub fn name(self) -> &'static str {
        match self {
            Section::Vehicle => "vehicle",
            Section::Battery => "battery",
        }
    }

    /// As a world file writes its header.
    pub fn header(self) -> &'static str {
        match self {
            Section::Vehicle => "[vehicle]",
            Section::Battery => "[battery]",
        }
    }
}

impl Key {
    pub fn files(&self) -> Files {
        match &self.value {
            Value::Fence
            | Value::Number(Number {
                place: Place::Profile(_),
                ..
            }) => Files::Profile,
            Value::Number(Number {
                place: Place::World(_),
                ..
            }) => Files::World,
            Value::Number(Number {
                place: Place::Both(..),
                ..
            }) => Files::Both,
        }
    }

    /// Its section in a world; `[vehicle]` for a key only a profile gives.
    pub fn section(&self) -> Section {
        match &self.value {
            Value::Number(n) => match n.place.world() {
                Some(WorldField::Battery(_)) => Section::Battery,
                Some(WorldField::Vehicle(_)) | None => Section::Vehicle,
            },
            Value::Fence => Section::Vehicle,
        }
    }

    pub fn number(&self) -> Option<&Number> {
        match &self.value {
            Value::Number(n) => Some(n),
            Value::Fence => None,
        }
    }
}

/// What a number may be; broken, it is the reader's range error, worded by [`Rule::describe`]
/// in every file. Infinities and NaN break every rule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// Above zero.
    Positive,
    /// Zero or above.
    NonNegative,
    /// Zero or above, below this: a percentage that leaves something.
    Under(f64),
    /// Strictly between the two.
    Between(f64, f64),
    /// Above zero, at most this.
    UpTo(f64),
    /// From the first to the second, both included.
    Within(f64, f64),
}

impl Rule {
    pub fn holds(self, n: f64) -> bool {
        n.is_finite()
            && match self {
                Rule::Positive => n > 0.0,
                Rule::NonNegative => n >= 0.0,
                Rule::Under(hi) => 0.0 <= n && n < hi,
                Rule::Between(lo, hi) => lo < n && n < hi,
                Rule::UpTo(hi) => 0.0 < n && n <= hi,
                Rule::Within(lo, hi) => lo <= n && n <= hi,
            }
    }

    /// What a value must be, completing "must be ...".
    pub fn describe(self) -> String {
        match self {
            Rule::Positive => "above 0".to_string(),
            Rule::NonNegative => "0 or above".to_string(),
            Rule::Under(hi) => format!("at least 0 and below {hi}"),
            Rule::Between(lo, hi) => format!("between {lo} and {hi} (exclusive)"),
            Rule::UpTo(hi) => format!("above 0 and at most {hi}"),
            Rule::Within(lo, hi) => format!("from {lo} to {hi}"),
        }
    }
}

/// Every key, in the order a profile lists them (a world's keys keep the same order).
pub static KEYS: [Key; 20] = [
    Key {
        name: "max_speed",
        unit: "m/s",
        doc: "k3: the top horizontal speed",
        value: Value::Number(Number {
            rule: Rule::Positive,
            default: 1.0,
            place: Place::Both(
                |l| &mut l.max_speed,
                WorldField::Vehicle(|v| &mut v.max_speed),
            ),
        }),
    },
    Key {
        name: "max_acceleration",
        unit: "m/s^2",
        doc: "the top acceleration: speeding up and braking take time",
        value: Value::Number(Number {
            rule: Rule::Positive,
            default: 1.0,
            place: Place::Both(
                |l| &mut l.max_acceleration,
                WorldField::Vehicle(|v| &mut v.max_acceleration),
            ),
        }),
    },
    Key {
        name: "max_climb_rate",
        unit: "m/s",
        doc: "the top climbing speed",
        value: Value::Number(Number {
            rule: Rule::Positive,
            default: 0.5,
            place: Place::Both(
                |l| &mut l.climb_rate,
                WorldField::Vehicle(|v| &mut v.max_climb_rate),
            ),
        }),
    },
    Key {
        name: "max_descent_rate",
        unit: "m/s",
        doc: "the top descending speed",
        value: Value::Number(Number {
            rule: Rule::Positive,
            default: 0.5,
            place: Place::Both(
                |l| &mut l.descent_rate,
                WorldField::Vehicle(|v| &mut v.max_descent_rate),
            ),
        }),
    },
    Key {
        name: "max_yaw_rate",
        unit: "deg/s",
        doc: "the top turning rate",
        value: Value::Number(Number {
            rule: Rule::Positive,
            default: 90.0,
            place: Place::World(WorldField::Vehicle(|v| &mut v.max_yaw_rate_deg)),
        }),
    },
    Key {
        name: "radius",
        unit: "m",
        doc: "the vehicle's body: its centre stays this far from anything solid",
        value: Value::Number(Number {
            rule: Rule::Positive,
            default: 0.3,
            place: Place::Both(|l| &mut l.radius, WorldField::Vehicle(|v| &mut v.radius)),
        }),
    },
    Key {
        name: "clearance",
        unit: "m",
        doc: "k2: the free space kept between the body and an obstacle",
        value: Value::Number(Number {
            rule: Rule::NonNegative,
            default: 0.2,
            place: Place::Both(
                |l| &mut l.clearance,
                WorldField::Vehicle(|v| &mut v.clearance),
            ),
        }),
    },
    Key {
        name: "grid_cell",
        unit: "m",
        doc: "the planning grid's cell",
        value: Value::Number(Number {
            rule: Rule::UpTo(10.0),
            default: 0.1,
            place: Place::World(WorldField::Vehicle(|v| &mut v.grid_cell)),
        }),
    },
    Key {
        name: "takeoff_altitude",
        unit: "m",
        doc: "where a take-off ends, above the ground",
        value: Value::Number(Number {
            rule: Rule::Positive,
            default: 0.7,
            place: Place::Both(
                |l| &mut l.takeoff_altitude,
                WorldField::Vehicle(|v| &mut v.takeoff_altitude),
            ),
        }),
    },
    Key {
        name: "takeoff_time",
        unit: "s",
        doc: "how long a take-off takes",
        value: Value::Number(Number {
            rule: Rule::Positive,
            default: 3.0,
            place: Place::World(WorldField::Vehicle(|v| &mut v.takeoff_time)),
        }),
    },
    Key {
        name: "landing_speed",
        unit: "m/s",
        doc: "the speed a landing descends at",
        value: Value::Number(Number {
            rule: Rule::Positive,
            default: 0.5,
            place: Place::World(WorldField::Vehicle(|v| &mut v.landing_speed)),
        }),
    },
    Key {
        name: "initial",
        unit: "%",
        doc: "the charge at the start",
        value: Value::Number(Number {
            rule: Rule::UpTo(100.0),
            default: 100.0,
            place: Place::World(WorldField::Battery(|b| &mut b.initial)),
        }),
    },
    Key {
        name: "drain_per_metre",
        unit: "%/m",
        doc: "k1: battery drained per metre flown, horizontally or vertically",
        value: Value::Number(Number {
            rule: Rule::NonNegative,
            default: 0.05,
            place: Place::Both(
                |l| &mut l.drain_per_metre,
                WorldField::Battery(|b| &mut b.per_metre),
            ),
        }),
    },
    Key {
        name: "drain_per_second",
        unit: "%/s",
        doc: "battery drained per second airborne",
        value: Value::Number(Number {
            rule: Rule::NonNegative,
            default: 0.03,
            place: Place::Both(
                |l| &mut l.drain_per_second,
                WorldField::Battery(|b| &mut b.per_second_airborne),
            ),
        }),
    },
    Key {
        name: "drain_per_skill_second",
        unit: "%/s",
        doc: "battery drained per second for each active skill",
        value: Value::Number(Number {
            rule: Rule::NonNegative,
            default: 0.005,
            place: Place::Both(
                |l| &mut l.drain_per_skill_second,
                WorldField::Battery(|b| &mut b.per_second_per_skill),
            ),
        }),
    },
    Key {
        name: "drain_per_item_second",
        unit: "%/s",
        doc: "battery drained per second for each carried item",
        value: Value::Number(Number {
            rule: Rule::NonNegative,
            default: 0.01,
            place: Place::Both(
                |l| &mut l.drain_per_item_second,
                WorldField::Battery(|b| &mut b.per_second_per_item),
            ),
        }),
    },
    Key {
        name: "reserve",
        unit: "%",
        doc: "the charge that must be left on landing",
        value: Value::Number(Number {
            rule: Rule::Under(100.0),
            default: 10.0,
            place: Place::Profile(|l| &mut l.reserve),
        }),
    },
    Key {
        name: "max_altitude",
        unit: "m",
        doc: "the ceiling above the ground that the body stays below (a world's is its bounds')",
        value: Value::Number(Number {
            rule: Rule::Positive,
            default: 3.0,
            place: Place::Profile(|l| &mut l.max_altitude),
        }),
    },
    Key {
        name: "geofence",
        unit: "m",
        doc: "the horizontal fence the vehicle's centre stays inside (a world's is its bounds)",
        value: Value::Fence,
    },
    Key {
        name: "action_timeout",
        unit: "s",
        doc: "an action not finished by then fails; the checks' latest arrival when none is planned",
        value: Value::Number(Number {
            rule: Rule::Positive,
            default: 120.0,
            place: Place::Both(
                |l| &mut l.action_timeout,
                WorldField::Vehicle(|v| &mut v.action_timeout),
            ),
        }),
    },
];

/// The key named `name` that a profile may give.
pub fn profile_key(name: &str) -> Option<&'static Key> {
    KEYS.iter().find(|k| k.name == name && k.files().profile())
}

/// The names a profile's `[vehicle]` may have, in table order.
pub fn profile_names() -> &'static [&'static str] {
    static NAMES: LazyLock<Vec<&'static str>> = LazyLock::new(|| {
        KEYS.iter()
            .filter(|k| k.files().profile())
            .map(|k| k.name)
            .collect()
    });
    &NAMES
}

/// The names a world's `section` may have, in table order.
pub fn world_names(section: Section) -> Vec<&'static str> {
    KEYS.iter()
        .filter(|k| k.files().world() && k.section() == section)
        .map(|k| k.name)
        .collect()
}

/// The number keys, with their numbers.
pub fn numbers() -> impl Iterator<Item = (&'static Key, &'static Number)> {
    KEYS.iter().filter_map(|k| Some((k, k.number()?)))
}

/// What a field holds before its default is set: a default left unset shows as NaN (tested).
const UNSET: f64 = f64::NAN;

impl Default for Limits {
    /// The table's defaults, a Parrot AR.Drone 2.0 indoors as the default world flies it; no fence.
    fn default() -> Self {
        let mut l = Limits {
            max_speed: UNSET,
            max_acceleration: UNSET,
            climb_rate: UNSET,
            descent_rate: UNSET,
            radius: UNSET,
            clearance: UNSET,
            takeoff_altitude: UNSET,
            drain_per_metre: UNSET,
            drain_per_second: UNSET,
            drain_per_skill_second: UNSET,
            drain_per_item_second: UNSET,
            reserve: UNSET,
            max_altitude: UNSET,
            geofence: None::<Geofence>,
            action_timeout: UNSET,
        };
        for (_, n) in numbers() {
            if let Some(field) = n.place.limits() {
                *field(&mut l) = n.default;
            }
        }
        l
    }
}

impl Default for VehicleSpec {
    /// The table's defaults: an AR.Drone 2.0 indoors, as Aerostack's own simulator modelled it.
    fn default() -> Self {
        let mut v = VehicleSpec {
            max_speed: UNSET,
            max_climb_rate: UNSET,
            max_descent_rate: UNSET,
            max_acceleration: UNSET,
            max_yaw_rate_deg: UNSET,
            takeoff_altitude: UNSET,
            takeoff_time: UNSET,
            landing_speed: UNSET,
            radius: UNSET,
            clearance: UNSET,
            grid_cell: UNSET,
            action_timeout: UNSET,
        };
        for (_, n) in numbers() {
            if let Some(WorldField::Vehicle(field)) = n.place.world() {
                *field(&mut v) = n.default;
            }
        }
        v
    }
}

impl Default for BatterySpec {
    /// The table's defaults: about 2 % a minute hovering with two skills on.
    fn default() -> Self {
        let mut b = BatterySpec {
            initial: UNSET,
            per_second_airborne: UNSET,
            per_metre: UNSET,
            per_second_per_skill: UNSET,
            per_second_per_item: UNSET,
        };
        for (_, n) in numbers() {
            if let Some(WorldField::Battery(field)) = n.place.world() {
                *field(&mut b) = n.default;
            }
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique() {
        for (i, k) in KEYS.iter().enumerate() {
            assert!(
                KEYS[i + 1..].iter().all(|o| o.name != k.name),
                "{} twice",
                k.name
            );
        }
    }

    #[test]
    fn every_default_obeys_its_rule() {
        for (k, n) in numbers() {
            assert!(n.rule.holds(n.default), "{} = {}", k.name, n.default);
        }
    }

    /// Each field is filled by exactly one key: none left at NaN, none filled twice.
    #[test]
    fn every_field_has_one_key() {
        let (mut l, mut v, mut b) = (
            Limits::default(),
            VehicleSpec::default(),
            BatterySpec::default(),
        );
        let shown = format!("{l:?} {v:?} {b:?}");
        assert!(!shown.contains("NaN"), "a field has no default: {shown}");
        for (i, (_, n)) in numbers().enumerate() {
            let mark = 1000.0 + i as f64;
            if let Some(f) = n.place.limits() {
                *f(&mut l) = mark;
            }
            match n.place.world() {
                Some(WorldField::Vehicle(f)) => *f(&mut v) = mark,
                Some(WorldField::Battery(f)) => *f(&mut b) = mark,
                None => {}
            }
        }
        for (i, (k, n)) in numbers().enumerate() {
            let mark = 1000.0 + i as f64;
            if let Some(f) = n.place.limits() {
                assert_eq!(*f(&mut l), mark, "{} shares its profile field", k.name);
            }
            match n.place.world() {
                Some(WorldField::Vehicle(f)) => assert_eq!(*f(&mut v), mark, "{}", k.name),
                Some(WorldField::Battery(f)) => assert_eq!(*f(&mut b), mark, "{}", k.name),
                None => {}
            }
        }
        assert_eq!(l.geofence, None);
    }

    #[test]
    fn the_files_and_sections_are_the_fields() {
        let only_profile = ["reserve", "max_altitude", "geofence"];
        let only_world = [
            "max_yaw_rate",
            "grid_cell",
            "takeoff_time",
            "landing_speed",
            "initial",
        ];
        for k in &KEYS {
            let files = if only_profile.contains(&k.name) {
                Files::Profile
            } else if only_world.contains(&k.name) {
                Files::World
            } else {
                Files::Both
            };
            assert_eq!(k.files(), files, "{}", k.name);
        }
        assert_eq!(
            world_names(Section::Battery),
            [
                "initial",
                "drain_per_metre",
                "drain_per_second",
                "drain_per_skill_second",
                "drain_per_item_second"
            ]
        );
        assert_eq!(profile_names().len(), 15);
        assert_eq!(world_names(Section::Vehicle).len(), 12);
        assert!(profile_key("grid_cell").is_none() && profile_key("geofence").is_some());
    }

    #[test]
    fn rules_refuse_what_is_not_finite_and_say_what_they_want() {
        for rule in [
            Rule::Positive,
            Rule::NonNegative,
            Rule::Under(100.0),
            Rule::UpTo(10.0),
            Rule::Within(0.0, 1.0),
            Rule::Between(0.0, 180.0),
        ] {
            for n in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
                assert!(!rule.holds(n), "{rule:?} holds for {n}");
            }
        }
        assert!(Rule::Under(100.0).holds(0.0) && Rule::Under(100.0).holds(99.5));
        assert!(!Rule::Under(100.0).holds(100.0) && !Rule::Under(100.0).holds(-1.0));
        assert_eq!(Rule::Under(100.0).describe(), "at least 0 and below 100");
    }
}
