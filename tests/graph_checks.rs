//! The graph checks (TML08xx) as data: `missions/defects/` holds our own missions with one
//! planted defect each, and every clean mission draws no finding at all.
//!
//! A defect file's annotations (`tml_test_support::annotations`) start with
//! `<!-- expect: TML08nn "text" -->`: compiling it draws that code with its primary span covering
//! exactly the text. A defect that implies another finding expects it too, on the next line;
//! nothing else may be drawn. `<!-- limits: max_event_watch = N -->` lowers a limit. Both
//! renderings are pinned by snapshots.

mod support;

use std::path::{Path, PathBuf};
use support::{display_name, root, shared};
use tml_compiler::compile::{self, Compiled, Options};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_compiler::render::{self, SourceFile};
use tml_compiler::{Diagnostic, Level};
use tml_test_support::annotations::{Annotations, Expectation, Syntax};
use tml_test_support::generate;

/// The annotations a defect file may carry.
const KEYS: [&str; 2] = ["expect", "limits"];

fn compile_file(path: &Path) -> (String, Compiled) {
    let text =
        std::fs::read_to_string(path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    let compiled = compile::compile_source(
        &text,
        &Profile::builtin(),
        &limits_of(&text),
        Options::default(),
    );
    (text, compiled)
}

/// The default limits, or those a `<!-- limits: max_event_watch = N -->` annotation lowers
/// (TML0805 is drawn with a small mission that way).
fn limits_of(text: &str) -> InputLimits {
    let mut limits = InputLimits::default();
    let annotations = Annotations::of_text(text, Syntax::Xml, &KEYS).unwrap();
    for (name, value) in annotations.settings("limits") {
        match name {
            "max_event_watch" => limits.max_event_watch = value.parse().expect("a number of pairs"),
            other => panic!("no limit `{other}` in this test"),
        }
    }
    limits
}

fn graph_findings(compiled: &Compiled) -> Vec<&Diagnostic> {
    compiled
        .diagnostics
        .iter()
        .filter(|d| d.code.0 / 100 == 8)
        .collect()
}

/// The diagnostics a defect file expects, in the order written.
fn expectations(path: &Path) -> Vec<Expectation> {
    Annotations::of_file(path, &KEYS)
        .unwrap_or_else(|e| panic!("{e}"))
        .expectations()
        .to_vec()
}

fn defects() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(root().join("missions/defects"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .collect();
    out.sort();
    out
}

#[test]
fn every_defect_draws_exactly_its_finding() {
    let mut failures = Vec::new();
    let all = defects();
    assert!(all.len() >= 10, "only {} defect missions", all.len());
    for path in &all {
        let (text, compiled) = compile_file(path);
        let name = display_name(path);
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        let expected: Vec<(String, String)> = expectations(path)
            .into_iter()
            .map(|e| (e.code, e.text))
            .collect();
        let file = SourceFile {
            name: &name,
            text: &text,
        };
        let rendered = render::render_human(&file, &compiled.diagnostics);
        let got: Vec<(String, String)> = compiled
            .diagnostics
            .iter()
            .map(|d| {
                (
                    d.code.to_string(),
                    text.get(d.primary.span.range()).unwrap_or("?").to_string(),
                )
            })
            .collect();
        let mut sorted = expected.clone();
        sorted.sort();
        let mut got_sorted = got.clone();
        got_sorted.sort();
        if expected.is_empty() {
            failures.push(format!(
                "{stem}: no `<!-- expect: TML08nn \"text\" -->` annotation"
            ));
        } else if !stem.starts_with(&expected[0].0) {
            failures.push(format!(
                "{stem}: the file name should start with {}",
                expected[0].0
            ));
        }
        if sorted != got_sorted {
            failures.push(format!(
                "{stem}: expected {expected:?}, got {got:?}\n{rendered}"
            ));
        }
        if compiled
            .diagnostics
            .iter()
            .any(|d| d.level != Level::Warning)
            || compiled.module.is_none()
        {
            failures.push(format!(
                "{stem}: a graph finding is a warning and the mission still compiles\n{rendered}"
            ));
        }
        snapshot!(format!("defects__{stem}.human"), rendered);
        snapshot!(
            format!("defects__{stem}.json"),
            render::json_line(&file, &compiled.diagnostics)
        );
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n\n"));
}

#[test]
fn every_graph_code_has_a_defect() {
    let covered: Vec<String> = defects()
        .iter()
        .filter_map(|p| expectations(p).into_iter().next())
        .map(|e| e.code)
        .collect();
    for info in tml_compiler::codes::ALL
        .iter()
        .filter(|i| i.code.0 / 100 == 8)
    {
        assert!(
            covered.contains(&info.code.to_string()),
            "no defect mission draws {}",
            info.code
        );
    }
}

/// The graph checks run only on a mission without errors: one that has none draws no finding.
fn assert_no_finding(path: &Path) {
    let (text, compiled) = compile_file(path);
    assert_text_draws_no_finding(&display_name(path), &text, &compiled);
}

fn assert_text_draws_no_finding(name: &str, text: &str, compiled: &Compiled) {
    assert!(
        compiled.module.is_some(),
        "{name} has errors, so the graph checks did not run: {:?}",
        compiled.diagnostics
    );
    let found = graph_findings(compiled);
    let file = SourceFile { name, text };
    let owned: Vec<Diagnostic> = found.iter().map(|d| (*d).clone()).collect();
    assert!(
        owned.is_empty(),
        "{name}:\n{}",
        render::render_human(&file, &owned)
    );
}

#[test]
fn our_missions_draw_no_finding() {
    let mut count = 0;
    for entry in std::fs::read_dir(root().join("missions")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "xml") {
            let (_, compiled) = compile_file(&path);
            assert!(compiled.module.is_some(), "{} compiles", path.display());
            assert_no_finding(&path);
            count += 1;
        }
    }
    assert!(count >= 2);
}

/// The D1 files and the paper's listings draw no finding. Appendix A does not compile (its slips
/// are errors, see `tests/shared_corpus.rs`), so it is checked with its sure fixes applied, as
/// `tmlc --fix` applies them (`missions/imav2016.xml` is it corrected by hand).
#[test]
fn shared_missions_draw_no_finding() {
    let Some(dir) = shared("shared_missions_draw_no_finding") else {
        return;
    };
    let aerostack = dir.join("corpus/aerostack");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&aerostack)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("d1_"))
        })
        .collect();
    files.sort();
    assert!(files.len() >= 3, "the d1 files of {}", aerostack.display());
    for path in &files {
        let (_, compiled) = compile_file(path);
        assert!(compiled.module.is_some(), "{} compiles", path.display());
        assert_no_finding(path);
    }
    assert_no_finding(&dir.join("paper/example1_mission.xml"));
    let appendix = dir.join("paper/appendix_a_imav2016.xml");
    let (text, compiled) = compile_file(&appendix);
    assert!(compiled.module.is_none(), "Appendix A has its slips");
    let fixed = tml_compiler::fix::fix(
        &text,
        &Profile::builtin(),
        &limits_of(&text),
        compile::Feasibility::WithoutWorld,
    );
    assert!(fixed.count() >= 7, "{:?}", fixed.applied);
    let compiled = compile::compile_source(
        &fixed.text,
        &Profile::builtin(),
        &limits_of(&fixed.text),
        Options::default(),
    );
    assert_text_draws_no_finding("Appendix A, fixed", &fixed.text, &compiled);
}

/// The benchmark's generated missions (a take-off, sections with skills, repeats, conditions
/// and labels, events that jump and land) are clean: they draw no finding at any size.
#[test]
fn generated_missions_draw_no_finding() {
    for n in [8, 100, 1_000, 10_000] {
        let text = generate::mission(n).text;
        let compiled = compile::compile_source(
            &text,
            &Profile::builtin(),
            &InputLimits::default(),
            Options::default(),
        );
        assert!(compiled.module.is_some(), "{n} tasks");
        let found: Vec<String> = graph_findings(&compiled)
            .iter()
            .map(|d| d.message.clone())
            .collect();
        assert!(found.is_empty(), "{n} tasks: {found:?}");
    }
}
