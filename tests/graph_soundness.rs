//! The graph checks claim "never": a task that can never run (TML0800), an event that can never
//! fire (TML0801). Those claims are tested against the reference interpreter on generated
//! missions and generated environments: no run ever requests an action of a dead task or fires a
//! dead event. The same missions also hold the checks to their contract: they never panic, their
//! spans lie in the text, they are warnings, and they come out the same every time.
//!
//! The other checks promise something when they are silent, held to the same runs (detailed
//! traces, which show when an action ends): without TML0802 no jump or repeat event fires again
//! before some action that moves the vehicle was requested since it last fired; without TML0803
//! no run completes with the vehicle in the air; without TML0804 no action that needs the air is
//! requested on the ground. The vehicle is where the flight checks model it: on the ground at
//! first, in the air from a TAKE_OFF's request, on the ground once a LAND is done. With TML0805
//! (the watch limit passed) the contradictions are still looked for, and what they find still
//! never runs, and nothing else is reported.
//!
//! `TML_SOUNDNESS_CASES` sets the number of cases (default 256).

use proptest::prelude::*;
use std::fmt::Write;
use tml_compiler::compile::{self, Options};
use tml_compiler::interp::{self, ParamValue, Status, Timeline, Trace, timeline::Step};
use tml_compiler::interp::{By, End, Entry};
use tml_compiler::ir::{Handle, Module, Outcome, Termination};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::{FlightClass, ParameterId, Profile};
use tml_compiler::{Diagnostic, Level, Span, codes};

/// A small deterministic generator (xorshift), so that a case is its seed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn one_in(&mut self, n: usize) -> bool {
        self.below(n) == 0
    }
    fn pick<'a>(&mut self, options: &[&'a str]) -> &'a str {
        options[self.below(options.len())]
    }
}

const COMPARISONS: &[&str] = &[
    "less than",
    "greater than",
    "equal",
    "not equal to",
    "less than or equal to",
    "greater than or equal to",
];

fn condition(r: &mut Rng, labels: &mut Vec<usize>, in_event: bool) -> String {
    let kinds = if in_event { 7 } else { 5 };
    match r.below(kinds) {
        0 | 1 => format!(
            r#"<condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="{}" value="{}"/>"#,
            r.pick(COMPARISONS),
            r.pick(&["0", "10", "30", "50", "100"])
        ),
        2 => format!(
            r#"<condition parameter="observed_color" comparison="{}" value="{}"/>"#,
            r.pick(&["equal", "not equal to"]),
            r.pick(&["red", "blue"])
        ),
        3 => {
            let label = r.below(2);
            labels.push(label);
            format!(
                r#"<condition label="L{label}" comparison="known" value="{}"/>"#,
                r.pick(&["yes", "no"])
            )
        }
        4 => match r.below(2) {
            0 => {
                r#"<condition parameter="visualMarker" comparison="equal" value="1"/>"#.to_string()
            }
            _ => r#"<condition parameter="Item A found" comparison="equal" value="yes"/>"#
                .to_string(),
        },
        5 => r#"<condition parameter="ACTION_FAILURE" comparison="equal" value="timeout"/>"#
            .to_string(),
        _ => format!(
            r#"<condition parameter="action confirmation" comparison="equal" value="{}"/>"#,
            r.pick(&["success", "failure"])
        ),
    }
}

fn action(r: &mut Rng, memorized: &mut Vec<usize>) -> String {
    match r.below(8) {
        0 => r#"<action name="TAKE_OFF"/>"#.into(),
        1 => r#"<action name="LAND"/>"#.into(),
        2 => r#"<action name="WAIT"><argument name="duration" value="1"/></action>"#.into(),
        3 => r#"<action name="STABILIZE"/>"#.into(),
        4 => r#"<action name="GO_TO_POINT"><argument name="coordinates" value="(1, 1, 1)"/></action>"#.into(),
        5 => r#"<action name="FLIP"/>"#.into(),
        _ => {
            let label = r.below(2);
            memorized.push(label);
            format!(r#"<action name="MEMORIZE_POINT"><argument name="coordinates" label="L{label}"/></action>"#)
        }
    }
}

struct Generator {
    r: Rng,
    out: String,
    tasks: Vec<String>,
    read: Vec<usize>,
    memorized: Vec<usize>,
}

impl Generator {
    fn task(&mut self, depth: usize) {
        let name = format!("T{}", self.tasks.len());
        self.tasks.push(name.clone());
        let _ = write!(self.out, r#"<task name="{name}">"#);
        if self.r.one_in(5) {
            let skill = self
                .r
                .pick(&["RECOGNIZE_ITEMS", "RECOGNIZE_VISUAL_MARKERS"]);
            let _ = write!(self.out, r#"<skill name="{skill}"/>"#);
        }
        if self.r.one_in(6) {
            let _ = write!(self.out, r#"<repeat times="{}"/>"#, 2 + self.r.below(2));
        }
        for _ in 0..self.r.below(3) {
            let c = condition(&mut self.r, &mut self.read, false);
            self.out.push_str(&c);
        }
        if depth < 3 && self.r.one_in(3) {
            for _ in 0..1 + self.r.below(3) {
                self.task(depth + 1);
            }
        } else {
            let a = action(&mut self.r, &mut self.memorized);
            self.out.push_str(&a);
        }
        self.out.push_str("</task>");
    }

    fn event(&mut self, i: usize) {
        let _ = write!(self.out, r#"<event name="E{i}">"#);
        if self.r.one_in(2) {
            let task = self.tasks[self.r.below(self.tasks.len())].clone();
            let _ = write!(self.out, r#"<condition currentTask="{task}"/>"#);
        }
        for _ in 0..1 + self.r.below(2) {
            let c = condition(&mut self.r, &mut self.read, true);
            self.out.push_str(&c);
        }
        for _ in 0..self.r.below(3) {
            let a = action(&mut self.r, &mut self.memorized);
            self.out.push_str(&a);
        }
        let modes = [
            "NEXT_TASK",
            "REPEAT_TASK",
            "ABORT_MISSION",
            "END_MISSION",
            "CONTINUE",
            "ABORT_TASK",
            "JUMP_TO_TASK",
        ];
        let mode = modes[self.r.below(modes.len())];
        if mode == "JUMP_TO_TASK" {
            let task = self.tasks[self.r.below(self.tasks.len())].clone();
            let _ = write!(self.out, r#"<termination mode="{mode}" task="{task}"/>"#);
        } else {
            let _ = write!(self.out, r#"<termination mode="{mode}"/>"#);
        }
        self.out.push_str("</event>");
    }
}

fn mission(seed: u64) -> String {
    let mut g = Generator {
        r: Rng(seed | 1),
        out: String::from(r#"<mission name="m">"#),
        tasks: Vec::new(),
        read: Vec::new(),
        memorized: Vec::new(),
    };
    if g.r.one_in(4) {
        g.out.push_str(r#"<skill name="RECOGNIZE_ITEMS"/>"#);
    }
    for _ in 0..1 + g.r.below(4) {
        g.task(0);
    }
    let events = g.r.below(4);
    if events > 0 {
        g.out.push_str("<event_handling>");
        for i in 0..events {
            g.event(i);
        }
        g.out.push_str("</event_handling>");
    }
    // A label tested but never memorized is an error; memorize it at the end to keep the case.
    let mut missing: Vec<usize> = g
        .read
        .iter()
        .copied()
        .filter(|l| !g.memorized.contains(l))
        .collect();
    missing.dedup();
    let tail: String = missing
        .iter()
        .map(|l| format!(r#"<task name="M{l}"><action name="MEMORIZE_POINT"><argument name="coordinates" label="L{l}"/></action></task>"#))
        .collect();
    let at = g.out.find("<event_handling>").unwrap_or(g.out.len());
    g.out.insert_str(at, &tail);
    g.out.push_str("</mission>");
    g.out
}

fn parameter(profile: &Profile, name: &str) -> ParameterId {
    let i = profile
        .parameters
        .iter()
        .position(|p| p.name == name)
        .expect("a built-in parameter");
    ParameterId(i as u32)
}

fn script(profile: &Profile, seed: u64) -> Timeline {
    let mut r = Rng(seed.rotate_left(17) | 1);
    let battery = parameter(profile, "BATTERY_CHARGE_PERCENTAGE");
    let color = parameter(profile, "observed_color");
    let marker = parameter(profile, "visualMarker");
    let item = parameter(profile, "Item A found");
    let steps = (0..1 + r.below(40))
        .map(|_| {
            let status = match r.below(5) {
                0 | 1 => Status::Running,
                2 | 3 => Status::Done,
                _ => Status::Failed(r.pick(&["timeout", "general"]).to_string()),
            };
            let mut set = Vec::new();
            if r.one_in(3) {
                set.push((
                    battery,
                    Some(ParamValue::Number(
                        [5.0, 15.0, 30.0, 60.0, 95.0][r.below(5)],
                    )),
                ));
            }
            if r.one_in(3) {
                set.push((color, Some(ParamValue::Enum(r.below(7)))));
            }
            if r.one_in(3) {
                set.push((marker, Some(ParamValue::Number(r.below(2) as f64))));
            }
            if r.one_in(3) {
                set.push((item, Some(ParamValue::Bool(r.one_in(2)))));
            }
            Step {
                status,
                set,
                repeat: 1 + r.below(3) as u32,
            }
        })
        .collect();
    Timeline { steps }
}

/// The state whose guard holds the condition at `span`, for TML0800.
fn dead_state(module: &Module, span: Span) -> Option<Handle<tml_compiler::ir::State>> {
    module.tree().into_iter().find(|&s| {
        module.states[s]
            .guard
            .iter()
            .any(|&c| module.conditions.span(c) == span)
    })
}

/// The event one of whose conditions is at `span`, for TML0801.
fn dead_event(module: &Module, span: Span) -> Option<String> {
    module.events.iter().find_map(|(_, e)| {
        let mut all = e.scope_condition.iter().chain(&e.guard);
        all.any(|&c| module.conditions.span(c) == span)
            .then(|| e.name.clone())
    })
}

fn check_contract(text: &str, diagnostics: &[Diagnostic]) -> Result<(), TestCaseError> {
    for d in diagnostics.iter().filter(|d| d.code.0 / 100 == 8) {
        prop_assert_eq!(d.level, Level::Warning);
        for span in std::iter::once(d.primary.span).chain(d.labels.iter().map(|l| l.span)) {
            prop_assert!(
                span.end as usize <= text.len() && !span.is_empty(),
                "{:?} in {}",
                span,
                text
            );
        }
    }
    Ok(())
}

fn run_never_reaches(
    module: &Module,
    profile: &Profile,
    diagnostics: &[Diagnostic],
    trace: &Trace,
) -> Result<(), TestCaseError> {
    for d in diagnostics {
        if d.code == codes::DEAD_TASK {
            let Some(dead) = dead_state(module, d.primary.span) else {
                return Err(TestCaseError::fail(format!("no state for {}", d.message)));
            };
            let revived = module.events.iter().any(|(_, e)| {
                matches!(e.termination, Termination::Jump(t) if t != dead && module.is_within(t, dead))
            });
            if revived {
                continue;
            }
            for entry in &trace.entries {
                if let Entry::Request {
                    by: By::Task(t),
                    step,
                    ..
                } = entry
                {
                    let state = Handle::new(t.0 + 1);
                    prop_assert!(
                        !module.is_within(state, dead),
                        "{} but it requested at step {}:\n{}",
                        d.message,
                        step,
                        trace.render(module, profile)
                    );
                }
            }
        }
        if d.code == codes::DEAD_EVENT {
            let Some(name) = dead_event(module, d.primary.span) else {
                return Err(TestCaseError::fail(format!("no event for {}", d.message)));
            };
            for entry in &trace.entries {
                if let Entry::Fire { event, step } = entry {
                    prop_assert!(
                        event != &name,
                        "{} but it fired at step {}:\n{}",
                        d.message,
                        step,
                        trace.render(module, profile)
                    );
                }
            }
        }
    }
    Ok(())
}

fn cases() -> u32 {
    std::env::var("TML_SOUNDNESS_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn never_means_never(seed in any::<u64>(), scripts in prop::collection::vec(any::<u64>(), 1..4)) {
        let profile = Profile::builtin();
        let text = mission(seed);
        let options = Options { optimize: false };
        let compiled = compile::compile_source(&text, &profile, &InputLimits::default(), options);
        check_contract(&text, &compiled.diagnostics)?;
        let again = compile::compile_source(&text, &profile, &InputLimits::default(), options);
        prop_assert_eq!(&compiled.diagnostics, &again.diagnostics);
        let Some(module) = compiled.module else { return Ok(()) };
        for s in scripts {
            let trace = interp::run(&module, &profile, &script(&profile, s), 400);
            run_never_reaches(&module, &profile, &compiled.diagnostics, &trace)?;
        }
    }
}

#[test]
fn the_generator_makes_missions_that_compile() {
    let profile = Profile::builtin();
    let compiled = (0..200u64)
        .filter(|&seed| {
            compile::compile_source(
                &mission(seed * 7919 + 1),
                &profile,
                &InputLimits::default(),
                Options::default(),
            )
            .module
            .is_some()
        })
        .count();
    assert!(
        compiled > 100,
        "only {compiled} of 200 generated missions compile"
    );
    let with_findings = (0..200u64)
        .filter(|&seed| {
            let c = compile::compile_source(
                &mission(seed * 7919 + 1),
                &profile,
                &InputLimits::default(),
                Options::default(),
            );
            c.diagnostics
                .iter()
                .any(|d| d.code == codes::DEAD_TASK || d.code == codes::DEAD_EVENT)
        })
        .count();
    assert!(
        with_findings > 10,
        "only {with_findings} of 200 generated missions have a dead task or event"
    );
}

/// The silent checks' promises (TML0802-TML0804) over one run's detailed trace.
fn silence_holds(
    module: &Module,
    profile: &Profile,
    diagnostics: &[Diagnostic],
    trace: &Trace,
) -> Result<(), TestCaseError> {
    let reported = |code| diagnostics.iter().any(|d| d.code == code);
    let loops: Vec<&str> = module
        .events
        .iter()
        .filter(|(_, e)| matches!(e.termination, Termination::Jump(_) | Termination::Repeat(_)))
        .map(|(_, e)| e.name.as_str())
        .collect();
    let shown = || trace.render(module, profile);
    let mut air = false;
    // By loop event that fired: whether a moving action was requested since.
    let mut moved: Vec<(&str, bool)> = Vec::new();
    for entry in &trace.entries {
        match entry {
            Entry::Request { step, action, .. } => {
                let def = profile.action(*action);
                prop_assert!(
                    air || def.flight != FlightClass::Airborne || reported(codes::GROUNDED_MOVE),
                    "no TML0804, but {} was requested on the ground at step {}:\n{}",
                    def.name,
                    step,
                    shown()
                );
                air |= def.flight == FlightClass::TakeOff;
                if def.displaces() {
                    moved.iter_mut().for_each(|m| m.1 = true);
                }
            }
            Entry::ActionEnd {
                action,
                failed: None,
                ..
            } if profile.action(*action).flight == FlightClass::Land => air = false,
            Entry::Fire { step, event } if loops.contains(&event.as_str()) => {
                match moved.iter_mut().find(|m| m.0 == event) {
                    Some(m) => {
                        prop_assert!(
                            m.1 || reported(codes::IDLE_LOOP),
                            "no TML0802, but `{}` fired again at step {} with nothing moving since:\n{}",
                            event,
                            step,
                            shown()
                        );
                        m.1 = false;
                    }
                    None => moved.push((event, false)),
                }
            }
            Entry::End {
                step,
                end: End::Outcome(Outcome::Completed),
            } => prop_assert!(
                !air || reported(codes::ENDS_AIRBORNE),
                "no TML0803, but the run completed in the air at step {}:\n{}",
                step,
                shown()
            ),
            _ => {}
        }
    }
    Ok(())
}

/// The watch limit, lowered so that a share of the missions passes it.
const SMALL_WATCH: usize = 3;

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn silence_means_never(seed in any::<u64>(), scripts in prop::collection::vec(any::<u64>(), 1..4)) {
        let profile = Profile::builtin();
        let text = mission(seed);
        let options = Options { optimize: false };
        let compiled = compile::compile_source(&text, &profile, &InputLimits::default(), options);
        let Some(module) = compiled.module else { return Ok(()) };
        let small = InputLimits { max_event_watch: SMALL_WATCH, ..InputLimits::default() };
        let limited = compile::compile_source(&text, &profile, &small, options);
        let skipped = limited.diagnostics.iter().any(|d| d.code == codes::ANALYSIS_SKIPPED);
        if skipped {
            check_contract(&text, &limited.diagnostics)?;
            for d in &limited.diagnostics {
                prop_assert!(
                    ![codes::IDLE_LOOP, codes::ENDS_AIRBORNE, codes::GROUNDED_MOVE].contains(&d.code),
                    "{} beside TML0805", d.code
                );
            }
        }
        for s in scripts {
            let trace = interp::run_detailed(&module, &profile, &script(&profile, s), 400);
            silence_holds(&module, &profile, &compiled.diagnostics, &trace)?;
            if skipped {
                run_never_reaches(&module, &profile, &limited.diagnostics, &trace)?;
            }
        }
    }
}

/// The generated missions have each of TML0802-TML0805 often enough, and are silent on each
/// often enough, for `silence_means_never` to test something.
#[test]
fn the_generator_makes_missions_with_and_without_each_flight_finding() {
    let profile = Profile::builtin();
    let small = InputLimits {
        max_event_watch: SMALL_WATCH,
        ..InputLimits::default()
    };
    let mut with = std::collections::BTreeMap::new();
    let mut compiled_count = 0;
    for seed in 0..300u64 {
        let text = mission(seed * 7919 + 3);
        let c =
            compile::compile_source(&text, &profile, &InputLimits::default(), Options::default());
        if c.module.is_none() {
            continue;
        }
        compiled_count += 1;
        let limited = compile::compile_source(&text, &profile, &small, Options::default());
        for d in c.diagnostics.iter().chain(&limited.diagnostics) {
            if [
                codes::IDLE_LOOP,
                codes::ENDS_AIRBORNE,
                codes::GROUNDED_MOVE,
                codes::ANALYSIS_SKIPPED,
            ]
            .contains(&d.code)
            {
                with.entry(d.code.to_string())
                    .or_insert_with(std::collections::BTreeSet::new)
                    .insert(seed);
            }
        }
    }
    for code in ["TML0802", "TML0803", "TML0804", "TML0805"] {
        let n = with.get(code).map_or(0, |s| s.len());
        assert!(
            n >= 5 && n + 30 <= compiled_count,
            "{code}: in {n} of {compiled_count} compiled missions"
        );
    }
}
