//! The program's vocabulary and constant pools, filled as the emitter meets each use.
//!
//! A program names only what its mission uses, so that a vehicle binds (and a reader sees) no
//! more than that, and its indices count in first-use order: the order in which the emitter
//! walks the machine, which depends on the module alone. An action keeps all its arguments, in
//! the profile's order, so an argument's index is the profile's. Lookups go through tables
//! indexed by the profile's ids, or through hash maps that are only ever queried, never
//! iterated, so the output never depends on hashing.

use crate::mission::ArgValue;
use crate::profile::{self, ActionId, LabelUse, ParameterId, Profile, SkillId};
use rustc_hash::FxHashMap;
use tml_runtime::program::{self as rt, NONE};

pub(super) struct Pools<'p> {
    profile: &'p Profile,
    actions: Vec<u32>,
    skills: Vec<u32>,
    parameters: Vec<u32>,
    numbers: FxHashMap<u64, u32>,
    points: FxHashMap<[u64; 3], u32>,
    texts: FxHashMap<String, u32>,
}

impl<'p> Pools<'p> {
    pub(super) fn new(profile: &'p Profile) -> Self {
        Pools {
            profile,
            actions: vec![NONE; profile.actions.len()],
            skills: vec![NONE; profile.skills.len()],
            parameters: vec![NONE; profile.parameters.len()],
            numbers: FxHashMap::default(),
            points: FxHashMap::default(),
            texts: FxHashMap::default(),
        }
    }

    pub(super) fn action(&mut self, program: &mut rt::Program, id: ActionId) -> u32 {
        let slot = &mut self.actions[id.0 as usize];
        if *slot == NONE {
            let def = self.profile.action(id);
            *slot = program.vocabulary.actions.len() as u32;
            program.vocabulary.actions.push(rt::Action {
                name: rt::Name::new(&def.name),
                behavior: def.behavior,
                arguments: def
                    .arguments
                    .iter()
                    .map(|a| rt::ArgumentDef {
                        name: rt::Name::new(&a.name),
                        writes_label: a.label == LabelUse::Write,
                        role: a.role,
                        values: names(&a.values),
                    })
                    .collect(),
            });
        }
        *slot
    }

    pub(super) fn skill(&mut self, program: &mut rt::Program, id: SkillId) -> u32 {
        let slot = &mut self.skills[id.0 as usize];
        if *slot == NONE {
            *slot = program.vocabulary.skills.len() as u32;
            program
                .vocabulary
                .skills
                .push(rt::Name::new(&self.profile.skill(id).name));
        }
        *slot
    }

    /// The parameter, and the skill that feeds it (which a program then names even when no task
    /// switches it on: the parameter then never has a value, as in the interpreter).
    pub(super) fn parameter(&mut self, program: &mut rt::Program, id: ParameterId) -> u32 {
        if self.parameters[id.0 as usize] == NONE {
            let def = self.profile.parameter(id);
            let skill = def.skill.map_or(NONE, |s| self.skill(program, s));
            self.parameters[id.0 as usize] = program.vocabulary.parameters.len() as u32;
            program.vocabulary.parameters.push(rt::Parameter {
                name: rt::Name::new(&def.name),
                ty: param_type(def.ty),
                source: source(def.source),
                skill,
                values: names(&def.values),
            });
        }
        self.parameters[id.0 as usize]
    }

    /// A number constant, one per bit pattern (so `0` and `-0` stay apart).
    pub(super) fn number(&mut self, program: &mut rt::Program, x: f64) -> u32 {
        *self.numbers.entry(x.to_bits()).or_insert_with(|| {
            program.numbers.push(x);
            program.numbers.len() as u32 - 1
        })
    }

    pub(super) fn point(&mut self, program: &mut rt::Program, p: [f64; 3]) -> u32 {
        *self.points.entry(p.map(f64::to_bits)).or_insert_with(|| {
            program.points.push(p);
            program.points.len() as u32 - 1
        })
    }

    pub(super) fn text(&mut self, program: &mut rt::Program, t: &str) -> u32 {
        if let Some(&i) = self.texts.get(t) {
            return i;
        }
        let i = program.texts.len() as u32;
        program.texts.push(t.to_string());
        self.texts.insert(t.to_string(), i);
        i
    }

    pub(super) fn argument(&mut self, program: &mut rt::Program, value: &ArgValue) -> rt::ArgValue {
        match value {
            ArgValue::Number(x) => rt::ArgValue::Number(self.number(program, *x)),
            ArgValue::Point(p) => rt::ArgValue::Point(self.point(program, *p)),
            ArgValue::Enum(i) => rt::ArgValue::Enum(*i as u32),
            ArgValue::Bool(b) => rt::ArgValue::Bool(*b),
            ArgValue::Text(t) => rt::ArgValue::Text(self.text(program, t)),
            ArgValue::Label(l) => rt::ArgValue::Label(l.0),
        }
    }
}

fn names(words: &[String]) -> Vec<rt::Name> {
    words.iter().map(|w| rt::Name::new(w)).collect()
}

fn param_type(ty: profile::ParamType) -> rt::ParamType {
    match ty {
        profile::ParamType::Number => rt::ParamType::Number,
        profile::ParamType::Set => rt::ParamType::Set,
        profile::ParamType::Enum => rt::ParamType::Enum,
        profile::ParamType::Bool => rt::ParamType::Bool,
        profile::ParamType::Task => rt::ParamType::Task,
    }
}

fn source(source: profile::Source) -> rt::Source {
    match source {
        profile::Source::Vehicle => rt::Source::Vehicle,
        profile::Source::CurrentTask => rt::Source::CurrentTask,
        profile::Source::ActionOutcome => rt::Source::ActionOutcome,
        profile::Source::ActionFailure => rt::Source::ActionFailure,
    }
}
