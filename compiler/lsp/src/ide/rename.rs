//! Rename: a task (its name and every segment of a reference that names it, so `Leg/Go` becomes
//! `Leg/Stop` when `Go` is renamed and `Flight/Go` when `Leg` is), a memory label (every write and
//! read), an event (its name alone: nothing refers to an event).
//!
//! A rename never changes what a reference means. Every reference the new or the old name could
//! touch is resolved again with the names as they would be (`check::references::resolve_path`),
//! and the rename is refused, naming the reference and its line, when one would denote another
//! task, several, or none, or when one that denotes nothing now would denote a task. A label is
//! not renamed to a label the mission already has (the two would merge). Names are written
//! escaped for their attribute (`&amp;`, `&lt;`, the quote), and only the name is replaced: the
//! white space around it and the rest of a path stay as they were.

use super::context;
use super::references::{self, Found, Target};
use tml_compiler::Span;
use tml_compiler::check::references::resolve_path;
use tml_compiler::diagnostic::Edit;
use tml_compiler::profile::{Profile, names_fold};
use tml_compiler::syntax::tolerant::Tree;

/// What a rename at `offset` would change, and the name written there (to offer as the new
/// name's start); or why nothing can be renamed there.
pub fn prepare_rename(
    text: &str,
    offset: usize,
    profile: &Profile,
) -> Result<(Span, String), String> {
    let tree = Tree::new(text);
    let tasks = context::tasks(&tree);
    let found = renameable(&tree, &tasks, profile, context::clamp(text, offset))?;
    Ok((found.span, found.name))
}

/// The edits that rename what is at `offset` to `new_name` (trimmed), in text order; none when
/// the name does not change. Refused, with the reason, when the name cannot be a name or the
/// rename would change the meaning of the mission.
pub fn rename(
    text: &str,
    offset: usize,
    profile: &Profile,
    new_name: &str,
) -> Result<Vec<Edit>, String> {
    let tree = Tree::new(text);
    let tasks = context::tasks(&tree);
    let found = renameable(&tree, &tasks, profile, context::clamp(text, offset))?;
    let new = new_name.trim();
    let mut edits = match &found.target {
        Target::Tasks { tasks: named, .. } => {
            valid(new, "task")?;
            if new.contains('/') {
                return Err(
                    "a task's name cannot hold `/`: task references are paths of names \
                     separated by `/`"
                        .to_string(),
                );
            }
            let &t = named.first().ok_or("no task to rename")?;
            if new == tasks[t as usize].name {
                return Ok(Vec::new());
            }
            rename_task(&tree, &tasks, profile, t, new)?
        }
        Target::Label(label) => {
            valid(new, "memory label")?;
            if new == label {
                return Ok(Vec::new());
            }
            rename_label(&tree, profile, label, new)?
        }
        Target::Event(_) => {
            valid(new, "event")?;
            if new == found.name {
                return Ok(Vec::new());
            }
            vec![edit(&tree, found.attr, found.span, new)]
        }
    };
    edits.sort_by_key(|e| (e.span.start, e.span.end));
    Ok(edits)
}

/// What [`references::find`] finds, when it is one thing.
fn renameable(
    tree: &Tree,
    tasks: &[context::Task],
    profile: &Profile,
    o: usize,
) -> Result<Found, String> {
    let found = references::find(tree, tasks, profile, o)?;
    if let Target::Tasks {
        tasks: named,
        ambiguous: true,
    } = &found.target
    {
        let paths: Vec<String> = named
            .iter()
            .map(|&t| format!("`{}`", context::path(tasks, t)))
            .collect();
        return Err(format!(
            "this reference matches {} tasks ({}): rename from the task's own name, or write \
             more of the path first",
            named.len().max(2),
            paths.join(", ")
        ));
    }
    Ok(found)
}

fn valid(new: &str, what: &str) -> Result<(), String> {
    if new.is_empty() {
        return Err(format!("a {what}'s name cannot be empty"));
    }
    if new.chars().any(char::is_control) {
        return Err(format!(
            "a {what}'s name is one line of text, without tabs or control characters"
        ));
    }
    Ok(())
}

/// `new` in place of `span`, a piece of attribute `attr`'s value.
fn edit(tree: &Tree, attr: usize, span: Span, new: &str) -> Edit {
    Edit::new(span, context::escape(new, tree.attr_at(attr).quote))
}

fn line_of(text: &str, offset: u32) -> usize {
    tml_compiler::LineIndex::new(text)
        .line_col(offset as usize)
        .0
}

fn rename_task(
    tree: &Tree,
    tasks: &[context::Task],
    profile: &Profile,
    t: u32,
    new: &str,
) -> Result<Vec<Edit>, String> {
    let old = &*tasks[t as usize].name;
    let element = tasks[t as usize].element;
    let name_attr = tree
        .attr_index(element, "name")
        .ok_or("this task has no name")?;
    let name_span = context::trimmed_value(tree, name_attr).ok_or("this task has no name")?;
    let references = context::task_references(tree, profile);
    let rewritten = references::naming_segments(tree, tasks, &references, &[t]);
    let is_rewritten: std::collections::HashSet<(usize, u32)> = rewritten
        .iter()
        .map(|(attr, span)| (*attr, span.start))
        .collect();
    let before = context::pairs(tasks);
    let mut after = before.clone();
    after[t as usize].0 = new;
    let describe = |pairs: &[(&str, Option<u32>)], found: &[u32]| match found {
        [] => "no task".to_string(),
        [one] => format!("`{}`", path(pairs, *one)),
        many => format!("{} tasks", many.len()),
    };
    // Only a reference with a segment like the old or the new name can change: resolution
    // compares a task's name with segments only.
    let (old_key, new_key) = (names_fold(old), names_fold(new));
    for &(_, attr) in &references {
        let segments = context::segments(tree, attr);
        let touched = segments.iter().any(|(s, _)| {
            let key = names_fold(s);
            key == old_key || key == new_key
        });
        if !touched {
            continue;
        }
        let written = tree.value(tree.attr_at(attr));
        let as_renamed: Vec<&str> = segments
            .iter()
            .map(|(s, span)| {
                if is_rewritten.contains(&(attr, span.start)) {
                    new
                } else {
                    s.as_str()
                }
            })
            .collect();
        let mut was = resolve_path(&before, &written);
        let mut will = resolve_path(&after, &as_renamed.join("/"));
        was.sort_unstable();
        will.sort_unstable();
        if was != will {
            let line = tree
                .attr_at(attr)
                .value
                .map_or(0, |v| line_of(tree.text, v.start));
            return Err(format!(
                "renaming `{old}` to `{new}` would change the reference `{}` on line {line}: it \
                 would denote {} instead of {}",
                written.trim(),
                describe(&after, &will),
                describe(&before, &was),
            ));
        }
    }
    let mut edits = vec![edit(tree, name_attr, name_span, new)];
    edits.extend(
        rewritten
            .into_iter()
            .map(|(attr, span)| edit(tree, attr, span, new)),
    );
    Ok(edits)
}

/// A task's path from the root in a (name, parent) tree.
fn path(pairs: &[(&str, Option<u32>)], t: u32) -> String {
    let mut names: Vec<&str> = std::iter::successors(Some(t), |&t| pairs[t as usize].1)
        .map(|t| pairs[t as usize].0)
        .collect();
    names.reverse();
    names.join("/")
}

fn rename_label(
    tree: &Tree,
    profile: &Profile,
    label: &str,
    new: &str,
) -> Result<Vec<Edit>, String> {
    let uses = context::label_uses(tree, profile);
    if let Some((_, attr, _)) = uses.iter().find(|(l, _, _)| l == new) {
        let line = tree
            .attr_at(*attr)
            .value
            .map_or(0, |v| line_of(tree.text, v.start));
        return Err(format!(
            "`{new}` is already a memory label (line {line}): renaming `{label}` to it would \
             merge the two"
        ));
    }
    Ok(uses
        .into_iter()
        .filter(|(l, _, _)| l == label)
        .filter_map(|(_, attr, _)| {
            let span = context::trimmed_value(tree, attr)?;
            Some(edit(tree, attr, span, new))
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ide::references::tests::MISSION;
    use tml_compiler::compile::{self, Feasibility, Options};
    use tml_compiler::limits::InputLimits;

    fn apply(text: &str, edits: &[Edit]) -> String {
        let mut out = text.to_string();
        for e in edits.iter().rev() {
            out.replace_range(e.span.range(), &e.replacement);
        }
        out
    }

    fn at(text: &str, needle: &str, shift: usize) -> usize {
        text.find(needle).unwrap_or_else(|| panic!("{needle}")) + shift
    }

    fn renamed(text: &str, needle: &str, shift: usize, new: &str) -> Result<String, String> {
        let edits = rename(text, at(text, needle, shift), &Profile::builtin(), new)?;
        Ok(apply(text, &edits))
    }

    /// (code, line) of every diagnostic the compiler gives.
    fn findings(text: &str) -> Vec<(String, usize)> {
        let compiled = compile::compile_source_in(
            text,
            &Profile::builtin(),
            &InputLimits::default(),
            Options { optimize: false },
            Feasibility::WithoutWorld,
        );
        compiled
            .diagnostics
            .iter()
            .map(|d| (d.code.to_string(), line_of(text, d.primary.span.start)))
            .collect()
    }

    #[test]
    fn renames_as_data() {
        // (where, the new name, what the text then holds)
        let cases: Vec<(&str, usize, &str, &[&str])> = vec![
            // A task from its name; the segments that name it follow, the rest of each path
            // and its spacing stay.
            (
                "name=\"Survey\"",
                7,
                "Area 1",
                &[
                    "<task name=\"Area 1\">",
                    "currentTask=\"Area 1 / Go\"",
                    "value=\"Area 1/Corner\"",
                ],
            ),
            // From a segment of a path; the white space around the name stays.
            (
                "Survey / Go",
                10,
                "Go on",
                &["<task name=\" Go on \">", "currentTask=\"Survey / Go on\""],
            ),
            // A reference written with another case is written with the new name.
            ("name=\"corner b\"", 7, "Corner B", &["back/Corner B"]),
            // Escaped for the attribute's quotes.
            (
                "task=\"Again\"",
                7,
                "Say \"again\" & <again>",
                &[
                    "<task name=\"Say &quot;again&quot; &amp; &lt;again>\">",
                    "task=\"Say &quot;again&quot; &amp; &lt;again>\"",
                ],
            ),
            // A label: every write and read, the D0 `point_name` included.
            (
                "label=\"home\"",
                8,
                "base",
                &[
                    "label=\"base\"/></action></task>\n    <task name=\" Go \">",
                    "value=\"base\"",
                    "<condition label=\"base\"",
                ],
            ),
            // An event: its name alone.
            ("event name=\"e\"", 12, "Seen", &["<event name=\"Seen\">"]),
        ];
        for (needle, shift, new, want) in cases {
            let got =
                renamed(MISSION, needle, shift, new).unwrap_or_else(|e| panic!("{needle}: {e}"));
            for present in want {
                assert!(
                    got.contains(present),
                    "{needle} -> {new}: no {present:?} in\n{got}"
                );
            }
            assert_eq!(
                findings(&got),
                findings(MISSION),
                "{needle} -> {new}:\n{got}"
            );
        }
        let label = renamed(MISSION, "label=\"home\"", 8, "base").unwrap();
        assert!(!label.contains("\"home\""), "{label}");
        let event = renamed(MISSION, "event name=\"e\"", 12, "Seen").unwrap();
        assert_eq!(event.matches("<event name=\"e\">").count(), 1, "{event}");
        // The same name: nothing to change.
        let same = rename(
            MISSION,
            at(MISSION, "name=\"Back\"", 7),
            &Profile::builtin(),
            " Back ",
        );
        assert_eq!(same, Ok(vec![]));
    }

    #[test]
    fn refusals_name_their_reason() {
        let cases: &[(&str, usize, &str, &str)] = &[
            ("name=\"Back\"", 7, "  ", "cannot be empty"),
            ("name=\"Back\"", 7, "Back/Front", "cannot hold `/`"),
            (
                "name=\"Back\"",
                7,
                "Back\tFront",
                "without tabs or control characters",
            ),
            // Two children of Survey would be called Corner.
            (
                "\" Go \"",
                2,
                "Corner",
                "would change the reference `Survey / Go` on line 13: it would denote 2 tasks instead of `Survey/Go`",
            ),
            // A reference that matches nothing would denote the renamed task.
            (
                "name=\"Again\"",
                7,
                "Nowhere",
                "the reference `Nowhere` on line 21: it would denote `Nowhere` instead of no task",
            ),
            (
                "name=\"corner b\"",
                7,
                "Corner",
                "`Back/Corner` on line 14: it would denote 2 tasks instead of `Back/Corner`",
            ),
            // An ambiguous reference changes too when one of its candidates is renamed away.
            (
                "name=\"Corner\"><action name=\"STABILIZE",
                7,
                "Edge",
                "the reference `Corner` on line 18: it would denote `Survey/Corner` instead of 2 tasks",
            ),
            // From an ambiguous reference itself.
            (
                "task=\"Corner\"",
                7,
                "Edge",
                "this reference matches 2 tasks (`Survey/Corner`, `Back/Corner`)",
            ),
            ("Nowhere", 2, "Somewhere", "no task matches `Nowhere`"),
            ("MEMORIZE_POINT", 2, "X", "nothing to rename here"),
            (
                "<!-- <condition currentTask=\"Survey",
                32,
                "X",
                "nothing to rename here",
            ),
            ("CONTINUE", 1, "X", "nothing to rename here"),
        ];
        for (needle, shift, new, why) in cases {
            let got = renamed(MISSION, needle, *shift, new);
            match got {
                Err(e) => assert!(e.contains(why), "{needle} -> {new}: {e}"),
                Ok(text) => panic!("{needle} -> {new}: renamed\n{text}"),
            }
        }
        let text = MISSION.replace(
            "<condition label=\"home\"",
            "<condition label=\"away\" comparison=\"known\" value=\"no\"/><condition label=\"home\"",
        );
        let e = renamed(&text, "label=\"home\"", 8, "away").unwrap_err();
        assert!(
            e.contains("`away` is already a memory label (line 16)"),
            "{e}"
        );
    }

    #[test]
    fn prepare_gives_the_name_under_the_cursor() {
        let profile = Profile::builtin();
        let cases: &[(&str, usize, &str, &str)] = &[
            ("name=\"Survey\"", 7, "Survey", "Survey"),
            ("Survey / Go", 10, "Go", "Go"),
            ("Survey / Go", 0, "Survey", "Survey"),
            ("\" Go \"", 1, "Go", "Go"),
            ("label=\"home\"", 7, "home", "home"),
            ("point_name\" value=\"home", 21, "home", "home"),
        ];
        for (needle, shift, written, placeholder) in cases {
            let (span, name) = prepare_rename(MISSION, at(MISSION, needle, *shift), &profile)
                .unwrap_or_else(|e| panic!("{needle}: {e}"));
            assert_eq!(
                (&MISSION[span.range()], name.as_str()),
                (*written, *placeholder),
                "{needle}"
            );
        }
        let text = "<mission><task name=\"A &amp; B\"/><event_handling><event name=\"e\"><termination mode=\"JUMP_TO_TASK\" task=\"A &amp; B\"/></event></event_handling></mission>";
        let (span, name) = prepare_rename(text, at(text, "task=\"A", 7), &profile).unwrap();
        assert_eq!((&text[span.range()], name.as_str()), ("A &amp; B", "A & B"));
        assert!(prepare_rename(text, at(text, "JUMP", 1), &profile).is_err());
        assert!(prepare_rename("", 0, &profile).is_err());
        assert!(prepare_rename(text, usize::MAX, &profile).is_err());
    }

    /// On every shipped mission (broken ones too): every task and every label renamed to a
    /// fresh name checks with the same findings (but TML0502 on a rewritten reference), and
    /// each reference denotes the same task.
    #[test]
    fn renaming_anything_in_the_shipped_missions_keeps_their_findings() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../missions");
        let profile = Profile::builtin();
        let (mut files, mut renames) = (0, 0);
        let mut dirs = vec![root];
        let mut paths = Vec::new();
        while let Some(dir) = dirs.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    dirs.push(path);
                } else if path.extension().is_some_and(|e| e == "xml") {
                    paths.push(path);
                }
            }
        }
        paths.sort();
        for path in paths {
            let Ok(text) = std::fs::read_to_string(&path) else {
                continue;
            };
            let before = findings(&text);
            let tree = Tree::new(&text);
            let mut places: Vec<usize> = context::tasks(&tree)
                .iter()
                .filter_map(|t| tree.attr(t.element, "name")?.value)
                .map(|v| v.start as usize)
                .collect();
            places.extend(
                context::label_uses(&tree, &profile)
                    .iter()
                    .filter_map(|(_, a, _)| tree.attr_at(*a).value)
                    .map(|v| v.start as usize),
            );
            for at in places {
                let Ok(edits) = rename(&text, at, &profile, "Renamed é 1") else {
                    continue;
                };
                let after = apply(&text, &edits);
                // A reference that differed from the name in case (TML0502) is written with the
                // new name exactly: its warning goes, and nothing else changes.
                let edited: Vec<usize> =
                    edits.iter().map(|e| line_of(&text, e.span.start)).collect();
                let expected: Vec<(String, usize)> = before
                    .iter()
                    .filter(|(code, line)| code != "TML0502" || !edited.contains(line))
                    .cloned()
                    .collect();
                assert_eq!(
                    findings(&after),
                    expected,
                    "{} at {at}:\n{after}",
                    path.display()
                );
                let (old, new) = (Tree::new(&text), Tree::new(&after));
                let (old_tasks, new_tasks) = (context::tasks(&old), context::tasks(&new));
                let targets = |tree: &Tree, tasks: &[context::Task]| -> Vec<Vec<usize>> {
                    context::task_references(tree, &profile)
                        .iter()
                        .map(|(_, a)| {
                            context::resolve(tasks, &tree.value(tree.attr_at(*a)))
                                .iter()
                                .map(|&t| tasks[t as usize].element)
                                .collect()
                        })
                        .collect()
                };
                assert_eq!(
                    targets(&old, &old_tasks),
                    targets(&new, &new_tasks),
                    "{}",
                    path.display()
                );
                renames += 1;
            }
            files += 1;
        }
        println!("{files} missions, {renames} renames with the same findings");
        assert!(
            files >= 50 && renames >= 200,
            "{files} files, {renames} renames"
        );
    }
}
