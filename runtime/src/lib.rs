//! The TML runtime: the bytecode format, its verifier and the deterministic VM.
//!
//! Empty until the back end lands (see `ARCHITECTURE.md`); the crate exists so that the
//! workspace has its final shape and the bytecode format has its owner.
