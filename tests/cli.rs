//! `tmlc` as a user runs it: exit codes, standard input, both renderings, `--explain`.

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
        child.stdin.take().unwrap().write_all(input).unwrap();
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
    let o = tmlc(&["-", "--check", "-Dwarnings"], Some(WARNS.as_bytes()));
    assert_eq!(o.status.code(), Some(1));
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
        &["--check"][..],
        &["no/such/file.xml", "--check"],
        &["--bogus"],
        &["m.xml", "-D", "nonsense"],
    ] {
        let o = tmlc(args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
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
