//! The formatter against parsing the same text, run after run (`docs/performance.md`): a
//! generated mission (canonical already) and the same mission on one line with its tasks'
//! children out of order, so that every element is re-laid and many are moved.
//!
//! `cargo run --release -p tml-compiler --example format -- TASKS [RUNS]`

use std::time::Instant;
use tml_compiler::format;
use tml_compiler::limits::InputLimits;
use tml_compiler::syntax;
use tml_test_support::generate;

/// The mission on one line, the skills, repeats and parameter conditions of the mission, of
/// every task and of every event moved after its other children (the formatter moves them back; a condition on a
/// label stays, which the formatter would not move).
fn scrambled(canonical: &str) -> String {
    let mut out = String::with_capacity(canonical.len());
    let mut held: Vec<Vec<&str>> = Vec::new();
    for line in canonical.lines().map(str::trim) {
        let order_free = line.starts_with("<skill")
            || line.starts_with("<repeat")
            || (line.starts_with("<condition") && !line.contains("label="));
        if order_free && let Some(top) = held.last_mut() {
            top.push(line);
            continue;
        }
        if line == "</task>" || line == "</event>" || line == "</mission>" {
            for h in held.pop().unwrap_or_default() {
                out.push_str(h);
            }
        }
        out.push_str(line);
        // The prolog keeps its lines: a comment on the line before would end that line.
        if line.starts_with("<?") || line.starts_with("<!--") {
            out.push('\n');
        }
        let container = ["<task", "<event ", "<mission"];
        if container.iter().any(|c| line.starts_with(c)) && !line.ends_with("/>") {
            held.push(Vec::new());
        }
    }
    out.push('\n');
    out
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args
        .next()
        .and_then(|s| s.parse().ok())
        .expect("usage: format TASKS [RUNS]");
    let runs: usize = args.next().map_or(7, |s| s.parse().unwrap());
    let canonical = generate::mission(n).text;
    let messy = scrambled(&canonical);
    if std::env::var_os("FORMAT_DUMP").is_some() {
        std::fs::write("/tmp/canonical.xml", &canonical).unwrap();
        std::fs::write("/tmp/messy.xml", &messy).unwrap();
        std::fs::write("/tmp/formatted.xml", format::format(&messy).unwrap()).unwrap();
    }
    assert!(
        format::format(&messy).as_deref() == Ok(canonical.as_str()),
        "the scrambled mission does not format back to the generated one"
    );
    let mut best = [f64::MAX; 4];
    for _ in 0..runs {
        let mut times = [0.0; 4];
        for (i, text) in [&canonical, &messy].into_iter().enumerate() {
            let t = Instant::now();
            let (doc, _) = syntax::parse(text, &InputLimits::DEFAULT);
            times[2 * i] = t.elapsed().as_secs_f64();
            assert!(doc.well_formed);
            drop(doc);
            let t = Instant::now();
            let out = format::format(text).unwrap();
            times[2 * i + 1] = t.elapsed().as_secs_f64();
            assert_eq!(out.len(), canonical.len());
        }
        for (b, t) in best.iter_mut().zip(times) {
            *b = b.min(t);
        }
    }
    println!(
        "{n} tasks ({} bytes; scrambled {} bytes), minimum of {runs} runs: canonical: parse {:.3} ms, format {:.3} ms ({:.2}x); scrambled: parse {:.3} ms, format {:.3} ms ({:.2}x); format {:.3} us per task",
        canonical.len(),
        messy.len(),
        best[0] * 1e3,
        best[1] * 1e3,
        best[1] / best[0],
        best[2] * 1e3,
        best[3] * 1e3,
        best[3] / best[2],
        best[3] * 1e6 / n as f64,
    );
}
