//! The formatter (`tml_compiler::format`) and `tmlc fmt`, tested as data.
//!
//! - Every mission of `missions/` and every XML file of `../shared` formats to a fixed point that
//!   compiles to the same state machine (optimized and not), or, with errors, draws the same
//!   diagnostics but the TML0114 (children out of order) that formatting mends; one that is not
//!   well-formed XML is refused with exactly the checker's diagnostics. Range formatting of
//!   every element of them leads to the same canonical text, and changes nothing in it.
//! - `tests/fmt/cases.toml`: small cases with the output each must give, each also with CRLF
//!   line breaks and with a BOM; and ranges.
//! - Generated and random missions (`tml_test_support::generate`, `random_mission`) are canonical already; in any
//!   layout (re-indented, on one line, their order-free children shuffled, quotes and empty
//!   elements spelt otherwise) they format back to exactly themselves.
//! - `tmlc fmt` as a process: in place, `--check` with its diff, `-`, a file that is not XML,
//!   several files, folders, links, line breaks, exit codes.

mod support;

use proptest::prelude::*;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::process::Output;
use support::{root, shared, temp_dir, text};
use tml_compiler::codes::{self, Code};
use tml_compiler::compile::{self, Options};
use tml_compiler::format::{format, format_range};
use tml_compiler::layout::{self, Layout};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_compiler::span::Span;
use tml_compiler::{check, ir, syntax};
use tml_test_support::{generate, random_mission};

/// What a text means to the compiler: the codes of its diagnostics and, when it compiles, its
/// state machine before and after the optimizer.
#[derive(Debug, PartialEq)]
struct Meaning {
    codes: Vec<Code>,
    machine: Option<[String; 2]>,
}

fn meaning(text: &str, profile: &Profile) -> Meaning {
    let mut machine = [String::new(), String::new()];
    let mut codes = Vec::new();
    let mut compiles = true;
    for (i, optimize) in [false, true].into_iter().enumerate() {
        let compiled =
            compile::compile_source(text, profile, &InputLimits::DEFAULT, Options { optimize });
        codes = compiled.diagnostics.iter().map(|d| d.code).collect();
        match &compiled.module {
            Some(module) => machine[i] = ir::text::print(module, profile),
            None => compiles = false,
        }
    }
    codes.sort();
    Meaning {
        codes,
        machine: compiles.then_some(machine),
    }
}

/// Formatting `before` gave `after`: the same state machine, and the same diagnostics but for
/// some TML0114, which formatting mends. Returns how many it mended.
fn assert_same_meaning(name: &str, before: &str, after: &str, profile: &Profile) -> usize {
    let (b, a) = (meaning(before, profile), meaning(after, profile));
    assert_eq!(a.machine, b.machine, "{name}: the state machine changed");
    let others = |codes: &[Code]| -> Vec<Code> {
        codes
            .iter()
            .copied()
            .filter(|&c| c != codes::ELEMENT_ORDER)
            .collect()
    };
    assert_eq!(
        others(&a.codes),
        others(&b.codes),
        "{name}: the diagnostics changed"
    );
    let order = |codes: &[Code]| codes.iter().filter(|&&c| c == codes::ELEMENT_ORDER).count();
    assert!(
        order(&a.codes) <= order(&b.codes),
        "{name}: formatting put children out of order"
    );
    order(&b.codes) - order(&a.codes)
}

/// Every `.xml` file under `dir`, in path order.
fn xml_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "xml") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

fn corpus() -> Vec<PathBuf> {
    let mut files = xml_files(&root().join("missions"));
    assert!(files.len() >= 100, "missions/ holds {} files", files.len());
    if let Some(dir) = shared("the formatter's corpus test") {
        files.extend(xml_files(&dir));
    }
    files
}

/// The byte spans of every element's name in a well-formed text.
fn element_names(text: &str) -> Vec<Span> {
    let (doc, _) = syntax::parse(text, &InputLimits::DEFAULT);
    doc.elements.iter().map(|e| e.name_span).collect()
}

fn apply(text: &str, edits: &[tml_compiler::diagnostic::Edit]) -> String {
    let mut out = text.to_string();
    let mut edits = edits.to_vec();
    edits.sort_by_key(|e| std::cmp::Reverse(e.span.start));
    for e in edits {
        out.replace_range(e.span.range(), &e.replacement);
    }
    out
}

#[test]
fn every_mission_formats_to_a_fixed_point_that_means_the_same() {
    let profile = Profile::builtin();
    let (mut formatted, mut changed, mut refused, mut mended) = (0, 0, 0, 0);
    for path in corpus() {
        let name = path.display().to_string();
        let bytes = std::fs::read(&path).unwrap();
        let Ok(text) = std::str::from_utf8(&bytes) else {
            // `tmlc fmt` refuses it with the decoder's diagnostic, as the checker does.
            let checked = check::check_bytes(&bytes, &profile, &InputLimits::DEFAULT);
            assert_eq!(checked.diagnostics[0].code, codes::INVALID_UTF8, "{name}");
            refused += 1;
            continue;
        };
        match format(text) {
            Err(diagnostics) => {
                let checked = check::check_source(text, &profile, &InputLimits::DEFAULT);
                assert_eq!(diagnostics, checked.diagnostics, "{name}");
                assert!(
                    !syntax::parse(text, &InputLimits::DEFAULT).0.well_formed,
                    "{name}"
                );
                refused += 1;
            }
            Ok(out) => {
                assert_eq!(format(&out).as_ref(), Ok(&out), "{name}: not a fixed point");
                mended += assert_same_meaning(&name, text, &out, &profile);
                formatted += 1;
                changed += usize::from(out != text);
            }
        }
    }
    println!(
        "{formatted} files formatted ({changed} changed, {mended} TML0114 mended), {refused} refused"
    );
    assert!(formatted >= 90 && refused >= 10);
}

#[test]
fn range_formatting_leads_to_the_canonical_text_and_leaves_it_alone() {
    let mut ranges = 0;
    for path in corpus() {
        let name = path.display().to_string();
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let Ok(canonical) = format(&text) else {
            assert!(format_range(&text, Span::new(0, 0)).is_err(), "{name}");
            continue;
        };
        // At most 40 elements a file: the whole corpus in a few seconds.
        for span in element_names(&text).into_iter().take(40) {
            let edits = format_range(&text, span).unwrap();
            assert!(edits.len() <= 1, "{name}");
            let partly = apply(&text, &edits);
            assert_eq!(
                format(&partly).as_ref(),
                Ok(&canonical),
                "{name}: range formatting at {span:?} left it elsewhere"
            );
            ranges += 1;
        }
        for span in element_names(&canonical).into_iter().take(40) {
            assert_eq!(
                format_range(&canonical, span),
                Ok(vec![]),
                "{name} at {span:?}"
            );
        }
    }
    println!("{ranges} ranges formatted");
}

#[derive(Deserialize)]
struct Cases {
    case: Vec<Case>,
    range: Vec<RangeCase>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    input: String,
    output: Option<String>,
    #[serde(default)]
    codes: Vec<String>,
    variants: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RangeCase {
    name: String,
    input: String,
    select: Option<String>,
    at: Option<String>,
    output: String,
}

fn cases() -> Cases {
    let path = root().join("tests/fmt/cases.toml");
    toml::from_str(&std::fs::read_to_string(path).unwrap()).expect("cases.toml reads")
}

#[test]
fn the_small_cases_give_their_output() {
    let profile = Profile::builtin();
    let cases = cases();
    assert!(cases.case.len() >= 30);
    let crlf = |s: &str| s.replace('\n', "\r\n");
    let bom = |s: &str| format!("\u{feff}{s}");
    for case in &cases.case {
        let mut variants = vec![("", case.input.clone(), case.output.clone())];
        if case.variants != Some(false) {
            let out = case.output.as_deref();
            variants.push((" (CRLF)", crlf(&case.input), out.map(crlf)));
            variants.push((" (BOM)", bom(&case.input), out.map(bom)));
            variants.push((
                " (BOM, CRLF)",
                bom(&crlf(&case.input)),
                out.map(|o| bom(&crlf(o))),
            ));
        }
        for (variant, input, output) in variants {
            let name = format!("{}{variant}", case.name);
            match (format(&input), output) {
                (Ok(got), Some(want)) => {
                    assert_eq!(got, want, "{name}");
                    assert_eq!(
                        format(&want).as_ref(),
                        Ok(&want),
                        "{name}: not a fixed point"
                    );
                    assert_same_meaning(&name, &input, &got, &profile);
                }
                (Err(diagnostics), None) => {
                    let got: Vec<String> = diagnostics.iter().map(|d| d.code.to_string()).collect();
                    assert_eq!(got, case.codes, "{name}");
                    let checked = check::check_source(&input, &profile, &InputLimits::DEFAULT);
                    assert_eq!(diagnostics, checked.diagnostics, "{name}");
                }
                (got, want) => panic!("{name}: got {got:?}, wanted {want:?}"),
            }
        }
    }
}

#[test]
fn the_range_cases_give_their_output() {
    let cases = cases();
    assert!(cases.range.len() >= 5);
    for case in &cases.range {
        let span = match (&case.select, &case.at) {
            (Some(select), None) => {
                let at = case.input.find(select.as_str()).expect(&case.name);
                Span::new(at, at + select.len())
            }
            (None, Some(text)) => {
                let at = case.input.find(text.as_str()).expect(&case.name);
                Span::new(at, at)
            }
            _ => panic!("{}: give `select` or `at`", case.name),
        };
        let edits = format_range(&case.input, span).unwrap();
        assert!(edits.len() <= 1, "{}", case.name);
        assert_eq!(apply(&case.input, &edits), case.output, "{}", case.name);
    }
}

#[test]
fn indentation_and_line_breaks_are_read_from_the_file() {
    let cases: [(&str, usize, &str, &str, &str); 5] = [
        ("<a>\n  <b/>\n</a>\n", 8, "  ", "  ", "\n"),
        (
            "<a>\r\n\t<b>\r\n\t\t<c/>\r\n\t</b>\r\n</a>",
            15,
            "\t\t",
            "\t",
            "\r\n",
        ),
        (
            "<a>\n    <b>\n        <c/>\n    </b>\n</a>",
            20,
            "        ",
            "    ",
            "\n",
        ),
        // The paper's wrapped attributes are no unit of indentation.
        (
            "<a>\n  <b x=\"1\"\n        y=\"2\"/>\n  <c/>\n</a>",
            20,
            "        ",
            "  ",
            "\n",
        ),
        ("<a><b/></a>", 4, "", "  ", "\n"),
    ];
    for (text, offset, indent, unit, newline) in cases {
        let layout = Layout::of(text);
        assert_eq!(layout.indent_of(offset), indent, "{text:?}");
        assert_eq!(layout.unit(), unit, "{text:?}");
        assert_eq!(layout.eol(), newline, "{text:?}");
        assert_eq!(layout::line_ending(text), newline, "{text:?}");
    }
    // Mixed line breaks: the first line's, as the formatter writes them.
    assert_eq!(Layout::of("<a>\r\n<b/>\n<c/>\n</a>\n").eol(), "\r\n");
    assert_eq!(Layout::of("<a>\n<b/>\r\n<c/>\r\n</a>\r\n").eol(), "\n");
}

// Layouts of a canonical mission, for the property tests.

/// The element tree of a canonical generated mission (elements, the declaration and comments).
enum Xml {
    Element {
        name: String,
        attributes: Vec<(String, String)>,
        children: Vec<Xml>,
    },
    Other(String),
}

fn read_xml(text: &str) -> Vec<Xml> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::reader::Reader::from_str(text);
    let mut stack: Vec<Vec<Xml>> = vec![Vec::new()];
    let mut open: Vec<(String, Vec<(String, String)>)> = Vec::new();
    let element = |tag: &quick_xml::events::BytesStart| {
        let name = tag.name().0.to_string();
        let attributes = tag
            .attributes()
            .map(|a| {
                let a = a.unwrap();
                let key = a.key.0.to_string();
                (key, a.value.to_string())
            })
            .collect();
        (name, attributes)
    };
    loop {
        match reader.read_event().unwrap() {
            Event::Start(tag) => {
                open.push(element(&tag));
                stack.push(Vec::new());
            }
            Event::Empty(tag) => {
                let (name, attributes) = element(&tag);
                stack.last_mut().unwrap().push(Xml::Element {
                    name,
                    attributes,
                    children: Vec::new(),
                });
            }
            Event::End(_) => {
                let children = stack.pop().unwrap();
                let (name, attributes) = open.pop().unwrap();
                stack.last_mut().unwrap().push(Xml::Element {
                    name,
                    attributes,
                    children,
                });
            }
            Event::Comment(c) => stack
                .last_mut()
                .unwrap()
                .push(Xml::Other(format!("<!--{}-->", &*c))),
            Event::Decl(d) => stack
                .last_mut()
                .unwrap()
                .push(Xml::Other(format!("<?{}?>", &*d))),
            Event::Text(_) => {}
            Event::Eof => break,
            other => panic!("unexpected {other:?} in a generated mission"),
        }
    }
    stack.pop().unwrap()
}

/// Writes a tree in a layout drawn from `seed`: children the language lets move shuffled (each
/// group keeping its order), any white space between and inside tags (never a blank line),
/// either quote, empty elements as `<x></x>`; or everything on one line.
struct Relayout {
    state: u64,
    one_line: bool,
    out: String,
}

impl Relayout {
    fn next(&mut self, n: usize) -> usize {
        // SplitMix64.
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) % n as u64) as usize
    }

    fn pick(&mut self, choices: &[&'static str]) -> &'static str {
        if self.one_line {
            return choices[0];
        }
        choices[self.next(choices.len())]
    }

    fn layout(&mut self) {
        let s = self.pick(&["", " ", "\n", "\n    ", "\n\t", "\t \n  \t", "\n         "]);
        self.out.push_str(s);
    }

    fn nodes(&mut self, nodes: &[Xml], parent: &str) {
        let order = self.shuffled(nodes, parent);
        for i in order {
            match &nodes[i] {
                Xml::Other(text) => {
                    // A comment or declaration keeps a line of its own, else it would end the
                    // line before it, which formatting keeps.
                    if !self.out.is_empty() {
                        self.out.push('\n');
                    }
                    self.out.push_str(text);
                }
                Xml::Element {
                    name,
                    attributes,
                    children,
                } => {
                    if !self.out.is_empty() {
                        self.layout();
                    }
                    self.element(name, attributes, children);
                }
            }
        }
    }

    fn element(&mut self, name: &str, attributes: &[(String, String)], children: &[Xml]) {
        self.out.push('<');
        self.out.push_str(name);
        for (key, value) in attributes {
            let space = self.pick(&[" ", "  ", "\n      ", "\t"]);
            let before = self.pick(&["", " "]);
            let after = self.pick(&["", " ", "\n"]);
            let quote = if value.contains('\'') {
                "\""
            } else {
                self.pick(&["\"", "'"])
            };
            self.out.push_str(&format!(
                "{space}{key}{before}={after}{quote}{value}{quote}"
            ));
        }
        let close = self.pick(&["", " ", "\n"]);
        self.out.push_str(close);
        if children.is_empty() && (name == "action" || self.pick(&["/", "<"]) == "/") {
            self.out.push_str("/>");
            return;
        }
        self.out.push('>');
        self.nodes(children, name);
        self.layout();
        let close = self.pick(&["", " ", "\n"]);
        self.out.push_str(&format!("</{name}{close}>"));
    }

    /// The order to write `nodes` in: a random interleaving of the groups of `docs/language.md`
    /// 4.2, 4.3 and 4.10 for the children of a mission, a task or an event, each group in order.
    fn shuffled(&mut self, nodes: &[Xml], parent: &str) -> Vec<usize> {
        let rank = |node: &Xml| -> Option<usize> {
            let Xml::Element { name, .. } = node else {
                return None;
            };
            match (parent, name.as_str()) {
                ("mission", "skill") | ("task", "skill") | ("event", "condition") => Some(0),
                ("mission", "task") | ("task", "repeat") | ("event", "action") => Some(1),
                ("mission", "event_handling") | ("task", "condition") => Some(2),
                ("event", "termination") => Some(2),
                ("task", "action" | "task") => Some(3),
                _ => None,
            }
        };
        if self.one_line || nodes.iter().any(|n| rank(n).is_none()) {
            return (0..nodes.len()).collect();
        }
        let mut groups: Vec<std::collections::VecDeque<usize>> = vec![Default::default(); 4];
        for (i, node) in nodes.iter().enumerate() {
            groups[rank(node).unwrap()].push_back(i);
        }
        // The children that name labels keep their order too: the checker numbers labels as
        // it meets them, so moving them would renumber them (formatting does not).
        let mut labelled: std::collections::VecDeque<usize> = (0..nodes.len())
            .filter(|&i| names_label(&nodes[i]))
            .collect();
        let mut order = Vec::new();
        while order.len() < nodes.len() {
            let open: Vec<usize> = (0..4)
                .filter(|&g| {
                    groups[g]
                        .front()
                        .is_some_and(|&i| !names_label(&nodes[i]) || labelled.front() == Some(&i))
                })
                .collect();
            let g = open[self.next(open.len())];
            let i = groups[g].pop_front().unwrap();
            if labelled.front() == Some(&i) {
                labelled.pop_front();
            }
            order.push(i);
        }
        order
    }
}

fn names_label(node: &Xml) -> bool {
    match node {
        Xml::Element {
            attributes,
            children,
            ..
        } => attributes.iter().any(|(k, _)| k == "label") || children.iter().any(names_label),
        Xml::Other(_) => false,
    }
}

fn relayout(canonical: &str, seed: u64, one_line: bool) -> String {
    let mut r = Relayout {
        state: seed,
        one_line,
        out: String::new(),
    };
    r.nodes(&read_xml(canonical), "");
    r.out
}

fn assert_canonical_in_any_layout(canonical: &str, seeds: impl Iterator<Item = u64>) {
    let profile = Profile::builtin();
    assert_eq!(format(canonical).as_deref(), Ok(canonical), "not canonical");
    let mut layouts = vec![relayout(canonical, 0, true)];
    layouts.extend(seeds.map(|seed| relayout(canonical, seed, false)));
    for layout in layouts {
        assert_eq!(format(&layout).as_deref(), Ok(canonical), "from:\n{layout}");
        // The shuffled order means what the canonical one means (the language says so; the
        // compiler must agree, or the formatter would be wrong to restore it).
        assert_eq!(
            meaning(&layout, &profile).machine,
            meaning(canonical, &profile).machine,
            "from:\n{layout}"
        );
    }
}

#[test]
fn generated_missions_are_canonical_in_any_layout() {
    for tasks in [8, 60, 500] {
        let canonical = generate::mission(tasks).text;
        assert_canonical_in_any_layout(&canonical, 1..4);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn random_missions_are_canonical_in_any_layout(
        spec in random_mission::mission(),
        seed in any::<u64>(),
    ) {
        assert_canonical_in_any_layout(&spec.render(), [seed, seed ^ 0x5555].into_iter());
    }
}

/// Bits of XML, well-formed or not, that an edit inserts.
const SNIPPETS: &[&str] = &[
    "<!-- c -->",
    "<!--\n  two\n    lines -->",
    "\n\n",
    "\r\n",
    "\t",
    " ",
    "<x/>",
    "<skill name=\"AVOID_OBSTACLES\"/>",
    "<condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" comparison=\"less than\" value=\"9\"/>",
    "<action name=\"LAND\"></action>",
    "<argument name=\"duration\" value=\"1\"/>",
    "words",
    "&amp;",
    "&#233;",
    "<?pi data?>",
    "<![CDATA[x]]>",
    "'",
    "\"",
    "<",
    ">",
    "</task>",
    "<task name=\"n\">",
    "\u{feff}",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Whatever the edits make of a mission, the formatter refuses it as the checker does, or
    /// formats it to a fixed point that means the same.
    #[test]
    fn edited_missions_are_refused_or_formatted_to_a_fixed_point(
        file in 0usize..1000,
        edits in prop::collection::vec((any::<prop::sample::Index>(), 0..SNIPPETS.len()), 1..5),
    ) {
        let files = xml_files(&root().join("missions"));
        let mut text = std::fs::read_to_string(&files[file % files.len()]).unwrap_or_default();
        for (at, snippet) in edits {
            let mut at = at.index(text.len() + 1);
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            text.insert_str(at, SNIPPETS[snippet]);
        }
        let profile = Profile::builtin();
        match format(&text) {
            Err(diagnostics) => {
                let checked = check::check_source(&text, &profile, &InputLimits::DEFAULT);
                prop_assert_eq!(diagnostics, checked.diagnostics);
            }
            Ok(out) => {
                let again = format(&out);
                prop_assert_eq!(again.as_ref(), Ok(&out), "from:\n{}", text);
                assert_same_meaning(&text, &text, &out, &profile);
            }
        }
    }
}

// `tmlc fmt` as a process.

const MESSY: &str = "<mission name='m'>\n<task name=\"t\">\n      <action name=\"LAND\"/>\n<skill name=\"AVOID_OBSTACLES\" />\n</task></mission>";
const BAD: &str = "<mission name=\"m\"><task name=t><action name=\"LAND\"/></task></mission>\n";

fn canonical(text: &str) -> String {
    format(text).unwrap()
}

/// `tmlc ARGS` in `dir`, with `stdin` when given.
fn tmlc(dir: &Path, args: &[&str], stdin: Option<&str>) -> Output {
    support::run_in(
        dir,
        env!("CARGO_BIN_EXE_tmlc"),
        args,
        stdin.map(str::as_bytes),
    )
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&path, text).unwrap();
    path
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

fn modified(path: &Path) -> std::time::SystemTime {
    std::fs::metadata(path).unwrap().modified().unwrap()
}

/// Dates the file back by a day, so that a rewrite would show in its modification time.
fn age(path: &Path) {
    let day_ago = std::time::SystemTime::now() - std::time::Duration::from_secs(86_400);
    let file = std::fs::File::options().write(true).open(path).unwrap();
    file.set_modified(day_ago).unwrap();
}

#[test]
fn fmt_rewrites_in_place_only_the_files_that_change() {
    let dir = temp_dir("tml-fmt", "in-place");
    let tidy = write(&dir, "tidy.xml", &canonical(MESSY));
    let messy = write(&dir, "messy.xml", MESSY);
    age(&tidy);
    let before = modified(&tidy);
    let o = tmlc(&dir, &["fmt", "tidy.xml", "messy.xml"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(o.stdout.is_empty() && o.stderr.is_empty());
    assert_eq!(read(&messy), canonical(MESSY));
    assert_eq!(modified(&tidy), before, "a formatted file was rewritten");
    age(&messy);
    let before = modified(&messy);
    let o = tmlc(&dir, &["fmt", "messy.xml"], None);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(
        modified(&messy),
        before,
        "formatting twice rewrote the file"
    );
}

#[test]
fn check_prints_a_diff_writes_nothing_and_exits_1() {
    let dir = temp_dir("tml-fmt", "check");
    let messy = write(&dir, "messy.xml", MESSY);
    write(&dir, "tidy.xml", &canonical(MESSY));
    let o = tmlc(&dir, &["fmt", "--check", "tidy.xml", "messy.xml"], None);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    assert_eq!(read(&messy), MESSY);
    assert!(o.stderr.is_empty(), "{}", text(&o.stderr));
    snapshot!("fmt__check_diff", text(&o.stdout));
    let o = tmlc(&dir, &["fmt", "--check", "tidy.xml"], None);
    assert_eq!(o.status.code(), Some(0));
    assert!(o.stdout.is_empty() && o.stderr.is_empty());
}

/// `old` with a unified diff applied (hunks in order, as `patch` applies them).
fn patch(old: &str, diff: &str) -> String {
    let old: Vec<&str> = old.split_inclusive('\n').collect();
    let mut out = String::new();
    let mut at = 0;
    let mut lines = diff.split_inclusive('\n').skip(2).peekable();
    while let Some(header) = lines.next() {
        let start: usize = header
            .trim_start_matches("@@ -")
            .split([',', ' '])
            .next()
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("not a hunk: {header}"));
        let start = start.saturating_sub(1);
        out.extend(old[at..start].iter().copied());
        at = start;
        while let Some(line) = lines.next_if(|l| !l.starts_with("@@")) {
            let text = &line[1..];
            let text = match lines.next_if(|l| l.starts_with("\\ No newline")) {
                Some(_) => text.strip_suffix('\n').unwrap(),
                None => text,
            };
            match line.as_bytes()[0] {
                b' ' => {
                    assert_eq!(old[at], text);
                    out.push_str(text);
                    at += 1;
                }
                b'-' => {
                    assert_eq!(old[at], text);
                    at += 1;
                }
                b'+' => out.push_str(text),
                _ => panic!("not a diff line: {line}"),
            }
        }
    }
    out.extend(old[at..].iter().copied());
    out
}

#[test]
fn the_diff_of_check_applies_small_or_large() {
    let dir = temp_dir("tml-fmt", "diff");
    // A one-line mission of 5000 tasks (23,000 lines formatted): one hunk, at once.
    let large = generate::mission(5000)
        .text
        .replace("\n  ", "")
        .replace('\n', "");
    for (name, mission) in [("small.xml", MESSY), ("large.xml", large.as_str())] {
        write(&dir, name, mission);
        let o = tmlc(&dir, &["fmt", "--check", name], None);
        assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
        assert_eq!(
            patch(mission, &text(&o.stdout)),
            canonical(mission),
            "{name}"
        );
    }
}

#[test]
fn a_dash_reads_standard_input_and_writes_standard_output() {
    let dir = temp_dir("tml-fmt", "stdin");
    let o = tmlc(&dir, &["fmt", "-"], Some(MESSY));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(text(&o.stdout), canonical(MESSY));
    // Formatted already, it is written all the same: the output is the file.
    let o = tmlc(&dir, &["fmt", "-"], Some(&canonical(MESSY)));
    assert_eq!(text(&o.stdout), canonical(MESSY));
    let o = tmlc(&dir, &["fmt", "--check", "-"], Some(MESSY));
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o.stdout).starts_with("--- <stdin>\t(original)\n+++ <stdin>\t(formatted)\n"));
    let o = tmlc(&dir, &["fmt", "--check", "-"], Some(&canonical(MESSY)));
    assert_eq!(o.status.code(), Some(0));
    assert!(o.stdout.is_empty());
    let o = tmlc(&dir, &["fmt", "-"], Some(BAD));
    assert_eq!(o.status.code(), Some(1));
    assert!(
        o.stdout.is_empty(),
        "nothing is written for what cannot be formatted"
    );
}

/// Everything but the last line.
fn but_last_line(s: &str) -> &str {
    let s = s.trim_end_matches('\n');
    &s[..s.rfind('\n').unwrap_or(0)]
}

#[test]
fn a_file_that_is_not_xml_is_reported_as_check_reports_it_and_left_alone() {
    let dir = temp_dir("tml-fmt", "not-xml");
    let bad = write(&dir, "bad.xml", BAD);
    let o = tmlc(&dir, &["fmt", "--color=never", "bad.xml"], None);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(read(&bad), BAD);
    let checked = tmlc(&dir, &["bad.xml", "--check", "--color=never"], None);
    let (fmt, check) = (text(&o.stderr), text(&checked.stderr));
    assert!(fmt.contains("error[TML0001]"), "{fmt}");
    // The diagnostics, then the summary, then the line that points at `--explain`.
    assert_eq!(
        but_last_line(but_last_line(&fmt)),
        but_last_line(but_last_line(&check))
    );
    assert!(
        but_last_line(&fmt).ends_with("could not format `bad.xml`: 1 error; it is left as it is")
    );
    assert_eq!(
        fmt.trim_end().lines().last(),
        Some("for more about this error, try `tmlc --explain TML0001`")
    );
    assert_eq!(fmt.lines().last(), check.lines().last());
    let o = tmlc(&dir, &["fmt", "--error-format=json", "bad.xml"], None);
    let checked = tmlc(&dir, &["bad.xml", "--check", "--error-format=json"], None);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(text(&o.stderr), text(&checked.stderr));
    // Not UTF-8: the decoder's diagnostic.
    std::fs::write(dir.join("latin1.xml"), b"<mission name=\"caf\xe9\"/>").unwrap();
    let o = tmlc(&dir, &["fmt", "latin1.xml"], None);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stderr).contains("error[TML0003]"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn several_files_are_each_formatted_or_reported() {
    let dir = temp_dir("tml-fmt", "several");
    let bad = write(&dir, "bad.xml", BAD);
    let first = write(&dir, "first.xml", MESSY);
    let last = write(&dir, "last.xml", MESSY);
    let o = tmlc(&dir, &["fmt", "first.xml", "bad.xml", "last.xml"], None);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(read(&bad), BAD);
    assert_eq!(read(&first), canonical(MESSY));
    assert_eq!(read(&last), canonical(MESSY));
    // One that cannot be read is an I/O error (2); the others are formatted all the same.
    let again = write(&dir, "again.xml", MESSY);
    let o = tmlc(&dir, &["fmt", "missing.xml", "again.xml"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("cannot read `missing.xml`"),
        "{}",
        text(&o.stderr)
    );
    assert_eq!(read(&again), canonical(MESSY));
}

#[test]
fn folders_are_walked_for_their_xml_files() {
    let dir = temp_dir("tml-fmt", "folders");
    let a = write(&dir, "missions/a.xml", MESSY);
    let b = write(&dir, "missions/deeper/b.xml", MESSY);
    let hidden = write(&dir, "missions/.hidden/c.xml", MESSY);
    let notes = write(&dir, "missions/notes.txt", MESSY);
    let outside = write(&dir, "outside.xml", MESSY);
    #[cfg(unix)]
    std::os::unix::fs::symlink(&outside, dir.join("missions/link.xml")).unwrap();
    let o = tmlc(&dir, &["fmt", "--check", "missions"], None);
    assert_eq!(o.status.code(), Some(1));
    let diff = text(&o.stdout);
    let headers: Vec<&str> = diff.lines().filter(|l| l.starts_with("--- ")).collect();
    assert_eq!(
        headers,
        [
            "--- missions/a.xml\t(original)",
            "--- missions/deeper/b.xml\t(original)"
        ]
    );
    let o = tmlc(&dir, &["fmt", "missions"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(read(&a), canonical(MESSY));
    assert_eq!(read(&b), canonical(MESSY));
    for untouched in [&hidden, &notes, &outside] {
        assert_eq!(read(untouched), MESSY, "{}", untouched.display());
    }
}

#[cfg(unix)]
#[test]
fn a_link_named_is_followed_and_stays_a_link() {
    let dir = temp_dir("tml-fmt", "link");
    let target = write(&dir, "target.xml", MESSY);
    let link = dir.join("link.xml");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let o = tmlc(&dir, &["fmt", "link.xml"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(read(&target), canonical(MESSY));
    // Not a regular file (the test's own FIFO, never opened): refused, untouched.
    let fifo = dir.join("fifo.xml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo");
    let o = tmlc(&dir, &["fmt", "fifo.xml"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("not a regular file"),
        "{}",
        text(&o.stderr)
    );
}

#[cfg(unix)]
#[test]
fn a_file_with_hard_links_is_rewritten_in_place_and_every_name_sees_it() {
    use std::os::unix::fs::MetadataExt;
    let dir = temp_dir("tml-fmt", "hard-link");
    let first = write(&dir, "first.xml", MESSY);
    let second = dir.join("second.xml");
    std::fs::hard_link(&first, &second).unwrap();
    let inode = std::fs::metadata(&first).unwrap().ino();
    let o = tmlc(&dir, &["fmt", "first.xml"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(read(&first), canonical(MESSY));
    assert_eq!(read(&second), canonical(MESSY));
    assert_eq!(std::fs::metadata(&first).unwrap().ino(), inode);
    assert_eq!(std::fs::metadata(&first).unwrap().nlink(), 2);
    // --fix too (one implementation of rewriting in place).
    let broken = "<mission name=\"m\"><task name=\"t\"><action name=\"land\"/></task></mission>\n";
    std::fs::write(&first, broken).unwrap();
    let o = tmlc(&dir, &["--fix", "second.xml"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(read(&first), read(&second));
    assert!(read(&first).contains("\"LAND\""), "{}", read(&first));
}

#[cfg(unix)]
#[test]
fn a_rewritten_file_keeps_its_permissions_and_a_read_only_one_is_left_alone() {
    use std::os::unix::fs::PermissionsExt;
    let dir = temp_dir("tml-fmt", "permissions");
    let private = write(&dir, "private.xml", MESSY);
    std::fs::set_permissions(&private, std::fs::Permissions::from_mode(0o600)).unwrap();
    let o = tmlc(&dir, &["fmt", "private.xml"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(read(&private), canonical(MESSY));
    let mode = std::fs::metadata(&private).unwrap().permissions().mode();
    assert_eq!(mode & 0o777, 0o600);
    let locked = write(&dir, "locked.xml", MESSY);
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o444)).unwrap();
    let o = tmlc(&dir, &["fmt", "locked.xml"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("read-only"), "{}", text(&o.stderr));
    assert_eq!(read(&locked), MESSY);
}

#[test]
fn crlf_and_bom_are_kept_through_the_file() {
    let dir = temp_dir("tml-fmt", "crlf");
    let input = format!("\u{feff}{}", MESSY.replace('\n', "\r\n"));
    let path = write(&dir, "m.xml", &input);
    let o = tmlc(&dir, &["fmt", "m.xml"], None);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = read(&path);
    assert_eq!(
        out,
        format!("\u{feff}{}", canonical(MESSY).replace('\n', "\r\n"))
    );
}

#[test]
fn usage_errors_exit_2() {
    let dir = temp_dir("tml-fmt", "usage");
    for args in [
        &["fmt"][..],
        &["fmt", "-", "-"],
        &["fmt", "--checks", "x.xml"],
    ] {
        let o = tmlc(&dir, args, Some(""));
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
    }
}

#[test]
fn help_names_the_subcommand_and_its_flags() {
    let dir = temp_dir("tml-fmt", "help");
    let o = tmlc(&dir, &["--help"], None);
    assert!(text(&o.stdout).contains("fmt"), "{}", text(&o.stdout));
    let o = tmlc(&dir, &["fmt", "--help"], None);
    let help = text(&o.stdout);
    for flag in ["--check", "--error-format", "--color", "<FILE>..."] {
        assert!(help.contains(flag), "{flag} missing from:\n{help}");
    }
}
