//! InputLimits on untrusted input, each with its own diagnostic.
//!
//! They bound the work and memory a hostile file can cause: the file is read whole (so memory is
//! at most the file plus a tree of a few words per element), nesting is bounded so that no pass
//! that walks the tree can run out of stack, and attributes per element are bounded so that the
//! duplicate check stays linear; the graph checks follow a bounded number of event edges.

#[derive(Clone, Copy, Debug)]
pub struct InputLimits {
    /// Largest accepted file, in bytes (TML0007).
    pub max_file_bytes: usize,
    /// Deepest element nesting, the root counting as depth 1 (TML0006).
    pub max_depth: usize,
    /// Most attributes on one element (TML0012).
    pub max_attributes: usize,
    /// Most (event, task it watches) pairs the graph checks follow (TML0805): each pair is an
    /// edge of the control-flow graph, so this bounds the analysis of a mission with very many
    /// events that each watch very many tasks.
    pub max_event_watch: usize,
}

impl InputLimits {
    pub const DEFAULT: InputLimits = InputLimits {
        max_file_bytes: 64 * 1024 * 1024,
        max_depth: 128,
        max_attributes: 64,
        max_event_watch: 1 << 24,
    };
}

impl Default for InputLimits {
    fn default() -> Self {
        InputLimits::DEFAULT
    }
}
