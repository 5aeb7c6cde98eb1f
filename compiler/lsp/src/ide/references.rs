//! Find references and document highlights: what the value under the cursor names, and every
//! place in the mission that names the same thing.
//!
//! - A **task**, from its `name` or from a segment of a task reference (`currentTask`,
//!   `current_task`, a termination's `task`, a JUMP_TO_TASK action's `task` argument, a
//!   CURRENT_TASK condition's `value`): its name, and every segment of a reference that names it.
//!   A reference `Leg/Go` names two tasks, `Leg` and `Go`, each by its own segment; it counts
//!   only when it denotes exactly one task, as the checker resolves it
//!   (`check::references::resolve_path`), so an ambiguous or unknown reference names nothing.
//! - A **memory label**, from any argument or condition that writes or reads it: every write (its
//!   declarations, where go to definition leads) and every read.
//! - An **event**, from its name: nothing in a mission refers to an event, but the runtime's
//!   trace, the graph checks and the outline tell events by name, so the other events of the
//!   same name are listed with it.
//!
//! A task path never leaves its mission (`docs/language.md`, section 10), so neither do the
//! references. Everything is found with the tolerant scan of [`context`], so references are
//! found in a mission that does not parse.

use super::context::{self, At, LabelRole, Role};
use super::{Reference, ReferenceKind};
use std::collections::BTreeSet;
use tml_compiler::Span;
use tml_compiler::check::references::resolve_path;
use tml_compiler::profile::{Profile, names_fold};
use tml_compiler::syntax::tolerant::Tree;

/// What a value under the cursor names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Target {
    /// Tasks, as indices into [`context::tasks`]: one, or each candidate of an ambiguous
    /// reference (for rename to refuse).
    Tasks {
        tasks: Vec<u32>,
        ambiguous: bool,
    },
    Label(String),
    /// The `<event>` element.
    Event(usize),
}

/// The target, and the span of the text under the cursor that names it: a task's name, one
/// segment of a path, a label, an event's name (white space around left out).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Found {
    pub target: Target,
    /// The attribute under the cursor.
    pub attr: usize,
    pub span: Span,
    /// The name as the checker reads it (references replaced, trimmed).
    pub name: String,
}

/// What the value at `o` names, or why nothing is named there (for rename's refusal).
pub(crate) fn find(
    tree: &Tree,
    tasks: &[context::Task],
    profile: &Profile,
    o: usize,
) -> Result<Found, String> {
    const NOTHING: &str =
        "nothing to rename here: a task's name, a task path, a memory label or an event's name";
    let At::AttributeValue { element, attr } = context::locate(tree, o) else {
        return Err(NOTHING.to_string());
    };
    let o32 = o as u32;
    let trimmed = |what: &str| {
        context::trimmed_value(tree, attr).ok_or_else(|| format!("this {what} has no name yet"))
    };
    match context::role(tree, profile, element, attr) {
        Role::TaskName => {
            let span = trimmed("task")?;
            let t = tasks
                .binary_search_by_key(&element, |t| t.element)
                .map_err(|_| "this <task> is not in the mission's task tree".to_string())?;
            Ok(Found {
                target: Target::Tasks {
                    tasks: vec![t as u32],
                    ambiguous: false,
                },
                attr,
                span,
                name: tasks[t].name.to_string(),
            })
        }
        Role::TaskReference => {
            let segments = context::segments(tree, attr);
            let Some(k) = segments
                .iter()
                .position(|(_, s)| s.start <= o32 && o32 <= s.end)
            else {
                return Err(
                    "nothing to rename here: put the cursor on a task's name in the path"
                        .to_string(),
                );
            };
            let written = tree.value(tree.attr_at(attr));
            let written = written.trim();
            let denoted = context::resolve(tasks, written);
            if denoted.is_empty() {
                return Err(format!("no task matches `{written}`"));
            }
            // The task segment `k` names in each task the reference denotes.
            let up = segments.len() - 1 - k;
            let mut named: Vec<u32> = denoted
                .iter()
                .filter_map(|&t| ancestor(tasks, t, up))
                .collect();
            named.sort_unstable();
            named.dedup();
            let (name, span) = segments[k].clone();
            Ok(Found {
                target: Target::Tasks {
                    tasks: named,
                    ambiguous: denoted.len() > 1,
                },
                attr,
                span,
                name,
            })
        }
        Role::Label(_) => {
            let span = trimmed("label")?;
            let label = tree.value(tree.attr_at(attr)).trim().to_string();
            Ok(Found {
                target: Target::Label(label.clone()),
                attr,
                span,
                name: label,
            })
        }
        Role::EventName => {
            let span = trimmed("event")?;
            Ok(Found {
                target: Target::Event(element),
                attr,
                span,
                name: tree.value(tree.attr_at(attr)).trim().to_string(),
            })
        }
        Role::Action
        | Role::Skill
        | Role::ArgumentName(_)
        | Role::ArgumentValue(..)
        | Role::Parameter
        | Role::Comparison { .. }
        | Role::ConditionValue { .. }
        | Role::Mode
        | Role::Other => Err(NOTHING.to_string()),
    }
}

/// The task `up` levels above `t` (`t` itself for 0).
fn ancestor(tasks: &[context::Task], t: u32, up: usize) -> Option<u32> {
    std::iter::successors(Some(t), |&t| tasks[t as usize].parent).nth(up)
}

/// Every place that names what the value at `offset` names, in text order; `None` when the
/// cursor is on nothing that has references. Declarations (a task's name, a label's writes,
/// the event itself) only with `include_declaration`.
pub fn references(
    text: &str,
    offset: usize,
    profile: &Profile,
    include_declaration: bool,
) -> Option<Vec<Reference>> {
    let tree = Tree::new(text);
    let tasks = context::tasks(&tree);
    let o = context::clamp(text, offset);
    let found = find(&tree, &tasks, profile, o).ok()?;
    let mut all = of_target(&tree, &tasks, profile, &found.target);
    if !include_declaration {
        all.retain(|r| !r.declaration);
    }
    Some(all)
}

/// The places of [`references`] with their declarations, for highlighting in the document.
pub fn highlights(text: &str, offset: usize, profile: &Profile) -> Option<Vec<Reference>> {
    references(text, offset, profile, true)
}

/// Every place that names `target`, declarations included, in text order.
pub(crate) fn of_target(
    tree: &Tree,
    tasks: &[context::Task],
    profile: &Profile,
    target: &Target,
) -> Vec<Reference> {
    let mut out = match target {
        Target::Tasks { tasks: named, .. } => of_tasks(tree, tasks, profile, named),
        Target::Label(label) => context::label_uses(tree, profile)
            .into_iter()
            .filter(|(l, _, _)| l == label)
            .filter_map(|(_, attr, role)| {
                Some(Reference {
                    span: context::trimmed_value(tree, attr)?,
                    declaration: role == LabelRole::Write,
                    kind: match role {
                        LabelRole::Write => ReferenceKind::Write,
                        LabelRole::Read => ReferenceKind::Read,
                    },
                })
            })
            .collect(),
        Target::Event(event) => {
            let name = |e: usize| tree.attr_value(e, "name");
            let own = name(*event);
            (0..tree.elements.len())
                .filter(|&e| tree.name(e) == "event" && is_handled(tree, e))
                .filter(|&e| e == *event || (own.is_some() && name(e) == own))
                .filter_map(|e| {
                    Some(Reference {
                        span: context::trimmed_value(tree, tree.attr_index(e, "name")?)?,
                        declaration: e == *event,
                        kind: ReferenceKind::Text,
                    })
                })
                .collect()
        }
    };
    out.sort_by_key(|r| (r.span.start, r.span.end));
    out.dedup_by_key(|r| r.span);
    out
}

/// An `<event>` of the mission's `<event_handling>` (or the event under the cursor wherever it is).
fn is_handled(tree: &Tree, e: usize) -> bool {
    tree.elements[e]
        .parent
        .is_some_and(|p| tree.name(p) == "event_handling")
}

/// The names of `named` tasks, and every segment of a reference that names one of them.
fn of_tasks(
    tree: &Tree,
    tasks: &[context::Task],
    profile: &Profile,
    named: &[u32],
) -> Vec<Reference> {
    let mut out: Vec<Reference> = named
        .iter()
        .filter_map(|&t| {
            let e = tasks[t as usize].element;
            Some(Reference {
                span: context::trimmed_value(tree, tree.attr_index(e, "name")?)?,
                declaration: true,
                kind: ReferenceKind::Text,
            })
        })
        .collect();
    let references = context::task_references(tree, profile);
    out.extend(
        naming_segments(tree, tasks, &references, named)
            .into_iter()
            .map(|(_, span)| Reference {
                span,
                declaration: false,
                kind: ReferenceKind::Read,
            }),
    );
    out
}

/// Every segment of a task reference (of `references`, [`context::task_references`]) that names
/// one of `named` (sorted), as (attribute, its span): the reference denotes exactly one task, and
/// the segment stands for `named` in its chain.
pub(crate) fn naming_segments(
    tree: &Tree,
    tasks: &[context::Task],
    references: &[(usize, usize)],
    named: &[u32],
) -> Vec<(usize, Span)> {
    // A segment names a task only if it matches its name, at least with case folded: a cheap
    // test before resolving.
    let folded: BTreeSet<String> = named
        .iter()
        .map(|&t| names_fold(&tasks[t as usize].name))
        .collect();
    let mut out = Vec::new();
    let pairs = context::pairs(tasks);
    for &(_, attr) in references {
        let segments = context::segments(tree, attr);
        if !segments
            .iter()
            .any(|(s, _)| folded.contains(&names_fold(s)))
        {
            continue;
        }
        let written = tree.value(tree.attr_at(attr));
        let [denoted] = resolve_path(&pairs, &written)[..] else {
            continue;
        };
        for (k, (_, span)) in segments.iter().enumerate() {
            let up = segments.len() - 1 - k;
            if ancestor(tasks, denoted, up).is_some_and(|t| named.binary_search(&t).is_ok()) {
                out.push((attr, *span));
            }
        }
    }
    out
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A reference as (its text, 1-based line, declaration, kind).
    type Seen = (String, usize, bool, ReferenceKind);

    /// The references at `$0`, or None.
    fn refs_at(marked: &str, include: bool) -> Option<Vec<Seen>> {
        let at = marked.find("$0").expect("a $0 marker");
        let text = marked.replacen("$0", "", 1);
        let got = references(&text, at, &Profile::builtin(), include)?;
        Some(
            got.into_iter()
                .map(|r| {
                    let line = text[..r.span.start as usize].matches('\n').count() + 1;
                    (
                        text[r.span.range()].to_string(),
                        line,
                        r.declaration,
                        r.kind,
                    )
                })
                .collect(),
        )
    }

    pub(crate) const MISSION: &str = r#"<mission name="m">
  <task name="Survey">
    <task name="Corner"><action name="MEMORIZE_POINT"><argument name="coordinates" label="home"/></action></task>
    <task name=" Go "><action name="GO_TO_POINT"><argument name="coordinates" label="home"/></action></task>
  </task>
  <task name="Back">
    <task name="Corner"><action name="STABILIZE"/></task>
    <task name="corner b"><action name="LAND"/></task>
  </task>
  <task name="Again"><action name="REMEMBER_POINT"><argument name="point_name" value="home"/></action></task>
  <event_handling>
    <event name="e">
      <condition currentTask="Survey / Go"/>
      <condition current_task="Back/Corner"/>
      <condition parameter="CURRENT_TASK" comparison="equal" value="Survey/Corner"/>
      <condition label="home" comparison="known" value="yes"/>
      <!-- <condition currentTask="Survey/Go"/> -->
      <termination mode="JUMP_TO_TASK" task="Corner"/>
    </event>
    <event name="e"><condition currentTask="back/CORNER_B"/><termination mode="JUMP_TO_TASK" task="Again"/></event>
    <event name="f"><condition currentTask="Nowhere"/><termination mode="CONTINUE"/></event>
  </event_handling>
</mission>
"#;

    fn at(needle: &str, shift: usize) -> String {
        let i = MISSION.find(needle).unwrap_or_else(|| panic!("{needle}")) + shift;
        format!("{}$0{}", &MISSION[..i], &MISSION[i..])
    }

    use ReferenceKind::{Read, Text, Write};

    #[test]
    fn references_as_data() {
        let s = |t: &str| t.to_string();
        let cases: Vec<(String, bool, Option<Vec<Seen>>)> = vec![
            // A task from its name: the name (trimmed), then every segment naming it.
            (
                at("name=\"Survey\"", 7),
                true,
                Some(vec![
                    (s("Survey"), 2, true, Text),
                    (s("Survey"), 13, false, Read),
                    (s("Survey"), 15, false, Read),
                ]),
            ),
            (
                at("\" Go \"", 2),
                true,
                Some(vec![(s("Go"), 4, true, Text), (s("Go"), 13, false, Read)]),
            ),
            // From a segment of a path: the task that segment names.
            (
                at("Survey / Go", 10),
                false,
                Some(vec![(s("Go"), 13, false, Read)]),
            ),
            (
                at("Survey / Go", 1),
                true,
                Some(vec![
                    (s("Survey"), 2, true, Text),
                    (s("Survey"), 13, false, Read),
                    (s("Survey"), 15, false, Read),
                ]),
            ),
            // `Corner` alone is ambiguous: it names neither `Corner`.
            (
                at("current_task=\"Back/Corner", 19),
                true,
                Some(vec![
                    (s("Corner"), 7, true, Text),
                    (s("Corner"), 14, false, Read),
                ]),
            ),
            // Case folded (TML0502) still names it.
            (
                at("name=\"corner b\"", 7),
                true,
                Some(vec![
                    (s("corner b"), 8, true, Text),
                    (s("CORNER_B"), 20, false, Read),
                ]),
            ),
            (
                at("task=\"Again\"", 7),
                true,
                Some(vec![
                    (s("Again"), 10, true, Text),
                    (s("Again"), 20, false, Read),
                ]),
            ),
            // From an ambiguous reference: both candidates and what names each of them.
            (
                at("task=\"Corner\"", 7),
                true,
                Some(vec![
                    (s("Corner"), 3, true, Text),
                    (s("Corner"), 7, true, Text),
                    (s("Corner"), 14, false, Read),
                    (s("Corner"), 15, false, Read),
                ]),
            ),
            // A label: writes (declarations) and reads, the D0 `point_name` included.
            (
                at("label=\"home\"", 8),
                true,
                Some(vec![
                    (s("home"), 3, true, Write),
                    (s("home"), 4, false, Read),
                    (s("home"), 10, true, Write),
                    (s("home"), 16, false, Read),
                ]),
            ),
            (
                at("condition label=\"home", 18),
                false,
                Some(vec![
                    (s("home"), 4, false, Read),
                    (s("home"), 16, false, Read),
                ]),
            ),
            // An event: itself and the events of the same name.
            (
                at("event name=\"e\"", 12),
                true,
                Some(vec![(s("e"), 12, true, Text), (s("e"), 20, false, Text)]),
            ),
            (at("event name=\"f\"", 12), false, Some(vec![])),
            // Nothing: an unknown reference, an action, a comment, between tags, a mode.
            (at("Nowhere", 2), true, None),
            (at("MEMORIZE_POINT", 2), true, None),
            (at("<!-- <condition currentTask=\"Survey", 32), true, None),
            (at("<event_handling>", 0), true, None),
            (at("CONTINUE", 1), true, None),
        ];
        for (text, include, want) in cases {
            assert_eq!(refs_at(&text, include), want, "{text}");
        }
    }

    #[test]
    fn references_in_escaped_values_and_unfinished_text() {
        let text = "<mission name=\"m\">\n  <task name=\"A &amp; B\"><task name=\"C\"/></task>\n  <event_handling><event name=\"e\"><condition currentTask='A &amp; B/C'/>\n  <termination mode=\"JUMP_TO_TASK\" task=\"A &amp; B$0";
        let got = refs_at(text, true).unwrap();
        let texts: Vec<&str> = got.iter().map(|(t, ..)| t.as_str()).collect();
        assert_eq!(texts, ["A &amp; B", "A &amp; B", "A &amp; B"]);
        assert!(highlights("", 0, &Profile::builtin()).is_none());
        let unmarked = text.replacen("$0", "", 1);
        let at_end = highlights(&unmarked, usize::MAX, &Profile::builtin()).unwrap();
        assert_eq!(at_end.len(), 3);
    }
}
