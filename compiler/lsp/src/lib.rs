//! The TML language server, `tmlc lsp`: the compiler's diagnostics, fixes and knowledge of the
//! vehicle profile where the author types (`docs/editors.md`).
//!
//! Layers, each reading only the one below: [`transport`] frames JSON-RPC on standard input and
//! output and survives bad input; [`server`] is the synchronous main loop (on `lsp-server`'s
//! message types, results written as JSON text) that keeps the open documents, debounces checks
//! and dispatches requests; [`ide`] answers completion, hover, definition, references, rename, outline and folding from
//! text and profile alone, in byte offsets; [`workspace`] searches the project's missions for
//! symbols; [`text`], [`to_lsp`] and [`fixes`] translate between the two worlds.

pub mod explain;
pub mod fixes;
pub mod ide;
pub mod server;
pub mod setup;
pub mod text;
pub mod to_lsp;
pub mod transport;
pub mod uri;
pub mod workspace;

pub use server::{Outcome, run};

/// Serves a session on standard input and output.
pub fn run_stdio() -> Result<Outcome, String> {
    let (connection, threads) = transport::stdio();
    let outcome = run(connection)?;
    threads
        .join()
        .map_err(|e| format!("cannot write to the client: {e}"))?;
    Ok(outcome)
}
