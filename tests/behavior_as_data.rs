//! An action is what its behaviour says, not what it is called: a copy of the built-in profile
//! with GO_TO_POINT renamed is checked, feasibility-checked, simulated and scripted exactly like
//! the original (the same diagnostics, and the same traces but for the name), and a second
//! vehicle with a vocabulary of its own flies the section 5.1 search in the simulator.

mod support;

use std::path::{Path, PathBuf};
use support::{root, run};
use tml_compiler::profile::BUILTIN_SOURCE;
use tml_test_support::annotations::{Annotations, Syntax};

const OLD: &str = "GO_TO_POINT";
const NEW: &str = "FLY_TO";

/// The built-in profile with GO_TO_POINT called FLY_TO, written into `dir`.
fn renamed_profile(dir: &Path) -> PathBuf {
    write_profile(dir, "renamed.toml", &rename_in_profile(BUILTIN_SOURCE))
}

fn rename_in_profile(profile: &str) -> String {
    let from = format!("name = \"{OLD}\"");
    assert_eq!(profile.matches(&from).count(), 1);
    profile.replace(&from, &format!("name = \"{NEW}\""))
}

fn write_profile(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The built-in profile with a mission's `<!-- vehicle: KEY = VALUE -->` annotations applied to
/// its `[vehicle]` table (as tests/feasibility_checks.rs applies them).
fn profile_for(mission: &str) -> String {
    let mut profile = BUILTIN_SOURCE.to_string();
    let annotations = Annotations::of_text(mission, Syntax::Xml, &["expect", "vehicle"]).unwrap();
    for (key, value) in annotations.settings("vehicle") {
        let old = profile
            .lines()
            .find(|l| l.starts_with(&format!("{key} ")))
            .expect("the key is in [vehicle]")
            .to_string();
        profile = profile.replacen(&old, &format!("{key} = {value}"), 1);
    }
    profile
}

/// `file` (relative to the root) with every GO_TO_POINT renamed, written into `dir`.
fn renamed(dir: &Path, file: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join(file)).unwrap();
    assert!(text.contains(OLD), "{file} uses {OLD}");
    let path = dir.join(Path::new(file).file_name().unwrap());
    std::fs::write(&path, text.replace(OLD, NEW)).unwrap();
    path
}

fn ok(o: &std::process::Output, what: &str) -> String {
    assert!(
        o.status.code().is_some_and(|c| c != 2),
        "{what}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// Each diagnostic of checking `mission` as (code, line, column, severity).
fn findings(mission: &Path, profile: Option<&Path>, world: Option<&str>) -> Vec<String> {
    let mut args = vec![
        mission.to_str().unwrap().to_string(),
        "--check".into(),
        "--error-format=json".into(),
    ];
    if let Some(p) = profile {
        args.extend(["--profile".into(), p.to_str().unwrap().to_string()]);
    }
    if let Some(w) = world {
        args.extend(["--world".into(), w.to_string()]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = run(env!("CARGO_BIN_EXE_tmlc"), &args, None);
    let text = String::from_utf8(o.stderr).unwrap();
    text.lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|d| d["code"].is_string())
        .map(|d| {
            let span = &d["spans"][0];
            format!(
                "{} {} {}:{}",
                d["code"], d["severity"], span["line_start"], span["column_start"]
            )
        })
        .collect()
}

fn missions(folder: &str) -> Vec<String> {
    let mut out: Vec<String> = std::fs::read_dir(root().join(folder))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .map(|p| format!("{folder}/{}", p.file_name().unwrap().to_str().unwrap()))
        .filter(|f| {
            std::fs::read_to_string(root().join(f))
                .unwrap()
                .contains(OLD)
        })
        .collect();
    out.sort();
    out
}

#[test]
fn a_renamed_action_is_checked_and_feasibility_checked_as_before() {
    let dir = support::temp_dir("tml-behavior", "checked");
    let mut infeasible = 0;
    for file in missions("missions/infeasible")
        .into_iter()
        .chain(missions("missions"))
    {
        let text = std::fs::read_to_string(root().join(&file)).unwrap();
        let own = profile_for(&text);
        let original = write_profile(&dir, "original.toml", &own);
        let profile = write_profile(&dir, "renamed.toml", &rename_in_profile(&own));
        let world = file
            .contains("infeasible")
            .then_some("missions/default_world.toml");
        let before = findings(&root().join(&file), Some(&original), world);
        let after = findings(&renamed(&dir, &file), Some(&profile), world);
        assert_eq!(before, after, "{file}");
        let code = Path::new(&file).file_name().unwrap().to_str().unwrap();
        if let Some(code) = code.strip_prefix("TML10").map(|c| &c[..2]) {
            assert!(
                before
                    .iter()
                    .any(|f| f.contains(&format!("\"TML10{code}\""))),
                "{file}: {before:?}"
            );
            infeasible += 1;
        }
    }
    assert_eq!(infeasible, 8, "every infeasible mission was checked");
}

/// Compiles `mission` (with `profile`) into `dir`; the binary's path.
fn compile(dir: &Path, mission: &Path, profile: Option<&Path>, name: &str) -> PathBuf {
    let out = dir.join(name);
    let mut args = vec![
        mission.to_str().unwrap().to_string(),
        "-o".into(),
        out.to_str().unwrap().to_string(),
    ];
    if let Some(p) = profile {
        args.extend(["--profile".into(), p.to_str().unwrap().to_string()]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = run(env!("CARGO_BIN_EXE_tmlc"), &args, None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

fn trace(binary: &Path, how: &[&str]) -> String {
    let mut args = vec![binary.to_str().unwrap(), "--trace", "-"];
    args.extend(how);
    ok(
        &run(env!("CARGO_BIN_EXE_tmlrt"), &args, None),
        &format!("{how:?}"),
    )
}

#[test]
fn a_renamed_action_flies_and_scripts_as_before() {
    let dir = support::temp_dir("tml-behavior", "flies");
    let profile = renamed_profile(&dir);
    let flights: [(&str, &[&str]); 4] = [
        ("missions/search_5_1.xml", &["--sim"]),
        (
            "missions/search_5_1.xml",
            &["--sim", "--world", "missions/worlds/obstacle_appears.toml"],
        ),
        (
            "missions/imav2016.xml",
            &["--sim", "--world", "missions/imav_world.toml"],
        ),
        ("missions/feasibility_in_flight.xml", &["--sim"]),
    ];
    for (i, (file, how)) in flights.iter().enumerate() {
        let before = compile(&dir, &root().join(file), None, &format!("{i}a.bin"));
        let after = compile(
            &dir,
            &renamed(&dir, file),
            Some(&profile),
            &format!("{i}b.bin"),
        );
        let (old, new) = (trace(&before, how), trace(&after, how));
        assert!(old.contains(OLD) && new.contains(NEW) && !new.contains(OLD));
        assert_eq!(old, new.replace(NEW, OLD), "{file} {how:?}");
    }
    for script in ["search_5_1_found", "search_5_1_timeout", "imav2016_items"] {
        let file = if script.starts_with("imav") {
            "missions/imav2016.xml"
        } else {
            "missions/search_5_1.xml"
        };
        let before = compile(&dir, &root().join(file), None, &format!("{script}a.bin"));
        let after = compile(
            &dir,
            &renamed(&dir, file),
            Some(&profile),
            &format!("{script}b.bin"),
        );
        let original = format!("missions/scripts/{script}.toml");
        let copy = renamed(&dir, &original);
        let old = trace(&before, &["--script", &original]);
        let new = trace(&after, &["--script", copy.to_str().unwrap()]);
        assert!(new.contains(NEW));
        assert_eq!(old, new.replace(NEW, OLD), "{script}");
    }
}

#[test]
fn a_second_vehicle_with_its_own_vocabulary_flies_the_search() {
    let o = run(
        env!("CARGO_BIN_EXE_tmlc"),
        &[
            "missions/quadcopter/search_5_1.xml",
            "--check",
            "--profile",
            "missions/quadcopter/quadcopter.toml",
        ],
        None,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dir = support::temp_dir("tml-behavior", "second");
    let binary = compile(
        &dir,
        &root().join("missions/quadcopter/search_5_1.xml"),
        Some(&root().join("missions/quadcopter/quadcopter.toml")),
        "search.bin",
    );
    let world = "missions/quadcopter/room.toml";
    let trace = trace(&binary, &["--sim", "--world", world]);
    for (kind, what) in [
        ("\"event\"", "Subject found"),
        ("\"action_start\"", "SPIN"),
        ("\"mission_end\"", "completed"),
    ] {
        assert!(
            trace.lines().any(|l| l.contains(kind) && l.contains(what)),
            "no {kind} with {what}:\n{trace}"
        );
    }
    let o = run(
        env!("CARGO_BIN_EXE_tmlrt"),
        &[binary.to_str().unwrap(), "--sim", "--world", world],
        None,
    );
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    // The vocabulary is its own: the built-in profile knows none of its motions.
    let o = run(
        env!("CARGO_BIN_EXE_tmlc"),
        &["missions/quadcopter/search_5_1.xml", "--check"],
        None,
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("TML0200"));
}
