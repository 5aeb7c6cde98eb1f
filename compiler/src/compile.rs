//! The compiler's middle: checking, lowering, validating, the graph checks and the optimizer, in
//! the one order every tool (tmlc, the tests, the language server) uses.

use crate::check::{self, Checked};
use crate::diagnostic::{self, Diagnostic};
use crate::ir::{self, Module};
use crate::limits::InputLimits;
use crate::profile::Profile;
use crate::{analysis, feasibility, opt};
use tml_vehicle::world::World;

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

/// Which feasibility checks run ([`crate::feasibility`]) after the graph checks, when there is no
/// error: none (the default of [`compile_bytes`] and [`compile_source`]), those that need no
/// world, or all of them in a world.
#[derive(Debug, Clone, Copy)]
pub enum Feasibility<'w> {
    Off,
    WithoutWorld,
    In(&'w World),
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
    limits: &InputLimits,
    options: Options,
) -> Compiled {
    compile_bytes_in(bytes, profile, limits, options, Feasibility::Off)
}

pub fn compile_source(
    source: &str,
    profile: &Profile,
    limits: &InputLimits,
    options: Options,
) -> Compiled {
    compile_source_in(source, profile, limits, options, Feasibility::Off)
}

/// [`compile_bytes`] with the feasibility checks of `feasibility`.
pub fn compile_bytes_in(
    bytes: &[u8],
    profile: &Profile,
    limits: &InputLimits,
    options: Options,
    feasibility: Feasibility<'_>,
) -> Compiled {
    let checked = check::check_bytes(bytes, profile, limits);
    let source = std::str::from_utf8(bytes).unwrap_or_default();
    middle(checked, source, profile, limits, options, feasibility)
}

/// [`compile_source`] with the feasibility checks of `feasibility`.
pub fn compile_source_in(
    source: &str,
    profile: &Profile,
    limits: &InputLimits,
    options: Options,
    feasibility: Feasibility<'_>,
) -> Compiled {
    let checked = check::check_source(source, profile, limits);
    middle(checked, source, profile, limits, options, feasibility)
}

fn middle(
    checked: Checked,
    source: &str,
    profile: &Profile,
    limits: &InputLimits,
    options: Options,
    feasibility: Feasibility<'_>,
) -> Compiled {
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
    // On the unoptimized machine, whose actions are the source's one for one.
    if !diagnostics.iter().any(Diagnostic::is_error) {
        let mut found = match feasibility {
            Feasibility::Off => Vec::new(),
            Feasibility::WithoutWorld => feasibility::check_without_world(&module, profile),
            Feasibility::In(world) => feasibility::check(&module, profile, world),
        };
        feasibility::attach_fixes(&mut found, source, profile, limits);
        diagnostics.extend(found);
    }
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
