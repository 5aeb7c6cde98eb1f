//! The broken-mission corpus, tested as data: `missions/broken/` holds at least one small mission
//! per diagnostic code, and `missions/broken/profiles/` a broken profile per profile code.
//!
//! Each file states what checking it yields on its first line, as an XML comment
//! `<!-- expect: TML0305 "sideways" -->` (a TOML comment `# expect: ...` for profiles), or in a
//! sidecar `NAME.expect` when the file cannot carry a comment (an empty file, invalid UTF-8):
//! a diagnostic with that code whose primary span covers exactly the quoted text (empty for a
//! span at the end of the file). Each file draws only diagnostics of its own code, so that a
//! cascade of unrelated errors fails here; both renderings are pinned by snapshots.

mod support;

use std::path::{Path, PathBuf};
use support::{check_file, display_name, human, json, root};
use tml_compiler::codes::{self, Code};
use tml_compiler::render::{self, SourceFile};
use tml_compiler::{Diagnostic, Level};

#[derive(Debug)]
struct Expectation {
    code: Code,
    text: String,
}

/// Reads `expect: TMLnnnn "text"` anywhere in a line; the text runs to the line's last quote,
/// so it may itself hold quotes.
fn parse_expectation(line: &str) -> Option<Expectation> {
    let rest = &line[line.find("expect:")? + "expect:".len()..];
    let rest = rest.trim_start();
    let digits = rest.strip_prefix("TML")?.get(..4)?;
    let number: u16 = digits.parse().ok()?;
    let quoted = &rest[3 + 4..];
    let open = quoted.find('"')?;
    let close = quoted.rfind('"')?;
    if close <= open || !quoted[..open].trim().is_empty() {
        return None;
    }
    Some(Expectation {
        code: Code(number),
        text: quoted[open + 1..close].to_string(),
    })
}

fn expectation(path: &Path) -> Expectation {
    let sidecar = path.with_extension("expect");
    let line = if sidecar.is_file() {
        std::fs::read_to_string(&sidecar).unwrap()
    } else {
        let bytes = std::fs::read(path).unwrap();
        let first = bytes.split(|&b| b == b'\n').next().unwrap_or_default();
        String::from_utf8_lossy(first).into_owned()
    };
    parse_expectation(&line).unwrap_or_else(|| {
        panic!(
            "{}: the first line (or a sidecar .expect file) must read `expect: TMLnnnn \"text\"`",
            path.display()
        )
    })
}

fn files(dir: &Path, extension: &str) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == extension))
        .collect();
    out.sort();
    out
}

fn broken_dir() -> PathBuf {
    root().join("missions/broken")
}

fn stem(path: &Path) -> String {
    path.file_stem().unwrap().to_string_lossy().into_owned()
}

fn span_text<'t>(text: &'t str, d: &Diagnostic) -> &'t str {
    text.get(d.primary.span.range())
        .unwrap_or("<outside the text>")
}

/// Checks one file's diagnostics against its expectation; the problems found, if any.
fn problems(
    path: &Path,
    expect: &Expectation,
    text: &str,
    diagnostics: &[Diagnostic],
) -> Vec<String> {
    let mut out = Vec::new();
    let name = stem(path);
    if !name.starts_with(&expect.code.to_string()) {
        out.push(format!(
            "{name}: the file name should start with {}",
            expect.code
        ));
    }
    if codes::ALL.iter().all(|info| info.code != expect.code) {
        out.push(format!("{name}: {} is not a diagnostic code", expect.code));
    }
    if !diagnostics
        .iter()
        .any(|d| d.code == expect.code && span_text(text, d) == expect.text)
    {
        out.push(format!(
            "{name}: no {} whose primary span covers {:?}; got {:?}",
            expect.code,
            expect.text,
            diagnostics
                .iter()
                .map(|d| format!("{} {:?}", d.code, span_text(text, d)))
                .collect::<Vec<_>>()
        ));
    }
    for d in diagnostics.iter().filter(|d| d.code != expect.code) {
        out.push(format!(
            "{name}: draws {} {:?} ({}) besides its own {}",
            d.code,
            span_text(text, d),
            d.message,
            expect.code
        ));
    }
    out
}

#[test]
fn every_broken_mission_draws_its_diagnostic() {
    let mut failures = Vec::new();
    let all = files(&broken_dir(), "xml");
    assert!(all.len() >= 55, "only {} broken missions", all.len());
    for path in &all {
        let expect = expectation(path);
        let (text, checked) = check_file(path);
        let name = display_name(path);
        let rendered = human(&name, &text, &checked);
        let mut found = problems(path, &expect, &text, &checked.diagnostics);
        let is_error = checked
            .diagnostics
            .iter()
            .any(|d| d.code == expect.code && d.level == Level::Error);
        if is_error && checked.mission.is_some() {
            found.push(format!("{}: an error, yet a mission was built", stem(path)));
        }
        if !is_error && checked.error_count() == 0 && checked.mission.is_none() {
            found.push(format!("{}: warnings only, yet no mission", stem(path)));
        }
        if !found.is_empty() {
            failures.push(format!("{}\n{rendered}", found.join("\n")));
        }
        snapshot!(format!("broken__{}.human", stem(path)), rendered);
        snapshot!(
            format!("broken__{}.json", stem(path)),
            json(&name, &text, &checked)
        );
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n\n"));
}

#[test]
fn every_broken_profile_draws_its_diagnostic() {
    let mut failures = Vec::new();
    let all = files(&broken_dir().join("profiles"), "toml");
    assert!(!all.is_empty());
    for path in &all {
        let expect = expectation(path);
        let text = std::fs::read_to_string(path).unwrap();
        let diagnostics = match tml_compiler::profile::load(&text) {
            Ok(_) => {
                failures.push(format!("{}: the profile loads", stem(path)));
                continue;
            }
            Err(diagnostics) => diagnostics,
        };
        let name = display_name(path);
        let file = SourceFile {
            name: &name,
            text: &text,
        };
        let rendered = render::render_human(&file, &diagnostics);
        let found = problems(path, &expect, &text, &diagnostics);
        if !found.is_empty() {
            failures.push(format!("{}\n{rendered}", found.join("\n")));
        }
        snapshot!(format!("broken__profiles__{}.human", stem(path)), rendered);
        snapshot!(
            format!("broken__profiles__{}.json", stem(path)),
            render::json_line(&file, &diagnostics)
        );
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n\n"));
}

/// A new code fails here until a broken file draws it. TML0007 (file too large) cannot be a
/// shipped file: `file_too_large` below draws it with a lowered limit. The graph checks'
/// codes (TML08xx) are drawn by `missions/defects/` instead (`tests/graph_checks.rs`), the
/// world file codes (TML09xx) by `missions/broken/worlds/` (`sim/tests/world_errors.rs`), the
/// feasibility codes (TML10xx) by `missions/infeasible/` (`tests/feasibility_checks.rs`), the
/// project file codes (TML11xx), which need a folder around the mission, by
/// `tests/cli.rs` (`a_project_file_picks_the_profile_and_its_errors_stop_tmlc`).
#[test]
fn every_code_has_a_broken_file() {
    let dir = broken_dir();
    let mut covered: Vec<Code> = files(&dir, "xml")
        .iter()
        .chain(files(&dir.join("profiles"), "toml").iter())
        .chain(files(&dir.join("worlds"), "toml").iter())
        .chain(files(&root().join("missions/defects"), "xml").iter())
        .chain(files(&root().join("missions/infeasible"), "xml").iter())
        .map(|p| expectation(p).code)
        .collect();
    covered.sort();
    covered.dedup();
    let missing: Vec<String> = codes::ALL
        .iter()
        .map(|info| info.code)
        .filter(|&code| code != codes::TOO_LARGE && code.0 / 100 != 11)
        .filter(|code| !covered.contains(code))
        .map(|code| code.to_string())
        .collect();
    assert!(
        missing.is_empty(),
        "no broken mission in missions/broken/ draws {}",
        missing.join(", ")
    );
}

#[test]
fn expectations_parse() {
    let e = parse_expectation(r#"<!-- expect: TML0305 "sideways" -->"#).unwrap();
    assert_eq!((e.code, e.text.as_str()), (codes::INVALID_ENUM, "sideways"));
    let e = parse_expectation(r#"<!-- expect: TML0002 "" -->"#).unwrap();
    assert_eq!((e.code, e.text.as_str()), (codes::UNEXPECTED_EOF, ""));
    let e = parse_expectation(r#"<!-- expect: TML0115 "name=""" -->"#).unwrap();
    assert_eq!(e.text, r#"name="""#);
    let e = parse_expectation(r#"# expect: TML0702 "GO_TO_POINT""#).unwrap();
    assert_eq!(
        (e.code, e.text.as_str()),
        (codes::PROFILE_INVALID, "GO_TO_POINT")
    );
    assert!(parse_expectation("<!-- a comment -->").is_none());
    assert!(parse_expectation("<!-- expect: TML03 \"x\" -->").is_none());
}

#[test]
fn file_too_large() {
    let limits = tml_compiler::limits::Limits {
        max_file_bytes: 64,
        ..Default::default()
    };
    let path = root().join("missions/imav2016.xml");
    let bytes = std::fs::read(path).unwrap();
    let checked = tml_compiler::check::check_bytes(
        &bytes,
        &tml_compiler::profile::Profile::builtin(),
        &limits,
    );
    let found: Vec<Code> = checked.diagnostics.iter().map(|d| d.code).collect();
    assert_eq!(found, [codes::TOO_LARGE]);
    assert!(checked.mission.is_none());
}
