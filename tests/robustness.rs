//! Robustness of the front end on hostile and broken input.
//!
//! Properties, each over a few hundred generated inputs (raise the count with the environment
//! variable `TML_FUZZ_CASES`, see `docs/fuzzing.md`):
//! - arbitrary bytes and arbitrary XML-ish text never panic (the bytes mostly text, so that
//!   they get past the UTF-8 check, which a test measures);
//! - random mutations of the real missions in `missions/` never panic, and every span of every
//!   diagnostic (primary, labels, suggestion edits) lies within the input on character
//!   boundaries, and both renderers accept them;
//! - random well-formed TML-ish trees (TML's elements, the built-in profile's vocabulary, junk)
//!   never panic, give diagnostics sorted by position, the same diagnostics on a second run, and
//!   a mission exactly when there is no error.
//!
//! And fixed hostile inputs: 100 000 nested tasks (TML0006, no stack overflow), huge attribute
//! counts (TML0012), a billion-laughs DOCTYPE (TML0004, nothing expanded), and bounds on the
//! memory the tree and the whole check take for a large mission.

use proptest::prelude::*;
use proptest::sample::Index;
use proptest::strategy::ValueTree;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::OnceLock;
use tml_compiler::check::{self, Checked};
use tml_compiler::limits::InputLimits;
use tml_compiler::mission::{Comparison, Mode};
use tml_compiler::profile::{ArgType, LabelUse, ParamType, Profile};
use tml_compiler::render::{self, SourceFile};
use tml_compiler::syntax::{self, Attribute, Element};
use tml_test_support::{generate, invariants};

// ---- Measuring memory ---------------------------------------------------------------------------

/// The system allocator, counting the bytes each thread has live and the peak since a reset, so
/// that a test can bound the memory one call takes while other tests run on other threads.
struct Counting;

thread_local! {
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn note_allocation(delta: isize) {
    let _ = LIVE.try_with(|live| {
        let now = live.get() + delta;
        live.set(now);
        let _ = PEAK.try_with(|peak| peak.set(peak.get().max(now)));
    });
}

// SAFETY: every call is forwarded to the system allocator unchanged; only counters are kept.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            note_allocation(layout.size() as isize);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        note_allocation(-(layout.size() as isize));
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            note_allocation(layout.size() as isize);
        }
        p
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            note_allocation(new_size as isize - layout.size() as isize);
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Runs `f` and gives its result and the most heap it had live at once, beyond what was live
/// before, on this thread.
fn peak_heap<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = LIVE.with(Cell::get);
    PEAK.with(|peak| peak.set(before));
    let out = f();
    let peak = PEAK.with(Cell::get);
    (out, (peak - before).max(0) as usize)
}

// ---- Shared helpers -----------------------------------------------------------------------------

fn profile() -> &'static Profile {
    static PROFILE: OnceLock<Profile> = OnceLock::new();
    PROFILE.get_or_init(Profile::builtin)
}

/// Cases per property: `default`, or `TML_FUZZ_CASES` when set (for long runs).
fn cases(default: u32) -> u32 {
    std::env::var("TML_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn config(default: u32) -> ProptestConfig {
    ProptestConfig {
        cases: cases(default),
        // Shrinking a failure of a big input can take long; a few thousand steps are plenty.
        max_shrink_iters: 4096,
        ..ProptestConfig::default()
    }
}

/// The real missions shipped in `missions/`.
fn missions() -> &'static [Vec<u8>] {
    static MISSIONS: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    MISSIONS.get_or_init(|| {
        let dir = tml_test_support::root().join("missions");
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
            .map(|entry| entry.unwrap().path())
            .filter(|path| path.extension().is_some_and(|e| e == "xml"))
            .collect();
        files.sort();
        let missions: Vec<Vec<u8>> = files.iter().map(|p| std::fs::read(p).unwrap()).collect();
        assert!(!missions.is_empty(), "missions/ holds real missions");
        missions
    })
}

/// The shared invariants, and that each JSON line is a diagnostic object.
fn assert_sane(input: &[u8], checked: &Checked) -> Result<(), TestCaseError> {
    if let Some(violation) = invariants::violation(input, checked, profile()) {
        return Err(TestCaseError::fail(violation));
    }
    if let Ok(text) = std::str::from_utf8(input) {
        let file = SourceFile {
            name: "fuzz.xml",
            text,
        };
        for line in render::json_line(&file, &checked.diagnostics).lines() {
            let value: serde_json::Value = serde_json::from_str(line).unwrap();
            prop_assert!(value["code"].as_str().is_some_and(|c| c.starts_with("TML")));
        }
    }
    Ok(())
}

fn check(input: &[u8]) -> Checked {
    check::check_bytes(input, profile(), &InputLimits::default())
}

fn codes_of(checked: &Checked) -> Vec<String> {
    checked
        .diagnostics
        .iter()
        .map(|d| d.code.to_string())
        .collect()
}

// ---- (a) Arbitrary input ------------------------------------------------------------------------

/// One of XML's significant characters, TML's words and a little Unicode.
fn xmlish_piece() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(vec![
            "<", ">", "/", "\"", "'", "=", "&", ";", "!", "?", "-", " ", "\n", "<!--", "-->",
            "<![CDATA[", "]]>", "<?", "?>", "<!DOCTYPE", "<!ENTITY", "&amp;", "&lt;", "&#", "&#x",
            "&#233;", "&#0;", "&#xD800;", "é", "😀", "\u{0}", "\u{feff}",
        ])
        .prop_map(String::from),
        3 => prop::sample::select(vec![
            "mission", "task", "action", "argument", "event_handling", "event", "condition",
            "termination", "skill", "repeat", "behavior", "ending", "name", "value", "label",
            "mode", "currentTask", "parameter", "comparison", "times", "WAIT", "GO_TO_POINT",
            "coordinates", "(1, 2, 3)", "yes", "known",
        ])
        .prop_map(String::from),
        1 => "[a-z0-9 ]{1,4}",
    ]
}

/// Text made of XML's significant characters, TML's words and a little Unicode.
fn xmlish_text() -> impl Strategy<Value = String> {
    prop::collection::vec(xmlish_piece(), 0..96).prop_map(|v| v.concat())
}

/// Arbitrary input that is mostly text: raw random bytes almost never decode as UTF-8
/// (TML0003), so they test little past the decoder. One case in eight is raw bytes; the others
/// are any characters mixed with XML-ish pieces, as they come, inside a `<mission>` element, or
/// escaped as its text (well-formed, so that the checker reads it), and in one case in four a
/// stray byte or two (which may break the encoding).
fn arbitrary_bytes() -> impl Strategy<Value = Vec<u8>> {
    let chars = prop_oneof![
        3 => xmlish_piece(),
        2 => any::<char>().prop_map(String::from),
    ];
    let strays = prop_oneof![
        3 => Just(Vec::new()),
        1 => prop::collection::vec((any::<Index>(), any::<u8>()), 1..3),
    ];
    let text = (prop::collection::vec(chars, 0..128), 0..3u8, strays).prop_map(
        |(pieces, shape, strays)| {
            let body = pieces.concat();
            let text = match shape {
                0 => body,
                1 => format!("<mission name=\"m\">{body}</mission>"),
                _ => {
                    let escaped = body.replace('&', "&amp;").replace('<', "&lt;");
                    format!("<mission name=\"m\">{escaped}</mission>")
                }
            };
            let mut bytes = text.into_bytes();
            for (at, byte) in strays {
                let i = at.index(bytes.len() + 1);
                bytes.insert(i, byte);
            }
            bytes
        },
    );
    prop_oneof![
        1 => prop::collection::vec(any::<u8>(), 0..1024),
        7 => text,
    ]
}

proptest! {
    #![proptest_config(config(512))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in arbitrary_bytes()) {
        let checked = check(&bytes);
        assert_sane(&bytes, &checked)?;
    }

    #[test]
    fn arbitrary_xmlish_text_never_panics(text in xmlish_text()) {
        let checked = check(text.as_bytes());
        assert_sane(text.as_bytes(), &checked)?;
    }
}

/// How far checking an input got: refused as not UTF-8, refused as not well-formed XML (or
/// another problem of the file as a whole), or read into elements the checker looked at.
fn stage(checked: &Checked) -> &'static str {
    let codes: Vec<u16> = checked.diagnostics.iter().map(|d| d.code.0).collect();
    if codes.contains(&3) {
        "not UTF-8"
    } else if codes.iter().any(|&c| c < 100 && c != 9) {
        "not XML"
    } else {
        "checked"
    }
}

/// What `arbitrary_bytes_never_panic` draws gets past the first check: over a thousand inputs,
/// most decode as UTF-8 and some are well-formed enough to reach the checker, where raw random
/// bytes almost never decode.
#[test]
fn arbitrary_input_gets_past_the_utf8_check() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut tally = |strategy: &dyn Fn(&mut proptest::test_runner::TestRunner) -> Vec<u8>| {
        let mut by = std::collections::BTreeMap::new();
        for _ in 0..1000 {
            *by.entry(stage(&check(&strategy(&mut runner)))).or_insert(0) += 1;
        }
        by
    };
    let drawn = tally(&|r| arbitrary_bytes().new_tree(r).unwrap().current());
    let raw = tally(&|r| {
        prop::collection::vec(any::<u8>(), 0..1024)
            .new_tree(r)
            .unwrap()
            .current()
    });
    eprintln!("how far 1000 drawn inputs got: {drawn:?}; 1000 raw ones: {raw:?}");
    let at = |by: &std::collections::BTreeMap<&str, usize>, k| by.get(k).copied().unwrap_or(0);
    assert!(at(&drawn, "not UTF-8") <= 400, "{drawn:?}");
    assert!(at(&drawn, "checked") >= 150, "{drawn:?}");
    assert!(at(&raw, "not UTF-8") >= 950, "{raw:?}");
}

// ---- (b) Mutations of real missions -------------------------------------------------------------

#[derive(Clone, Debug)]
enum Mutation {
    /// Flips one bit of one byte.
    Flip(Index, u8),
    /// Overwrites one byte with one of XML's significant characters.
    Replace(Index, u8),
    /// Inserts a snippet.
    Insert(Index, &'static str),
    /// Deletes up to that many bytes.
    Delete(Index, usize),
    /// Cuts the file there.
    Truncate(Index),
    /// Copies a slice (start, length) to another place.
    Duplicate(Index, usize, Index),
}

const SNIPPETS: &[&str] = &[
    "<",
    ">",
    "/",
    "\"",
    "'",
    "=",
    "&",
    ";",
    "</",
    "/>",
    "<!--",
    "-->",
    "<![CDATA[x]]>",
    "<?pi x?>",
    "<!DOCTYPE m [<!ENTITY e \"x\">]>",
    "&e;",
    "&lt;",
    "&#233;",
    "&#x1F600;",
    "&#xD800;",
    "é",
    "😀",
    "\u{0}",
    " ",
    "\n",
    "text",
    "<task name=\"x\">",
    "</task>",
    "<task name=\"Go to corner A\"><action name=\"WAIT\"/></task>",
    "<action name=\"FLIP\"/><argument name=\"direction\" value=\"back\"/>",
    "<argument name=\"coordinates\" label=\"nowhere\"/>",
    "<condition currentTask=\"Stabilize\"/>",
    "<termination mode=\"JUMP_TO_TASK\" task=\"Land\"/>",
    " name=\"dup\"",
    " label=\"90\"",
    " value=\"[1, 2, 3]\"",
    "<mission name=\"second\"/>",
    "<macro_task name=\"m\"/>",
    "<behavior name=\"avoidingObstacles\"/>",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    let significant = prop::sample::select(b"<>/\"'=&;!? \n-".to_vec());
    prop_oneof![
        2 => (any::<Index>(), 0u8..8).prop_map(|(at, bit)| Mutation::Flip(at, bit)),
        3 => (any::<Index>(), significant).prop_map(|(at, b)| Mutation::Replace(at, b)),
        4 => (any::<Index>(), prop::sample::select(SNIPPETS))
            .prop_map(|(at, s)| Mutation::Insert(at, s)),
        2 => (any::<Index>(), 1usize..64).prop_map(|(at, n)| Mutation::Delete(at, n)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
        2 => (any::<Index>(), 1usize..256, any::<Index>())
            .prop_map(|(from, n, to)| Mutation::Duplicate(from, n, to)),
    ]
}

fn position(at: &Index, len: usize) -> usize {
    if len == 0 { 0 } else { at.index(len + 1) }
}

fn mutate(mut bytes: Vec<u8>, mutations: &[Mutation]) -> Vec<u8> {
    for m in mutations {
        let len = bytes.len();
        match m {
            Mutation::Flip(at, bit) => {
                if len > 0 {
                    bytes[at.index(len)] ^= 1 << bit;
                }
            }
            Mutation::Replace(at, b) => {
                if len > 0 {
                    bytes[at.index(len)] = *b;
                }
            }
            Mutation::Insert(at, snippet) => {
                let at = position(at, len);
                bytes.splice(at..at, snippet.bytes());
            }
            Mutation::Delete(at, n) => {
                let at = position(at, len);
                bytes.drain(at..(at + n).min(len));
            }
            Mutation::Truncate(at) => bytes.truncate(position(at, len)),
            Mutation::Duplicate(from, n, to) => {
                let from = position(from, len);
                let slice = bytes[from..(from + n).min(len)].to_vec();
                let to = position(to, len);
                bytes.splice(to..to, slice);
            }
        }
    }
    bytes
}

proptest! {
    #![proptest_config(config(512))]

    #[test]
    fn mutated_missions_never_panic_and_spans_are_sane(
        which in any::<Index>(),
        mutations in prop::collection::vec(mutation(), 1..8),
    ) {
        let original = which.get(missions());
        let bytes = mutate(original.clone(), &mutations);
        let checked = check(&bytes);
        assert_sane(&bytes, &checked)?;
    }
}

// ---- (c) Generated well-formed trees ------------------------------------------------------------

/// A decision stream, read like Hypothesis's: each choice takes one byte; once the stream is
/// exhausted every choice is 0, which always means the simplest thing (stop, the usual form), so
/// that proptest's shrinking of the bytes shrinks the tree.
struct Choices<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Choices<'_> {
    fn pick(&mut self, n: usize) -> usize {
        let b = self.bytes.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        if n == 0 { 0 } else { b as usize % n }
    }

    /// True about once in `n`.
    fn one_in(&mut self, n: usize) -> bool {
        self.pick(n) == n - 1
    }

    fn select<'v>(&mut self, options: &[&'v str]) -> &'v str {
        options[self.pick(options.len())]
    }
}

/// Words from the built-in profile (names, aliases, legacy names, enumeration values) and from
/// the language (comparisons, modes), for attribute values.
struct Vocabulary {
    actions: Vec<String>,
    arguments: Vec<String>,
    skills: Vec<String>,
    parameters: Vec<String>,
    words: Vec<String>,
    comparisons: Vec<&'static str>,
    modes: Vec<&'static str>,
}

fn vocabulary() -> &'static Vocabulary {
    static VOCABULARY: OnceLock<Vocabulary> = OnceLock::new();
    VOCABULARY.get_or_init(|| {
        let p = profile();
        let mut v = Vocabulary {
            actions: Vec::new(),
            arguments: Vec::new(),
            skills: Vec::new(),
            parameters: Vec::new(),
            words: Vec::new(),
            comparisons: Comparison::ALL
                .iter()
                .map(|(_, s)| *s)
                .chain(OTHER_COMPARISONS.iter().copied())
                .collect(),
            modes: Mode::ALL
                .iter()
                .map(|(_, s)| *s)
                .chain(OTHER_MODES.iter().copied())
                .collect(),
        };
        for a in &p.actions {
            v.actions.push(a.name.clone());
            v.actions.extend(a.aliases.iter().cloned());
            v.actions.extend(a.legacy.iter().map(|l| l.name.clone()));
            for arg in &a.arguments {
                v.arguments.push(arg.name.clone());
                v.arguments.extend(arg.aliases.iter().cloned());
                v.arguments
                    .extend(arg.legacy.iter().map(|l| l.name.clone()));
                v.words.extend(arg.values.iter().cloned());
                if let Some(default) = &arg.default {
                    v.words.push(default.clone());
                }
                if arg.ty == ArgType::Point {
                    v.words.push("(1, 2, 3)".to_string());
                }
            }
        }
        for s in &p.skills {
            v.skills.push(s.name.clone());
            v.skills.extend(s.aliases.iter().cloned());
            v.skills.extend(s.legacy.iter().cloned());
        }
        for q in &p.parameters {
            v.parameters.push(q.name.clone());
            v.parameters.extend(q.aliases.iter().cloned());
            v.parameters.extend(q.legacy.iter().map(|l| l.name.clone()));
            v.words.extend(q.values.iter().cloned());
        }
        v
    })
}

const ELEMENTS: &[&str] = &[
    "mission",
    "task",
    "skill",
    "behavior",
    "repeat",
    "condition",
    "action",
    "argument",
    "event_handling",
    "event",
    "termination",
    "ending",
];
const JUNK_ELEMENTS: &[&str] = &["tsk", "Task", "foo", "actions", "macro_task", "task_tree"];
const TASK_NAMES: &[&str] = &["A", "B", "C", "Stabilize", "Take off", "a", " A ", "B/C"];
const PATHS: &[&str] = &[
    "A",
    "B",
    "A/B",
    "a/b",
    "A / B / C",
    "Stabilize",
    "stabilize",
    "X",
    "",
    "/",
    "A//B",
];
const LABELS: &[&str] = &["home", "start", "Home", "90", "yes", "(1, 2, 3)", " home "];
/// Spellings the language does not have, next to the ones it does (from `Comparison::ALL` and
/// `Mode::ALL`): `known` and D0's `less`, case variants, junk.
const OTHER_COMPARISONS: &[&str] = &["known", "less", "Equal", "bigger"];
const OTHER_MODES: &[&str] = &["next_task", "STOP"];
const NUMBERS: &[&str] = &[
    "0",
    "1",
    "2",
    "-1",
    "2.5",
    "-0.5",
    "1e3",
    "1e400",
    "+7",
    "90",
    "360",
    "361",
    "100",
    "inf",
    "NaN",
    "0x10",
    "1,5",
    "",
    " 3 ",
    "4294967296",
];
const POINTS: &[&str] = &[
    "(1, 2, 3)",
    "(0,0,0)",
    "( -1.5 , 2e1 , 3 )",
    "[1, 2, 3]",
    "(1, 2)",
    "(1, 2, 3, 4)",
    "(a, b, c)",
    "1, 2, 3",
    "(1, 2, 3",
];
const BOOLS: &[&str] = &["yes", "no", "YES", "No", "true", "false", "maybe"];
const JUNK: &[&str] = &[
    "",
    "   ",
    "é😀",
    "x\ty",
    "&amp;&lt;&gt;&quot;&apos;",
    "&#233;&#x1F600;",
    "<>",
    "\"",
    "name",
];
const JUNK_ATTRIBUTES: &[&str] = &["foo", "Name", "nme", "vale", "macro_task", "belief", "id"];

fn vocabulary_word(c: &mut Choices, words: &[String]) -> String {
    let word = &words[c.pick(words.len())];
    match c.pick(6) {
        4 => word.to_lowercase(),
        5 => format!(" {}", word.replace('_', " ")),
        _ => word.clone(),
    }
}

/// The kinds of value an argument or a parameter takes.
#[derive(Clone, Copy)]
enum Kind {
    Number,
    Point,
    Enum,
    Bool,
    Text,
    Set,
    Task,
}

fn argument_kind(ty: ArgType) -> Kind {
    match ty {
        ArgType::Number | ArgType::Integer => Kind::Number,
        ArgType::Point => Kind::Point,
        ArgType::Enum => Kind::Enum,
        ArgType::Bool => Kind::Bool,
        ArgType::Text => Kind::Text,
    }
}

fn parameter_kind(ty: ParamType) -> Kind {
    match ty {
        ParamType::Number => Kind::Number,
        ParamType::Set => Kind::Set,
        ParamType::Enum => Kind::Enum,
        ParamType::Bool => Kind::Bool,
        ParamType::Task => Kind::Task,
    }
}

/// A value of the kind, usually right, sometimes of another kind or junk.
fn typed_value(c: &mut Choices, kind: Kind, words: &[String]) -> String {
    if c.one_in(6) {
        return match c.pick(4) {
            0 => c.select(NUMBERS).to_string(),
            1 => c.select(POINTS).to_string(),
            2 => c.select(BOOLS).to_string(),
            _ => c.select(JUNK).to_string(),
        };
    }
    match kind {
        Kind::Number | Kind::Set => c.select(NUMBERS).to_string(),
        Kind::Point => c.select(POINTS).to_string(),
        Kind::Bool => c.select(BOOLS).to_string(),
        Kind::Task => c.select(PATHS).to_string(),
        Kind::Enum if !words.is_empty() && !c.one_in(6) => vocabulary_word(c, words),
        Kind::Enum => "sideways".to_string(),
        Kind::Text => c.select(TASK_NAMES).to_string(),
    }
}

/// The comparisons that fit a parameter's kind, and sometimes any.
fn comparison(c: &mut Choices, kind: Kind) -> String {
    let fitting: &[&str] = match kind {
        Kind::Number => &[
            "less than",
            "greater than",
            "equal",
            "not equal to",
            "less than or equal to",
            "greater than or equal to",
        ],
        Kind::Set => &["includes", "equal"],
        _ => &["equal", "not equal to"],
    };
    if c.one_in(5) {
        c.select(&vocabulary().comparisons).to_string()
    } else {
        c.select(fitting).to_string()
    }
}

/// A name, sometimes misspelled the ways the checker recognises (case, spaces for `_`).
fn spelled(c: &mut Choices, name: &str, others: &[String]) -> String {
    match c.pick(8) {
        5 if !others.is_empty() => others[c.pick(others.len())].clone(),
        6 => name.to_lowercase(),
        7 => format!(" {} ", name.replace('_', " ")),
        _ => name.to_string(),
    }
}

/// The attributes an element usually has, with values of the right kind most of the time, and
/// for an `<action>` the profile action it names. `action` is the action that an `<argument>`
/// belongs to (its parent, or the self-closed action before it).
fn usual_attributes(
    c: &mut Choices,
    element: &str,
    action: Option<usize>,
) -> (Vec<(String, String)>, Option<usize>) {
    let p = profile();
    let v = vocabulary();
    let mut attrs: Vec<(String, String)> = Vec::new();
    let mut named = None;
    let mut push = |k: &str, v: String| attrs.push((k.to_string(), v));
    match element {
        "action" => {
            let name = vocabulary_word(c, &v.actions);
            named = p.find_action(&name).map(|f| f.id() as usize);
            push("name", name);
        }
        "argument" => match action.map(|a| &p.actions[a].arguments) {
            Some(args) if !args.is_empty() && !c.one_in(5) => {
                let arg = &args[c.pick(args.len())];
                let mut others: Vec<String> = arg.aliases.clone();
                others.extend(arg.legacy.iter().map(|l| l.name.clone()));
                push("name", spelled(c, &arg.name, &others));
                if (arg.label != LabelUse::None && c.pick(3) == 0) || c.one_in(12) {
                    push("label", c.select(LABELS).to_string());
                } else {
                    push("value", typed_value(c, argument_kind(arg.ty), &arg.values));
                }
            }
            _ => {
                push("name", vocabulary_word(c, &v.arguments));
                push("value", value(c, "argument", "value"));
            }
        },
        "condition" => match c.pick(6) {
            0..=3 => {
                let q = &p.parameters[c.pick(p.parameters.len())];
                let others: Vec<String> = q.legacy.iter().map(|l| l.name.clone()).collect();
                let kind = parameter_kind(q.ty);
                push("parameter", spelled(c, &q.name, &others));
                push("comparison", comparison(c, kind));
                push("value", typed_value(c, kind, &q.values));
            }
            4 => {
                push("label", c.select(LABELS).to_string());
                push("comparison", "known".to_string());
                push("value", c.select(BOOLS).to_string());
            }
            _ => {
                let key = if c.one_in(4) {
                    "current_task"
                } else {
                    "currentTask"
                };
                push(key, c.select(PATHS).to_string());
            }
        },
        "termination" | "ending" => {
            let mode = c.select(&vocabulary().modes).to_string();
            let jump = mode == "JUMP_TO_TASK";
            push(if element == "ending" { "step" } else { "mode" }, mode);
            if jump != c.one_in(5) {
                push("task", c.select(PATHS).to_string());
            }
        }
        "repeat" => push("times", c.select(NUMBERS).to_string()),
        "event_handling" => {}
        "skill" | "behavior" => push("name", vocabulary_word(c, &v.skills)),
        _ => push("name", c.select(TASK_NAMES).to_string()),
    }
    (attrs, named)
}

/// A value for attribute `attr` of element `element`, when nothing more is known.
fn value(c: &mut Choices, element: &str, attr: &str) -> String {
    let v = vocabulary();
    if c.one_in(10) {
        return c.select(JUNK).to_string();
    }
    match (element, attr) {
        ("action", "name") => vocabulary_word(c, &v.actions),
        ("argument", "name") => vocabulary_word(c, &v.arguments),
        ("skill" | "behavior", "name") => vocabulary_word(c, &v.skills),
        (_, "parameter") => vocabulary_word(c, &v.parameters),
        (_, "comparison") => c.select(&vocabulary().comparisons).to_string(),
        (_, "mode" | "step") => c.select(&vocabulary().modes).to_string(),
        (_, "currentTask" | "current_task" | "task") => c.select(PATHS).to_string(),
        (_, "label") => c.select(LABELS).to_string(),
        (_, "times") => c.select(NUMBERS).to_string(),
        (_, "name") => c.select(TASK_NAMES).to_string(),
        (_, "value") => match c.pick(6) {
            0 | 1 => c.select(NUMBERS).to_string(),
            2 => c.select(POINTS).to_string(),
            3 => c.select(BOOLS).to_string(),
            4 => vocabulary_word(c, &v.words),
            _ => c.select(PATHS).to_string(),
        },
        _ => c.select(JUNK).to_string(),
    }
}

/// The children an element usually holds (repeated to weigh them).
fn usual_children(element: &str) -> &'static [&'static str] {
    match element {
        "mission" => &["task", "task", "task", "skill", "event_handling"],
        "task" => &[
            "action",
            "action",
            "task",
            "task",
            "skill",
            "condition",
            "repeat",
            "behavior",
            "argument",
        ],
        "action" => &["argument", "argument"],
        "event_handling" => &["event", "event"],
        "event" => &["condition", "condition", "action", "termination"],
        _ => &[],
    }
}

/// Every attribute name TML has, for swapping one in.
const ATTRIBUTES: &[&str] = &[
    "name",
    "value",
    "label",
    "parameter",
    "comparison",
    "currentTask",
    "current_task",
    "mode",
    "task",
    "times",
    "step",
];

fn escape(value: &str) -> String {
    value.replace('"', "&quot;").replace('<', "&lt;")
}

/// Elements per generated tree at most.
const MAX_ELEMENTS: usize = 120;

struct Tree<'c, 'b> {
    c: &'c mut Choices<'b>,
    out: String,
    elements: usize,
}

impl Tree<'_, '_> {
    /// Writes one element and its subtree; gives the profile action an `<action>` names.
    fn element(&mut self, name: &str, depth: usize, action: Option<usize>) -> Option<usize> {
        self.elements += 1;
        let (mut attrs, named) = usual_attributes(self.c, name, action);
        // Sometimes an attribute is left out or renamed; sometimes junk is added.
        if !attrs.is_empty() && self.c.one_in(8) {
            let i = self.c.pick(attrs.len());
            attrs.remove(i);
        }
        if !attrs.is_empty() && self.c.one_in(8) {
            let i = self.c.pick(attrs.len());
            attrs[i].0 = self.c.select(ATTRIBUTES).to_string();
        }
        while self.c.one_in(10) {
            let junk = self.c.select(JUNK_ATTRIBUTES);
            attrs.push((junk.to_string(), value(self.c, name, junk)));
        }
        // Well formed: no attribute twice.
        let mut seen = Vec::new();
        attrs.retain(|(k, _)| {
            let fresh = !seen.contains(k);
            seen.push(k.clone());
            fresh
        });

        self.indent(depth);
        self.out.push('<');
        self.out.push_str(name);
        for (k, v) in &attrs {
            self.out.push_str(&format!(" {k}=\"{}\"", escape(v)));
        }
        let children = usual_children(name);
        // The action an `<argument>` child belongs to: this one, or in a task the last
        // self-closed action before it (the Appendix A slip).
        let mut context = if name == "action" { named } else { None };
        let mut kids = 0;
        // Stop at a depth and a size: deep nesting is tested on its own below.
        while depth < 8 && self.elements < MAX_ELEMENTS {
            let k = self.c.pick(children.len() + 3);
            if k == 0 {
                break;
            }
            if kids == 0 {
                self.out.push_str(">\n");
            }
            kids += 1;
            let child = if k <= children.len() {
                Some(children[k - 1])
            } else if k == children.len() + 1 {
                Some(self.c.select(ELEMENTS))
            } else {
                self.misc(depth + 1)
            };
            if let Some(child) = child {
                let got = self.element(child, depth + 1, context);
                if name != "action" && child == "action" {
                    context = got;
                }
            }
        }
        if kids == 0 {
            self.out.push_str("/>\n");
        } else {
            self.indent(depth);
            self.out.push_str(&format!("</{name}>\n"));
        }
        named
    }

    /// Something other than a TML element: a junk element's name, or a comment, a processing
    /// instruction, text or CDATA written in place.
    fn misc(&mut self, depth: usize) -> Option<&'static str> {
        let what = match self.c.pick(5) {
            0 => return Some(self.c.select(JUNK_ELEMENTS)),
            1 => "<!-- a comment -->",
            2 => "<?pi data?>",
            3 => "stray text é",
            _ => "<![CDATA[x]]>",
        };
        self.indent(depth);
        self.out.push_str(what);
        self.out.push('\n');
        None
    }

    fn indent(&mut self, depth: usize) {
        for _ in 0..depth {
            self.out.push_str("  ");
        }
    }
}

/// A well-formed XML document of TML's elements, shaped mostly like a mission.
fn generated_tree(bytes: &[u8]) -> String {
    let mut c = Choices { bytes, at: 0 };
    let root = match c.pick(12) {
        9 => "task",
        10 => "event",
        11 => c.select(ELEMENTS),
        _ => "mission",
    };
    let mut tree = Tree {
        c: &mut c,
        out: String::from("<?xml version=\"1.0\"?>\n"),
        elements: 0,
    };
    tree.element(root, 0, None);
    tree.out
}

proptest! {
    #![proptest_config(config(384))]

    #[test]
    fn generated_trees_never_panic_and_diagnostics_are_sorted(
        bytes in prop::collection::vec(any::<u8>(), 0..768),
    ) {
        let text = generated_tree(&bytes);
        let checked = check(text.as_bytes());
        assert_sane(text.as_bytes(), &checked)?;
        // Well formed by construction: no XML-level error.
        for d in &checked.diagnostics {
            prop_assert!(
                d.code.0 == 9 || d.code.0 >= 100,
                "{} on a well-formed document: {}\n{text}", d.code, d.message
            );
        }
        // The same input gives the same diagnostics, in the same order.
        let again = check(text.as_bytes());
        prop_assert_eq!(&checked.diagnostics, &again.diagnostics);
    }
}

/// The tree generator reaches the interesting parts of the checker, not only the early exits:
/// over a thousand trees, most of the structural and semantic codes appear.
#[test]
fn generated_trees_cover_the_checker() {
    let mut seen = std::collections::BTreeSet::new();
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = prop::collection::vec(any::<u8>(), 0..768);
    for _ in 0..1000 {
        let bytes = strategy.new_tree(&mut runner).unwrap().current();
        let checked = check(generated_tree(&bytes).as_bytes());
        seen.extend(checked.diagnostics.iter().map(|d| d.code.0));
    }
    let structural = seen.iter().filter(|&&c| (100..200).contains(&c)).count();
    let semantic = seen.iter().filter(|&&c| c >= 200).count();
    assert!(
        structural >= 12 && semantic >= 20,
        "the generator reaches only {structural} structural and {semantic} semantic codes: {seen:?}"
    );
}

// ---- (d) Hostile inputs and memory --------------------------------------------------------------

#[test]
fn deep_nesting_is_refused_without_overflowing_the_stack() {
    let depth = 100_000;
    let mut text = String::from("<mission name=\"deep\">");
    for _ in 0..depth {
        text.push_str("<task name=\"t\">");
    }
    text.push_str("<action name=\"WAIT\"/>");
    for _ in 0..depth {
        text.push_str("</task>");
    }
    text.push_str("</mission>");
    let checked = check(text.as_bytes());
    assert_eq!(codes_of(&checked), ["TML0006"]);
    assert!(checked.mission.is_none());

    // Unclosed, too (a truncated or hostile file).
    let open = "<task>".repeat(depth);
    assert_eq!(codes_of(&check(open.as_bytes())), ["TML0006"]);
}

#[test]
fn nesting_at_the_limit_is_checked_in_full_on_a_small_stack() {
    // The root is depth 1: under it, 125 nested tasks, the action and its argument reach the
    // limit of 128 exactly.
    let limit = InputLimits::default().max_depth;
    let tasks = limit - 3;
    let mut text = String::from("<mission name=\"deep\">");
    for i in 0..tasks {
        text.push_str(&format!("<task name=\"t{i}\">"));
    }
    text.push_str("<action name=\"WAIT\"><argument name=\"duration\" value=\"1\"/></action>");
    for _ in 0..tasks {
        text.push_str("</task>");
    }
    text.push_str(
        "<event_handling><event name=\"e\"><condition currentTask=\"t123/t124\"/>\
         <termination mode=\"JUMP_TO_TASK\" task=\"t0\"/></event></event_handling></mission>",
    );
    // Every pass that walks the tree must fit a thread's stack at the deepest nesting allowed,
    // even in a debug build: run it on a 1 MiB stack (half Rust's default for spawned threads).
    let checked = std::thread::Builder::new()
        .stack_size(1 << 20)
        .spawn(move || check(text.as_bytes()))
        .unwrap()
        .join()
        .expect("checking at the depth limit overflowed a 1 MiB stack");
    assert!(checked.diagnostics.is_empty(), "{:?}", codes_of(&checked));
    assert_eq!(checked.mission.unwrap().tasks.len(), tasks);

    let one_deeper = format!(
        "<mission name=\"m\">{}<action name=\"WAIT\"><argument name=\"duration\" value=\"1\"/>\
         </action>{}</mission>",
        "<task name=\"t\">".repeat(tasks + 1),
        "</task>".repeat(tasks + 1)
    );
    assert_eq!(codes_of(&check(one_deeper.as_bytes())), ["TML0006"]);
}

#[test]
fn huge_attribute_counts_are_refused() {
    let max = InputLimits::default().max_attributes;
    let element = |n: usize| {
        let mut text = String::from("<mission name=\"m\"");
        for i in 1..n {
            text.push_str(&format!(" a{i}=\"{i}\""));
        }
        text.push_str("><task name=\"t\"><action name=\"LAND\"/></task></mission>");
        text
    };
    // At the limit: read (the extra attributes are only unknown).
    let at_limit = check(element(max).as_bytes());
    assert!(!codes_of(&at_limit).contains(&"TML0012".to_string()));
    assert_eq!(at_limit.diagnostics.len(), max - 1);
    // One more, and a hundred thousand more: one TML0012, nothing else.
    assert_eq!(codes_of(&check(element(max + 1).as_bytes())), ["TML0012"]);
    assert_eq!(codes_of(&check(element(100_000).as_bytes())), ["TML0012"]);
}

#[test]
fn repeated_duplicate_attributes_are_bounded_too() {
    // The same attribute a hundred thousand times: the limit counts every attribute written, so
    // a hostile file cannot make one diagnostic per copy.
    let text = format!(
        "<mission name=\"m\"{}><task name=\"t\"><action name=\"LAND\"/></task></mission>",
        " name=\"m\"".repeat(100_000)
    );
    let checked = check(text.as_bytes());
    let codes = codes_of(&checked);
    assert!(
        codes.len() <= InputLimits::default().max_attributes,
        "{} diagnostics",
        codes.len()
    );
    assert!(codes.contains(&"TML0012".to_string()), "{codes:?}");
}

#[test]
fn billion_laughs_is_refused_and_nothing_is_expanded() {
    let mut text = String::from("<?xml version=\"1.0\"?>\n<!DOCTYPE mission [\n");
    text.push_str("  <!ENTITY lol \"lol\">\n");
    for i in 1..=9 {
        let previous = if i == 1 {
            "lol".to_string()
        } else {
            format!("lol{}", i - 1)
        };
        text.push_str(&format!(
            "  <!ENTITY lol{i} \"{}\">\n",
            format!("&{previous};").repeat(10)
        ));
    }
    text.push_str("]>\n<mission name=\"&lol9;\">\n  <task name=\"&lol9;\">&lol9;\n");
    text.push_str("    <action name=\"LAND\"/>\n  </task>\n</mission>\n");

    let (checked, heap) = peak_heap(|| check(text.as_bytes()));
    let codes = codes_of(&checked);
    assert!(codes.contains(&"TML0004".to_string()), "{codes:?}");
    assert!(checked.mission.is_none());
    assert!(
        checked
            .diagnostics
            .iter()
            .all(|d| !d.message.contains("lollol") && d.message.len() < 200),
        "an entity was expanded into a message"
    );
    // A billion laughs would be 3 GB; the whole check stays within a few kilobytes per byte of
    // the declaration's size at most, far below anything expanded.
    assert!(heap < 64 * 1024, "checking took {heap} bytes of heap");

    // The tree holds the references as written, never expanded.
    let (doc, _) = syntax::parse(&text, &InputLimits::default());
    for a in &doc.attributes {
        assert!(
            a.value.len() <= a.value_span.len(),
            "`{}` was expanded",
            a.name
        );
    }
}

#[test]
fn large_mission_is_clean_and_its_tree_is_small() {
    let generated = generate::mission(10_000);
    let text = &generated.text;
    let checked = check(text.as_bytes());
    assert!(
        checked.diagnostics.is_empty(),
        "the generated mission is clean: {:?}",
        codes_of(&checked).iter().take(10).collect::<Vec<_>>()
    );
    assert_eq!(checked.mission.unwrap().tasks.len(), 10_000);

    let (doc, diagnostics) = syntax::parse(text, &InputLimits::default());
    assert!(diagnostics.is_empty());
    assert_eq!(doc.elements.len(), generated.elements);
    assert_eq!(doc.attributes.len(), generated.attributes);
    // The tree: the two arenas (as allocated) and any unescaped attribute value it owns.
    let owned: usize = doc
        .attributes
        .iter()
        .map(|a| match &a.value {
            std::borrow::Cow::Owned(s) => s.capacity(),
            std::borrow::Cow::Borrowed(_) => 0,
        })
        .sum();
    let tree = doc.elements.capacity() * size_of::<Element>()
        + doc.attributes.capacity() * size_of::<Attribute>()
        + owned;
    let ratio = tree as f64 / text.len() as f64;
    println!(
        "tree: {tree} bytes for {} bytes of input ({ratio:.2}x)",
        text.len()
    );
    assert!(
        ratio <= 16.0,
        "the tree takes {tree} bytes for {} bytes of input ({ratio:.1}x)",
        text.len()
    );

    // The whole check, tree and mission and all: bounded by a small multiple of the input too.
    let (checked, heap) =
        peak_heap(|| check::check_source(text, profile(), &InputLimits::default()));
    assert!(checked.diagnostics.is_empty());
    let ratio = heap as f64 / text.len() as f64;
    println!("check: peak heap {heap} bytes ({ratio:.2}x the input)");
    assert!(
        ratio <= 16.0,
        "checking took {heap} bytes of heap for {} bytes of input ({ratio:.1}x)",
        text.len()
    );
}
