//! Files that are not D1 TML: other dialects of the Aerostack history, and fragments.
//!
//! These get one clear error and nothing else: checking a D3 file as TML would bury the one
//! useful fact (this is another language) under dozens of unknown-element errors.

use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::syntax::{Document, ElementId};

pub fn refuse(doc: &Document, root: ElementId) -> Option<Diagnostic> {
    if let Some(d) = other_dialect(doc) {
        return Some(d);
    }
    let element = doc.element(root);
    if element.name == "mission" {
        return None;
    }
    let mut d = Diagnostic::new(
        codes::ROOT_NOT_MISSION,
        format!("the root element is `<{}>`, not `<mission>`", element.name),
        element.name_span,
    )
    .with_primary_message("a TML file holds one <mission>");
    d = match element.name {
        "task" => d
            .with_note("this looks like a fragment of a mission (the paper's Example 2 is one)")
            .with_help("wrap it in <mission name=\"...\"> ... </mission>"),
        "event" => d
            .with_note("this looks like a fragment of a mission (the paper's Example 3 is one)")
            .with_help(
                "wrap it in <mission name=\"...\"> <task ...> ... </task> <event_handling> ... </event_handling> </mission>",
            ),
        "event_handling" => d.with_help("put it inside <mission name=\"...\">, after the tasks"),
        _ => d.with_help("a TML mission starts with <mission name=\"...\">"),
    };
    Some(d)
}

fn other_dialect(doc: &Document) -> Option<Diagnostic> {
    for (i, element) in doc.elements.iter().enumerate() {
        let id = ElementId(i as u32);
        let d2 = match element.name {
            "macro_task" | "call" => Some(element.name_span),
            "mission" => doc.attribute(id, "macro_task").map(|a| a.name_span),
            _ => None,
        };
        if let Some(span) = d2 {
            return Some(
                Diagnostic::new(
                    codes::DIALECT_D2,
                    "this is a D2 mission (macro tasks, 2017), which tmlc does not compile yet",
                    span,
                )
                .with_primary_message("D2 marks a file with macro tasks")
                .with_note("tmlc compiles D1, the language of the TML paper (2016), and reads D0 as legacy")
                .with_help("expand each macro task into the tasks it stands for"),
            );
        }
        let d3 = match element.name {
            "task_tree" | "recurrent_behavior" | "consult" => Some(element.name_span),
            "mission" => doc.attribute(id, "root_task").map(|a| a.name_span),
            _ => doc.attribute(id, "belief").map(|a| a.name_span),
        };
        if let Some(span) = d3 {
            return Some(
                Diagnostic::new(
                    codes::DIALECT_D3,
                    "this is a D3 mission (behaviours and beliefs, 2017-18), a different language from TML",
                    span,
                )
                .with_primary_message("D3 marks a file with this")
                .with_note("D3 replaced TML's actions, skills and parameters with behaviours and beliefs; tmlc compiles D1, the language of the TML paper")
                .with_help("rewrite the mission in D1: tasks with <action>s, <skill>s and <event_handling>"),
            );
        }
    }
    None
}
