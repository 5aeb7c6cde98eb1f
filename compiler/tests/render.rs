//! The human rendering of diagnostics on long lines, as data.
//!
//! - A table of cases (the checker's own diagnostics on one-line missions, and hand-made labels
//!   where the checker has none to give: multi-line spans, empty spans, spans past the end), each
//!   rendering pinned by a snapshot in `snapshots/render__*.snap`.
//! - Properties over generated long inputs: every label's first character and message are shown,
//!   every source line fits the width, what one diagnostic prints is bounded, and the header's
//!   `line:column` is the JSON's.
//! - Sizes at scale: a mission of one line of a megabyte, and 4,000 diagnostics on one line, print
//!   a bounded number of bytes per diagnostic (sizes, never times: the times are in
//!   `docs/performance.md`).

use proptest::prelude::*;
use std::ops::Range;
use tml_compiler::check::{self, Checked};
use tml_compiler::codes;
use tml_compiler::diagnostic::{Applicability, Edit};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_compiler::render::{self, HumanOptions, SourceFile};
use tml_compiler::{Diagnostic, Span};

macro_rules! snapshot {
    ($name:expr, $value:expr) => {
        insta::with_settings!({
            snapshot_path => concat!(env!("CARGO_MANIFEST_DIR"), "/../snapshots"),
            prepend_module_to_snapshot => false,
            omit_expression => true,
        }, {
            insta::assert_snapshot!($name, $value);
        })
    };
}

const NAME: &str = "m.xml";

/// Tasks `first..` written on one line until they take `bytes` bytes.
fn tasks(first: usize, bytes: usize) -> String {
    let mut out = String::new();
    let mut i = first;
    while out.len() < bytes {
        out.push_str(&format!(
            "<task name=\"t{i}\"><action name=\"TAKE_OFF\"/></task>"
        ));
        i += 1;
    }
    out
}

fn one_line(parts: &[&str]) -> String {
    format!("<mission name=\"M\">{}</mission>\n", parts.concat())
}

fn checked(text: &str) -> Checked {
    check::check_source(text, &Profile::builtin(), &InputLimits::default())
}

fn human(text: &str, diagnostics: &[Diagnostic]) -> String {
    render::render_human(&SourceFile { name: NAME, text }, diagnostics)
}

fn json(text: &str, diagnostics: &[Diagnostic]) -> Vec<serde_json::Value> {
    render::json_line(&SourceFile { name: NAME, text }, diagnostics)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// The span of the `nth` occurrence of `needle` in `text`.
fn find(text: &str, needle: &str, nth: usize) -> Span {
    let start = text
        .match_indices(needle)
        .nth(nth)
        .unwrap_or_else(|| panic!("`{needle}` #{nth} is in the text"))
        .0;
    Span::new(start, start + needle.len())
}

/// A case of the table: a text and the diagnostics on it.
struct Case {
    name: &'static str,
    text: String,
    diagnostics: Vec<Diagnostic>,
    width: usize,
}

fn from_checker(name: &'static str, text: String) -> Case {
    let diagnostics = checked(&text).diagnostics;
    assert!(
        !diagnostics.is_empty(),
        "{name}: the checker finds something"
    );
    Case {
        name,
        text,
        diagnostics,
        width: HumanOptions::DEFAULT_WIDTH,
    }
}

fn made(name: &'static str, text: String, diagnostic: impl Fn(&str) -> Diagnostic) -> Case {
    let diagnostics = vec![diagnostic(&text)];
    Case {
        name,
        text,
        diagnostics,
        width: HumanOptions::DEFAULT_WIDTH,
    }
}

fn error(message: &str, span: Span) -> Diagnostic {
    Diagnostic::new(codes::UNKNOWN_ELEMENT, message, span)
}

fn cases() -> Vec<Case> {
    let long = "x".repeat(200_000);
    vec![
        from_checker(
            "misspelt_action_at_the_start",
            one_line(&[
                "<task name=\"a\"><action name=\"TAKE_OF\"/></task>",
                &tasks(0, 200_000),
            ]),
        ),
        from_checker(
            "misspelt_action_in_the_middle",
            one_line(&[
                &tasks(0, 100_000),
                "<task name=\"a\"><action name=\"TAKE_OF\"/></task>",
                &tasks(5000, 100_000),
            ]),
        ),
        from_checker(
            "misspelt_action_at_the_end",
            one_line(&[
                &tasks(0, 200_000),
                "<task name=\"a\"><action name=\"TAKE_OF\"/></task>",
            ]),
        ),
        from_checker(
            "reference_far_from_its_task",
            one_line(&[
                "<task name=\"Explore building\"><action name=\"EXPLORE_SPACE\"/></task>",
                &tasks(0, 200_000),
                "<event_handling><event name=\"E\"><condition currentTask=\"explore building\"/>",
                "<termination mode=\"NEXT_TASK\"/></event></event_handling>",
            ]),
        ),
        from_checker(
            "huge_quoted_name",
            one_line(&[
                &format!(
                    "<task name=\"a\"><action name=\"{}\"/></task>",
                    "N".repeat(1 << 16)
                ),
                &tasks(0, 1000),
            ]),
        ),
        from_checker(
            "wide_characters",
            one_line(&[
                &"<task name=\"離陸と着陸\"><action name=\"TAKE_OFF\"/></task>".repeat(2000),
                "<task name=\"探索\"><action name=\"EXPLORE_SPAC\"/></task>",
                &"<task name=\"着陸\"><action name=\"LAND\"/></task>".repeat(2000),
            ]),
        ),
        from_checker(
            "tabs",
            one_line(&[
                &tasks(0, 50_000).replace("><", ">\t<"),
                "\t<task name=\"a\">\t\t<action name=\"TAKE_OF\"/>\t</task>\t",
                &tasks(0, 50_000).replace("><", ">\t<"),
            ]),
        ),
        made(
            "suggestion_with_edits_far_apart",
            format!("{long}<actoin name=\"X\">{long}</actoin>{long}\n"),
            |t| {
                let (open, close) = (find(t, "actoin", 0), find(t, "actoin", 1));
                error("TML has no element `<actoin>`", open).with_suggestion(
                    "did you mean `<action>`?",
                    vec![Edit::new(open, "action"), Edit::new(close, "action")],
                    Applicability::MaybeIncorrect,
                )
            },
        ),
        made(
            "labels_at_the_line_start_and_end",
            format!("<{long}>\n"),
            |t| {
                error("the first and the last character", Span::new(0, 1))
                    .with_primary_message("first")
                    .with_label(Span::new(t.len() - 2, t.len() - 1), "last")
            },
        ),
        made(
            "two_labels_far_apart_and_one_between",
            format!("{long}<a>{long}<b>{long}<c>{long}\n"),
            |t| {
                error("three places", find(t, "<b>", 0))
                    .with_primary_message("here")
                    .with_label(find(t, "<a>", 0), "and here")
                    .with_label(find(t, "<c>", 0), "and there")
            },
        ),
        made(
            "multi_line_span_on_long_lines",
            format!("{long}<open\n{long}\n{long}close>{long}\n"),
            |t| {
                error(
                    "a span over three long lines",
                    find(t, "<open", 0).to(find(t, "close>", 0)),
                )
                .with_primary_message("this element")
            },
        ),
        made(
            "multi_line_span_over_many_lines",
            format!(
                "{long}<open\n{}{long}close>{long}\n",
                format!("{long}\n").repeat(40)
            ),
            |t| {
                error(
                    "a span over forty-two lines",
                    find(t, "<open", 0).to(find(t, "close>", 0)),
                )
                .with_primary_message("this element")
                .with_label(find(t, "\n", 20), "a line in the middle")
            },
        ),
        made(
            "span_wider_than_the_width",
            format!("{long}<{long}>{long}\n"),
            |t| {
                let start = find(t, "<", 0).start as usize;
                let end = find(t, ">", 0).end as usize;
                error("an element of 200 KB", Span::new(start, end))
                    .with_primary_message("this element")
            },
        ),
        made(
            "empty_span_and_a_label_past_the_end",
            format!("{long}<a/>{long}"),
            |t| {
                let at = find(t, "/>", 0).start as usize;
                error("an insertion point", Span::new(at, at))
                    .with_primary_message("insert here")
                    .with_label(Span::new(t.len() + 10, t.len() + 20), "past the end")
                    .with_replacement(
                        "insert a name",
                        Span::new(at, at),
                        " name=\"X\"",
                        Applicability::MaybeIncorrect,
                    )
            },
        ),
        made(
            "control_and_bidirectional_characters",
            format!("{long}\u{1b}[31m<a \u{202e}b=\"c\"/>\u{7}{long}\r\n"),
            |t| error("a strange element", find(t, "<a", 0)).with_primary_message("here"),
        ),
        made(
            "crlf_lines_and_a_span_at_the_line_end",
            format!("<a>\r\n{long}<b>\r\n<c>\r\n"),
            |t| {
                error("two lines", find(t, "<b>", 0))
                    .with_primary_message("here")
                    .with_label(find(t, "<c>", 0), "and the next")
            },
        ),
        Case {
            width: 40,
            ..from_checker(
                "a_narrow_width",
                one_line(&[
                    &tasks(0, 10_000),
                    "<task name=\"a\"><action name=\"TAKE_OF\"/></task>",
                    &tasks(300, 10_000),
                ]),
            )
        },
    ]
}

#[test]
fn each_case_renders_as_its_snapshot() {
    for case in cases() {
        let file = SourceFile {
            name: NAME,
            text: &case.text,
        };
        let options = HumanOptions { width: case.width };
        let rendered = render::render_human_with(&file, &case.diagnostics, &options);
        assert!(
            rendered.len() <= 4096 * case.diagnostics.len(),
            "{}: {} bytes",
            case.name,
            rendered.len()
        );
        assert_headers_agree(&case.text, &case.diagnostics, &rendered);
        snapshot!(format!("render__{}", case.name), rendered);
    }
}

/// Each diagnostic's `┌─ file:line:column` is the JSON's primary `line` and `column`.
fn assert_headers_agree(text: &str, diagnostics: &[Diagnostic], rendered: &str) {
    let headers: Vec<(usize, usize)> = rendered
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix(&format!("┌─ {NAME}:")))
        .map(|rest| {
            let (line, column) = rest.split_once(':').unwrap();
            (line.parse().unwrap(), column.parse().unwrap())
        })
        .collect();
    let expected: Vec<(usize, usize)> = json(text, diagnostics)
        .iter()
        .map(|d| {
            let p = &d["primary"];
            (
                p["line"].as_u64().unwrap() as usize,
                p["column"].as_u64().unwrap() as usize,
            )
        })
        .collect();
    assert_eq!(headers, expected, "{rendered}");
}

#[test]
fn an_invisible_character_is_shown_and_marked_and_the_files_bom_is_not_shown() {
    let stray =
        "<mission name=\"M\">\u{feff}<task name=\"t\"><action name=\"LAND\"/></task></mission>\n";
    let out = human(stray, &checked(stray).diagnostics);
    assert!(out.contains("TML0009"), "{out}");
    let line = out.lines().find(|l| l.starts_with("1 │")).unwrap();
    let marks = out
        .lines()
        .skip_while(|l| !l.starts_with("1 │"))
        .nth(1)
        .unwrap();
    let at = line.chars().position(|c| c == '\u{fffd}').expect(line);
    assert_eq!(marks.chars().position(|c| c == '^'), Some(at), "{out}");
    let bom =
        "\u{feff}<mission name=\"M\"><task name=\"t\"><action name=\"LND\"/></task></mission>\n";
    let out = human(bom, &checked(bom).diagnostics);
    let line = out.lines().find(|l| l.starts_with("1 │")).unwrap();
    assert!(line.starts_with("1 │ <mission"), "{out}");
    let marks = out
        .lines()
        .skip_while(|l| !l.starts_with("1 │"))
        .nth(1)
        .unwrap();
    let at = line.find("LND").map(|b| line[..b].chars().count());
    assert_eq!(marks.chars().position(|c| c == '^'), at, "{out}");
}

#[test]
fn short_lines_render_as_they_always_did() {
    // The cut never touches a line that fits: the same text at any width that holds it.
    let text =
        "<mission name=\"M\">\n  <task name=\"a\"><action name=\"TAKE_OF\"/></task>\n</mission>\n";
    let diagnostics = checked(text).diagnostics;
    let file = SourceFile { name: NAME, text };
    let default = render::render_human(&file, &diagnostics);
    assert!(default.contains("2 │   <task name=\"a\"><action name=\"TAKE_OF\"/></task>\n"));
    for width in [80, 140, 1000] {
        let options = HumanOptions { width };
        assert_eq!(
            render::render_human_with(&file, &diagnostics, &options),
            default
        );
    }
}

#[test]
fn colours_change_nothing_but_the_escapes() {
    use codespan_reporting::term::termcolor::Buffer;
    let case = from_checker(
        "reference_far_from_its_task",
        one_line(&[
            "<task name=\"Explore building\"><action name=\"EXPLORE_SPACE\"/></task>",
            &tasks(0, 10_000),
            "<event_handling><event name=\"E\"><condition currentTask=\"explore building\"/>",
            "<termination mode=\"NEXT_TASK\"/></event></event_handling>",
        ]),
    );
    let file = SourceFile {
        name: NAME,
        text: &case.text,
    };
    let mut buffer = Buffer::ansi();
    render::write_human(&mut buffer, &file, &case.diagnostics).unwrap();
    let coloured = String::from_utf8(buffer.into_inner()).unwrap();
    assert!(coloured.contains("\u{1b}["), "colours are written");
    assert_eq!(
        strip_escapes(&coloured),
        render::render_human(&file, &case.diagnostics)
    );

    let mut plain = Buffer::no_color();
    render::write_human(&mut plain, &file, &case.diagnostics).unwrap();
    assert_eq!(
        String::from_utf8(plain.into_inner()).unwrap(),
        render::render_human(&file, &case.diagnostics)
    );
}

fn strip_escapes(text: &str) -> String {
    let mut out = String::new();
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            for c in chars.by_ref() {
                if c == 'm' {
                    break;
                }
            }
        } else {
            out.push(c);
        }
    }
    out
}

#[test]
fn a_megabyte_on_one_line_prints_a_few_hundred_bytes() {
    let text = one_line(&[
        &tasks(0, 500_000),
        "<task name=\"a\"><action name=\"TAKE_OF\"/></task>",
        &tasks(20_000, 500_000),
    ]);
    assert!(text.len() > 1_000_000);
    let diagnostics = checked(&text).diagnostics;
    assert_eq!(diagnostics.len(), 1);
    let rendered = human(&text, &diagnostics);
    assert!(
        rendered.len() < 1024,
        "{} bytes:\n{rendered}",
        rendered.len()
    );
    assert!(
        rendered.contains("<action name=\"TAKE_OF\"/>"),
        "{rendered}"
    );
    assert!(rendered.contains("<action name=\"TAKE_OFF\"/></task><task name=\"t"));
    assert_headers_agree(&text, &diagnostics, &rendered);
    // The JSON keeps the exact positions.
    let span = find(&text, "TAKE_OF\"", 0);
    let d = &json(&text, &diagnostics)[0];
    assert_eq!(d["primary"]["byte_start"], span.start);
    assert_eq!(d["primary"]["column"], span.start + 1);
}

#[test]
fn thousands_of_diagnostics_on_one_line_each_print_a_bounded_part() {
    let text = one_line(&[
        "<task name=\"t\"><action name=\"TAKE_OFF\"/>",
        &"<qq/>".repeat(4000),
        "</task>",
    ]);
    let diagnostics = checked(&text).diagnostics;
    assert_eq!(diagnostics.len(), 4000);
    let rendered = human(&text, &diagnostics);
    let blocks: Vec<&str> = rendered.split("\n\n").filter(|b| !b.is_empty()).collect();
    assert_eq!(blocks.len(), 4000);
    let largest = blocks.iter().map(|b| b.len()).max().unwrap();
    assert!(
        largest < 512,
        "the largest diagnostic takes {largest} bytes"
    );
    // The same elements on lines of their own print as much, give or take the gutter.
    let lines = text.replace("<qq/>", "\n<qq/>");
    let on_lines = human(&lines, &checked(&lines).diagnostics);
    assert!(
        rendered.len() < on_lines.len() * 2,
        "{} against {}",
        rendered.len(),
        on_lines.len()
    );
}

#[test]
fn a_huge_attribute_value_is_shortened_in_every_message() {
    let value = "V".repeat(1 << 18);
    let text = one_line(&[&format!(
        "<task name=\"{value}\"><action name=\"{value}\"/></task>"
    )]);
    let diagnostics = checked(&text).diagnostics;
    let rendered = human(&text, &diagnostics);
    assert!(rendered.len() < 2048 * diagnostics.len(), "{rendered}");
    // The JSON keeps the message whole.
    let messages: Vec<String> = json(&text, &diagnostics)
        .iter()
        .map(|d| d["message"].as_str().unwrap().to_string())
        .collect();
    assert!(messages.iter().any(|m| m.contains(&value)), "{messages:?}");
}

// ---- Properties over generated long inputs ---------------------------------------------------

/// One generated label: on which line, where on it (a fraction of its length), how long.
#[derive(Clone, Debug)]
struct LabelPlan {
    line: usize,
    at: f64,
    length: usize,
    to_line: Option<usize>,
}

const MARKERS: [char; 4] = ['Ⓐ', 'Ⓑ', 'Ⓒ', 'Ⓓ'];

fn filler() -> impl Strategy<Value = char> {
    prop_oneof![
        8 => Just('x'),
        2 => Just(' '),
        1 => Just('\t'),
        1 => Just('é'),
        1 => Just('日'),
        1 => Just('\u{301}'),
    ]
}

fn line_length() -> impl Strategy<Value = usize> {
    prop_oneof![0usize..200, 1000usize..60_000]
}

fn plan() -> impl Strategy<Value = (Vec<usize>, Vec<char>, Vec<LabelPlan>, usize)> {
    (
        prop::collection::vec(line_length(), 1..5),
        prop::collection::vec(filler(), 1..64),
        prop::collection::vec(
            (
                0usize..5,
                0.0f64..=1.0,
                prop_oneof![Just(0usize), 1usize..20, 200usize..20_000],
                prop::option::weighted(0.2, 0usize..5),
            ),
            1..=4,
        ),
        prop_oneof![Just(140usize), 20usize..300],
    )
        .prop_map(|(lengths, alphabet, labels, width)| {
            let labels = labels
                .into_iter()
                .map(|(line, at, length, to_line)| LabelPlan {
                    line,
                    at,
                    length,
                    to_line,
                })
                .collect();
            (lengths, alphabet, labels, width)
        })
}

/// The text of the plan, each label's first character replaced by its marker, and the spans.
fn build(lengths: &[usize], alphabet: &[char], labels: &[LabelPlan]) -> (String, Vec<Span>) {
    let mut chars: Vec<char> = Vec::new();
    let mut line_starts = Vec::new();
    for (i, &length) in lengths.iter().enumerate() {
        line_starts.push(chars.len());
        chars.extend((0..length).map(|j| alphabet[(i * 7 + j * 13 + j / 5) % alphabet.len()]));
        chars.push('\n');
    }
    let mut spans = Vec::new();
    let mut marked = Vec::new();
    for label in labels {
        let line = label.line % lengths.len();
        let start = line_starts[line] + (label.at * lengths[line] as f64) as usize;
        let end = match label.to_line {
            Some(to) if to % lengths.len() > line => {
                line_starts[to % lengths.len()] + label.length.min(lengths[to % lengths.len()])
            }
            _ => (start + label.length).min(line_starts[line] + lengths[line]),
        };
        spans.push(start..end);
        marked.push(start);
    }
    for (i, &at) in marked.iter().enumerate() {
        if at < chars.len() && chars[at] != '\n' {
            chars[at] = MARKERS[i];
        }
    }
    let text: String = chars.iter().collect();
    let byte = |char_index: usize| {
        chars[..char_index]
            .iter()
            .map(|c| c.len_utf8())
            .sum::<usize>()
    };
    let spans = spans
        .into_iter()
        .map(|r: Range<usize>| Span::new(byte(r.start), byte(r.end)))
        .collect();
    (text, spans)
}

fn display_width(line: &str) -> usize {
    use unicode_width::UnicodeWidthChar;
    let mut column = 0;
    for c in line.chars() {
        column += match c {
            '\t' => 4 - column % 4,
            c => c.width().unwrap_or(0),
        };
    }
    column
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn generated_long_lines_fit_and_show_every_label((lengths, alphabet, labels, width) in plan()) {
        let (text, spans) = build(&lengths, &alphabet, &labels);
        let mut d = error("generated", spans[0]).with_primary_message("label 0");
        for (i, &span) in spans.iter().enumerate().skip(1) {
            d = d.with_label(span, format!("label {i}"));
        }
        let diagnostics = vec![d];
        let file = SourceFile { name: NAME, text: &text };
        let rendered = render::render_human_with(&file, &diagnostics, &HumanOptions { width });

        for (i, &span) in spans.iter().enumerate() {
            prop_assert!(rendered.contains(&format!("label {i}")), "label {i} is shown:\n{rendered}");
            let marker = text[span.start as usize..].chars().next();
            if marker == Some(MARKERS[i]) {
                prop_assert!(rendered.contains(MARKERS[i]), "label {i}'s start is shown:\n{rendered}");
            }
        }
        let budget = width.max(80);
        for line in rendered.lines().filter(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit())) {
            prop_assert!(display_width(line) <= budget, "{} columns: {line}", display_width(line));
        }
        prop_assert!(rendered.len() <= 1024 + 3072 * spans.len(), "{} bytes", rendered.len());
        assert_headers_agree(&text, &diagnostics, &rendered);
    }
}
