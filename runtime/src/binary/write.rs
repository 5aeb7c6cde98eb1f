//! The encoder: a program to the bytes `docs/bytecode.md` describes. Deterministic: the same
//! program always gives the same bytes.
//!
//! What the reader can derive is not written: parents, sequence transitions, range starts and
//! exit effects (the reverse of the entry effects). So `read(write(p)) == p` holds for a program
//! in the canonical layout the compiler emits (tables filled in state order, then event order),
//! and `write(read(bytes)) == bytes` for every file the reader accepts.

use super::leb::Out;
use super::tags::{ArgKind, ConditionKind, TerminationKind, ValueKind};
use super::{FLAG_DEBUG, HEADER_LEN, MAGIC, Section, VERSION};
use crate::program::{
    ArgValue, Condition, Debug, Effect, Location, Name, Program, StateKind, Termination, Value,
    Vocabulary,
};

/// The program's bytes, with the debug section when the program has one.
pub fn write(program: &Program) -> Vec<u8> {
    let mut sections: Vec<(Section, Vec<u8>)> = Vec::with_capacity(Section::ALL.len());
    for section in Section::ALL {
        let mut out = Out::default();
        match section {
            Section::Vocabulary => vocabulary(&mut out, &program.vocabulary),
            Section::Numbers => program.numbers.iter().for_each(|x| out.number(*x)),
            Section::Points => program.points.iter().flatten().for_each(|x| out.number(*x)),
            Section::Texts => program.texts.iter().for_each(|t| out.string(t)),
            Section::Conditions => program
                .conditions
                .iter()
                .for_each(|c| condition(&mut out, c)),
            Section::Calls => calls(&mut out, program),
            Section::States => states(&mut out, program),
            Section::Events => events(&mut out, program),
            Section::Labels if program.labels > 0 => out.varint(program.labels),
            Section::Labels => {}
            Section::Debug => {
                if let Some(d) = &program.debug {
                    debug(&mut out, program, d);
                }
            }
        }
        if !out.0.is_empty() {
            sections.push((section, out.0));
        }
    }

    let mut table = Out::default();
    table.varint(sections.len() as u32);
    for (section, bytes) in &sections {
        table.0.push(*section as u8);
        table.varint(bytes.len() as u32);
    }
    let body_len: usize = sections.iter().map(|(_, bytes)| bytes.len()).sum();
    let total = HEADER_LEN + table.0.len() + body_len;
    let mut file = Out(Vec::with_capacity(total));
    file.0.extend_from_slice(&MAGIC);
    file.u16(VERSION);
    file.u16(if program.debug.is_some() {
        FLAG_DEBUG
    } else {
        0
    });
    file.u32(total as u32);
    file.u32(0); // the checksum, filled in below
    file.0.extend_from_slice(&table.0);
    for (_, bytes) in &sections {
        file.0.extend_from_slice(bytes);
    }
    let crc = crc32fast::hash(&file.0[HEADER_LEN..]);
    file.0[12..16].copy_from_slice(&crc.to_le_bytes());
    file.0
}

fn vocabulary(out: &mut Out, vocabulary: &Vocabulary) {
    if vocabulary.actions.is_empty()
        && vocabulary.skills.is_empty()
        && vocabulary.parameters.is_empty()
    {
        return;
    }
    out.varint(vocabulary.actions.len() as u32);
    for action in &vocabulary.actions {
        out.u32(action.name.hash);
        out.varint64((action.arguments.len() as u64) << 4 | action.behavior as u64);
        for argument in &action.arguments {
            out.u32(argument.name.hash);
            out.varint64(
                (argument.values.len() as u64) << 5
                    | (argument.role as u64) << 1
                    | u64::from(argument.writes_label),
            );
            argument.values.iter().for_each(|n| out.u32(n.hash));
        }
    }
    hashes(out, &vocabulary.skills);
    out.varint(vocabulary.parameters.len() as u32);
    for parameter in &vocabulary.parameters {
        out.u32(parameter.name.hash);
        out.0
            .push(parameter.ty as u8 | (parameter.source as u8) << 3);
        out.option(parameter.skill);
        hashes(out, &parameter.values);
    }
}

fn hashes(out: &mut Out, names: &[Name]) {
    out.varint(names.len() as u32);
    names.iter().for_each(|n| out.u32(n.hash));
}

fn condition(out: &mut Out, condition: &Condition) {
    match *condition {
        Condition::Compare {
            parameter,
            comparison,
            value,
        } => {
            let payload = match value {
                Value::Number(i) | Value::Enum(i) => i,
                Value::Bool(v) => u32::from(v),
            };
            out.0.push(
                ConditionKind::Compare as u8
                    | (comparison as u8) << 2
                    | (ValueKind::of(&value) as u8) << 5,
            );
            out.varint(parameter);
            out.varint(payload);
        }
        Condition::Known { label, known } => {
            out.0
                .push(ConditionKind::Known as u8 | u8::from(known) << 2);
            out.varint(label);
        }
        Condition::InState { state, negated } => {
            out.0
                .push(ConditionKind::InState as u8 | u8::from(negated) << 2);
            out.varint(state);
        }
        Condition::Const(v) => out.0.push(ConditionKind::Const as u8 | u8::from(v) << 2),
    }
}

fn calls(out: &mut Out, program: &Program) {
    for call in &program.calls {
        out.varint(call.action);
        let arguments = program
            .arguments
            .get(call.arguments.indices())
            .unwrap_or(&[]);
        out.varint(arguments.len() as u32);
        for argument in arguments {
            let payload = match argument.value {
                ArgValue::Number(i)
                | ArgValue::Point(i)
                | ArgValue::Enum(i)
                | ArgValue::Text(i)
                | ArgValue::Label(i) => i,
                ArgValue::Bool(b) => u32::from(b),
            };
            let kind = ArgKind::of(&argument.value) as u64;
            out.varint64(u64::from(argument.index) << 3 | kind);
            out.varint(payload);
        }
    }
}

/// State flags: what follows the head byte.
pub(super) const LEAF: u8 = 1;
pub(super) const REPEATED: u8 = 2;
pub(super) const GUARDED: u8 = 4;
pub(super) const EFFECTS: u8 = 8;

fn states(out: &mut Out, program: &Program) {
    for state in &program.states {
        let guard = program.guards.get(state.guard.indices()).unwrap_or(&[]);
        let entry = program.effects.get(state.entry.indices()).unwrap_or(&[]);
        let mut head = 0;
        if matches!(state.kind, StateKind::Leaf(_)) {
            head |= LEAF;
        }
        if state.repeat != 1 {
            head |= REPEATED;
        }
        if !guard.is_empty() {
            head |= GUARDED;
        }
        if !entry.is_empty() {
            head |= EFFECTS;
        }
        out.0.push(head);
        match state.kind {
            StateKind::Compound(children) => out.varint(children.len),
            StateKind::Leaf(call) => out.varint(call),
        }
        if state.repeat != 1 {
            out.varint(state.repeat);
        }
        if !guard.is_empty() {
            out.list(guard);
        }
        if !entry.is_empty() {
            out.varint(entry.len() as u32);
            for effect in entry {
                let (skill, off) = match *effect {
                    Effect::SkillOn(s) => (s, 0),
                    Effect::SkillOff(s) => (s, 1),
                };
                out.varint64(u64::from(skill) << 1 | off);
            }
        }
    }
}

fn events(out: &mut Out, program: &Program) {
    for event in &program.events {
        out.varint(event.scope);
        let (outcome, target) = match event.termination {
            Termination::Next | Termination::Continue => (0, None),
            Termination::Repeat(s) | Termination::Abort(s) => (0, Some(s.wrapping_add(1))),
            Termination::Jump(s) => (0, Some(s)),
            Termination::End(o) => (o as u8, None),
        };
        out.0
            .push(TerminationKind::of(&event.termination) as u8 | outcome << 3);
        if let Some(target) = target {
            out.varint(target);
        }
        out.list(program.guards.get(event.guard.indices()).unwrap_or(&[]));
        out.list(program.body_calls.get(event.body.indices()).unwrap_or(&[]));
    }
}

/// The deflate level of the debug section: part of the format, since the reader accepts only
/// the stream this level makes (one encoding per program).
pub(super) const DEBUG_LEVEL: u8 = 1;

/// The debug section: its content's length, then the content compressed (raw deflate).
fn debug(out: &mut Out, program: &Program, debug: &Debug) {
    let mut content = Out::default();
    debug_content(&mut content, program, debug);
    out.varint(content.0.len() as u32);
    out.0
        .extend_from_slice(&miniz_oxide::deflate::compress_to_vec(
            &content.0,
            DEBUG_LEVEL,
        ));
}

fn debug_content(out: &mut Out, program: &Program, debug: &Debug) {
    out.string(&debug.file);
    out.string(&debug.mission);
    for name in program.vocabulary.names() {
        out.string(name.text.as_deref().unwrap_or(""));
    }
    out.varint(debug.task_paths.len() as u32);
    let mut prefixes = super::TaskPrefixes::default();
    for (i, path) in debug.task_paths.iter().enumerate() {
        let (prefix, rest) = prefixes.split(path);
        out.option(prefix);
        out.string(rest);
        prefixes.add(path, i as u32);
    }
    for task in &debug.state_tasks {
        out.option(*task);
    }
    debug.event_names.iter().for_each(|n| out.string(n));
    debug.labels.iter().for_each(|n| out.string(n));
    for locations in [
        &debug.state_locations,
        &debug.call_locations,
        &debug.condition_locations,
        &debug.event_locations,
    ] {
        for &Location { line, column } in locations {
            out.varint(line);
            out.varint(column);
        }
    }
}
