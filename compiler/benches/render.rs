//! How rendering diagnostics for people scales, against rendering them as JSON lines.
//!
//! Three families of input, each checked once outside the measurement:
//! - `one_line/N`: N unknown elements `<qq/>` in one task, all on one line (N diagnostics);
//! - `own_lines/N`: the same elements, each on a line of its own;
//! - `long_line/BYTES`: one misspelt action in the middle of a one-line mission of BYTES bytes.
//!
//! Each is rendered by `render_human` and by `json_line` (the baseline: it resolves every
//! position the human rendering shows and more). Linear rendering shows as a constant ratio
//! between `one_line` and `own_lines` at every N, and as `long_line` growing no faster than JSON
//! (both build the file's line index once). Every iteration asserts the size of what it wrote.
//! Run with `cargo bench -p tml-compiler --bench render`; figures are in `docs/performance.md`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tml_compiler::Diagnostic;
use tml_compiler::check;
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_compiler::render::{self, SourceFile};

fn unknown_elements(n: usize, separator: &str) -> String {
    let element = format!("{separator}<qq/>");
    format!(
        "<mission name=\"M\"><task name=\"t\"><action name=\"TAKE_OFF\"/>{}{separator}</task></mission>\n",
        element.repeat(n)
    )
}

fn long_line(bytes: usize) -> String {
    let task = |i: usize| format!("<task name=\"t{i}\"><action name=\"TAKE_OFF\"/></task>");
    let mut half = String::new();
    let mut i = 0;
    while half.len() < bytes / 2 {
        half.push_str(&task(i));
        i += 1;
    }
    format!(
        "<mission name=\"M\">{half}<task name=\"a\"><action name=\"TAKE_OF\"/></task>{half}</mission>\n"
    )
}

fn diagnostics(text: &str, expected: usize) -> Vec<Diagnostic> {
    let limits = InputLimits::default();
    let found = check::check_source(text, &Profile::builtin(), &limits).diagnostics;
    assert_eq!(found.len(), expected);
    found
}

fn pair(c: &mut Criterion, group: &str, parameter: usize, text: &str, expected: usize) {
    let found = diagnostics(text, expected);
    let file = SourceFile {
        name: "m.xml",
        text,
    };
    let mut g = c.benchmark_group(group);
    g.bench_with_input(BenchmarkId::new("human", parameter), &found, |b, found| {
        b.iter(|| {
            let out = render::render_human(black_box(&file), found);
            assert!(out.len() < 1024 * expected);
            out
        })
    });
    g.bench_with_input(BenchmarkId::new("json", parameter), &found, |b, found| {
        b.iter(|| {
            let out = render::json_line(black_box(&file), found);
            assert_eq!(out.lines().count(), expected);
            out
        })
    });
    g.finish();
}

fn rendering(c: &mut Criterion) {
    for n in [1_000, 4_000, 16_000] {
        pair(c, "one_line", n, &unknown_elements(n, ""), n);
        pair(c, "own_lines", n, &unknown_elements(n, "\n"), n);
    }
    for bytes in [10_000, 1_000_000, 10_000_000] {
        pair(c, "long_line", bytes, &long_line(bytes), 1);
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = rendering
}
criterion_main!(benches);
