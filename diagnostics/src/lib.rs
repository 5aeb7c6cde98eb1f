//! The base every reader of TML's files reports through: the mission compiler, the script
//! reader of the runtime and the world reader.
//!
//! One notion of where a problem is ([`Span`], byte offsets), one way of turning that into lines
//! and columns ([`LineIndex`], for people, tools and the language server alike), one "did you
//! mean" rule ([`suggest::closest`]) and one [`Level`]. It depends on no other crate of ours, so
//! that the runtime can use it.

pub mod level;
pub mod lines;
pub mod span;
pub mod suggest;

pub use level::Level;
pub use lines::{LineIndex, Unit};
pub use span::Span;
