//! The encoder: a program to the bytes `docs/bytecode.md` describes. Deterministic: the same
//! program always gives the same bytes, and every reserved byte is zero.

use super::{FLAG_DEBUG, HEADER_LEN, MAGIC, SECTION_ENTRY_LEN, Section, VERSION};
use crate::program::{
    ArgValue, Condition, Debug, Effect, Location, Program, StateKind, Termination, Value,
    Vocabulary,
};

/// The program's bytes, with the debug section when the program has one.
pub fn write(program: &Program) -> Vec<u8> {
    let mut sections: Vec<(Section, Vec<u8>)> = Vec::with_capacity(Section::ALL.len());
    for section in Section::ALL {
        let mut out = Out::default();
        match section {
            Section::Vocabulary => vocabulary(&mut out, &program.vocabulary),
            Section::Numbers => program.numbers.iter().for_each(|x| out.f64(*x)),
            Section::Points => program.points.iter().flatten().for_each(|x| out.f64(*x)),
            Section::Texts => out.strings(&program.texts),
            Section::States => states(&mut out, program),
            Section::Children => out.u32s(&program.children),
            Section::Conditions => program
                .conditions
                .iter()
                .for_each(|c| condition(&mut out, c)),
            Section::Guards => out.u32s(&program.guards),
            Section::Effects => program.effects.iter().for_each(|e| effect(&mut out, e)),
            Section::Calls => {
                for call in &program.calls {
                    out.u32(call.action);
                    out.u32(call.arguments.start);
                    out.u32(call.arguments.len);
                }
            }
            Section::Arguments => {
                for argument in &program.arguments {
                    out.u32(argument.index);
                    let (kind, payload) = match argument.value {
                        ArgValue::Number(i) => (0, i),
                        ArgValue::Point(i) => (1, i),
                        ArgValue::Enum(i) => (2, i),
                        ArgValue::Bool(b) => (3, u32::from(b)),
                        ArgValue::Text(i) => (4, i),
                        ArgValue::Label(i) => (5, i),
                    };
                    out.tag(kind);
                    out.u32(payload);
                }
            }
            Section::BodyCalls => out.u32s(&program.body_calls),
            Section::Events => events(&mut out, program),
            Section::Labels => out.u32(program.labels),
            Section::Debug => match &program.debug {
                Some(d) => debug(&mut out, d),
                None => continue,
            },
        }
        sections.push((section, out.0));
    }

    let table_len = sections.len() * SECTION_ENTRY_LEN;
    let body_len: usize = sections.iter().map(|(_, bytes)| bytes.len()).sum();
    let total = HEADER_LEN + table_len + body_len;
    let mut file = Out(Vec::with_capacity(total));
    file.0.extend_from_slice(&MAGIC);
    file.u16(VERSION);
    file.u16(if program.debug.is_some() {
        FLAG_DEBUG
    } else {
        0
    });
    file.u16(sections.len() as u16);
    file.u16(0);
    file.u32(total as u32);
    file.u32(0); // the checksum, filled in below
    file.u32(0);
    let mut offset = HEADER_LEN + table_len;
    for (section, bytes) in &sections {
        file.u16(*section as u16);
        file.u16(0);
        file.u32(offset as u32);
        file.u32(bytes.len() as u32);
        offset += bytes.len();
    }
    for (_, bytes) in &sections {
        file.0.extend_from_slice(bytes);
    }
    let crc = crc32fast::hash(&file.0[HEADER_LEN..]);
    file.0[16..20].copy_from_slice(&crc.to_le_bytes());
    file.0
}

fn vocabulary(out: &mut Out, vocabulary: &Vocabulary) {
    out.u32(vocabulary.actions.len() as u32);
    for action in &vocabulary.actions {
        out.string(&action.name);
        out.tag(u8::from(action.commands_vehicle));
        out.u32(action.arguments.len() as u32);
        for argument in &action.arguments {
            out.string(&argument.name);
            out.tag(u8::from(argument.writes_label));
            out.strings(&argument.values);
        }
    }
    out.strings(&vocabulary.skills);
    out.u32(vocabulary.parameters.len() as u32);
    for parameter in &vocabulary.parameters {
        out.string(&parameter.name);
        out.0
            .extend_from_slice(&[parameter.ty as u8, parameter.source as u8, 0, 0]);
        out.u32(parameter.skill);
        out.strings(&parameter.values);
    }
}

fn states(out: &mut Out, program: &Program) {
    for state in &program.states {
        out.u32(state.parent);
        let (kind, a, b) = match state.kind {
            StateKind::Compound(children) => (0, children.start, children.len),
            StateKind::Leaf(call) => (1, call, 0),
        };
        out.tag(kind);
        out.u32(a);
        out.u32(b);
        out.u32(state.next);
        out.u32(state.repeat);
        for range in [state.guard, state.entry, state.exit] {
            out.u32(range.start);
            out.u32(range.len);
        }
        out.u32(state.task);
    }
}

fn condition(out: &mut Out, condition: &Condition) {
    let (kind, comparison, value_kind, flag, a, b) = match *condition {
        Condition::Compare {
            parameter,
            comparison,
            value,
        } => {
            let (value_kind, b) = match value {
                Value::Number(i) => (0, i),
                Value::Enum(i) => (1, i),
                Value::Bool(v) => (2, u32::from(v)),
            };
            (0, comparison as u8, value_kind, 0, parameter, b)
        }
        Condition::Known { label, known } => (1, 0, 0, u8::from(known), label, 0),
        Condition::InState { state, negated } => (2, 0, 0, u8::from(negated), state, 0),
        Condition::Const(v) => (3, 0, 0, u8::from(v), 0, 0),
    };
    out.0
        .extend_from_slice(&[kind, comparison, value_kind, flag]);
    out.u32(a);
    out.u32(b);
}

fn effect(out: &mut Out, effect: &Effect) {
    let (kind, skill) = match *effect {
        Effect::SkillOn(s) => (0, s),
        Effect::SkillOff(s) => (1, s),
    };
    out.tag(kind);
    out.u32(skill);
}

fn events(out: &mut Out, program: &Program) {
    for event in &program.events {
        out.u32(event.scope);
        for range in [event.guard, event.body] {
            out.u32(range.start);
            out.u32(range.len);
        }
        let (kind, outcome, target) = match event.termination {
            Termination::Next => (0, 0, 0),
            Termination::Continue => (1, 0, 0),
            Termination::Repeat(s) => (2, 0, s),
            Termination::Abort(s) => (3, 0, s),
            Termination::Jump(s) => (4, 0, s),
            Termination::End(o) => (5, o as u8, 0),
        };
        out.0.extend_from_slice(&[kind, outcome, 0, 0]);
        out.u32(target);
    }
}

fn debug(out: &mut Out, debug: &Debug) {
    out.string(&debug.file);
    out.string(&debug.mission);
    out.strings(&debug.task_paths);
    out.strings(&debug.event_names);
    out.strings(&debug.labels);
    for locations in [
        &debug.state_locations,
        &debug.call_locations,
        &debug.condition_locations,
        &debug.event_locations,
    ] {
        out.u32(locations.len() as u32);
        for &Location { line, column } in locations {
            out.u32(line);
            out.u32(column);
        }
    }
}

#[derive(Default)]
struct Out(Vec<u8>);

impl Out {
    fn u16(&mut self, v: u16) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_bits().to_le_bytes());
    }

    fn u32s(&mut self, vs: &[u32]) {
        vs.iter().for_each(|v| self.u32(*v));
    }

    /// A one-byte tag followed by three reserved zero bytes.
    fn tag(&mut self, v: u8) {
        self.0.extend_from_slice(&[v, 0, 0, 0]);
    }

    fn string(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.0.extend_from_slice(s.as_bytes());
    }

    fn strings(&mut self, list: &[String]) {
        self.u32(list.len() as u32);
        list.iter().for_each(|s| self.string(s));
    }
}
