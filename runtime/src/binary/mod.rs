//! The binary encoding of a [`Program`] (`docs/bytecode.md`): a 24-byte header, a section table
//! and one section per table, little-endian and fixed-width, checksummed with CRC-32.
//!
//! [`write`] is deterministic; [`read`] never panics, bounds every count by the bytes that hold
//! it before allocating, and names the offset of the first problem. Reading only decodes: the
//! indices are checked by [`crate::verify`], which [`crate::load`] runs right after.

mod read;
mod write;

pub use read::read;
pub(crate) use read::read_with_layout;
pub use write::write;

use crate::program::Program;
use crate::verify::Table;

pub const MAGIC: [u8; 4] = *b"TMLB";
/// The one format version this reader reads.
pub const VERSION: u16 = 1;
/// Header flag: the debug section is present.
pub const FLAG_DEBUG: u16 = 1;
pub const HEADER_LEN: usize = 24;
pub const SECTION_ENTRY_LEN: usize = 12;

/// Section kinds, in the order they are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(u16)]
pub enum Section {
    Vocabulary = 1,
    Numbers = 2,
    Points = 3,
    Texts = 4,
    States = 5,
    Children = 6,
    Conditions = 7,
    Guards = 8,
    Effects = 9,
    Calls = 10,
    Arguments = 11,
    BodyCalls = 12,
    Events = 13,
    Labels = 14,
    Debug = 15,
}

impl Section {
    pub const ALL: [Section; 15] = [
        Section::Vocabulary,
        Section::Numbers,
        Section::Points,
        Section::Texts,
        Section::States,
        Section::Children,
        Section::Conditions,
        Section::Guards,
        Section::Effects,
        Section::Calls,
        Section::Arguments,
        Section::BodyCalls,
        Section::Events,
        Section::Labels,
        Section::Debug,
    ];

    pub fn from_kind(kind: u16) -> Option<Section> {
        Section::ALL.get(usize::from(kind).wrapping_sub(1)).copied()
    }

    pub fn name(self) -> &'static str {
        match self {
            Section::Vocabulary => "vocabulary",
            Section::Numbers => "numbers",
            Section::Points => "points",
            Section::Texts => "texts",
            Section::States => "states",
            Section::Children => "children",
            Section::Conditions => "conditions",
            Section::Guards => "guards",
            Section::Effects => "effects",
            Section::Calls => "calls",
            Section::Arguments => "arguments",
            Section::BodyCalls => "body calls",
            Section::Events => "events",
            Section::Labels => "labels",
            Section::Debug => "debug",
        }
    }

    /// The width of one record, for the sections that are arrays of fixed-width records.
    pub fn record_len(self) -> Option<usize> {
        Some(match self {
            Section::Numbers => 8,
            Section::Points => 24,
            Section::States => 52,
            Section::Children | Section::Guards | Section::BodyCalls => 4,
            Section::Conditions => 12,
            Section::Effects => 8,
            Section::Calls => 12,
            Section::Arguments => 12,
            Section::Events => 28,
            Section::Labels => 4,
            Section::Vocabulary | Section::Texts | Section::Debug => return None,
        })
    }

    fn of_table(table: Table) -> Section {
        match table {
            Table::Vocabulary => Section::Vocabulary,
            Table::Numbers => Section::Numbers,
            Table::Points => Section::Points,
            Table::Texts => Section::Texts,
            Table::States => Section::States,
            Table::Children => Section::Children,
            Table::Conditions => Section::Conditions,
            Table::Guards => Section::Guards,
            Table::Effects => Section::Effects,
            Table::Calls => Section::Calls,
            Table::Arguments => Section::Arguments,
            Table::BodyCalls => Section::BodyCalls,
            Table::Events => Section::Events,
            Table::Labels => Section::Labels,
            Table::Debug => Section::Debug,
        }
    }
}

/// Why bytes were refused, and where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoadError {
    /// The byte offset of the field, record or section at fault.
    pub offset: usize,
    pub reason: String,
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "at byte {}: {}", self.offset, self.reason)
    }
}

impl std::error::Error for LoadError {}

/// Where each section of a file lies, to name the offset of a record the verifier refuses.
#[derive(Debug, Clone, Default)]
pub(crate) struct Layout {
    offsets: [Option<usize>; Section::ALL.len()],
}

impl Layout {
    pub(crate) fn set(&mut self, section: Section, offset: usize) {
        self.offsets[section as usize - 1] = Some(offset);
    }

    /// The offset of a table's record, or of its section when its records are not fixed-width.
    pub(crate) fn offset(&self, table: Table, index: Option<usize>) -> usize {
        let section = Section::of_table(table);
        let start = self.offsets[section as usize - 1].unwrap_or(0);
        match (section.record_len(), index) {
            (Some(len), Some(i)) => start.saturating_add(i.saturating_mul(len)),
            _ => start,
        }
    }
}

/// The program without its debug section.
pub fn strip(program: &Program) -> Program {
    Program {
        debug: None,
        ..program.clone()
    }
}
