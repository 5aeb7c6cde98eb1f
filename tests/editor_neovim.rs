//! `tmlc lsp` in a real editor: a headless Neovim (0.7 or later) with the setup of
//! `tests/neovim/tml.lua` (the one `docs/editors.md` gives) opens broken missions, gets the
//! server's diagnostics on the lines and columns `tmlc --check --error-format json` reports,
//! applies the preferred quick fix of each (asked for with `textDocument/codeAction`), writes the
//! file, and `tmlc --check` finds it clean and equal to what tmlc's own suggestions give. Also: a
//! `tml.toml` two folders up picks the profile; positions after non-ASCII and astral characters
//! are UTF-16; the temporary folder's name has a space and an `é` (URIs); a non-mission XML file
//! is left alone; outline, hover, completion, definition and references answer; a task renamed
//! with `vim.lsp.buf.rename` is renamed with every reference to it, and the written file checks
//! clean; one server per project, and each exits with 0 after shutdown.
//!
//! `tests/neovim/e2e.lua` drives Neovim and records what it sees; every judgement is made here.
//! Every wait is bounded, so a broken server fails the test instead of hanging it. Without
//! `nvim` the test is skipped with a notice, unless `CI` is set: then it fails.

mod support;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A mission to open: where it comes from, where it goes in the temporary project, the codes
/// whose preferred quick fix is applied in turn, and the profile `tml.toml` names for it.
struct Case {
    source: &'static str,
    dest: &'static str,
    fixes: &'static [&'static str],
    profile: Option<&'static str>,
    features: Features,
    /// A task renamed once the fixes are made: its name, and the new one.
    rename: Option<(&'static str, &'static str)>,
}

/// Requests made on the file once it is fixed.
#[derive(Clone, Copy, PartialEq)]
enum Features {
    None,
    /// Outline, hover on the first action's name, completion in the last action's name.
    Ide,
    /// Go to definition from the last `label="start"` (a read) to the first (its MEMORIZE_POINT).
    Definition,
    /// The references of the task `Explore building`, from its name.
    References,
}

const CASES: &[Case] = &[
    // An argument moved into its action: a two-edit fix over two lines.
    Case {
        source: "missions/broken/TML0113_argument_after_action.xml",
        dest: "TML0113_argument_after_action.xml",
        fixes: &["TML0113"],
        profile: None,
        features: Features::None,
        rename: None,
    },
    // A D0 action rewritten to an action with an argument.
    Case {
        source: "missions/broken/TML0206_flip_front.xml",
        dest: "TML0206_flip_front.xml",
        fixes: &["TML0206"],
        profile: None,
        features: Features::None,
        rename: None,
    },
    // `label="90"` reads as a value: the edit is on the attribute name, not the diagnostic's span.
    Case {
        source: "missions/broken/TML0600_label_reads_as_value.xml",
        dest: "TML0600_label_reads_as_value.xml",
        fixes: &["TML0600"],
        profile: None,
        features: Features::None,
        rename: None,
    },
    // A case fix; then outline, hover and completion on the fixed file.
    Case {
        source: "missions/broken/TML0205_action_case.xml",
        dest: "TML0205_action_case.xml",
        fixes: &["TML0205"],
        profile: None,
        features: Features::Ide,
        rename: None,
    },
    // Two fixes in turn, after text outside ASCII and outside the BMP.
    Case {
        source: "tests/neovim/fixtures/non_ascii.xml",
        dest: "non_ascii.xml",
        fixes: &["TML0205", "TML0600"],
        profile: None,
        features: Features::None,
        rename: None,
    },
    // A clean mission: nothing to fix; a memory label's definition.
    Case {
        source: "missions/feasibility_in_flight.xml",
        dest: "feasibility_in_flight.xml",
        fixes: &[],
        profile: None,
        features: Features::Definition,
        rename: None,
    },
    // A clean mission: the references of a task, then the task renamed where it is declared.
    Case {
        source: "missions/imav2016.xml",
        dest: "imav2016.xml",
        fixes: &[],
        profile: None,
        features: Features::References,
        rename: Some(("Explore building", "Search the building")),
    },
    // tml.toml two folders up names the profile, in which TOUCH_DOWN is the D0 form of LAND.
    Case {
        source: "tests/neovim/fixtures/profiled/missions/short_hop.xml",
        dest: "profiled/missions/short_hop.xml",
        fixes: &["TML0206"],
        profile: Some("profiled/profiles/hopper.toml"),
        features: Features::None,
        rename: None,
    },
];

const PROJECT_FILES: &[(&str, &str)] = &[
    (
        "tests/neovim/fixtures/profiled/tml.toml",
        "profiled/tml.toml",
    ),
    (
        "tests/neovim/fixtures/profiled/profiles/hopper.toml",
        "profiled/profiles/hopper.toml",
    ),
];

const NOT_MISSIONS: &[(&str, &str)] = &[(
    "tests/neovim/fixtures/not_a_mission.xml",
    "not_a_mission.xml",
)];

/// Every wait inside Neovim is bounded by this; the whole run by `RUN_TIMEOUT`.
const WAIT_MS: u64 = 20_000;
const RUN_TIMEOUT: Duration = Duration::from_secs(90);

/// A diagnostic as Neovim holds it: 0-based lines, byte columns.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct Seen {
    lnum: u64,
    col: u64,
    end_lnum: u64,
    end_col: u64,
    code: String,
    severity: u64,
}

fn tmlc() -> &'static str {
    env!("CARGO_BIN_EXE_tmlc")
}

/// `nvim --version`'s first line, or None when there is no usable Neovim.
fn neovim() -> Option<String> {
    let output = Command::new("nvim").arg("--version").output().ok()?;
    if !output.status.success() {
        return None;
    }
    let first = support::text(&output.stdout).lines().next()?.to_string();
    let version = first.strip_prefix("NVIM v")?;
    let mut parts = version
        .split(['.', '-'])
        .map(|p| p.parse::<u32>().unwrap_or(0));
    let (major, minor) = (parts.next()?, parts.next()?);
    ((major, minor) >= (0, 7)).then_some(first)
}

/// The diagnostics `tmlc --check --error-format json` reports, in Neovim's terms, and the JSON.
fn cli_diagnostics(file: &Path, profile: Option<&Path>) -> (Vec<Seen>, Vec<Value>) {
    let text = std::fs::read_to_string(file).unwrap();
    let mut args = vec![
        file.to_str().unwrap().to_string(),
        "--check".into(),
        "--error-format".into(),
        "json".into(),
    ];
    if let Some(p) = profile {
        args.extend(["--profile".into(), p.to_str().unwrap().to_string()]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let output = support::run(tmlc(), &args, None);
    let json: Vec<Value> = support::text(&output.stderr)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    let seen = json
        .iter()
        .map(|d| {
            let p = &d["primary"];
            let (lnum, col) = line_and_byte_column(&text, p["byte_start"].as_u64().unwrap());
            let (end_lnum, end_col) = line_and_byte_column(&text, p["byte_end"].as_u64().unwrap());
            assert_eq!(lnum + 1, p["line"].as_u64().unwrap(), "{d}");
            Seen {
                lnum,
                col,
                end_lnum,
                end_col,
                code: d["code"].as_str().unwrap().to_string(),
                severity: match d["severity"].as_str().unwrap() {
                    "error" => 1,
                    "warning" => 2,
                    _ => 3,
                },
            }
        })
        .collect();
    (sorted(seen), json)
}

fn line_and_byte_column(text: &str, byte: u64) -> (u64, u64) {
    let before = &text[..byte as usize];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (
        before.matches('\n').count() as u64,
        (byte as usize - line_start) as u64,
    )
}

fn sorted(mut v: Vec<Seen>) -> Vec<Seen> {
    v.sort();
    v
}

/// The text after applying the machine-applicable suggestion of the first `code` diagnostic.
fn apply_cli_fix(text: &str, json: &[Value], code: &str) -> String {
    let diagnostic = json
        .iter()
        .find(|d| d["code"] == code)
        .unwrap_or_else(|| panic!("tmlc reports no {code}"));
    let suggestion = diagnostic["suggestions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["applicability"] == "machine-applicable")
        .unwrap_or_else(|| panic!("{code} has no machine-applicable suggestion: {diagnostic}"));
    let mut edits: Vec<&Value> = suggestion["edits"].as_array().unwrap().iter().collect();
    edits.sort_by_key(|e| std::cmp::Reverse(e["byte_start"].as_u64().unwrap()));
    let mut out = text.to_string();
    for e in edits {
        let (start, end) = (
            e["byte_start"].as_u64().unwrap() as usize,
            e["byte_end"].as_u64().unwrap() as usize,
        );
        out.replace_range(start..end, e["replacement"].as_str().unwrap());
    }
    out
}

/// Neovim's diagnostics of one recorded step.
fn seen_in(step: &Value) -> Vec<Seen> {
    let list = step["vim"].as_array().cloned().unwrap_or_default();
    sorted(
        list.iter()
            .map(|d| Seen {
                lnum: d["lnum"].as_u64().unwrap(),
                col: d["col"].as_u64().unwrap(),
                end_lnum: d["end_lnum"].as_u64().unwrap(),
                end_col: d["end_col"].as_u64().unwrap(),
                code: d["code"].as_str().unwrap_or("<no code>").to_string(),
                severity: d["severity"].as_u64().unwrap(),
            })
            .collect(),
    )
}

/// An array, also when Neovim's JSON encoder wrote an empty Lua table as `{}`.
fn list(v: &Value) -> Vec<Value> {
    v.as_array().cloned().unwrap_or_default()
}

/// What a well-behaved server must have sent with every diagnostic.
fn check_lsp_fields(step: &Value, what: &str, problems: &mut Vec<String>) {
    for d in list(&step["lsp"]) {
        let code = d["code"].as_str().unwrap_or("");
        if d["source"] != "tmlc" {
            problems.push(format!(
                "{what}: {code} has source {}, not \"tmlc\"",
                d["source"]
            ));
        }
        if !d["codeDescription"]["href"].is_string() {
            problems.push(format!("{what}: {code} has no codeDescription.href: {d}"));
        }
        if !d["severity"].is_u64() {
            problems.push(format!("{what}: {code} has no severity: {d}"));
        }
    }
}

fn copy(from: &str, to: &Path) {
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::copy(support::root().join(from), to).unwrap_or_else(|e| panic!("copying {from}: {e}"));
}

#[test]
fn neovim_shows_diagnostics_and_applies_quick_fixes() {
    let Some(version) = neovim() else {
        support::skip("editor_neovim skipped: no Neovim 0.7 or later (`nvim`) on PATH");
        return;
    };
    // A space and a non-ASCII letter in the path: URIs must be percent-encoded and decoded.
    let dir = support::temp_dir("tml nvim é", "editor_neovim");
    for (from, to) in PROJECT_FILES {
        copy(from, &dir.join(to));
    }
    for case in CASES {
        copy(case.source, &dir.join(case.dest));
    }
    for (from, to) in NOT_MISSIONS {
        copy(from, &dir.join(to));
    }

    // What tmlc says at every step: before any fix and after each, by the CLI's own suggestions.
    let mut expected: Vec<(Vec<Vec<Seen>>, String)> = Vec::new();
    for case in CASES {
        let path = dir.join(case.dest);
        let profile = case.profile.map(|p| dir.join(p));
        let scratch = dir.join("scratch.xml");
        let mut text = std::fs::read_to_string(&path).unwrap();
        let mut steps = Vec::new();
        for (i, code) in case.fixes.iter().enumerate() {
            std::fs::write(&scratch, &text).unwrap();
            let (seen, json) = cli_diagnostics(&scratch, profile.as_deref());
            assert!(
                seen.iter().any(|s| s.code == *code),
                "{}: step {i}: tmlc reports no {code}: {seen:?}",
                case.source
            );
            steps.push(seen);
            text = apply_cli_fix(&text, &json, code);
        }
        std::fs::write(&scratch, &text).unwrap();
        let (seen, _) = cli_diagnostics(&scratch, profile.as_deref());
        assert!(
            seen.is_empty(),
            "{}: the CLI's own fixes leave {seen:?}",
            case.source
        );
        steps.push(seen);
        expected.push((steps, text));
        std::fs::remove_file(&scratch).unwrap();
    }

    let result_path = dir.join("result.json");
    let spec = serde_json::json!({
        "setup": support::root().join("tests/neovim/tml.lua"),
        "cmd": [tmlc(), "lsp"],
        "result": result_path,
        "timeout_ms": WAIT_MS,
        "quiet_ms": 100,
        "cases": CASES.iter().zip(&expected).map(|(c, (_, text))| serde_json::json!({
            "file": dir.join(c.dest), "fixes": c.fixes, "requests": requests(c.features, text),
            "rename": c.rename.map(|(old, new)| serde_json::json!({
                "position": position(text, &format!("<task name=\"{old}\""), 0, 12),
                "new_name": new,
            })),
        })).collect::<Vec<_>>(),
        "not_missions": NOT_MISSIONS.iter().map(|(_, to)| dir.join(to)).collect::<Vec<_>>(),
    });
    let spec_path = dir.join("spec.json");
    std::fs::write(&spec_path, spec.to_string()).unwrap();

    let started = Instant::now();
    let (status, stderr) = run_neovim(&dir, &spec_path);
    let elapsed = started.elapsed();
    let lsp_log = std::fs::read_to_string(dir.join("xdg/cache/nvim/lsp.log")).unwrap_or_default();
    let result: Value = std::fs::read_to_string(&result_path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_else(|| {
            panic!(
                "Neovim wrote no result ({status}) in {elapsed:?}\nstderr: {stderr}\nlsp.log:\n{lsp_log}"
            )
        });
    let context = format!(
        "Neovim {version}, {elapsed:?}, files in {}\nlog:\n{}\nstderr: {stderr}\nlsp.log:\n{lsp_log}",
        dir.display(),
        list(&result["log"])
            .iter()
            .map(|l| l.as_str().unwrap_or(""))
            .collect::<Vec<_>>()
            .join("\n")
    );
    if let Some(error) = result["error"].as_str() {
        panic!("the Neovim run stopped: {error}\n{context}");
    }

    let mut problems = Vec::new();
    let cases = list(&result["cases"]);
    assert_eq!(cases.len(), CASES.len(), "{context}");
    for ((case, record), (steps, fixed_text)) in CASES.iter().zip(&cases).zip(&expected) {
        let name = case.dest;
        if record["attached"] != true {
            problems.push(format!(
                "{name}: the client did not attach (filetype {})",
                record["filetype"]
            ));
            continue;
        }
        // UTF-16 unless the client offers UTF-8 (Neovim 0.11 does).
        if record["offset_encoding"] != "utf-16" && record["offset_encoding"] != "utf-8" {
            problems.push(format!(
                "{name}: offset encoding {}",
                record["offset_encoding"]
            ));
        }
        // Before any fix, then after each fix.
        let fixes = list(&record["fixes"]);
        let mut recorded: Vec<Value> =
            vec![list(&record["steps"]).first().cloned().unwrap_or_default()];
        for (i, code) in case.fixes.iter().enumerate() {
            let Some(fix) = fixes.get(i) else {
                problems.push(format!("{name}: fix {code} was not attempted"));
                break;
            };
            let actions = list(&fix["actions"]);
            if fix["missing"] == true {
                problems.push(format!("{name}: no {code} diagnostic to fix"));
                break;
            }
            if !fix["error"].is_null() {
                problems.push(format!(
                    "{name}: codeAction for {code} failed: {}",
                    fix["error"]
                ));
            }
            let preferred: Vec<&Value> = actions
                .iter()
                .filter(|a| a["isPreferred"] == true)
                .collect();
            if preferred.is_empty() || fix["applied"].is_null() {
                problems.push(format!(
                    "{name}: no preferred quick fix with an edit for {code}: {actions:?}"
                ));
                break;
            }
            for a in &preferred {
                if a["kind"] != "quickfix" {
                    problems.push(format!(
                        "{name}: preferred action of kind {}: {a}",
                        a["kind"]
                    ));
                }
                let uris = list(&a["changes"]);
                let file = dir.join(case.dest);
                if uris.len() != 1 || Path::new(uris[0]["fname"].as_str().unwrap_or("")) != file {
                    problems.push(format!(
                        "{name}: edit.changes not keyed by the document's URI: {a}"
                    ));
                }
            }
            recorded.push(fix["after"].clone());
        }
        for (i, (step, want)) in recorded.iter().zip(steps).enumerate() {
            let what = format!("{name} step {i}");
            let got = seen_in(step);
            if &got != want {
                problems.push(format!(
                    "{what}: Neovim shows\n  {got:?}\ntmlc reports\n  {want:?}"
                ));
            }
            if step["version_published"].is_null() {
                problems.push(format!("{what}: publishDiagnostics without a version"));
            } else if step["version_published"] != step["version_sent"] {
                problems.push(format!(
                    "{what}: published version {} for document version {}",
                    step["version_published"], step["version_sent"]
                ));
            }
            check_lsp_fields(step, &what, &mut problems);
        }
        if record["written"] != true {
            problems.push(format!("{name}: not written"));
            continue;
        }
        let path = dir.join(case.dest);
        let written = std::fs::read_to_string(&path).unwrap();
        // Renamed: the name and each reference, the only places the name is written.
        let want = match case.rename {
            Some((old, new)) => {
                assert!(
                    fixed_text.matches(old).count() >= 2,
                    "{name}: `{old}` is referred to"
                );
                renamed(&record["rename"], name, &mut problems);
                fixed_text.replace(old, new)
            }
            None => fixed_text.clone(),
        };
        if written != want {
            problems.push(format!(
                "{name}: the written file differs from tmlc's own fixes and the rename:\n--- written\n{written}\n--- expected\n{want}"
            ));
        }
        let mut args = vec![path.to_str().unwrap().to_string(), "--check".into()];
        if let Some(p) = case.profile {
            args.extend([
                "--profile".into(),
                dir.join(p).to_str().unwrap().to_string(),
            ]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let output = support::run(tmlc(), &args, None);
        let stderr = support::text(&output.stderr);
        if output.status.code() != Some(0) || case.fixes.iter().any(|c| stderr.contains(c)) {
            problems.push(format!(
                "{name}: after the fixes `tmlc --check` says ({}):\n{stderr}",
                output.status
            ));
        }
        features(
            case,
            fixed_text,
            &dir.join(case.dest),
            &record["requests"],
            &mut problems,
        );
    }
    for record in list(&result["not_missions"]) {
        if record["attached"] != false {
            problems.push(format!(
                "{}: a non-mission XML file was attached",
                record["file"]
            ));
        }
    }
    for exit in list(&result["exits"]) {
        if exit["code"] != 0 || exit["signal"] != 0 {
            problems.push(format!(
                "the server ended with {exit} after shutdown and exit"
            ));
        }
    }
    if result["clients"] != 2 {
        problems.push(format!(
            "{} servers, not 2 (one per project)",
            result["clients"]
        ));
    }
    assert!(problems.is_empty(), "{}\n\n{context}", problems.join("\n"));
    println!(
        "editor_neovim: {} missions, {} quick fixes, {} renames, in {elapsed:?} ({version})",
        CASES.len(),
        CASES.iter().map(|c| c.fixes.len()).sum::<usize>(),
        CASES.iter().filter(|c| c.rename.is_some()).count()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Judges a rename's record: no error, and the diagnostics of the renamed buffer (of its
/// version) are none, as before the rename.
fn renamed(record: &Value, name: &str, problems: &mut Vec<String>) {
    if !record["error"].is_null() {
        problems.push(format!("{name}: rename: {}", record["error"]));
        return;
    }
    let step = &record["after"];
    let seen = seen_in(step);
    if !seen.is_empty() {
        problems.push(format!("{name}: after the rename Neovim shows {seen:?}"));
    }
    if step["version_published"] != step["version_sent"] || step["version_sent"].is_null() {
        problems.push(format!(
            "{name}: after the rename, published version {} for document version {}",
            step["version_published"], step["version_sent"]
        ));
    }
    if record["written"] != true {
        problems.push(format!("{name}: not written after the rename"));
    }
}

/// The 0-based line and column (bytes; UTF-16 units too, the files being ASCII there) of the
/// `nth` occurrence of `needle` (negative: from the end), plus `shift`.
fn position(text: &str, needle: &str, nth: isize, shift: usize) -> Value {
    let found: Vec<usize> = text.match_indices(needle).map(|(i, _)| i).collect();
    let at = if nth < 0 {
        found[found.len() - nth.unsigned_abs()]
    } else {
        found[nth as usize]
    };
    let (line, character) = line_and_byte_column(text, (at + shift) as u64);
    serde_json::json!({ "line": line, "character": character })
}

fn requests(features: Features, text: &str) -> Vec<Value> {
    let request = |name: &str, method: &str, position: Option<Value>| {
        serde_json::json!({
            "name": name,
            "method": format!("textDocument/{method}"),
            "position": position,
        })
    };
    match features {
        Features::None => Vec::new(),
        Features::Ide => vec![
            request("symbols", "documentSymbol", None),
            request(
                "hover",
                "hover",
                Some(position(text, r#"<action name=""#, 0, 16)),
            ),
            // At the start of the value `LAND`, so that every action is a candidate.
            request(
                "completion",
                "completion",
                Some(position(text, r#"<action name=""#, -1, 14)),
            ),
        ],
        Features::Definition => vec![request(
            "definition",
            "definition",
            Some(position(text, r#"label="start""#, -1, 8)),
        )],
        Features::References => {
            let mut r = request(
                "references",
                "references",
                Some(position(text, r#"<task name="Explore building""#, 0, 14)),
            );
            r["context"] = serde_json::json!({ "includeDeclaration": true });
            vec![r]
        }
    }
}

fn strings<'a>(values: impl IntoIterator<Item = &'a Value>, key: &str) -> Vec<String> {
    values
        .into_iter()
        .filter_map(|v| v[key].as_str().map(str::to_string))
        .collect()
}

/// Judges the answers to `requests`.
fn features(case: &Case, text: &str, file: &Path, answers: &Value, problems: &mut Vec<String>) {
    let name = case.dest;
    for (key, a) in answers.as_object().into_iter().flatten() {
        if !a["error"].is_null() {
            problems.push(format!("{name}: {key}: {}", a["error"]));
        }
    }
    let answer = |key: &str| answers[key]["result"].clone();
    match case.features {
        Features::None => {}
        Features::References => {
            // Asked before the rename: the name and both `currentTask` references, here.
            let old = case.rename.map_or("", |(old, _)| old);
            let want: Vec<u64> = text
                .match_indices(old)
                .map(|(at, _)| line_and_byte_column(text, at as u64).0)
                .collect();
            let found = list(&answer("references"));
            let got: Vec<u64> = found
                .iter()
                .filter(|l| l["uri"].as_str().is_some_and(|u| u.ends_with(name)))
                .filter_map(|l| l["range"]["start"]["line"].as_u64())
                .collect();
            if got != want || found.len() != want.len() || want.len() < 3 {
                problems.push(format!(
                    "{name}: the references of `{old}` are {}, not lines {want:?} of {}",
                    answer("references"),
                    file.display()
                ));
            }
        }
        Features::Ide => {
            fn walk(symbols: &Value, out: &mut Vec<String>) {
                for s in list(symbols) {
                    out.extend(s["name"].as_str().map(str::to_string));
                    walk(&s["children"], out);
                }
            }
            let mut symbols = Vec::new();
            walk(&answer("symbols"), &mut symbols);
            for task in ["Take off", "Cross the courtyard", "Land"] {
                if !symbols.iter().any(|s| s.contains(task)) {
                    problems.push(format!(
                        "{name}: the outline lacks task `{task}`: {symbols:?}"
                    ));
                }
            }
            let hover = answer("hover").to_string();
            if !hover.contains("TAKE_OFF") && !hover.contains("Take off") {
                problems.push(format!("{name}: hover on TAKE_OFF says {hover}"));
            }
            let completion = answer("completion");
            let items = completion.get("items").cloned().unwrap_or(completion);
            let labels = strings(&list(&items), "label");
            for want in ["TAKE_OFF", "LAND", "MOVE_FORWARDS"] {
                if !labels.iter().any(|l| l == want) {
                    problems.push(format!(
                        "{name}: completion in an action's name lacks {want}: {labels:?}"
                    ));
                }
            }
        }
        Features::Definition => {
            let want = position(text, r#"label="start""#, 0, 0)["line"].clone();
            let result = answer("definition");
            let locations = if result.is_object() {
                vec![result.clone()]
            } else {
                list(&result)
            };
            let lines: Vec<(String, Value)> = locations
                .iter()
                .map(|l| {
                    // Location or LocationLink.
                    let uri = l
                        .get("uri")
                        .or(l.get("targetUri"))
                        .cloned()
                        .unwrap_or_default();
                    let range = l
                        .get("range")
                        .or(l.get("targetSelectionRange"))
                        .cloned()
                        .unwrap_or_default();
                    (
                        uri.as_str().unwrap_or("").to_string(),
                        range["start"]["line"].clone(),
                    )
                })
                .collect();
            let uri_ok = |uri: &str| {
                uri.starts_with("file://")
                    && uri.ends_with(file.file_name().unwrap().to_str().unwrap())
            };
            if lines.len() != 1 || !uri_ok(&lines[0].0) || lines[0].1 != want {
                problems.push(format!(
                    "{name}: definition of the label `start` gives {result}, not line {want} of {}",
                    file.display()
                ));
            }
        }
    }
}

/// Runs the Lua driver in a headless Neovim with no user configuration, its state and cache in
/// `dir/xdg`; kills it past `RUN_TIMEOUT`. Returns its status and standard error.
fn run_neovim(dir: &Path, spec: &Path) -> (String, String) {
    let xdg: PathBuf = dir.join("xdg");
    let script = support::root().join("tests/neovim/e2e.lua");
    let mut child = Command::new("nvim")
        .args([
            "--headless",
            "--clean",
            "-u",
            "NONE",
            "-i",
            "NONE",
            "-n",
            "-c",
        ])
        .arg(format!(
            "luafile {}",
            script.to_str().unwrap().replace(' ', "\\ ")
        ))
        .env("TML_NVIM_SPEC", spec)
        .env("XDG_CONFIG_HOME", xdg.join("config"))
        .env("XDG_DATA_HOME", xdg.join("data"))
        .env("XDG_STATE_HOME", xdg.join("state"))
        .env("XDG_CACHE_HOME", xdg.join("cache"))
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("nvim starts");
    let mut pipe = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        use std::io::Read;
        let mut text = String::new();
        let _ = pipe.read_to_string(&mut text);
        text
    });
    let deadline = Instant::now() + RUN_TIMEOUT;
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status.to_string();
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            break format!("killed after {RUN_TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    (status, reader.join().unwrap_or_default())
}
