//! The VM and the reference interpreter agree, step for step: the same actions with the same
//! arguments, skills and requester, the same events fired and the same end. The VM runs the
//! emitted program (`back::emit`) against the interpreter's own scripted environment through a
//! `Vehicle` adapter, and its sink's events are turned back into `interp::Trace` entries
//! (vocabulary mapped by name), so the comparison is `assert_eq!` on two traces.
//!
//! Covered: every mission in `missions/`, `missions/defects/` and `../shared` (skipped with a
//! notice when absent), unoptimized and optimized, through the binary format and the loader,
//! with hand-written and generated scripts; every case of `tests/semantics/`; and 10 000
//! generated missions with generated scripts (`TML_VM_CASES` for long runs).

#[path = "../compiler/tests/support/random_mission.rs"]
mod random_mission;
mod support;

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, FileFailurePersistence, TestCaseError, TestError, TestRunner};
use random_mission::{script, script_toml};
use std::cell::Cell;
use std::convert::Infallible;
use std::path::{Path, PathBuf};
use tml_compiler::back::{self, DebugInput};
use tml_compiler::compile::{Options, compile_source};
use tml_compiler::interp::{self, Entry, Environment, ParamValue, Script, Trace};
use tml_compiler::ir::{self, Module};
use tml_compiler::limits::Limits;
use tml_compiler::mission::{ArgValue, LabelId, TaskId};
use tml_compiler::profile::{ActionId, ParameterId, Profile, SkillId};
use tml_runtime::flight::{self, Finish, Limit, Observer, Stepped};
use tml_runtime::program::{self as rt, NONE, Program, Source};
use tml_runtime::vm::{self, Machine, VmEvent};
use tml_runtime::{Verified, binary, verify};

const MAX_STEPS: u64 = 2_000;

/// The program's vocabulary in the profile's ids, found by name.
struct Names {
    actions: Vec<ActionId>,
    /// By action, then by program argument index: the profile's argument index.
    arguments: Vec<Vec<usize>>,
    skills: Vec<SkillId>,
    /// By program parameter; `None` for one the profile does not have.
    parameters: Vec<Option<ParameterId>>,
    /// The `ActionFailure` parameter's values, the reasons a failure is reported by.
    reasons: Vec<String>,
}

impl Names {
    fn new(program: &Program, profile: &Profile) -> Names {
        let v = &program.vocabulary;
        let action = |name: &str| {
            let found = profile
                .find_action(name)
                .unwrap_or_else(|| panic!("action `{name}`"));
            ActionId(found.id())
        };
        Names {
            actions: v
                .actions
                .iter()
                .map(|a| action(&a.name.to_string()))
                .collect(),
            arguments: v
                .actions
                .iter()
                .map(|a| {
                    let def = profile.action(action(&a.name.to_string()));
                    a.arguments
                        .iter()
                        .map(|arg| {
                            def.find_argument(&arg.name.to_string())
                                .unwrap_or_else(|| panic!("argument `{}`", arg.name))
                                .id() as usize
                        })
                        .collect()
                })
                .collect(),
            skills: v
                .skills
                .iter()
                .map(|s| {
                    SkillId(
                        profile
                            .find_skill(&s.to_string())
                            .expect("a profile skill")
                            .id(),
                    )
                })
                .collect(),
            parameters: v
                .parameters
                .iter()
                .map(|p| {
                    profile
                        .find_parameter(&p.name.to_string())
                        .map(|f| ParameterId(f.id()))
                })
                .collect(),
            reasons: v
                .parameters
                .iter()
                .find(|p| p.source == Source::ActionFailure)
                .map_or_else(Vec::new, |p| {
                    p.values.iter().map(ToString::to_string).collect()
                }),
        }
    }
}

/// The interpreter's scripted environment as a vehicle: each step's observation, with the
/// parameters and words translated into the program's indices.
struct ScriptVehicle<'a> {
    env: interp::script::Scripted<'a>,
    program: &'a Program,
    profile: &'a Profile,
    names: &'a Names,
    status: vm::Status,
    /// By profile parameter id, this step.
    values: Vec<Option<ParamValue>>,
    running: bool,
    step: u64,
}

impl ScriptVehicle<'_> {
    fn observe(&mut self, step: u64) {
        self.step = step;
        let observation = self.env.observe(step);
        self.status = match observation.status {
            interp::Status::Running => vm::Status::Running,
            interp::Status::Done => vm::Status::Done,
            interp::Status::Failed(word) => vm::Status::Failed(
                self.names
                    .reasons
                    .iter()
                    .position(|r| r == word)
                    .map_or(NONE, |i| i as u32),
            ),
        };
        self.values.clone_from_slice(observation.values);
    }
}

impl vm::Vehicle for ScriptVehicle<'_> {
    fn request(&mut self, _call: vm::CallRef<'_>) {
        assert!(
            !self.running,
            "a request while an action runs, without a cancel"
        );
        self.running = true;
    }

    fn cancel(&mut self) {
        assert!(self.running, "a cancel with nothing running");
        self.running = false;
    }

    fn status(&mut self) -> vm::Status {
        if self.status != vm::Status::Running {
            self.running = false;
        }
        self.status
    }

    fn set_skill(&mut self, _skill: u32, _on: bool) {}

    fn parameter(&self, parameter: u32) -> Option<vm::ParamRef<'_>> {
        let id = self.names.parameters[parameter as usize]?;
        Some(match self.values[id.0 as usize].as_ref()? {
            ParamValue::Number(x) => vm::ParamRef::Number(*x),
            ParamValue::Set(items) => vm::ParamRef::Set(items),
            ParamValue::Bool(b) => vm::ParamRef::Bool(*b),
            ParamValue::Enum(i) => {
                let word = &self.profile.parameter(id).values[*i];
                let values = &self.program.vocabulary.parameters[parameter as usize].values;
                vm::ParamRef::Enum(values.iter().position(|v| v.is(word))? as u32)
            }
        })
    }

    fn position(&mut self) -> [f64; 3] {
        [0.0, 0.0, 0.0]
    }
}

/// The interpreter's script knows steps, not seconds: one step a second, in place.
impl Stepped for ScriptVehicle<'_> {
    fn step(&self) -> u64 {
        self.step
    }

    fn next_step(&mut self) {
        self.observe(self.step + 1);
    }

    fn time(&self) -> f64 {
        self.step as f64
    }

    fn here(&self) -> [f64; 3] {
        [0.0, 0.0, 0.0]
    }
}

/// A VM event as the interpreter's trace entry, if it is one.
fn entry(
    program: &Program,
    profile: &Profile,
    names: &Names,
    step: u64,
    event: VmEvent<'_>,
) -> Option<Entry> {
    let event_name =
        |e: u32| program.debug.as_ref().expect("a debug section").event_names[e as usize].clone();
    Some(match event {
        VmEvent::Request { call, by, skills } => {
            let call = program.calls[call as usize];
            let action = names.actions[call.action as usize];
            let def = &program.vocabulary.actions[call.action as usize];
            let arguments = program.arguments[call.arguments.indices()]
                .iter()
                .map(|a| {
                    let index = names.arguments[call.action as usize][a.index as usize];
                    let value = match a.value {
                        rt::ArgValue::Number(i) => ArgValue::Number(program.numbers[i as usize]),
                        rt::ArgValue::Point(i) => ArgValue::Point(program.points[i as usize]),
                        rt::ArgValue::Enum(v) => {
                            let word = &def.arguments[a.index as usize].values[v as usize];
                            let values = &profile.action(action).arguments[index].values;
                            ArgValue::Enum(values.iter().position(|w| word.is(w)).expect("a word"))
                        }
                        rt::ArgValue::Bool(b) => ArgValue::Bool(b),
                        rt::ArgValue::Text(i) => ArgValue::Text(program.texts[i as usize].clone()),
                        rt::ArgValue::Label(l) => ArgValue::Label(LabelId(l)),
                    };
                    (index, value)
                })
                .collect();
            let mut skills: Vec<SkillId> =
                skills.iter().map(|s| names.skills[s as usize]).collect();
            skills.sort();
            let by = match by {
                vm::By::Task(state) => {
                    let debug = program.debug.as_ref().expect("a debug section");
                    interp::By::Task(TaskId(debug.state_tasks[state as usize]))
                }
                vm::By::Event(e) => interp::By::Event(event_name(e)),
            };
            Entry::Request {
                step,
                action,
                arguments,
                skills,
                by,
            }
        }
        VmEvent::Fire { event } => Entry::Fire {
            step,
            event: event_name(event),
        },
        VmEvent::End { end } => Entry::End {
            step,
            end: match end {
                vm::End::Outcome(o) => interp::End::Outcome(match o {
                    rt::Outcome::Completed => ir::Outcome::Completed,
                    rt::Outcome::Aborted => ir::Outcome::Aborted,
                    rt::Outcome::Failed => ir::Outcome::Failed,
                }),
                vm::End::Fault(f) => panic!("the VM faulted at step {step}: {f:?}"),
            },
        },
        _ => return None,
    })
}

/// Runs the VM against the script the way `interp::run` runs the interpreter.
fn vm_trace(verified: &Verified, profile: &Profile, script: &Script, max_steps: u64) -> Trace {
    let program = verified.program();
    let names = Names::new(program, profile);
    let mut vehicle = ScriptVehicle {
        env: script.environment(profile),
        program,
        profile,
        names: &names,
        status: vm::Status::Done,
        values: vec![None; profile.parameters.len()],
        running: false,
        step: 0,
    };
    vehicle.observe(0);
    let mut machine = Machine::new(verified);
    let mut entries = Entries {
        program,
        profile,
        names: &names,
        step: 0,
        trace: Trace::default(),
    };
    let Ok(_) = flight::fly(
        &mut machine,
        &mut vehicle,
        Limit::Steps(max_steps),
        &mut entries,
    );
    entries.trace
}

/// The VM's events as the interpreter's trace entries, the step limit included.
struct Entries<'a> {
    program: &'a Program,
    profile: &'a Profile,
    names: &'a Names,
    step: u64,
    trace: Trace,
}

impl<'v> Observer<ScriptVehicle<'v>> for Entries<'_> {
    type Error = Infallible;

    fn begin(&mut self, vehicle: &mut ScriptVehicle<'v>) -> Result<(), Infallible> {
        self.step = vehicle.step();
        Ok(())
    }

    fn event(&mut self, at: u64, event: VmEvent<'_>) {
        assert_eq!(at, self.step);
        let entry = entry(self.program, self.profile, self.names, at, event);
        self.trace.entries.extend(entry);
    }

    fn end(&mut self, vehicle: &mut ScriptVehicle<'v>, finish: Finish) -> Result<(), Infallible> {
        if finish == Finish::StepLimit {
            self.trace.entries.push(Entry::End {
                step: vehicle.step(),
                end: interp::End::StepLimit,
            });
        }
        Ok(())
    }
}

fn program(module: &Module, profile: &Profile, xml: &str) -> Program {
    back::emit(
        module,
        profile,
        Some(&DebugInput {
            file: "mission.xml",
            source: xml,
        }),
    )
}

/// Compares the two on one module and script; the error shows both traces.
fn agree(
    verified: &Verified,
    module: &Module,
    profile: &Profile,
    script: &Script,
    max_steps: u64,
) -> Result<Trace, String> {
    let want = interp::run(module, profile, script, max_steps);
    let got = vm_trace(verified, profile, script, max_steps);
    if got == want {
        Ok(want)
    } else {
        Err(format!(
            "--- script\n{}--- interpreter\n{}--- vm\n{}",
            script_toml(script, profile),
            want.render(module, profile),
            got.render(module, profile)
        ))
    }
}

// ---- Missions on disk ------------------------------------------------------------------------

fn xml_files(dir: &Path, found: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() && !path.ends_with("broken") {
            xml_files(&path, found);
        } else if path.extension().is_some_and(|e| e == "xml") {
            found.push(path);
        }
    }
}

/// Scripts for real missions: all done, slow actions, a draining battery, markers and items
/// seen, failures of both reasons; then generated ones (deterministic).
fn mission_scripts(profile: &Profile) -> Vec<Script> {
    let texts = [
        "",
        "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 90 }\n[[step]]\naction = \"running\"\nrepeat = 3\n",
        "[[step]]\nset = { BATTERY_CHARGE_PERCENTAGE = 100 }\n[[step]]\n[[step]]\n[[step]]\naction = \"running\"\n\
         set = { BATTERY_CHARGE_PERCENTAGE = 15, RECOGNIZED_ARUCO_MARKERS = [1, 2] }\n[[step]]\naction = \"running\"\n\
         set = { BATTERY_CHARGE_PERCENTAGE = 9 }\n",
        "[[step]]\n[[step]]\n[[step]]\naction = \"running\"\nset = { RECOGNIZED_ARUCO_MARKERS = [1], \"Item A found\" = \"yes\", \
         visualMarker = 1, observed_color = \"red\" }\n[[step]]\naction = \"running\"\nrepeat = 2\n\
         set = { \"Bucket A found\" = \"yes\" }\n[[step]]\n",
        "[[step]]\n[[step]]\naction = \"failed\"\nreason = \"timeout\"\n[[step]]\naction = \"failed\"\n[[step]]\n\
         action = \"failed\"\nreason = \"battery\"\n[[step]]\naction = \"running\"\n",
    ];
    let mut scripts: Vec<Script> = texts
        .iter()
        .map(|t| Script::parse(t, profile).unwrap_or_else(|e| panic!("{t}: {e}")))
        .collect();
    let mut runner = TestRunner::deterministic();
    let strategy = script();
    for _ in 0..24 {
        scripts.push(strategy.new_tree(&mut runner).expect("a script").current());
    }
    scripts
}

#[test]
fn every_mission_runs_the_same_on_the_vm() {
    let profile = Profile::builtin();
    let root = support::root();
    let mut files = Vec::new();
    for entry in std::fs::read_dir(root.join("missions")).expect("missions/") {
        let path = entry.expect("a directory entry").path();
        if path.extension().is_some_and(|e| e == "xml") {
            files.push(path);
        }
    }
    xml_files(&root.join("missions/defects"), &mut files);
    if let Some(shared) = support::shared("the VM on ../shared") {
        xml_files(&shared, &mut files);
    }
    files.sort();
    let scripts = mission_scripts(&profile);
    let (mut ran, mut requests) = (0, 0);
    for path in &files {
        let xml =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for optimize in [false, true] {
            let compiled = compile_source(&xml, &profile, &Limits::default(), Options { optimize });
            let Some(module) = compiled.module else {
                continue;
            };
            let bytes = binary::write(&program(&module, &profile, &xml));
            let verified = tml_runtime::load(&bytes).unwrap_or_else(|e| {
                panic!("{}: refused at {}: {}", path.display(), e.offset, e.reason)
            });
            for script in &scripts {
                let trace =
                    agree(&verified, &module, &profile, script, MAX_STEPS).unwrap_or_else(|diff| {
                        panic!("{} (optimize {optimize}):\n{diff}", path.display())
                    });
                ran += 1;
                requests += trace
                    .entries
                    .iter()
                    .filter(|e| matches!(e, Entry::Request { .. }))
                    .count();
            }
        }
    }
    eprintln!(
        "vm equivalence: {} files, {ran} runs, {requests} requests",
        files.len()
    );
    assert!(ran >= 2 * 2 * scripts.len(), "the shipped missions ran");
}

#[derive(serde::Deserialize)]
struct Case {
    mission: String,
    script: String,
    max_steps: Option<u64>,
}

#[test]
fn every_semantics_case_runs_the_same_on_the_vm() {
    let profile = Profile::builtin();
    let dir = support::root().join("tests/semantics");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/semantics")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    for path in &paths {
        let text = std::fs::read_to_string(path).expect("a case");
        let case: Case = toml::from_str(&text).expect("a case");
        let script = Script::parse(&case.script, &profile).expect("a script");
        for optimize in [false, true] {
            let compiled = compile_source(
                &case.mission,
                &profile,
                &Limits::default(),
                Options { optimize },
            );
            let module = compiled.module.expect("the case compiles");
            let verified = verify(program(&module, &profile, &case.mission)).expect("verified");
            agree(
                &verified,
                &module,
                &profile,
                &script,
                case.max_steps.unwrap_or(1_000),
            )
            .unwrap_or_else(|diff| panic!("{}:\n{diff}", path.display()));
        }
    }
    assert!(paths.len() > 40, "{} cases", paths.len());
}

// ---- Generated missions ----------------------------------------------------------------------

fn cases() -> u32 {
    std::env::var("TML_VM_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000)
}

#[test]
fn generated_missions_run_the_same_on_the_vm() {
    let profile = Profile::builtin();
    let config = Config {
        cases: cases(),
        source_file: Some(file!()),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        max_shrink_iters: 2048,
        ..Config::default()
    };
    let strategy = (
        random_mission::mission(),
        prop::collection::vec(script(), 1..=3),
        any::<bool>(),
    );
    let started = std::time::Instant::now();
    let compiled_count = Cell::new(0u64);
    let fires = Cell::new(0u64);
    let result = TestRunner::new(config).run(&strategy, |(spec, scripts, optimize)| {
        let xml = spec.render();
        let compiled = compile_source(&xml, &profile, &Limits::default(), Options { optimize });
        let Some(module) = compiled.module else {
            return Ok(());
        };
        compiled_count.set(compiled_count.get() + 1);
        let verified = verify(program(&module, &profile, &xml))
            .map_err(|e| TestCaseError::fail(format!("refused: {e}\n--- mission\n{xml}")))?;
        for script in &scripts {
            let trace = agree(&verified, &module, &profile, script, MAX_STEPS)
                .map_err(|diff| TestCaseError::fail(format!("--- mission\n{xml}{diff}")))?;
            let fired = trace
                .entries
                .iter()
                .filter(|e| matches!(e, Entry::Fire { .. }))
                .count() as u64;
            fires.set(fires.get() + fired);
        }
        Ok(())
    });
    match result {
        Ok(()) => {}
        Err(TestError::Fail(reason, _)) => panic!("{reason}"),
        Err(e) => panic!("{e}"),
    }
    eprintln!(
        "vm property: {} cases, {} compiled, {} fires, {:.1?}",
        cases(),
        compiled_count.get(),
        fires.get(),
        started.elapsed()
    );
    assert!(compiled_count.get() * 10 >= u64::from(cases()) * 8);
}
