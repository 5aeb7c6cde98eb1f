//! The decoder: bytes to a program, refusing anything `docs/bytecode.md` does not allow. It never
//! panics and never allocates more than the bytes in hand justify: every record and every list
//! entry takes at least one byte, and a count is checked against the bytes left before anything
//! is reserved for it. It rebuilds what the writer leaves out (parents, sequence transitions,
//! range starts, exit effects) in the canonical layout.

use super::leb;
use super::tags::{ArgKind, ConditionKind, TerminationKind, ValueKind};
use super::write::{DEBUG_LEVEL, EFFECTS, GUARDED, LEAF, REPEATED};
use super::{FLAG_DEBUG, HEADER_LEN, Layout, LoadError, MAGIC, Section, TaskPrefixes, VERSION};
use crate::behavior::{Behavior, Role};
use crate::program::{
    Action, ArgValue, Argument, ArgumentDef, Call, Comparison, Condition, Debug, Effect, Event,
    Location, NONE, Name, Outcome, ParamType, Parameter, Program, Range, Source, State, StateKind,
    Termination, Value, Vocabulary,
};
use crate::verify::Table;

/// Decodes a file. The result is not verified: see [`crate::load`].
pub fn read(bytes: &[u8]) -> Result<Program, LoadError> {
    read_with_layout(bytes).map(|(program, _)| program)
}

pub(crate) fn read_with_layout(bytes: &[u8]) -> Result<(Program, Layout), LoadError> {
    let (flags, sections) = header_and_table(bytes)?;
    let mut reader = Reader {
        program: Program::default(),
        layout: Layout::default(),
    };
    let mut debug_present = false;
    for &(section, offset, len) in &sections {
        let mut c = Cursor {
            bytes: &bytes[offset..offset + len],
            base: offset,
            pos: 0,
            section,
        };
        match section {
            Section::Vocabulary => {
                reader.layout.section(Table::Vocabulary, offset);
                reader.program.vocabulary = vocabulary(&mut c)?;
            }
            Section::Numbers => {
                reader.program.numbers = reader.records(&mut c, Table::Numbers, Cursor::number)?;
            }
            Section::Points => {
                reader.program.points = reader.records(&mut c, Table::Points, |c| {
                    Ok([c.number()?, c.number()?, c.number()?])
                })?;
            }
            Section::Texts => {
                reader.program.texts = reader.records(&mut c, Table::Texts, Cursor::string)?;
            }
            Section::Conditions => {
                reader.program.conditions = reader.records(&mut c, Table::Conditions, condition)?;
            }
            Section::Calls => reader.calls(&mut c)?,
            Section::States => reader.states(&mut c)?,
            Section::Events => reader.events(&mut c)?,
            Section::Labels => {
                reader.layout.section(Table::Labels, offset);
                reader.program.labels = c.varint()?;
                if reader.program.labels == 0 {
                    return Err(
                        c.error_at(offset, "a labels section says 0 (it is left out)".into())
                    );
                }
            }
            Section::Debug => {
                reader.layout.section(Table::Debug, offset);
                let content = inflate(&mut c)?;
                let mut d = Cursor {
                    bytes: &content,
                    base: offset,
                    pos: 0,
                    section,
                };
                let debug = reader.debug(&mut d).map_err(|e| inflated(e, offset))?;
                d.finish().map_err(|e| inflated(e, offset))?;
                reader.program.debug = Some(debug);
                debug_present = true;
            }
        }
        c.finish()?;
    }
    if debug_present != (flags & FLAG_DEBUG != 0) {
        let reason = if debug_present {
            "a debug section is present but header flag 0 says there is none"
        } else {
            "header flag 0 announces a debug section, but there is none"
        };
        return Err(LoadError {
            offset: 6,
            reason: reason.into(),
        });
    }
    Ok((reader.program, reader.layout))
}

/// The debug section's content: its length, then a deflate stream that must be exactly what
/// the writer makes of it (so that a program has one encoding).
fn inflate(c: &mut Cursor<'_>) -> Result<Vec<u8>, LoadError> {
    let at = c.at();
    let len = c.varint()? as usize;
    let bytes = c.bytes;
    let stream = &bytes[c.pos..];
    c.pos = bytes.len();
    // Deflate expands at most 1032-fold; anything claiming more is refused before inflating.
    if len > stream.len().saturating_mul(1032) {
        return Err(c.error_at(
            at,
            format!(
                "{len} bytes of content cannot inflate from {} bytes",
                stream.len()
            ),
        ));
    }
    let content = miniz_oxide::inflate::decompress_to_vec_with_limit(stream, len)
        .map_err(|e| c.error_at(at, format!("the content does not inflate: {:?}", e.status)))?;
    if content.len() != len {
        return Err(c.error_at(
            at,
            format!(
                "the content inflates to {} bytes, not the {len} announced",
                content.len()
            ),
        ));
    }
    if miniz_oxide::deflate::compress_to_vec(&content, DEBUG_LEVEL) != stream {
        return Err(c.error_at(
            at,
            "the content is not compressed as the writer compresses it".into(),
        ));
    }
    Ok(content)
}

/// An error inside the inflated debug content, placed at the section (its bytes are not the
/// file's).
fn inflated(e: LoadError, section: usize) -> LoadError {
    LoadError {
        offset: section,
        reason: format!(
            "{} (at byte {} of the inflated content)",
            e.reason,
            e.offset - section
        ),
    }
}

/// Checks the header and the section table; returns the flags and each section's kind, offset
/// and length.
#[allow(clippy::type_complexity)]
fn header_and_table(bytes: &[u8]) -> Result<(u16, Vec<(Section, usize, usize)>), LoadError> {
    let err = |offset: usize, reason: String| Err(LoadError { offset, reason });
    if bytes.len() < HEADER_LEN {
        return err(
            bytes.len(),
            format!(
                "the file is {} bytes, shorter than the {HEADER_LEN}-byte header",
                bytes.len()
            ),
        );
    }
    let u16_at = |at: usize| u16::from_le_bytes([bytes[at], bytes[at + 1]]);
    let u32_at =
        |at: usize| u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    if bytes[..4] != MAGIC {
        return err(
            0,
            "not a TML program (the magic bytes are not `TMLB`)".into(),
        );
    }
    let version = u16_at(4);
    if version != VERSION {
        return err(
            4,
            format!(
                "format version {version} is not supported (this reader reads version {VERSION})"
            ),
        );
    }
    let flags = u16_at(6);
    if flags & !FLAG_DEBUG != 0 {
        return err(6, format!("unknown header flags {flags:#06x}"));
    }
    let total = u32_at(8) as usize;
    if total != bytes.len() {
        return err(
            8,
            format!(
                "the header says the file is {total} bytes, but it is {}",
                bytes.len()
            ),
        );
    }
    let stored = u32_at(12);
    let actual = crc32fast::hash(&bytes[HEADER_LEN..]);
    if stored != actual {
        return err(
            12,
            format!(
                "checksum mismatch: the header says {stored:#010x}, the content sums to {actual:#010x}"
            ),
        );
    }
    let mut c = Cursor {
        bytes: &bytes[HEADER_LEN..],
        base: HEADER_LEN,
        pos: 0,
        section: Section::Vocabulary,
    };
    let table_error = |at: usize, reason: String| LoadError {
        offset: at,
        reason: format!("in the section table: {reason}"),
    };
    let count = c.count().map_err(|e| table_error(e.offset, e.reason))?;
    let mut entries: Vec<(Section, usize, usize)> = Vec::with_capacity(count);
    for _ in 0..count {
        let at = c.at();
        let kind = c.u8().map_err(|e| table_error(e.offset, e.reason))?;
        let section = Section::try_from(kind).map_err(|e| table_error(at, e.to_string()))?;
        if let Some(&(previous, _, _)) = entries.last()
            && section <= previous
        {
            return Err(table_error(
                at,
                format!(
                    "section {} after section {} (sections are stored once each, in ascending kind order)",
                    section.name(),
                    previous.name()
                ),
            ));
        }
        let len_at = c.at();
        let len = c.varint().map_err(|e| table_error(e.offset, e.reason))? as usize;
        if len == 0 {
            return Err(table_error(
                len_at,
                format!(
                    "section {} is empty (an empty section is left out)",
                    section.name()
                ),
            ));
        }
        entries.push((section, 0, len));
    }
    let mut offset = c.at();
    for entry in &mut entries {
        if entry.2 > bytes.len() - offset {
            return err(
                offset,
                format!(
                    "section {} of {} bytes at {offset} runs past the end of the file ({} bytes)",
                    entry.0.name(),
                    entry.2,
                    bytes.len()
                ),
            );
        }
        entry.1 = offset;
        offset += entry.2;
    }
    if offset != bytes.len() {
        return err(
            offset,
            format!("{} bytes follow the last section", bytes.len() - offset),
        );
    }
    Ok((flags, entries))
}

fn vocabulary(c: &mut Cursor) -> Result<Vocabulary, LoadError> {
    let count = c.count()?;
    let mut actions = Vec::with_capacity(count);
    for _ in 0..count {
        let name = c.name()?;
        let at = c.at();
        let (count, low) = c.count_and_bits(4)?;
        let behavior = Behavior::try_from(low as u8).map_err(|e| c.error_at(at, e.to_string()))?;
        let mut arguments = Vec::with_capacity(count);
        for _ in 0..count {
            let name = c.name()?;
            let at = c.at();
            let (count, low) = c.count_and_bits(5)?;
            let writes_label = low & 1 == 1;
            let role =
                Role::try_from((low >> 1) as u8).map_err(|e| c.error_at(at, e.to_string()))?;
            arguments.push(ArgumentDef {
                name,
                writes_label,
                role,
                values: (0..count).map(|_| c.name()).collect::<Result<_, _>>()?,
            });
        }
        actions.push(Action {
            name,
            behavior,
            arguments,
        });
    }
    let skills = c.names()?;
    let count = c.count()?;
    let mut parameters = Vec::with_capacity(count);
    for _ in 0..count {
        let name = c.name()?;
        let at = c.at();
        let kind = c.u8()?;
        let ty = ParamType::try_from(kind & 7).map_err(|e| c.error_at(at, e.to_string()))?;
        let source = Source::try_from(kind >> 3).map_err(|e| c.error_at(at, e.to_string()))?;
        parameters.push(Parameter {
            name,
            ty,
            source,
            skill: c.option()?,
            values: c.names()?,
        });
    }
    Ok(Vocabulary {
        actions,
        skills,
        parameters,
    })
}

/// The program as it is rebuilt, and where each record came from.
struct Reader {
    program: Program,
    layout: Layout,
}

impl Reader {
    /// The records of one table, up to the end of its section, each placed where it starts.
    fn records<'b, T>(
        &mut self,
        c: &mut Cursor<'b>,
        table: Table,
        mut read: impl FnMut(&mut Cursor<'b>) -> Result<T, LoadError>,
    ) -> Result<Vec<T>, LoadError> {
        self.layout.section(table, c.base);
        let mut out = Vec::new();
        while !c.done() {
            self.layout.record(table, c.at());
            out.push(read(c)?);
        }
        Ok(out)
    }

    fn calls(&mut self, c: &mut Cursor) -> Result<(), LoadError> {
        self.layout.section(Table::Calls, c.base);
        self.layout.section(Table::Arguments, c.base);
        while !c.done() {
            self.layout.record(Table::Calls, c.at());
            let action = c.varint()?;
            let count = c.count()?;
            let start = self.program.arguments.len();
            for _ in 0..count {
                self.layout.record(Table::Arguments, c.at());
                let argument = argument(c)?;
                self.program.arguments.push(argument);
            }
            self.program.calls.push(Call {
                action,
                arguments: Range::new(start, count),
            });
        }
        Ok(())
    }

    /// The states, in preorder: each compound's children follow it, subtree by subtree.
    fn states(&mut self, c: &mut Cursor) -> Result<(), LoadError> {
        for table in [
            Table::States,
            Table::Children,
            Table::Guards,
            Table::Effects,
        ] {
            self.layout.section(table, c.base);
        }
        // The open compounds: (state, children still to read, the last child read).
        let mut open: Vec<(u32, u32, u32)> = Vec::new();
        loop {
            let index = self.program.states.len() as u32;
            let at = c.at();
            let parent = match open.last_mut() {
                Some((parent, left, last)) => {
                    *left -= 1;
                    if *last != NONE {
                        self.program.states[*last as usize].next = index;
                    }
                    *last = index;
                    *parent
                }
                None if index == 0 => NONE,
                None => break,
            };
            if c.done() {
                return Err(
                    c.error("the tree is cut off: a compound has children still to come".into())
                );
            }
            self.layout.record(Table::States, at);
            let state = self.state(c, parent)?;
            let children = match state.kind {
                StateKind::Compound(range) => range.len,
                StateKind::Leaf(_) => 0,
            };
            self.program.states.push(state);
            if children > 0 {
                open.push((index, children, NONE));
            }
            while open.last().is_some_and(|&(_, left, _)| left == 0) {
                open.pop();
            }
        }
        self.layout_children();
        Ok(())
    }

    fn state(&mut self, c: &mut Cursor, parent: u32) -> Result<State, LoadError> {
        let at = c.at();
        let head = c.u8()?;
        if head & !(LEAF | REPEATED | GUARDED | EFFECTS) != 0 {
            return Err(c.error_at(at, format!("unknown state flags {head:#04x}")));
        }
        let kind = if head & LEAF != 0 {
            StateKind::Leaf(c.varint()?)
        } else {
            let count_at = c.at();
            let count = c.varint()?;
            if count as usize > c.left() {
                return Err(c.error_at(
                    count_at,
                    format!(
                        "{count} children cannot follow in the {} bytes left",
                        c.left()
                    ),
                ));
            }
            StateKind::Compound(Range {
                start: 0,
                len: count,
            })
        };
        let mut repeat = 1;
        if head & REPEATED != 0 {
            let repeat_at = c.at();
            repeat = c.varint()?;
            if repeat == 1 {
                return Err(c.error_at(
                    repeat_at,
                    "a repeat of 1 is written by leaving it out".into(),
                ));
            }
        }
        // An empty range starts where its table is at: the layout the compiler emits.
        let guard = if head & GUARDED != 0 {
            self.guard(c, true)?
        } else {
            Range::new(self.program.guards.len(), 0)
        };
        let (entry, exit) = if head & EFFECTS != 0 {
            self.effects(c)?
        } else {
            let at = Range::new(self.program.effects.len(), 0);
            (at, at)
        };
        Ok(State {
            parent,
            kind,
            next: NONE,
            repeat,
            guard,
            entry,
            exit,
        })
    }

    /// A guard's condition list; `present` says it was flagged, so it may not be empty.
    fn guard(&mut self, c: &mut Cursor, present: bool) -> Result<Range, LoadError> {
        let at = c.at();
        let count = c.count()?;
        if present && count == 0 {
            return Err(c.error_at(at, "a guard flagged present is empty".into()));
        }
        let start = self.program.guards.len();
        for _ in 0..count {
            self.layout.record(Table::Guards, c.at());
            let condition = c.varint()?;
            self.program.guards.push(condition);
        }
        Ok(Range::new(start, count))
    }

    /// The entry effects, and the exit effects derived from them.
    fn effects(&mut self, c: &mut Cursor) -> Result<(Range, Range), LoadError> {
        let at = c.at();
        let count = c.count()?;
        if count == 0 {
            return Err(c.error_at(at, "effects flagged present are empty".into()));
        }
        let start = self.program.effects.len();
        let mut offsets = Vec::with_capacity(count);
        for _ in 0..count {
            offsets.push(c.at());
            let code = c.varint_bits(33)?;
            let skill = (code >> 1) as u32;
            self.program.effects.push(if code & 1 == 0 {
                Effect::SkillOn(skill)
            } else {
                Effect::SkillOff(skill)
            });
        }
        for i in (start..start + count).rev() {
            let mirrored = match self.program.effects[i] {
                Effect::SkillOn(s) => Effect::SkillOff(s),
                Effect::SkillOff(s) => Effect::SkillOn(s),
            };
            self.program.effects.push(mirrored);
        }
        for &offset in offsets.iter().chain(offsets.iter().rev()) {
            self.layout.record(Table::Effects, offset);
        }
        Ok((Range::new(start, count), Range::new(start + count, count)))
    }

    /// Child lists in state order, each child placed at its own record.
    fn layout_children(&mut self) {
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); self.program.states.len()];
        for (i, state) in self.program.states.iter().enumerate().skip(1) {
            lists[state.parent as usize].push(i as u32);
        }
        for (i, list) in lists.into_iter().enumerate() {
            if let StateKind::Compound(range) = &mut self.program.states[i].kind {
                *range = Range::new(self.program.children.len(), list.len());
                for &child in &list {
                    let offset = self.layout.offset(Table::States, Some(child as usize));
                    self.layout.record(Table::Children, offset);
                }
                self.program.children.extend(list);
            }
        }
    }

    fn events(&mut self, c: &mut Cursor) -> Result<(), LoadError> {
        self.layout.section(Table::Events, c.base);
        self.layout.section(Table::BodyCalls, c.base);
        while !c.done() {
            self.layout.record(Table::Events, c.at());
            let scope = c.varint()?;
            let at = c.at();
            let head = c.u8()?;
            let (kind, outcome) = (head & 7, head >> 3);
            let kind = TerminationKind::try_from(kind);
            if kind != Ok(TerminationKind::End) && outcome != 0 {
                return Err(c.error_at(at, format!("unknown termination bits {head:#04x}")));
            }
            let termination = match kind.map_err(|e| c.error_at(at, e.to_string()))? {
                TerminationKind::Next => Termination::Next,
                TerminationKind::Continue => Termination::Continue,
                TerminationKind::Repeat => Termination::Repeat(c.option()?),
                TerminationKind::Abort => Termination::Abort(c.option()?),
                TerminationKind::Jump => Termination::Jump(c.varint()?),
                TerminationKind::End => Termination::End(
                    Outcome::try_from(outcome).map_err(|e| c.error_at(at, e.to_string()))?,
                ),
            };
            let guard = self.guard(c, false)?;
            let count = c.count()?;
            let start = self.program.body_calls.len();
            for _ in 0..count {
                self.layout.record(Table::BodyCalls, c.at());
                let call = c.varint()?;
                self.program.body_calls.push(call);
            }
            self.program.events.push(Event {
                scope,
                guard,
                body: Range::new(start, count),
                termination,
            });
        }
        Ok(())
    }

    fn debug(&mut self, c: &mut Cursor) -> Result<Debug, LoadError> {
        let file = c.string()?;
        let mission = c.string()?;
        self.names(c)?;
        let count = c.count()?;
        let mut task_paths: Vec<String> = Vec::with_capacity(count);
        let mut prefixes = TaskPrefixes::default();
        for i in 0..count {
            let at = c.at();
            let prefix = c.option()?;
            let rest = c.string()?;
            let path = match prefix {
                NONE => rest.clone(),
                p if (p as usize) < i => format!("{}/{rest}", task_paths[p as usize]),
                p => {
                    return Err(c.error_at(
                        at,
                        format!("task {i}'s path extends task {p}, not an earlier one"),
                    ));
                }
            };
            if prefixes.split(&path) != (prefix, rest.as_str()) {
                return Err(c.error_at(
                    at,
                    format!("task {i}'s path is not split at its longest earlier prefix"),
                ));
            }
            prefixes.add(&path, i as u32);
            task_paths.push(path);
        }
        let program = &self.program;
        let state_tasks = (0..program.states.len())
            .map(|_| c.option())
            .collect::<Result<_, _>>()?;
        let event_names = (0..program.events.len())
            .map(|_| c.string())
            .collect::<Result<_, _>>()?;
        let labels = (0..program.labels)
            .map(|_| c.string())
            .collect::<Result<_, _>>()?;
        let mut locations = |n: usize| -> Result<Vec<Location>, LoadError> {
            (0..n)
                .map(|_| {
                    Ok(Location {
                        line: c.varint()?,
                        column: c.varint()?,
                    })
                })
                .collect()
        };
        Ok(Debug {
            file,
            mission,
            task_paths,
            state_tasks,
            event_names,
            labels,
            state_locations: locations(program.states.len())?,
            call_locations: locations(program.calls.len())?,
            condition_locations: locations(program.conditions.len())?,
            event_locations: locations(program.events.len())?,
        })
    }

    /// The vocabulary's names, each checked against the hash the program binds.
    fn names(&mut self, c: &mut Cursor) -> Result<(), LoadError> {
        let mut texts = Vec::new();
        for name in self.program.vocabulary.names() {
            let at = c.at();
            let text = c.string()?;
            if Name::hash_of(&text) != name.hash {
                return Err(c.error_at(
                    at,
                    format!(
                        "the name `{text}` does not have the hash {:#010x} the program binds",
                        name.hash
                    ),
                ));
            }
            texts.push(text);
        }
        for (name, text) in self.program.vocabulary.names_mut().zip(texts) {
            name.text = Some(text);
        }
        Ok(())
    }
}

fn condition(c: &mut Cursor) -> Result<Condition, LoadError> {
    let at = c.at();
    let head = c.u8()?;
    let bad = |what: String| {
        Err(LoadError {
            offset: at,
            reason: format!("in section conditions: {what}"),
        })
    };
    let flag = head >> 2 & 1 == 1;
    if head & 3 != 0 && head >> 3 != 0 {
        return bad(format!("unknown condition bits {head:#04x}"));
    }
    let kind = match ConditionKind::try_from(head & 3) {
        Ok(kind) => kind,
        Err(e) => return bad(e.to_string()),
    };
    Ok(match kind {
        ConditionKind::Compare => {
            if head & 0x80 != 0 {
                return bad(format!("unknown condition bits {head:#04x}"));
            }
            let comparison = match Comparison::try_from(head >> 2 & 7) {
                Ok(comparison) => comparison,
                Err(e) => return bad(e.to_string()),
            };
            let parameter = c.varint()?;
            let value_at = c.at();
            let payload = c.varint()?;
            let value = match ValueKind::try_from(head >> 5 & 3) {
                Ok(ValueKind::Number) => Value::Number(payload),
                Ok(ValueKind::Enum) => Value::Enum(payload),
                Ok(ValueKind::Bool) => Value::Bool(boolean(c, value_at, payload)?),
                Err(e) => return bad(e.to_string()),
            };
            Condition::Compare {
                parameter,
                comparison,
                value,
            }
        }
        ConditionKind::Known => Condition::Known {
            label: c.varint()?,
            known: flag,
        },
        ConditionKind::InState => Condition::InState {
            state: c.varint()?,
            negated: flag,
        },
        ConditionKind::Const => Condition::Const(flag),
    })
}

fn argument(c: &mut Cursor) -> Result<Argument, LoadError> {
    let at = c.at();
    let code = c.varint_bits(35)?;
    let index = (code >> 3) as u32;
    let payload_at = c.at();
    let payload = c.varint()?;
    let kind = ArgKind::try_from((code & 7) as u8).map_err(|e| c.error_at(at, e.to_string()))?;
    let value = match kind {
        ArgKind::Number => ArgValue::Number(payload),
        ArgKind::Point => ArgValue::Point(payload),
        ArgKind::Enum => ArgValue::Enum(payload),
        ArgKind::Bool => ArgValue::Bool(boolean(c, payload_at, payload)?),
        ArgKind::Text => ArgValue::Text(payload),
        ArgKind::Label => ArgValue::Label(payload),
    };
    Ok(Argument { index, value })
}

/// A yes/no stored as a varint, read at `at`: 0 or 1.
fn boolean(c: &Cursor, at: usize, payload: u32) -> Result<bool, LoadError> {
    match payload {
        0 | 1 => Ok(payload == 1),
        _ => Err(c.error_at(at, format!("boolean value {payload} is neither 0 nor 1"))),
    }
}

/// A position in one section.
struct Cursor<'a> {
    bytes: &'a [u8],
    /// The section's offset in the file.
    base: usize,
    pos: usize,
    section: Section,
}

impl Cursor<'_> {
    fn at(&self) -> usize {
        self.base + self.pos
    }

    fn left(&self) -> usize {
        self.bytes.len() - self.pos
    }

    fn done(&self) -> bool {
        self.pos == self.bytes.len()
    }

    fn error(&self, reason: String) -> LoadError {
        self.error_at(self.at(), reason)
    }

    fn error_at(&self, offset: usize, reason: String) -> LoadError {
        LoadError {
            offset,
            reason: format!("in section {}: {reason}", self.section.name()),
        }
    }

    fn take(&mut self, n: usize) -> Result<&[u8], LoadError> {
        if self.left() < n {
            return Err(self.error(format!(
                "{n} bytes needed, {} left in the section",
                self.left()
            )));
        }
        let slice = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(slice)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], LoadError> {
        let mut out = [0; N];
        out.copy_from_slice(self.take(N)?);
        Ok(out)
    }

    fn u8(&mut self) -> Result<u8, LoadError> {
        Ok(self.array::<1>()?[0])
    }

    fn f64(&mut self) -> Result<f64, LoadError> {
        self.array().map(|b| f64::from_bits(u64::from_le_bytes(b)))
    }

    /// A number ([`leb::Out::number`]), refused unless it is in its one encoding.
    fn number(&mut self) -> Result<f64, LoadError> {
        let at = self.at();
        let code = self.varint_bits(59)?;
        let x = if code == leb::RAW {
            self.f64()?
        } else {
            leb::from_decimal(code)
                .ok_or_else(|| self.error_at(at, format!("number code {code:#x} is no number")))?
        };
        if leb::decimal(x).map_or(leb::RAW, leb::code) != code {
            return Err(self.error_at(
                at,
                format!("the number {x} is not in its shortest encoding"),
            ));
        }
        Ok(x)
    }

    /// A varint holding a count above its `bits` lowest bits, and those bits.
    fn count_and_bits(&mut self, bits: u32) -> Result<(usize, u64), LoadError> {
        let at = self.at();
        let code = self.varint_bits(32 + bits)?;
        let count = (code >> bits) as usize;
        if count > self.left() {
            return Err(self.error_at(
                at,
                format!(
                    "a count of {count} does not fit in the {} bytes left",
                    self.left()
                ),
            ));
        }
        Ok((count, code & ((1 << bits) - 1)))
    }

    fn varint_bits(&mut self, bits: u32) -> Result<u64, LoadError> {
        match leb::decode(&self.bytes[self.pos..], bits) {
            Ok((value, len)) => {
                self.pos += len;
                Ok(value)
            }
            Err((offset, reason)) => Err(self.error_at(self.at() + offset, reason.into())),
        }
    }

    fn varint(&mut self) -> Result<u32, LoadError> {
        self.varint_bits(32).map(|v| v as u32)
    }

    /// An index or [`NONE`] (stored as 0, an index as itself plus one).
    fn option(&mut self) -> Result<u32, LoadError> {
        let at = self.at();
        match self.varint_bits(33)? {
            0 => Ok(NONE),
            v if v - 1 < u64::from(NONE) => Ok((v - 1) as u32),
            _ => Err(self.error_at(at, "an index is too large".into())),
        }
    }

    /// A count of entries that each take at least a byte, refused unless they fit in what is
    /// left of the section.
    fn count(&mut self) -> Result<usize, LoadError> {
        let at = self.at();
        let count = self.varint()? as usize;
        if count > self.left() {
            return Err(self.error_at(
                at,
                format!(
                    "a count of {count} does not fit in the {} bytes left",
                    self.left()
                ),
            ));
        }
        Ok(count)
    }

    fn name(&mut self) -> Result<Name, LoadError> {
        Ok(Name {
            hash: u32::from_le_bytes(self.array()?),
            text: None,
        })
    }

    fn names(&mut self) -> Result<Vec<Name>, LoadError> {
        let n = self.count()?;
        (0..n).map(|_| self.name()).collect()
    }

    fn string(&mut self) -> Result<String, LoadError> {
        let len = self.count()?;
        let at = self.at();
        let bytes = self.take(len)?;
        match std::str::from_utf8(bytes) {
            Ok(s) => Ok(s.to_owned()),
            Err(e) => {
                Err(self.error_at(at + e.valid_up_to(), "a string is not valid UTF-8".into()))
            }
        }
    }

    fn finish(&self) -> Result<(), LoadError> {
        match self.left() {
            0 => Ok(()),
            n => Err(self.error(format!("{n} bytes are left over at the end of the section"))),
        }
    }
}
