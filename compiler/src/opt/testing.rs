//! What the passes' unit tests share: compiling a mission without the optimizer, finding states
//! by task path, and checking that a pass kept the interpreter's traces.

use crate::interp::{self, Timeline};
use crate::ir::{self, Handle, Module, State};
use crate::limits::InputLimits;
use crate::profile::Profile;

/// The mission checked and lowered, not optimized; panics on a mission with errors.
pub fn compile(source: &str) -> (Module, Profile) {
    let profile = Profile::builtin();
    let checked = crate::check::check_source(source, &profile, &InputLimits::default());
    let mission = checked
        .mission
        .unwrap_or_else(|| panic!("the test mission has errors: {:#?}", checked.diagnostics));
    let module = ir::lower(&mission, &profile);
    assert_eq!(ir::validate(&module, &profile), Ok(()));
    (module, profile)
}

/// The tree states whose innermost task path is each of `paths`.
pub fn states_named<const N: usize>(module: &Module, paths: [&str; N]) -> [Handle<State>; N] {
    paths.map(|path| {
        module
            .tree()
            .into_iter()
            .find(|s| module.state_path(*s) == path)
            .unwrap_or_else(|| panic!("no state for task {path:?}"))
    })
}

/// The number of states in the task tree.
pub fn tree_size(module: &Module) -> usize {
    module.tree().len()
}

/// Asserts that `pass` keeps `module` valid and its traces against every script (TOML) equal,
/// and gives the module after the pass.
pub fn check_pass(
    module: &Module,
    profile: &Profile,
    pass: impl FnOnce(&mut Module, &Profile) -> bool,
    scripts: &[&str],
) -> Module {
    let mut after = module.clone();
    pass(&mut after, profile);
    assert_eq!(ir::validate(&after, profile), Ok(()), "{after:#?}");
    for text in scripts.iter().copied().chain([""]) {
        let script = Timeline::parse(text, profile).expect("the test script parses");
        let want = interp::run(module, profile, &script, 1_000);
        let got = interp::run(&after, profile, &script, 1_000);
        assert_eq!(
            got.render(&after, profile),
            want.render(module, profile),
            "the pass changed the trace for script:\n{text}"
        );
        assert_eq!(got, want);
    }
    after
}
