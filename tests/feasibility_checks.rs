//! The feasibility checks (TML10xx, `tmlc --world`) as data: `missions/infeasible/` holds our own
//! missions with one infeasible action each, checked in the default world
//! (`tml_vehicle::world::DEFAULT_WORLD`) with the built-in profile.
//!
//! A file's annotations (`tml_test_support::annotations`) start with
//! `<!-- expect: TML10nn "text" line N -->`: the mission draws that code, and no other diagnostic
//! at all, with its primary span covering exactly the text on line N and the numbers in its
//! message. A `<!-- vehicle: KEY = VALUE -->` annotation changes one of the profile's `[vehicle]`
//! values (the default room has no leg long enough to outlast the 120 s timeout).

mod support;

use std::path::PathBuf;
use support::root;
use tml_compiler::compile::{self, Compiled, Feasibility, Options};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_test_support::annotations::{Annotations, Expectation};
use tml_vehicle::world::{self, World};

/// The annotations an infeasible mission may carry.
const KEYS: [&str; 2] = ["expect", "vehicle"];

fn default_world() -> World {
    world::parse(world::DEFAULT_WORLD).expect("the default world reads")
}

fn compile(text: &str, profile: &Profile) -> Compiled {
    let world = default_world();
    compile::compile_source_in(
        text,
        profile,
        &InputLimits::default(),
        Options::default(),
        Feasibility::In(&world),
    )
}

/// The built-in profile with the `<!-- vehicle: KEY = VALUE -->` annotations applied.
fn profile_of(annotations: &Annotations) -> Profile {
    let mut profile = Profile::builtin();
    for (key, value) in annotations.settings("vehicle") {
        let value: f64 = value.parse().expect("a number");
        let v = &mut profile.vehicle;
        match key {
            "action_timeout" => v.action_timeout = value,
            "max_speed" => v.max_speed = value,
            "reserve" => v.reserve = value,
            other => panic!("no vehicle key `{other}` in this test"),
        }
    }
    profile
}

/// The 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset].matches('\n').count() + 1
}

fn infeasible() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(root().join("missions/infeasible"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .collect();
    out.sort();
    out
}

/// Whether the message holds a number with two decimals, as every finding gives them.
fn has_numbers(message: &str) -> bool {
    message
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .any(|w| {
            w.split_once('.')
                .is_some_and(|(a, b)| !a.is_empty() && b.len() == 2)
        })
}

#[test]
fn every_infeasible_mission_draws_exactly_its_finding() {
    let mut failures = Vec::new();
    let all = infeasible();
    let mut codes: Vec<String> = Vec::new();
    for path in &all {
        let text = std::fs::read_to_string(path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let annotations = Annotations::of_file(path, &KEYS).unwrap_or_else(|e| panic!("{e}"));
        let [expect @ Expectation { line: Some(_), .. }] = annotations.expectations() else {
            failures.push(format!(
                "{name}: not one `<!-- expect: TML10nn \"text\" line N -->` annotation"
            ));
            continue;
        };
        assert!(
            name.starts_with(&expect.code),
            "{name} is named after its code"
        );
        codes.push(expect.code.clone());
        let compiled = compile(&text, &profile_of(&annotations));
        let found: Vec<(String, &str, usize, &str)> = compiled
            .diagnostics
            .iter()
            .map(|d| {
                let at = &text[d.primary.span.range()];
                let line = line_of(&text, d.primary.span.start as usize);
                (d.code.to_string(), at, line, d.message.as_str())
            })
            .collect();
        match found.as_slice() {
            [(c, at, line, message)] if expect.is_met_by(c, at, *line) => {
                if !has_numbers(message) {
                    failures.push(format!("{name}: no numbers in {message:?}"));
                }
            }
            _ => failures.push(format!("{name}: expected only {expect}, got {found:?}")),
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
    codes.dedup();
    for code in [
        "TML1000", "TML1001", "TML1002", "TML1003", "TML1004", "TML1005", "TML1007",
    ] {
        assert!(codes.iter().any(|c| c == code), "no mission for {code}");
    }
}

const SEARCH: &str = include_str!("../missions/search_5_1.xml");

#[test]
fn the_section_5_1_mission_flies_in_the_default_world() {
    let compiled = compile(SEARCH, &Profile::builtin());
    assert!(
        compiled.diagnostics.is_empty(),
        "{:?}",
        compiled.diagnostics
    );
    assert!(compiled.module.is_some());
}

#[test]
fn without_avoid_obstacles_its_first_leg_hits_the_pole() {
    let text = SEARCH.replace("<skill name=\"AVOID_OBSTACLES\"/>", "");
    let compiled = compile(&text, &Profile::builtin());
    let first_leg = text.find("Go to corner A").unwrap();
    let at = first_leg + text[first_leg..].find("GO_TO_POINT").unwrap();
    let d = compiled
        .diagnostics
        .iter()
        .find(|d| d.primary.span.start as usize == at)
        .unwrap_or_else(|| panic!("nothing on the first leg: {:?}", compiled.diagnostics));
    assert_eq!(d.code.to_string(), "TML1005", "{}", d.message);
    assert!(
        d.message.contains("0.10 m from obstacle pole"),
        "{}",
        d.message
    );
    assert!(d.help.iter().any(|h| h.contains("AVOID_OBSTACLES")));
    assert!(compiled.module.is_none(), "an error refuses the mission");
}

#[test]
fn a_handler_is_checked_during_the_tasks_it_watches() {
    let text = SEARCH.replace("<skill name=\"AVOID_OBSTACLES\"/>", "");
    let compiled = compile(&text, &Profile::builtin());
    let handler = text.find("<event name=\"Subject found\">").unwrap();
    let d = compiled
        .diagnostics
        .iter()
        .find(|d| d.primary.span.start as usize > handler)
        .expect("the way back from the square passes the pole too");
    assert_eq!(d.code.to_string(), "TML1005");
    assert!(
        d.labels.iter().any(|l| l
            .message
            .starts_with("when the event fires during `Search the square/")),
        "{:?}",
        d.labels
    );
}

#[test]
fn a_skill_off_while_an_event_watches_is_the_graph_checks_finding() {
    let text = SEARCH.replace("<skill name=\"RECOGNIZE_ARUCO_MARKERS\"/>", "");
    let compiled = compile(&text, &Profile::builtin());
    let codes: Vec<String> = compiled
        .diagnostics
        .iter()
        .map(|d| d.code.to_string())
        .collect();
    assert_eq!(codes, ["TML0801"]);
}
