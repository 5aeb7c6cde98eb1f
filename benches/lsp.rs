//! The language server's latency (`docs/performance.md`, "The language server"): the time from
//! a change sent on `tmlc lsp`'s standard input to the diagnostics published for it on its
//! standard output, on generated missions of 100 and 10,000 tasks.
//!
//! - `change/N`: one incremental `didChange` (a character of the mission's name, so that the
//!   mission stays clean and the whole pipeline runs), then the wait for the
//!   `publishDiagnostics` of that version; the server runs with `debounceMs = 0`, so this is the
//!   work a change costs: reading the message, applying the edit, re-indexing lines, checking,
//!   publishing. In an editor the debounce (150 ms by default) comes on top, once typing pauses.
//! - `check/N`: the baseline, in-process `compile_source_in` of the same text with the options
//!   the server uses (no optimizer, the feasibility checks that need no world).
//!
//! Run with `cargo bench --bench lsp`.

#[path = "../compiler/tests/support/generate.rs"]
mod generate;
#[path = "../tests/support/lsp.rs"]
mod lsp;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use serde_json::json;
use std::hint::black_box;
use std::time::{Duration, Instant};
use tml_compiler::compile::{Feasibility, Options, compile_source_in};
use tml_compiler::limits::Limits;
use tml_compiler::profile::Profile;

const SIZES: [usize; 2] = [100, 10_000];

fn latency(c: &mut Criterion) {
    let mut group = c.benchmark_group("lsp");
    group
        .sample_size(30)
        .measurement_time(Duration::from_secs(8));
    let dir = std::env::temp_dir().join(format!("tml-bench-lsp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let profile = Profile::builtin();
    for tasks in SIZES {
        let text = generate::mission(tasks).text;
        // The character toggled: the first of the mission's name.
        let at = text.find("<mission name=\"").unwrap() + "<mission name=\"".len();
        let line = text[..at].matches('\n').count();
        let character = at - text[..at].rfind('\n').map_or(0, |i| i + 1);

        let options = Options { optimize: false };
        group.bench_with_input(BenchmarkId::new("check", tasks), &text, |b, text| {
            b.iter(|| {
                let compiled = compile_source_in(
                    black_box(text),
                    &profile,
                    &Limits::default(),
                    options,
                    Feasibility::WithoutWorld,
                );
                assert!(compiled.diagnostics.is_empty());
            })
        });

        let (mut client, _) = lsp::Client::initialized(&dir, json!({}), json!({"debounceMs": 0}));
        let uri = format!("{}/m{tasks}.xml", lsp::url(&dir));
        client.open(&uri, &text);
        assert!(client.diagnostics(&uri, Some(1)).is_empty());
        let mut version = 1;
        group.bench_function(BenchmarkId::new("change", tasks), |b| {
            b.iter_custom(|iterations| {
                let mut total = Duration::ZERO;
                for _ in 0..iterations {
                    version += 1;
                    let letter = if version % 2 == 0 { "Q" } else { "R" };
                    let range = json!({
                        "start": {"line": line, "character": character},
                        "end": {"line": line, "character": character + 1},
                    });
                    let started = Instant::now();
                    client.notify(
                        "textDocument/didChange",
                        json!({
                            "textDocument": {"uri": uri, "version": version},
                            "contentChanges": [{"range": range, "text": letter}],
                        }),
                    );
                    let found = client.diagnostics(&uri, Some(version));
                    total += started.elapsed();
                    assert!(found.is_empty(), "{found:?}");
                    client.seen.clear();
                }
                total
            })
        });
        client.shutdown();
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, latency);
criterion_main!(benches);
