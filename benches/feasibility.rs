//! The compile-time feasibility checks' cost (`docs/performance.md`, "Feasibility checks"):
//! `tml_compiler::feasibility::check` on generated missions of 10^2, 10^3 and 10^4 actions in
//! the default world, against the front end and middle end on the same mission in the same run.
//!
//! - `check/N`: the checks alone on the unoptimized module (compiled once, outside the timing),
//!   as `tmlc --world` runs them: each on a fresh thread, so that the planner's cache of paths
//!   (one per thread) starts empty, as in a run of `tmlc`; the thread's start is not timed.
//! - `compile/N`: `compile_source_in` with `Feasibility::Off`, the baseline: checking, lowering,
//!   the graph checks and the optimizer.
//!
//! The mission ([`mission`]): a take-off, sections of ten leaves, every other section with
//! AVOID_OBSTACLES (its legs planned, some around the pole), each section six GO_TO_POINT legs,
//! a MOVE up and a MOVE down, a ROTATE_YAW and a WAIT, then a landing; a low-battery handler
//! over the whole mission and one scoped to a section. The default world's drains (and the
//! profile's) are divided by 1000 so that 10^4 actions stay within the battery: every action
//! then does the same work and the mission is clean, which every iteration asserts.
//! Run with `cargo bench --bench feasibility`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::fmt::Write;
use std::hint::black_box;
use std::time::{Duration, Instant};
use tml_compiler::compile::{Compiled, Feasibility, Options, compile_source_in};
use tml_compiler::feasibility;
use tml_compiler::ir::Module;
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_vehicle::world::{World, default_world};

const SIZES: [usize; 3] = [100, 1_000, 10_000];
const LEAVES: usize = 10;
/// Legs flown straight stay in the north of the room, clear of the pole at (5, 3.8).
const NORTH: [[f64; 2]; 8] = [
    [1.5, 6.0],
    [3.0, 8.0],
    [4.5, 10.0],
    [6.0, 12.0],
    [7.5, 6.0],
    [1.5, 12.0],
    [6.0, 8.0],
    [3.0, 10.5],
];
/// Planned legs also go round the pole.
const POLE: [[f64; 2]; 4] = [[6.0, 4.0], [4.0, 4.0], [6.0, 3.5], [3.5, 3.6]];
const HEIGHTS: [f64; 3] = [1.0, 1.5, 2.0];

/// A small deterministic generator (xorshift64*): the same mission on every run.
struct Gen(u64);

impl Gen {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 33) as usize % n
    }
}

fn go(out: &mut String, [x, y]: [f64; 2], z: f64) {
    write!(
        out,
        "<action name=\"GO_TO_POINT\"><argument name=\"coordinates\" \
         value=\"({x:.1}, {y:.1}, {z:.1})\"/></action>"
    )
    .unwrap();
}

/// The leaf `j` of a section: what it does, from the generator.
fn leaf(out: &mut String, g: &mut Gen, avoid: bool, j: usize) {
    let z = HEIGHTS[g.below(HEIGHTS.len())];
    match j {
        // A section ends in the north, so the next one may fly straight from there.
        9 => go(out, NORTH[g.below(NORTH.len())], z),
        2 => out.push_str(
            "<action name=\"MOVE\"><argument name=\"direction\" value=\"up\"/>\
             <argument name=\"distance\" value=\"0.3\"/></action>",
        ),
        3 => out.push_str(
            "<action name=\"MOVE\"><argument name=\"direction\" value=\"down\"/>\
             <argument name=\"distance\" value=\"0.3\"/></action>",
        ),
        5 => {
            let angle = [0, 90, 180, -90][g.below(4)];
            write!(
                out,
                "<action name=\"ROTATE_YAW\"><argument name=\"orientation angle\" \
                 value=\"{angle}\"/></action>"
            )
            .unwrap();
        }
        7 => {
            out.push_str("<action name=\"WAIT\"><argument name=\"duration\" value=\"1\"/></action>")
        }
        _ if avoid && g.below(2) == 0 => go(out, POLE[g.below(POLE.len())], z),
        _ => go(out, NORTH[g.below(NORTH.len())], z),
    }
}

/// A mission of exactly `actions` actions (a multiple of ten, at least 20): the take-off, the
/// sections, the landing.
fn mission(actions: usize) -> String {
    let mut g = Gen(0x7e57_f3a5_1b1e_0001);
    let mut out = String::from(
        "<mission name=\"Generated\"><task name=\"Take off\"><action name=\"TAKE_OFF\"/></task>",
    );
    let leaves = actions - 2;
    let sections = leaves.div_ceil(LEAVES);
    for s in 0..sections {
        let avoid = s % 2 == 0;
        write!(out, "<task name=\"S{s}\">").unwrap();
        if avoid {
            out.push_str("<skill name=\"AVOID_OBSTACLES\"/>");
        }
        // The last section is short by the take-off and the landing.
        let n = LEAVES.min(leaves - s * LEAVES);
        for j in 0..n {
            let j = if j + 1 == n { 9 } else { j };
            write!(out, "<task name=\"S{s} L{j}\">").unwrap();
            leaf(&mut out, &mut g, avoid, j);
            out.push_str("</task>");
        }
        out.push_str("</task>");
    }
    out.push_str(
        "<task name=\"Land\"><action name=\"LAND\"/></task><event_handling>\
         <event name=\"Low battery\"><condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" \
         comparison=\"less than\" value=\"20\"/><action name=\"LAND\"/>\
         <termination mode=\"ABORT_MISSION\"/></event>\
         <event name=\"Back early\"><condition currentTask=\"S1\"/>\
         <condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" comparison=\"less than\" value=\"30\"/>\
         <action name=\"GO_TO_POINT\"><argument name=\"coordinates\" value=\"(4.0, 6.0, 1.0)\"/>\
         </action><action name=\"LAND\"/><termination mode=\"END_MISSION\"/></event>\
         </event_handling></mission>",
    );
    out
}

/// The default profile and world with every drain divided by 1000.
fn setting() -> (Profile, World) {
    let mut profile = Profile::builtin();
    let v = &mut profile.vehicle;
    v.drain_per_metre /= 1000.0;
    v.drain_per_second /= 1000.0;
    v.drain_per_skill_second /= 1000.0;
    v.drain_per_item_second /= 1000.0;
    let mut world = default_world();
    let b = &mut world.battery;
    b.per_metre /= 1000.0;
    b.per_second_airborne /= 1000.0;
    b.per_second_per_skill /= 1000.0;
    b.per_second_per_item /= 1000.0;
    (profile, world)
}

fn compile(text: &str, profile: &Profile, optimize: bool) -> Compiled {
    compile_source_in(
        text,
        profile,
        &InputLimits::default(),
        Options { optimize },
        Feasibility::Off,
    )
}

fn unoptimized(text: &str, profile: &Profile) -> Module {
    let compiled = compile(text, profile, false);
    assert_eq!(compiled.error_count(), 0, "{:?}", compiled.diagnostics);
    compiled.module.expect("the mission compiles")
}

/// One check as `tmlc` runs it, on a thread of its own: the planner's cache
/// (`tml_vehicle::feasibility::functions`, one per thread) starts empty. Only the check is timed.
fn cold(module: &Module, profile: &Profile, world: &World) -> Duration {
    std::thread::scope(|s| {
        s.spawn(|| {
            let start = Instant::now();
            let found = feasibility::check(black_box(module), profile, world);
            let took = start.elapsed();
            assert!(found.is_empty());
            took
        })
        .join()
        .expect("the check does not panic")
    })
}

fn benches(c: &mut Criterion) {
    let (profile, world) = setting();
    let mut g = c.benchmark_group("feasibility");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for n in SIZES {
        let text = mission(n);
        let module = unoptimized(&text, &profile);
        let found = feasibility::check(&module, &profile, &world);
        assert!(found.is_empty(), "the mission is clean: {found:?}");
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::new("check", n), &module, |b, m| {
            b.iter_custom(|iters| (0..iters).map(|_| cold(m, &profile, &world)).sum())
        });
        g.bench_with_input(BenchmarkId::new("compile", n), &text, |b, t| {
            b.iter(|| {
                let compiled = compile(black_box(t), &profile, true);
                assert!(compiled.module.is_some());
                compiled
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = feasibility;
    // criterion's plots need fonts the machine may lack; the figures are the text report.
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(feasibility);
