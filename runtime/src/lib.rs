//! The TML runtime: the program format, its binary encoding, its verifier and the deterministic
//! VM that runs a verified program against a vehicle.
//!
//! Data flows one way: bytes ──[`binary::read`]──▶ [`Program`] ──[`verify`]──▶ [`Verified`]
//! ──▶ the VM. Only a `Verified` program can be run, so the VM never checks an index again (as in
//! wasmi: untrusted code is validated once, up front).

pub mod behavior;
pub mod binary;
pub mod disasm;
pub mod flight;
pub mod program;
pub mod script;
pub mod trace;
mod verify;
pub mod vm;

pub use binary::LoadError;
pub use program::Program;
pub use verify::{MAX_DEPTH, MAX_REFERENCES, MAX_TABLE, Table, Verified, VerifyError, verify};

/// Reads and verifies a file: the one way from untrusted bytes to a program the VM runs. A
/// verifier refusal is reported at the offset of the refused record (or of its section).
pub fn load(bytes: &[u8]) -> Result<Verified, LoadError> {
    let (program, layout) = binary::read_with_layout(bytes)?;
    verify(program).map_err(|e| LoadError {
        offset: layout.offset(e.table, e.index),
        reason: e.reason,
    })
}
