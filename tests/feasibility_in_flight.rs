//! The feasibility checks in flight, end to end through `tmlc` and `tmlrt --sim`: in
//! `missions/worlds/obstacle_appears.toml` a crate appears across the second straight leg of
//! `missions/feasibility_in_flight.xml` while the first is flown. With the checks (the default)
//! the leg is refused with the reason `infeasible` and the mission's handler flies home, lands
//! and aborts; with `--no-flight-checks` the vehicle flies into the crate.

mod support;

use serde_json::Value;
use std::path::Path;
use std::process::Output;
use support::text;

const MISSION: &str = "missions/feasibility_in_flight.xml";
const WORLD: &str = "missions/worlds/obstacle_appears.toml";

/// Runs a built binary with nothing on its standard input.
fn run(program: &str, args: &[&str]) -> Output {
    support::run(program, args, None)
}

fn compile(dir: &Path) -> String {
    let bin = dir.join("mission.bin");
    let bin = bin.to_str().unwrap().to_string();
    let o = run(env!("CARGO_BIN_EXE_tmlc"), &[MISSION, "-o", &bin]);
    assert_eq!(o.status.code(), Some(0), "tmlc: {}", text(&o.stderr));
    bin
}

/// Flies the mission in the world; the exit code, the standard output and the trace's lines.
fn fly(dir: &Path, bin: &str, extra: &[&str]) -> (i32, String, Vec<Value>) {
    let trace = dir.join(format!("trace{}.jsonl", extra.len()));
    let trace = trace.to_str().unwrap();
    let mut args = vec![bin, "--sim", "--world", WORLD, "--trace", trace];
    args.extend(extra);
    let o = run(env!("CARGO_BIN_EXE_tmlrt"), &args);
    let lines = text(&std::fs::read(trace).expect("the trace"))
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    (
        o.status.code().expect("an exit code"),
        text(&o.stdout),
        lines,
    )
}

fn of_kind<'a>(lines: &'a [Value], kind: &str) -> Vec<&'a Value> {
    lines.iter().filter(|l| l["kind"] == kind).collect()
}

fn at(line: &Value) -> f64 {
    line["t"].as_f64().unwrap()
}

#[test]
fn the_refused_leg_hands_over_to_the_handler() {
    let dir = support::temp_dir("tml-fif", "refused");
    let bin = compile(&dir);
    let (code, stdout, lines) = fly(&dir, &bin, &[]);
    assert_eq!(code, 3, "the handler aborts: {stdout}");
    let appears = of_kind(&lines, "note")
        .into_iter()
        .find(|n| n["text"] == "obstacle crate appears")
        .map(at)
        .expect("the crate appears");
    let failed: Vec<_> = of_kind(&lines, "action_end")
        .into_iter()
        .filter(|e| e["outcome"] == "failed")
        .collect();
    assert_eq!(failed.len(), 1, "{failed:?}");
    let refused = failed[0];
    assert_eq!(refused["reason"], "infeasible");
    assert_eq!(refused["task"], "Patrol/Leg 2, east");
    assert!(at(refused) > appears, "refused after the crate appeared");
    let why = of_kind(&lines, "note")
        .into_iter()
        .find(|n| n["text"].as_str().unwrap().contains("fails: infeasible"))
        .expect("the refusal is noted");
    let why = why["text"].as_str().unwrap();
    assert!(
        why.contains("c1 path clearance") && why.contains("obstacle crate"),
        "{why}"
    );
    let events = of_kind(&lines, "event");
    assert_eq!(events.len(), 1);
    assert_eq!(events[0]["name"], "Leg refused");
    assert_eq!(at(events[0]), at(refused), "at the step it failed");
    // No crash: the handler flies home and lands.
    let end = lines.last().unwrap();
    assert_eq!(end["kind"], "mission_end");
    assert_eq!(end["status"], "aborted");
    assert!(end.get("fault").is_none(), "{end}");
    let pos: Vec<f64> = end["pos"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!((pos[0] - 4.0).hypot(pos[1] - 4.0) < 0.3, "home: {pos:?}");
    assert_eq!(pos[2], 0.0, "landed");
    assert!(stdout.contains("outcome: aborted"), "{stdout}");
    assert!(
        !of_kind(&lines, "sample")
            .iter()
            .any(|s| s["pos"][0].as_f64().unwrap() > 4.5),
        "it never flies the refused leg"
    );
}

#[test]
fn without_the_checks_the_vehicle_flies_into_the_crate() {
    let dir = support::temp_dir("tml-fif", "unchecked");
    let bin = compile(&dir);
    let (code, stdout, lines) = fly(&dir, &bin, &["--no-flight-checks"]);
    assert_eq!(code, 4, "{stdout}");
    let end = lines.last().unwrap();
    assert_eq!(end["fault"], "collision");
    assert!(
        stdout.contains("outcome: failed: collision with obstacle crate"),
        "{stdout}"
    );
    assert!(of_kind(&lines, "event").is_empty());
}

#[test]
fn the_flag_needs_the_simulator() {
    let dir = support::temp_dir("tml-fif", "usage");
    let bin = compile(&dir);
    let o = run(env!("CARGO_BIN_EXE_tmlrt"), &[&bin, "--no-flight-checks"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
}
