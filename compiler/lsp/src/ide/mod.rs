//! What the editor asks about a mission, answered from its text and the vehicle profile alone.
//!
//! Nothing here knows the protocol: positions are byte offsets and [`Span`]s into the text, as
//! everywhere in the compiler, and the answers are plain data that `crate::convert` turns into
//! LSP types. Every function reads the text as it is while the author types, so it must work on
//! unfinished, ill-formed XML and never panic.

use tml_compiler::Span;

mod completion;
mod context;
mod definition;
mod folding;
mod hover;
mod references;
mod rename;
mod symbols;

pub use completion::{MAX_DOCUMENT_ITEMS, complete};
pub use definition::definition;
pub use folding::{folding_ranges, outermost as outermost_folds};
pub use hover::hover;
pub use references::{highlights, references};
pub use rename::{prepare_rename, rename};
pub use symbols::{named_items, root_element, symbols};

/// How well `name` matches `query`, both lowercased: 0 when it is the query, 1 when it starts
/// with it, 2 when it holds it, 3 when it holds its characters in order; None otherwise. An
/// empty query matches every name (1).
pub fn match_rank(query: &str, name: &str) -> Option<u8> {
    if query.is_empty() {
        return Some(1);
    }
    if name == query {
        return Some(0);
    }
    if name.starts_with(query) {
        return Some(1);
    }
    if name.contains(query) {
        return Some(2);
    }
    let mut chars = name.chars();
    query.chars().all(|q| chars.any(|c| c == q)).then_some(3)
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Completion {
    pub label: String,
    pub kind: CompletionKind,
    /// One line beside the label: the argument's type and unit, the parameter's source...
    pub detail: Option<String>,
    /// Markdown.
    pub documentation: Option<String>,
    /// The text the completion replaces (the part of the word already typed; empty to insert).
    pub replace: Span,
    pub insert: String,
    /// A D0 spelling, offered so that old files read, but marked deprecated.
    pub deprecated: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompletionKind {
    Action,
    Skill,
    Argument,
    Parameter,
    Comparison,
    Termination,
    Value,
    Task,
    Label,
    Element,
    Attribute,
}

/// What completion offers at a place.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Completions {
    /// Current spellings before D0 ones; the order to show them in when the editor's own
    /// ranking ties.
    pub items: Vec<Completion>,
    /// More of the document's tasks or labels match than [`MAX_DOCUMENT_ITEMS`]: the best
    /// matches are given, and the editor should ask again as more is typed.
    pub incomplete: bool,
}

/// A place that names what the cursor is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reference {
    /// The name itself: a task's name, one segment of a path, a label, an event's name.
    pub span: Span,
    /// The declaration: a task's or event's own name, a label's write.
    pub declaration: bool,
    pub kind: ReferenceKind,
}

/// How a place uses the name, as document highlights tell them apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceKind {
    /// A task's or event's name.
    Text,
    /// A reference to a task; a label read.
    Read,
    /// A label written (memorized).
    Write,
}

/// A range of lines to fold: an element over several lines (its end tag left showing), a
/// comment over several lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fold {
    /// 0-based, both folded.
    pub start_line: u32,
    pub end_line: u32,
    pub kind: FoldKind,
    /// How many elements enclose it, to keep the outermost when a client wants fewer.
    pub depth: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FoldKind {
    Element,
    Comment,
}

/// A task or event of a mission, for a workspace-wide search.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Named {
    pub name: String,
    /// Where it stands: a task's parent path, or `event handling` for an event.
    pub container: Option<String>,
    pub kind: SymbolKind,
    /// Its name's value.
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Hover {
    /// What the hover is about (the attribute value under the cursor).
    pub span: Span,
    /// Markdown.
    pub markdown: String,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Symbol {
    pub name: String,
    pub detail: Option<String>,
    pub kind: SymbolKind,
    /// The whole element.
    pub span: Span,
    /// The part to select: the `name` attribute's value.
    pub selection: Span,
    pub children: Vec<Symbol>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SymbolKind {
    Mission,
    Task,
    Action,
    EventHandling,
    Event,
}

#[cfg(test)]
mod tests {
    use super::*;
    use tml_compiler::profile::Profile;

    /// Calls every function at every offset of `text` (char boundaries or not, and past the
    /// end) and checks that every span they give lies in the text on char boundaries, and that
    /// rename's edits do not overlap.
    fn sweep(text: &str, profile: &Profile) {
        let in_text = |s: Span| {
            assert!(
                s.start <= s.end && s.end as usize <= text.len(),
                "{s:?} in {text:?}"
            );
            assert!(
                text.is_char_boundary(s.start as usize) && text.is_char_boundary(s.end as usize)
            );
        };
        fn walk(s: &Symbol, check: &dyn Fn(Span)) {
            check(s.span);
            check(s.selection);
            assert!(!s.name.trim().is_empty());
            s.children.iter().for_each(|c| walk(c, check));
        }
        for s in symbols(text) {
            walk(&s, &in_text);
        }
        for n in named_items(text) {
            in_text(n.span);
            assert!(!n.name.is_empty());
        }
        let lines = text.matches('\n').count() as u32;
        for f in folding_ranges(text) {
            assert!(
                f.start_line < f.end_line && f.end_line <= lines,
                "{f:?} in {text:?}"
            );
        }
        for offset in 0..=text.len() + 2 {
            let mut at = offset.min(text.len());
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            for c in complete(text, offset, profile).items {
                in_text(c.replace);
                // What the editor replaces holds the cursor.
                let (start, end) = (c.replace.start as usize, c.replace.end as usize);
                assert!(start <= at && at <= end, "{c:?} at {offset} in {text:?}");
                assert!(!c.label.is_empty());
            }
            if let Some(h) = hover(text, offset, profile) {
                in_text(h.span);
            }
            definition(text, offset, profile)
                .into_iter()
                .for_each(in_text);
            for r in references(text, offset, profile, true).unwrap_or_default() {
                in_text(r.span);
            }
            if let Ok((span, name)) = prepare_rename(text, offset, profile) {
                in_text(span);
                let edits = rename(text, offset, profile, "Renamed").unwrap_or_default();
                for pair in edits.windows(2) {
                    assert!(pair[0].span.end <= pair[1].span.start, "{edits:?}");
                }
                edits.iter().for_each(|e| in_text(e.span));
                assert!(!name.is_empty() || edits.is_empty());
            }
        }
    }

    #[test]
    fn never_panics_on_odd_and_truncated_text() {
        let profile = Profile::builtin();
        let odd = [
            "",
            "<",
            "<<",
            "\"",
            "'",
            ">",
            "</",
            "</>",
            "<!",
            "<!-",
            "<!--",
            "<!-- x",
            "<?",
            "<?x",
            "<![CDATA[",
            "<a",
            "<a ",
            "<a b",
            "<a b=",
            "<a b=\"",
            "<a b='x",
            "<a b=\"x\"",
            "<a/",
            "<a/>",
            "<a></b>",
            "</a><a>",
            "=\"\"",
            "<a \"x\" = 'y' / >",
            "<<a<b c=\"<\">",
            "<mission name=\"é😀",
            "<mission name=\"é😀\"><task name=\"😀\"><action name=\"",
            "<mission><task><condition currentTask=\"",
            "<mission><event_handling><event><termination mode=\"JUMP_TO_TASK\" task=\"",
            "<argument name=\"coordinates\" label=\"",
            "\u{feff}<mission/>",
            "\0<\0a\0 \0=\0\"",
            "<action name=\"WAIT\"/><argument name=\"\" value=\"",
            "&amp;<a b=\"&bogus;&#xD800;\"/>",
        ];
        for text in odd {
            sweep(text, &profile);
        }
        let junk: Vec<u8> = (0..600u32)
            .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
            .collect();
        sweep(&String::from_utf8_lossy(&junk), &profile);
        // Markup pieces and multi-byte characters in a pseudo-random order.
        let pieces = [
            "<", ">", "/", "=", "\"", "'", " ", "\n", "a", "é", "😀", "<!--", "-->", "name",
            "action", "&",
        ];
        let junk: String = (0..500u32)
            .map(|i| pieces[(i.wrapping_mul(2654435761) >> 7) as usize % pieces.len()])
            .collect();
        sweep(&junk, &profile);
        let mission = include_str!("../../../../missions/search_5_1.xml");
        sweep(mission, &profile);
        let boundaries: Vec<usize> = (0..=mission.len())
            .filter(|&i| mission.is_char_boundary(i))
            .collect();
        for cut in boundaries.iter().step_by(boundaries.len() / 7) {
            sweep(&mission[..*cut], &profile);
        }
        // Quotes and angle brackets deleted: unbalanced everywhere after them.
        for unbalance in ["\"", "<", ">"] {
            let at = mission.find("Go to corner B").unwrap();
            let (head, tail) = mission.split_at(at);
            sweep(
                &format!("{head}{}", tail.replacen(unbalance, "", 1)),
                &profile,
            );
        }
    }

    /// A mission of `n` leaf tasks in groups of ten, with a memorized point and an event
    /// watching a task near the end.
    fn large_mission(n: usize) -> String {
        let mut text = String::from("<mission name=\"Large\">\n");
        text.push_str("  <task name=\"Start\"><action name=\"MEMORIZE_POINT\"><argument name=\"coordinates\" label=\"home\"/></action></task>\n");
        for g in 0..n / 10 {
            text.push_str(&format!("  <task name=\"Group {g}\">\n"));
            for t in 0..10 {
                text.push_str(&format!(
                    "    <task name=\"Leg {t}\"><action name=\"GO_TO_POINT\"><argument name=\"coordinates\" value=\"({t}, {g}, 1)\"/></action></task>\n"
                ));
            }
            text.push_str("  </task>\n");
        }
        text.push_str("  <event_handling>\n    <event name=\"e\">\n      <condition currentTask=\"Group 7/Leg 3\"/>\n      <action name=\"GO_TO_POINT\"><argument name=\"coordinates\" label=\"home\"/></action>\n      <termination mode=\"ABORT_MISSION\"/>\n    </event>\n  </event_handling>\n</mission>\n");
        text
    }

    #[test]
    fn a_mission_of_ten_thousand_tasks() {
        let profile = Profile::builtin();
        let text = large_mission(10_000);
        let at = text.find("Group 7/Leg 3").unwrap() + 3;
        let started = std::time::Instant::now();
        let got = complete(&text, at, &profile);
        let completion = started.elapsed();
        // Every group and leg matches the `Gro` typed (`Start` does not): the first thousand.
        assert_eq!(got.items.len(), MAX_DOCUMENT_ITEMS);
        assert!(got.incomplete);
        assert!(got.items.iter().any(|c| c.label == "Group 7/Leg 3"));
        let everything = complete(&text, at - 3, &profile);
        assert_eq!(
            (everything.items.len(), everything.incomplete),
            (MAX_DOCUMENT_ITEMS, true)
        );
        assert_eq!(everything.items[0].label, "Start");
        // Typed out: the task first, then those that hold it, then its characters in order.
        let typed = complete(&text, at + "up 7/Leg 3".len(), &profile);
        assert!(!typed.incomplete);
        assert_eq!(typed.items[0].label, "Group 7/Leg 3");
        assert_eq!(typed.items[1].label, "Group 17/Leg 3");
        let started = std::time::Instant::now();
        let h = hover(&text, at, &profile).unwrap();
        let hovering = started.elapsed();
        assert_eq!(h.markdown, "Task `Group 7/Leg 3` (action `GO_TO_POINT`)");
        let action = text.rfind("GO_TO_POINT").unwrap();
        assert_eq!(
            complete(&text, action, &profile).items.len(),
            complete("<action name=\"", 14, &profile).items.len()
        );
        let targets = definition(&text, at, &profile);
        assert_eq!(targets.len(), 1);
        let label = text.rfind("home").unwrap();
        assert_eq!(definition(&text, label, &profile).len(), 1);
        assert_eq!(symbols(&text)[0].children.len(), 1 + 1000 + 1);
        // Nothing here reads a line to its end for every element: on one line, it would be
        // quadratic, and this would not end.
        let one_line = text.replace('\n', " ");
        assert_eq!(folding_ranges(&one_line), []);
        assert_eq!(symbols(&one_line)[0].children.len(), 1 + 1000 + 1);
        eprintln!(
            "{} bytes: completion {completion:?}, hover {hovering:?}",
            text.len()
        );
    }
}
