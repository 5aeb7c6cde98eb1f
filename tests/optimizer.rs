//! The optimizer's equivalence property: on generated missions (TML text, checked and lowered
//! like real ones) and generated scripted environments, the reference interpreter's trace of the
//! optimized module equals the unoptimized module's, for the whole pipeline and for every pass
//! on its own (alone, and applied to what the passes before it made); every module stays valid.
//!
//! It also checks that the generator is useful: most missions compile, and the optimizer
//! changes a good share of them, with each pass doing something on some. 10 000 missions in
//! `cargo test` (1 to 4 scripts each); for a long run (`docs/optimizer.md`):
//! `TML_OPT_CASES=1000000 cargo test --release --test optimizer -- --nocapture`.

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, TestCaseError, TestError, TestRunner};
use std::cell::Cell;
use tml_compiler::check;
use tml_compiler::interp::{self, End, Timeline};
use tml_compiler::ir::{self, Module};
use tml_compiler::limits::InputLimits;
use tml_compiler::opt::{self, PASSES};
use tml_compiler::profile::Profile;
use tml_test_support::random_mission::{self, MissionSpec, script, script_toml};

const MAX_STEPS: u64 = 2_000;

fn cases() -> u32 {
    std::env::var("TML_OPT_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000)
}

#[derive(Default)]
struct Tally {
    cases: Cell<u64>,
    compiled: Cell<u64>,
    changed: Cell<u64>,
    states_before: Cell<u64>,
    states_after: Cell<u64>,
    runs: Cell<u64>,
    steps: Cell<u64>,
    fires: Cell<u64>,
    /// Completed, aborted, failed, step limit.
    ends: [Cell<u64>; 4],
    by_pass: [Cell<u64>; PASSES.len()],
}

fn bump(c: &Cell<u64>, by: u64) {
    c.set(c.get() + by);
}

fn same_traces(
    xml: &str,
    what: &str,
    before: &Module,
    after: &Module,
    profile: &Profile,
    scripts: &[Timeline],
    tally: &Tally,
) -> Result<(), TestCaseError> {
    for script in scripts {
        let want = interp::run(before, profile, script, MAX_STEPS);
        let got = interp::run(after, profile, script, MAX_STEPS);
        bump(&tally.runs, 1);
        for entry in &want.entries {
            match entry {
                interp::Entry::Fire { .. } => bump(&tally.fires, 1),
                interp::Entry::End { step, end } => {
                    bump(&tally.steps, *step);
                    let kind = match end {
                        End::Outcome(o) => *o as usize,
                        End::StepLimit => 3,
                    };
                    bump(&tally.ends[kind], 1);
                }
                interp::Entry::Request { .. } => {}
                // Only in detailed traces, which the optimizer is not held to: it merges and
                // removes states.
                interp::Entry::Enter { .. }
                | interp::Entry::Exit { .. }
                | interp::Entry::Skip { .. }
                | interp::Entry::Skill { .. }
                | interp::Entry::ActionEnd { .. }
                | interp::Entry::Memorize { .. } => {}
            }
        }
        if got != want {
            return Err(TestCaseError::fail(format!(
                "{what} changed the trace\n--- mission\n{xml}--- script\n{}--- unoptimized\n{}--- optimized\n{}",
                script_toml(script, profile),
                want.render(before, profile),
                got.render(after, profile),
            )));
        }
    }
    Ok(())
}

fn valid(module: &Module, profile: &Profile, what: &str, xml: &str) -> Result<(), TestCaseError> {
    ir::validate(module, profile)
        .map_err(|e| TestCaseError::fail(format!("{what}: {e}\n--- mission\n{xml}")))
}

fn one_case(
    spec: &MissionSpec,
    scripts: &[Timeline],
    profile: &Profile,
    tally: &Tally,
) -> Result<(), TestCaseError> {
    bump(&tally.cases, 1);
    let xml = spec.render();
    let checked = check::check_source(&xml, profile, &InputLimits::default());
    let Some(mission) = checked.mission else {
        return Ok(());
    };
    bump(&tally.compiled, 1);
    let module = ir::lower(&mission, profile);
    valid(&module, profile, "lowering", &xml)?;

    let mut optimized = module.clone();
    opt::optimize(&mut optimized, profile);
    valid(&optimized, profile, "optimize", &xml)?;
    let (before, after) = (module.tree().len() as u64, optimized.tree().len() as u64);
    bump(&tally.states_before, before);
    bump(&tally.states_after, after);
    if before != after || optimized.bodies.len() != module.bodies.len() {
        bump(&tally.changed, 1);
    }
    same_traces(
        &xml, "optimize", &module, &optimized, profile, scripts, tally,
    )?;

    // Each pass alone on the lowered module (against the first script), then each in order on
    // what the passes before it made.
    for (name, pass) in PASSES {
        let mut alone = module.clone();
        if pass(&mut alone, profile) {
            valid(&alone, profile, name, &xml)?;
            same_traces(&xml, name, &module, &alone, profile, &scripts[..1], tally)?;
        }
    }
    let mut current = module;
    for (i, (name, pass)) in PASSES.iter().enumerate() {
        let mut next = current.clone();
        if pass(&mut next, profile) {
            bump(&tally.by_pass[i], 1);
            valid(&next, profile, name, &xml)?;
            same_traces(&xml, name, &current, &next, profile, scripts, tally)?;
            current = next;
        }
    }
    Ok(())
}

#[test]
fn optimized_missions_behave_the_same() {
    let profile = Profile::builtin();
    let tally = Tally::default();
    let config = Config {
        cases: cases(),
        source_file: Some(file!()),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        max_shrink_iters: 2048,
        ..Config::default()
    };
    let strategy = (
        random_mission::mission(),
        prop::collection::vec(script(), 1..=4),
    );
    let started = std::time::Instant::now();
    let result = TestRunner::new(config).run(&strategy, |(spec, scripts)| {
        one_case(&spec, &scripts, &profile, &tally)
    });
    match result {
        Ok(()) => {}
        Err(TestError::Fail(reason, _)) => panic!("{reason}"),
        Err(e) => panic!("{e}"),
    }

    let cases = tally.cases.get();
    let compiled = tally.compiled.get();
    let changed = tally.changed.get();
    let passes: Vec<String> = PASSES
        .iter()
        .zip(&tally.by_pass)
        .map(|((name, _), n)| format!("{name} {}", n.get()))
        .collect();
    let ends: Vec<u64> = tally.ends.iter().map(Cell::get).collect();
    eprintln!(
        "optimizer property: {cases} cases, {compiled} compiled, {changed} changed; tree states \
         {} -> {}; {} runs, {} steps, {} fires, ends (completed, aborted, failed, step limit) \
         {ends:?}; passes that changed something: {}; {:.1?}",
        tally.states_before.get(),
        tally.states_after.get(),
        tally.runs.get(),
        tally.steps.get(),
        tally.fires.get(),
        passes.join(", "),
        started.elapsed(),
    );
    // Shrinking replays cases, so the tallies count at least the cases asked for.
    assert!(
        compiled * 10 >= cases * 8,
        "only {compiled} of {cases} missions compile"
    );
    assert!(
        changed * 10 >= compiled * 3,
        "the optimizer changed only {changed} of {compiled}"
    );
    for ((name, _), n) in PASSES.iter().zip(&tally.by_pass) {
        assert!(
            n.get() * 50 >= compiled,
            "`{name}` changed only {} of {compiled}",
            n.get()
        );
    }
}
