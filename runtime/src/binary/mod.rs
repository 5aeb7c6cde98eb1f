//! The binary encoding of a [`Program`] (`docs/bytecode.md`): a 16-byte header, a section table
//! and the sections, checksummed with CRC-32. Counts and indices are shortest-form varints and
//! whatever the reader can derive is left out, so that a mission's program is a small fraction
//! of its XML.
//!
//! [`write`] is deterministic; [`read`] never panics, never allocates more than the bytes in hand
//! justify, and names the offset of the first problem. Reading only decodes: the indices are
//! checked by [`crate::verify`], which [`crate::load`] runs right after.

mod leb;
mod read;
pub mod tags;
mod write;

pub use read::read;
pub(crate) use read::read_with_layout;
pub use write::write;

use crate::program::{NONE, Program};
use crate::verify::Table;
use std::collections::HashMap;

pub const MAGIC: [u8; 4] = *b"TMLB";
/// The one format version this reader reads.
pub const VERSION: u16 = 3;
/// Header flag: the debug section is present.
pub const FLAG_DEBUG: u16 = 1;
pub const HEADER_LEN: usize = 16;

/// Section kinds, in the order they are stored (`ALL`, `name` and `TryFrom<u8>` in [`tags`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(u8)]
pub enum Section {
    Vocabulary = 1,
    Numbers = 2,
    Points = 3,
    Texts = 4,
    Conditions = 5,
    Calls = 6,
    States = 7,
    Events = 8,
    Labels = 9,
    Debug = 10,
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

/// Where each record of each table was read, to name the offset of a record the verifier
/// refuses. A record the reader derived (a child entry, an exit effect) is placed where the
/// bytes it was derived from are.
#[derive(Debug, Clone, Default)]
pub(crate) struct Layout {
    records: [Vec<usize>; Table::COUNT],
    sections: [Option<usize>; Table::COUNT],
}

impl Layout {
    pub(crate) fn section(&mut self, table: Table, offset: usize) {
        self.sections[table as usize] = Some(offset);
    }

    pub(crate) fn record(&mut self, table: Table, offset: usize) {
        self.records[table as usize].push(offset);
    }

    /// The offset of a table's record, or of its section when the record is not known.
    pub(crate) fn offset(&self, table: Table, index: Option<usize>) -> usize {
        index
            .and_then(|i| self.records[table as usize].get(i).copied())
            .or(self.sections[table as usize])
            .unwrap_or(0)
    }
}

/// The program without its debug section and the names only it holds.
pub fn strip(program: &Program) -> Program {
    let mut stripped = Program {
        debug: None,
        ..program.clone()
    };
    for name in stripped.vocabulary.names_mut() {
        name.text = None;
    }
    stripped
}

/// Task paths are stored as an earlier path and the rest: the longest earlier path (the first of
/// equal ones) that this one extends by `/` and more.
#[derive(Default)]
struct TaskPrefixes {
    first: HashMap<String, u32>,
}

impl TaskPrefixes {
    /// The earlier task (or [`NONE`]) and the rest of the path after it and its `/`.
    fn split<'p>(&self, path: &'p str) -> (u32, &'p str) {
        for (k, _) in path.rmatch_indices('/') {
            if let Some(&task) = self.first.get(&path[..k]) {
                return (task, &path[k + 1..]);
            }
        }
        (NONE, path)
    }

    fn add(&mut self, path: &str, task: u32) {
        self.first.entry(path.to_string()).or_insert(task);
    }
}
