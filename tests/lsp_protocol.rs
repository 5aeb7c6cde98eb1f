//! `tmlc lsp` driven through its standard input and output with JSON-RPC, as an editor does:
//! the session's life, diagnostics, quick fixes, help while typing, the profile it picks, and
//! input that must not bring it down.

mod support;

use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use support::TMLC;
use tml_compiler::compile::{self, Options};
use tml_compiler::format;
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_compiler::span::Span;
use tml_test_support::annotations::Annotations;
use tml_test_support::generate;
use tml_test_support::lsp::{self, Client, apply_edits, url};

fn dir(test: &str) -> PathBuf {
    support::temp_dir("tml-lsp", test)
}

fn start(test: &str) -> (Client, PathBuf) {
    let dir = dir(test);
    let (client, _) = Client::initialized(TMLC, &dir, json!({}), Value::Null);
    (client, dir)
}

/// What the server finds in `text`: the pipeline of `tmlc --check`, with the built-in profile and
/// no world.
fn checked(text: &str) -> Vec<tml_compiler::Diagnostic> {
    let compiled = compile::compile_source_in(
        text,
        &Profile::builtin(),
        &InputLimits::default(),
        Options { optimize: false },
        compile::Feasibility::WithoutWorld,
    );
    compiled.diagnostics
}

/// (code, 0-based line) of each finding in `text`, as the server must publish them.
fn expected(text: &str) -> Vec<(String, u64)> {
    let index = tml_compiler::LineIndex::new(text);
    checked(text)
        .iter()
        .map(|d| {
            let (line, _) = index.line_col(d.primary.span.start as usize);
            (d.code.to_string(), line as u64 - 1)
        })
        .collect()
}

/// (code, line) of each published diagnostic.
fn published(diagnostics: &[Value]) -> Vec<(String, u64)> {
    diagnostics
        .iter()
        .map(|d| {
            let line = d["range"]["start"]["line"].as_u64().unwrap();
            (d["code"].as_str().unwrap().to_string(), line)
        })
        .collect()
}

/// The built-in profile with one more action, SPRAY.
fn sprayer_profile() -> String {
    format!(
        "{}\n[[action]]\nname = \"SPRAY\"\nbehavior = \"stabilize\"\ndoc = \"Spray the field.\"\n",
        tml_compiler::profile::BUILTIN_SOURCE
    )
}

const SPRAY_MISSION: &str =
    "<mission name=\"m\">\n  <task name=\"t\"><action name=\"SPRAY\"/></task>\n</mission>\n";

fn broken(name: &str) -> String {
    std::fs::read_to_string(support::root().join("missions/broken").join(name)).unwrap()
}

fn codes(diagnostics: &[Value]) -> Vec<String> {
    diagnostics
        .iter()
        .map(|d| d["code"].as_str().unwrap_or("").to_string())
        .collect()
}

/// Where a mission is "opened": a file URL in the test's folder (not written unless needed).
fn mission_url(dir: &Path, name: &str) -> String {
    format!("{}/{name}", url(dir))
}

fn position_of(text: &str, needle: &str) -> Value {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} in the text"));
    let line = text[..at].matches('\n').count();
    let column: usize = text[..at]
        .rsplit('\n')
        .next()
        .unwrap()
        .chars()
        .map(char::len_utf16)
        .sum();
    json!({"line": line, "character": column})
}

#[test]
fn a_session_initializes_and_shuts_down_cleanly() {
    let dir = dir("session");
    let (client, result) = Client::initialized(TMLC, &dir, json!({}), Value::Null);
    let caps = &result["capabilities"];
    assert_eq!(caps["positionEncoding"], "utf-16");
    assert_eq!(caps["textDocumentSync"]["change"], 2, "incremental");
    // Exactly what is served: each of these is answered (the tests below), nothing else is
    // announced.
    let announced: Vec<&str> = caps
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    assert_eq!(
        announced,
        [
            "codeActionProvider",
            "completionProvider",
            "definitionProvider",
            "documentFormattingProvider",
            "documentHighlightProvider",
            "documentRangeFormattingProvider",
            "documentSymbolProvider",
            "executeCommandProvider",
            "foldingRangeProvider",
            "hoverProvider",
            "positionEncoding",
            "referencesProvider",
            "renameProvider",
            "textDocumentSync",
            "workspaceSymbolProvider",
        ]
    );
    // `prepareRename` only for a client that says it sends it.
    assert_eq!(caps["renameProvider"], true);
    assert_eq!(result["serverInfo"]["name"], "tmlc");
    assert_eq!(client.shutdown().code(), Some(0));
    let prepares = json!({"textDocument": {"rename": {"prepareSupport": true}}});
    let (client, result) = Client::initialized(TMLC, &dir, prepares, Value::Null);
    assert_eq!(
        result["capabilities"]["renameProvider"],
        json!({"prepareProvider": true})
    );
    assert_eq!(client.shutdown().code(), Some(0));
}

#[test]
fn exit_without_shutdown_and_requests_before_initialize_follow_the_protocol() {
    let dir = dir("lifecycle");
    let mut client = Client::start(TMLC, &dir);
    let early = client.request("textDocument/hover", json!({})).unwrap_err();
    assert_eq!(early["code"], -32002, "ServerNotInitialized: {early}");
    client
        .request("initialize", json!({"capabilities": {}}))
        .unwrap();
    let again = client
        .request("initialize", json!({"capabilities": {}}))
        .unwrap_err();
    assert_eq!(again["code"], -32600, "{again}");
    client.request("shutdown", Value::Null).unwrap();
    let late = client.request("textDocument/hover", json!({})).unwrap_err();
    assert_eq!(late["code"], -32600, "{late}");
    client.notify("exit", Value::Null);
    assert_eq!(client.wait().code(), Some(0));

    let (mut client, _) = Client::initialized(TMLC, &dir, json!({}), Value::Null);
    client.notify("exit", Value::Null);
    assert_eq!(client.wait().code(), Some(1), "exit without shutdown");
}

#[test]
fn utf8_positions_are_used_when_the_client_offers_them() {
    let dir = dir("utf8");
    let caps = json!({"general": {"positionEncodings": ["utf-8", "utf-16"]}});
    let (mut client, result) = Client::initialized(TMLC, &dir, caps, Value::Null);
    assert_eq!(result["capabilities"]["positionEncoding"], "utf-8");
    let uri = mission_url(&dir, "m.xml");
    let text =
        "<mission name=\"é🚁\">\n  <task name=\"t\"><action name=\"TAKEOF\"/></task>\n</mission>\n";
    client.open(&uri, text);
    let d = client.diagnostics(&uri, Some(1));
    let unknown = d.iter().find(|d| d["code"] == "TML0200").expect("TML0200");
    let line = "  <task name=\"t\"><action name=\"";
    assert_eq!(
        unknown["range"]["start"],
        json!({"line": 1, "character": line.len()})
    );
    client.shutdown();
}

#[test]
fn diagnostics_carry_codes_lines_related_information_and_explanations() {
    let (mut client, dir) = start("diagnostics");
    let uri = mission_url(&dir, "m.xml");
    let text = broken("TML0113_argument_after_action.xml");
    client.open(&uri, &text);
    let d = client.diagnostics(&uri, Some(1));
    // The same findings as `tmlc --check`, on the same lines (0-based here, 1-based there).
    assert_eq!(published(&d), expected(&text), "{d:#?}");
    assert!(d.iter().all(|d| d["source"] == "tmlc"), "{d:#?}");
    let moved = d.iter().find(|d| d["code"] == "TML0113").unwrap();
    assert_eq!(moved["severity"], 2, "a warning");
    let related = &moved["relatedInformation"][0];
    assert_eq!(
        related["message"],
        "the action is closed here, before its argument"
    );
    assert_eq!(related["location"]["uri"], uri.as_str());
    assert!(
        moved["message"]
            .as_str()
            .unwrap()
            .contains("note: the argument is taken")
    );
    let href = moved["codeDescription"]["href"].as_str().unwrap();
    let path = href.strip_prefix("file://").expect("a file link");
    assert!(
        path.starts_with(&format!("{}/.cache/tml/", dir.display())),
        "{path}"
    );
    let explanation = std::fs::read_to_string(path).unwrap();
    assert!(explanation.starts_with("# TML0113:"), "{explanation}");
    client.shutdown();
}

#[test]
fn changes_recheck_and_close_clears() {
    let (mut client, dir) = start("changes");
    let uri = mission_url(&dir, "m.xml");
    let text = broken("TML0200_unknown_action.xml");
    client.open(&uri, &text);
    let found = client.diagnostics(&uri, Some(1));
    assert_eq!(codes(&found), ["TML0200"]);
    // An incremental change where the finding is: TAKEOFF becomes TAKE_OFF.
    client.notify(
        "textDocument/didChange",
        json!({
            "textDocument": {"uri": uri, "version": 2},
            "contentChanges": [{"range": found[0]["range"], "text": "TAKE_OFF"}],
        }),
    );
    assert_eq!(client.diagnostics(&uri, Some(2)), Vec::<Value>::new());
    // A whole-text change.
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 3}, "contentChanges": [{"text": "<mission"}]}),
    );
    assert!(!client.diagnostics(&uri, Some(3)).is_empty());
    client.notify(
        "textDocument/didClose",
        json!({"textDocument": {"uri": uri}}),
    );
    let closed = client.wait_for(|m| {
        m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri.as_str()
    });
    assert_eq!(closed["params"]["diagnostics"], json!([]));
    assert!(closed["params"]["version"].is_null());
    client.shutdown();
}

#[test]
fn typing_is_debounced_to_one_check_of_the_last_version() {
    let dir = dir("debounce");
    let (mut client, _) = Client::initialized(TMLC, &dir, json!({}), json!({"debounceMs": 400}));
    let uri = mission_url(&dir, "m.xml");
    let text = broken("TML0200_unknown_action.xml");
    client.open(&uri, &text);
    client.diagnostics(&uri, Some(1));
    for version in 2..=6 {
        client.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [{"text": text}]}),
        );
    }
    client.diagnostics(&uri, Some(6));
    let earlier = client
        .seen
        .iter()
        .filter(|m| m["method"] == "textDocument/publishDiagnostics")
        .filter(|m| (2..6).contains(&m["params"]["version"].as_i64().unwrap_or(0)))
        .count();
    assert_eq!(
        earlier, 0,
        "versions 2 to 5 were superseded before the pause"
    );
    client.shutdown();
}

fn code_actions(client: &mut Client, uri: &str, diagnostic: &Value) -> Vec<Value> {
    let actions = client
        .request(
            "textDocument/codeAction",
            json!({
                "textDocument": {"uri": uri},
                "range": diagnostic["range"],
                "context": {"diagnostics": [diagnostic], "only": ["quickfix"]},
            }),
        )
        .unwrap();
    actions.as_array().cloned().unwrap_or_default()
}

fn count(text: &str, code: &str) -> usize {
    checked(text)
        .iter()
        .filter(|d| d.code.to_string() == code)
        .count()
}

/// Every quick fix offered on every broken mission of ours removes a finding of its code.
#[test]
fn every_quick_fix_on_our_broken_missions_removes_its_finding() {
    let (mut client, dir) = start("fixes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(support::root().join("missions/broken"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .collect();
    files.sort();
    let (mut offered, mut preferred) = (0, 0);
    let mut kinds = std::collections::BTreeSet::new();
    for file in &files {
        let Ok(text) = std::fs::read_to_string(file) else {
            continue; // Not UTF-8: an editor cannot open it as text either.
        };
        let name = file.file_name().unwrap().to_string_lossy();
        let uri = mission_url(&dir, &name);
        client.open(&uri, &text);
        for diagnostic in client.diagnostics(&uri, Some(1)) {
            let code = diagnostic["code"].as_str().unwrap().to_string();
            for action in code_actions(&mut client, &uri, &diagnostic) {
                assert_eq!(action["kind"], "quickfix");
                assert_eq!(action["diagnostics"][0]["code"], code.as_str());
                let edits = action["edit"]["changes"][uri.as_str()].as_array().unwrap();
                let fixed = apply_edits(&text, edits);
                assert!(
                    count(&fixed, &code) < count(&text, &code),
                    "{name}: `{}` leaves {code}:\n{fixed}",
                    action["title"]
                );
                offered += 1;
                preferred += usize::from(action["isPreferred"] == true);
                kinds.insert(code.clone());
            }
        }
        client.notify(
            "textDocument/didClose",
            json!({"textDocument": {"uri": uri}}),
        );
    }
    println!(
        "{offered} quick fixes ({preferred} preferred) for {} codes: {kinds:?}",
        kinds.len()
    );
    for code in [
        "TML0105", "TML0113", "TML0116", "TML0200", "TML0206", "TML0600",
    ] {
        assert!(kinds.contains(code), "no quick fix for {code}: {kinds:?}");
    }
    client.shutdown();
}

fn fix_all(client: &mut Client, uri: &str) -> Vec<Value> {
    let actions = client
        .request(
            "textDocument/codeAction",
            json!({
                "textDocument": {"uri": uri},
                "range": {"start": {"line": 0, "character": 0}, "end": {"line": 0, "character": 0}},
                "context": {"diagnostics": [], "only": ["source.fixAll"]},
            }),
        )
        .unwrap();
    actions.as_array().cloned().unwrap_or_default()
}

/// "Fix all" is `tmlc --fix`: on every broken mission of ours and every D0 file, the edits it
/// answers give the text `tml_compiler::fix` gives, and it is offered only where that changes
/// something.
#[test]
fn fix_all_gives_what_tmlc_fix_gives() {
    let (mut client, dir) = start("fix-all");
    let mut files = Vec::new();
    for sub in ["missions/broken", "missions/d0"] {
        let mut found: Vec<PathBuf> = std::fs::read_dir(support::root().join(sub))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "xml"))
            .collect();
        found.sort();
        files.extend(found);
    }
    let (mut offered, mut problems) = (0, Vec::new());
    for file in &files {
        let Ok(text) = std::fs::read_to_string(file) else {
            continue;
        };
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        let uri = mission_url(&dir, &name);
        client.open(&uri, &text);
        let want = tml_compiler::fix::fix(
            &text,
            &Profile::builtin(),
            &InputLimits::default(),
            compile::Feasibility::WithoutWorld,
        );
        match fix_all(&mut client, &uri).as_slice() {
            [] if want.text == text => {}
            [] => problems.push(format!("{name}: no fix-all, and tmlc --fix fixes it")),
            [action] => {
                assert_eq!(action["kind"], "source.fixAll.tml");
                let edits = action["edit"]["changes"][uri.as_str()].as_array().unwrap();
                let got = apply_edits(&text, edits);
                if got != want.text {
                    problems.push(format!(
                        "{name}: fix-all gives\n{got}\ntmlc --fix\n{}",
                        want.text
                    ));
                }
                offered += 1;
            }
            many => problems.push(format!("{name}: {} fix-all actions", many.len())),
        }
        client.notify(
            "textDocument/didClose",
            json!({"textDocument": {"uri": uri}}),
        );
    }
    println!("fix-all offered on {offered} of {} files", files.len());
    assert!(offered >= 20, "fix-all offered on {offered} files");
    assert!(problems.is_empty(), "{}", problems.join("\n\n"));
    client.shutdown();
}

/// "Fix all" is computed once per check, and a change is fixed anew.
#[test]
fn fix_all_follows_the_document_as_it_changes() {
    let (mut client, dir) = start("fix-all-changes");
    let uri = mission_url(&dir, "m.xml");
    let fixed_by = |text: &str| {
        tml_compiler::fix::fix(
            text,
            &Profile::builtin(),
            &InputLimits::default(),
            compile::Feasibility::WithoutWorld,
        )
        .text
    };
    let first = "<mission name=\"m\"><task name=\"t\"><action name=\"land\"/></task></mission>\n";
    let second =
        "<mission name=\"m\"><task name=\"t\"><action name=\"take_off\"/></task></mission>\n";
    client.open(&uri, first);
    for _ in 0..2 {
        let actions = fix_all(&mut client, &uri);
        let edits = actions[0]["edit"]["changes"][uri.as_str()]
            .as_array()
            .unwrap();
        assert_eq!(apply_edits(first, edits), fixed_by(first));
    }
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 2}, "contentChanges": [{"text": second}]}),
    );
    let actions = fix_all(&mut client, &uri);
    let edits = actions[0]["edit"]["changes"][uri.as_str()]
        .as_array()
        .unwrap();
    assert_eq!(apply_edits(second, edits), fixed_by(second));
    client.shutdown();
}

/// A client that resolves edits gets "fix all" without its edit, which costs a check per round,
/// and the edit when it resolves the action; not for a version that is gone.
#[test]
fn fix_all_is_computed_when_the_client_resolves_it() {
    let dir = dir("fix-all-resolve");
    let capabilities =
        json!({"textDocument": {"codeAction": {"resolveSupport": {"properties": ["edit"]}}}});
    let (mut client, init) = Client::initialized(TMLC, &dir, capabilities, Value::Null);
    assert_eq!(
        init["capabilities"]["codeActionProvider"]["resolveProvider"],
        true
    );
    let text =
        std::fs::read_to_string(support::root().join("missions/d0/hangar_every_form.xml")).unwrap();
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, &text);
    let [action] = fix_all(&mut client, &uri).try_into().expect("one fix-all");
    assert!(action["edit"].is_null(), "{action:#}");
    let resolved = client
        .request("codeAction/resolve", action.clone())
        .unwrap();
    let edits = resolved["edit"]["changes"][uri.as_str()]
        .as_array()
        .unwrap();
    let want = tml_compiler::fix::fix(
        &text,
        &Profile::builtin(),
        &InputLimits::default(),
        compile::Feasibility::WithoutWorld,
    );
    assert_eq!(apply_edits(&text, edits), want.text);
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 2}, "contentChanges": [{"text": want.text}]}),
    );
    let stale = client.request("codeAction/resolve", action).unwrap_err();
    assert_eq!(stale["code"], -32801, "ContentModified: {stale}");
    client.shutdown();
}

/// The quick fix of TML0301 on `missions/broken/TML0301_missing_argument.xml` for a client with
/// `capabilities`.
fn missing_argument_fix(test: &str, capabilities: Value) -> (Client, String, String, Value) {
    let dir = dir(test);
    let (mut client, _) = Client::initialized(TMLC, &dir, capabilities, Value::Null);
    let text = broken("TML0301_missing_argument.xml");
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, &text);
    let diagnostic = client.diagnostics(&uri, Some(1))[0].clone();
    assert_eq!(diagnostic["code"], "TML0301");
    let [action] = code_actions(&mut client, &uri, &diagnostic)
        .try_into()
        .expect("one quick fix");
    assert_eq!(action["isPreferred"], false, "a fix with a value to write");
    (client, uri, text, action)
}

const ADDED: &str =
    "<action name=\"WAIT\">\n      <argument name=\"duration\" value=\"\"/>\n    </action>";

#[test]
fn a_missing_argument_comes_as_a_snippet_to_clients_that_take_them() {
    let standard = json!({"workspace": {"workspaceEdit": {"snippetEditSupport": true}}});
    let experimental = json!({"experimental": {"snippetTextEdit": true}});
    for (test, capabilities) in [("snippet-3.18", standard), ("snippet-ra", experimental)] {
        let (client, uri, text, action) = missing_argument_fix(test, capabilities);
        let change = &action["edit"]["documentChanges"][0];
        assert_eq!(change["textDocument"]["uri"], uri.as_str());
        assert_eq!(change["textDocument"]["version"], 1);
        let [edit] = change["edits"].as_array().unwrap().as_slice() else {
            panic!("{test}: one edit: {action:#}");
        };
        let snippet = match test {
            "snippet-3.18" => {
                assert_eq!(edit["snippet"]["kind"], "snippet", "{action:#}");
                edit["snippet"]["value"].as_str().unwrap()
            }
            _ => {
                assert_eq!(edit["insertTextFormat"], 2, "{action:#}");
                edit["newText"].as_str().unwrap()
            }
        };
        assert!(snippet.contains("value=\"$1\""), "{test}: {snippet}");
        let plain = json!([{"range": edit["range"], "newText": snippet.replace("$1", "")}]);
        let fixed = apply_edits(&text, plain.as_array().unwrap());
        assert!(fixed.contains(ADDED), "{test}:\n{fixed}");
        client.shutdown();
    }
}

#[test]
fn a_missing_argument_comes_as_text_with_its_value_selected_for_other_clients() {
    let shows = json!({"window": {"showDocument": {"support": true}}});
    let (mut client, uri, text, action) = missing_argument_fix("placeholder-select", shows);
    let edits = action["edit"]["changes"][uri.as_str()].as_array().unwrap();
    let fixed = apply_edits(&text, edits);
    assert!(fixed.contains(ADDED), "{fixed}");
    let command = &action["command"];
    assert_eq!(command["command"], "tml.selectPlaceholder");
    // The editor applies the edit, then runs the command: the server asks it to select the
    // empty value, between its quotes.
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 2}, "contentChanges": [{"text": fixed}]}),
    );
    let result = client
        .request(
            "workspace/executeCommand",
            json!({"command": command["command"], "arguments": command["arguments"]}),
        )
        .unwrap();
    assert_eq!(result, Value::Null);
    // Sent before the command's answer.
    let asked = |m: &Value| m["method"] == "window/showDocument";
    let show = match client.seen.iter().position(asked) {
        Some(i) => client.seen.remove(i),
        None => client.wait_for(asked),
    };
    let selection = &show["params"]["selection"];
    let value = position_of(&fixed, "\"/>\n    </action>");
    assert_eq!(selection["start"], value, "{show:#}");
    assert_eq!(selection["end"], value, "{show:#}");
    assert_eq!(show["params"]["uri"], uri.as_str());
    client.send(&json!({"jsonrpc": "2.0", "id": show["id"], "result": {"success": true}}));
    let unknown = client.request(
        "workspace/executeCommand",
        json!({"command": "tml.nothing", "arguments": []}),
    );
    assert!(unknown.is_err());
    client.shutdown();
    // A client that cannot be asked to select gets the text alone.
    let (client, _, _, action) = missing_argument_fix("placeholder-plain", json!({}));
    assert!(action["command"].is_null(), "{action:#}");
    client.shutdown();
}

const SEARCH: &str = include_str!("../missions/search_5_1.xml");

fn at(uri: &str, text: &str, needle: &str, shift: u64) -> Value {
    let mut p = position_of(text, needle);
    p["character"] = json!(p["character"].as_u64().unwrap() + shift);
    json!({"textDocument": {"uri": uri}, "position": p})
}

#[test]
fn completion_offers_the_profiles_names() {
    let (mut client, dir) = start("completion");
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, SEARCH);
    let labels = |result: Value| -> Vec<String> {
        let items = result.get("items").cloned().unwrap_or(result);
        items
            .as_array()
            .unwrap()
            .iter()
            .map(|i| i["label"].as_str().unwrap().to_string())
            .collect()
    };
    let actions = labels(
        client
            .request("textDocument/completion", at(&uri, SEARCH, "TAKE_OFF\"", 0))
            .unwrap(),
    );
    for name in ["TAKE_OFF", "GO_TO_POINT", "MEMORIZE_POINT"] {
        assert!(actions.contains(&name.to_string()), "{actions:?}");
    }
    let skills = labels(
        client
            .request(
                "textDocument/completion",
                at(&uri, SEARCH, "AVOID_OBSTACLES\"", 0),
            )
            .unwrap(),
    );
    assert!(
        skills.contains(&"RECOGNIZE_ARUCO_MARKERS".to_string()),
        "{skills:?}"
    );
    let comparisons = labels(
        client
            .request("textDocument/completion", at(&uri, SEARCH, "includes\"", 0))
            .unwrap(),
    );
    assert!(
        comparisons.contains(&"includes".to_string()),
        "{comparisons:?}"
    );
    client.shutdown();
}

/// The items of a completion answer in the order an editor shows them when its own ranking
/// ties: by `sortText`, else by label.
fn in_shown_order(result: &Value) -> Vec<Value> {
    let mut items = list(result.get("items").unwrap_or(result));
    items.sort_by_key(|i| {
        i["sortText"]
            .as_str()
            .or(i["label"].as_str())
            .unwrap_or("")
            .to_string()
    });
    items
}

fn list(v: &Value) -> Vec<Value> {
    v.as_array().cloned().unwrap_or_default()
}

#[test]
fn d0_spellings_complete_deprecated_after_the_current_names() {
    let (mut client, dir) = start("deprecated");
    let uri = mission_url(&dir, "m.xml");
    let text = "<mission name=\"m\">\n  <task name=\"t\">\n    <\n    <action name=\"\"/>\n    <condition parameter=\"\"/>\n  </task>\n</mission>\n";
    client.open(&uri, text);
    for (place, shift, d0) in [
        // After `<`: `behavior` is the D0 `skill`; it came first by label.
        ("<\n", 1, "behavior"),
        ("<action name=\"", 14, "HOVER"),
        ("<condition parameter=\"", 22, "percentageBatteryCharge"),
    ] {
        let result = client
            .request("textDocument/completion", at(&uri, text, place, shift))
            .unwrap();
        assert_eq!(result["isIncomplete"], false, "{result}");
        let items = in_shown_order(&result);
        assert_eq!(
            items[0]["deprecated"],
            Value::Null,
            "{place}: {:#}",
            items[0]
        );
        let first_old = items
            .iter()
            .position(|i| i["deprecated"] == true)
            .unwrap_or_else(|| panic!("{place}: no D0 spelling offered"));
        assert!(first_old > 0);
        for (k, item) in items.iter().enumerate() {
            let old = k >= first_old;
            assert_eq!(item["deprecated"] == true, old, "{place}: {item}");
            assert_eq!(item["tags"] == json!([1]), old, "{place}: {item}");
        }
        assert!(
            items[first_old..].iter().any(|i| i["label"] == d0),
            "{place}: {items:#?}"
        );
    }
    client.shutdown();
}

/// On a large mission the document's own tasks come a thousand at a time, the best matches
/// first, and the list says it is incomplete.
#[test]
fn task_names_complete_a_thousand_at_a_time_on_a_large_mission() {
    let (mut client, dir) = start("many-tasks");
    let uri = mission_url(&dir, "large.xml");
    let text = generate::mission(10_000).text;
    client.open(&uri, &text);
    let place = "<condition currentTask=\"";
    let all = client
        .request("textDocument/completion", at(&uri, &text, place, 24))
        .unwrap();
    assert_eq!(all["isIncomplete"], true);
    assert_eq!(list(&all["items"]).len(), 1000);
    let written = &text[text.find(place).unwrap() + place.len()..];
    let written = &written[..written.find('"').unwrap()];
    let typed = client
        .request(
            "textDocument/completion",
            at(&uri, &text, place, 24 + written.len() as u64),
        )
        .unwrap();
    let items = in_shown_order(&typed);
    assert_eq!(items[0]["label"], written, "{typed:#}");
    client.shutdown();
}

#[test]
fn hover_definition_and_symbols() {
    let (mut client, dir) = start("hover");
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, SEARCH);
    let hover = client
        .request("textDocument/hover", at(&uri, SEARCH, "GO_TO_POINT\"", 2))
        .unwrap();
    let markdown = hover["contents"]["value"].as_str().unwrap();
    assert!(
        markdown.contains("GO_TO_POINT") && markdown.contains("coordinates"),
        "{markdown}"
    );
    // From the event's `currentTask` to the task.
    let definition = client
        .request(
            "textDocument/definition",
            at(&uri, SEARCH, "currentTask=\"Search the square\"", 14),
        )
        .unwrap();
    let target = &definition[0]["range"]["start"];
    assert_eq!(
        target,
        &position_of(SEARCH, "Search the square\">"),
        "{definition:#}"
    );
    let symbols = client
        .request(
            "textDocument/documentSymbol",
            json!({"textDocument": {"uri": uri}}),
        )
        .unwrap();
    let names: Vec<&str> = symbols[0]["children"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert!(
        names.starts_with(&["Preparation", "Search the square", "Finish"]),
        "{names:?}"
    );
    client.shutdown();
}

const IMAV: &str = include_str!("../missions/imav2016.xml");

/// A mission with every kind of task reference, a label written and read, a comment.
const NAVIGATION: &str = r#"<mission name="Navigation">
  <task name="Survey">
    <task name="Corner"><action name="MEMORIZE_POINT"><argument name="coordinates" label="home"/></action></task>
    <task name="Go"><action name="GO_TO_POINT"><argument name="coordinates" label="home"/></action></task>
  </task>
  <task name="Back"><action name="GO_TO_POINT"><argument name="coordinates" label="home"/></action></task>
  <!-- A comment that names Survey/Go
       over two lines. -->
  <event_handling>
    <event name="Seen">
      <condition currentTask="Survey/Go"/>
      <condition label="home" comparison="known" value="yes"/>
      <termination mode="JUMP_TO_TASK" task="Back"/>
    </event>
    <event name="Late">
      <condition current_task="Go"/>
      <condition parameter="CURRENT_TASK" comparison="equal" value="Survey/Corner"/>
      <termination mode="CONTINUE"/>
    </event>
  </event_handling>
</mission>
"#;

/// (0-based line, text) of each location or highlight of an answer, in order.
fn places(text: &str, answer: &Value) -> Vec<(u64, String)> {
    list(answer)
        .iter()
        .map(|l| {
            let range = l.get("range").unwrap_or(l);
            let (start, end) = (&range["start"], &range["end"]);
            let line = start["line"].as_u64().unwrap();
            let a = lsp::offset(text, line, start["character"].as_u64().unwrap());
            let b = lsp::offset(
                text,
                end["line"].as_u64().unwrap(),
                end["character"].as_u64().unwrap(),
            );
            (line, text[a..b].to_string())
        })
        .collect()
}

fn with(mut params: Value, key: &str, value: Value) -> Value {
    params[key] = value;
    params
}

/// Positions where nothing has references: past the end of the text, inside a comment, between
/// tags, on an element's name, on an action's name.
fn odd_positions(uri: &str, text: &str) -> Vec<Value> {
    vec![
        json!({"textDocument": {"uri": uri}, "position": {"line": 1_000_000, "character": 3}}),
        json!({"textDocument": {"uri": uri}, "position": {"line": 0, "character": u32::MAX}}),
        at(uri, text, "names Survey/Go", 8),
        at(uri, text, "\n  <event_handling>", 1),
        at(uri, text, "event_handling>", 3),
        at(uri, text, "MEMORIZE_POINT", 3),
    ]
}

#[test]
fn references_of_tasks_labels_and_events() {
    let (mut client, dir) = start("references");
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, NAVIGATION);
    let refs = |client: &mut Client, needle: &str, shift: u64, include: bool| {
        let p = with(
            at(&uri, NAVIGATION, needle, shift),
            "context",
            json!({"includeDeclaration": include}),
        );
        let answer = client.request("textDocument/references", p).unwrap();
        for l in list(&answer) {
            assert_eq!(l["uri"], uri.as_str());
        }
        places(NAVIGATION, &answer)
    };
    let s = |t: &str| t.to_string();
    // A task from its name: every path segment that names it, whatever the attribute.
    assert_eq!(
        refs(&mut client, "name=\"Survey\"", 7, true),
        [(1, s("Survey")), (10, s("Survey")), (16, s("Survey"))]
    );
    assert_eq!(
        refs(&mut client, "name=\"Go\"", 7, true),
        [(3, s("Go")), (10, s("Go")), (15, s("Go"))]
    );
    // From a reference, without the declaration.
    assert_eq!(
        refs(&mut client, "currentTask=\"Survey/Go", 20, false),
        [(10, s("Go")), (15, s("Go"))]
    );
    assert_eq!(
        refs(&mut client, "task=\"Back\"", 6, true),
        [(5, s("Back")), (12, s("Back"))]
    );
    // A label: its writes (declarations) and reads.
    assert_eq!(
        refs(&mut client, "label=\"home\"", 8, true),
        [
            (2, s("home")),
            (3, s("home")),
            (5, s("home")),
            (11, s("home"))
        ]
    );
    assert_eq!(
        refs(&mut client, "condition label=\"home", 18, false),
        [(3, s("home")), (5, s("home")), (11, s("home"))]
    );
    // An event: itself (no other event has its name).
    assert_eq!(
        refs(&mut client, "name=\"Late\"", 7, true),
        [(14, s("Late"))]
    );
    assert_eq!(refs(&mut client, "name=\"Late\"", 7, false), []);
    for p in odd_positions(&uri, NAVIGATION) {
        let p = with(p, "context", json!({"includeDeclaration": true}));
        let answer = client
            .request("textDocument/references", p.clone())
            .unwrap();
        assert_eq!(answer, Value::Null, "{p}");
    }
    // Malformed: no context, a position of the wrong type, a document never opened.
    let bad = [
        at(&uri, NAVIGATION, "name=\"Go\"", 7),
        json!({"textDocument": {"uri": uri}, "position": "here", "context": {"includeDeclaration": true}}),
        json!({"textDocument": {"uri": "file:///nowhere.xml"}, "position": {"line": 0, "character": 0}, "context": {"includeDeclaration": true}}),
    ];
    for p in bad {
        let e = client.request("textDocument/references", p).unwrap_err();
        assert_eq!(e["code"], -32602, "{e}");
    }
    client.shutdown();
}

#[test]
fn highlights_tell_writes_from_reads() {
    let (mut client, dir) = start("highlights");
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, NAVIGATION);
    let kinds = |answer: &Value| -> Vec<(u64, u64)> {
        list(answer)
            .iter()
            .map(|h| {
                (
                    h["range"]["start"]["line"].as_u64().unwrap(),
                    h["kind"].as_u64().unwrap(),
                )
            })
            .collect()
    };
    let label = client
        .request(
            "textDocument/documentHighlight",
            at(&uri, NAVIGATION, "label=\"home\"", 8),
        )
        .unwrap();
    // Write 3, read 2.
    assert_eq!(kinds(&label), [(2, 3), (3, 2), (5, 2), (11, 2)]);
    let task = client
        .request(
            "textDocument/documentHighlight",
            at(&uri, NAVIGATION, "value=\"Survey/Corner", 15),
        )
        .unwrap();
    // The name is text (1), the reference a read (2).
    assert_eq!(kinds(&task), [(2, 1), (16, 2)]);
    assert_eq!(
        places(NAVIGATION, &task),
        [(2, "Corner".to_string()), (16, "Corner".to_string())]
    );
    for p in odd_positions(&uri, NAVIGATION) {
        let answer = client
            .request("textDocument/documentHighlight", p.clone())
            .unwrap();
        assert_eq!(answer, Value::Null, "{p}");
    }
    let e = client
        .request(
            "textDocument/documentHighlight",
            json!({"textDocument": {"uri": uri}}),
        )
        .unwrap_err();
    assert_eq!(e["code"], -32602, "{e}");
    client.shutdown();
}

/// The text after applying a rename's answer, whichever form the edit takes.
fn renamed(text: &str, uri: &str, edit: &Value) -> String {
    let edits = match edit.get("documentChanges") {
        Some(changes) => {
            let [change] = list(changes).try_into().expect("one document changed");
            assert_eq!(change["textDocument"]["uri"], uri);
            list(&change["edits"])
        }
        None => {
            let changes = edit["changes"].as_object().unwrap();
            assert_eq!(changes.keys().collect::<Vec<_>>(), [uri], "{edit}");
            list(&changes[uri])
        }
    };
    apply_edits(text, &edits)
}

#[test]
fn rename_a_task_everywhere_it_is_named_and_the_mission_checks_the_same() {
    let (mut client, dir) = start("rename");
    let uri = mission_url(&dir, "imav.xml");
    client.open(&uri, IMAV);
    assert_eq!(client.diagnostics(&uri, Some(1)), Vec::<Value>::new());
    let on_name = at(&uri, IMAV, "name=\"Explore building\"", 9);
    let prepared = client
        .request("textDocument/prepareRename", on_name.clone())
        .unwrap();
    assert_eq!(prepared["placeholder"], "Explore building");
    assert_eq!(
        places(IMAV, &json!([prepared])),
        [(36, "Explore building".to_string())]
    );
    let edit = client
        .request(
            "textDocument/rename",
            with(on_name, "newName", json!("Search the building & its rooms")),
        )
        .unwrap();
    let text = renamed(IMAV, &uri, &edit);
    assert_eq!(text.matches("Explore building").count(), 0, "{text}");
    assert_eq!(
        text.matches("\"Search the building &amp; its rooms\"")
            .count(),
        3,
        "the name and both references: {text}"
    );
    // The same findings (none), no TML0500 or TML0501.
    assert_eq!(expected(&text), expected(IMAV));

    // A label, from one of its reads; a client that takes versioned changes gets them.
    let dir = dir_of(&dir, "versioned");
    let caps = json!({"workspace": {"workspaceEdit": {"documentChanges": true}}});
    let (mut versioned, _) = Client::initialized(TMLC, &dir, caps, Value::Null);
    let uri = mission_url(&dir, "nav.xml");
    versioned.open(&uri, NAVIGATION);
    let edit = versioned
        .request(
            "textDocument/rename",
            with(
                at(&uri, NAVIGATION, "condition label=\"home", 18),
                "newName",
                json!("base"),
            ),
        )
        .unwrap();
    assert_eq!(edit["documentChanges"][0]["textDocument"]["version"], 1);
    let text = renamed(NAVIGATION, &uri, &edit);
    assert_eq!(
        (text.matches("\"base\"").count(), text.contains("home")),
        (4, false)
    );
    assert_eq!(expected(&text), expected(NAVIGATION));
    // A segment of a path: only that segment changes.
    let edit = versioned
        .request(
            "textDocument/rename",
            with(
                at(&uri, NAVIGATION, "currentTask=\"Survey/Go", 14),
                "newName",
                json!("Area"),
            ),
        )
        .unwrap();
    let text = renamed(NAVIGATION, &uri, &edit);
    assert!(text.contains("currentTask=\"Area/Go\""), "{text}");
    assert!(text.contains("value=\"Area/Corner\""), "{text}");
    assert_eq!(expected(&text), expected(NAVIGATION));
    versioned.shutdown();
    client.shutdown();
}

fn dir_of(parent: &Path, name: &str) -> PathBuf {
    let dir = parent.join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn rename_is_refused_with_its_reason() {
    let (mut client, dir) = start("rename-refused");
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, NAVIGATION);
    let on_go = at(&uri, NAVIGATION, "name=\"Go\"", 7);
    for (params, why) in [
        (with(on_go.clone(), "newName", json!("")), "cannot be empty"),
        (
            with(on_go.clone(), "newName", json!("Survey/Go")),
            "cannot hold `/`",
        ),
        // Two children of Survey would be called Corner: `Survey/Corner` would match both.
        (
            with(on_go.clone(), "newName", json!("Corner")),
            "would change the reference `Survey/Go` on line 11",
        ),
        (
            with(
                at(&uri, NAVIGATION, "label=\"home\"", 8),
                "newName",
                json!("a\nb"),
            ),
            "one line of text",
        ),
    ] {
        let e = client.request("textDocument/rename", params).unwrap_err();
        assert_eq!(e["code"], -32803, "RequestFailed: {e}");
        assert!(e["message"].as_str().unwrap().contains(why), "{e}");
    }
    for p in odd_positions(&uri, NAVIGATION) {
        let e = client
            .request("textDocument/prepareRename", p.clone())
            .unwrap_err();
        assert_eq!(e["code"], -32803, "{p}: {e}");
        assert!(
            e["message"]
                .as_str()
                .unwrap()
                .contains("nothing to rename here"),
            "{e}"
        );
        let e = client
            .request("textDocument/rename", with(p, "newName", json!("X")))
            .unwrap_err();
        assert_eq!(e["code"], -32803, "{e}");
    }
    for (method, p) in [
        ("textDocument/rename", on_go.clone()),
        (
            "textDocument/rename",
            with(on_go.clone(), "newName", json!(7)),
        ),
        (
            "textDocument/prepareRename",
            json!({"textDocument": {"uri": uri}}),
        ),
    ] {
        let e = client.request(method, p).unwrap_err();
        assert_eq!(e["code"], -32602, "{method}: {e}");
    }
    client.shutdown();
}

#[test]
fn folding_ranges_of_elements_and_comments() {
    let (mut client, dir) = start("folding");
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, NAVIGATION);
    let folds = |client: &mut Client| -> Vec<(u64, u64, Value)> {
        let answer = client
            .request(
                "textDocument/foldingRange",
                json!({"textDocument": {"uri": uri}}),
            )
            .unwrap();
        list(&answer)
            .iter()
            .map(|f| {
                (
                    f["startLine"].as_u64().unwrap(),
                    f["endLine"].as_u64().unwrap(),
                    f["kind"].clone(),
                )
            })
            .collect()
    };
    assert_eq!(
        folds(&mut client),
        [
            (0, 19, Value::Null),
            (1, 3, Value::Null),
            (6, 7, json!("comment")),
            (8, 18, Value::Null),
            (9, 12, Value::Null),
            (14, 17, Value::Null),
        ]
    );
    client.shutdown();
    // A client that wants at most three gets the outermost.
    let caps = json!({"textDocument": {"foldingRange": {"rangeLimit": 3}}});
    let (mut client, _) = Client::initialized(TMLC, &dir, caps, Value::Null);
    client.open(&uri, NAVIGATION);
    assert_eq!(
        folds(&mut client),
        [
            (0, 19, Value::Null),
            (1, 3, Value::Null),
            (6, 7, json!("comment"))
        ]
    );
    for p in [
        json!({}),
        json!({"textDocument": {"uri": "file:///nowhere.xml"}}),
    ] {
        let e = client.request("textDocument/foldingRange", p).unwrap_err();
        assert_eq!(e["code"], -32602, "{e}");
    }
    client.shutdown();
}

#[test]
fn workspace_symbols_of_every_mission_of_the_project() {
    let dir = dir("workspace-symbols");
    let project = dir_of(&dir, "project");
    std::fs::write(project.join("tml.toml"), "").unwrap();
    std::fs::create_dir_all(project.join("missions/more")).unwrap();
    std::fs::write(project.join("missions/imav.xml"), IMAV).unwrap();
    std::fs::write(project.join("missions/more/nav.xml"), NAVIGATION).unwrap();
    std::fs::write(
        project.join("missions/notes.xml"),
        "<notes><task name=\"Go\"/></notes>",
    )
    .unwrap();
    // Outside the project: not searched.
    std::fs::write(dir.join("outside.xml"), NAVIGATION).unwrap();
    let (mut client, _) = Client::initialized(TMLC, &dir, json!({}), Value::Null);
    let open = format!("{}/missions/more/nav.xml", url(&project));
    // The editor's text, not yet saved, wins over the file's.
    client.open(&open, &NAVIGATION.replace("\"Back\"", "\"Come back\""));
    let search = |client: &mut Client, query: &str| -> Vec<(String, String, String)> {
        let answer = client
            .request("workspace/symbol", json!({"query": query}))
            .unwrap();
        list(&answer)
            .iter()
            .map(|s| {
                let file = s["location"]["uri"]
                    .as_str()
                    .unwrap()
                    .rsplit('/')
                    .next()
                    .unwrap();
                let container = s["containerName"].as_str().unwrap_or("-");
                (
                    s["name"].as_str().unwrap().to_string(),
                    file.to_string(),
                    container.to_string(),
                )
            })
            .collect()
    };
    let s = |t: &str| t.to_string();
    assert_eq!(
        search(&mut client, "back"),
        [(s("Come back"), s("nav.xml"), s("-"))]
    );
    assert_eq!(
        search(&mut client, "survey/go"),
        [(s("Go"), s("nav.xml"), s("Survey"))]
    );
    // Names that start with the query first (none here), then those that hold it, by file
    // and position.
    let found = search(&mut client, "door");
    assert_eq!(
        found,
        [
            (s("Go to the door"), s("imav.xml"), s("Enter building")),
            (
                s("Enter through the door"),
                s("imav.xml"),
                s("Enter building")
            ),
            (
                s("Memorize where is the door"),
                s("imav.xml"),
                s("Enter building")
            ),
            (s("Return to the door"), s("imav.xml"), s("Exit building")),
            (
                s("Exit building through the door"),
                s("imav.xml"),
                s("Exit building")
            ),
        ]
    );
    let take = search(&mut client, "take off");
    assert_eq!(
        take.iter().map(|(n, _, _)| n.as_str()).collect::<Vec<_>>(),
        [
            "Take off at operating zone",
            "Take off to start the mission"
        ]
    );
    let events = search(&mut client, "found");
    assert!(
        events.contains(&(s("Item A found"), s("imav.xml"), s("event handling"))),
        "{events:?}"
    );
    assert_eq!(search(&mut client, "zzz"), []);
    let everything = search(&mut client, "");
    let files: std::collections::BTreeSet<&str> =
        everything.iter().map(|(_, f, _)| f.as_str()).collect();
    assert_eq!(
        files.into_iter().collect::<Vec<_>>(),
        ["imav.xml", "nav.xml"]
    );
    assert_eq!(everything.len(), 23 + 6, "{everything:#?}");
    // The same answer again: the order never depends on the file system.
    assert_eq!(search(&mut client, ""), everything);
    let e = client
        .request("workspace/symbol", json!({"query": 3}))
        .unwrap_err();
    assert_eq!(e["code"], -32602, "{e}");
    client.shutdown();

    // No tml.toml: the workspace folder.
    std::fs::remove_file(project.join("tml.toml")).unwrap();
    let (mut client, _) = Client::initialized(TMLC, &dir, json!({}), Value::Null);
    let found = search(&mut client, "come back");
    assert_eq!(found, []);
    let back: Vec<String> = search(&mut client, "back")
        .into_iter()
        .map(|(_, f, _)| f)
        .collect();
    assert_eq!(back, ["outside.xml", "nav.xml"]);
    client.shutdown();
}

#[test]
fn the_profile_comes_from_tml_toml_or_the_setting() {
    let dir = dir("profile");
    let project = dir.join("farm");
    std::fs::create_dir_all(project.join("fields")).unwrap();
    std::fs::write(project.join("sprayer.toml"), sprayer_profile()).unwrap();
    std::fs::write(project.join("tml.toml"), "profile = \"sprayer.toml\"\n").unwrap();
    let mission = SPRAY_MISSION;

    let (mut client, _) = Client::initialized(TMLC, &dir, json!({}), Value::Null);
    let inside = format!("{}/fields/m.xml", url(&project));
    let outside = mission_url(&dir, "m.xml");
    client.open(&inside, mission);
    assert!(!codes(&client.diagnostics(&inside, Some(1))).contains(&"TML0200".to_string()));
    client.open(&outside, mission);
    assert!(codes(&client.diagnostics(&outside, Some(1))).contains(&"TML0200".to_string()));
    client.shutdown();

    // The setting, for missions under no tml.toml; relative to the workspace root.
    std::fs::copy(project.join("sprayer.toml"), dir.join("sprayer.toml")).unwrap();
    let (mut client, _) =
        Client::initialized(TMLC, &dir, json!({}), json!({"profile": "sprayer.toml"}));
    client.open(&outside, mission);
    assert!(!codes(&client.diagnostics(&outside, Some(1))).contains(&"TML0200".to_string()));
    client.shutdown();
}

#[test]
fn a_broken_project_file_is_reported_on_it_and_the_built_in_profile_used() {
    let dir = dir("broken-project");
    std::fs::write(dir.join("tml.toml"), "profil = \"x.toml\"\n").unwrap();
    let (mut client, _) = Client::initialized(TMLC, &dir, json!({}), Value::Null);
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, SEARCH);
    assert_eq!(client.diagnostics(&uri, Some(1)), Vec::<Value>::new());
    let project = format!("{}/tml.toml", url(&dir));
    assert_eq!(codes(&client.diagnostics(&project, None)), ["TML1100"]);
    client.wait_for(|m| m["method"] == "window/showMessage");
    // Mended on disk and saved: the next check clears it.
    std::fs::write(dir.join("tml.toml"), "").unwrap();
    client.notify(
        "textDocument/didSave",
        json!({"textDocument": {"uri": project}}),
    );
    assert_eq!(client.diagnostics(&project, None), Vec::<Value>::new());
    client.shutdown();
}

#[test]
fn malformed_input_never_brings_the_server_down() {
    let (mut client, dir) = start("malformed");
    let frames: [&[u8]; 6] = [
        b"Content-Length: 9\r\n\r\nnot json!",
        b"Content-Length: 40\r\n\r\n{\"jsonrpc\":\"2.0\",\"id\":77,\"method\":false}",
        b"Content-Length: nine\r\n\r\n",
        b"Content-Length: 18446744073709551615\r\n\r\n",
        b"\r\n\r\n",
        b"Content-Length: 4\r\n\r\n\xff\xfe\x00\x01",
    ];
    for frame in frames {
        client.send_raw(frame);
    }
    let answered = client.wait_for(|m| m["id"] == 77);
    assert_eq!(answered["error"]["code"], -32600, "{answered}");
    // Parameters of the wrong shape, an unknown method, a document never opened.
    let bad = client
        .request("textDocument/hover", json!({"textDocument": 3}))
        .unwrap_err();
    assert_eq!(bad["code"], -32602);
    let unknown = client.request("tml/unknown", json!({})).unwrap_err();
    assert_eq!(unknown["code"], -32601);
    let closed = client
        .request(
            "textDocument/hover",
            json!({"textDocument": {"uri": "file:///nowhere.xml"}, "position": {"line": 0, "character": 0}}),
        )
        .unwrap_err();
    assert_eq!(closed["code"], -32602);
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": "file:///x", "version": 1}}),
    );
    // Binary junk as a mission, and positions far outside it.
    let mut junk = String::new();
    let mut state = 0x2545_f491_u32;
    for _ in 0..4096 {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        junk.push(char::from_u32(state % 0x3000).unwrap_or('\u{fffd}'));
    }
    let uri = mission_url(&dir, "junk.xml");
    client.open(&uri, &junk);
    assert!(!client.diagnostics(&uri, Some(1)).is_empty());
    for (line, character) in [(0, 0), (0, 100_000), (1_000_000, 5), (3, u32::MAX)] {
        let p = json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": character}});
        for method in [
            "textDocument/hover",
            "textDocument/completion",
            "textDocument/definition",
            "textDocument/documentHighlight",
        ] {
            client.request(method, p.clone()).expect(method);
        }
        let references = with(p.clone(), "context", json!({"includeDeclaration": true}));
        client
            .request("textDocument/references", references)
            .expect("references");
        for (method, p) in [
            ("textDocument/prepareRename", p.clone()),
            ("textDocument/rename", with(p, "newName", json!("X"))),
        ] {
            if let Err(e) = client.request(method, p) {
                assert_eq!(e["code"], -32803, "{method}: {e}");
            }
        }
    }
    client
        .request(
            "textDocument/foldingRange",
            json!({"textDocument": {"uri": uri}}),
        )
        .unwrap();
    client
        .request(
            "textDocument/documentSymbol",
            json!({"textDocument": {"uri": uri}}),
        )
        .unwrap();
    assert!(client.alive());
    assert_eq!(client.shutdown().code(), Some(0));
}

#[test]
fn a_client_that_vanishes_ends_the_server() {
    let (client, _) = start("vanish");
    let status = client.wait();
    assert!(!status.success());
}

/// `diagnostics.levels` sets levels per code as `tmlc -A`, `-W`, `-D` do: a code's own level wins
/// over the group's, an error cannot be lowered (named in a warning message), and fix all makes
/// no fix of an allowed code.
#[test]
fn levels_per_code_from_the_settings() {
    let dir = dir("levels");
    let levels = json!({"TML0206": "allow", "warnings": "deny", "TML0200": "allow"});
    let (mut client, _) = Client::initialized(
        TMLC,
        &dir,
        json!({}),
        json!({"diagnostics": {"levels": levels}}),
    );
    let warning = client.wait_for(|m| m["method"] == "window/showMessage");
    let message = warning["params"]["message"].as_str().unwrap();
    assert!(
        message.contains("`-A TML0200`: TML0200") && message.contains("is an error"),
        "{message}"
    );
    let uri = mission_url(&dir, "m.xml");
    let mission = "<mission name=\"m\">\n  <task name=\"t\"><action name=\"HOVER\"><argument name=\"duration\" value=\"2\"/></action></task>\n  <task name=\"u\"><action name=\"land\"/></task>\n</mission>\n";
    client.open(&uri, mission);
    let found = client.diagnostics(&uri, Some(1));
    assert_eq!(codes(&found), ["TML0205"], "{found:#?}");
    assert_eq!(found[0]["severity"], 1, "denied: an error");
    let actions = fix_all(&mut client, &uri);
    let edits = serde_json::to_string(&actions).unwrap();
    assert!(edits.contains("LAND") && !edits.contains("WAIT"), "{edits}");
    // Back to the codes' own levels.
    client.notify(
        "workspace/didChangeConfiguration",
        json!({"settings": {"tml": {}}}),
    );
    let found = client.diagnostics(&uri, Some(1));
    assert_eq!(codes(&found), ["TML0206", "TML0205"], "{found:#?}");
    assert!(found.iter().all(|d| d["severity"] == 2), "{found:#?}");
    client.shutdown();
}

#[test]
fn settings_change_in_flight_and_unknown_keys_are_named() {
    let dir = dir("settings");
    std::fs::write(dir.join("sprayer.toml"), sprayer_profile()).unwrap();
    let mission = SPRAY_MISSION;
    let (mut client, _) =
        Client::initialized(TMLC, &dir, json!({}), json!({"profil": "sprayer.toml"}));
    let warning = client.wait_for(|m| m["method"] == "window/showMessage");
    assert!(
        warning["params"]["message"]
            .as_str()
            .unwrap()
            .contains("`profil` is not a setting")
    );
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, mission);
    assert!(codes(&client.diagnostics(&uri, Some(1))).contains(&"TML0200".to_string()));
    // As VS Code sends it, with the editor's own keys beside ours: the mission is checked again.
    let settings = json!({"tml": {"profile": "sprayer.toml", "serverPath": "tmlc"}});
    client.notify(
        "workspace/didChangeConfiguration",
        json!({"settings": settings}),
    );
    assert!(!codes(&client.diagnostics(&uri, Some(1))).contains(&"TML0200".to_string()));
    // An empty table, as Neovim encodes it (`[]`): back to the built-in profile.
    client.notify(
        "workspace/didChangeConfiguration",
        json!({"settings": {"tml": []}}),
    );
    assert!(codes(&client.diagnostics(&uri, Some(1))).contains(&"TML0200".to_string()));
    // A TOML file the editor opens is not checked as a mission, and is answered with nothing.
    let toml = format!("{}/sprayer.toml", url(&dir));
    client.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": toml, "languageId": "toml", "version": 1, "text": "x = 1"}}),
    );
    let hover = json!({"textDocument": {"uri": toml}, "position": {"line": 0, "character": 0}});
    assert_eq!(
        client.request("textDocument/hover", hover).unwrap(),
        Value::Null
    );
    assert!(
        !client
            .seen
            .iter()
            .any(|m| m["params"]["uri"] == toml.as_str()),
        "{:#?}",
        client.seen
    );
    client.shutdown();
}

/// Typing on a 10,000-task mission: every keystroke's completion is answered while the changes
/// come, and the mission is checked once, at the pause, in its last version.
#[test]
fn typing_on_a_large_mission_answers_every_request_and_checks_once() {
    let dir = dir("large");
    let (mut client, _) = Client::initialized(TMLC, &dir, json!({}), json!({"debounceMs": 300}));
    let uri = mission_url(&dir, "large.xml");
    let text = generate::mission(10_000).text;
    client.open(&uri, &text);
    assert_eq!(client.diagnostics(&uri, Some(1)), Vec::<Value>::new());
    let start = position_of(&text, "<action name=\"");
    let at = |shift: u64| {
        let mut p = start.clone();
        p["character"] =
            json!(p["character"].as_u64().unwrap() + "<action name=\"".len() as u64 + shift);
        p
    };
    // Type "XY" at the front of the first action's name, one character a change, completing
    // after each.
    for (i, letter) in ["X", "Y"].iter().enumerate() {
        let version = 2 + i as i64;
        let p = at(i as u64);
        client.notify(
            "textDocument/didChange",
            json!({
                "textDocument": {"uri": uri, "version": version},
                "contentChanges": [{"range": {"start": p, "end": p}, "text": letter}],
            }),
        );
        let items = client
            .request(
                "textDocument/completion",
                json!({"textDocument": {"uri": uri}, "position": at(i as u64 + 1)}),
            )
            .unwrap();
        assert!(!list(&items["items"]).is_empty());
    }
    let found = client.diagnostics(&uri, Some(3));
    assert_eq!(codes(&found), ["TML0200"], "the action is now unknown");
    let earlier = client
        .seen
        .iter()
        .filter(|m| m["method"] == "textDocument/publishDiagnostics")
        .count();
    assert_eq!(earlier, 0, "version 2 was superseded before the pause");
    client.shutdown();
}

#[test]
fn a_broken_profile_is_reported_on_it_and_cleared_when_mended() {
    let dir = dir("broken-profile");
    std::fs::write(dir.join("tml.toml"), "profile = \"quad.toml\"\n").unwrap();
    std::fs::write(dir.join("quad.toml"), "[profile]\nname = \"quad\n").unwrap();
    let (mut client, _) = Client::initialized(TMLC, &dir, json!({}), Value::Null);
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, SEARCH);
    assert_eq!(client.diagnostics(&uri, Some(1)), Vec::<Value>::new());
    let project = format!("{}/tml.toml", url(&dir));
    let profile = format!("{}/quad.toml", url(&dir));
    let on_profile = client.diagnostics(&profile, None);
    assert_eq!(codes(&on_profile), ["TML0700"]);
    assert_eq!(
        on_profile[0]["range"]["start"]["line"], 1,
        "{on_profile:#?}"
    );
    assert_eq!(codes(&client.diagnostics(&project, None)), ["TML1101"]);
    // Mended on disk; the editor reports the change.
    std::fs::write(dir.join("quad.toml"), tml_compiler::profile::BUILTIN_SOURCE).unwrap();
    client.notify(
        "workspace/didChangeWatchedFiles",
        json!({"changes": [{"uri": profile, "type": 2}]}),
    );
    assert_eq!(client.diagnostics(&profile, None), Vec::<Value>::new());
    assert_eq!(client.diagnostics(&project, None), Vec::<Value>::new());
    client.shutdown();
}

/// The world a `tml.toml` names (or the `tml.world` setting) with errors: they are published
/// on the world file, the mission is checked without a world meanwhile, and once the world is
/// mended the mission is checked in it.
#[test]
fn a_broken_world_is_reported_on_it_and_the_mission_checked_without_one() {
    let dir = dir("broken-world");
    let broken_world =
        support::root().join("missions/broken/worlds/TML0905_start_in_the_pole.toml");
    let expected_line = {
        // The line of its `# expect: TML0905 "TEXT"`'s text, 0-based.
        let text = std::fs::read_to_string(&broken_world).unwrap();
        let annotations = Annotations::of_file(&broken_world, &["expect"]).unwrap();
        let quoted = &annotations.expectations()[0].text;
        text.lines()
            .skip(1)
            .position(|l| l.contains(quoted.as_str()))
            .unwrap() as u64
            + 1
    };
    std::fs::copy(&broken_world, dir.join("hall.toml")).unwrap();
    std::fs::write(dir.join("tml.toml"), "world = \"hall.toml\"\n").unwrap();
    // 0.05 m from the pole of the default world: TML1000 in it, nothing without a world.
    let mission = std::fs::read_to_string(
        support::root().join("missions/infeasible/TML1000_too_close_to_the_pole.xml"),
    )
    .unwrap();
    let (mut client, _) = Client::initialized(TMLC, &dir, json!({}), Value::Null);
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, &mission);
    assert_eq!(
        codes(&client.diagnostics(&uri, Some(1))),
        Vec::<String>::new()
    );
    let world = format!("{}/hall.toml", url(&dir));
    let on_world = client.diagnostics(&world, None);
    assert_eq!(codes(&on_world), ["TML0905"], "{on_world:#?}");
    assert_eq!(
        on_world[0]["range"]["start"]["line"], expected_line,
        "{on_world:#?}"
    );
    let project = format!("{}/tml.toml", url(&dir));
    assert_eq!(codes(&client.diagnostics(&project, None)), ["TML1101"]);
    client.wait_for(|m| m["method"] == "window/showMessage");
    // Mended on disk; the editor reports the change: cleared, and the mission is in the world.
    std::fs::copy(
        support::root().join("missions/default_world.toml"),
        dir.join("hall.toml"),
    )
    .unwrap();
    client.notify(
        "workspace/didChangeWatchedFiles",
        json!({"changes": [{"uri": world, "type": 2}]}),
    );
    assert_eq!(client.diagnostics(&world, None), Vec::<Value>::new());
    assert_eq!(client.diagnostics(&project, None), Vec::<Value>::new());
    assert_eq!(codes(&client.diagnostics(&uri, Some(1))), ["TML1000"]);
    client.shutdown();

    // The setting, under no tml.toml: the same, with a message naming the setting.
    std::fs::remove_file(dir.join("tml.toml")).unwrap();
    std::fs::copy(&broken_world, dir.join("hall.toml")).unwrap();
    let (mut client, _) = Client::initialized(TMLC, &dir, json!({}), json!({"world": "hall.toml"}));
    client.open(&uri, &mission);
    assert_eq!(
        codes(&client.diagnostics(&uri, Some(1))),
        Vec::<String>::new()
    );
    assert_eq!(codes(&client.diagnostics(&world, None)), ["TML0905"]);
    let message = client.wait_for(|m| m["method"] == "window/showMessage");
    let text = message["params"]["message"].as_str().unwrap();
    assert!(
        text.contains("tml.world") && text.contains("has errors"),
        "{text}"
    );
    client.shutdown();
}

/// The `debounceMs` setting measured: set far above the default (150 ms), no check is published
/// before it has passed since the last change (a change meanwhile starts it again), and the
/// check of the last version comes after it. Only lower bounds are asserted: a slow machine
/// publishes later, never earlier.
#[test]
fn diagnostics_wait_for_the_debounce_setting_after_the_last_change() {
    use std::time::{Duration, Instant};
    let debounce = Duration::from_millis(1500);
    let dir = dir("debounce-measured");
    let (mut client, _) = Client::initialized(
        TMLC,
        &dir,
        json!({}),
        json!({"debounceMs": debounce.as_millis() as u64}),
    );
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, SEARCH);
    assert_eq!(client.diagnostics(&uri, Some(1)), Vec::<Value>::new());
    let text = broken("TML0200_unknown_action.xml");
    let change = |client: &mut Client, version: i64| {
        client.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [{"text": text}]}),
        );
        Instant::now()
    };
    let first = change(&mut client, 2);
    std::thread::sleep(debounce * 2 / 5);
    let last = change(&mut client, 3);
    let published = client.wait_for(|m| {
        m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri.as_str()
    });
    let after_last = last.elapsed();
    assert_eq!(
        published["params"]["version"], 3,
        "the first check after the changes is the last version's"
    );
    assert!(
        after_last >= debounce,
        "published {after_last:?} after the last change, before the {debounce:?} debounce"
    );
    assert!(first.elapsed() >= debounce + debounce * 2 / 5);
    assert!(
        codes(published["params"]["diagnostics"].as_array().unwrap()).contains(&"TML0200".into())
    );
    client.shutdown();
}

/// A small deterministic generator (xorshift64*).
struct Gen(u64);

impl Gen {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 33) as usize % n.max(1)
    }
}

/// A position in `text` at a character boundary, or past the end of its line or of the text,
/// which the protocol says to clamp.
fn random_position(g: &mut Gen, text: &str) -> (Value, usize) {
    let lines: Vec<&str> = text.split('\n').collect();
    let line = g.below(lines.len() + 1);
    if line == lines.len() {
        let p = json!({"line": line + g.below(3), "character": g.below(5)});
        return (p, text.len());
    }
    let start: usize = lines[..line].iter().map(|l| l.len() + 1).sum();
    let chars: Vec<(usize, char)> = lines[line].char_indices().collect();
    let k = g.below(chars.len() + 2);
    let (byte, units) = if k >= chars.len() {
        let units: usize = lines[line].chars().map(char::len_utf16).sum();
        (lines[line].len(), units + (k - chars.len()) * 7)
    } else {
        let units: usize = lines[line][..chars[k].0].chars().map(char::len_utf16).sum();
        (chars[k].0, units)
    };
    (json!({"line": line, "character": units}), start + byte)
}

/// Random incremental edits (insertions, deletions, replacements with multi-byte text, ranges
/// past the ends), each followed by a request at a random place: the server stays up, answers
/// every request, and its diagnostics for the last version are those of the text the client
/// holds, so its copy of the document never drifted.
#[test]
fn random_edits_keep_the_servers_text_in_step() {
    let (mut client, dir) = start("random-edits");
    let uri = mission_url(&dir, "m.xml");
    let mut text = SEARCH.to_string();
    client.open(&uri, &text);
    client.diagnostics(&uri, Some(1));
    let pieces = [
        "",
        "a",
        "é",
        "🚁",
        "<",
        ">",
        "\"",
        "<task name=\"ñ\">",
        "</task>",
        "\n",
        "  ",
        "GO_TO",
        "<action name=\"LAND\"/>",
        "&amp;",
        "\u{0}",
        "日本",
    ];
    let mut g = Gen(0x5eed_1234_abcd_0001);
    let methods = [
        "textDocument/hover",
        "textDocument/completion",
        "textDocument/definition",
        "textDocument/codeAction",
        "textDocument/documentSymbol",
        "textDocument/references",
        "textDocument/documentHighlight",
        "textDocument/prepareRename",
        "textDocument/rename",
        "textDocument/foldingRange",
    ];
    for version in 2..=300 {
        let (a, a_byte) = random_position(&mut g, &text);
        let (b, b_byte) = random_position(&mut g, &text);
        let ((start, start_byte), (end, end_byte)) = if a_byte <= b_byte {
            ((a, a_byte), (b, b_byte))
        } else {
            ((b, b_byte), (a, a_byte))
        };
        // Keep edits local, so that the mission stays a mission most of the time.
        let end_byte = if end_byte - start_byte > 200 {
            start_byte
        } else {
            end_byte
        };
        let end = if end_byte == start_byte {
            start.clone()
        } else {
            end
        };
        let new = pieces[g.below(pieces.len())];
        client.notify(
            "textDocument/didChange",
            json!({
                "textDocument": {"uri": uri, "version": version},
                "contentChanges": [{"range": {"start": start, "end": end}, "text": new}],
            }),
        );
        text.replace_range(start_byte..end_byte, new);
        let (p, _) = random_position(&mut g, &text);
        let method = methods[g.below(methods.len())];
        let at = json!({"textDocument": {"uri": uri}, "position": p});
        let params = match method {
            "textDocument/documentSymbol" | "textDocument/foldingRange" => {
                json!({"textDocument": {"uri": uri}})
            }
            "textDocument/codeAction" => json!({
                "textDocument": {"uri": uri},
                "range": {"start": p, "end": p},
                "context": {"diagnostics": []},
            }),
            "textDocument/references" => with(at, "context", json!({"includeDeclaration": true})),
            "textDocument/rename" => with(at, "newName", json!("Renamed")),
            _ => at,
        };
        match client.request(method, params) {
            Ok(_) => {}
            // Refused: nothing to rename there, or a rename that would change a meaning.
            Err(e) if method.contains("ename") && e["code"] == -32803 => {}
            Err(e) => panic!("{method}: {e}"),
        }
        if version % 50 == 0 {
            let n = assert_in_step(&mut client, &uri, version, &text);
            println!("after {} edits: {n} diagnostics, in step", version - 1);
        }
    }
    client.shutdown();
}

/// The diagnostics published for `version` are those of `text`, code by code and line by line;
/// how many there are.
fn assert_in_step(client: &mut Client, uri: &str, version: i64, text: &str) -> usize {
    let got = published(&client.diagnostics(uri, Some(version)));
    let want = expected(text);
    assert_eq!(got, want, "version {version}:\n{text}");
    got.len()
}

#[test]
fn attribute_names_complete_with_their_quotes_for_clients_that_take_snippets() {
    let dir = dir("snippets");
    let caps =
        json!({"textDocument": {"completion": {"completionItem": {"snippetSupport": true}}}});
    let text =
        "<mission name=\"m\">\n  <task name=\"t\">\n    <condition par/>\n  </task>\n</mission>\n";
    let item = |client: &mut Client, uri: &str| {
        let items = client
            .request("textDocument/completion", at(uri, text, "par/>", 3))
            .unwrap();
        list(&items["items"])
            .into_iter()
            .find(|i| i["label"] == "parameter")
            .unwrap_or_else(|| panic!("{items:#}"))
    };
    let (mut client, _) = Client::initialized(TMLC, &dir, caps, Value::Null);
    let uri = mission_url(&dir, "m.xml");
    client.open(&uri, text);
    let snippet = item(&mut client, &uri);
    assert_eq!(snippet["textEdit"]["newText"], "parameter=\"$1\"");
    assert_eq!(snippet["insertTextFormat"], 2);
    client.shutdown();
    let (mut client, _) = Client::initialized(TMLC, &dir, json!({}), Value::Null);
    client.open(&uri, text);
    let plain = item(&mut client, &uri);
    assert_eq!(plain["textEdit"]["newText"], "parameter");
    assert!(plain["insertTextFormat"].is_null());
    client.shutdown();
}

/// A mission laid out by hand: a skill after a condition, odd indentation, single quotes, an
/// empty element spelt with a closing tag, a comment, CRLF kept through formatting.
const MESSY: &str = "<mission name='Messy'>\n<task name=\"Survey\">\n      <condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" comparison=\"greater_than\" value=\"30\"/>\n  <skill name=\"AVOID_OBSTACLES\"/>\n <!-- the first leg -->\n        <task name=\"Go\"><action name=\"TAKE_OFF\"></action></task>\n<task name=\"Back\"><action name=\"LAND\"/></task>\n</task>\n</mission>\n";

#[test]
fn formatting_gives_what_tmlc_fmt_gives() {
    let (mut client, dir) = start("formatting");
    for (name, text) in [
        ("m.xml", MESSY.to_string()),
        ("crlf.xml", MESSY.replace('\n', "\r\n")),
    ] {
        let uri = mission_url(&dir, name);
        client.open(&uri, &text);
        let options = json!({"tabSize": 8, "insertSpaces": false});
        let edits = client
            .request(
                "textDocument/formatting",
                json!({"textDocument": {"uri": uri}, "options": options}),
            )
            .unwrap();
        let formatted = apply_edits(&text, &list(&edits));
        // The canonical layout whatever the client's options say, as `tmlc fmt` writes it.
        assert_eq!(formatted, format::format(&text).unwrap(), "{name}");
        assert_ne!(formatted, text);
        // Only what changes is edited: the closing line of the mission stays.
        let last = text.matches('\n').count() as u64 - 1;
        assert!(
            list(&edits)
                .iter()
                .all(|e| e["range"]["end"]["line"].as_u64().unwrap() <= last
                    && e["range"]["start"]["line"].as_u64().unwrap() < last),
            "{edits}"
        );
        // Formatted already: nothing to change.
        client.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": 2},
                   "contentChanges": [{"text": formatted}]}),
        );
        let again = client
            .request(
                "textDocument/formatting",
                json!({"textDocument": {"uri": uri}, "options": options}),
            )
            .unwrap();
        assert_eq!(list(&again), Vec::<Value>::new());
    }
    // Range formatting: the elements the range covers, laid out at their depth; the rest stays.
    let uri = mission_url(&dir, "range.xml");
    client.open(&uri, MESSY);
    let at = position_of(MESSY, "<task name=\"Back\">");
    let edits = client
        .request(
            "textDocument/rangeFormatting",
            json!({"textDocument": {"uri": uri}, "range": {"start": at, "end": at},
                   "options": {"tabSize": 2, "insertSpaces": true}}),
        )
        .unwrap();
    let ranged = apply_edits(MESSY, &list(&edits));
    let start = MESSY.find("<task name=\"Back\">").unwrap();
    let span = Span::new(start, start);
    let expected = tml_compiler::fix::apply(MESSY, &format::format_range(MESSY, span).unwrap());
    assert_eq!(ranged, expected);
    assert!(
        ranged.contains("\n    <task name=\"Back\">\n      <action name=\"LAND\"/>\n    </task>\n"),
        "{ranged}"
    );
    assert!(
        ranged.contains("      <condition parameter"),
        "the rest is left: {ranged}"
    );
    // Not well-formed XML: refused with the reason, the text left to the author.
    let broken = mission_url(&dir, "broken.xml");
    client.open(&broken, "<mission name=\"m\"><task name=\"a\"></mission>\n");
    let e = client
        .request(
            "textDocument/formatting",
            json!({"textDocument": {"uri": broken}, "options": {"tabSize": 2, "insertSpaces": true}}),
        )
        .unwrap_err();
    assert_eq!(e["code"], -32803, "{e}");
    assert!(e["message"].as_str().unwrap().contains("TML0013"), "{e}");
    for (method, p) in [
        ("textDocument/formatting", json!({})),
        (
            "textDocument/rangeFormatting",
            json!({"textDocument": {"uri": uri}}),
        ),
        (
            "textDocument/formatting",
            json!({"textDocument": {"uri": "file:///nowhere.xml"}, "options": {"tabSize": 2, "insertSpaces": true}}),
        ),
    ] {
        let e = client.request(method, p).unwrap_err();
        assert_eq!(e["code"], -32602, "{method}: {e}");
    }
    assert!(client.alive());
    client.shutdown();
}
