//! The TML front end.
//!
//! Text flows one way: [`syntax`] reads XML into an element tree with spans, [`check`] resolves
//! names against the vehicle [`profile`], types every argument and reports every problem it finds
//! as a [`Diagnostic`], giving a [`mission::Mission`] that later stages lower to the state-machine
//! IR. Nothing here prints; [`render`] turns diagnostics into text or JSON lines.

pub mod check;
pub mod codes;
pub mod diagnostic;
pub mod limits;
pub mod mission;
pub mod profile;
pub mod render;
pub mod span;
pub mod suggest;
pub mod syntax;
pub mod value;

pub use diagnostic::{Diagnostic, Severity};
pub use span::Span;
