//! The deterministic VM: a verified program run step by step against a [`Vehicle`], exactly as
//! `docs/semantics.md` says (the reference interpreter, `tml_compiler::interp`, is the oracle it
//! is tested against, trace for trace).
//!
//! [`Machine::new`] allocates everything once; [`Machine::step`] then allocates nothing, does a
//! bounded amount of work (an instruction budget whose exhaustion is a reported fault, never a
//! hang) and reports what happens to a [`Sink`] by index. The driver owns time: it advances the
//! vehicle to the next observation and calls `step` again until the result is not `Running`.

mod compare;
mod machine;
mod sink;
mod vehicle;

pub use machine::{Machine, StepResult};
pub use sink::{By, End, Fault, Sink, Skills, VmEvent};
pub use vehicle::{ArgRef, CallRef, ParamRef, Status, Vehicle};
