//! The compiler's middle: checking, lowering, validating, the graph checks and the optimizer, in
//! the one order every tool (tmlc, the tests, the language server) uses.

use crate::check::{self, Checked};
use crate::diagnostic::{self, Diagnostic};
use crate::ir::{self, Module};
use crate::limits::Limits;
use crate::profile::Profile;
use crate::{analysis, opt};

#[derive(Debug, Clone, Copy)]
pub struct Options {
    /// Run the optimizer (`-O0` turns it off).
    pub optimize: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { optimize: true }
    }
}

/// What compiling gives: the state machine when there were no errors, and every diagnostic in
/// source order.
pub struct Compiled {
    pub module: Option<Module>,
    pub diagnostics: Vec<Diagnostic>,
}

impl Compiled {
    pub fn error_count(&self) -> usize {
        self.diagnostics.iter().filter(|d| d.is_error()).count()
    }
}

pub fn compile_bytes(
    bytes: &[u8],
    profile: &Profile,
    limits: &Limits,
    options: Options,
) -> Compiled {
    middle(
        check::check_bytes(bytes, profile, limits),
        profile,
        limits,
        options,
    )
}

pub fn compile_source(
    source: &str,
    profile: &Profile,
    limits: &Limits,
    options: Options,
) -> Compiled {
    middle(
        check::check_source(source, profile, limits),
        profile,
        limits,
        options,
    )
}

fn middle(checked: Checked, profile: &Profile, limits: &Limits, options: Options) -> Compiled {
    let Checked {
        mission,
        mut diagnostics,
    } = checked;
    let Some(mission) = mission else {
        return Compiled {
            module: None,
            diagnostics,
        };
    };
    let mut module = ir::lower(&mission, profile);
    debug_assert_eq!(ir::validate(&module, profile), Ok(()));
    diagnostics.extend(analysis::analyse(&module, profile, limits));
    if options.optimize {
        opt::optimize(&mut module, profile);
        debug_assert_eq!(ir::validate(&module, profile), Ok(()));
    }
    diagnostic::sort(&mut diagnostics);
    let has_errors = diagnostics.iter().any(Diagnostic::is_error);
    Compiled {
        module: (!has_errors).then_some(module),
        diagnostics,
    }
}
