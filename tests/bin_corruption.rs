//! Corrupted `.bin` files of the shipped missions never make the runtime panic or hang: every
//! single-bit flip and every truncation of every mission in `missions/` and `missions/defects/`
//! (compiled, emitted with and without the debug section, written) is either refused by
//! `tml_runtime::load`, with an offset inside the file, or verified and then run on the VM to a
//! terminal state within a step limit, against two deterministic vehicles.
//!
//! As stored, the checksum and the header refuse almost everything, so the same flips and
//! truncations are also tried with the header's length and CRC-32 made to agree with the
//! corrupted bytes: then the decoder, the verifier and the VM meet every corrupted field. Every
//! case runs under `catch_unwind`, so a panic is reported with the file, the variant and the bit.

mod support;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::time::Instant;
use tml_compiler::back::{self, DebugInput};
use tml_compiler::compile::{Options, compile_source};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_runtime::binary::{self, HEADER_LEN};
use tml_runtime::flight::{self, Finish, Limit, Stepped};
use tml_runtime::program::{ParamType, Program, Termination};
use tml_runtime::vm::{ArgRef, CallRef, Machine, ParamRef, Status, Vehicle};

/// The most steps a corrupted program is run for (after step 0).
const STEP_LIMIT: u64 = 10_000;

/// One `.bin` under test.
struct Sample {
    name: String,
    bytes: Vec<u8>,
    /// How much it can loop as emitted.
    loops: Loops,
}

/// What lets a program loop: its largest `repeat`, and how many of its events repeat or jump.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Loops {
    repeat: u32,
    backwards: usize,
}

fn loops(program: &Program) -> Loops {
    Loops {
        repeat: program.states.iter().map(|s| s.repeat).max().unwrap_or(0),
        backwards: program
            .events
            .iter()
            .filter(|e| matches!(e.termination, Termination::Repeat(_) | Termination::Jump(_)))
            .count(),
    }
}

/// Whether a corrupted program can loop more than its original: a raised repeat count, or an
/// event turned into a repeat or a jump.
fn loops_more(corrupted: Loops, original: Loops) -> bool {
    corrupted.repeat > original.repeat || corrupted.backwards > original.backwards
}

fn mission_files(dir: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(support::root().join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .collect();
    files.sort();
    files
}

/// Each mission of `dir`, compiled and written with the debug section and stripped.
fn samples(dir: &str) -> Vec<Sample> {
    let profile = Profile::builtin();
    let mut out = Vec::new();
    for path in mission_files(dir) {
        let xml = std::fs::read_to_string(&path).expect("a mission");
        let module = compile_source(&xml, &profile, &InputLimits::default(), Options::default())
            .module
            .unwrap_or_else(|| panic!("{} compiles", path.display()));
        let file = path.file_name().expect("a name").to_string_lossy();
        let debug = DebugInput {
            file: &file,
            source: &xml,
        };
        let program = back::emit(&module, &profile, Some(&debug));
        for (variant, program) in [("debug", &program), ("stripped", &binary::strip(&program))] {
            let bytes = binary::write(program);
            tml_runtime::load(&bytes).expect("the file as written loads");
            out.push(Sample {
                name: format!("{dir}/{file} ({variant})"),
                bytes,
                loops: loops(program),
            });
        }
    }
    assert!(!out.is_empty(), "missions in {dir}");
    out
}

/// Makes the header's total length and CRC-32 (`docs/bytecode.md`) agree with the bytes.
fn fix_header(bytes: &mut [u8]) {
    if bytes.len() >= HEADER_LEN {
        let len = bytes.len() as u32;
        bytes[8..12].copy_from_slice(&len.to_le_bytes());
        let crc = crc32fast::hash(&bytes[HEADER_LEN..]);
        bytes[12..16].copy_from_slice(&crc.to_le_bytes());
    }
}

/// A deterministic vehicle: every action is done (or, with `fail_every`, every so many fail)
/// two steps after it is requested; every parameter has a fixed value of its type. It checks
/// the protocol the VM promises (`request` only with nothing running, `cancel` only with
/// something running) and reads every argument of every request.
struct Simple {
    types: Vec<ParamType>,
    number: f64,
    set: [f64; 1],
    flag: bool,
    fail_every: u32,
    requests: u32,
    elapsed: u32,
    running: bool,
    violations: u32,
    checksum: f64,
    step: u64,
}

impl Simple {
    fn new(program: &Program, failing: bool) -> Simple {
        Simple {
            types: program.vocabulary.parameters.iter().map(|p| p.ty).collect(),
            number: if failing { 10.0 } else { 50.0 },
            set: [1.0],
            flag: !failing,
            fail_every: if failing { 3 } else { 0 },
            requests: 0,
            elapsed: 0,
            running: false,
            violations: 0,
            checksum: 0.0,
            step: 0,
        }
    }
}

impl Vehicle for Simple {
    fn request(&mut self, call: CallRef<'_>) {
        self.violations += u32::from(self.running);
        self.running = true;
        self.requests += 1;
        self.elapsed = 0;
        for (index, value) in call.arguments() {
            self.checksum += f64::from(index)
                + match value {
                    ArgRef::Number(x) => x,
                    ArgRef::Point(p) | ArgRef::Label { point: Some(p), .. } => p[0] + p[1] + p[2],
                    ArgRef::Label { label, point: None } => f64::from(label),
                    ArgRef::Enum(v) => f64::from(v),
                    ArgRef::Bool(b) => f64::from(u8::from(b)),
                    ArgRef::Text(t) => t.len() as f64,
                };
        }
    }

    fn cancel(&mut self) {
        self.violations += u32::from(!self.running);
        self.running = false;
    }

    fn status(&mut self) -> Status {
        if !self.running {
            return Status::Done;
        }
        self.elapsed += 1;
        if self.elapsed < 2 {
            return Status::Running;
        }
        self.running = false;
        if self.fail_every != 0 && self.requests.is_multiple_of(self.fail_every) {
            Status::Failed(self.requests / self.fail_every % 2)
        } else {
            Status::Done
        }
    }

    fn set_skill(&mut self, _: u32, _: bool) {}

    fn parameter(&self, parameter: u32) -> Option<ParamRef<'_>> {
        Some(match self.types.get(parameter as usize)? {
            ParamType::Number => ParamRef::Number(self.number),
            ParamType::Set => ParamRef::Set(&self.set),
            ParamType::Enum => ParamRef::Enum(u32::from(!self.flag)),
            ParamType::Bool => ParamRef::Bool(self.flag),
            ParamType::Task => return None,
        })
    }

    fn position(&mut self) -> [f64; 3] {
        [1.0, 2.0, 3.0]
    }

    fn behaviors(&self) -> &[tml_runtime::behavior::Behavior] {
        &tml_runtime::behavior::Behavior::ALL
    }
}

/// The same at every step, which only the VM's clock tells apart.
impl Stepped for Simple {
    fn step(&self) -> u64 {
        self.step
    }
    fn next_step(&mut self) {
        self.step += 1;
    }
    /// One step a second.
    fn time(&self) -> f64 {
        self.step as f64
    }
    fn here(&self) -> [f64; 3] {
        [1.0, 2.0, 3.0]
    }
}

#[derive(Default, Debug)]
struct Counts {
    cases: u64,
    refused: u64,
    verified: u64,
    runs: u64,
    ended: u64,
    faulted: u64,
    /// Runs still going at the step limit, still requesting an action every few steps.
    at_limit: u64,
    /// Those of them whose program repeats a state more often than the mission did.
    repeat_raised: u64,
    steps: u64,
    failures: Vec<String>,
    /// A few of the runs that reached the limit, to look at.
    limit_examples: Vec<String>,
}

impl Counts {
    fn add(&mut self, other: Counts) {
        self.cases += other.cases;
        self.refused += other.refused;
        self.verified += other.verified;
        self.runs += other.runs;
        self.ended += other.ended;
        self.faulted += other.faulted;
        self.at_limit += other.at_limit;
        self.repeat_raised += other.repeat_raised;
        self.steps += other.steps;
        self.failures.extend(other.failures);
        for e in other.limit_examples {
            if self.limit_examples.len() < 3 {
                self.limit_examples.push(e);
            }
        }
    }

    fn report(&self, what: &str, started: Instant) {
        eprintln!(
            "{what}: {} cases: {} refused, {} verified and ran {} runs ({} steps): {} ended, \
             {} faulted, {} at the {STEP_LIMIT}-step limit ({} with a repeat count raised); \
             {} failures; {:.2?}",
            self.cases,
            self.refused,
            self.verified,
            self.runs,
            self.steps,
            self.ended,
            self.faulted,
            self.at_limit,
            self.repeat_raised,
            self.failures.len(),
            started.elapsed()
        );
        for e in &self.limit_examples {
            eprintln!("  at the limit: {e}");
        }
    }

    fn assert_clean(&self) {
        let shown: Vec<&String> = self.failures.iter().take(20).collect();
        assert!(
            self.failures.is_empty(),
            "{} failures, first ones:\n{shown:#?}",
            self.failures.len()
        );
        assert_eq!(self.refused + self.verified, self.cases);
        assert_eq!(self.ended + self.faulted + self.at_limit, self.runs);
        // The shipped missions do not loop: only a flip that raised a repeat count or turned an
        // event into a repeat or a jump may make one run past the limit.
        assert_eq!(
            self.repeat_raised, self.at_limit,
            "runs at the step limit with no new way to loop"
        );
    }
}

/// What one run of a verified program came to.
enum Run {
    Ended,
    Faulted,
    AtLimit,
}

/// Loads one corrupted file and, when it is verified, runs it against both vehicles.
fn exercise(bytes: &[u8], sample: &Sample, label: &dyn Fn() -> String, counts: &mut Counts) {
    counts.cases += 1;
    let loaded = catch_unwind(AssertUnwindSafe(|| tml_runtime::load(bytes)));
    let verified = match loaded {
        Err(_) => {
            counts.failures.push(format!("{}: load panicked", label()));
            return;
        }
        Ok(Err(e)) => {
            counts.refused += 1;
            if e.offset > bytes.len() {
                counts.failures.push(format!(
                    "{}: refused at {} past the {} bytes: {e}",
                    label(),
                    e.offset,
                    bytes.len()
                ));
            }
            return;
        }
        Ok(Ok(verified)) => verified,
    };
    counts.verified += 1;
    for failing in [false, true] {
        let ran = catch_unwind(AssertUnwindSafe(|| {
            let mut vehicle = Simple::new(verified.program(), failing);
            let mut machine = Machine::new(&verified);
            let limit = Limit::Steps(STEP_LIMIT);
            let Ok(finish) = flight::fly(&mut machine, &mut vehicle, limit, &mut ());
            let run = match finish {
                Finish::Outcome(_) => Run::Ended,
                Finish::Budget => Run::Faulted,
                Finish::StepLimit => Run::AtLimit,
                Finish::TimeLimit | Finish::Vehicle(_) => unreachable!("{finish:?}"),
            };
            let steps = vehicle.step + 1;
            let step = machine.step_index();
            (run, steps, step, vehicle.violations, vehicle.requests)
        }));
        counts.runs += 1;
        match ran {
            Err(_) => counts
                .failures
                .push(format!("{} (failing {failing}): the VM panicked", label())),
            Ok((run, steps, step, violations, requests)) => {
                counts.steps += steps;
                if violations > 0 {
                    counts.failures.push(format!(
                        "{} (failing {failing}): {violations} protocol violations",
                        label()
                    ));
                }
                match run {
                    Run::Ended => counts.ended += 1,
                    Run::Faulted => counts.faulted += 1,
                    Run::AtLimit => {
                        counts.at_limit += 1;
                        counts.repeat_raised +=
                            u64::from(loops_more(loops(verified.program()), sample.loops));
                        // A run still going is a mission looping, and must still be acting.
                        if step != Some(STEP_LIMIT) || u64::from(requests) * 4 < STEP_LIMIT {
                            counts.failures.push(format!(
                                "{} (failing {failing}): at the limit at step {step:?} after \
                                 {requests} requests",
                                label()
                            ));
                        }
                        if counts.limit_examples.len() < 3 {
                            counts.limit_examples.push(format!(
                                "{} (failing {failing}), {requests} requests",
                                label()
                            ));
                        }
                    }
                }
            }
        }
    }
}

/// Every bit of every sample flipped, with the header left as it is or fixed up; positions
/// `0, stride, 2 stride...` only when `stride > 1`.
fn flips(samples: &[Sample], fix: bool, stride: usize) -> Counts {
    let mut counts = Counts::default();
    for sample in samples {
        let mut bytes = sample.bytes.clone();
        for bit in (0..bytes.len() * 8).step_by(stride) {
            bytes[bit / 8] ^= 1 << (bit % 8);
            let mut case = bytes.clone();
            if fix {
                fix_header(&mut case);
            }
            let label = || format!("{}: bit {bit} flipped (header fixed {fix})", sample.name);
            exercise(&case, sample, &label, &mut counts);
            bytes[bit / 8] ^= 1 << (bit % 8);
        }
        assert_eq!(bytes, sample.bytes);
    }
    counts
}

/// Every truncation of every sample, with the header left as it is or fixed up.
fn truncations(samples: &[Sample], fix: bool) -> Counts {
    let mut counts = Counts::default();
    for sample in samples {
        for len in 0..sample.bytes.len() {
            let mut case = sample.bytes[..len].to_vec();
            if fix {
                fix_header(&mut case);
            }
            let label = || format!("{}: truncated to {len} bytes (fixed {fix})", sample.name);
            exercise(&case, sample, &label, &mut counts);
        }
    }
    counts
}

#[test]
fn every_flip_and_truncation_as_stored_is_refused_or_runs_to_an_end() {
    let started = Instant::now();
    let mut counts = Counts::default();
    for dir in ["missions", "missions/defects"] {
        let samples = samples(dir);
        counts.add(flips(&samples, false, 1));
        counts.add(truncations(&samples, false));
    }
    counts.report("as stored", started);
    counts.assert_clean();
    assert!(counts.cases > 50_000, "{} cases", counts.cases);
}

#[test]
fn every_flip_and_truncation_behind_a_fixed_header_is_refused_or_runs_to_an_end() {
    let started = Instant::now();
    let mut counts = Counts::default();
    let samples = samples("missions");
    counts.add(flips(&samples, true, 1));
    counts.add(truncations(&samples, true));
    counts.report("header fixed, missions/", started);
    counts.assert_clean();
    assert!(counts.verified > 1_000, "the VM ran corrupted programs");
}

#[test]
fn sampled_flips_of_the_defects_behind_a_fixed_header_are_refused_or_run_to_an_end() {
    let started = Instant::now();
    let mut counts = Counts::default();
    let samples = samples("missions/defects");
    // Every 7th bit: a stride prime to 8 meets every bit position of every byte kind.
    counts.add(flips(&samples, true, 7));
    counts.report("header fixed, missions/defects/ (every 7th bit)", started);
    counts.assert_clean();
}
