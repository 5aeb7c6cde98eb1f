//! The rules of `docs/semantics.md`, one case per file in `tests/semantics/`: a mission, a
//! scripted environment and the trace the rules predict, written by hand from the rules. The
//! reference interpreter must give exactly that trace, for the unoptimized and the optimized
//! module alike. Every rule of the document lists its cases and every case names its rule, and
//! both are checked, so that the document and the tests cannot drift apart.

mod support;

use serde::Deserialize;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use tml_compiler::compile::{Options, compile_source};
use tml_compiler::interp::{self, Timeline};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_compiler::render::{SourceFile, render_human};

/// Enough for every case; a case that needs a limit of its own gives `max_steps`.
const MAX_STEPS: u64 = 1_000;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    rule: String,
    title: String,
    mission: String,
    script: String,
    trace: String,
    max_steps: Option<u64>,
}

fn cases() -> Vec<(String, PathBuf, Case)> {
    let dir = support::root().join("tests/semantics");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
            let case: Case =
                toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let stem = path
                .file_stem()
                .expect("a file name")
                .to_string_lossy()
                .into_owned();
            (stem, path, case)
        })
        .collect()
}

/// The trace of one case, or why there is none.
fn run(path: &Path, case: &Case, options: Options) -> Result<String, String> {
    let profile = Profile::builtin();
    let compiled = compile_source(&case.mission, &profile, &InputLimits::default(), options);
    let Some(module) = compiled.module else {
        let name = path.display().to_string();
        let file = SourceFile {
            name: &name,
            text: &case.mission,
        };
        return Err(format!(
            "the mission does not compile:\n{}",
            render_human(&file, &compiled.diagnostics)
        ));
    };
    let script = Timeline::parse(&case.script, &profile).map_err(|e| {
        format!(
            "the script is invalid at bytes {}..{}: {e}",
            e.span.start, e.span.end
        )
    })?;
    let trace = interp::run(
        &module,
        &profile,
        &script,
        case.max_steps.unwrap_or(MAX_STEPS),
    );
    Ok(trace.render(&module, &profile))
}

#[test]
fn every_case_gives_its_trace() {
    let mut failures = Vec::new();
    let cases = cases();
    for (_, path, case) in &cases {
        for (form, options) in [
            ("unoptimized", Options { optimize: false }),
            ("optimized", Options::default()),
        ] {
            match run(path, case, options) {
                Ok(actual) if actual == case.trace => {}
                Ok(actual) => failures.push(format!(
                    "{} ({}, {form}): {}\n--- expected\n{}--- actual\n{}",
                    path.display(),
                    case.rule,
                    case.title,
                    case.trace,
                    actual
                )),
                Err(why) => failures.push(format!("{} ({form}): {why}", path.display())),
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// A rule of the document: its id (`S8a`), whether it has sub-rules, and the cases it lists.
struct Rule {
    group: bool,
    tests: BTreeSet<String>,
}

/// The rules of `docs/semantics.md`: headings `## S8. ...` and `### S8a. ...`; a rule's cases
/// are the backquoted names in its paragraph that starts with `Tests:`.
fn rules(doc: &str) -> BTreeMap<String, Rule> {
    let mut rules: BTreeMap<String, Rule> = BTreeMap::new();
    let mut current: Option<String> = None;
    let mut in_tests = false;
    for line in doc.lines() {
        if line.starts_with('#') {
            in_tests = false;
            current = heading_rule(line);
            if let Some(id) = &current {
                let parent = id.trim_end_matches(|c: char| c.is_ascii_lowercase());
                if parent != id
                    && let Some(p) = rules.get_mut(parent)
                {
                    p.group = true;
                }
                rules.insert(
                    id.clone(),
                    Rule {
                        group: false,
                        tests: BTreeSet::new(),
                    },
                );
            }
            continue;
        }
        if line.trim().is_empty() {
            in_tests = false;
        } else if line.starts_with("Tests:") {
            in_tests = true;
        }
        if in_tests && let Some(rule) = current.as_ref().and_then(|id| rules.get_mut(id)) {
            rule.tests
                .extend(line.split('`').skip(1).step_by(2).map(str::to_string));
        }
    }
    rules
}

fn heading_rule(line: &str) -> Option<String> {
    let title = line.trim_start_matches('#').trim_start();
    let id: String = title
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric())
        .collect();
    is_rule_id(&id).then_some(id)
}

/// `S` and a number, and maybe one lower-case letter: `S3`, `S11e`.
fn is_rule_id(word: &str) -> bool {
    let Some(rest) = word.strip_prefix('S') else {
        return false;
    };
    let digits = rest.trim_end_matches(|c: char| c.is_ascii_lowercase());
    rest.len() - digits.len() <= 1
        && !digits.is_empty()
        && digits.chars().all(|c| c.is_ascii_digit())
}

/// Every word of the document that looks like a rule id.
fn mentions(doc: &str) -> BTreeSet<String> {
    doc.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| is_rule_id(w))
        .map(str::to_string)
        .collect()
}

#[test]
fn every_rule_is_backed_by_its_cases() {
    let path = support::root().join("docs/semantics.md");
    let doc = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    let rules = rules(&doc);
    let cases = cases();
    let mut problems = Vec::new();
    for id in mentions(&doc) {
        if !rules.contains_key(&id) {
            problems.push(format!(
                "docs/semantics.md mentions {id}, which is no rule of it"
            ));
        }
    }
    let mut by_rule: BTreeMap<&str, BTreeSet<String>> = BTreeMap::new();
    for (stem, _, case) in &cases {
        match rules.get(&case.rule) {
            Some(rule) if !rule.group => {}
            Some(_) => problems.push(format!(
                "{stem} names {}, which has sub-rules: name one",
                case.rule
            )),
            None => problems.push(format!(
                "{stem} names {}, which docs/semantics.md does not define",
                case.rule
            )),
        }
        by_rule.entry(&case.rule).or_default().insert(stem.clone());
    }
    for (id, rule) in &rules {
        if rule.group {
            if !rule.tests.is_empty() {
                problems.push(format!("{id} has sub-rules: list its cases under them"));
            }
            continue;
        }
        let named = by_rule.get(id.as_str()).cloned().unwrap_or_default();
        if named.is_empty() {
            problems.push(format!("{id} has no case in tests/semantics/"));
        }
        for missing in named.difference(&rule.tests) {
            problems.push(format!(
                "{id}: the case {missing} is not listed under the rule"
            ));
        }
        for extra in rule.tests.difference(&named) {
            problems.push(format!("{id} lists {extra}, which is no case naming {id}"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn rule_ids_are_read_as_written() {
    assert!(is_rule_id("S1") && is_rule_id("S11e") && is_rule_id("S6a"));
    assert!(!is_rule_id("S") && !is_rule_id("Sa") && !is_rule_id("S1ab") && !is_rule_id("SKILL"));
    assert_eq!(
        heading_rule("### S11e. JUMP_TO_TASK").as_deref(),
        Some("S11e")
    );
    assert_eq!(heading_rule("## Steps and observations"), None);
}
