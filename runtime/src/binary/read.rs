//! The decoder: bytes to a program, refusing anything `docs/bytecode.md` does not allow. It never
//! panics and never allocates more than the bytes in hand justify: a count is checked against
//! the bytes that must hold its records before anything is reserved for them.

use super::{
    FLAG_DEBUG, HEADER_LEN, Layout, LoadError, MAGIC, SECTION_ENTRY_LEN, Section, VERSION,
};
use crate::program::{
    Action, ArgValue, Argument, ArgumentDef, Call, Comparison, Condition, Debug, Effect, Event,
    Location, Outcome, ParamType, Parameter, Program, Range, Source, State, StateKind, Termination,
    Value, Vocabulary,
};

/// Decodes a file. The result is not verified: see [`crate::load`].
pub fn read(bytes: &[u8]) -> Result<Program, LoadError> {
    read_with_layout(bytes).map(|(program, _)| program)
}

pub(crate) fn read_with_layout(bytes: &[u8]) -> Result<(Program, Layout), LoadError> {
    let sections = header_and_table(bytes)?;
    let mut layout = Layout::default();
    let mut program = Program::default();
    for &(section, offset, len) in &sections {
        layout.set(section, offset);
        let mut c = Cursor {
            bytes: &bytes[offset..offset + len],
            base: offset,
            pos: 0,
            section,
        };
        if let Some(record) = section.record_len()
            && len % record != 0
        {
            return Err(c.error(format!(
                "the section's length {len} is not a multiple of its {record}-byte record"
            )));
        }
        let n = section.record_len().map_or(0, |record| len / record);
        match section {
            Section::Vocabulary => program.vocabulary = vocabulary(&mut c)?,
            Section::Numbers => program.numbers = c.records(n, Cursor::f64)?,
            Section::Points => {
                program.points = c.records(n, |c| Ok([c.f64()?, c.f64()?, c.f64()?]))?
            }
            Section::Texts => program.texts = c.strings()?,
            Section::States => program.states = c.records(n, state)?,
            Section::Children => program.children = c.records(n, Cursor::u32)?,
            Section::Conditions => program.conditions = c.records(n, condition)?,
            Section::Guards => program.guards = c.records(n, Cursor::u32)?,
            Section::Effects => program.effects = c.records(n, effect)?,
            Section::Calls => {
                program.calls = c.records(n, |c| {
                    Ok(Call {
                        action: c.u32()?,
                        arguments: c.range()?,
                    })
                })?
            }
            Section::Arguments => program.arguments = c.records(n, argument)?,
            Section::BodyCalls => program.body_calls = c.records(n, Cursor::u32)?,
            Section::Events => program.events = c.records(n, event)?,
            Section::Labels => {
                if len != 4 {
                    return Err(c.error(format!("the section is {len} bytes, not 4")));
                }
                program.labels = c.u32()?;
            }
            Section::Debug => program.debug = Some(debug(&mut c)?),
        }
        c.finish()?;
    }
    Ok((program, layout))
}

/// Checks the header and the section table; returns each section's kind, offset and length.
fn header_and_table(bytes: &[u8]) -> Result<Vec<(Section, usize, usize)>, LoadError> {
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
    let count = usize::from(u16_at(8));
    if u16_at(10) != 0 {
        return err(10, "reserved header bytes 10..12 are not zero".into());
    }
    let total = u32_at(12) as usize;
    if total != bytes.len() {
        return err(
            12,
            format!(
                "the header says the file is {total} bytes, but it is {}",
                bytes.len()
            ),
        );
    }
    let stored = u32_at(16);
    let actual = crc32fast::hash(&bytes[HEADER_LEN..]);
    if stored != actual {
        return err(
            16,
            format!(
                "checksum mismatch: the header says {stored:#010x}, the content sums to {actual:#010x}"
            ),
        );
    }
    if u32_at(20) != 0 {
        return err(20, "reserved header bytes 20..24 are not zero".into());
    }
    let table_end = HEADER_LEN + count * SECTION_ENTRY_LEN;
    if table_end > bytes.len() {
        return err(
            8,
            format!(
                "a section table of {count} entries does not fit in {} bytes",
                bytes.len()
            ),
        );
    }
    let mut sections = Vec::with_capacity(count);
    let mut expected = table_end;
    for i in 0..count {
        let at = HEADER_LEN + i * SECTION_ENTRY_LEN;
        let kind = u16_at(at);
        let Some(section) = Section::from_kind(kind) else {
            return err(at, format!("unknown section kind {kind}"));
        };
        if let Some(&(previous, _, _)) = sections.last()
            && section <= previous
        {
            return err(
                at,
                format!(
                    "section {} after section {} (sections are stored once each, in ascending kind order)",
                    section.name(),
                    previous.name()
                ),
            );
        }
        if u16_at(at + 2) != 0 {
            return err(at + 2, "reserved section table bytes are not zero".into());
        }
        let offset = u32_at(at + 4) as usize;
        if offset != expected {
            return err(
                at + 4,
                format!(
                    "section {} starts at byte {offset}, not at {expected} where the one before ends",
                    section.name()
                ),
            );
        }
        let len = u32_at(at + 8) as usize;
        if len > bytes.len() - offset {
            return err(
                at + 8,
                format!(
                    "section {} of {len} bytes at {offset} runs past the end of the file ({} bytes)",
                    section.name(),
                    bytes.len()
                ),
            );
        }
        expected = offset + len;
        sections.push((section, offset, len));
    }
    if expected != bytes.len() {
        return err(
            expected,
            format!("{} bytes follow the last section", bytes.len() - expected),
        );
    }
    for section in Section::ALL {
        let present = sections.iter().any(|&(s, _, _)| s == section);
        let wanted = section != Section::Debug || flags & FLAG_DEBUG != 0;
        if present != wanted {
            let reason = match section {
                Section::Debug if present => {
                    "a debug section is present but header flag 0 says there is none".to_string()
                }
                Section::Debug => {
                    "header flag 0 announces a debug section, but there is none".into()
                }
                _ => format!("section {} is missing", section.name()),
            };
            return err(8, reason);
        }
    }
    Ok(sections)
}

fn vocabulary(c: &mut Cursor) -> Result<Vocabulary, LoadError> {
    let count = c.count(12)?;
    let mut actions = Vec::with_capacity(count);
    for _ in 0..count {
        let name = c.string()?;
        let commands_vehicle = c.tag_bool()?;
        let count = c.count(12)?;
        let mut arguments = Vec::with_capacity(count);
        for _ in 0..count {
            arguments.push(ArgumentDef {
                name: c.string()?,
                writes_label: c.tag_bool()?,
                values: c.strings()?,
            });
        }
        actions.push(Action {
            name,
            commands_vehicle,
            arguments,
        });
    }
    let skills = c.strings()?;
    let count = c.count(16)?;
    let mut parameters = Vec::with_capacity(count);
    for _ in 0..count {
        let name = c.string()?;
        let at = c.at();
        let ty = match c.u8()? {
            0 => ParamType::Number,
            1 => ParamType::Set,
            2 => ParamType::Enum,
            3 => ParamType::Bool,
            4 => ParamType::Task,
            t => return Err(c.error_at(at, format!("unknown parameter type {t}"))),
        };
        let at = c.at();
        let source = match c.u8()? {
            0 => Source::Vehicle,
            1 => Source::CurrentTask,
            2 => Source::ActionOutcome,
            3 => Source::ActionFailure,
            s => return Err(c.error_at(at, format!("unknown parameter source {s}"))),
        };
        c.zero(2)?;
        parameters.push(Parameter {
            name,
            ty,
            source,
            skill: c.u32()?,
            values: c.strings()?,
        });
    }
    Ok(Vocabulary {
        actions,
        skills,
        parameters,
    })
}

fn state(c: &mut Cursor) -> Result<State, LoadError> {
    let parent = c.u32()?;
    let at = c.at();
    let kind = c.u8()?;
    c.zero(3)?;
    let a = c.u32()?;
    let b_at = c.at();
    let b = c.u32()?;
    let kind = match kind {
        0 => StateKind::Compound(Range { start: a, len: b }),
        1 if b == 0 => StateKind::Leaf(a),
        1 => return Err(c.error_at(b_at, "a leaf's reserved payload word is not zero".into())),
        k => return Err(c.error_at(at, format!("unknown state kind {k}"))),
    };
    Ok(State {
        parent,
        kind,
        next: c.u32()?,
        repeat: c.u32()?,
        guard: c.range()?,
        entry: c.range()?,
        exit: c.range()?,
        task: c.u32()?,
    })
}

fn condition(c: &mut Cursor) -> Result<Condition, LoadError> {
    let at = c.at();
    let [kind, comparison, value_kind, flag] = [c.u8()?, c.u8()?, c.u8()?, c.u8()?];
    let a = c.u32()?;
    let b = c.u32()?;
    let bad = |offset: usize, what: &str| {
        Err(LoadError {
            offset,
            reason: format!("in section conditions: {what}"),
        })
    };
    if kind > 3 {
        return bad(at, &format!("unknown condition kind {kind}"));
    }
    let flag_bool = match flag {
        0 => false,
        1 => true,
        f => return bad(at + 3, &format!("flag byte {f} is neither 0 nor 1")),
    };
    if kind != 0 && (comparison != 0 || value_kind != 0) {
        return bad(at + 1, "reserved bytes of a non-comparison are not zero");
    }
    if kind != 0 && kind != 3 && b != 0 {
        return bad(at + 8, "the unused second word is not zero");
    }
    Ok(match kind {
        0 => {
            if flag != 0 {
                return bad(at + 3, "a comparison's flag byte is not zero");
            }
            let comparison = match comparison {
                0 => Comparison::Equal,
                1 => Comparison::NotEqual,
                2 => Comparison::Less,
                3 => Comparison::LessOrEqual,
                4 => Comparison::Greater,
                5 => Comparison::GreaterOrEqual,
                6 => Comparison::Includes,
                k => return bad(at + 1, &format!("unknown comparison {k}")),
            };
            let value = match value_kind {
                0 => Value::Number(b),
                1 => Value::Enum(b),
                2 if b <= 1 => Value::Bool(b == 1),
                2 => return bad(at + 8, &format!("boolean value {b} is neither 0 nor 1")),
                k => return bad(at + 2, &format!("unknown value kind {k}")),
            };
            Condition::Compare {
                parameter: a,
                comparison,
                value,
            }
        }
        1 => Condition::Known {
            label: a,
            known: flag_bool,
        },
        2 => Condition::InState {
            state: a,
            negated: flag_bool,
        },
        3 if a == 0 && b == 0 => Condition::Const(flag_bool),
        _ => return bad(at + 4, "a constant's unused words are not zero"),
    })
}

fn effect(c: &mut Cursor) -> Result<Effect, LoadError> {
    let at = c.at();
    let kind = c.u8()?;
    c.zero(3)?;
    let skill = c.u32()?;
    match kind {
        0 => Ok(Effect::SkillOn(skill)),
        1 => Ok(Effect::SkillOff(skill)),
        k => Err(c.error_at(at, format!("unknown effect kind {k}"))),
    }
}

fn argument(c: &mut Cursor) -> Result<Argument, LoadError> {
    let index = c.u32()?;
    let at = c.at();
    let kind = c.u8()?;
    c.zero(3)?;
    let payload_at = c.at();
    let payload = c.u32()?;
    let value = match kind {
        0 => ArgValue::Number(payload),
        1 => ArgValue::Point(payload),
        2 => ArgValue::Enum(payload),
        3 if payload <= 1 => ArgValue::Bool(payload == 1),
        3 => {
            return Err(c.error_at(
                payload_at,
                format!("boolean value {payload} is neither 0 nor 1"),
            ));
        }
        4 => ArgValue::Text(payload),
        5 => ArgValue::Label(payload),
        k => return Err(c.error_at(at, format!("unknown argument kind {k}"))),
    };
    Ok(Argument { index, value })
}

fn event(c: &mut Cursor) -> Result<Event, LoadError> {
    let scope = c.u32()?;
    let guard = c.range()?;
    let body = c.range()?;
    let at = c.at();
    let kind = c.u8()?;
    let outcome = c.u8()?;
    c.zero(2)?;
    let target_at = c.at();
    let target = c.u32()?;
    let termination = match kind {
        0 => Termination::Next,
        1 => Termination::Continue,
        2 => Termination::Repeat(target),
        3 => Termination::Abort(target),
        4 => Termination::Jump(target),
        5 => Termination::End(match outcome {
            0 => Outcome::Completed,
            1 => Outcome::Aborted,
            2 => Outcome::Failed,
            o => return Err(c.error_at(at + 1, format!("unknown outcome {o}"))),
        }),
        k => return Err(c.error_at(at, format!("unknown termination kind {k}"))),
    };
    if kind != 5 && outcome != 0 {
        return Err(c.error_at(
            at + 1,
            "the outcome byte of a non-ending termination is not zero".into(),
        ));
    }
    if matches!(kind, 0 | 1 | 5) && target != 0 {
        return Err(c.error_at(
            target_at,
            "the unused termination target is not zero".into(),
        ));
    }
    Ok(Event {
        scope,
        guard,
        body,
        termination,
    })
}

fn debug(c: &mut Cursor) -> Result<Debug, LoadError> {
    let file = c.string()?;
    let mission = c.string()?;
    let task_paths = c.strings()?;
    let event_names = c.strings()?;
    let labels = c.strings()?;
    let mut locations = || -> Result<Vec<Location>, LoadError> {
        let n = c.count(8)?;
        c.records(n, |c| {
            Ok(Location {
                line: c.u32()?,
                column: c.u32()?,
            })
        })
    };
    Ok(Debug {
        file,
        mission,
        task_paths,
        event_names,
        labels,
        state_locations: locations()?,
        call_locations: locations()?,
        condition_locations: locations()?,
        event_locations: locations()?,
    })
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
        if self.bytes.len() - self.pos < n {
            return Err(self.error(format!(
                "{n} bytes needed, {} left in the section",
                self.bytes.len() - self.pos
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

    fn u32(&mut self) -> Result<u32, LoadError> {
        self.array().map(u32::from_le_bytes)
    }

    fn f64(&mut self) -> Result<f64, LoadError> {
        self.array().map(|b| f64::from_bits(u64::from_le_bytes(b)))
    }

    fn range(&mut self) -> Result<Range, LoadError> {
        Ok(Range {
            start: self.u32()?,
            len: self.u32()?,
        })
    }

    /// Reserved bytes, which must be zero.
    fn zero(&mut self, n: usize) -> Result<(), LoadError> {
        let at = self.at();
        match self.take(n)?.iter().position(|b| *b != 0) {
            Some(i) => Err(self.error_at(at + i, "a reserved byte is not zero".into())),
            None => Ok(()),
        }
    }

    /// A flag byte (0 or 1) followed by three reserved zero bytes.
    fn tag_bool(&mut self) -> Result<bool, LoadError> {
        let at = self.at();
        let flag = self.u8()?;
        self.zero(3)?;
        match flag {
            0 => Ok(false),
            1 => Ok(true),
            f => Err(self.error_at(at, format!("flag byte {f} is neither 0 nor 1"))),
        }
    }

    /// A record count, refused unless `count` records of at least `min_len` bytes each fit in
    /// what is left of the section.
    fn count(&mut self, min_len: usize) -> Result<usize, LoadError> {
        let at = self.at();
        let count = self.u32()? as usize;
        let left = self.bytes.len() - self.pos;
        if count > left / min_len {
            return Err(self.error_at(
                at,
                format!(
                    "a count of {count} records of at least {min_len} bytes each does not fit in the {left} bytes left"
                ),
            ));
        }
        Ok(count)
    }

    fn records<T>(
        &mut self,
        n: usize,
        mut record: impl FnMut(&mut Self) -> Result<T, LoadError>,
    ) -> Result<Vec<T>, LoadError> {
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            out.push(record(self)?);
        }
        Ok(out)
    }

    fn string(&mut self) -> Result<String, LoadError> {
        let len = self.count(1)?;
        let at = self.at();
        let bytes = self.take(len)?;
        match std::str::from_utf8(bytes) {
            Ok(s) => Ok(s.to_owned()),
            Err(e) => {
                Err(self.error_at(at + e.valid_up_to(), "a string is not valid UTF-8".into()))
            }
        }
    }

    fn strings(&mut self) -> Result<Vec<String>, LoadError> {
        let n = self.count(4)?;
        self.records(n, Cursor::string)
    }

    fn finish(&self) -> Result<(), LoadError> {
        match self.bytes.len() - self.pos {
            0 => Ok(()),
            n => Err(self.error(format!("{n} bytes are left over at the end of the section"))),
        }
    }
}
