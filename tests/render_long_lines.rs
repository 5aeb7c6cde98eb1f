//! `tmlc --check` on missions written on one long line: what reaches stderr is bounded per
//! diagnostic in both colour modes, the JSON keeps the exact positions, and the header's
//! `line:column` is the JSON's. (The renderings themselves are pinned by `compiler/tests/render.rs`.)

mod support;

use support::{run, text};

fn tmlc(args: &[&str], stdin: &[u8]) -> std::process::Output {
    run(env!("CARGO_BIN_EXE_tmlc"), args, Some(stdin))
}

fn tasks(first: usize, bytes: usize) -> String {
    let mut out = String::new();
    let mut i = first;
    while out.len() < bytes {
        out.push_str(&format!(
            "<task name=\"t{i}\"><action name=\"TAKE_OFF\"/></task>"
        ));
        i += 1;
    }
    out
}

/// A mission of one line of a megabyte, with one misspelt action in its middle.
fn megabyte_line() -> String {
    format!(
        "<mission name=\"M\">{}<task name=\"a\"><action name=\"TAKE_OF\"/></task>{}</mission>\n",
        tasks(0, 500_000),
        tasks(20_000, 500_000)
    )
}

#[test]
fn one_error_on_a_megabyte_line_prints_under_a_kilobyte() {
    let mission = megabyte_line();
    for colour in ["never", "always"] {
        let o = tmlc(
            &["-", "--check", &format!("--color={colour}")],
            mission.as_bytes(),
        );
        assert_eq!(o.status.code(), Some(1));
        let err = text(&o.stderr);
        assert!(
            o.stderr.len() < 1024,
            "--color={colour}: {} bytes\n{err}",
            o.stderr.len()
        );
        assert!(err.contains("error[TML0200]"), "{err}");
        assert!(err.contains("<action name=\""), "{err}");
        assert_eq!(err.contains('\u{1b}'), colour == "always", "{err}");
        assert!(err.contains('…'), "{err}");
    }

    let json = tmlc(&["-", "--check", "--error-format=json"], mission.as_bytes());
    let d: serde_json::Value = serde_json::from_slice(&json.stderr).expect("one JSON line");
    let start = mission.find("TAKE_OF\"").unwrap();
    assert_eq!(d["primary"]["byte_start"], start);
    assert_eq!(d["primary"]["column"], start + 1);
    assert_eq!(d["suggestions"][0]["edits"][0]["byte_start"], start);

    let human = text(&tmlc(&["-", "--check"], mission.as_bytes()).stderr);
    assert!(
        human.contains(&format!("┌─ <stdin>:1:{}\n", start + 1)),
        "the header's column is the JSON's:\n{human}"
    );
}

#[test]
fn four_thousand_errors_on_one_line_print_a_bounded_part_each() {
    let mission = format!(
        "<mission name=\"M\"><task name=\"t\"><action name=\"TAKE_OFF\"/>{}</task></mission>\n",
        "<qq/>".repeat(4000)
    );
    let o = tmlc(&["-", "--check"], mission.as_bytes());
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert_eq!(err.matches("error[TML0103]").count(), 4000);
    assert!(
        o.stderr.len() < 4000 * 512,
        "{} bytes, {} per diagnostic",
        o.stderr.len(),
        o.stderr.len() / 4000
    );
    assert!(
        err.ends_with(
            "error: could not check the mission: 4000 errors\n\
             for more about this error, try `tmlc --explain TML0103`\n"
        ),
        "{}",
        &err[err.len() - 200..]
    );
}
