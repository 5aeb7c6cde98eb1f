//! The shipped missions allocate nothing per step on the VM: each is compiled, written, loaded
//! and run against generated scripts whose observations are computed before the run, with a
//! counting global allocator armed on this thread only while `flight::fly` runs.

mod support;

use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;
use std::convert::Infallible;
use tml_compiler::back;
use tml_compiler::compile::{Options, compile_source};
use tml_compiler::interp::{Environment, ParamValue, Status};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_runtime::flight::{self, Limit, Observer, Stepped};
use tml_runtime::program::{NONE, Source};
use tml_runtime::vm::{self, CallRef, Machine, ParamRef, Vehicle, VmEvent};
use tml_test_support::{counting, random_mission};

#[global_allocator]
static ALLOCATOR: counting::Counting = counting::Counting;

/// One step's observation in the program's indices.
struct Observed {
    status: vm::Status,
    values: Vec<Option<Owned>>,
}

enum Owned {
    Number(f64),
    Set(Vec<f64>),
    Enum(u32),
    Bool(bool),
}

struct Replay {
    steps: Vec<Observed>,
    at: usize,
}

impl Vehicle for Replay {
    fn request(&mut self, _: CallRef<'_>) {}
    fn cancel(&mut self) {}
    fn status(&mut self) -> vm::Status {
        self.steps[self.at].status
    }
    fn set_skill(&mut self, _: u32, _: bool) {}
    fn parameter(&self, parameter: u32) -> Option<ParamRef<'_>> {
        Some(
            match self.steps[self.at].values[parameter as usize].as_ref()? {
                Owned::Number(x) => ParamRef::Number(*x),
                Owned::Set(items) => ParamRef::Set(items),
                Owned::Enum(v) => ParamRef::Enum(*v),
                Owned::Bool(b) => ParamRef::Bool(*b),
            },
        )
    }
    fn position(&mut self) -> [f64; 3] {
        [1.0, 2.0, 3.0]
    }

    fn behaviors(&self) -> &[tml_runtime::behavior::Behavior] {
        &tml_runtime::behavior::Behavior::ALL
    }
}

impl Stepped for Replay {
    fn step(&self) -> u64 {
        self.at as u64
    }
    fn next_step(&mut self) {
        self.at += 1;
    }
    /// One step a second.
    fn time(&self) -> f64 {
        self.at as f64
    }
    fn here(&self) -> [f64; 3] {
        [1.0, 2.0, 3.0]
    }
}

/// Counts the steps and the events.
#[derive(Default)]
struct Count {
    steps: u64,
    events: u64,
}

impl Observer<Replay> for Count {
    type Error = Infallible;

    fn begin(&mut self, _: &mut Replay) -> Result<(), Infallible> {
        self.steps += 1;
        Ok(())
    }

    fn event(&mut self, _: u64, _: VmEvent<'_>) {
        self.events += 1;
    }
}

const STEPS: usize = 400;

#[test]
fn shipped_missions_allocate_nothing_per_step() {
    counting::arm();
    drop(std::hint::black_box(vec![1u8]));
    counting::disarm();
    assert_eq!(counting::take(), 1, "the counter counts");
    let profile = Profile::builtin();
    let mut runner = TestRunner::deterministic();
    let strategy = random_mission::script();
    let mut steps = 0u64;
    for name in ["imav2016.xml", "search_5_1.xml"] {
        let xml = std::fs::read_to_string(support::root().join("missions").join(name))
            .expect("a shipped mission");
        let module = compile_source(&xml, &profile, &InputLimits::default(), Options::default())
            .module
            .expect("it compiles");
        let bytes = tml_runtime::binary::write(&back::emit(&module, &profile, None));
        let verified = tml_runtime::load(&bytes).expect("it loads");
        let program = verified.program();
        let parameters = &program.vocabulary.parameters;
        let ids: Vec<Option<u32>> = parameters
            .iter()
            .map(|p| {
                profile
                    .parameters
                    .iter()
                    .position(|f| p.name.is(&f.name))
                    .map(|i| i as u32)
            })
            .collect();
        let reasons = parameters
            .iter()
            .find(|p| p.source == Source::ActionFailure)
            .map_or_else(Vec::new, |p| p.values.clone());
        for _ in 0..16 {
            let script = strategy.new_tree(&mut runner).expect("a script").current();
            let mut env = script.environment(&profile);
            let observed = (0..=STEPS as u64)
                .map(|step| {
                    let o = env.observe(step);
                    let status = match o.status {
                        Status::Running => vm::Status::Running,
                        Status::Done => vm::Status::Done,
                        Status::Failed(word) => vm::Status::Failed(
                            reasons
                                .iter()
                                .position(|r| r.is(word))
                                .map_or(NONE, |i| i as u32),
                        ),
                    };
                    let values = ids
                        .iter()
                        .zip(parameters)
                        .map(|(id, def)| {
                            Some(match o.values[(*id)? as usize].as_ref()? {
                                ParamValue::Number(x) => Owned::Number(*x),
                                ParamValue::Set(items) => Owned::Set(items.clone()),
                                ParamValue::Bool(b) => Owned::Bool(*b),
                                ParamValue::Enum(i) => {
                                    let word = &profile.parameters[(*id)? as usize].values[*i];
                                    Owned::Enum(def.values.iter().position(|v| v.is(word))? as u32)
                                }
                            })
                        })
                        .collect();
                    Observed { status, values }
                })
                .collect();
            let mut vehicle = Replay {
                steps: observed,
                at: 0,
            };
            let mut machine = Machine::new(&verified);
            let mut count = Count::default();
            counting::arm();
            let limit = Limit::Steps(STEPS as u64);
            let Ok(_) = flight::fly(&mut machine, &mut vehicle, limit, &mut count);
            counting::disarm();
            assert!(count.events > 0);
            steps += count.steps;
        }
    }
    assert_eq!(counting::count(), 0, "allocations in {steps} steps");
    assert!(steps > 100, "{steps} steps");
}
