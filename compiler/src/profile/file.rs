//! The profile's TOML form, as serde reads it. Names keep their spans so that the loader can
//! point at the one that is wrong.

use serde::Deserialize;
use std::collections::BTreeMap;
use tml_vehicle::spec;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileFile {
    pub profile: Meta,
    #[serde(default)]
    pub action: Vec<ActionDef>,
    #[serde(default)]
    pub skill: Vec<SkillDef>,
    #[serde(default)]
    pub parameter: Vec<ParameterDef>,
    /// The vehicle's physical limits; the built-in vehicle's when absent.
    #[serde(default)]
    pub vehicle: Option<VehicleDef>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Meta {
    pub name: String,
    #[serde(default)]
    pub description: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActionDef {
    pub name: Spanned<String>,
    #[serde(default)]
    pub aliases: Vec<Spanned<String>>,
    #[serde(default)]
    pub legacy: Vec<LegacyActionDef>,
    #[serde(default)]
    pub doc: String,
    /// What the action does physically (`tml_runtime::behavior`): the vehicles and the
    /// feasibility checks bind it by this, never by its name.
    pub behavior: Spanned<String>,
    /// The behaviour's category when absent; when given, it must be the behaviour's.
    #[serde(default)]
    pub category: Option<Spanned<Category>>,
    /// What the action needs of, or does to, the vehicle's flight; the behaviour's default if absent.
    #[serde(default)]
    pub flight: Option<FlightClass>,
    #[serde(default)]
    pub argument: Vec<ArgumentDef>,
    /// Alternatives of which exactly one must be given, each a set of argument names.
    #[serde(default)]
    pub one_of: Vec<Vec<Spanned<String>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegacyActionDef {
    pub name: Spanned<String>,
    /// Arguments the old action implied, as in FLIP_FRONT = FLIP with direction front.
    #[serde(default)]
    pub set: BTreeMap<String, Spanned<String>>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Category {
    Translation,
    Rotation,
    TakeoffLanding,
    Manipulation,
    Hover,
    Memory,
}

/// An action's relation to flight, for the graph checks (take-off before moving, landing at the end).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FlightClass {
    /// Leaves the ground.
    TakeOff,
    /// Returns to the ground.
    Land,
    /// Needs the vehicle in the air.
    Airborne,
    /// Works on the ground and in the air.
    Any,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArgumentDef {
    pub name: Spanned<String>,
    #[serde(default)]
    pub aliases: Vec<Spanned<String>>,
    #[serde(default)]
    pub legacy: Vec<LegacyArgumentDef>,
    #[serde(rename = "type")]
    pub ty: Spanned<ArgType>,
    #[serde(default)]
    pub values: Vec<String>,
    #[serde(default)]
    pub unit: Option<String>,
    #[serde(default)]
    pub default: Option<Spanned<String>>,
    #[serde(default)]
    pub required: bool,
    #[serde(default)]
    pub label: LabelUse,
    /// The part it plays in the action's behaviour (`tml_runtime::behavior::Role`); none if absent.
    #[serde(default)]
    pub role: Option<Spanned<String>>,
    #[serde(default)]
    pub min: Option<Spanned<f64>>,
    #[serde(default)]
    pub max: Option<Spanned<f64>>,
    #[serde(default)]
    pub doc: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegacyArgumentDef {
    pub name: Spanned<String>,
    /// The old argument's `value` names a memory slot: it becomes `label`.
    #[serde(default)]
    pub value_is_label: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ArgType {
    Number,
    Integer,
    Point,
    Enum,
    Bool,
    Text,
}

/// Whether an argument may name a memory slot instead of giving a value.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LabelUse {
    #[default]
    None,
    Read,
    Write,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkillDef {
    pub name: Spanned<String>,
    #[serde(default)]
    pub aliases: Vec<Spanned<String>>,
    #[serde(default)]
    pub legacy: Vec<Spanned<String>>,
    #[serde(default)]
    pub doc: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterDef {
    pub name: Spanned<String>,
    #[serde(default)]
    pub aliases: Vec<Spanned<String>>,
    #[serde(default)]
    pub legacy: Vec<LegacyParameterDef>,
    #[serde(rename = "type")]
    pub ty: Spanned<ParamType>,
    #[serde(default)]
    pub values: Vec<String>,
    #[serde(default)]
    pub unit: Option<String>,
    #[serde(default)]
    pub min: Option<Spanned<f64>>,
    #[serde(default)]
    pub max: Option<Spanned<f64>>,
    /// The skill whose activity feeds this parameter; none means always available.
    #[serde(default)]
    pub skill: Option<Spanned<String>>,
    /// Who gives the parameter its value.
    #[serde(default)]
    pub source: Option<Spanned<Source>>,
    #[serde(default)]
    pub doc: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegacyParameterDef {
    pub name: Spanned<String>,
    /// Comparisons whose meaning changed with the rename, old to new.
    #[serde(default)]
    pub comparisons: BTreeMap<String, String>,
}

/// Who gives a parameter its value: the vehicle's sensors, or the mission runtime itself.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// The vehicle (its sensors and skills).
    #[default]
    Vehicle,
    /// The runtime: the task that is running (type `task`).
    CurrentTask,
    /// The runtime: at the step an action ends, `success` or `failure` (an enum with both).
    ActionOutcome,
    /// The runtime: at the step an action fails, the reason the vehicle gave (an enum of reasons).
    ActionFailure,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ParamType {
    Number,
    Set,
    Enum,
    Bool,
    Task,
}

/// `[vehicle]`: the keys of `tml_vehicle::spec` a profile may give, every one optional (the
/// table's default when left out). Values keep their spans for range errors.
#[derive(Default)]
pub struct VehicleDef {
    /// The numbers given, by key name.
    pub numbers: BTreeMap<&'static str, Spanned<f64>>,
    pub geofence: Option<GeofenceDef>,
}

impl<'de> Deserialize<'de> for VehicleDef {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(VehicleVisitor)
    }
}

struct VehicleVisitor;

impl<'de> serde::de::Visitor<'de> for VehicleVisitor {
    type Value = VehicleDef;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a table of the vehicle's limits")
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<VehicleDef, A::Error> {
        let mut def = VehicleDef::default();
        while let Some(VehicleKey(key)) = map.next_key()? {
            match key.value {
                spec::Value::Number(_) => {
                    def.numbers.insert(key.name, map.next_value()?);
                }
                spec::Value::Fence => def.geofence = Some(map.next_value()?),
            }
        }
        Ok(def)
    }
}

/// A key a profile may give, or serde's unknown-field error listing them all.
struct VehicleKey(&'static spec::Key);

impl<'de> Deserialize<'de> for VehicleKey {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_identifier(VehicleKeyVisitor)
    }
}

struct VehicleKeyVisitor;

impl serde::de::Visitor<'_> for VehicleKeyVisitor {
    type Value = VehicleKey;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a key of `[vehicle]`")
    }

    fn visit_str<E: serde::de::Error>(self, name: &str) -> Result<VehicleKey, E> {
        spec::profile_key(name)
            .map(VehicleKey)
            .ok_or_else(|| E::unknown_field(name, spec::profile_names()))
    }
}

/// `geofence = { x = [min, max], y = [min, max] }`, in metres.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeofenceDef {
    pub x: Spanned<Pair>,
    pub y: Spanned<Pair>,
}

/// `[min, max]`: exactly two numbers. (With toml, serde's `[f64; 2]` ignores a third.)
pub struct Pair(pub [f64; 2]);

impl<'de> Deserialize<'de> for Pair {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let numbers = Vec::<f64>::deserialize(d)?;
        match numbers[..] {
            [min, max] => Ok(Pair([min, max])),
            _ => Err(serde::de::Error::invalid_length(
                numbers.len(),
                &"two numbers, `[min, max]`",
            )),
        }
    }
}
