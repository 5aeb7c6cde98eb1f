//! The debug section: the names a stripped program loses and a source location for every state,
//! call, condition and event, so that the disassembly and the runtime's traces can point back at
//! the mission file.

use crate::ir::Module;
use crate::{LineIndex, Span};
use tml_runtime::program::{Debug, Location};

/// The mission file a debug section points into.
#[derive(Debug, Clone, Copy)]
pub struct DebugInput<'a> {
    /// The file's name as given to the compiler (`<stdin>` for standard input).
    pub file: &'a str,
    /// Its text: spans are byte offsets into it.
    pub source: &'a str,
}

/// The spans of the program's records, by program index, as the emitter met them.
#[derive(Default)]
pub(super) struct Spans {
    pub states: Vec<Span>,
    pub calls: Vec<Span>,
    pub conditions: Vec<Span>,
    pub events: Vec<Span>,
}

pub(super) fn section(
    module: &Module,
    input: &DebugInput<'_>,
    spans: &Spans,
    state_tasks: Vec<u32>,
) -> Debug {
    let index = LineIndex::new(input.source);
    let locate = |spans: &[Span]| -> Vec<Location> {
        spans.iter().map(|&span| location(&index, span)).collect()
    };
    Debug {
        file: input.file.to_string(),
        mission: module.name.clone(),
        task_paths: module.task_paths.clone(),
        state_tasks,
        event_names: module.events.iter().map(|(_, e)| e.name.clone()).collect(),
        labels: module.labels.clone(),
        state_locations: locate(&spans.states),
        call_locations: locate(&spans.calls),
        condition_locations: locate(&spans.conditions),
        event_locations: locate(&spans.events),
    }
}

/// Where a span starts; line and column 0 when it is unknown (`0..0`, as for the nodes the
/// optimizer makes).
fn location(index: &LineIndex<'_>, span: Span) -> Location {
    if span == Span::UNKNOWN {
        return Location::default();
    }
    let (line, column) = index.line_col(span.start as usize);
    Location {
        line: u32::try_from(line).unwrap_or(u32::MAX),
        column: u32::try_from(column).unwrap_or(u32::MAX),
    }
}
