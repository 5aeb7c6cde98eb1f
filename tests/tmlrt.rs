//! `tmlrt` as a user runs it: shipped missions compiled by `tmlc` and flown against the scripts
//! of `missions/scripts/`, their exit codes, summaries and JSON-lines traces; a refused binary,
//! a bad script, determinism, `--disasm` and the usage errors.

mod support;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use support::{root, run, text};

/// A fresh directory for one test's files.
fn temp_dir(test: &str) -> PathBuf {
    support::temp_dir("tmlrt-test", test)
}

fn tmlrt(args: &[&str]) -> Output {
    run(env!("CARGO_BIN_EXE_tmlrt"), args, None)
}

/// Compiles a mission (a path, or XML text through standard input) into `dir/name.bin`.
fn compile(dir: &Path, name: &str, mission: &str, extra: &[&str]) -> String {
    let out = dir.join(format!("{name}.bin"));
    let out = out.to_str().unwrap();
    let o = if mission.starts_with('<') {
        let mut args = vec!["-", "-o", out];
        args.extend(extra);
        run(env!("CARGO_BIN_EXE_tmlc"), &args, Some(mission.as_bytes()))
    } else {
        let mut args = vec![mission, "-o", out];
        args.extend(extra);
        run(env!("CARGO_BIN_EXE_tmlc"), &args, None)
    };
    assert_eq!(o.status.code(), Some(0), "tmlc: {}", text(&o.stderr));
    out.to_string()
}

/// Runs a binary against a script with a trace: the exit code, the summary and the trace lines.
fn fly(bin: &str, script: &str, dir: &Path) -> (i32, String, Vec<Value>) {
    let trace = dir.join(format!(
        "{}.jsonl",
        Path::new(script).file_stem().unwrap().to_string_lossy()
    ));
    let o = tmlrt(&[bin, "--script", script, "--trace", trace.to_str().unwrap()]);
    let code = o.status.code().expect("an exit code, not a signal");
    let lines = std::fs::read_to_string(&trace)
        .expect("the trace is written")
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    (code, text(&o.stdout), lines)
}

/// The trace's invariants: every line has `t`, `kind` and `task`; `t` never decreases; exactly
/// one `mission_start`, first, and one `mission_end`, last, with `status`.
fn well_formed(lines: &[Value]) -> &str {
    assert!(lines.len() >= 2, "{lines:?}");
    let mut t = 0.0;
    for line in lines {
        let now = line["t"].as_f64().expect("`t`");
        assert!(now >= t, "time goes back at {line}");
        t = now;
        assert!(
            line["kind"].is_string() && line.get("task").is_some(),
            "{line}"
        );
        assert!(
            line["pos"].as_array().is_some_and(|p| p.len() == 3),
            "{line}"
        );
    }
    let kinds: Vec<&str> = lines.iter().map(|l| l["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds[0], "mission_start");
    assert_eq!(kinds.iter().filter(|k| **k == "mission_start").count(), 1);
    assert_eq!(kinds.iter().filter(|k| **k == "mission_end").count(), 1);
    let last = lines.last().unwrap();
    assert_eq!(last["kind"], "mission_end");
    last["status"].as_str().expect("a status")
}

fn kinds_of<'a>(lines: &'a [Value], kind: &str) -> Vec<&'a Value> {
    lines.iter().filter(|l| l["kind"] == kind).collect()
}

#[test]
fn search_finds_the_subject_and_lands_where_it_started() {
    let dir = temp_dir("found");
    let bin = compile(&dir, "search", "missions/search_5_1.xml", &[]);
    let (code, summary, lines) = fly(&bin, "missions/scripts/search_5_1_found.toml", &dir);
    assert_eq!(code, 0, "{summary}");
    assert!(summary.contains("outcome: completed"), "{summary}");
    assert!(
        summary.contains("events fired: 1 (Subject found at 10 s)"),
        "{summary}"
    );
    assert!(summary.contains("final position: (4, 4, 0)"), "{summary}");
    assert!(
        summary.contains("actions requested: 9 (0 failed, 1 cancelled)"),
        "{summary}"
    );
    assert_eq!(well_formed(&lines), "completed");
    let memorized = kinds_of(&lines, "memorize");
    assert_eq!(memorized.len(), 1);
    assert_eq!(memorized[0]["label"], "start");
    assert_eq!(memorized[0]["point"], serde_json::json!([4.0, 4.0, 1.0]));
    let fired = kinds_of(&lines, "event");
    assert_eq!(fired[0]["name"], "Subject found");
    assert_eq!(fired[0]["task"], "Search the square/Go to corner B");
    let cancelled: Vec<_> = kinds_of(&lines, "action_end")
        .into_iter()
        .filter(|l| l["outcome"] == "cancelled")
        .collect();
    assert_eq!(
        cancelled[0]["call"], 4,
        "corner B's GO_TO_POINT is given up"
    );
    let home = kinds_of(&lines, "action_start")
        .into_iter()
        .find(|l| l["event"] == "Subject found" && l["action"] == "GO_TO_POINT")
        .expect("the flight home");
    assert_eq!(
        home["args"]["coordinates"]["point"],
        serde_json::json!([4.0, 4.0, 1.0])
    );
    for skill in ["skill_on", "skill_off"] {
        assert_eq!(kinds_of(&lines, skill).len(), 2, "{skill}");
    }
}

#[test]
fn search_aborts_on_a_low_battery() {
    let dir = temp_dir("battery");
    let bin = compile(&dir, "search", "missions/search_5_1.xml", &[]);
    let (code, summary, lines) = fly(&bin, "missions/scripts/search_5_1_low_battery.toml", &dir);
    assert_eq!(code, 3, "{summary}");
    assert!(summary.contains("outcome: aborted"), "{summary}");
    assert!(summary.contains("Low battery at 15.1 s"), "{summary}");
    assert_eq!(well_formed(&lines), "aborted");
    let fired = &kinds_of(&lines, "event")[0];
    assert!(fired["battery"].as_f64().unwrap() < 20.0, "{fired}");
    assert_eq!(lines.last().unwrap()["pos"][2], 0.0, "landed");
}

#[test]
fn an_unhandled_failure_fails_the_mission() {
    let dir = temp_dir("timeout");
    let bin = compile(&dir, "search", "missions/search_5_1.xml", &[]);
    let (code, summary, lines) = fly(&bin, "missions/scripts/search_5_1_timeout.toml", &dir);
    assert_eq!(code, 4, "{summary}");
    assert!(summary.contains("outcome: failed"), "{summary}");
    assert!(summary.contains("(1 failed, 0 cancelled)"), "{summary}");
    assert_eq!(well_formed(&lines), "failed");
    let failed: Vec<_> = kinds_of(&lines, "action_end")
        .into_iter()
        .filter(|l| l["outcome"] == "failed")
        .collect();
    assert_eq!(failed.len(), 1);
    assert_eq!(failed[0]["reason"], "timeout");
    assert_eq!(failed[0]["task"], "Search the square/Go to corner B");
    let started = kinds_of(&lines, "action_start")
        .into_iter()
        .find(|l| l["call"] == failed[0]["call"])
        .expect("its request");
    assert_eq!(started["t"], 6.1);
    assert_eq!(failed[0]["t"], 8.1, "2 s after the request");
}

#[test]
fn imav2016_runs_with_and_without_the_items() {
    let dir = temp_dir("imav");
    let bin = compile(&dir, "imav", "missions/imav2016.xml", &[]);
    let (code, summary, lines) = fly(&bin, "missions/scripts/imav2016_items.toml", &dir);
    assert_eq!(code, 0, "{summary}");
    assert_eq!(well_formed(&lines), "completed");
    let labels: Vec<&str> = kinds_of(&lines, "memorize")
        .iter()
        .map(|l| l["label"].as_str().unwrap())
        .collect();
    assert_eq!(
        labels,
        [
            "operating zone",
            "door coordinates",
            "item A coordinates",
            "bucket A coordinates"
        ]
    );
    assert!(
        kinds_of(&lines, "task_enter")
            .iter()
            .any(|l| l["task"] == "Transport item A/Drop item A")
    );
    assert!(summary.contains("final position: (0, 0, 0)"), "{summary}");

    let (code, summary, lines) = fly(&bin, "missions/scripts/imav2016_nothing_found.toml", &dir);
    assert_eq!(code, 0, "{summary}");
    assert_eq!(well_formed(&lines), "completed");
    let skipped = kinds_of(&lines, "task_skip");
    assert_eq!(skipped.len(), 1);
    assert_eq!(skipped[0]["task"], "Transport item A");

    let (code, summary, lines) = fly(&bin, "missions/scripts/imav2016_low_battery.toml", &dir);
    assert_eq!(code, 3, "{summary}");
    assert_eq!(well_formed(&lines), "aborted");
    assert!(summary.contains("battery: 12 %"), "{summary}");
}

#[test]
fn a_small_mission_gives_exactly_its_events() {
    let dir = temp_dir("small");
    let mission = r#"<mission name="m">
  <task name="up"><action name="TAKE_OFF"/></task>
  <task name="down"><action name="LAND"/></task>
</mission>"#;
    let bin = compile(&dir, "small", mission, &[]);
    let script = dir.join("script.toml");
    std::fs::write(&script, "step = 0.5\n[defaults]\nduration = 1\n").unwrap();
    let (code, summary, lines) = fly(&bin, script.to_str().unwrap(), &dir);
    assert_eq!(code, 0, "{summary}");
    assert_eq!(well_formed(&lines), "completed");
    let got: Vec<(&str, &str, f64)> = lines
        .iter()
        .map(|l| {
            (
                l["kind"].as_str().unwrap(),
                l["task"].as_str().unwrap_or("-"),
                l["t"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        got,
        [
            ("mission_start", "-", 0.0),
            ("task_enter", "-", 0.0),
            ("task_enter", "up", 0.0),
            ("action_start", "up", 0.0),
            ("action_end", "up", 1.0),
            ("task_exit", "up", 1.0),
            ("task_enter", "down", 1.0),
            ("action_start", "down", 1.0),
            ("action_end", "down", 2.0),
            ("task_exit", "down", 2.0),
            ("task_exit", "-", 2.0),
            ("mission_end", "-", 2.0),
        ]
    );
    assert_eq!(lines[4]["pos"], serde_json::json!([0.0, 0.0, 1.0]));
    assert!(
        summary.contains("simulated time: 2 s (4 steps of 0.5 s)"),
        "{summary}"
    );

    // Stripped, tasks are unknown: the states are named by index.
    let bin = compile(&dir, "stripped", mission, &["--strip"]);
    let (code, _, lines) = fly(&bin, script.to_str().unwrap(), &dir);
    assert_eq!(code, 0);
    assert_eq!(lines[2]["task"], "state 1");

    // An action that never ends meets the step limit.
    std::fs::write(&script, "[action.LAND]\nduration = inf\n").unwrap();
    let o = tmlrt(&[
        &bin,
        "--script",
        script.to_str().unwrap(),
        "--max-steps",
        "50",
    ]);
    assert_eq!(o.status.code(), Some(4), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("step limit"),
        "{}",
        text(&o.stdout)
    );
}

#[test]
fn traces_are_deterministic_and_go_to_standard_output() {
    let dir = temp_dir("determinism");
    let bin = compile(&dir, "imav", "missions/imav2016.xml", &[]);
    let args = [
        &bin[..],
        "--script",
        "missions/scripts/imav2016_items.toml",
        "--trace",
        "-",
    ];
    let (a, b) = (tmlrt(&args), tmlrt(&args));
    assert_eq!(a.status.code(), Some(0), "{}", text(&a.stderr));
    assert!(!a.stdout.is_empty());
    assert_eq!(a.stdout, b.stdout);
    assert!(
        text(&a.stderr).contains("outcome: completed"),
        "the summary goes to stderr"
    );
    for line in text(&a.stdout).lines() {
        serde_json::from_str::<Value>(line).unwrap_or_else(|e| panic!("{e}: {line}"));
    }
}

/// Runs tmlrt with its standard output a pipe whose reader is gone before anything is written:
/// the status, and standard error.
fn with_closed_stdout(args: &[&str]) -> (Option<i32>, String) {
    // The reader is closed before the process starts, so that its first write fails whatever
    // the machine's load: a reader closed after the start could let a short output through.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = Command::new(env!("CARGO_BIN_EXE_tmlrt"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::null())
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    (o.status.code(), text(&o.stderr))
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let dir = temp_dir("pipe");
    let bin = compile(&dir, "imav", "missions/imav2016.xml", &[]);
    let script = "missions/scripts/imav2016_items.toml";
    // Everything tmlrt writes on standard output: the trace, the progress and summary, the
    // disassembly, the man page.
    for args in [
        &[&bin[..], "--script", script, "--trace", "-"][..],
        &[&bin, "--script", script],
        &[&bin, "--sim", "--trace", "-"],
        &[&bin, "--sim", "--trace", "/proc/self/fd/1"],
        &[&bin, "--sim"],
        &["--disasm", &bin],
        &["--generate", "man"],
    ] {
        let (code, err) = with_closed_stdout(args);
        assert_eq!(code, Some(0), "{args:?}: {err}");
        assert!(!err.contains("error"), "{args:?}: {err}");
    }
    // The files a flight was asked for are written all the same, and are what an undisturbed
    // flight writes.
    let at = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let (trace, plot) = (at("closed.jsonl"), at("closed.svg"));
    let (code, err) = with_closed_stdout(&[&bin, "--sim", "--trace", &trace, "--plot", &plot]);
    assert_eq!(code, Some(0), "{err}");
    let (whole_trace, whole_plot) = (at("whole.jsonl"), at("whole.svg"));
    let o = tmlrt(&[
        &bin,
        "--sim",
        "--trace",
        &whole_trace,
        "--plot",
        &whole_plot,
    ]);
    assert!(o.status.code().is_some(), "{}", text(&o.stderr));
    assert_eq!(
        std::fs::read(&trace).unwrap(),
        std::fs::read(&whole_trace).unwrap()
    );
    assert_eq!(
        std::fs::read(&plot).unwrap(),
        std::fs::read(&whole_plot).unwrap()
    );
}

#[test]
fn usage_errors_say_what_is_missing() {
    let dir = temp_dir("usage-words");
    let bin = compile(&dir, "search", "missions/search_5_1.xml", &[]);
    let script = "missions/scripts/search_5_1_found.toml";
    for (args, says) in [
        (&[&bin[..]][..], &["--script", "--sim", "--disasm"][..]),
        (&[], &["--script", "--sim", "<MISSION>"]),
        (&["--sim"], &["<MISSION>"]),
        (
            &[&bin, "--sim", "--max-steps", "5"],
            &["'--max-steps <N>'", "'--sim'"],
        ),
        (
            &[&bin, "--script", script, "--world", "w.toml"],
            &["'--world <FILE>'", "'--script <FILE>'"],
        ),
        (
            &[&bin, "--script", script, "--plot", "p.svg"],
            &["'--plot <FILE>'"],
        ),
        (&[&bin, "--sim", "--disasm"], &["'--disasm'", "'--sim'"]),
    ] {
        let o = tmlrt(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = text(&o.stderr);
        for word in says {
            assert!(err.contains(word), "{args:?}: no {word} in {err}");
        }
        assert!(
            !err.contains("required arguments were not provided:\n  --script"),
            "{args:?}: --script alone is not what is missing: {err}"
        );
    }
}

#[test]
fn a_broken_world_ends_with_where_to_read_more_in_colour_when_asked() {
    let dir = temp_dir("world-colour");
    let bin = compile(&dir, "search", "missions/search_5_1.xml", &[]);
    let world = "missions/broken/worlds/TML0901_misspelt_key.toml";
    let o = tmlrt(&[&bin, "--sim", "--world", world, "--color=never"]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(!err.contains('\x1b'), "{err}");
    assert_eq!(
        err.lines().last(),
        Some("for more about this error, try `tmlc --explain TML0901`"),
        "{err}"
    );
    let o = tmlrt(&[&bin, "--sim", "--world", world, "--color=always"]);
    assert!(text(&o.stderr).contains("\x1b["), "{}", text(&o.stderr));
    let o = tmlrt(&["--help", "--color=always"]);
    assert!(text(&o.stdout).contains("\x1b["));
    let o = tmlrt(&["missing.bin", "--sim", "--color=always"]);
    assert!(
        text(&o.stderr).contains("\x1b["),
        "a plain message is coloured too"
    );
}

#[test]
fn man_page_and_completions_come_from_the_arguments() {
    support::generated::check(env!("CARGO_BIN_EXE_tmlrt"), "tmlrt", &[]);
}

#[test]
fn a_corrupted_binary_is_refused_with_its_offset() {
    let dir = temp_dir("corrupt");
    let bin = compile(&dir, "search", "missions/search_5_1.xml", &[]);
    let mut bytes = std::fs::read(&bin).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 0x10;
    std::fs::write(&bin, &bytes).unwrap();
    for args in [
        &[
            &bin[..],
            "--script",
            "missions/scripts/search_5_1_found.toml",
        ][..],
        &["--disasm", &bin[..]][..],
    ] {
        let o = tmlrt(args);
        assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
        assert!(
            text(&o.stderr).contains("refused at byte offset"),
            "{}",
            text(&o.stderr)
        );
        assert!(o.stdout.is_empty());
    }
    let o = tmlrt(&["--disasm", "missions/search_5_1.xml"]);
    assert_eq!(o.status.code(), Some(1), "an XML file is not a binary");
}

#[test]
fn a_bad_script_is_a_usage_error_with_its_place() {
    let dir = temp_dir("script");
    let bin = compile(&dir, "search", "missions/search_5_1.xml", &[]);
    let script = dir.join("bad.toml");
    std::fs::write(
        &script,
        "step = 0.1\n\n[action.GO_TO_PIONT]\nduration = 2\n",
    )
    .unwrap();
    let o = tmlrt(&[&bin, "--script", script.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.contains("bad.toml:3:9:"), "{err}");
    assert!(err.contains("did you mean `GO_TO_POINT`?"), "{err}");
    std::fs::write(
        &script,
        "[[at]]\nt = 1\nset = { RECOGNIZED_ARUCO_MARKERS = \"one\" }\n",
    )
    .unwrap();
    let o = tmlrt(&[&bin, "--script", script.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("bad.toml:3:36:"),
        "{}",
        text(&o.stderr)
    );
    let o = tmlrt(&[&bin, "--script", "missions/scripts/absent.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("cannot read script"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn disassembly_and_usage() {
    let dir = temp_dir("usage");
    let bin = compile(&dir, "search", "missions/search_5_1.xml", &[]);
    let o = tmlrt(&["--disasm", &bin]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(
        out.contains("mission \"Search for a subject (section 5.1)\""),
        "{out}"
    );
    assert!(
        out.contains("missions/search_5_1.xml:"),
        "source locations: {out}"
    );

    let o = tmlrt(&[&bin, "--sim"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    for args in [
        &[&bin[..]][..],
        &[][..],
        &[&bin[..], "--script"][..],
        &["--frobnicate"][..],
    ] {
        let o = tmlrt(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
    }
    let o = tmlrt(&[
        "missing.bin",
        "--script",
        "missions/scripts/search_5_1_found.toml",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = tmlrt(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let trace_over_input = [
        &bin[..],
        "--script",
        "missions/scripts/search_5_1_found.toml",
        "--trace",
        &bin[..],
    ];
    let o = tmlrt(&trace_over_input);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        tml_runtime::load(&std::fs::read(&bin).unwrap()).is_ok(),
        "the input is intact"
    );
}

#[test]
fn a_png_plot_is_a_png_of_the_svgs_size() {
    let dir = temp_dir("png");
    let bin = compile(&dir, "search", "missions/search_5_1.xml", &[]);
    let (png, svg) = (dir.join("flight.PNG"), dir.join("flight.svg"));
    for path in [&png, &svg] {
        let o = tmlrt(&[&bin, "--sim", "--plot", path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    }
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "not an SVG under a PNG's name"
    );
    let decoder = png::Decoder::new(std::io::Cursor::new(&bytes[..]));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).expect("it decodes");
    let svg = std::fs::read_to_string(&svg).unwrap();
    let size = format!("width=\"{}\" height=\"{}\"", info.width, info.height);
    assert!(svg.contains(&size), "{size} in {}", &svg[..200]);
    let o = tmlrt(&[&bin, "--sim", "--plot", png.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        std::fs::read(&png).unwrap() == bytes,
        "the same bytes twice"
    );
}

#[test]
fn the_simulators_options_are_refused_beside_a_script() {
    let dir = temp_dir("sim-only");
    let bin = compile(&dir, "search", "missions/search_5_1.xml", &[]);
    let script = "missions/scripts/search_5_1_found.toml";
    for flag in [
        &["--max-time", "1"][..],
        &["--seed", "3"],
        &["--sample-every", "1"],
        &["--realtime"],
        &["--no-flight-checks"],
    ] {
        let o = tmlrt(&[&[&bin[..], "--script", script][..], flag].concat());
        assert_eq!(o.status.code(), Some(2), "{flag:?}: {}", text(&o.stderr));
        assert!(
            text(&o.stderr).contains("cannot be used with"),
            "{}",
            text(&o.stderr)
        );
    }
}
