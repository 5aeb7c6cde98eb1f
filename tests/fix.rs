//! `tmlc --fix` and `tml_compiler::fix`, tested as data: every broken mission of ours that has a
//! sure fix reads better after it (strictly fewer diagnostics, no new XML error, and the same
//! again when fixed twice); D0 files migrate to D1 with the same state machine, optimized or not;
//! the fixes that insert lines (TML0301, TML0013, TML0002, TML1005, TML0113) on nested, tabbed,
//! CRLF and end-of-file shapes, as exact texts; and `tmlc --fix` as a process: in place,
//! `--dry-run`, standard input, several files, a file changed while it was fixed, unreadable
//! files and links.

mod support;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use support::{root, run, shared, temp_dir, text};
use tml_compiler::codes::{self, Code};
use tml_compiler::compile::{self, Compiled, Feasibility, Options};
use tml_compiler::diagnostic::{Applicability, Diagnostic};
use tml_compiler::fix::{self, Fixed};
use tml_compiler::ir;
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;

const TMLC: &str = env!("CARGO_BIN_EXE_tmlc");

fn compiled(text: &str, optimize: bool, feasibility: Feasibility) -> Compiled {
    compile::compile_source_in(
        text,
        &Profile::builtin(),
        &InputLimits::default(),
        Options { optimize },
        feasibility,
    )
}

/// What `tmlc --check` finds: the built-in profile, no world.
fn diagnostics(text: &str) -> Vec<Diagnostic> {
    compiled(text, false, Feasibility::WithoutWorld).diagnostics
}

fn fixed(text: &str) -> Fixed {
    fix::fix(
        text,
        &Profile::builtin(),
        &InputLimits::default(),
        Feasibility::WithoutWorld,
    )
}

/// The state machine as `--emit=ir` prints it (`-O0` when not `optimize`), when it compiles.
fn machine(text: &str, optimize: bool) -> Option<String> {
    let c = compiled(text, optimize, Feasibility::WithoutWorld);
    c.module.map(|m| ir::text::print(&m, &Profile::builtin()))
}

fn xml_errors(diagnostics: &[Diagnostic]) -> usize {
    diagnostics
        .iter()
        .filter(|d| d.is_error() && d.code.0 < 100)
        .count()
}

fn parses(text: &str) -> bool {
    tml_compiler::syntax::parse(text, &InputLimits::default())
        .0
        .well_formed
}

fn has_sure_fix(diagnostics: &[Diagnostic]) -> bool {
    diagnostics.iter().any(|d| {
        d.suggestions
            .iter()
            .any(|s| s.applicability == Applicability::MachineApplicable)
    })
}

fn xml_files(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .collect();
    out.sort();
    out
}

fn name(path: &Path) -> String {
    path.file_name().unwrap().to_string_lossy().into_owned()
}

/// The promises of a fix that was meant to improve `before` into `after`; the broken ones.
fn promises(what: &str, before: &str, after: &Fixed) -> Vec<String> {
    let mut broken = Vec::new();
    let found = diagnostics(before);
    if after.text == before {
        broken.push(format!(
            "{what}: nothing was fixed ({:?}, {:?})",
            after.stopped, after.refused
        ));
        return broken;
    }
    if after.diagnostics.len() >= found.len() {
        broken.push(format!(
            "{what}: {} diagnostics after the fix, {} before",
            after.diagnostics.len(),
            found.len()
        ));
    }
    if xml_errors(&after.diagnostics) > xml_errors(&found) || !parses(&after.text) {
        broken.push(format!(
            "{what}: the fixed text does not parse:\n{}",
            after.text
        ));
    }
    let again = fixed(&after.text);
    if again.text != after.text || again.count() != 0 {
        broken.push(format!(
            "{what}: fixing twice changes it again ({:?}):\n{}",
            again.applied, again.text
        ));
    }
    // A file that compiled had warnings only: their sure fixes keep its meaning.
    for optimize in [false, true] {
        let (old, new) = (machine(before, optimize), machine(&after.text, optimize));
        if old.is_some() && old != new {
            broken.push(format!(
                "{what}: the state machine (optimized: {optimize}) changed"
            ));
        }
    }
    broken
}

/// The broken missions with a sure fix, by name: a fix lost or gained shows here.
const SURELY_FIXED: &[&str] = &[
    "TML0001_declaration_not_first.xml",
    "TML0001_unquoted_attribute.xml",
    "TML0004_doctype.xml",
    "TML0013_mismatched_end_tag.xml",
    "TML0013_unclosed_action.xml",
    "TML0113_argument_after_action.xml",
    "TML0114_condition_after_action.xml",
    "TML0116_argument_before_action.xml",
    "TML0205_action_case.xml",
    "TML0205_mode_case.xml",
    "TML0206_behavior.xml",
    "TML0206_ending.xml",
    "TML0206_flip_front.xml",
    "TML0206_hover.xml",
    "TML0206_less.xml",
    "TML0304_brackets.xml",
    "TML0304_no_parentheses.xml",
    "TML0311_expected_label.xml",
    "TML0401_known_on_parameter.xml",
    "TML0402_label_needs_known.xml",
    "TML0502_task_case.xml",
    "TML0503_target_ignored.xml",
    "TML0600_label_reads_as_value.xml",
];

#[test]
fn every_broken_mission_with_a_sure_fix_reads_better_after_it() {
    let mut broken = Vec::new();
    let mut with_fix = BTreeSet::new();
    let all = xml_files(&root().join("missions/broken"));
    for path in &all {
        let Ok(text) = std::fs::read_to_string(path) else {
            continue; // Not UTF-8: nothing to fix in text.
        };
        let name = name(path);
        let result = fixed(&text);
        if has_sure_fix(&diagnostics(&text)) {
            with_fix.insert(name.clone());
            broken.extend(promises(&name, &text, &result));
            // Each broken mission draws only its own code, and its fix removes it.
            let code = &name[..7];
            if result
                .diagnostics
                .iter()
                .any(|d| d.code.to_string() == code)
            {
                broken.push(format!("{name}: {code} is still there"));
            }
        } else if result.text != text || result.count() != 0 {
            broken.push(format!("{name}: changed without a sure fix"));
        }
    }
    let expected: BTreeSet<String> = SURELY_FIXED.iter().map(|s| s.to_string()).collect();
    assert_eq!(with_fix, expected, "the broken missions with a sure fix");
    println!(
        "{} of {} broken missions fixed, each with fewer diagnostics, parsing, idempotent",
        with_fix.len(),
        all.len()
    );
    assert!(broken.is_empty(), "{}", broken.join("\n\n"));
}

/// The D0 files: ours (`missions/d0/`), and the Aerostack ones of `../shared` that draw TML0206.
fn d0_files() -> Vec<PathBuf> {
    let mut files = xml_files(&root().join("missions/d0"));
    if let Some(dir) = shared("d0 migration (../shared part)") {
        let corpus = xml_files(&dir.join("corpus/aerostack"));
        let d0: Vec<PathBuf> = corpus
            .into_iter()
            .filter(|p| {
                let text = std::fs::read_to_string(p).unwrap();
                diagnostics(&text)
                    .iter()
                    .any(|d| d.code == codes::DEPRECATED_D0)
            })
            .collect();
        assert!(!d0.is_empty(), "the corpus has its D0 file");
        files.extend(d0);
    }
    files
}

#[test]
fn d0_files_migrate_to_d1_with_the_same_state_machine() {
    let mut broken = Vec::new();
    let mut total = 0;
    for path in d0_files() {
        let name = name(&path);
        let text = std::fs::read_to_string(&path).unwrap();
        let before = diagnostics(&text);
        let deprecated = before
            .iter()
            .filter(|d| d.code == codes::DEPRECATED_D0)
            .count();
        assert!(deprecated > 0, "{name} is a D0 file");
        assert!(machine(&text, false).is_some(), "{name} compiles");
        let result = fixed(&text);
        broken.extend(promises(&name, &text, &result));
        let left: Vec<String> = result
            .diagnostics
            .iter()
            .filter(|d| d.code == codes::DEPRECATED_D0)
            .map(|d| d.message.clone())
            .collect();
        if !left.is_empty() {
            broken.push(format!("{name}: TML0206 left: {left:?}"));
        }
        if result.stopped.is_some() || !result.refused.is_empty() {
            broken.push(format!(
                "{name}: stopped: {:?}, left out: {:?}",
                result.stopped, result.refused
            ));
        }
        total += deprecated;
    }
    println!("{total} D0 forms migrated");
    assert!(broken.is_empty(), "{}", broken.join("\n\n"));
}

/// Every D0 spelling the built-in profile lists, and the D0 elements and comparison, stand in
/// one of our D0 files (in any case), so that each has its fix tested.
#[test]
fn our_d0_files_use_every_d0_form() {
    let texts: String = xml_files(&root().join("missions/d0"))
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap().to_lowercase())
        .collect();
    let profile = Profile::builtin();
    let mut names: Vec<String> = vec!["less".into()];
    for a in &profile.actions {
        names.extend(a.legacy.iter().map(|l| l.name.clone()));
        for arg in &a.arguments {
            names.extend(arg.legacy.iter().map(|l| l.name.clone()));
        }
    }
    for s in &profile.skills {
        names.extend(s.legacy.iter().cloned());
    }
    for p in &profile.parameters {
        names.extend(p.legacy.iter().map(|l| l.name.clone()));
    }
    let mut forms: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    forms.extend(["<behavior ".into(), "<ending ".into()]);
    let missing: Vec<&String> = forms
        .iter()
        .filter(|f| !texts.contains(&f.to_lowercase()))
        .collect();
    assert!(missing.is_empty(), "no D0 file uses {missing:?}");
    assert!(forms.len() >= 20, "{forms:?}");
}

/// One fix applied to a text: the first suggestion of the first diagnostic of `code`.
struct Case {
    what: &'static str,
    code: Code,
    text: &'static str,
    applicability: Applicability,
    fixed: &'static str,
}

fn first_suggestion_applied(case: &Case, found: &[Diagnostic]) -> Result<String, String> {
    let d = found
        .iter()
        .find(|d| d.code == case.code)
        .ok_or_else(|| format!("{}: no {}: {found:#?}", case.what, case.code))?;
    let s = d
        .suggestions
        .first()
        .ok_or_else(|| format!("{}: {} has no suggestion", case.what, case.code))?;
    if s.applicability != case.applicability {
        return Err(format!(
            "{}: {:?}, not {:?}",
            case.what, s.applicability, case.applicability
        ));
    }
    let mut edits = s.edits.clone();
    edits.sort_by_key(|e| e.span.start);
    Ok(fix::apply(case.text, &edits))
}

fn check_cases(cases: &[Case], feasibility: Feasibility) {
    let mut broken = Vec::new();
    for case in cases {
        let found = compiled(case.text, false, feasibility).diagnostics;
        match first_suggestion_applied(case, &found) {
            Err(why) => broken.push(why),
            Ok(text) if text != case.fixed => broken.push(format!(
                "{}: got\n{text}\nwanted\n{}",
                case.what, case.fixed
            )),
            Ok(_) => {}
        }
    }
    assert!(broken.is_empty(), "{}", broken.join("\n\n"));
}

const HAS_PLACEHOLDERS: Applicability = Applicability::HasPlaceholders;
const SURE: Applicability = Applicability::MachineApplicable;
const MAYBE: Applicability = Applicability::MaybeIncorrect;

#[test]
fn a_missing_argument_is_added_indented_with_its_value_to_write() {
    let cases = [
        Case {
            what: "self-closed, two spaces",
            code: codes::MISSING_ARGUMENT,
            applicability: HAS_PLACEHOLDERS,
            text: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"WAIT\"/>\n  </task>\n</mission>\n",
            fixed: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"WAIT\">\n      <argument name=\"duration\" value=\"\"/>\n    </action>\n  </task>\n</mission>\n",
        },
        Case {
            what: "tabs and CRLF, at the end of a file without a final line end",
            code: codes::MISSING_ARGUMENT,
            applicability: HAS_PLACEHOLDERS,
            text: "<mission name=\"m\">\r\n\t<task name=\"t\">\r\n\t\t<action name=\"WAIT\"/>\r\n\t</task>\r\n</mission>",
            fixed: "<mission name=\"m\">\r\n\t<task name=\"t\">\r\n\t\t<action name=\"WAIT\">\r\n\t\t\t<argument name=\"duration\" value=\"\"/>\r\n\t\t</action>\r\n\t</task>\r\n</mission>",
        },
        Case {
            what: "after the arguments it has, nested four spaces deep",
            code: codes::MISSING_ARGUMENT,
            applicability: HAS_PLACEHOLDERS,
            text: "<mission name=\"m\">\n    <task name=\"a\">\n        <task name=\"b\">\n            <action name=\"MOVE\">\n                <argument name=\"direction\" value=\"left\"/>\n            </action>\n        </task>\n    </task>\n</mission>\n",
            fixed: "<mission name=\"m\">\n    <task name=\"a\">\n        <task name=\"b\">\n            <action name=\"MOVE\">\n                <argument name=\"direction\" value=\"left\"/>\n                <argument name=\"distance\" value=\"\"/>\n            </action>\n        </task>\n    </task>\n</mission>\n",
        },
        Case {
            what: "inline, as written",
            code: codes::MISSING_ARGUMENT,
            applicability: HAS_PLACEHOLDERS,
            text: "<mission name=\"m\"><task name=\"t\"><action name=\"WAIT\"/></task></mission>",
            fixed: "<mission name=\"m\"><task name=\"t\"><action name=\"WAIT\"><argument name=\"duration\" value=\"\"/></action></task></mission>",
        },
        Case {
            what: "a label, for an argument that stores a point",
            code: codes::MISSING_ARGUMENT,
            applicability: HAS_PLACEHOLDERS,
            text: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"MEMORIZE_POINT\">\n    </action>\n  </task>\n</mission>\n",
            fixed: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"MEMORIZE_POINT\">\n      <argument name=\"coordinates\" label=\"\"/>\n    </action>\n  </task>\n</mission>\n",
        },
    ];
    check_cases(&cases, Feasibility::WithoutWorld);
    // The placeholder is the value, between its quotes.
    let found = diagnostics(cases[0].text);
    let edit = &found[0].suggestions[0].edits[0];
    let p = edit.placeholders[0].clone();
    assert!(p.is_empty() && edit.replacement[..p.start].ends_with("value=\""));
}

#[test]
fn an_unclosed_element_is_closed_where_its_indentation_ends() {
    let cases = [
        Case {
            what: "a closing tag while an action is open",
            code: codes::MISMATCHED_END_TAG,
            applicability: SURE,
            text: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"TAKE_OFF\">\n  </task>\n</mission>\n",
            fixed: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"TAKE_OFF\">\n    </action>\n  </task>\n</mission>\n",
        },
        Case {
            what: "nested: the tag's indentation says which task it closes",
            code: codes::MISMATCHED_END_TAG,
            applicability: SURE,
            text: "<mission name=\"m\">\n  <task name=\"a\">\n    <task name=\"b\">\n      <action name=\"TAKE_OFF\">\n  </task>\n</mission>\n",
            fixed: "<mission name=\"m\">\n  <task name=\"a\">\n    <task name=\"b\">\n      <action name=\"TAKE_OFF\">\n      </action>\n    </task>\n  </task>\n</mission>\n",
        },
        Case {
            what: "tabs and CRLF",
            code: codes::MISMATCHED_END_TAG,
            applicability: SURE,
            text: "<mission name=\"m\">\r\n\t<task name=\"t\">\r\n\t\t<action name=\"TAKE_OFF\">\r\n\t</task>\r\n</mission>\r\n",
            fixed: "<mission name=\"m\">\r\n\t<task name=\"t\">\r\n\t\t<action name=\"TAKE_OFF\">\r\n\t\t</action>\r\n\t</task>\r\n</mission>\r\n",
        },
        Case {
            what: "where the indentation ends, before the tag the parser stopped at",
            code: codes::MISMATCHED_END_TAG,
            applicability: MAYBE,
            text: "<mission name=\"m\">\n  <task name=\"a\">\n    <action name=\"TAKE_OFF\">\n  <task name=\"b\">\n    <action name=\"LAND\"/>\n  </task>\n</mission>\n",
            fixed: "<mission name=\"m\">\n  <task name=\"a\">\n    <action name=\"TAKE_OFF\">\n    </action>\n  </task>\n  <task name=\"b\">\n    <action name=\"LAND\"/>\n  </task>\n</mission>\n",
        },
        Case {
            what: "on one line, nothing to go by",
            code: codes::MISMATCHED_END_TAG,
            applicability: MAYBE,
            text: "<mission name=\"m\"><task name=\"t\"><action name=\"TAKE_OFF\"></task></mission>",
            fixed: "<mission name=\"m\"><task name=\"t\"><action name=\"TAKE_OFF\"></action></task></mission>",
        },
        Case {
            what: "a slip of the open element's name",
            code: codes::MISMATCHED_END_TAG,
            applicability: SURE,
            text: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"TAKE_OFF\"/>\n  </tsak>\n</mission>\n",
            fixed: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"TAKE_OFF\"/>\n  </task>\n</mission>\n",
        },
        Case {
            what: "a slip of an outer element's name",
            code: codes::MISMATCHED_END_TAG,
            applicability: MAYBE,
            text: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"TAKE_OFF\">\n  </tsak>\n</mission>\n",
            fixed: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"TAKE_OFF\">\n    </action>\n  </task>\n</mission>\n",
        },
        Case {
            what: "the end of a file with a final line end",
            code: codes::UNEXPECTED_EOF,
            applicability: MAYBE,
            text: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"TAKE_OFF\"/>\n",
            fixed: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"TAKE_OFF\"/>\n  </task>\n</mission>\n",
        },
        Case {
            what: "the end of a file without one, CRLF",
            code: codes::UNEXPECTED_EOF,
            applicability: MAYBE,
            text: "<mission name=\"m\">\r\n  <task name=\"t\">\r\n    <action name=\"TAKE_OFF\"/>",
            fixed: "<mission name=\"m\">\r\n  <task name=\"t\">\r\n    <action name=\"TAKE_OFF\"/>\r\n  </task>\r\n</mission>\r\n",
        },
        Case {
            what: "never inside a comment, whatever the indentation of its later lines",
            code: codes::UNEXPECTED_EOF,
            applicability: MAYBE,
            text: "<mission name=\"m\">\n<!--=============\n| TASK: take off\n==============-->\n",
            fixed: "<mission name=\"m\">\n<!--=============\n| TASK: take off\n==============-->\n</mission>\n",
        },
        Case {
            what: "a closing tag after a comment whose last line is indented less",
            code: codes::MISMATCHED_END_TAG,
            applicability: SURE,
            text: "<mission name=\"m\">\n  <task name=\"a\">\n    <action name=\"LAND\">\n      <!-- note\n    x -->\n  </task>\n</mission>\n",
            fixed: "<mission name=\"m\">\n  <task name=\"a\">\n    <action name=\"LAND\">\n      <!-- note\n    x -->\n    </action>\n  </task>\n</mission>\n",
        },
    ];
    check_cases(&cases, Feasibility::WithoutWorld);
}

const STRAIGHT: &str = "<mission name=\"m\">\n  <task name=\"Take off\">\n    <action name=\"TAKE_OFF\"/>\n  </task>\n  <task name=\"Corner A\">\nSKILLS    <action name=\"GO_TO_POINT\"><argument name=\"coordinates\" value=\"(6.0, 4.0, 1.0)\"/></action>\n  </task>\n  <task name=\"Land\">\n    <action name=\"LAND\"/>\n  </task>\n</mission>\n";

#[test]
fn avoid_obstacles_is_added_to_the_task_after_its_skills() {
    let world = tml_vehicle::world::default_world();
    let leak = |s: String| -> &'static str { Box::leak(s.into_boxed_str()) };
    let skill = "    <skill name=\"AVOID_OBSTACLES\"/>\n";
    let other = "    <skill name=\"SAY_OUT_LOUD_CURRENT_TASK\"/>\n";
    let cases = [
        Case {
            what: "first, before the action",
            code: codes::STRAIGHT_INTO_OBSTACLE,
            applicability: MAYBE,
            text: leak(STRAIGHT.replace("SKILLS", "")),
            fixed: leak(STRAIGHT.replace("SKILLS", skill)),
        },
        Case {
            what: "after the task's own skills",
            code: codes::STRAIGHT_INTO_OBSTACLE,
            applicability: MAYBE,
            text: leak(STRAIGHT.replace("SKILLS", other)),
            fixed: leak(STRAIGHT.replace("SKILLS", &format!("{other}{skill}"))),
        },
        Case {
            what: "with tabs",
            code: codes::STRAIGHT_INTO_OBSTACLE,
            applicability: MAYBE,
            text: leak(STRAIGHT.replace("SKILLS", "").replace("  ", "\t")),
            fixed: leak(STRAIGHT.replace("SKILLS", skill).replace("  ", "\t")),
        },
        Case {
            what: "inline",
            code: codes::STRAIGHT_INTO_OBSTACLE,
            applicability: MAYBE,
            text: leak(STRAIGHT.replace("\nSKILLS    ", "")),
            fixed: leak(STRAIGHT.replace("\nSKILLS    ", "<skill name=\"AVOID_OBSTACLES\"/>")),
        },
    ];
    check_cases(&cases, Feasibility::In(&world));
}

#[test]
fn arguments_after_an_action_are_moved_in_one_level_deeper() {
    let cases = [
        Case {
            what: "two arguments, tabs and CRLF",
            code: codes::ARGUMENT_AFTER_ACTION,
            applicability: SURE,
            text: "<mission name=\"m\">\r\n\t<task name=\"t\">\r\n\t\t<action name=\"MOVE\"/>\r\n\t\t<argument name=\"direction\" value=\"left\"/>\r\n\t\t<argument name=\"distance\"\r\n\t\t\tvalue=\"1\"/>\r\n\t</task>\r\n</mission>\r\n",
            fixed: "<mission name=\"m\">\r\n\t<task name=\"t\">\r\n\t\t<action name=\"MOVE\">\r\n\t\t\t<argument name=\"direction\" value=\"left\"/>\r\n\t\t\t<argument name=\"distance\"\r\n\t\t\t\tvalue=\"1\"/>\r\n\t\t</action>\r\n\t</task>\r\n</mission>\r\n",
        },
        Case {
            what: "on the action's line",
            code: codes::ARGUMENT_AFTER_ACTION,
            applicability: SURE,
            text: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"WAIT\"/><argument name=\"duration\" value=\"1\"/>\n  </task>\n</mission>\n",
            fixed: "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"WAIT\"><argument name=\"duration\" value=\"1\"/></action>\n  </task>\n</mission>\n",
        },
    ];
    check_cases(&cases, Feasibility::WithoutWorld);
}

#[test]
fn an_element_out_of_order_moves_before_the_one_it_should_precede() {
    let cases = [
        Case {
            what: "a mission's skill after its first task",
            code: codes::ELEMENT_ORDER,
            applicability: SURE,
            text: "<mission name=\"m\">\n  <task name=\"a\">\n    <action name=\"TAKE_OFF\"/>\n  </task>\n  <skill name=\"AVOID_OBSTACLES\"/>\n  <task name=\"b\">\n    <action name=\"LAND\"/>\n  </task>\n</mission>\n",
            fixed: "<mission name=\"m\">\n  <skill name=\"AVOID_OBSTACLES\"/>\n  <task name=\"a\">\n    <action name=\"TAKE_OFF\"/>\n  </task>\n  <task name=\"b\">\n    <action name=\"LAND\"/>\n  </task>\n</mission>\n",
        },
        Case {
            what: "inline",
            code: codes::ELEMENT_ORDER,
            applicability: SURE,
            text: "<mission name=\"m\"><task name=\"a\"><action name=\"TAKE_OFF\"/><repeat times=\"2\"/></task></mission>",
            fixed: "<mission name=\"m\"><task name=\"a\"><repeat times=\"2\"/><action name=\"TAKE_OFF\"/></task></mission>",
        },
    ];
    check_cases(&cases, Feasibility::WithoutWorld);
    for case in &cases {
        let after = fixed(case.text);
        assert_eq!(after.text, case.fixed, "{}", case.what);
        assert_eq!(machine(case.text, true), machine(&after.text, true));
    }
}

#[test]
fn a_d0_fix_that_would_not_parse_is_not_sure() {
    // A D0 argument whose `value` becomes `label` beside a `label` it has: two `label`s would
    // not parse, so that fix is not sure, and the other fix of the file is applied alone.
    let text = "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"MEMORIZE_POINT\">\n      <argument name=\"point_name\" value=\"a\" label=\"b\"/>\n    </action>\n  </task>\n  <task name=\"u\">\n    <action name=\"Land\"/>\n  </task>\n</mission>\n";
    let result = fixed(text);
    assert!(parses(&result.text), "{}", result.text);
    assert_eq!(
        result.applied.keys().copied().collect::<Vec<_>>(),
        [codes::NAME_CASE]
    );
}

// ---- tmlc --fix as a process ------------------------------------------------------------------

fn broken(name: &str) -> String {
    std::fs::read_to_string(root().join("missions/broken").join(name)).unwrap()
}

fn tmlc(args: &[&str], stdin: Option<&[u8]>) -> (i32, String, String) {
    let out = run(TMLC, args, stdin);
    (
        out.status.code().unwrap_or(-1),
        text(&out.stdout),
        text(&out.stderr),
    )
}

fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn tmlc_fix_rewrites_every_file_in_place_and_reports_each() {
    let dir = temp_dir("tml-fix", "in-place");
    let files = [
        "TML0113_argument_after_action.xml",
        "TML0206_flip_front.xml",
        "TML0600_label_reads_as_value.xml",
    ];
    let mut paths = Vec::new();
    for f in files {
        std::fs::write(dir.join(f), broken(f)).unwrap();
        paths.push(dir.join(f));
    }
    let mut args = vec!["--fix"];
    args.extend(paths.iter().map(|p| path_str(p)));
    let (status, stdout, stderr) = tmlc(&args, None);
    assert_eq!(status, 0, "{stderr}");
    assert_eq!(stdout, "");
    for (f, path) in files.iter().zip(&paths) {
        let now = std::fs::read_to_string(path).unwrap();
        assert_eq!(now, fixed(&broken(f)).text, "{f}");
        let code = &f[..7];
        assert!(
            stderr.contains(&format!("Fixed {} (1 fix: 1 {code})", path.display())),
            "{stderr}"
        );
    }
    // Nothing left to fix: nothing written, nothing said.
    let before = std::fs::metadata(&paths[0]).unwrap().modified().unwrap();
    let (status, _, stderr) = tmlc(&["--fix", path_str(&paths[0])], None);
    assert_eq!((status, stderr.as_str()), (0, ""));
    assert_eq!(
        std::fs::metadata(&paths[0]).unwrap().modified().unwrap(),
        before
    );
}

#[test]
fn tmlc_fix_reports_what_is_left_and_exits_one_on_errors() {
    let dir = temp_dir("tml-fix", "left");
    // A sure fix (the case of `Land`) and an error without one (an unknown action).
    let text = "<mission name=\"m\">\n  <task name=\"t\">\n    <action name=\"Land\"/>\n  </task>\n  <task name=\"u\">\n    <action name=\"FLY\"/>\n  </task>\n</mission>\n";
    let path = dir.join("m.xml");
    std::fs::write(&path, text).unwrap();
    let (status, _, stderr) = tmlc(&["--fix", path_str(&path)], None);
    assert_eq!(status, 1, "{stderr}");
    assert!(stderr.contains("error[TML0200]"), "{stderr}");
    assert!(stderr.contains("1 error left"), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        text.replace("\"Land\"", "\"LAND\"")
    );
    let (status, _, stderr) = tmlc(&["--fix", path_str(&path), "--error-format=json"], None);
    assert_eq!(status, 1);
    let line: serde_json::Value = serde_json::from_str(stderr.lines().last().unwrap()).unwrap();
    assert_eq!(line["code"], "TML0200");
}

#[test]
fn tmlc_fix_dry_run_prints_a_unified_diff_and_writes_nothing() {
    let dir = temp_dir("tml-fix", "dry-run");
    let path = dir.join("m.xml");
    let original = broken("TML0113_argument_after_action.xml");
    std::fs::write(&path, &original).unwrap();
    let (status, stdout, stderr) = tmlc(&["--fix", "--dry-run", path_str(&path)], None);
    assert_eq!(status, 0, "{stderr}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), original);
    let name = path.display();
    assert!(
        stdout.starts_with(&format!("--- {name}\t(original)\n+++ {name}\t(fixed)\n@@ ")),
        "{stdout}"
    );
    assert!(
        stdout.contains("-    <action name=\"MOVE_FORWARDS\"/>\n")
            && stdout.contains("+      <argument name=\"distance\" value=\"1.5\"/>\n"),
        "{stdout}"
    );
    assert!(stderr.contains("Would fix"), "{stderr}");
    // The diff, applied by patch(1) when it is there, gives what --fix writes.
    if std::process::Command::new("patch")
        .arg("--version")
        .output()
        .is_ok()
    {
        let diff = dir.join("m.diff");
        std::fs::write(&diff, &stdout).unwrap();
        let patched = std::process::Command::new("patch")
            .args(["-s", path_str(&path), path_str(&diff)])
            .status()
            .unwrap();
        assert!(patched.success());
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            fixed(&original).text
        );
    } else {
        support::skip("the diff was not applied: patch(1) is absent (apt-get install patch)");
    }
    // What is left is found in the fixed text, which is not on disk: it is named so.
    let path = dir.join("left.xml");
    std::fs::write(
        &path,
        "<mission name=x y=z>\n  <task name=\"t\"><action name=\"LAND\"/></task>\n</mission>\n",
    )
    .unwrap();
    let (status, _, stderr) = tmlc(
        &["--fix", "--dry-run", "--color=never", path_str(&path)],
        None,
    );
    assert_eq!(status, 1, "{stderr}");
    let name = path.display();
    assert!(stderr.contains(&format!("{name} (fixed):1:19")), "{stderr}");
}

#[test]
fn tmlc_fix_of_standard_input_writes_the_fixed_text_to_standard_output() {
    let original = broken("TML0206_hover.xml");
    let (status, stdout, stderr) = tmlc(&["--fix", "-"], Some(original.as_bytes()));
    assert_eq!(status, 0, "{stderr}");
    assert_eq!(stdout, fixed(&original).text);
    assert!(
        stderr.contains("Fixed <stdin> (1 fix: 1 TML0206)"),
        "{stderr}"
    );
    // Nothing to fix: the text as it came.
    let clean = std::fs::read_to_string(root().join("missions/search_5_1.xml")).unwrap();
    let (status, stdout, _) = tmlc(&["--fix", "-"], Some(clean.as_bytes()));
    assert_eq!((status, stdout), (0, clean));
}

#[cfg(debug_assertions)]
#[test]
fn tmlc_fix_refuses_a_file_that_changed_while_it_was_fixed() {
    let dir = temp_dir("tml-fix", "changed");
    let path = dir.join("m.xml");
    let original = broken("TML0206_hover.xml");
    std::fs::write(&path, &original).unwrap();
    let out = std::process::Command::new(TMLC)
        .args(["--fix", path_str(&path)])
        .env("TMLC_FIX_TEST_CHANGE", "1")
        .output()
        .unwrap();
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("changed while it was being worked on"),
        "{stderr}"
    );
    // The change made meanwhile is kept; the fix is not written over it.
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        format!("{original}<!-- saved meanwhile -->\n")
    );
}

#[test]
fn tmlc_fix_goes_on_past_a_file_it_cannot_read_and_exits_two() {
    let dir = temp_dir("tml-fix", "unreadable");
    let good = dir.join("good.xml");
    std::fs::write(&good, broken("TML0205_action_case.xml")).unwrap();
    let missing = dir.join("missing.xml");
    // Not a regular file: the test's own FIFO, never opened.
    let fifo = dir.join("fifo.xml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo");
    let (status, _, stderr) = tmlc(
        &[
            "--fix",
            path_str(&missing),
            path_str(&fifo),
            path_str(&good),
        ],
        None,
    );
    assert_eq!(status, 2, "{stderr}");
    assert!(stderr.contains("cannot read"), "{stderr}");
    assert!(stderr.contains("is not a regular file"), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(&good).unwrap(),
        fixed(&broken("TML0205_action_case.xml")).text
    );
}

#[cfg(unix)]
#[test]
fn tmlc_fix_through_a_link_rewrites_the_file_and_keeps_the_link() {
    let dir = temp_dir("tml-fix", "link");
    let file = dir.join("real.xml");
    let link = dir.join("link.xml");
    std::fs::write(&file, broken("TML0205_mode_case.xml")).unwrap();
    std::os::unix::fs::symlink(&file, &link).unwrap();
    let (status, _, stderr) = tmlc(&["--fix", path_str(&link)], None);
    assert_eq!(status, 0, "{stderr}");
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        fixed(&broken("TML0205_mode_case.xml")).text
    );
}

#[test]
fn tmlc_fix_usage() {
    for args in [
        &["--fix"][..],
        &["--fix", "--check", "m.xml"],
        &["--fix", "--emit=ir", "m.xml"],
        &["--fix", "-o", "x", "m.xml"],
        &["--dry-run", "m.xml"],
        &["--fix", "-", "-"],
        &["a.xml", "b.xml", "--check"],
    ] {
        let (status, _, stderr) = tmlc(args, None);
        assert_eq!(status, 2, "{args:?}: {stderr}");
    }
    let (status, help, _) = tmlc(&["--help"], None);
    assert_eq!(status, 0);
    assert!(
        help.contains("--fix") && help.contains("--dry-run"),
        "{help}"
    );
}

/// Mutated missions (bytes cut, lines repeated or dropped, names in another case, quotes and
/// closing tags lost), one seeded stream: every placeholder lies in its replacement, fixing never
/// panics, what it gives parses whenever it changed anything, and fixing it again changes
/// nothing.
#[test]
fn fixing_mutated_missions_keeps_its_promises() {
    use rand_chacha::ChaCha8Rng;
    use rand_chacha::rand_core::{Rng, SeedableRng};
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut sources: Vec<String> = xml_files(&root().join("missions"))
        .iter()
        .chain(&xml_files(&root().join("missions/d0")))
        .chain(&xml_files(&root().join("missions/broken")))
        .filter_map(|p| std::fs::read_to_string(p).ok())
        .filter(|s| !s.is_empty())
        .collect();
    sources.sort();
    let mut below = |n: usize| (rng.next_u64() % n.max(1) as u64) as usize;
    let (mut changed, mut cases) = (0, 0);
    let mut broken = Vec::new();
    for round in 0..6 {
        for source in &sources {
            let lines: Vec<&str> = source.split_inclusive('\n').collect();
            let i = below(lines.len());
            let mutated = match (round + below(7)) % 7 {
                0 => lines
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != i)
                    .map(|(_, l)| *l)
                    .collect(),
                1 => {
                    let mut v = lines.clone();
                    v.insert(i, lines[i]);
                    v.concat()
                }
                2 => source.replacen("/>", ">", 1 + below(2)),
                3 => source.replacen("</task>", "", 1),
                4 => source.replacen("name=\"", "name=", 1 + below(3)),
                5 => source
                    .replace("TAKE_OFF", "take_off")
                    .replace("LAND\"", "Land\""),
                _ => {
                    let at = below(source.len());
                    let end = (at + below(40)).min(source.len());
                    let (mut a, mut b) = (at, end);
                    while !source.is_char_boundary(a) {
                        a -= 1;
                    }
                    while !source.is_char_boundary(b) {
                        b += 1;
                    }
                    format!("{}{}", &source[..a], &source[b..])
                }
            };
            cases += 1;
            for d in diagnostics(&mutated) {
                for e in d.suggestions.iter().flat_map(|s| &s.edits) {
                    let inside = |p: &std::ops::Range<usize>| {
                        p.start <= p.end
                            && p.end <= e.replacement.len()
                            && e.replacement.is_char_boundary(p.start)
                            && e.replacement.is_char_boundary(p.end)
                    };
                    if !e.placeholders.iter().all(inside) {
                        broken.push(format!("{}: a placeholder outside {e:?}", d.code));
                    }
                }
            }
            let result = fixed(&mutated);
            if result.text == mutated {
                continue;
            }
            changed += 1;
            if !parses(&result.text) {
                broken.push(format!("does not parse after fixing:\n{}", result.text));
            }
            let again = fixed(&result.text);
            if again.text != result.text {
                broken.push(format!("fixing twice changes it again:\n{}", result.text));
            }
        }
    }
    println!("{changed} of {cases} mutated missions changed by fixing");
    assert!(changed > cases / 10, "only {changed} of {cases} were fixed");
    assert!(broken.is_empty(), "{}", broken.join("\n\n"));
}

/// A mission where moving a condition into the language's order (TML0114) would renumber its
/// memory labels, so the state machine would change; its D0 action has a sure fix too.
const RENUMBERING: &str = r#"<mission name="m">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="T">
    <task name="A">
      <action name="MEMORIZE_POINT">
        <argument name="coordinates" label="a"/>
      </action>
    </task>
    <condition label="b" comparison="known" value="yes"/>
  </task>
  <task name="B">
    <action name="MEMORIZE_POINT">
      <argument name="coordinates" label="b"/>
    </action>
  </task>
  <task name="Hold">
    <action name="HOVER"><argument name="duration" value="1"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
"#;

#[test]
fn a_fix_that_would_change_the_state_machine_is_left_out_alone() {
    let result = fixed(RENUMBERING);
    // The D0 action is migrated all the same; the move is left, with why.
    assert_eq!(
        result.text,
        RENUMBERING.replace("\"HOVER\"", "\"WAIT\""),
        "{:?}",
        result.refused
    );
    assert_eq!(result.applied.get(&codes::DEPRECATED_D0), Some(&1));
    assert_eq!(result.refused.len(), 1, "{:?}", result.refused);
    assert_eq!(result.refused[0].code, codes::ELEMENT_ORDER);
    assert_eq!(result.refused[0].line, 11);
    assert_eq!(result.refused[0].why, fix::Worse::MeaningChanged);
    assert_eq!(machine(&result.text, true), machine(RENUMBERING, true));
    assert!(result.stopped.is_none());
    // Idempotent, and the driver says what it left out.
    assert_eq!(fixed(&result.text).text, result.text);
    let dir = temp_dir("tml-fix", "renumbering");
    let path = dir.join("m.xml");
    std::fs::write(&path, RENUMBERING).unwrap();
    let (status, _, stderr) = tmlc(&["--fix", path_str(&path)], None);
    assert_eq!(status, 0, "{stderr}");
    assert!(
        stderr.contains("the fix of TML0114 at line 11 was left out: the file would compile to another state machine"),
        "{stderr}"
    );
}

#[test]
fn tmlc_fix_of_a_folder_fixes_the_missions_under_it() {
    let dir = temp_dir("tml-fix", "folder");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let broken = "<mission name=\"m\"><task name=\"t\"><action name=\"land\"/></task></mission>\n";
    for name in ["a.xml", "sub/b.xml", ".hidden.xml", "notes.txt"] {
        std::fs::write(dir.join(name), broken).unwrap();
    }
    let (status, _, stderr) = tmlc(&["--fix", path_str(&dir)], None);
    assert_eq!(status, 0, "{stderr}");
    let fixed = fixed(broken).text;
    assert_ne!(fixed, broken);
    for name in ["a.xml", "sub/b.xml"] {
        assert_eq!(
            std::fs::read_to_string(dir.join(name)).unwrap(),
            fixed,
            "{name}"
        );
    }
    for name in [".hidden.xml", "notes.txt"] {
        assert_eq!(
            std::fs::read_to_string(dir.join(name)).unwrap(),
            broken,
            "{name}"
        );
    }
    assert_eq!(stderr.matches("Fixed ").count(), 2, "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}
