//! The VM's cost per step and the loader's cost per kilobyte, against the reference interpreter
//! in the same run (`docs/performance.md`, "The VM").
//!
//! - `vm/idle` and `interp/idle`: the IMAV 2016 mission held in `Explore building` (its action
//!   never ends), so every handler is armed and none fires: each step reads the status and
//!   evaluates every event's guard. The VM is timed one step at a time; both are also timed over
//!   a whole run of 10 000 idle steps, the only way the interpreter can be driven.
//! - `vm/busy` and `interp/busy`: every action is done one step after it is requested, so each
//!   step ends an action, walks the tree to the next leaf and requests it; a whole run to the
//!   mission's end, per step.
//! - `load`: `tml_runtime::load` (decode and verify) of the shipped missions' files and of
//!   generated missions of 10^3 to 10^5 tasks, per byte.
//!
//! Both sides see the same observations (numbers 50, yes/no parameters `no`), and every run's
//! end is asserted, so the two measure the same work. Run with `cargo bench --bench vm`.

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use tml_compiler::back::{self, DebugInput};
use tml_compiler::compile::{Options, compile_source};
use tml_compiler::interp::{self, Entry, Environment, Observation, ParamValue};
use tml_compiler::ir::{self, Module};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::{self, Profile};
use tml_runtime::program::{NONE, Outcome, ParamType, Program};
use tml_runtime::vm::{CallRef, Machine, ParamRef, Status, StepResult, Vehicle};
use tml_runtime::{Verified, binary};
use tml_test_support::generate;

const IDLE_STEPS: u64 = 10_000;
const HELD_ACTION: &str = "EXPLORE_SPACE";

/// The VM's vehicle: every action done at the first status read after its request, except
/// `held`, which runs forever; numbers 50, yes/no `false`, others without a value.
struct Steady {
    held: u32,
    last: u32,
    values: Vec<Option<ParamRef<'static>>>,
}

impl Steady {
    fn new(program: &Program, held: u32) -> Steady {
        let values = program
            .vocabulary
            .parameters
            .iter()
            .map(|p| match p.ty {
                ParamType::Number => Some(ParamRef::Number(50.0)),
                ParamType::Bool => Some(ParamRef::Bool(false)),
                _ => None,
            })
            .collect();
        Steady {
            held,
            last: NONE,
            values,
        }
    }
}

impl Vehicle for Steady {
    fn request(&mut self, call: CallRef<'_>) {
        self.last = call.action();
    }
    fn cancel(&mut self) {}
    fn status(&mut self) -> Status {
        if self.last == self.held {
            Status::Running
        } else {
            Status::Done
        }
    }
    fn set_skill(&mut self, _: u32, _: bool) {}
    fn parameter(&self, parameter: u32) -> Option<ParamRef<'_>> {
        self.values[parameter as usize]
    }
    fn position(&mut self) -> [f64; 3] {
        [1.0, 2.0, 3.0]
    }

    fn behaviors(&self) -> &[tml_runtime::behavior::Behavior] {
        &tml_runtime::behavior::Behavior::ALL
    }
}

/// The interpreter's environment with the same observations: done up to step `done_until`,
/// running after it.
struct Fixed {
    done_until: u64,
    done: interp::Status,
    running: interp::Status,
    values: Vec<Option<ParamValue>>,
}

impl Fixed {
    fn new(profile: &Profile, done_until: u64) -> Fixed {
        let values = profile
            .parameters
            .iter()
            .map(|p| match p.ty {
                profile::ParamType::Number => Some(ParamValue::Number(50.0)),
                profile::ParamType::Bool => Some(ParamValue::Bool(false)),
                _ => None,
            })
            .collect();
        Fixed {
            done_until,
            done: interp::Status::Done,
            running: interp::Status::Running,
            values,
        }
    }
}

impl Environment for Fixed {
    fn observe(&mut self, step: u64) -> Observation<'_> {
        Observation {
            status: if step <= self.done_until {
                &self.done
            } else {
                &self.running
            },
            values: &self.values,
        }
    }
}

fn compile(xml: &str, profile: &Profile, limits: &InputLimits) -> Module {
    compile_source(xml, profile, limits, Options::default())
        .module
        .expect("the mission compiles")
}

/// The file `tmlc` writes for a mission, with its debug section.
fn bin(module: &Module, profile: &Profile, xml: &str) -> Vec<u8> {
    let debug = DebugInput {
        file: "mission.xml",
        source: xml,
    };
    binary::write(&back::emit(module, profile, Some(&debug)))
}

/// Steps until the machine's result is not `Running`, or `max` steps after step 0; the steps
/// run and the result.
fn run_vm(machine: &mut Machine<'_>, vehicle: &mut Steady, max: u64) -> (u64, StepResult) {
    let mut steps = 0;
    loop {
        let result = machine.step(vehicle, &mut ());
        if result != StepResult::Running || steps == max {
            return (steps, result);
        }
        steps += 1;
    }
}

/// A machine at the first idle step: the held action requested, every handler armed.
fn idle_machine<'v>(verified: &'v Verified, held: u32) -> (Machine<'v>, Steady, u64) {
    let mut machine = Machine::new(verified);
    let mut vehicle = Steady::new(verified.program(), held);
    while vehicle.last != held {
        assert_eq!(machine.step(&mut vehicle, &mut ()), StepResult::Running);
    }
    let at = machine.step_index().expect("stepped");
    (machine, vehicle, at)
}

fn steps(c: &mut Criterion) {
    let profile = Profile::builtin();
    let limits = InputLimits::default();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/missions/imav2016.xml");
    let xml = std::fs::read_to_string(path).expect("missions/imav2016.xml");
    let module = compile(&xml, &profile, &limits);
    let verified = tml_runtime::load(&bin(&module, &profile, &xml)).expect("it loads");
    let program = verified.program();
    let held = program
        .vocabulary
        .actions
        .iter()
        .position(|a| a.name.is(HELD_ACTION))
        .expect("the mission explores") as u32;
    let held_id = profile
        .find_action(HELD_ACTION)
        .expect("in the profile")
        .id();

    // The same runs on both sides, checked once: the interpreter holds the same action from
    // the same step, and both complete the busy run at the same step.
    let (_, _, idle_from) = idle_machine(&verified, held);
    let trace = interp::run_in(
        &module,
        &profile,
        &mut Fixed::new(&profile, idle_from),
        idle_from + IDLE_STEPS,
    );
    assert_eq!(trace.end(), Some(interp::End::StepLimit));
    let last = trace.entries.iter().rev().find_map(|e| match e {
        Entry::Request { step, action, .. } => Some((*step, action.0)),
        _ => None,
    });
    assert_eq!(last, Some((idle_from, held_id)), "the same action held");
    let busy = interp::run_in(
        &module,
        &profile,
        &mut Fixed::new(&profile, u64::MAX),
        1_000,
    );
    let Some(Entry::End {
        step: busy_steps,
        end: interp::End::Outcome(ir::Outcome::Completed),
    }) = busy.entries.last().cloned()
    else {
        panic!("the busy run completes: {:?}", busy.end());
    };
    let mut machine = Machine::new(&verified);
    let (vm_steps, result) = run_vm(&mut machine, &mut Steady::new(program, NONE), 1_000);
    assert_eq!(
        (vm_steps, result),
        (busy_steps, StepResult::Ended(Outcome::Completed))
    );

    eprintln!(
        "imav2016: {HELD_ACTION} requested at step {idle_from}; the busy run completes at step \
         {busy_steps}"
    );
    let mut group = c.benchmark_group("idle step");
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(4));
    group.throughput(Throughput::Elements(1));
    group.bench_function("vm", |b| {
        let (mut machine, mut vehicle, _) = idle_machine(&verified, held);
        b.iter(|| machine.step(black_box(&mut vehicle), &mut ()));
        assert_eq!(machine.result(), StepResult::Running);
    });
    group.finish();

    let mut group = c.benchmark_group("idle run");
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(4));
    group.throughput(Throughput::Elements(idle_from + IDLE_STEPS));
    group.bench_function("vm", |b| {
        b.iter(|| {
            let mut machine = Machine::new(&verified);
            let mut vehicle = Steady::new(program, held);
            let (steps, _) = run_vm(&mut machine, &mut vehicle, idle_from + IDLE_STEPS);
            assert_eq!(steps, idle_from + IDLE_STEPS);
        })
    });
    group.bench_function("interp", |b| {
        b.iter(|| {
            let mut env = Fixed::new(&profile, idle_from);
            interp::run_in(&module, &profile, &mut env, idle_from + IDLE_STEPS)
        })
    });
    group.finish();

    let mut group = c.benchmark_group("busy run");
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(4));
    group.throughput(Throughput::Elements(busy_steps + 1));
    group.bench_function("vm", |b| {
        b.iter(|| {
            let mut machine = Machine::new(&verified);
            let mut vehicle = Steady::new(program, NONE);
            run_vm(&mut machine, &mut vehicle, 1_000)
        })
    });
    group.bench_function("vm (machine made outside)", |b| {
        b.iter_batched_ref(
            || (Machine::new(&verified), Steady::new(program, NONE)),
            |(machine, vehicle)| run_vm(machine, vehicle, 1_000),
            BatchSize::SmallInput,
        )
    });
    group.bench_function("interp", |b| {
        b.iter(|| {
            let mut env = Fixed::new(&profile, u64::MAX);
            interp::run_in(&module, &profile, &mut env, 1_000)
        })
    });
    group.finish();
}

fn load(c: &mut Criterion) {
    let profile = Profile::builtin();
    let limits = InputLimits::default();
    let mut files = Vec::new();
    for name in ["imav2016", "search_5_1"] {
        let path = format!("{}/missions/{name}.xml", env!("CARGO_MANIFEST_DIR"));
        let xml = std::fs::read_to_string(path).expect("a shipped mission");
        let module = compile(&xml, &profile, &limits);
        let bytes = bin(&module, &profile, &xml);
        let stripped = binary::write(&binary::strip(&binary::read(&bytes).expect("it reads")));
        files.push((name.to_string(), bytes));
        files.push((format!("{name} stripped"), stripped));
    }
    for n in [1_000, 10_000, 100_000] {
        let xml = generate::mission(n).text;
        let module = compile(&xml, &profile, &limits);
        files.push((format!("generated {n}"), bin(&module, &profile, &xml)));
    }
    let mut group = c.benchmark_group("load");
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(3));
    for (name, bytes) in &files {
        if bytes.len() > 1 << 20 {
            group.sample_size(20);
        }
        group.throughput(Throughput::Bytes(bytes.len() as u64));
        group.bench_with_input(
            BenchmarkId::from_parameter(format!("{name} ({} B)", bytes.len())),
            bytes,
            |b, bytes| b.iter(|| tml_runtime::load(black_box(bytes)).expect("it loads")),
        );
    }
    group.finish();
}

criterion_group!(benches, steps, load);
criterion_main!(benches);
