//! The broken-mission corpus, tested as data: `missions/broken/` holds at least one small mission
//! per diagnostic code, and `missions/broken/profiles/` a broken profile per profile code.
//!
//! Each file states what checking it yields in its one annotation (`tml_test_support::annotations`):
//! `<!-- expect: TML0305 "sideways" -->` on its first line (`# expect: ...` for profiles), or in a
//! sidecar `NAME.expect` when the file cannot carry a comment (an empty file, invalid UTF-8): a
//! diagnostic with that code whose primary span covers exactly the quoted text (empty for a span
//! at the end of the file). Each file draws only diagnostics of its own code, so that a cascade
//! of unrelated errors fails here; both renderings are pinned by snapshots.

mod support;

use std::path::{Path, PathBuf};
use support::{check_file, display_name, human, json, root};
use tml_compiler::codes::{self, Code};
use tml_compiler::render::{self, SourceFile};
use tml_compiler::{Diagnostic, Level};
use tml_test_support::annotations::{Annotations, Expectation};

/// The annotation keys of each annotated corpus, for reading any of them.
const KEYS: [&str; 3] = ["expect", "limits", "vehicle"];

/// A broken file's one expectation.
fn expectation(path: &Path) -> Expectation {
    let annotations = Annotations::of_file(path, &["expect"]).unwrap_or_else(|e| panic!("{e}"));
    match annotations.expectations() {
        [one] => one.clone(),
        _ => panic!(
            "{}: the first line (or a sidecar .expect file) must read `expect: TMLnnnn \"text\"`, once",
            path.display()
        ),
    }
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
    let code = Code(expect.number());
    if !name.starts_with(&expect.code) {
        out.push(format!(
            "{name}: the file name should start with {}",
            expect.code
        ));
    }
    if codes::ALL.iter().all(|info| info.code != code) {
        out.push(format!("{name}: {} is not a diagnostic code", expect.code));
    }
    let index = tml_compiler::LineIndex::new(text);
    if !diagnostics.iter().any(|d| {
        let line = index.line_col(d.primary.span.start as usize).0;
        expect.is_met_by(&d.code.to_string(), span_text(text, d), line)
    }) {
        out.push(format!(
            "{name}: no diagnostic meets {expect}; got {:?}",
            diagnostics
                .iter()
                .map(|d| format!("{} {:?}", d.code, span_text(text, d)))
                .collect::<Vec<_>>()
        ));
    }
    for d in diagnostics.iter().filter(|d| d.code != code) {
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
            .any(|d| d.code == Code(expect.number()) && d.level == Level::Error);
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
        .flat_map(|p| {
            let annotations = Annotations::of_file(p, &KEYS).unwrap_or_else(|e| panic!("{e}"));
            let codes: Vec<Code> = annotations
                .expectations()
                .iter()
                .map(|e| Code(e.number()))
                .collect();
            assert!(!codes.is_empty(), "{}: no expect: annotation", p.display());
            codes
        })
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
fn file_too_large() {
    let limits = tml_compiler::limits::InputLimits {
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
