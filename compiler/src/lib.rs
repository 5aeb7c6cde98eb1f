//! The TML compiler: its front, middle and back ends.
//!
//! Text flows one way: [`syntax`] reads XML into an element tree with spans, [`check`] resolves
//! names against the vehicle [`profile`], types every argument and reports every problem it finds
//! as a [`Diagnostic`], giving a [`mission::Mission`]; [`ir::lower`] turns it into a hierarchical
//! state machine ([`ir::Module`]), [`analysis`] checks it as a graph, [`opt`] optimizes it,
//! [`interp`] executes it (the reference semantics) and [`back`] emits it as a
//! `tml_runtime::Program`. [`compile`] runs them in order, up to the optimizer. Nothing here
//! prints; [`render`] turns diagnostics into text or JSON lines, and [`fix`] applies their sure
//! suggestions. [`format`] lays a file out in the canonical layout (`tmlc fmt`).

pub mod analysis;
pub mod back;
pub mod check;
pub mod codes;
pub mod compile;
pub mod diagnostic;
pub mod feasibility;
pub mod fix;
pub mod format;
pub mod interp;
pub mod ir;
pub mod layout;
pub mod levels;
pub mod limits;
pub mod line_diff;
pub mod mission;
pub mod opt;
pub mod profile;
pub mod project;
pub mod render;
pub mod syntax;
pub mod value;
pub mod xsd;

pub use diagnostic::Diagnostic;
pub use tml_diagnostics::{Level, LineIndex, Span, span, suggest};
/// The vehicle model the checks weigh missions against; its world is what `--world` and
/// `tml.toml` name.
pub use tml_vehicle as vehicle;
