//! The middle end's stages against checking, run after run: a quick, interleaved complement to
//! `benches/middle.rs` that prints the time per task of each stage (`docs/performance.md`).
//!
//! `cargo run --release -p tml-compiler --example middle -- TASKS [RUNS]`

use std::time::Instant;
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_compiler::{analysis, check, ir, opt};
use tml_test_support::generate;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args
        .next()
        .and_then(|s| s.parse().ok())
        .expect("usage: middle TASKS [RUNS]");
    let runs: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(5);
    let text = generate::mission(n).text;
    let profile = Profile::builtin();
    let limits = InputLimits {
        max_file_bytes: usize::MAX,
        ..InputLimits::DEFAULT
    };
    const STAGES: [&str; 5] = ["check", "lower", "validate", "analyse", "optimize"];
    let mut best = [f64::MAX; 5];
    for _ in 0..runs {
        let t = Instant::now();
        let mission = check::check_source(&text, &profile, &limits)
            .mission
            .expect("clean");
        let check = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let mut module = ir::lower(&mission, &profile);
        let lower = t.elapsed().as_secs_f64();
        let t = Instant::now();
        ir::validate(&module, &profile).expect("valid IR");
        let validate = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let findings = analysis::analyse(&module, &profile, &limits);
        let analyse = t.elapsed().as_secs_f64();
        assert!(findings.is_empty(), "{findings:?}");
        let t = Instant::now();
        opt::optimize(&mut module, &profile);
        let optimize = t.elapsed().as_secs_f64();
        for (b, t) in best
            .iter_mut()
            .zip([check, lower, validate, analyse, optimize])
        {
            *b = b.min(t);
        }
    }
    let mut line = format!("{n} tasks, minimum of {runs} runs:");
    for (name, t) in STAGES.iter().zip(best) {
        line += &format!(
            " {name} {:.3} ms ({:.3} us/task, {:.2}x check);",
            t * 1e3,
            t * 1e6 / n as f64,
            t / best[0]
        );
    }
    println!("{line}");
}
