//! How the middle end scales: lowering, validating, the graph checks and the optimizer, on the
//! generated missions of 10^3 to 10^6 tasks that `benches/check.rs` uses, against checking the
//! same mission in the same run (the front end is the baseline: the middle end should cost a
//! fraction of it, and every stage should grow linearly with the number of tasks).
//!
//! Every run asserts its result, so a broken fast path cannot pass for a fast one. Run with
//! `cargo bench -p tml-compiler --bench middle`; figures are in `docs/performance.md`.

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_compiler::{analysis, check, ir, opt};
use tml_test_support::generate;

const SIZES: [usize; 4] = [1_000, 10_000, 100_000, 1_000_000];

fn benches(c: &mut Criterion) {
    let profile = Profile::builtin();
    let limits = InputLimits {
        max_file_bytes: usize::MAX,
        ..InputLimits::DEFAULT
    };
    for n in SIZES {
        let text = generate::mission(n).text;
        let mission = check::check_source(&text, &profile, &limits)
            .mission
            .expect("the generated mission is clean");
        let module = ir::lower(&mission, &profile);
        assert_eq!(
            module.states.len(),
            n + 4,
            "a state per task, the root and three finals"
        );
        assert_eq!(ir::validate(&module, &profile), Ok(()));
        assert!(analysis::analyse(&module, &profile, &limits).is_empty());

        let configure = |group: &mut criterion::BenchmarkGroup<'_, _>| {
            group.throughput(Throughput::Elements(n as u64));
            group.warm_up_time(Duration::from_secs(1));
            if n >= 100_000 {
                group.sample_size(10);
                group.measurement_time(Duration::from_secs(if n >= 1_000_000 { 20 } else { 6 }));
            } else {
                group.sample_size(20);
                group.measurement_time(Duration::from_secs(3));
            }
        };

        let mut group = c.benchmark_group("check");
        configure(&mut group);
        group.bench_with_input(BenchmarkId::from_parameter(n), &text, |b, text| {
            b.iter(|| {
                check::check_source(black_box(text), &profile, &limits)
                    .mission
                    .expect("clean")
            })
        });
        group.finish();

        let mut group = c.benchmark_group("lower");
        configure(&mut group);
        group.bench_with_input(BenchmarkId::from_parameter(n), &mission, |b, mission| {
            b.iter(|| {
                let module = ir::lower(black_box(mission), &profile);
                assert_eq!(module.states.len(), n + 4);
                module
            })
        });
        group.finish();

        let mut group = c.benchmark_group("validate");
        configure(&mut group);
        group.bench_with_input(BenchmarkId::from_parameter(n), &module, |b, module| {
            b.iter(|| assert_eq!(ir::validate(black_box(module), &profile), Ok(())))
        });
        group.finish();

        let mut group = c.benchmark_group("analyse");
        configure(&mut group);
        group.bench_with_input(BenchmarkId::from_parameter(n), &module, |b, module| {
            b.iter(|| assert!(analysis::analyse(black_box(module), &profile, &limits).is_empty()))
        });
        group.finish();

        let mut group = c.benchmark_group("optimize");
        configure(&mut group);
        group.bench_with_input(BenchmarkId::from_parameter(n), &module, |b, module| {
            b.iter_batched(
                || module.clone(),
                |mut m| {
                    opt::optimize(&mut m, &profile);
                    assert!(m.states.len() <= n + 4);
                    m
                },
                BatchSize::LargeInput,
            )
        });
        group.finish();
    }
}

criterion_group!(middle_benches, benches);
criterion_main!(middle_benches);
