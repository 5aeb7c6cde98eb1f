//! How checking scales, against bare XML tokenization of the same bytes.
//!
//! For missions of 10^3 to 10^6 tasks (generated once per size by `tml_test_support::generate`:
//! nested compounds, leaves with GO_TO_POINT points, WAIT durations, rotations, moves, flips,
//! memorized points flown back to, skills, conditions, and an event handling with a
//! `currentTask` reference), three groups:
//! - `tokenize/N`: quick-xml alone, configured as the parser configures it, reading every event
//!   to the end and iterating every attribute (the floor any XML front end pays);
//! - `parse/N`: the element tree with spans (`syntax::parse`);
//! - `check/N`: the whole front end (`check::check_source`), tree, names, types, references,
//!   labels and the checked mission.
//!
//! Every run asserts its result (event and attribute counts, no diagnostic, every task checked)
//! so that a broken fast path cannot pass for a fast one. Run with
//! `cargo bench -p tml-compiler --bench check`; figures are in `docs/performance.md`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use quick_xml::events::Event;
use quick_xml::reader::Reader;
use std::hint::black_box;
use std::time::Duration;
use tml_compiler::check;
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_compiler::syntax;
use tml_test_support::generate;

const SIZES: [usize; 4] = [1_000, 10_000, 100_000, 1_000_000];

/// What bare tokenization counts: start and self-closed tags, all events, attributes.
#[derive(Debug, PartialEq, Eq)]
struct Counts {
    elements: usize,
    events: usize,
    attributes: usize,
    value_bytes: usize,
}

/// quick-xml with the parser's configuration: every event read, every attribute iterated.
fn tokenize(text: &str) -> Counts {
    let mut reader = Reader::from_str(text);
    let config = reader.config_mut();
    config.trim_text(false);
    config.check_end_names = false;
    config.expand_empty_elements = false;
    let mut counts = Counts {
        elements: 0,
        events: 0,
        attributes: 0,
        value_bytes: 0,
    };
    loop {
        let event = reader.read_event().expect("the generated mission is XML");
        counts.events += 1;
        match event {
            Event::Start(tag) | Event::Empty(tag) => {
                counts.elements += 1;
                for attr in tag.attributes().with_checks(false) {
                    let attr = attr.expect("attributes are well formed");
                    counts.attributes += 1;
                    counts.value_bytes += black_box(attr.value.len());
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    counts
}

fn benches(c: &mut Criterion) {
    let profile = Profile::builtin();
    // The 10^6-task mission is about 150 MB, past the 64 MiB file limit: lift it so that every
    // size is checked the same way.
    let limits = InputLimits {
        max_file_bytes: usize::MAX,
        ..InputLimits::DEFAULT
    };
    for n in SIZES {
        let generated = generate::mission(n);
        let text = generated.text.as_str();

        // The result every timed run must give.
        let expected = tokenize(text);
        assert_eq!(expected.elements, generated.elements);
        assert_eq!(expected.attributes, generated.attributes);
        let checked = check::check_source(text, &profile, &limits);
        assert!(
            checked.diagnostics.is_empty(),
            "the generated mission of {n} tasks is clean"
        );
        let mission = checked.mission.expect("a clean mission is checked");
        assert_eq!(mission.tasks.len(), n);
        assert_eq!(mission.events.len(), 3);
        drop(mission);

        let big = n >= 100_000;
        let configure = |group: &mut criterion::BenchmarkGroup<'_, _>| {
            group.throughput(Throughput::Bytes(text.len() as u64));
            if big {
                group.sample_size(10);
                group.warm_up_time(Duration::from_secs(1));
                group.measurement_time(Duration::from_secs(if n >= 1_000_000 { 30 } else { 8 }));
            } else {
                group.sample_size(30);
                group.warm_up_time(Duration::from_secs(1));
                group.measurement_time(Duration::from_secs(4));
            }
        };

        let mut group = c.benchmark_group("tokenize");
        configure(&mut group);
        group.bench_with_input(BenchmarkId::from_parameter(n), text, |b, text| {
            b.iter(|| {
                let counts = tokenize(black_box(text));
                assert_eq!(counts, expected);
            })
        });
        group.finish();

        let mut group = c.benchmark_group("parse");
        configure(&mut group);
        group.bench_with_input(BenchmarkId::from_parameter(n), text, |b, text| {
            b.iter(|| {
                let (doc, diagnostics) = syntax::parse(black_box(text), &limits);
                assert!(diagnostics.is_empty());
                assert_eq!(doc.elements.len(), generated.elements);
                doc
            })
        });
        group.finish();

        let mut group = c.benchmark_group("check");
        configure(&mut group);
        group.bench_with_input(BenchmarkId::from_parameter(n), text, |b, text| {
            b.iter(|| {
                let checked = check::check_source(black_box(text), &profile, &limits);
                assert!(checked.diagnostics.is_empty());
                let mission = checked.mission.expect("clean");
                assert_eq!(mission.tasks.len(), n);
                mission
            })
        });
        group.finish();
    }
}

criterion_group!(check_benches, benches);
criterion_main!(check_benches);
