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
//! - `request/NAME/N`: one request and its response, on missions of 10,000 and 100,000 tasks
//!   (the server started with the mission open and checked): document symbols, folding ranges,
//!   completion at several places (an action's name, a task reference before and after typing,
//!   a memory label, an element name, an attribute name), hover, definition, references and
//!   document highlights (of a task and of a label), prepareRename and rename of a task, and
//!   workspace symbols. Each answer is checked once before it is timed, so that what is timed
//!   is a real answer, not an error. The time is until the response's last byte is read and
//!   its envelope found (`Client::request_raw`): decoding the result into the client's own
//!   types is the editor's work, not the server's, and is left out.
//!
//! Run with `cargo bench --bench lsp` (`cargo bench --bench lsp -- request` for the requests
//! alone). `TML_LSP_BENCH_SERVER=/path/to/tmlc` times the requests of another build of `tmlc`
//! (an earlier commit's, for a before and after); requests it does not serve are skipped.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use serde_json::json;
use std::hint::black_box;
use std::time::{Duration, Instant};
use tml_compiler::compile::{Feasibility, Options, compile_source_in};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_test_support::{generate, lsp};

/// The server timed: this build's `tmlc`.
const TMLC: &str = env!("CARGO_BIN_EXE_tmlc");

const SIZES: [usize; 2] = [100, 10_000];

/// The mission sizes every request is timed on.
const REQUEST_SIZES: [usize; 2] = [10_000, 100_000];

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
                    &InputLimits::default(),
                    options,
                    Feasibility::WithoutWorld,
                );
                assert!(compiled.diagnostics.is_empty());
            })
        });

        let (mut client, _) =
            lsp::Client::initialized(TMLC, &dir, json!({}), json!({"debounceMs": 0}));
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

/// The 0-based line and UTF-16 column (the generated missions are ASCII) of the `nth` match of
/// `needle` (from the end when negative), moved `shift` bytes on.
fn position(text: &str, needle: &str, nth: isize, shift: usize) -> serde_json::Value {
    let found: Vec<usize> = text.match_indices(needle).map(|(i, _)| i).collect();
    let at = if nth < 0 {
        found[found.len() - nth.unsigned_abs()]
    } else {
        found[nth as usize]
    } + shift;
    let line = text[..at].matches('\n').count();
    let character = at - text[..at].rfind('\n').map_or(0, |i| i + 1);
    json!({"line": line, "character": character})
}

/// The requests timed: (name, method, params, what a real answer holds at least).
fn requests(text: &str, uri: &str) -> Vec<(&'static str, &'static str, serde_json::Value, usize)> {
    let doc = json!({"uri": uri});
    let at = |needle: &str, nth: isize, shift: usize| json!({"textDocument": doc, "position": position(text, needle, nth, shift)});
    let with = |mut p: serde_json::Value, key: &str, value: serde_json::Value| {
        p[key] = value;
        p
    };
    let reference = "<condition currentTask=\"";
    // The task the event watches, by its own name.
    let watched = text[text.find(reference).unwrap() + reference.len()..]
        .split('"')
        .next()
        .unwrap()
        .rsplit('/')
        .next()
        .unwrap()
        .to_string();
    let task_name = format!("<task name=\"{watched}\"");
    let label_write = "label=\"start of section 0\"";
    vec![
        (
            "symbols",
            "textDocument/documentSymbol",
            json!({"textDocument": doc}),
            1,
        ),
        (
            "folding",
            "textDocument/foldingRange",
            json!({"textDocument": doc}),
            1,
        ),
        (
            "completion-action",
            "textDocument/completion",
            at("<action name=\"", -1, 14),
            10,
        ),
        (
            "completion-task",
            "textDocument/completion",
            at(reference, 0, reference.len()),
            10,
        ),
        (
            "completion-task-typed",
            "textDocument/completion",
            at(reference, 0, reference.len() + 12),
            1,
        ),
        (
            "completion-label",
            "textDocument/completion",
            at(label_write, -1, 7),
            1,
        ),
        (
            "completion-element",
            "textDocument/completion",
            at("<task name=\"Land\"", 0, 1),
            1,
        ),
        (
            "completion-attribute",
            "textDocument/completion",
            at("<task name=\"Land\"", 0, 6),
            1,
        ),
        (
            "hover-action",
            "textDocument/hover",
            at("<action name=\"", -1, 16),
            1,
        ),
        (
            "hover-task",
            "textDocument/hover",
            at(reference, 0, reference.len() + 2),
            1,
        ),
        (
            "definition-task",
            "textDocument/definition",
            at(reference, 0, reference.len() + 2),
            1,
        ),
        (
            "definition-label",
            "textDocument/definition",
            at(label_write, -1, 9),
            1,
        ),
        (
            "references-task",
            "textDocument/references",
            with(
                at(&task_name, 0, 13),
                "context",
                json!({"includeDeclaration": true}),
            ),
            2,
        ),
        (
            "references-label",
            "textDocument/references",
            with(
                at(label_write, 0, 9),
                "context",
                json!({"includeDeclaration": true}),
            ),
            2,
        ),
        (
            "highlight-task",
            "textDocument/documentHighlight",
            at(&task_name, 0, 13),
            2,
        ),
        (
            "highlight-label",
            "textDocument/documentHighlight",
            at(label_write, 0, 9),
            2,
        ),
        (
            "prepare-rename",
            "textDocument/prepareRename",
            at(&task_name, 0, 13),
            1,
        ),
        (
            "rename-task",
            "textDocument/rename",
            with(at(&task_name, 0, 13), "newName", json!("Watched group")),
            1,
        ),
        (
            "workspace-symbols",
            "workspace/symbol",
            json!({"query": "Group 7.3"}),
            1,
        ),
        (
            "formatting-formatted",
            "textDocument/formatting",
            json!({"textDocument": doc, "options": {"tabSize": 2, "insertSpaces": true}}),
            0,
        ),
    ]
}

/// How many items an answer holds (the entries of a list, 1 for anything else but `null`).
fn size(answer: &serde_json::Value) -> usize {
    let list = answer.get("items").unwrap_or(answer);
    match list {
        serde_json::Value::Null => 0,
        serde_json::Value::Array(a) => a.len(),
        _ => 1,
    }
}

fn requests_latency(c: &mut Criterion) {
    let mut group = c.benchmark_group("request");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    let dir = std::env::temp_dir().join(format!("tml-bench-requests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for tasks in REQUEST_SIZES {
        let text = generate::mission(tasks).text;
        let path = dir.join(format!("m{tasks}.xml"));
        // On disk too, for the workspace symbols of the folder.
        std::fs::write(&path, &text).unwrap();
        let program = std::env::var_os("TML_LSP_BENCH_SERVER").unwrap_or(TMLC.into());
        let client = lsp::Client::start(program, &dir);
        let (mut client, _) = lsp::Client::initialize(client, &dir, json!({}), json!({}));
        let uri = lsp::url(&path);
        client.open(&uri, &text);
        assert!(client.diagnostics(&uri, Some(1)).is_empty());
        // The same mission with no indentation: formatting re-lays every line.
        let flat: String = text
            .lines()
            .map(|l| format!("{}\n", l.trim_start()))
            .collect();
        let flat_uri = lsp::url(&dir.join(format!("m{tasks}-flat.xml")));
        client.open(&flat_uri, &flat);
        let mut requests = requests(&text, &uri);
        requests.push((
            "formatting-flat",
            "textDocument/formatting",
            json!({"textDocument": {"uri": flat_uri}, "options": {"tabSize": 2, "insertSpaces": true}}),
            1,
        ));
        for (name, method, params, least) in requests {
            let answer = client.request(method, params.clone());
            match &answer {
                Err(e) if e["code"] == -32601 => {
                    eprintln!("request/{name}/{tasks}: not served");
                    continue;
                }
                _ => {}
            }
            let answer = answer.unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(size(&answer) >= least, "{name}: {answer}");
            let bytes = client.request_raw(method, params.clone()).unwrap().len();
            eprintln!(
                "request/{name}/{tasks}: {} items, {bytes} bytes",
                size(&answer)
            );
            group.bench_function(BenchmarkId::new(name, tasks), |b| {
                b.iter(|| {
                    let answer = client.request_raw(method, params.clone());
                    client.seen.clear();
                    answer
                })
            });
        }
        client.shutdown();
        std::fs::remove_file(&path).unwrap();
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, latency, requests_latency);
criterion_main!(benches);
