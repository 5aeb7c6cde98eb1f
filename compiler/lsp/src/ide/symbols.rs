//! The outline: the mission, its tasks nested as in the file (a leaf's action as its detail),
//! and the event handling with its events and their actions. Read with the tolerant scan, so the
//! outline survives a half-typed tag. A missing or empty name shows as `(unnamed)`: editors
//! refuse empty names. Also the tasks and events of a mission for a search across missions
//! ([`named_items`]).
//!
//! A leaf's action is its detail, not a child: a child would repeat it, and double the outline
//! of a large mission (the outline of 10,000 tasks is 2 MB of JSON).

use super::context;
use super::{Named, Symbol, SymbolKind};
use tml_compiler::Span;
use tml_compiler::syntax::tolerant::Tree;

pub fn symbols(text: &str) -> Vec<Symbol> {
    let tree = Tree::new(text);
    tree.top_level()
        .filter_map(|e| match tree.name(e) {
            "mission" => Some(mission(&tree, e)),
            "task" => Some(task(&tree, e)),
            _ => None,
        })
        .collect()
}

/// The element's `name` value (trimmed) and its span, or the element name's span.
fn named(tree: &Tree, e: usize) -> (String, Span) {
    match tree.attr(e, "name") {
        Some(a) if a.value.is_some() => {
            let name = tree.value(a).trim().to_string();
            let shown = if name.is_empty() {
                "(unnamed)".to_string()
            } else {
                name
            };
            (shown, a.value.unwrap_or(tree.elements[e].name))
        }
        _ => ("(unnamed)".to_string(), tree.elements[e].name),
    }
}

fn symbol(tree: &Tree, e: usize, kind: SymbolKind, detail: Option<String>) -> Symbol {
    let (name, selection) = named(tree, e);
    Symbol {
        name,
        detail,
        kind,
        span: tree.elements[e].span,
        selection,
        children: Vec::new(),
    }
}

fn plural(n: usize, what: &str) -> String {
    format!("{n} {what}{}", if n == 1 { "" } else { "s" })
}

fn mission(tree: &Tree, e: usize) -> Symbol {
    let mut children = Vec::new();
    for c in tree.children(e) {
        match tree.name(c) {
            "task" => children.push(task(tree, c)),
            "event_handling" => children.push(event_handling(tree, c)),
            _ => {}
        }
    }
    let tasks = children
        .iter()
        .filter(|s| s.kind == SymbolKind::Task)
        .count();
    Symbol {
        children,
        ..symbol(tree, e, SymbolKind::Mission, Some(plural(tasks, "task")))
    }
}

fn task(tree: &Tree, e: usize) -> Symbol {
    let mut children = Vec::new();
    let mut action = None;
    let mut subtasks = 0;
    for c in tree.children(e) {
        match tree.name(c) {
            "task" => {
                subtasks += 1;
                children.push(task(tree, c));
            }
            "action" if action.is_none() => action = Some(named(tree, c).0),
            _ => {}
        }
    }
    let detail = match action {
        Some(a) if subtasks == 0 => Some(a),
        _ => (subtasks > 0).then(|| plural(subtasks, "subtask")),
    };
    Symbol {
        children,
        ..symbol(tree, e, SymbolKind::Task, detail)
    }
}

fn event_handling(tree: &Tree, e: usize) -> Symbol {
    let events: Vec<Symbol> = tree
        .children(e)
        .filter(|&c| tree.name(c) == "event")
        .map(|c| event(tree, c))
        .collect();
    let element = &tree.elements[e];
    Symbol {
        name: "event handling".to_string(),
        detail: Some(plural(events.len(), "event")),
        kind: SymbolKind::EventHandling,
        span: element.span,
        selection: element.name,
        children: events,
    }
}

fn event(tree: &Tree, e: usize) -> Symbol {
    let mut mode = None;
    let mut actions = Vec::new();
    for c in tree.children(e) {
        match tree.name(c) {
            "action" => actions.push(symbol(tree, c, SymbolKind::Action, None)),
            "termination" => mode = mode.or_else(|| tree.attr_value(c, "mode")),
            "ending" => mode = mode.or_else(|| tree.attr_value(c, "step")),
            _ => {}
        }
    }
    Symbol {
        children: actions,
        ..symbol(tree, e, SymbolKind::Event, mode)
    }
}

/// The name of a text's first element, past a byte order mark, the XML declaration, comments,
/// a DOCTYPE and white space (as the editor setups tell missions from other XML).
pub fn root_element(text: &str) -> Option<&str> {
    let mut rest = text.strip_prefix('\u{feff}').unwrap_or(text);
    loop {
        rest = rest.trim_start();
        if let Some(r) = rest.strip_prefix("<!--") {
            rest = &r[r.find("-->")? + 3..];
        } else if rest.starts_with("<?") || rest.starts_with("<!") {
            rest = &rest[rest.find('>')? + 1..];
        } else {
            break;
        }
    }
    let name = rest.strip_prefix('<')?;
    let end = name
        .find(|c: char| c.is_whitespace() || matches!(c, '/' | '>' | '<'))
        .unwrap_or(name.len());
    (end > 0).then(|| &name[..end])
}

/// The mission's tasks (by name, within their parent's path) and events, in document order;
/// unnamed ones left out.
pub fn named_items(text: &str) -> Vec<Named> {
    let tree = Tree::new(text);
    let tasks = context::tasks(&tree);
    let paths = context::paths(&tasks);
    let mut out = Vec::new();
    let mut events = (0..tree.elements.len())
        .filter(|&e| {
            tree.name(e) == "event"
                && tree.elements[e]
                    .parent
                    .is_some_and(|p| tree.name(p) == "event_handling")
        })
        .peekable();
    let push_event = |e: usize, out: &mut Vec<Named>| {
        if let Some(span) = tree
            .attr_index(e, "name")
            .and_then(|a| context::trimmed_value(&tree, a))
        {
            out.push(Named {
                name: tree.attr_value(e, "name").unwrap_or_default(),
                container: Some("event handling".to_string()),
                kind: SymbolKind::Event,
                span,
            });
        }
    };
    for t in &tasks {
        while let Some(e) = events.next_if(|&e| e < t.element) {
            push_event(e, &mut out);
        }
        let Some(span) = tree
            .attr_index(t.element, "name")
            .and_then(|a| context::trimmed_value(&tree, a))
        else {
            continue;
        };
        out.push(Named {
            name: t.name.to_string(),
            container: t.parent.map(|p| paths[p as usize].clone()),
            kind: SymbolKind::Task,
            span,
        });
    }
    for e in events {
        push_event(e, &mut out);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The outline as indented lines: kind, name, detail, and the selected text.
    fn outline(text: &str) -> Vec<String> {
        fn walk(text: &str, s: &Symbol, depth: usize, out: &mut Vec<String>) {
            assert!(
                s.span.start <= s.selection.start && s.selection.end <= s.span.end,
                "{s:?}"
            );
            out.push(format!(
                "{}{:?} {} [{}] `{}`",
                "  ".repeat(depth),
                s.kind,
                s.name,
                s.detail.as_deref().unwrap_or("-"),
                &text[s.selection.range()]
            ));
            for c in &s.children {
                walk(text, c, depth + 1, out);
            }
        }
        let mut out = Vec::new();
        for s in symbols(text) {
            walk(text, &s, 0, &mut out);
        }
        out
    }

    #[test]
    fn the_outline_of_the_surveillance_mission() {
        let text = include_str!("../../../../missions/search_5_1.xml");
        let got = outline(text);
        let want = [
            "Mission Search for a subject (section 5.1) [3 tasks] `Search for a subject (section 5.1)`",
            "  Task Preparation [3 subtasks] `Preparation`",
            "    Task Take off [TAKE_OFF] `Take off`",
            "    Task Stabilize after take-off [STABILIZE] `Stabilize after take-off`",
            "    Task Memorize the starting point [MEMORIZE_POINT] `Memorize the starting point`",
            "  Task Search the square [4 subtasks] `Search the square`",
        ];
        assert_eq!(got[..want.len()], want);
        let tail = [
            "  EventHandling event handling [2 events] `event_handling`",
            "    Event Subject found [END_MISSION] `Subject found`",
            "      Action STABILIZE [-] `STABILIZE`",
            "      Action FLIP [-] `FLIP`",
            "      Action GO_TO_POINT [-] `GO_TO_POINT`",
            "      Action LAND [-] `LAND`",
            "    Event Low battery [ABORT_MISSION] `Low battery`",
            "      Action LAND [-] `LAND`",
        ];
        assert_eq!(got[got.len() - tail.len()..], tail);
        let whole = symbols(text);
        assert_eq!(
            &text[whole[0].span.range()].lines().last().unwrap(),
            &"</mission>"
        );
    }

    #[test]
    fn root_elements() {
        for (text, root) in [
            (
                "\u{feff}<?xml version=\"1.0\"?>\n<!-- <task> -->\n<!DOCTYPE x>\n <mission name=\"m\">",
                Some("mission"),
            ),
            ("<mission/>", Some("mission")),
            ("<missions>", Some("missions")),
            ("<!-- never closed <mission>", None),
            ("text", None),
            ("< mission>", None),
            ("", None),
        ] {
            assert_eq!(root_element(text), root, "{text}");
        }
    }

    #[test]
    fn named_items_for_a_search_across_missions() {
        let text = "<mission name=\"m\">\n  <task name=\"A &amp; B\"><task name=\" Go \"/><task name=\"\"/></task>\n  <event_handling><event name=\"Low\"/><event/></event_handling>\n  <task name=\"Last\"/>\n</mission>";
        let got: Vec<(String, Option<String>, SymbolKind, &str)> = named_items(text)
            .into_iter()
            .map(|n| (n.name, n.container, n.kind, &text[n.span.range()]))
            .collect();
        let s = |t: &str| t.to_string();
        assert_eq!(
            got,
            [
                (s("A & B"), None, SymbolKind::Task, "A &amp; B"),
                (s("Go"), Some(s("A & B")), SymbolKind::Task, "Go"),
                (
                    s("Low"),
                    Some(s("event handling")),
                    SymbolKind::Event,
                    "Low"
                ),
                (s("Last"), None, SymbolKind::Task, "Last"),
            ]
        );
    }

    #[test]
    fn unfinished_text_still_has_an_outline() {
        let text = "<mission name=\"é 😀\">\n  <task name=\"\">\n    <task>\n      <action name=\"LAND\n  <task name=\"B\"";
        assert_eq!(
            outline(text),
            [
                "Mission é 😀 [1 task] `é 😀`",
                "  Task (unnamed) [1 subtask] ``",
                "    Task (unnamed) [1 subtask] `task`",
                "      Task B [-] `B`",
            ]
        );
    }
}
