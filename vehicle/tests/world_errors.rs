//! The world files as data: every shipped world parses, and `missions/broken/worlds/` holds a
//! broken world per diagnostic code. Each broken file says in its one annotation
//! (`tml_test_support::annotations`) what it draws, `# expect: TML09nn "text"`: a diagnostic of
//! that code whose primary span covers exactly the quoted text (empty for a span of no width),
//! and no diagnostic of another code.

use std::path::{Path, PathBuf};
use tml_test_support::annotations::{Annotations, Expectation};
use tml_test_support::root;
use tml_vehicle::world::{self, WorldError, codes};

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    out.sort();
    out
}

/// A broken world's one expectation, `# expect: TML0905 "text"`.
fn expectation(path: &Path) -> Option<Expectation> {
    let annotations = Annotations::of_file(path, &["expect"]).unwrap_or_else(|e| panic!("{e}"));
    match annotations.expectations() {
        [one] => Some(one.clone()),
        _ => None,
    }
}

fn describe(text: &str, errors: &[WorldError]) -> Vec<String> {
    errors
        .iter()
        .map(|e| {
            let (line, col) = e.line_col(text);
            let span = text.get(e.span.clone()).unwrap_or("<outside>");
            format!("{line}:{col} {} {span:?}: {}", e.code, e.message)
        })
        .collect()
}

fn broken() -> Vec<PathBuf> {
    files(&root().join("missions/broken/worlds"))
}

#[test]
fn every_broken_world_draws_its_diagnostic() {
    let mut failures = Vec::new();
    let all = broken();
    assert!(all.len() >= codes::ALL.len());
    for path in &all {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(path).unwrap();
        let Some(expect) = expectation(path) else {
            failures.push(format!(
                "{name}: the first line must read `# expect: TML09nn \"text\"`"
            ));
            continue;
        };
        let code = &expect.code;
        if !name.starts_with(code) {
            failures.push(format!("{name}: the file name should start with {code}"));
        }
        let errors = match world::parse(&text) {
            Ok(_) => {
                failures.push(format!("{name}: the world parses"));
                continue;
            }
            Err(errors) => errors,
        };
        let hit = errors.iter().any(|e| {
            let at = text.get(e.span.clone()).unwrap_or("<outside>");
            expect.is_met_by(e.code, at, e.line_col(&text).0 as usize)
        });
        let others = errors.iter().any(|e| e.code != code);
        if !hit || others {
            failures.push(format!(
                "{name}: expected {expect}, got\n  {}",
                describe(&text, &errors).join("\n  ")
            ));
        }
        for e in &errors {
            if e.help.is_none() {
                failures.push(format!("{name}: {} has no help", e.code));
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn every_world_code_has_a_broken_world() {
    let covered: Vec<String> = broken()
        .iter()
        .filter_map(|p| expectation(p).map(|e| e.code))
        .collect();
    for code in codes::ALL {
        assert!(
            covered.iter().any(|c| c == code),
            "no broken world draws {code}"
        );
    }
}

fn shipped() -> Vec<PathBuf> {
    let mut all = files(&root().join("missions"));
    all.extend(files(&root().join("missions/worlds")));
    all
}

#[test]
fn every_shipped_world_parses() {
    let all = shipped();
    assert!(all.len() >= 8, "{all:?}");
    for path in &all {
        let text = std::fs::read_to_string(path).unwrap();
        if let Err(errors) = world::parse(&text) {
            panic!(
                "{}:\n  {}",
                path.display(),
                describe(&text, &errors).join("\n  ")
            );
        }
    }
    assert!(
        all.iter()
            .any(|p| p.ends_with("missions/default_world.toml")),
        "the default world is shipped for users to copy"
    );
    let file = std::fs::read_to_string(root().join("missions/default_world.toml")).unwrap();
    assert_eq!(file, world::DEFAULT_WORLD);
}

/// Cut every shipped and broken world at every character and drop each line in turn: each
/// piece parses or draws errors whose spans lie inside it, and none panics.
#[test]
fn no_mutilated_world_panics() {
    let mut texts = Vec::new();
    for path in shipped().iter().chain(broken().iter()) {
        texts.push(std::fs::read_to_string(path).unwrap());
    }
    let mut pieces = 0;
    for text in &texts {
        for end in (0..text.len()).filter(|&i| text.is_char_boundary(i)) {
            check_piece(&text[..end]);
            pieces += 1;
        }
        let lines: Vec<&str> = text.lines().collect();
        for skip in 0..lines.len() {
            let piece: Vec<&str> = lines
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != skip)
                .map(|(_, l)| *l)
                .collect();
            check_piece(&piece.join("\n"));
            pieces += 1;
        }
    }
    assert!(pieces > 10_000);
}

fn check_piece(text: &str) {
    if let Err(errors) = world::parse(text) {
        assert!(!errors.is_empty());
        for e in &errors {
            assert!(
                e.span.start <= e.span.end && e.span.end <= text.len(),
                "{e:?} in {text:?}"
            );
            assert!(e.code.starts_with("TML09"));
            e.line_col(text);
        }
    }
}
