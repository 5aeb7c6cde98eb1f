//! `tmlc` as a user runs it: exit codes, standard input, both renderings, `--explain`, the
//! binary (`-o`, the default name, `--strip`, `--emit=asm`).

mod support;

use std::io::Write;
use std::process::{Command, Output, Stdio};

fn tmlc(args: &[&str], stdin: Option<&[u8]>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_tmlc"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("tmlc runs");
    if let Some(input) = stdin {
        // A usage error may end tmlc before it reads its input.
        let _ = child.stdin.take().unwrap().write_all(input);
    }
    drop(child.stdin.take());
    child.wait_with_output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const WARNS: &str = r#"<mission name="m">
  <task name="t"><action name="HOVER"><argument name="duration" value="2"/></action></task>
</mission>"#;

const BROKEN: &str = r#"<mission name="m">
  <task name="t"><action name="GO_TO_POINT"><argument name="coordinates" value="(1, 2)"/></action></task>
  <task name="u"><action name="TAKEOF"/></task>
</mission>"#;

#[test]
fn clean_mission_exits_zero_silently() {
    let o = tmlc(&["missions/search_5_1.xml", "--check"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
}

#[test]
fn warnings_pass_unless_denied() {
    let o = tmlc(&["-", "--check"], Some(WARNS.as_bytes()));
    assert_eq!(o.status.code(), Some(0));
    assert!(stderr(&o).contains("warning[TML0206]"), "{}", stderr(&o));
    assert!(stderr(&o).contains("<stdin>:2:"), "{}", stderr(&o));
    let o = tmlc(&["-", "--check", "-D", "warnings"], Some(WARNS.as_bytes()));
    assert_eq!(o.status.code(), Some(1));
    // Denied, a warning is reported as the error it now is, as rustc reports it.
    let err = stderr(&o);
    assert!(
        err.contains("error[TML0206]") && !err.contains("warning[TML0206]"),
        "{err}"
    );
    assert!(
        err.contains("`-D warnings` makes every warning an error"),
        "{err}"
    );
    assert!(
        err.contains("error: could not check the mission: 1 error"),
        "{err}"
    );
    assert!(err.contains("tmlc --explain TML0206"), "{err}");
    let o = tmlc(&["-", "--check", "-Dwarnings"], Some(WARNS.as_bytes()));
    assert_eq!(o.status.code(), Some(1));
}

/// A D0 form (TML0206) and a name in the wrong case (TML0205): two warnings.
const TWO_WARNINGS: &str = r#"<mission name="m">
  <task name="t"><action name="HOVER"><argument name="duration" value="2"/></action></task>
  <task name="u"><action name="land"/></task>
</mission>"#;

/// The codes of the diagnostics reported, each with its level, in order.
fn reported(args: &[&str]) -> (Option<i32>, Vec<String>) {
    let mut all = vec!["-", "--check"];
    all.extend(args);
    let o = tmlc(&all, Some(TWO_WARNINGS.as_bytes()));
    let err = stderr(&o);
    let found = err
        .lines()
        .filter(|l| l.starts_with("warning[") || l.starts_with("error["))
        .map(|l| l.split(']').next().unwrap().to_string() + "]")
        .collect();
    (o.status.code(), found)
}

#[test]
fn per_code_levels_hide_deny_and_restore_warnings_the_last_one_winning() {
    let both = ["warning[TML0206]", "warning[TML0205]"];
    assert_eq!(reported(&[]), (Some(0), both.map(String::from).to_vec()));
    let cases: [(&[&str], i32, &[&str]); 11] = [
        (&["-A", "TML0206"], 0, &["warning[TML0205]"]),
        (&["-ATML0206", "-A", "205"], 0, &[]),
        (&["-A", "warnings"], 0, &[]),
        (
            &["-D", "TML0206"],
            1,
            &["error[TML0206]", "warning[TML0205]"],
        ),
        (
            &["-D", "warnings"],
            1,
            &["error[TML0206]", "error[TML0205]"],
        ),
        (&["-W", "warnings"], 0, &both),
        (
            &["-D", "warnings", "-W", "TML0205"],
            1,
            &["error[TML0206]", "warning[TML0205]"],
        ),
        (&["-D", "TML0205", "-W", "warnings"], 0, &both),
        (&["-D", "warnings", "-A", "TML0206"], 1, &["error[TML0205]"]),
        (
            &["-A", "TML0206", "-D", "warnings"],
            1,
            &["error[TML0206]", "error[TML0205]"],
        ),
        (&["-A", "tml0206", "-W", "0206", "-D", "TML0200"], 0, &both),
    ];
    for (args, status, expected) in cases {
        let expected: Vec<String> = expected.iter().map(|s| s.to_string()).collect();
        assert_eq!(reported(args), (Some(status), expected), "{args:?}");
    }
    // A denied warning says which flag made it an error; the summary counts what is reported.
    let o = tmlc(
        &["-", "--check", "-D", "TML0206"],
        Some(TWO_WARNINGS.as_bytes()),
    );
    let err = stderr(&o);
    assert!(
        err.contains("`-D TML0206` makes this warning an error"),
        "{err}"
    );
    assert!(
        err.contains("could not check the mission: 1 error, 1 warning"),
        "{err}"
    );
    let o = tmlc(
        &["-", "--check", "-A", "TML0206"],
        Some(TWO_WARNINGS.as_bytes()),
    );
    assert!(
        stderr(&o).contains("warning: 1 warning emitted"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn per_code_levels_refuse_unknown_codes_and_lowered_errors() {
    let refused = |args: &[&str]| {
        let mut all = vec!["-", "--check"];
        all.extend(args);
        let o = tmlc(&all, Some(TWO_WARNINGS.as_bytes()));
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(!err.contains("[TML0205]"), "nothing is checked: {err}");
        err
    };
    let err = refused(&["-D", "TML0207"]);
    assert!(
        err.contains("no diagnostic code or group `TML0207`; did you mean `-D TML0206`?"),
        "{err}"
    );
    let err = refused(&["-A", "TML0602", "-W", "warning"]);
    assert!(err.contains("did you mean `-W warnings`?"), "{err}");
    let err = refused(&["-D", "nonsense"]);
    assert!(err.contains("codes look like TML0602"), "{err}");
    for flag in ["-A", "-W"] {
        let err = refused(&[flag, "TML0200"]);
        assert!(
            err.contains(&format!("`{flag} TML0200`: TML0200 (an action the vehicle profile does not have) is an error")),
            "{err}"
        );
    }
}

#[test]
fn per_code_levels_apply_to_json_every_mission_and_fix() {
    let o = tmlc(
        &[
            "-",
            "--check",
            "--error-format=json",
            "-D",
            "TML0206",
            "-A",
            "TML0205",
        ],
        Some(TWO_WARNINGS.as_bytes()),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let lines: Vec<serde_json::Value> = stderr(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 1, "{}", stderr(&o));
    assert_eq!(lines[0]["code"], "TML0206");
    assert_eq!(lines[0]["severity"], "error");
    assert_eq!(
        lines[0]["notes"][0],
        "`-D TML0206` makes this warning an error"
    );
    // Every mission of the run.
    let dir = temp_dir("levels");
    let (a, b) = (dir.join("a.xml"), dir.join("b.xml"));
    std::fs::write(&a, TWO_WARNINGS).unwrap();
    std::fs::write(&b, WARNS).unwrap();
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let o = tmlc(
        &["--check", a, b, "-D", "TML0206", "--error-format=json"],
        None,
    );
    let levels: Vec<(String, String)> = stderr(&o)
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
        .map(|v| (v["code"].to_string(), v["severity"].to_string()))
        .collect();
    let pair = |c: &str, l: &str| (format!("{c:?}"), format!("{l:?}"));
    assert_eq!(
        levels,
        [
            pair("TML0206", "error"),
            pair("TML0205", "warning"),
            pair("TML0206", "error")
        ]
    );
    // `--fix` leaves the fixes of an allowed code alone, and reports at the levels given.
    let o = tmlc(
        &["--fix", "-", "-A", "TML0206"],
        Some(TWO_WARNINGS.as_bytes()),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let fixed = String::from_utf8_lossy(&o.stdout);
    assert!(
        fixed.contains(r#"name="HOVER""#) && fixed.contains(r#"name="LAND""#),
        "{fixed}"
    );
    let err = stderr(&o);
    assert!(
        err.contains("(1 fix: 1 TML0205)") && !err.contains("TML0206"),
        "{err}"
    );
    let o = tmlc(&["--fix", "-", "-D", "warnings"], Some(WARNS.as_bytes()));
    assert_eq!(
        o.status.code(),
        Some(0),
        "the warning is fixed: {}",
        stderr(&o)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_error_is_reported_in_one_run() {
    let o = tmlc(&["-", "--check"], Some(BROKEN.as_bytes()));
    assert_eq!(o.status.code(), Some(1));
    let text = stderr(&o);
    assert!(text.contains("error[TML0304]"), "{text}");
    assert!(text.contains("error[TML0200]"), "{text}");
    assert!(text.contains("did you mean"), "{text}");
    assert!(text.contains("2 errors"), "{text}");
}

#[test]
fn json_lines_carry_positions_in_characters() {
    let source =
        "<mission name=\"m\">\n  <task name=\"é\"><action name=\"LANDD\"/></task>\n</mission>\n";
    let o = tmlc(
        &["-", "--check", "--error-format=json"],
        Some(source.as_bytes()),
    );
    assert_eq!(o.status.code(), Some(1));
    let lines: Vec<serde_json::Value> = stderr(&o)
        .lines()
        .map(|l| serde_json::from_str(l).expect("each line is one JSON object"))
        .collect();
    assert_eq!(lines.len(), 1, "{}", stderr(&o));
    let d = &lines[0];
    assert_eq!(d["severity"], "error");
    assert_eq!(d["code"], "TML0200");
    assert_eq!(d["file"], "<stdin>");
    assert_eq!(d["primary"]["line"], 2);
    assert_eq!(
        d["primary"]["column"], 32,
        "columns count characters, not bytes"
    );
    assert_eq!(d["primary"]["end_column"], 37);
    assert_eq!(d["primary"]["byte_start"], 51);
    for key in ["labels", "notes", "help", "suggestions"] {
        assert!(d[key].is_array(), "{key}");
    }
    let fix = &d["suggestions"][0];
    assert_eq!(fix["edits"][0]["replacement"], "LAND");
    assert_eq!(fix["applicability"], "maybe-incorrect");
}

#[test]
fn usage_and_io_problems_exit_two() {
    for args in [
        &[
            "--dry-run",
            "missions/search_5_1.xml",
            "-o",
            "/tmp/tml-never-written.bin",
        ][..],
        &["--dry-run", "missions/search_5_1.xml", "--strip"],
        &["--dry-run", "missions/search_5_1.xml", "--check"],
        &["--color=never", "fmt", "missions/search_5_1.xml"],
        &["--error-format=json", "schema"],
        &["--check"],
        &["no/such/file.xml", "--check"],
        &["--bogus"],
        &["missions/search_5_1.xml", "-D", "nonsense"],
        &["missions/search_5_1.xml", "-A", "TML0200"],
    ] {
        let o = tmlc(args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
    assert!(!std::path::Path::new("/tmp/tml-never-written.bin").exists());
    assert!(!std::path::Path::new("missions/search_5_1.bin").exists());
    let o = tmlc(
        &[
            "missions/search_5_1.xml",
            "--check",
            "--profile",
            "no/such/profile.toml",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
}

/// `-D` takes `warnings`; another value is a usage error, said before anything is read or
/// written (the mission checks clean, so that the value is what is refused).
#[test]
fn deny_takes_warnings_and_refuses_other_values() {
    let dir = temp_dir("deny");
    let out = dir.join("m.bin");
    let out = out.to_str().unwrap();
    for args in [
        &["missions/search_5_1.xml", "--check", "-D", "nonsense"][..],
        &["missions/search_5_1.xml", "--check", "-Dfoo"],
        &[
            "missions/search_5_1.xml",
            "-D",
            "warnings",
            "-D",
            "foo",
            "-o",
            out,
        ],
        &["-", "--check", "-D", "foo"],
    ] {
        let value = if args.contains(&"nonsense") {
            "nonsense"
        } else {
            "foo"
        };
        let o = tmlc(args, Some(WARNS.as_bytes()));
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(
            err,
            format!(
                "error: `-D {value}`: no diagnostic code or group `{value}`; codes look like TML0602, and `warnings` is every warning\n"
            ),
            "{args:?}"
        );
        assert!(o.stdout.is_empty(), "{args:?}");
    }
    assert!(!std::path::Path::new(out).exists(), "nothing was written");
    // The same mission with `-D warnings` alone: clean, written.
    let o = tmlc(
        &["missions/search_5_1.xml", "-D", "warnings", "-o", out],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(std::path::Path::new(out).exists());
    // In JSON mode the refusal is a JSON line too.
    let o = tmlc(
        &[
            "missions/search_5_1.xml",
            "--check",
            "-D",
            "foo",
            "--error-format=json",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_str(stderr(&o).trim_end()).unwrap();
    assert_eq!(
        v["message"],
        "`-D foo`: no diagnostic code or group `foo`; codes look like TML0602, and `warnings` is every warning"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn in_json_mode_every_line_is_json_usage_and_io_problems_too() {
    let dir = temp_dir("json-problems");
    std::fs::create_dir_all(dir.join("folder")).unwrap();
    let folder = dir.join("folder");
    let folder = folder.to_str().unwrap();
    let cases: [&[&str]; 7] = [
        &["no/such/file.xml", "--check", "--error-format=json"],
        &[
            "--error-format",
            "json",
            "missions/search_5_1.xml",
            "-o",
            folder,
        ],
        &["--error-format=json", "--bogus"],
        &["--error-format=json", "a.xml", "b.xml", "-o", "x.bin"],
        &["fmt", "--error-format=json", "no/such/file.xml"],
        &["--fix", "--error-format=json", "no/such/file.xml"],
        &[
            "missions/search_5_1.xml",
            "--check",
            "--error-format=json",
            "--profile",
            "no/such/profile.toml",
        ],
    ];
    for args in cases {
        let o = tmlc(args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(!err.is_empty(), "{args:?}");
        for line in err.lines() {
            let v: serde_json::Value = serde_json::from_str(line)
                .unwrap_or_else(|e| panic!("{args:?}: not a JSON line ({e}): {line}"));
            assert_eq!(v["severity"], "error", "{line}");
            assert!(v["code"].is_null() && v["primary"].is_null(), "{line}");
            assert!(!v["message"].as_str().unwrap().is_empty(), "{line}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn broken_profile_is_diagnosed_like_a_mission() {
    let dir = std::env::temp_dir().join(format!("tmlc-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("broken.toml");
    std::fs::write(
        &path,
        "[profile]\nname = \"x\"\n[[action]]\nname = \"A\"\ncategory = \"flying\"\n",
    )
    .unwrap();
    let o = tmlc(
        &[
            "missions/search_5_1.xml",
            "--check",
            "--profile",
            path.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("error[TML0701]"), "{}", stderr(&o));
    assert!(stderr(&o).contains("broken.toml:5:"), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_printed_profile_loads_and_checks_our_missions() {
    let o = tmlc(&["--print-profile"], None);
    assert_eq!(o.status.code(), Some(0));
    let dir = std::env::temp_dir().join(format!("tmlc-profile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("p.toml");
    std::fs::write(&path, &o.stdout).unwrap();
    let o = tmlc(
        &[
            "missions/imav2016.xml",
            "--check",
            "--profile",
            path.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn explain_prints_every_code() {
    for info in tml_compiler::codes::ALL {
        let code = info.code.to_string();
        let o = tmlc(&["--explain", &code], None);
        assert_eq!(o.status.code(), Some(0), "{code}");
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(text.starts_with(&format!("# {code}")), "{code}: {text}");
        assert!(
            text.contains("## Example") && text.contains("## Fix"),
            "{code} explains with examples"
        );
    }
    let o = tmlc(&["--explain", "TML9999"], None);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn junk_never_crashes() {
    let inputs: [&[u8]; 6] = [b"", b"\x00\x01\x02\xff\xfe", b"<mission", b"<<<>>>", b"<!DOCTYPE x [<!ENTITY a \"b\">]><mission name=\"&a;\"/>", b"\xef\xbb\xbf<mission name=\"m\"><task name=\"t\"><action name=\"LAND\"/></task></mission>"];
    for input in inputs {
        let o = tmlc(&["-", "--check"], Some(input));
        let code = o.status.code();
        assert!(
            matches!(code, Some(0) | Some(1)),
            "{input:?}: {code:?} {}",
            stderr(&o)
        );
        let o = tmlc(&["-", "--check", "--error-format=json"], Some(input));
        for line in stderr(&o).lines() {
            serde_json::from_str::<serde_json::Value>(line).expect("JSON lines");
        }
    }
}

fn temp_dir(test: &str) -> std::path::PathBuf {
    support::temp_dir("tmlc", test)
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// What the library prints for a mission, for comparing with what `tmlc` prints.
fn library_ir(path: &str, optimize: bool) -> String {
    use tml_compiler::compile::{Options, compile_bytes};
    use tml_compiler::profile::Profile;
    let profile = Profile::builtin();
    let bytes = std::fs::read(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
    let compiled = compile_bytes(
        &bytes,
        &profile,
        &tml_compiler::limits::InputLimits::default(),
        Options { optimize },
    );
    tml_compiler::ir::text::print(&compiled.module.expect("compiles"), &profile)
}

#[test]
fn emit_ir_prints_the_state_machine() {
    let o = tmlc(&["missions/search_5_1.xml", "--emit=ir"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.starts_with("module \"Search for a subject (section 5.1)\"\n"),
        "{text}"
    );
    for part in [
        "\nstates\n",
        "compound \"Search the square\"",
        "entry +AVOID_OBSTACLES +RECOGNIZE_ARUCO_MARKERS",
        "do GO_TO_POINT(coordinates: label \"start\")",
        "\"Subject found\"  scope [5] \"Search the square\"  if RECOGNIZED_ARUCO_MARKERS includes 1",
        "\nfinals\n",
    ] {
        assert!(text.contains(part), "{part:?} in\n{text}");
    }
    assert_eq!(text, library_ir("missions/search_5_1.xml", true));
}

#[test]
fn o0_prints_the_unoptimized_machine() {
    for path in ["missions/search_5_1.xml", "missions/imav2016.xml"] {
        let o = tmlc(&[path, "--emit=ir", "-O0"], None);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert_eq!(stdout(&o), library_ir(path, false), "{path}");
        let o = tmlc(&[path, "--emit", "ir", "-O", "1"], None);
        assert_eq!(stdout(&o), library_ir(path, true), "{path}");
    }
}

#[test]
fn emit_dot_prints_a_graph() {
    let o = tmlc(&["missions/search_5_1.xml", "--emit=dot"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.starts_with("digraph \"Search for a subject (section 5.1)\" {\n"),
        "{text}"
    );
    assert!(text.ends_with("}\n"), "{text}");
    for part in [
        "compound=true;",
        "subgraph cluster_5 {",
        "label=\"Search the square\\n+AVOID_OBSTACLES +RECOGNIZE_ARUCO_MARKERS\";",
        "shape=doublecircle",
        "[ltail=cluster_5, style=dashed, label=\"Subject found\"]",
    ] {
        assert!(text.contains(part), "{part:?} in\n{text}");
    }
    let o = tmlc(&["missions/search_5_1.xml", "--emit=dot", "-O0"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn output_file_is_written_atomically() {
    let dir = temp_dir("output");
    let out = dir.join("search.ir");
    std::fs::write(&out, "old contents").unwrap();
    let o = tmlc(
        &[
            "missions/search_5_1.xml",
            "--emit=ir",
            "-o",
            out.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    let printed = tmlc(&["missions/search_5_1.xml", "--emit=ir"], None);
    assert_eq!(std::fs::read(&out).unwrap(), printed.stdout);
    let dash = tmlc(&["missions/search_5_1.xml", "--emit=ir", "-o", "-"], None);
    assert_eq!(dash.stdout, printed.stdout, "`-o -` is standard output");
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["search.ir"], "no temporary file is left behind");
    let o = tmlc(
        &[
            "missions/search_5_1.xml",
            "--emit=dot",
            "-o",
            dir.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2), "a folder is not overwritten");
    assert!(dir.is_dir());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn output_never_overwrites_the_mission() {
    let dir = temp_dir("refuse");
    let mission = dir.join("m.xml");
    let original = std::fs::read("missions/search_5_1.xml").unwrap();
    std::fs::write(&mission, &original).unwrap();
    let m = mission.to_str().unwrap();
    let dotted = format!("{}/./m.xml", dir.display());
    let mut aliases = vec![m.to_string(), dotted];
    #[cfg(unix)]
    {
        let link = dir.join("link.xml");
        std::os::unix::fs::symlink(&mission, &link).unwrap();
        let hard = dir.join("hard.xml");
        std::fs::hard_link(&mission, &hard).unwrap();
        aliases.push(link.to_string_lossy().into_owned());
        aliases.push(hard.to_string_lossy().into_owned());
    }
    for out in &aliases {
        let o = tmlc(&[m, "--emit=ir", "-o", out], None);
        assert_eq!(o.status.code(), Some(2), "{out}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("refusing to overwrite"),
            "{}",
            stderr(&o)
        );
        assert_eq!(std::fs::read(&mission).unwrap(), original, "{out}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// In binary mode too (the default output, `-o`): the mission named as its own output is
/// refused, in any spelling of its path, and stays as it was.
#[test]
fn a_binary_never_overwrites_the_mission() {
    let dir = temp_dir("refuse-binary");
    let mission = dir.join("m.xml");
    let original = std::fs::read("missions/search_5_1.xml").unwrap();
    std::fs::write(&mission, &original).unwrap();
    let m = mission.to_str().unwrap();
    let dotted = format!("{}/./m.xml", dir.display());
    for args in [
        &[m, "-o", m][..],
        &[m, "-o", &dotted],
        &[m, "--strip", "-o", m],
    ] {
        let o = tmlc(args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("refusing to overwrite"),
            "{args:?}: {}",
            stderr(&o)
        );
        assert_eq!(std::fs::read(&mission).unwrap(), original, "{args:?}");
    }
    // Relative to the folder it runs in, as a user types it.
    let o = Command::new(env!("CARGO_BIN_EXE_tmlc"))
        .args(["m.xml", "-o", "m.xml"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("refusing to overwrite"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(&mission).unwrap(), original);
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers, ["m.xml"], "nothing else was written");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn errors_and_denied_warnings_emit_nothing() {
    let dir = temp_dir("errors");
    let out = dir.join("out.ir");
    let o = tmlc(
        &["-", "--emit=ir", "-o", out.to_str().unwrap()],
        Some(BROKEN.as_bytes()),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("could not compile the mission: 2 errors"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
    let o = tmlc(&["-", "--emit=dot"], Some(BROKEN.as_bytes()));
    assert_eq!(o.status.code(), Some(1));
    assert!(o.stdout.is_empty());
    let o = tmlc(
        &["-", "--emit=ir", "-D", "warnings"],
        Some(WARNS.as_bytes()),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(o.stdout.is_empty());
    let o = tmlc(&["-", "--emit=ir"], Some(WARNS.as_bytes()));
    assert_eq!(o.status.code(), Some(0));
    assert!(
        stdout(&o).contains("do WAIT(duration: 2)"),
        "{}",
        stdout(&o)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn emit_options_are_checked() {
    for args in [
        &["missions/search_5_1.xml", "--check", "-o", "x.bin"][..],
        &["missions/search_5_1.xml", "--check", "--strip"],
        &["missions/search_5_1.xml", "--emit=ir", "--strip"],
        &["missions/search_5_1.xml", "--emit=dot", "--strip"],
        &["missions/search_5_1.xml", "--check", "--emit=ir"],
        &["missions/search_5_1.xml", "--emit=ir", "-O2"],
        &["missions/search_5_1.xml", "--emit=bytecode"],
        &["missions/search_5_1.xml", "--check", "-O0"],
    ] {
        let o = tmlc(args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn junk_never_crashes_when_emitting() {
    let inputs: [&[u8]; 4] = [
        b"",
        b"\x00\x01\x02\xff\xfe",
        b"<mission name=\"\\\"\"><task name=\"\\\"\"><action name=\"LAND\"/></task></mission>",
        b"<mission name=\"m\"><task name=\"t\"><repeat times=\"4294967295\"/><action name=\"LAND\"/></task></mission>",
    ];
    for input in inputs {
        for form in ["--emit=ir", "--emit=dot", "--emit=asm", "-o-"] {
            let o = tmlc(&["-", form], Some(input));
            let code = o.status.code();
            assert!(
                matches!(code, Some(0) | Some(1)),
                "{input:?}: {code:?} {}",
                stderr(&o)
            );
        }
    }
}

/// The missions in `missions/`, as paths relative to the project.
fn own_missions() -> Vec<String> {
    let mut found: Vec<String> =
        std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/missions"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "xml"))
            .map(|p| format!("missions/{}", p.file_name().unwrap().to_string_lossy()))
            .collect();
    found.sort();
    found
}

fn load(bytes: &[u8]) -> tml_runtime::Verified {
    tml_runtime::load(bytes).unwrap_or_else(|e| panic!("the runtime loads it: {e}"))
}

#[test]
fn o_writes_a_binary_the_runtime_loads() {
    let dir = temp_dir("binary");
    let out = dir.join("search.bin");
    let o = tmlc(
        &["missions/search_5_1.xml", "-o", out.to_str().unwrap()],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stdout.is_empty() && o.stderr.is_empty(), "{}", stderr(&o));
    let bytes = std::fs::read(&out).unwrap();
    assert!(bytes == library_binary("missions/search_5_1.xml", true));
    let verified = load(&bytes);
    let debug = verified.program().debug.as_ref().expect("debug by default");
    assert_eq!(debug.file, "missions/search_5_1.xml");
    assert_eq!(debug.mission, "Search for a subject (section 5.1)");
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["search.bin"], "no temporary file is left behind");
    let dash = tmlc(&["missions/search_5_1.xml", "-o", "-"], None);
    assert_eq!(dash.status.code(), Some(0), "{}", stderr(&dash));
    assert!(dash.stdout == bytes, "`-o -` is standard output");
    for (extra, optimize) in [(None, true), (Some("-O0"), false)] {
        let mut args = vec!["missions/imav2016.xml", "-o", "-"];
        args.extend(extra);
        let o = tmlc(&args, None);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(
            o.stdout == library_binary("missions/imav2016.xml", optimize),
            "{args:?}: what the library emits"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The binary the library emits for a mission, debug section included.
fn library_binary(path: &str, optimize: bool) -> Vec<u8> {
    use tml_compiler::compile::{Options, compile_bytes};
    use tml_compiler::profile::Profile;
    let profile = Profile::builtin();
    let bytes = std::fs::read(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
    let module = compile_bytes(
        &bytes,
        &profile,
        &tml_compiler::limits::InputLimits::default(),
        Options { optimize },
    )
    .module
    .expect("compiles");
    let input = tml_compiler::back::DebugInput {
        file: path,
        source: std::str::from_utf8(&bytes).unwrap(),
    };
    let program = tml_compiler::back::emit(&module, &profile, Some(&input));
    tml_runtime::binary::write(&program)
}

#[test]
fn the_default_output_is_the_stem_beside_the_mission() {
    let dir = temp_dir("default");
    let original = std::fs::read("missions/imav2016.xml").unwrap();
    let mission = dir.join("imav.xml");
    std::fs::write(&mission, &original).unwrap();
    let o = tmlc(&[mission.to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    load(&std::fs::read(dir.join("imav.bin")).unwrap());
    assert_eq!(std::fs::read(&mission).unwrap(), original);
    // A mission already named `.bin` is never overwritten by its own binary.
    let named_bin = dir.join("odd.bin");
    std::fs::write(&named_bin, &original).unwrap();
    let o = tmlc(&[named_bin.to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("refusing to overwrite"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(&named_bin).unwrap(), original);
    // Standard input has no stem: the binary needs `-o`.
    let o = tmlc(&["-"], Some(&original));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("-o FILE"), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    let o = tmlc(&["-", "-o", "-"], Some(&original));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let stdin_binary = load(&o.stdout);
    assert_eq!(
        stdin_binary.program().debug.as_ref().unwrap().file,
        "<stdin>"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn strip_drops_the_debug_section() {
    for path in own_missions() {
        let full = tmlc(&[&path, "-o", "-"], None);
        let stripped = tmlc(&[&path, "--strip", "-o", "-"], None);
        assert_eq!(stripped.status.code(), Some(0), "{}", stderr(&stripped));
        assert!(stripped.stdout.len() < full.stdout.len(), "{path}");
        let (full, stripped) = (load(&full.stdout), load(&stripped.stdout));
        assert!(stripped.program().debug.is_none(), "{path}");
        assert_eq!(
            &tml_runtime::binary::strip(full.program()),
            stripped.program(),
            "{path}: the same program without its names"
        );
    }
}

#[test]
fn compiling_twice_gives_identical_bytes() {
    let dir = temp_dir("twice");
    for path in own_missions() {
        for extra in [&[][..], &["--strip"], &["-O0"]] {
            let outputs: Vec<Vec<u8>> = ["a.bin", "b.bin"]
                .iter()
                .map(|name| {
                    let out = dir.join(name);
                    let mut args = vec![path.as_str(), "-o", out.to_str().unwrap()];
                    args.extend_from_slice(extra);
                    let o = tmlc(&args, None);
                    assert_eq!(o.status.code(), Some(0), "{path}: {}", stderr(&o));
                    std::fs::read(&out).unwrap()
                })
                .collect();
            assert!(
                outputs[0] == outputs[1],
                "{path} {extra:?}: identical bytes"
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn emit_asm_prints_the_disassembly() {
    let o = tmlc(&["missions/search_5_1.xml", "--emit=asm"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
    let binary = tmlc(&["missions/search_5_1.xml", "-o", "-"], None);
    let expected = tml_runtime::disasm::print(&load(&binary.stdout));
    assert_eq!(stdout(&o), expected);
    for part in ["GO_TO_POINT", "AVOID_OBSTACLES", "missions/search_5_1.xml:"] {
        assert!(expected.contains(part), "{part:?} in\n{expected}");
    }
    let stripped = tmlc(&["missions/search_5_1.xml", "--emit=asm", "--strip"], None);
    assert_eq!(stripped.status.code(), Some(0), "{}", stderr(&stripped));
    let text = stdout(&stripped);
    let go_to_point = format!("#{:08x}", crc32fast::hash(b"GO_TO_POINT"));
    assert!(
        text.contains(&go_to_point),
        "stripped names are hashes: {text}"
    );
    assert!(!text.contains("GO_TO_POINT"), "{text}");
    assert!(
        !text.contains("search_5_1.xml:"),
        "no locations once stripped:\n{text}"
    );
    let dir = temp_dir("asm");
    let out = dir.join("s.asm");
    let o = tmlc(
        &[
            "missions/search_5_1.xml",
            "--emit=asm",
            "-o",
            out.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), expected);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn errors_write_no_binary() {
    let dir = temp_dir("nobinary");
    let out = dir.join("out.bin");
    let o = tmlc(&["-", "-o", out.to_str().unwrap()], Some(BROKEN.as_bytes()));
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("could not compile the mission: 2 errors"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
    let o = tmlc(
        &["-", "-D", "warnings", "-o", out.to_str().unwrap()],
        Some(WARNS.as_bytes()),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(!out.exists());
    let o = tmlc(&["-", "-o", out.to_str().unwrap()], Some(WARNS.as_bytes()));
    assert_eq!(o.status.code(), Some(0), "warnings still compile");
    load(&std::fs::read(&out).unwrap());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_project_file_picks_the_profile_and_its_errors_stop_tmlc() {
    let dir = support::temp_dir("tml-cli", "project");
    let sprayer = format!(
        "{}\n[[action]]\nname = \"SPRAY\"\nbehavior = \"stabilize\"\n",
        tml_compiler::profile::BUILTIN_SOURCE
    );
    std::fs::create_dir_all(dir.join("profiles")).unwrap();
    std::fs::create_dir_all(dir.join("fields")).unwrap();
    std::fs::write(dir.join("profiles/sprayer.toml"), sprayer).unwrap();
    let mission = dir.join("fields/spray.xml");
    std::fs::write(
        &mission,
        "<mission name=\"m\">\n  <task name=\"t\"><action name=\"SPRAY\"/></task>\n</mission>\n",
    )
    .unwrap();
    let mission = mission.to_str().unwrap();
    let check = |args: &[&str]| tmlc(&[&[mission, "--check"], args].concat(), None);

    // No tml.toml: the built-in profile has no SPRAY.
    assert!(stderr(&check(&[])).contains("TML0200"));
    // A tml.toml above the mission picks the profile; `--profile` still wins over it.
    std::fs::write(
        dir.join("tml.toml"),
        "profile = \"profiles/sprayer.toml\"\n",
    )
    .unwrap();
    let o = check(&[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&check(&["--profile", "compiler/src/profile/default.toml"])).contains("TML0200")
    );

    // `tmlc schema` in the project's folder takes the same profile.
    let schema = Command::new(env!("CARGO_BIN_EXE_tmlc"))
        .arg("schema")
        .current_dir(dir.join("fields"))
        .output()
        .unwrap();
    assert!(schema.status.success(), "{}", stderr(&schema));
    assert!(String::from_utf8_lossy(&schema.stdout).contains("\"SPRAY\""));

    // Its own errors and a file it cannot read stop tmlc, pointing into tml.toml.
    for (project, code, at) in [
        (
            "profile = \"profiles/sprayer.toml\"\nwrld = \"w.toml\"\n",
            "TML1100",
            ":2:1",
        ),
        ("profile = \"profile/sprayer.toml\"\n", "TML1101", ":1:12"),
    ] {
        std::fs::write(dir.join("tml.toml"), project).unwrap();
        let o = check(&[]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains(&format!("error[{code}]")), "{err}");
        assert!(err.contains(&format!("tml.toml{at}")), "{err}");
    }
    // What the command line gives is not read from it: its broken profile is no problem then.
    let given = dir.join("profiles/sprayer.toml");
    let o = check(&["--profile", given.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    // A mission named through a link is checked with the tml.toml above the link, as an
    // editor names it, not above the file it points to.
    std::fs::write(
        dir.join("tml.toml"),
        "profile = \"profiles/sprayer.toml\"\n",
    )
    .unwrap();
    let elsewhere = support::temp_dir("tml-cli", "project-link");
    std::fs::create_dir_all(&elsewhere).unwrap();
    std::fs::write(
        elsewhere.join("real.xml"),
        "<mission name=\"m\">\n  <task name=\"t\"><action name=\"SPRAY\"/></task>\n</mission>\n",
    )
    .unwrap();
    let link = dir.join("fields/linked.xml");
    std::os::unix::fs::symlink(elsewhere.join("real.xml"), &link).unwrap();
    let o = tmlc(&[link.to_str().unwrap(), "--check"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::remove_dir_all(&elsewhere).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs tmlc with the colour variables cleared, then `env` set.
fn tmlc_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_tmlc"));
    command
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null());
    for var in ["NO_COLOR", "CLICOLOR", "CLICOLOR_FORCE"] {
        command.env_remove(var);
    }
    command.envs(env.iter().copied());
    command.output().unwrap()
}

/// Three missions in a fresh folder: clean, with two errors, with one warning.
fn three_missions(test: &str) -> (std::path::PathBuf, [String; 3]) {
    let dir = temp_dir(test);
    let clean = std::fs::read_to_string("missions/search_5_1.xml").unwrap();
    let mut paths = Vec::new();
    for (name, text) in [
        ("clean.xml", &clean[..]),
        ("broken.xml", BROKEN),
        ("warns.xml", WARNS),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        paths.push(path.to_string_lossy().into_owned());
    }
    (dir, paths.try_into().unwrap())
}

#[test]
fn several_missions_are_checked_each_under_its_name() {
    let (dir, [clean, broken, warns]) = three_missions("several");
    let o = tmlc(&["--check", &clean, &broken, &warns], None);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        !err.contains("clean.xml"),
        "a clean mission is silent: {err}"
    );
    let order = [
        format!("{broken}:2:"),
        format!("{broken}:3:"),
        format!("error: could not check `{broken}`: 2 errors"),
        format!("{warns}:2:"),
        format!("warning: `{warns}`: 1 warning emitted"),
        "for more about an error, try `tmlc --explain TML0304`".to_string(),
    ];
    let mut at = 0;
    for part in &order {
        let found = err[at..].find(part.as_str());
        assert!(found.is_some(), "{part:?} after byte {at} of\n{err}");
        at += found.unwrap() + part.len();
    }
    assert_eq!(err.matches("note: no `--world` given").count(), 1, "{err}");
    // All clean: silent, 0; warnings denied: 1.
    let o = tmlc(&["--check", &clean, "missions/imav2016.xml"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stderr.is_empty());
    let o = tmlc(&["--check", &clean, &warns, "-D", "warnings"], None);
    assert_eq!(o.status.code(), Some(1));
    // JSON lines name each file.
    let o = tmlc(&["--check", "--error-format=json", &broken, &warns], None);
    let files: Vec<String> = stderr(&o)
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["file"].to_string())
        .collect();
    assert_eq!(files, [&broken, &broken, &warns].map(|f| format!("{f:?}")));
    // A file that cannot be read is an I/O problem (2), and the others are still reported.
    let o = tmlc(&["--check", "no/such.xml", &broken], None);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("cannot read `no/such.xml`"), "{err}");
    assert!(
        err.contains(&format!("could not check `{broken}`")),
        "{err}"
    );
    // A second file is a file, even when it is named like a subcommand.
    let o = tmlc(&["--check", &clean, "lsp"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot read `lsp`"), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn several_missions_compile_each_beside_itself() {
    let (dir, [clean, broken, warns]) = three_missions("several-bin");
    let o = tmlc(&[&clean, &broken, &warns], None);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains(&format!("could not compile `{broken}`")));
    load(&std::fs::read(dir.join("clean.bin")).unwrap());
    load(&std::fs::read(dir.join("warns.bin")).unwrap());
    assert!(
        !dir.join("broken.bin").exists(),
        "nothing for a mission with errors"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn several_missions_have_no_single_output() {
    let (dir, [clean, _, warns]) = three_missions("several-usage");
    let other = dir.join("clean.tml");
    std::fs::copy(&clean, &other).unwrap();
    let other = other.to_str().unwrap();
    for (args, says) in [
        (
            &[&clean[..], &warns, "-o", "x.bin"][..],
            "`-o` names the output of one mission",
        ),
        (
            &[&clean, &warns, "-o", "-"],
            "`-o` names the output of one mission",
        ),
        (
            &[&clean, &warns, "--emit=ir"],
            "`--emit` writes one mission's form",
        ),
        (&["-", "-", "--check"], "more than once"),
        (&[&clean, other], "would both be compiled into"),
    ] {
        let o = tmlc(args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = stderr(&o);
        assert!(
            err.contains(says) && !err.contains("subcommand"),
            "{args:?}: {err}"
        );
    }
    assert!(
        !dir.join("clean.bin").exists(),
        "refused before anything is compiled"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn errors_end_with_where_to_read_more() {
    let last = |o: &Output| stderr(o).lines().last().unwrap_or("").to_string();
    let o = tmlc(&["-", "--check"], Some(BROKEN.as_bytes()));
    assert_eq!(
        last(&o),
        "for more about an error, try `tmlc --explain TML0304`"
    );
    let one = "<mission name=\"m\"><task name=\"t\"><action name=\"LANDD\"/></task></mission>";
    let o = tmlc(&["-", "--check"], Some(one.as_bytes()));
    assert_eq!(
        last(&o),
        "for more about this error, try `tmlc --explain TML0200`"
    );
    let o = tmlc(&["--explain", "TML0200"], None);
    assert_eq!(o.status.code(), Some(0), "the code named is explained");
    for (args, input) in [
        (&["-", "--check"][..], WARNS),
        (&["-", "--check", "--error-format=json"], BROKEN),
        (&["missions/search_5_1.xml", "--check"], ""),
    ] {
        let o = tmlc(args, Some(input.as_bytes()));
        assert!(
            !stderr(&o).contains("--explain"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
}

#[test]
fn colour_follows_the_flag_then_the_environment() {
    const ESC: &str = "\x1b[";
    let broken = "missions/broken/TML0200_unknown_action.xml";
    // The flags, the environment, and whether that colours.
    type Case<'a> = (&'a [&'a str], &'a [(&'a str, &'a str)], bool);
    let cases: [Case; 8] = [
        (&["--color=always"], &[], true),
        (&["--color", "always"], &[("NO_COLOR", "1")], true),
        (&["--color=never"], &[("CLICOLOR_FORCE", "1")], false),
        (&[], &[], false),
        (&[], &[("CLICOLOR_FORCE", "1")], true),
        (&[], &[("CLICOLOR_FORCE", "1"), ("NO_COLOR", "1")], false),
        (&["--color=always", "--color=never"], &[], false),
        (
            &["--color=auto"],
            &[("CLICOLOR_FORCE", "1"), ("CLICOLOR", "0")],
            true,
        ),
    ];
    for (flags, env, coloured) in cases {
        // Diagnostics and the lines after them.
        let o = tmlc_env(&[&[broken, "--check"], flags].concat(), env);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert_eq!(
            stderr(&o).contains(ESC),
            coloured,
            "{flags:?} {env:?}: {}",
            stderr(&o)
        );
        // A message, clap's usage errors and its help.
        let o = tmlc_env(&[&["no/such.xml", "--check"], flags].concat(), env);
        assert_eq!(
            stderr(&o).contains(ESC),
            coloured,
            "{flags:?} {env:?}: {}",
            stderr(&o)
        );
        let o = tmlc_env(&[&["--bogus"], flags].concat(), env);
        assert_eq!(o.status.code(), Some(2));
        assert_eq!(stderr(&o).contains(ESC), coloured, "{flags:?} {env:?}");
        let o = tmlc_env(&[&["--help"], flags].concat(), env);
        assert_eq!(stdout(&o).contains(ESC), coloured, "{flags:?} {env:?}");
    }
    let o = tmlc_env(
        &[broken, "--check", "--color=always", "--error-format=json"],
        &[],
    );
    assert!(!stderr(&o).contains(ESC), "JSON lines are never coloured");
}

#[test]
fn man_page_and_completions_come_from_the_arguments() {
    support::generated::check(env!("CARGO_BIN_EXE_tmlc"), "tmlc", &["lsp", "schema"]);
}
