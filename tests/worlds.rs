//! Worlds through the binaries, as a user gives them: `tmlc --world` with a good world and with
//! every broken world of `missions/broken/worlds/`, `world =` in `tml.toml` and which of two
//! nested `tml.toml` decides, and `tmlrt --sim` ending on an empty battery.

mod support;

use std::path::Path;
use std::process::Output;
use support::{root, run, run_in, temp_dir, text};

const TMLC: &str = env!("CARGO_BIN_EXE_tmlc");
const TMLRT: &str = env!("CARGO_BIN_EXE_tmlrt");

/// 0.05 m from the pole of the default world: TML1000 there, nothing in the empty room.
const NEAR_THE_POLE: &str = "missions/infeasible/TML1000_too_close_to_the_pole.xml";

fn codes(o: &Output) -> Vec<String> {
    let err = text(&o.stderr);
    let mut found: Vec<String> = err
        .match_indices("[TML")
        .map(|(i, _)| err[i + 1..i + 8].to_string())
        .collect();
    found.dedup();
    found
}

#[test]
fn tmlc_checks_a_mission_in_the_world_it_is_given() {
    let o = run(TMLC, &[NEAR_THE_POLE, "--check"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let o = run(
        TMLC,
        &[
            NEAR_THE_POLE,
            "--check",
            "--world",
            "missions/default_world.toml",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    assert_eq!(codes(&o), ["TML1000"], "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains(&format!("{NEAR_THE_POLE}:10:")),
        "{}",
        text(&o.stderr)
    );
    assert!(!text(&o.stderr).contains("no `--world` given"));
    let o = run(
        TMLC,
        &[
            NEAR_THE_POLE,
            "--check",
            "--world",
            "missions/worlds/empty_room.toml",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(o.stderr.is_empty(), "{}", text(&o.stderr));
}

/// Each broken world is reported as a mission is, with its code and its place in the world
/// file, and tmlc exits 1 without compiling anything.
#[test]
fn tmlc_reports_a_broken_world_and_compiles_nothing() {
    let dir = temp_dir("tml-worlds", "broken");
    let out = dir.join("m.bin");
    let mut worlds: Vec<_> = std::fs::read_dir(root().join("missions/broken/worlds"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    worlds.sort();
    assert!(worlds.len() >= 7, "{} broken worlds", worlds.len());
    for world in &worlds {
        let name = world.file_name().unwrap().to_string_lossy().into_owned();
        let code = &name[..7];
        let path = format!("missions/broken/worlds/{name}");
        let o = run(
            TMLC,
            &[
                "missions/search_5_1.xml",
                "--world",
                &path,
                "-o",
                out.to_str().unwrap(),
            ],
            None,
        );
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{name}: {err}");
        assert!(codes(&o).contains(&code.to_string()), "{name}: {err}");
        assert!(
            codes(&o).iter().all(|c| c.starts_with("TML09")),
            "{name}: {err}"
        );
        assert!(err.contains(&format!("┌─ {path}:")), "{name}: {err}");
        assert!(
            err.contains(&format!("could not read the world `{path}`")),
            "{name}: {err}"
        );
        assert!(!out.exists(), "{name}: nothing is compiled");
        // As JSON lines, on the world file.
        let o = run(
            TMLC,
            &[
                "missions/search_5_1.xml",
                "--check",
                "--world",
                &path,
                "--error-format=json",
            ],
            None,
        );
        assert_eq!(o.status.code(), Some(1), "{name}");
        let lines: Vec<serde_json::Value> = text(&o.stderr)
            .lines()
            .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{name}: {e}: {l}")))
            .collect();
        let diagnostics: Vec<&serde_json::Value> =
            lines.iter().filter(|l| !l["code"].is_null()).collect();
        assert!(
            diagnostics
                .iter()
                .any(|d| d["code"] == code && d["file"] == path.as_str()),
            "{name}: {lines:?}"
        );
        for d in diagnostics {
            assert!(d["primary"]["line"].as_u64().unwrap() >= 1, "{name}: {d}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A project: `outer/tml.toml`, `outer/inner/tml.toml` and the mission in `outer/inner/`.
fn project(dir: &Path, outer: &str, inner: Option<&str>) {
    let inner_dir = dir.join("outer/inner");
    std::fs::create_dir_all(&inner_dir).unwrap();
    std::fs::copy(
        root().join("missions/default_world.toml"),
        dir.join("outer/pole.toml"),
    )
    .unwrap();
    std::fs::copy(
        root().join("missions/worlds/empty_room.toml"),
        inner_dir.join("empty.toml"),
    )
    .unwrap();
    std::fs::copy(root().join(NEAR_THE_POLE), inner_dir.join("m.xml")).unwrap();
    std::fs::write(dir.join("outer/tml.toml"), outer).unwrap();
    let inner_file = inner_dir.join("tml.toml");
    match inner {
        Some(text) => std::fs::write(&inner_file, text).unwrap(),
        None => {
            let _ = std::fs::remove_file(&inner_file);
        }
    }
}

#[test]
fn the_nearest_tml_toml_gives_the_world() {
    let dir = temp_dir("tml-worlds", "nested");
    let check = |dir: &Path, extra: &[&str]| {
        let mut args = vec!["m.xml", "--check"];
        args.extend(extra);
        run_in(&dir.join("outer/inner"), TMLC, &args, None)
    };
    // The outer one alone: its world, relative to it.
    project(&dir, "world = \"pole.toml\"\n", None);
    let o = check(&dir, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    assert_eq!(codes(&o), ["TML1000"], "{}", text(&o.stderr));
    // A nearer one decides alone: its own world, or none when it names none.
    for (inner, flagged) in [
        ("world = \"empty.toml\"\n", false),
        ("", false),
        ("world = \"../pole.toml\"\n", true),
    ] {
        project(&dir, "world = \"pole.toml\"\n", Some(inner));
        let o = check(&dir, &[]);
        let err = text(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(i32::from(flagged)),
            "{inner:?}: {err}"
        );
        assert_eq!(codes(&o).contains(&"TML1000".to_string()), flagged, "{err}");
    }
    // `--world` wins over both.
    project(
        &dir,
        "world = \"pole.toml\"\n",
        Some("world = \"../pole.toml\"\n"),
    );
    let o = check(&dir, &["--world", "empty.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    // A broken world named by the nearest one stops tmlc, pointing into the world file.
    project(
        &dir,
        "world = \"pole.toml\"\n",
        Some("world = \"broken.toml\"\n"),
    );
    std::fs::copy(
        root().join("missions/broken/worlds/TML0903_no_bounds.toml"),
        dir.join("outer/inner/broken.toml"),
    )
    .unwrap();
    let o = check(&dir, &[]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(codes(&o).contains(&"TML0903".to_string()), "{err}");
    assert!(err.contains("broken.toml:"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A mission that hovers a minute, in the section 5.1 room with a battery of `initial` %
/// drained 1 % a second in the air, with the simulator's options `extra`.
fn fly_with_battery(dir: &Path, initial: f64, extra: &[&str]) -> Output {
    let mission = dir.join("hover.xml");
    std::fs::write(
        &mission,
        "<mission name=\"Hover\">\n  <task name=\"Take off\"><action name=\"TAKE_OFF\"/></task>\n  \
         <task name=\"Wait\"><action name=\"WAIT\"><argument name=\"duration\" value=\"60\"/></action></task>\n  \
         <task name=\"Land\"><action name=\"LAND\"/></task>\n</mission>\n",
    )
    .unwrap();
    let bin = dir.join("hover.bin");
    let o = run(
        TMLC,
        &[mission.to_str().unwrap(), "-o", bin.to_str().unwrap()],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let world = dir.join(format!("battery-{initial}.toml"));
    std::fs::write(
        &world,
        format!(
            "[bounds]\nx = [0.0, 9.0]\ny = [-1.0, 13.0]\nceiling = 3.0\n\n[start]\nposition = [4.0, 4.0]\n\n\
             [battery]\ninitial = {initial:?}\ndrain_per_second = 1.0\ndrain_per_metre = 0.0\n\
             drain_per_skill_second = 0.0\n"
        ),
    )
    .unwrap();
    let mut args = vec![
        bin.to_str().unwrap(),
        "--sim",
        "--world",
        world.to_str().unwrap(),
    ];
    args.extend(extra);
    run(TMLRT, &args, None)
}

/// The battery runs out in the air when the checks in flight, which refuse the minute's hover
/// with 5 % left, are off; with them the hover is refused instead. Both exit 4.
#[test]
fn tmlrt_sim_exits_4_when_the_battery_runs_out() {
    let dir = temp_dir("tml-worlds", "battery");
    let o = fly_with_battery(&dir, 5.0, &[]);
    let summary = text(&o.stdout);
    assert_eq!(o.status.code(), Some(4), "{summary}{}", text(&o.stderr));
    assert!(
        summary.contains("WAIT fails: infeasible: c2 battery")
            && summary.contains("outcome: failed\n"),
        "{summary}"
    );
    let o = fly_with_battery(&dir, 5.0, &["--no-flight-checks"]);
    let summary = text(&o.stdout);
    assert_eq!(o.status.code(), Some(4), "{summary}{}", text(&o.stderr));
    assert!(
        summary.contains("outcome: failed: the battery is empty; the vehicle falls at ("),
        "{summary}"
    );
    assert!(summary.contains("battery: 0 %"), "{summary}");
    // About 5 s in the air: it never got through the minute's hover.
    let seconds: f64 = summary
        .lines()
        .find_map(|l| l.strip_prefix("simulated time: "))
        .and_then(|l| l.split(' ').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("{summary}"));
    assert!(seconds > 4.0 && seconds < 10.0, "{summary}");
    // The same flight on a full battery completes.
    let o = fly_with_battery(&dir, 100.0, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("outcome: completed"));
    std::fs::remove_dir_all(&dir).ok();
}
