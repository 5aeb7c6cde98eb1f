//! The vehicle profile: the vocabulary a mission may use, as data.
//!
//! Actions (with typed arguments, units, defaults and aliases), skills and parameters come from a
//! TOML file; [`Profile::builtin`] is the embedded default that covers every real TML dialect's
//! vocabulary. The checker knows no action by name: all it knows comes from here. The same file
//! gives the vehicle's physical limits ([`Limits`]), which the feasibility checks use.

mod behavior_load;
pub mod describe;
mod file;
mod load;
mod names;
mod vehicle;
mod vehicle_load;

pub use file::{ArgType, Category, FlightClass, LabelUse, ParamType, Source};
pub use load::load;
pub use names::{Found, NameIndex, fold as names_fold};
pub use tml_runtime::behavior::{Behavior, Direction, Role};
pub use vehicle::{Geofence, Limits};

/// The default profile's source, embedded in the compiler.
pub const BUILTIN_SOURCE: &str = include_str!("default.toml");

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ActionId(pub u32);
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SkillId(pub u32);
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ParameterId(pub u32);

#[derive(Debug)]
pub struct Profile {
    pub name: String,
    pub description: String,
    pub actions: Vec<Action>,
    pub skills: Vec<Skill>,
    pub parameters: Vec<Parameter>,
    /// The vehicle's physical limits, for the feasibility checks.
    pub vehicle: Limits,
    pub(crate) action_names: NameIndex,
    pub(crate) skill_names: NameIndex,
    pub(crate) parameter_names: NameIndex,
}

#[derive(Debug)]
pub struct Action {
    pub name: String,
    pub aliases: Vec<String>,
    pub legacy: Vec<LegacyAction>,
    pub doc: String,
    /// What it does physically; the category follows from it.
    pub behavior: Behavior,
    pub category: Category,
    pub flight: FlightClass,
    pub arguments: Vec<Argument>,
    /// Alternatives of which exactly one must be given; each is a set of argument indices.
    pub one_of: Vec<Vec<usize>>,
    pub(crate) argument_names: NameIndex,
}

#[derive(Debug)]
pub struct LegacyAction {
    pub name: String,
    /// Arguments implied by the old name: (argument index, value text).
    pub set: Vec<(usize, String)>,
}

#[derive(Debug)]
pub struct Argument {
    pub name: String,
    pub aliases: Vec<String>,
    pub legacy: Vec<LegacyArgument>,
    pub ty: ArgType,
    pub values: Vec<String>,
    pub unit: Option<String>,
    pub default: Option<String>,
    pub required: bool,
    pub label: LabelUse,
    /// The part it plays in the action's behaviour.
    pub role: Role,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub doc: String,
}

#[derive(Debug)]
pub struct LegacyArgument {
    pub name: String,
    pub value_is_label: bool,
}

#[derive(Debug)]
pub struct Skill {
    pub name: String,
    pub aliases: Vec<String>,
    pub legacy: Vec<String>,
    pub doc: String,
}

#[derive(Debug)]
pub struct Parameter {
    pub name: String,
    pub aliases: Vec<String>,
    pub legacy: Vec<LegacyParameter>,
    pub ty: ParamType,
    pub values: Vec<String>,
    pub unit: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub skill: Option<SkillId>,
    pub source: Source,
    pub doc: String,
}

#[derive(Debug)]
pub struct LegacyParameter {
    pub name: String,
    pub comparisons: Vec<(String, String)>,
}

impl Profile {
    /// The embedded default profile.
    pub fn builtin() -> Profile {
        load(BUILTIN_SOURCE).expect("the embedded default profile is valid (tested)")
    }

    pub fn action(&self, id: ActionId) -> &Action {
        &self.actions[id.0 as usize]
    }

    pub fn skill(&self, id: SkillId) -> &Skill {
        &self.skills[id.0 as usize]
    }

    pub fn parameter(&self, id: ParameterId) -> &Parameter {
        &self.parameters[id.0 as usize]
    }

    pub fn find_action(&self, name: &str) -> Option<Found> {
        self.action_names.find(name)
    }

    pub fn find_skill(&self, name: &str) -> Option<Found> {
        self.skill_names.find(name)
    }

    pub fn find_parameter(&self, name: &str) -> Option<Found> {
        self.parameter_names.find(name)
    }

    pub fn action_spellings(&self) -> impl Iterator<Item = &str> {
        self.action_names.current_spellings()
    }

    pub fn skill_spellings(&self) -> impl Iterator<Item = &str> {
        self.skill_names.current_spellings()
    }

    pub fn parameter_spellings(&self) -> impl Iterator<Item = &str> {
        self.parameter_names.current_spellings()
    }
}

impl Action {
    pub fn find_argument(&self, name: &str) -> Option<Found> {
        self.argument_names.find(name)
    }

    pub fn argument_spellings(&self) -> impl Iterator<Item = &str> {
        self.argument_names.current_spellings()
    }

    /// Whether this action commands the vehicle (and so preempts, or is preempted by, another).
    /// Actions that do not (MEMORIZE_POINT) complete at once in an event's actions.
    pub fn commands_vehicle(&self) -> bool {
        self.behavior.commands_vehicle()
    }

    /// The index of the argument that plays `role`, if any.
    pub fn argument_for(&self, role: Role) -> Option<usize> {
        self.arguments.iter().position(|a| a.role == role)
    }

    /// Whether this action changes the vehicle's position, altitude or heading.
    pub fn displaces(&self) -> bool {
        matches!(
            self.category,
            Category::Translation | Category::Rotation | Category::TakeoffLanding
        )
    }
}
