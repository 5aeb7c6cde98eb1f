//! `tmlc schema`: the generated XML Schema, checked with xmllint against the checker.
//!
//! The schema must validate every mission the checker accepts without an error (ours, the
//! shared corpus), refuse every broken mission whose code it enforces
//! (`tml_compiler::xsd::ENFORCED`, `XML_LEVEL`) and accept or refuse the others exactly as
//! listed here, and agree with the checker on thousands of mutations of the clean missions.
//! Without xmllint the tests print a notice and pass, unless `CI` is set.

mod support;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use support::{root, run, shared, temp_dir, text};
use tml_compiler::check;
use tml_compiler::check::schema::ELEMENTS;
use tml_compiler::codes::{self, Code};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::{self, Profile};
use tml_compiler::syntax;
use tml_compiler::xsd::{ENFORCED, PARTLY_ENFORCED, XML_LEVEL};

/// Broken missions of codes outside `ENFORCED` and `XML_LEVEL` that the schema refuses anyway,
/// with the form of their code it refuses. Every other broken mission must validate.
const REFUSED_TOO: &[(&str, &str)] = &[
    (
        "TML0003_invalid_utf8",
        "not UTF-8 and no encoding declared: not XML",
    ),
    ("TML0009_text_in_task", "text where only elements belong"),
    (
        "TML0012_too_many_attributes",
        "attributes `<mission>` does not have",
    ),
    (
        "TML0105_misspelt_attribute",
        "an attribute `<repeat>` does not have",
    ),
    (
        "TML0106_task_without_name",
        "a required attribute (not JUMP_TO_TASK's task)",
    ),
    (
        "TML0116_argument_before_action",
        "an argument that follows no action",
    ),
    ("TML0300_unknown_argument", "no action takes `speed`"),
    (
        "TML0401_known_on_parameter",
        "`sample position` is no parameter of the profile",
    ),
];

// ---- xmllint -----------------------------------------------------------------------------------

/// Whether xmllint runs; without it a notice, or a failure under CI.
fn xmllint(test: &str) -> bool {
    let found = Command::new("xmllint")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        support::skip(&format!(
            "{test} skipped: xmllint is not installed (apt-get install libxml2-utils)"
        ));
    }
    found
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Verdict {
    Valid,
    /// Well-formed XML the schema refuses.
    Invalid,
    /// Not well-formed XML (or not decodable): refused before any validation.
    NotXml,
}

/// Validates files (paths relative to `dir`) with one xmllint run per thousand files.
fn validate(schema: &Path, dir: &Path, files: &[String]) -> Vec<Verdict> {
    let mut verdicts = Vec::with_capacity(files.len());
    for chunk in files.chunks(1000) {
        let output = Command::new("xmllint")
            .arg("--noout")
            .arg("--schema")
            .arg(schema)
            .args(chunk)
            .current_dir(dir)
            .output()
            .expect("xmllint runs");
        let all = format!("{}{}", text(&output.stdout), text(&output.stderr));
        assert!(
            !all.contains("failed to compile") && !all.contains("Schemas parser error"),
            "the schema does not compile:\n{all}"
        );
        let mut by_file: BTreeMap<&str, Verdict> = BTreeMap::new();
        for line in all.lines() {
            if let Some(file) = line.strip_suffix(" validates") {
                by_file.insert(file, Verdict::Valid);
            } else if let Some(file) = line.strip_suffix(" fails to validate") {
                by_file.insert(file, Verdict::Invalid);
            }
        }
        // xmllint names a file it could not parse in its errors only.
        verdicts.extend(
            chunk
                .iter()
                .map(|f| by_file.get(f.as_str()).copied().unwrap_or(Verdict::NotXml)),
        );
    }
    verdicts
}

fn validate_paths(schema: &Path, paths: &[PathBuf]) -> Vec<Verdict> {
    let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    validate(schema, &root(), &names)
}

// ---- The schema --------------------------------------------------------------------------------

fn tmlc(args: &[&str]) -> std::process::Output {
    run(env!("CARGO_BIN_EXE_tmlc"), args, None)
}

/// `tmlc schema -o DIR/NAME [--profile P]`, the file's path.
fn write_schema(dir: &Path, name: &str, profile: Option<&Path>) -> PathBuf {
    let path = dir.join(name);
    let mut args = vec![
        "schema".to_string(),
        "-o".to_string(),
        path.display().to_string(),
    ];
    if let Some(p) = profile {
        args.push("--profile".to_string());
        args.push(p.display().to_string());
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = tmlc(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(path.is_file(), "tmlc schema -o wrote no file");
    path
}

/// A test's temporary directory, removed when the test passes (kept for a look when it fails).
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Scratch {
        Scratch(temp_dir("tml-schema", test))
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            std::fs::remove_dir_all(&self.0).ok();
        }
    }
}

fn default_schema(test: &str) -> (Scratch, PathBuf) {
    let dir = Scratch::new(test);
    let schema = write_schema(&dir, "tml.xsd", None);
    (dir, schema)
}

fn xml_files(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .collect();
    out.sort();
    out
}

/// The checker's verdict on raw bytes, as `tmlc` reads a file: the error codes, in order.
fn checker_errors(bytes: &[u8]) -> Vec<Code> {
    let checked = check::check_bytes(bytes, &Profile::builtin(), &InputLimits::default());
    checked
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.code)
        .collect()
}

fn code_of(path: &Path) -> Code {
    let stem = path.file_stem().unwrap().to_string_lossy();
    let number: u16 = stem
        .strip_prefix("TML")
        .and_then(|s| s.get(..4))
        .and_then(|d| d.parse().ok())
        .unwrap_or_else(|| panic!("{stem}: a broken mission's name starts with its code"));
    Code(number)
}

// ---- Tests -------------------------------------------------------------------------------------

#[test]
fn every_clean_mission_validates() {
    if !xmllint("every_clean_mission_validates") {
        return;
    }
    let (_dir, schema) = default_schema("clean");
    let missions = root().join("missions");
    let mut files = xml_files(&missions);
    files.extend(xml_files(&missions.join("infeasible")));
    files.extend(xml_files(&missions.join("defects")));
    let ours = files.len();
    for f in &files {
        let errors = checker_errors(&std::fs::read(f).unwrap());
        assert!(errors.is_empty(), "{}: {errors:?}", f.display());
    }
    let mut shared_clean = 0;
    if let Some(dir) = shared("every_clean_mission_validates (../shared part)") {
        for sub in ["paper", "corpus/aerostack"] {
            for f in xml_files(&dir.join(sub)) {
                if checker_errors(&std::fs::read(&f).unwrap()).is_empty() {
                    files.push(f);
                    shared_clean += 1;
                }
            }
        }
        assert!(shared_clean >= 4, "the D1 files of ../shared check clean");
    }
    let verdicts = validate_paths(&schema, &files);
    let refused: Vec<String> = files
        .iter()
        .zip(&verdicts)
        .filter(|(_, v)| **v != Verdict::Valid)
        .map(|(f, v)| format!("{} ({v:?})", f.display()))
        .collect();
    assert!(refused.is_empty(), "clean missions refused: {refused:#?}");
    println!(
        "{} clean missions validate: {ours} of ours, {shared_clean} of ../shared",
        files.len()
    );
}

#[test]
fn broken_missions_are_refused_as_listed() {
    if !xmllint("broken_missions_are_refused_as_listed") {
        return;
    }
    let (_dir, schema) = default_schema("broken");
    let files = xml_files(&root().join("missions/broken"));
    let verdicts = validate_paths(&schema, &files);
    let stems: Vec<String> = files
        .iter()
        .map(|f| f.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    for (listed, _) in REFUSED_TOO {
        assert!(
            stems.iter().any(|s| s == listed),
            "REFUSED_TOO names {listed}, which is not in missions/broken"
        );
    }
    let mut wrong = Vec::new();
    // Per code: (refused, files).
    let mut by_code: BTreeMap<Code, (usize, usize)> = BTreeMap::new();
    let (mut not_xml, mut invalid) = (0, 0);
    for ((file, stem), verdict) in files.iter().zip(&stems).zip(&verdicts) {
        let code = code_of(file);
        let listed = REFUSED_TOO.iter().any(|(s, _)| s == stem);
        let expected = if XML_LEVEL.contains(&code) {
            Verdict::NotXml
        } else if ENFORCED.contains(&code) {
            Verdict::Invalid
        } else if listed {
            *verdict
        } else {
            Verdict::Valid
        };
        if listed {
            assert!(
                !ENFORCED.contains(&code) && !XML_LEVEL.contains(&code),
                "{stem}: listed in REFUSED_TOO but its code is enforced"
            );
            if *verdict == Verdict::Valid {
                wrong.push(format!("{stem}: listed as refused, but validates"));
            }
        }
        if *verdict != expected {
            wrong.push(format!("{stem}: expected {expected:?}, got {verdict:?}"));
        }
        let entry = by_code.entry(code).or_default();
        entry.1 += 1;
        match verdict {
            Verdict::Valid => {}
            Verdict::Invalid => {
                entry.0 += 1;
                invalid += 1;
            }
            Verdict::NotXml => {
                entry.0 += 1;
                not_xml += 1;
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
    for code in ENFORCED {
        assert!(
            by_code.contains_key(code),
            "{code} is enforced but no broken mission shows it"
        );
    }
    let summary: Vec<String> = by_code
        .iter()
        .map(|(code, (refused, all))| format!("{code} {refused}/{all}"))
        .collect();
    println!(
        "{} of {} broken missions refused ({invalid} by the schema, {not_xml} as not XML); \
         refused/files by code: {}",
        invalid + not_xml,
        files.len(),
        summary.join(", ")
    );
}

#[test]
fn the_schema_agrees_with_the_checker_on_mutated_missions() {
    if !xmllint("the_schema_agrees_with_the_checker_on_mutated_missions") {
        return;
    }
    let (dir, schema) = default_schema("mutations");
    let mut sources: Vec<(String, String)> = Vec::new();
    for f in xml_files(&root().join("missions")) {
        sources.push((name_of(&f), std::fs::read_to_string(&f).unwrap()));
    }
    if let Some(shared) = shared("mutations of ../shared") {
        for sub in ["paper", "corpus/aerostack"] {
            for f in xml_files(&shared.join(sub)) {
                sources.push((name_of(&f), std::fs::read_to_string(&f).unwrap()));
            }
        }
    }
    // Small missions that reach what the corpus does not: every D0 form, spellings in other
    // case, every mode, a repeat, conditions in every form.
    sources.push(("forms".to_string(), FORMS.to_string()));
    let mut variants = Vec::new();
    for (name, source) in &sources {
        variants.extend(mutations(name, source));
    }
    let report = agree(&schema, &dir, &variants);
    println!("{report}");
}

#[test]
fn names_validate_in_every_spelling_the_checker_accepts() {
    if !xmllint("names_validate_in_every_spelling_the_checker_accepts") {
        return;
    }
    let (dir, schema) = default_schema("spellings");
    let action = |name: &str| {
        format!("<mission name=\"m\"><task name=\"t\"><action name=\"{name}\"/></task></mission>")
    };
    let mode = |mode: &str| {
        format!(
            "<mission name=\"m\"><task name=\"t\"><action name=\"LAND\"/></task><event_handling>\
             <event name=\"e\"><condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" \
             comparison=\"less than\" value=\"5\"/><termination mode=\"{mode}\"/></event>\
             </event_handling></mission>"
        )
    };
    let comparison = |c: &str| {
        format!(
            "<mission name=\"m\"><task name=\"t\"><condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" \
             comparison=\"{c}\" value=\"5\"/><action name=\"LAND\"/></task></mission>"
        )
    };
    let repeat = |times: &str| {
        format!(
            "<mission name=\"m\"><task name=\"t\"><repeat times=\"{times}\"/><action name=\"LAND\"/>\
             </task></mission>"
        )
    };
    let named = |name: &str| {
        format!(
            "<mission name=\"{name}\"><task name=\"t\"><action name=\"LAND\"/></task></mission>"
        )
    };
    // (mission, whether the checker accepts it): asserted against the checker first.
    let cases: Vec<(String, bool)> = vec![
        (action("TAKE_OFF"), true),
        (action("take_off"), true),
        (action("  Take Off "), true),
        (action("take__ off"), true),
        (action("_TAKE_OFF_"), true),
        (action("TA\u{212A}E_OFF"), true), // the Kelvin sign lowers to `k`
        (action("TAKE&#xA0;OFF"), true),   // a no-break space is white space to the checker
        (action("TAKE&#9;OFF"), true),
        (action("FLIP_FRONT"), true),
        (action("flip front"), true),
        (action("Flip_Front_"), true),
        (action("TAKEOFF"), false),
        (action("TAKE-OFF"), false),
        (action("TAKE_OFF_"), true),
        (action(""), false),
        (action("  "), false),
        (mode("abort_mission"), true),
        (mode("Abort Mission"), true),
        (mode("ABORT"), false),
        (comparison("Less_Than"), true),
        (comparison("less"), true),
        (comparison("LESS"), true),
        (comparison("lower than"), false),
        (comparison("less  than"), true),
        (repeat("3"), true),
        (repeat(" 003 "), true),
        (repeat("4294967295"), true),
        (repeat("4294967296"), false),
        (repeat("4294967294"), true),
        (repeat("4299999999"), false),
        (repeat("999999999"), true),
        (repeat("1000000000"), true),
        (repeat("00004294967295"), true),
        (repeat("42949672950"), false),
        (repeat("0"), false),
        (repeat("+3"), false),
        (repeat("3.0"), false),
        (repeat("&#xA0;3"), true),
        (named("&#xA0;"), false),
        (named(" x "), true),
    ];
    let mut variants = Vec::new();
    for (i, (mission, accepted)) in cases.iter().enumerate() {
        let errors = checker_errors(mission.as_bytes());
        assert_eq!(errors.is_empty(), *accepted, "{mission}: {errors:?}");
        variants.push((format!("spelling {i}"), mission.clone().into_bytes()));
    }
    let verdicts = verdicts_of(&schema, &dir, &variants);
    for ((mission, accepted), verdict) in cases.iter().zip(verdicts) {
        assert_eq!(verdict == Verdict::Valid, *accepted, "{mission}");
    }
}

#[test]
fn schema_hints_in_the_file_validate_and_tmlc_ignores_them() {
    // docs/schema.md: associate the schema in the editor, with `<?xml-model?>` or with
    // `xsi:noNamespaceSchemaLocation`; tmlc ignores all three.
    let body = "<task name=\"t\"><action name=\"LAND\"/></task></mission>";
    let model = format!(
        "<?xml version=\"1.0\"?>\n<?xml-model href=\"tml.xsd\" type=\"application/xml\" \
         schematypens=\"http://www.w3.org/2001/XMLSchema\"?>\n<mission name=\"m\">{body}"
    );
    let xsi = format!(
        "<mission name=\"m\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" \
         xsi:noNamespaceSchemaLocation=\"tml.xsd\">{body}"
    );
    assert_eq!(checker_errors(model.as_bytes()), []);
    assert_eq!(checker_errors(xsi.as_bytes()), []);
    if !xmllint("schema_hints_in_the_file_validate_and_tmlc_ignores_them") {
        return;
    }
    let (dir, schema) = default_schema("hints");
    let variants = vec![
        ("xml-model".to_string(), model.into_bytes()),
        ("xsi".to_string(), xsi.into_bytes()),
    ];
    assert_eq!(
        verdicts_of(&schema, &dir, &variants),
        [Verdict::Valid, Verdict::Valid]
    );
}

#[test]
fn the_element_table_mirrors_the_checker() {
    // Each attribute on each element, each required attribute left out, each element inside
    // each other: the checker's TML0105, TML0106 and TML0104 follow `check::schema::ELEMENTS`,
    // which the schema is generated from, and the schema agrees.
    let universe: Vec<&str> = {
        let mut all: Vec<&str> = ELEMENTS
            .iter()
            .flat_map(|e| e.attributes.iter().copied())
            .collect();
        all.push("bogus");
        all.sort_unstable();
        all.dedup();
        all
    };
    let mut variants = Vec::new();
    for spec in ELEMENTS {
        let (defaults, _) = host(spec.name);
        for attribute in &universe {
            if defaults.iter().any(|(a, _)| a == attribute) {
                assert!(spec.attributes.contains(attribute));
                continue;
            }
            let mut attrs = defaults.clone();
            attrs.push((attribute, "v"));
            let mission = place(spec.name, &attrs, "");
            let message = format!("`<{}>` has no attribute `{attribute}`", spec.name);
            let refused = has_message(&mission, &message);
            assert_eq!(
                refused,
                !spec.attributes.contains(attribute),
                "{}: {message}",
                spec.name
            );
            variants.push((format!("{} with {attribute}", spec.name), mission));
        }
        for required in spec.required {
            let attrs: Vec<(&str, &str)> = defaults
                .iter()
                .filter(|(a, _)| a != required)
                .copied()
                .collect();
            let mission = place(spec.name, &attrs, "");
            let message = format!("`<{}>` needs a `{required}` attribute", spec.name);
            assert!(has_message(&mission, &message), "{message}\n{mission}");
            variants.push((format!("{} without {required}", spec.name), mission));
        }
        for child in ELEMENTS {
            let (child_attrs, child_inner) = host(child.name);
            let element = element_text(child.name, &child_attrs, &child_inner);
            let mission = place(spec.name, &defaults, &element);
            let message = format!("`<{}>` cannot stand inside `<{}>`", child.name, spec.name);
            assert_eq!(
                has_message(&mission, &message),
                !spec.children.contains(&child.name),
                "{message}\n{mission}"
            );
            variants.push((format!("{} in {}", child.name, spec.name), mission));
        }
    }
    if !xmllint("the_element_table_mirrors_the_checker (schema part)") {
        return;
    }
    let (dir, schema) = default_schema("table");
    let variants: Vec<(String, Vec<u8>)> = variants
        .into_iter()
        .map(|(n, m)| (n, m.into_bytes()))
        .collect();
    println!("{}", agree(&schema, &dir, &variants));
}

#[test]
fn schema_command_writes_the_same_bytes_every_time() {
    let dir = Scratch::new("command");
    let a = write_schema(&dir, "a.xsd", None);
    let b = write_schema(&dir, "b.xsd", None);
    let a = std::fs::read_to_string(a).unwrap();
    assert_eq!(a, std::fs::read_to_string(b).unwrap());
    let o = tmlc(&["schema"]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(text(&o.stdout), a, "standard output and -o agree");
    let header: String = a.lines().take(8).collect::<Vec<_>>().join("\n");
    assert!(header.contains("aerostack-default"), "{header}");
    assert!(
        header.contains(&format!("tmlc schema` {}", env!("CARGO_PKG_VERSION"))),
        "{header}"
    );
    // Look-alikes are written as character references, never as themselves.
    assert!(!a.contains('\u{212A}'));
    // A broken profile: its diagnostics, exit 1, no schema written.
    let out = dir.join("never.xsd");
    let broken = root().join("missions/broken/profiles/TML0702_duplicate_action.toml");
    let o = tmlc(&[
        "schema",
        "--profile",
        &broken.display().to_string(),
        "-o",
        &out.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("TML0702"), "{}", text(&o.stderr));
    assert!(!out.exists());
    if !xmllint("schema_command_writes_the_same_bytes_every_time (well-formedness)") {
        return;
    }
    let o = Command::new("xmllint")
        .args(["--noout", "--schema", "a.xsd", "a.xsd"])
        .current_dir(&*dir)
        .output()
        .unwrap();
    // The schema is itself well-formed XML and compiles (it is no mission, so it fails to
    // validate against itself).
    let all = format!("{}{}", text(&o.stdout), text(&o.stderr));
    assert!(all.contains("a.xsd fails to validate"), "{all}");
    assert!(!all.contains("parser error"), "{all}");
}

#[test]
fn a_profile_with_another_action_gives_another_schema() {
    let dir = Scratch::new("profile");
    let o = tmlc(&["--print-profile"]);
    assert_eq!(o.status.code(), Some(0));
    let mut profile_text = text(&o.stdout);
    profile_text.push_str(
        r#"
[[action]]
name = "SPRAY_FIELD"
aliases = ["spray"]
behavior = "stabilize"
doc = "Spray the field below the vehicle."

[[action.argument]]
name = "litres"
type = "number"
min = 0.0
required = true
doc = "How much to spray."
"#,
    );
    let profile_path = dir.join("sprayer.toml");
    std::fs::write(&profile_path, &profile_text).unwrap();
    profile::load(&profile_text).unwrap_or_else(|d| panic!("the profile loads: {d:?}"));
    let sprayer = write_schema(&dir, "sprayer.xsd", Some(&profile_path));
    let default = write_schema(&dir, "tml.xsd", None);
    let schema_text = std::fs::read_to_string(&sprayer).unwrap();
    assert!(schema_text.contains(r#"<xs:enumeration value="SPRAY_FIELD">"#));
    assert!(schema_text.contains("Spray the field below the vehicle."));
    assert!(schema_text.contains(r#"<xs:enumeration value="litres">"#));
    let mission = dir.join("spray.xml");
    std::fs::write(
        &mission,
        r#"<mission name="Crop care">
  <task name="Take off"><action name="TAKE_OFF"/></task>
  <task name="Spray"><action name="SPRAY_FIELD"><argument name="litres" value="2"/></action></task>
  <task name="Land"><action name="LAND"/></task>
</mission>
"#,
    )
    .unwrap();
    let check = tmlc(&[
        &mission.display().to_string(),
        "--check",
        "--profile",
        &profile_path.display().to_string(),
    ]);
    assert_eq!(check.status.code(), Some(0), "{}", text(&check.stderr));
    if !xmllint("a_profile_with_another_action_gives_another_schema") {
        return;
    }
    let name = vec!["spray.xml".to_string()];
    assert_eq!(validate(&sprayer, &dir, &name), [Verdict::Valid]);
    assert_eq!(validate(&default, &dir, &name), [Verdict::Invalid]);
}

#[test]
fn a_profile_without_arguments_or_skills_refuses_them() {
    let dir = Scratch::new("bare");
    let profile_text = r#"
[profile]
name = "bare"
description = "Two actions and nothing else"

[[action]]
name = "TAKE_OFF"
behavior = "take_off"

[[action]]
name = "LAND"
behavior = "land"
"#;
    profile::load(profile_text).unwrap_or_else(|d| panic!("the profile loads: {d:?}"));
    let profile_path = dir.join("bare.toml");
    std::fs::write(&profile_path, profile_text).unwrap();
    let schema = write_schema(&dir, "bare.xsd", Some(&profile_path));
    if !xmllint("a_profile_without_arguments_or_skills_refuses_them") {
        return;
    }
    let missions = [
        (
            "plain",
            "<mission name=\"m\"><task name=\"t\"><action name=\"TAKE_OFF\"/></task></mission>",
            Verdict::Valid,
        ),
        (
            "skill",
            "<mission name=\"m\"><skill name=\"AVOID_OBSTACLES\"/><task name=\"t\"><action name=\"LAND\"/></task></mission>",
            Verdict::Invalid,
        ),
        (
            "argument",
            "<mission name=\"m\"><task name=\"t\"><action name=\"LAND\"><argument name=\"x\" value=\"1\"/></action></task></mission>",
            Verdict::Invalid,
        ),
    ];
    let mut names = Vec::new();
    for (name, text, _) in &missions {
        let file = format!("{name}.xml");
        std::fs::write(dir.join(&file), text).unwrap();
        names.push(file);
    }
    let verdicts = validate(&schema, &dir, &names);
    for ((name, _, expected), verdict) in missions.iter().zip(verdicts) {
        assert_eq!(verdict, *expected, "{name}");
    }
}

// ---- The differential check --------------------------------------------------------------------

/// Writes the variants, checks each with the checker and the schema, and asserts that
/// (a) whatever the checker accepts without an error validates, and (b) whatever draws an
/// error of `ENFORCED` or `XML_LEVEL` does not. Returns a one-line summary.
fn agree(schema: &Path, dir: &Path, variants: &[(String, Vec<u8>)]) -> String {
    let verdicts = verdicts_of(schema, dir, variants);
    let mut failures = Vec::new();
    let (mut accepted, mut refused_enforced, mut refused_other, mut also_refused) = (0, 0, 0, 0);
    for ((name, bytes), verdict) in variants.iter().zip(&verdicts) {
        let errors = checker_errors(bytes);
        // TML0105 and TML0012 are enforced but for namespace declarations and `xsi:`.
        let namespaces = bytes.windows(5).any(|w| w == b"xmlns" || w == b"xsi:");
        let enforced: Vec<&Code> = errors
            .iter()
            .filter(|c| {
                ENFORCED.contains(c)
                    || XML_LEVEL.contains(c)
                    || (!namespaces && [codes::UNKNOWN_ATTRIBUTE, codes::TOO_MANY].contains(c))
            })
            .collect();
        if errors.is_empty() {
            accepted += 1;
            if *verdict != Verdict::Valid {
                failures.push(format!(
                    "{name}: the checker accepts it, the schema says {verdict:?}\n{}",
                    String::from_utf8_lossy(bytes)
                ));
            }
        } else if !enforced.is_empty() {
            refused_enforced += 1;
            if *verdict == Verdict::Valid {
                failures.push(format!(
                    "{name}: the checker reports {enforced:?}, yet it validates\n{}",
                    String::from_utf8_lossy(bytes)
                ));
            }
        } else {
            refused_other += 1;
            if *verdict != Verdict::Valid {
                also_refused += 1;
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} disagreements, the first ones:\n{}",
        failures.len(),
        failures
            .iter()
            .take(8)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n\n")
    );
    format!(
        "{} variants: {accepted} accepted by both; {refused_enforced} with an enforced error, \
         all refused; {refused_other} with other errors only, {also_refused} of them refused too",
        variants.len()
    )
}

fn verdicts_of(schema: &Path, dir: &Path, variants: &[(String, Vec<u8>)]) -> Vec<Verdict> {
    let cases = dir.join("cases");
    let _ = std::fs::remove_dir_all(&cases);
    std::fs::create_dir_all(&cases).unwrap();
    let mut names = Vec::with_capacity(variants.len());
    for (i, (_, bytes)) in variants.iter().enumerate() {
        let name = format!("v{i:05}.xml");
        std::fs::write(cases.join(&name), bytes).unwrap();
        names.push(name);
    }
    validate(schema, &cases, &names)
}

fn name_of(path: &Path) -> String {
    path.file_name().unwrap().to_string_lossy().into_owned()
}

/// Every single mutation of the mission: each element deleted, doubled, moved first or last
/// among its siblings, renamed to each other element, given an unknown attribute, text, or a
/// first or last child of each kind; each attribute removed, emptied, padded, respelt in other
/// case and `_`, or made unknown.
fn mutations(name: &str, source: &str) -> Vec<(String, Vec<u8>)> {
    let (doc, _) = syntax::parse(source, &InputLimits::default());
    let mut out: Vec<(String, Vec<u8>)> = Vec::new();
    let mut push =
        |what: String, text: String| out.push((format!("{name}: {what}"), text.into_bytes()));
    let splice = |edits: &[(usize, usize, &str)]| -> String {
        // Edits in any order, not overlapping.
        let mut edits = edits.to_vec();
        edits.sort_by_key(|e| std::cmp::Reverse(e.0));
        let mut text = source.to_string();
        for (start, end, replacement) in edits {
            text.replace_range(start..end, replacement);
        }
        text
    };
    let names: Vec<&str> = ELEMENTS.iter().map(|e| e.name).collect();
    let probes: Vec<String> = names
        .iter()
        .map(|n| {
            let (attrs, inner) = host(n);
            element_text(n, &attrs, &inner)
        })
        .collect();
    for (i, element) in doc.elements.iter().enumerate() {
        let id = syntax::ElementId(i as u32);
        let (start, end) = (element.span.start as usize, element.span.end as usize);
        let own = &source[start..end];
        let label = format!("<{}> at {start}", element.name);
        if let Some(parent) = element.parent() {
            push(format!("{label} deleted"), splice(&[(start, end, "")]));
            push(format!("{label} doubled"), splice(&[(end, end, own)]));
            let siblings: Vec<syntax::ElementId> = doc.children(parent).collect();
            let first = doc.element(siblings[0]).span.start as usize;
            let last = doc.element(*siblings.last().unwrap()).span.end as usize;
            if first != start {
                push(
                    format!("{label} moved first"),
                    splice(&[(start, end, ""), (first, first, own)]),
                );
            }
            if last != end {
                push(
                    format!("{label} moved last"),
                    splice(&[(start, end, ""), (last, last, own)]),
                );
            }
        }
        // Renamed: the start tag's name and, when there is one, the end tag's.
        let name_span = (
            element.name_span.start as usize,
            element.name_span.end as usize,
        );
        for other in &names {
            if *other == element.name {
                continue;
            }
            let mut edits = vec![(name_span.0, name_span.1, *other)];
            if !element.self_closing {
                let close = end - element.name.len() - 1;
                edits.push((close, end - 1, *other));
            }
            push(format!("{label} renamed {other}"), splice(&edits));
        }
        let tag_end = element.start_tag.end as usize - if element.self_closing { 2 } else { 1 };
        push(
            format!("{label} with an unknown attribute"),
            splice(&[(tag_end, tag_end, " bogus=\"1\"")]),
        );
        let inside = element.start_tag.end as usize;
        if !element.self_closing && doc.children(id).next().is_some() {
            // Each element's probe as the first and as the last child.
            let before_end = end - element.name.len() - 3;
            for probe in &probes {
                push(
                    format!("{label} with {probe} first"),
                    splice(&[(inside, inside, probe)]),
                );
                push(
                    format!("{label} with {probe} last"),
                    splice(&[(before_end, before_end, probe)]),
                );
            }
        }
        if !element.self_closing {
            push(
                format!("{label} with text"),
                splice(&[(inside, inside, "some text")]),
            );
            push(
                format!("{label} with white space"),
                splice(&[(inside, inside, " \n\t ")]),
            );
        }
        for attribute in doc.attributes(id) {
            let (vs, ve) = (
                attribute.value_span.start as usize,
                attribute.value_span.end as usize,
            );
            let raw = &source[vs..ve];
            let what = format!("{label} {}", attribute.name);
            let before = source[..attribute.name_span.start as usize]
                .trim_end()
                .len();
            push(format!("{what} removed"), splice(&[(before, ve + 1, "")]));
            push(format!("{what} emptied"), splice(&[(vs, ve, "")]));
            push(format!("{what} blank"), splice(&[(vs, ve, " \t")]));
            push(
                format!("{what} padded"),
                splice(&[(vs, ve, &format!("  {raw} "))]),
            );
            push(
                format!("{what} with a suffix"),
                splice(&[(vs, ve, &format!("{raw}x"))]),
            );
            if !raw.contains('&') {
                let respelt: String = raw
                    .chars()
                    .map(|c| match c {
                        '_' => ' ',
                        ' ' => '_',
                        c if c.is_ascii_uppercase() => c.to_ascii_lowercase(),
                        c if c.is_ascii_lowercase() => c.to_ascii_uppercase(),
                        c => c,
                    })
                    .collect();
                if respelt != raw {
                    push(format!("{what} respelt"), splice(&[(vs, ve, &respelt)]));
                }
            }
        }
    }
    out
}

/// A mission with the D0 forms, other spellings, every mode and every form of condition.
const FORMS: &str = r#"<mission name="Forms">
  <behavior name="avoidingObstacles"/>
  <skill name="recognize_aruco_markers"/>
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Remember">
    <action name="REMEMBER_POINT">
      <argument name="point_name" value="home"/>
    </action>
  </task>
  <task name="Laps">
    <repeat times="2"/>
    <condition parameter="percentageBatteryCharge" comparison="greater than" value="30"/>
    <condition label="home" comparison="known" value="yes"/>
    <task name="Hover">
      <action name="HOVER">
        <argument name="time" value="1"/>
      </action>
    </task>
    <task name="Flip">
      <action name="FLIP_FRONT"/>
    </task>
    <task name="Turn">
      <action name="rotate yaw"/>
      <argument name="angle" value="90"/>
    </task>
  </task>
  <task name="Back">
    <action name="GO_TO_POINT">
      <argument name="coordinates" label="home"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less" value="15"/>
      <action name="LAND"/>
      <ending step="ABORT_MISSION"/>
    </event>
    <event name="Marker">
      <condition currentTask="Laps/Hover"/>
      <condition parameter="ArucoVisualMarker" comparison="equal" value="3"/>
      <termination mode="jump_to_task" task="Land"/>
    </event>
    <event name="Failure">
      <condition current_task="Back"/>
      <condition parameter="ACTION_FAILURE" comparison="not equal to" value="timeout"/>
      <termination mode="NEXT_TASK"/>
    </event>
    <event name="Outcome">
      <condition parameter="action confirmation" comparison="equal" value="failure"/>
      <condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="includes" value="4"/>
      <termination mode="REPEAT_TASK"/>
    </event>
    <event name="Others">
      <condition parameter="observed_color" comparison="equal" value="red"/>
      <condition parameter="Item A found" comparison="equal" value="yes"/>
      <termination mode="CONTINUE"/>
    </event>
    <event name="More">
      <condition parameter="visualMarker" comparison="greater than or equal to" value="2"/>
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than or equal to" value="5"/>
      <termination mode="ABORT_TASK"/>
    </event>
    <event name="Last">
      <condition parameter="CURRENT_TASK" comparison="equal" value="Land"/>
      <termination mode="END_MISSION"/>
    </event>
  </event_handling>
</mission>
"#;

// ---- Element table probes ----------------------------------------------------------------------

/// The attributes an element carries in its probe, and its inner content.
fn host(name: &str) -> (Vec<(&'static str, &'static str)>, String) {
    match name {
        "mission" => (vec![("name", "m")], TASKS.to_string()),
        "task" => (vec![("name", "t")], "<action name=\"LAND\"/>".to_string()),
        "skill" | "behavior" => (vec![("name", "AVOID_OBSTACLES")], String::new()),
        "repeat" => (vec![("times", "2")], String::new()),
        "condition" => (
            vec![
                ("parameter", "BATTERY_CHARGE_PERCENTAGE"),
                ("comparison", "less than"),
                ("value", "10"),
            ],
            String::new(),
        ),
        "action" => (vec![("name", "LAND")], String::new()),
        "argument" => (vec![("name", "duration"), ("value", "1")], String::new()),
        "event_handling" => (vec![], EVENT.to_string()),
        "event" => (
            vec![("name", "e")],
            "<condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" comparison=\"less than\" \
             value=\"10\"/><termination mode=\"CONTINUE\"/>"
                .to_string(),
        ),
        "termination" => (vec![("mode", "CONTINUE")], String::new()),
        "ending" => (vec![("step", "CONTINUE")], String::new()),
        other => panic!("no probe for <{other}>"),
    }
}

const TASKS: &str = "<task name=\"Take off\"><action name=\"TAKE_OFF\"/></task>\
                     <task name=\"Land\"><action name=\"LAND\"/></task>";
const EVENT: &str = "<event name=\"e\"><condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" \
                     comparison=\"less than\" value=\"10\"/><termination mode=\"CONTINUE\"/></event>";

fn element_text(name: &str, attrs: &[(&str, &str)], inner: &str) -> String {
    let attrs: String = attrs.iter().map(|(a, v)| format!(" {a}=\"{v}\"")).collect();
    if inner.is_empty() {
        format!("<{name}{attrs}/>")
    } else {
        format!("<{name}{attrs}>{inner}</{name}>")
    }
}

/// A mission in which `<name attrs>` stands where it belongs, holding its probe's content and
/// `extra`.
fn place(name: &str, attrs: &[(&str, &str)], extra: &str) -> String {
    let (_, inner) = host(name);
    let element = element_text(name, attrs, &format!("{inner}{extra}"));
    let wrap_event = |e: &str| format!("<event_handling>{e}</event_handling>");
    let event_with = |inside: &str| {
        format!(
            "<event name=\"e\"><condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" \
             comparison=\"less than\" value=\"10\"/>{inside}</event>"
        )
    };
    let body = match name {
        "mission" => return element,
        "task" => format!("{TASKS}{element}"),
        "skill" | "behavior" => format!("{element}{TASKS}"),
        "repeat" | "condition" => {
            format!("{TASKS}<task name=\"r\">{element}<action name=\"LAND\"/></task>")
        }
        "action" => format!("{TASKS}<task name=\"a\">{element}</task>"),
        "argument" => {
            format!("{TASKS}<task name=\"w\"><action name=\"WAIT\">{element}</action></task>")
        }
        "event_handling" => format!("{TASKS}{element}"),
        "event" => format!("{TASKS}{}", wrap_event(&element)),
        "termination" | "ending" => format!("{TASKS}{}", wrap_event(&event_with(&element))),
        other => panic!("no place for <{other}>"),
    };
    format!("<mission name=\"m\">{body}</mission>")
}

fn has_message(mission: &str, message: &str) -> bool {
    let checked = check::check_bytes(
        mission.as_bytes(),
        &Profile::builtin(),
        &InputLimits::default(),
    );
    checked.diagnostics.iter().any(|d| d.message == message)
}

#[test]
fn the_partly_enforced_codes_are_neither_enforced_nor_xml() {
    for (code, forms) in PARTLY_ENFORCED {
        assert!(
            !ENFORCED.contains(code) && !XML_LEVEL.contains(code),
            "{code}"
        );
        assert!(!forms.is_empty());
    }
    for code in ENFORCED.iter().chain(XML_LEVEL) {
        assert!(
            tml_compiler::codes::ALL
                .iter()
                .any(|info| info.code == *code),
            "{code}"
        );
    }
}

#[test]
fn docs_list_the_codes_the_schema_refuses() {
    let doc = std::fs::read_to_string(root().join("docs/schema.md")).unwrap();
    // The codes of the table whose header starts with `heading`.
    let table = |heading: &str| -> std::collections::BTreeSet<u16> {
        let start = doc
            .find(&format!("| {heading} |"))
            .unwrap_or_else(|| panic!("docs/schema.md has the table `{heading}`"));
        let rows = doc[start..].split("\n\n").next().unwrap();
        rows.match_indices("TML")
            .filter_map(|(i, _)| rows.get(i + 3..i + 7)?.parse().ok())
            .collect()
    };
    let numbers = |codes: &mut dyn Iterator<Item = Code>| -> std::collections::BTreeSet<u16> {
        codes.map(|c| c.0).collect()
    };
    assert_eq!(
        table("Refused by the schema"),
        numbers(&mut ENFORCED.iter().chain(XML_LEVEL).copied())
    );
    assert_eq!(
        table("Refused in some forms only"),
        numbers(&mut PARTLY_ENFORCED.iter().map(|(c, _)| *c))
    );
}
