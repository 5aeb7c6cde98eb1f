//! The simulator's speed: whole flights of the VM and the simulator in lockstep, as `tmlrt --sim`
//! flies them (without its trace), in simulated seconds per wall second (`docs/performance.md`,
//! "The simulator").
//!
//! - `straight/empty_room`: the section 5.1 search without AVOID_OBSTACLES in the empty room:
//!   no path planning, every leg a straight line.
//! - `planned/pole`: the search as shipped, around the pole: every leg planned (A* on the grid).
//! - `planned/imav2016`: the IMAV 2016 mission in its arena: planned legs, the sweep, the items.
//!
//! Throughput is in ticks (1/100 s): criterion's `elem/s` divided by 100 is simulated seconds per
//! wall second. Every flight's end is asserted. Run with `cargo bench --bench sim`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use tml_compiler::compile::{Options, compile_source};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_runtime::Verified;
use tml_runtime::flight::{self, Finish, Limit};
use tml_runtime::program::Outcome;
use tml_runtime::vm::Machine;
use tml_sim::Sim;
use tml_vehicle::world::{self, World};

fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR")))
        .unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn compile(xml: &str) -> Verified {
    let profile = Profile::builtin();
    let compiled = compile_source(xml, &profile, &InputLimits::default(), Options::default());
    let module = compiled.module.expect("the mission compiles");
    tml_runtime::verify(tml_compiler::back::emit(&module, &profile, None)).expect("verifies")
}

fn world_file(path: &str) -> World {
    world::parse(&read(path)).expect("the world parses")
}

/// One flight to the mission's end: its outcome and the ticks flown.
fn fly(world: &World, verified: &Verified) -> (Outcome, u64) {
    let mut sim = Sim::new(world, verified.program(), 0);
    let mut machine = Machine::new(verified);
    let Ok(finish) = flight::fly(&mut machine, &mut sim, Limit::Until(u64::MAX), &mut ());
    match finish {
        Finish::Outcome(o) => (o, sim.ticks()),
        other => panic!("{other:?}: {:?}", sim.fault()),
    }
}

fn scenario(c: &mut Criterion, group: &str, name: &str, world: &World, verified: &Verified) {
    let (outcome, ticks) = fly(world, verified);
    assert_eq!(outcome, Outcome::Completed, "{group}/{name}");
    let mut g = c.benchmark_group(group);
    g.throughput(Throughput::Elements(ticks));
    g.bench_function(name, |b| b.iter(|| black_box(fly(world, verified))));
    g.finish();
}

fn benches(c: &mut Criterion) {
    let search = read("missions/search_5_1.xml");
    let straight = search.replace("<skill name=\"AVOID_OBSTACLES\"/>", "");
    let empty = world_file("missions/worlds/empty_room.toml");
    scenario(c, "straight", "empty_room", &empty, &compile(&straight));
    let planned = compile(&search);
    scenario(c, "planned", "pole", &world::default_world(), &planned);
    let imav = compile(&read("missions/imav2016.xml"));
    let arena = world_file("missions/imav_world.toml");
    scenario(c, "planned", "imav2016", &arena, &imav);
}

criterion_group! {
    name = sim;
    // criterion's plots need fonts the machine may lack; the figures are the text report.
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(sim);
