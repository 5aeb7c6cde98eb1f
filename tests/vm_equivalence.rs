//! The VM and the reference interpreter agree, step for step and event for event: the same
//! states entered, left and skipped (with the run), the same skills switched, the same actions
//! requested (with their arguments, skills and requester) and ended, the same labels written,
//! the same events fired and the same end. The VM runs the emitted program (`back::emit`)
//! against the interpreter's own scripted environment through a `Vehicle` adapter, and every
//! event of its sink is turned back into an `interp::Trace` entry (vocabulary mapped by name,
//! states by the tree order the back end numbers them in), so the comparison is `assert_eq!` on
//! the VM's trace and the interpreter's detailed one (`interp::run_detailed`).
//!
//! Covered: every mission in `missions/`, `missions/defects/` and `../shared` (skipped with a
//! notice when absent), unoptimized and optimized, through the binary format and the loader,
//! with hand-written and generated scripts; every case of `tests/semantics/`; and 10 000
//! generated missions with generated scripts (`TML_VM_CASES` for long runs).

mod support;

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, FileFailurePersistence, TestCaseError, TestError, TestRunner};
use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use tml_compiler::back::{self, DebugInput};
use tml_compiler::compile::{Options, compile_source};
use tml_compiler::interp::{self, Entry, Environment, ParamValue, Timeline, Trace};
use tml_compiler::ir::{self, Handle, Module};
use tml_compiler::limits::InputLimits;
use tml_compiler::mission::{ArgValue, LabelId, TaskId};
use tml_compiler::profile::{ActionId, ParameterId, Profile, SkillId};
use tml_runtime::program::{self as rt, NONE, Program, Source};
use tml_runtime::vm::{self, Machine, StepResult, VmEvent};
use tml_runtime::{Verified, binary, verify};
use tml_test_support::random_mission::{self, script, script_toml};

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
    env: interp::timeline::Scripted<'a>,
    program: &'a Program,
    profile: &'a Profile,
    names: &'a Names,
    status: vm::Status,
    /// By profile parameter id, this step.
    values: Vec<Option<ParamValue>>,
    /// The failure reason reported this step, as the script words it.
    failure: Option<String>,
    running: bool,
}

impl ScriptVehicle<'_> {
    fn observe(&mut self, step: u64) {
        let observation = self.env.observe(step);
        self.failure = match observation.status {
            interp::Status::Failed(word) => Some(word.clone()),
            interp::Status::Running | interp::Status::Done => None,
        };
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

    fn behaviors(&self) -> &[tml_runtime::behavior::Behavior] {
        &tml_runtime::behavior::Behavior::ALL
    }
}

/// A VM event as the interpreter's trace entry; `tree` is the module's states in the order the
/// program numbers them, `failure` the reason the vehicle gave this step, in words (the VM
/// keeps only its index among the reasons the program lists).
fn entry(
    program: &Program,
    profile: &Profile,
    names: &Names,
    tree: &[Handle<ir::State>],
    failure: Option<&str>,
    step: u64,
    event: VmEvent<'_>,
) -> Entry {
    let event_name =
        |e: u32| program.debug.as_ref().expect("a debug section").event_names[e as usize].clone();
    let state = |s: u32| tree[s as usize];
    match event {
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
        VmEvent::TaskEnter { state: s, run } => Entry::Enter {
            step,
            state: state(s),
            run,
        },
        VmEvent::TaskExit { state: s } => Entry::Exit {
            step,
            state: state(s),
        },
        VmEvent::TaskSkip { state: s } => Entry::Skip {
            step,
            state: state(s),
        },
        VmEvent::Skill { skill, on } => Entry::Skill {
            step,
            skill: names.skills[skill as usize],
            on,
        },
        VmEvent::ActionEnd { call, status } => Entry::ActionEnd {
            step,
            action: names.actions[program.calls[call as usize].action as usize],
            failed: match status {
                vm::Status::Done => None,
                vm::Status::Failed(reason) => {
                    let word = failure.expect("the vehicle reported a failure");
                    let listed = names.reasons.iter().position(|r| r == word);
                    assert_eq!(
                        listed.map_or(NONE, |i| i as u32),
                        reason,
                        "the reason {word:?} at step {step}"
                    );
                    Some(word.to_string())
                }
                vm::Status::Running => panic!("an action ended running at step {step}"),
            },
        },
        // The point is the vehicle's position, which the interpreter does not model.
        VmEvent::Memorize { label, point: _ } => Entry::Memorize {
            step,
            label: LabelId(label),
        },
    }
}

/// Runs the VM against the script the way `interp::run_detailed` runs the interpreter.
fn vm_trace(
    verified: &Verified,
    module: &Module,
    profile: &Profile,
    script: &Timeline,
    max_steps: u64,
) -> Trace {
    let program = verified.program();
    let tree = module.tree();
    let names = Names::new(program, profile);
    let mut vehicle = ScriptVehicle {
        env: script.environment(profile),
        program,
        profile,
        names: &names,
        status: vm::Status::Done,
        values: vec![None; profile.parameters.len()],
        failure: None,
        running: false,
    };
    let mut machine = Machine::new(verified);
    let mut trace = Trace::default();
    for step in 0..=max_steps {
        vehicle.observe(step);
        let failure = vehicle.failure.clone();
        let mut sink = |at: u64, event: VmEvent<'_>| {
            assert_eq!(at, step);
            let e = entry(
                program,
                profile,
                &names,
                &tree,
                failure.as_deref(),
                at,
                event,
            );
            trace.entries.push(e);
        };
        if machine.step(&mut vehicle, &mut sink) != StepResult::Running {
            return trace;
        }
    }
    trace.entries.push(Entry::End {
        step: max_steps,
        end: interp::End::StepLimit,
    });
    trace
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
    script: &Timeline,
    max_steps: u64,
) -> Result<Trace, String> {
    let want = interp::run_detailed(module, profile, script, max_steps);
    let got = vm_trace(verified, module, profile, script, max_steps);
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

/// Every kind of entry, by name.
const KINDS: [&str; 9] = [
    "request",
    "fire",
    "end",
    "enter",
    "exit",
    "skip",
    "skill",
    "action end",
    "memorize",
];

fn kind(entry: &Entry) -> &'static str {
    match entry {
        Entry::Request { .. } => "request",
        Entry::Fire { .. } => "fire",
        Entry::End { .. } => "end",
        Entry::Enter { .. } => "enter",
        Entry::Exit { .. } => "exit",
        Entry::Skip { .. } => "skip",
        Entry::Skill { .. } => "skill",
        Entry::ActionEnd { .. } => "action end",
        Entry::Memorize { .. } => "memorize",
    }
}

/// Counts the entries of a trace by kind.
fn tally(counts: &mut BTreeMap<&'static str, u64>, trace: &Trace) {
    for e in &trace.entries {
        *counts.entry(kind(e)).or_default() += 1;
    }
}

/// Every kind was compared somewhere.
fn assert_every_kind(counts: &BTreeMap<&'static str, u64>) {
    for k in KINDS {
        assert!(counts.get(k).is_some_and(|&n| n > 0), "no {k}: {counts:?}");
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
fn mission_scripts(profile: &Profile) -> Vec<Timeline> {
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
    let mut scripts: Vec<Timeline> = texts
        .iter()
        .map(|t| Timeline::parse(t, profile).unwrap_or_else(|e| panic!("{t}: {e}")))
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
    let mut ran = 0;
    let mut counts = BTreeMap::new();
    for path in &files {
        let xml =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for optimize in [false, true] {
            let compiled = compile_source(
                &xml,
                &profile,
                &InputLimits::default(),
                Options { optimize },
            );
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
                tally(&mut counts, &trace);
            }
        }
    }
    eprintln!(
        "vm equivalence: {} files, {ran} runs, entries {counts:?}",
        files.len()
    );
    assert!(ran >= 2 * 2 * scripts.len(), "the shipped missions ran");
    assert_every_kind(&counts);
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
        let script = Timeline::parse(&case.script, &profile).expect("a script");
        for optimize in [false, true] {
            let compiled = compile_source(
                &case.mission,
                &profile,
                &InputLimits::default(),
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
    let counts = RefCell::new(BTreeMap::new());
    let result = TestRunner::new(config).run(&strategy, |(spec, scripts, optimize)| {
        let xml = spec.render();
        let compiled = compile_source(
            &xml,
            &profile,
            &InputLimits::default(),
            Options { optimize },
        );
        let Some(module) = compiled.module else {
            return Ok(());
        };
        compiled_count.set(compiled_count.get() + 1);
        let verified = verify(program(&module, &profile, &xml))
            .map_err(|e| TestCaseError::fail(format!("refused: {e}\n--- mission\n{xml}")))?;
        for script in &scripts {
            let trace = agree(&verified, &module, &profile, script, MAX_STEPS)
                .map_err(|diff| TestCaseError::fail(format!("--- mission\n{xml}{diff}")))?;
            tally(&mut counts.borrow_mut(), &trace);
        }
        Ok(())
    });
    match result {
        Ok(()) => {}
        Err(TestError::Fail(reason, _)) => panic!("{reason}"),
        Err(e) => panic!("{e}"),
    }
    let counts = counts.into_inner();
    eprintln!(
        "vm property: {} cases, {} compiled, entries {counts:?}, {:.1?}",
        cases(),
        compiled_count.get(),
        started.elapsed()
    );
    if cases() >= 1_000 {
        assert_every_kind(&counts);
    }
    assert!(compiled_count.get() * 10 >= u64::from(cases()) * 8);
}
