//! The drone simulator the runtime flies missions against.
//!
//! Empty until the simulator lands (see `ARCHITECTURE.md`).
