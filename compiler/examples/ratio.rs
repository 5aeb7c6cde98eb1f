//! Checking against bare tokenization, run after run, with allocations counted: a quick,
//! interleaved complement to the criterion benchmark (`docs/performance.md`).
//!
//! `cargo run --release -p tml-compiler --example ratio -- TASKS [RUNS]`

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use tml_test_support::generate;

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Relaxed);
        unsafe { System.realloc(p, l, n) }
    }
}
#[global_allocator]
static A: Counting = Counting;
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("usage: ratio TASKS [RUNS]");
    let text = generate::mission(n).text;
    let profile = tml_compiler::profile::Profile::builtin();
    let limits = tml_compiler::limits::InputLimits {
        max_file_bytes: usize::MAX,
        ..Default::default()
    };
    let mut best = [f64::MAX; 3];
    for _ in 0..std::env::args().nth(2).map_or(5, |s| s.parse().unwrap()) {
        let a0 = ALLOCS.load(Relaxed);
        let t = std::time::Instant::now();
        let mut r = quick_xml::reader::Reader::from_str(&text);
        let mut k = 0usize;
        loop {
            match r.read_event().unwrap() {
                quick_xml::events::Event::Eof => break,
                quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e) => {
                    for a in e.attributes().with_checks(false) {
                        k += a.unwrap().value.len();
                    }
                }
                _ => {}
            }
        }
        let tok = t.elapsed();
        let t = std::time::Instant::now();
        let (doc, _) = tml_compiler::syntax::parse(&text, &limits);
        let parse = t.elapsed();
        drop(doc);
        let a1 = ALLOCS.load(Relaxed);
        let t = std::time::Instant::now();
        let c = tml_compiler::check::check_source(&text, &profile, &limits);
        let check = t.elapsed();
        let a2 = ALLOCS.load(Relaxed);
        assert!(c.diagnostics.is_empty());
        for (b, t) in best.iter_mut().zip([tok, parse, check]) {
            *b = b.min(t.as_secs_f64());
        }
        drop(c);
        eprintln!(
            "tok {tok:?} parse {parse:?} check {check:?} ratio {:.2} allocs/task parse {:.1} check {:.1} {k}",
            check.as_secs_f64() / tok.as_secs_f64(),
            (a1 - a0) as f64 / n as f64,
            (a2 - a1) as f64 / n as f64
        );
    }
    println!(
        "{n} tasks, minimum of the runs: tokenize {:.3} ms, parse {:.3} ms ({:.2}x), check {:.3} ms ({:.2}x), {:.3} us per task",
        best[0] * 1e3,
        best[1] * 1e3,
        best[1] / best[0],
        best[2] * 1e3,
        best[2] / best[0],
        best[2] * 1e6 / n as f64
    );
}
