//! Where the cursor is, in text that is being typed.
//!
//! The text is read by the compiler's tolerant scanner (`tml_compiler::syntax::tolerant`), which
//! never stops at an error; [`locate`] then says what the cursor is in, and the helpers at the
//! end read the document as the checker does: which action an argument belongs to, which
//! attribute names a memory label, the task tree.

use std::borrow::Cow;
use tml_compiler::Span;
use tml_compiler::profile::{self, ActionId, Found, LabelUse, ParamType, ParameterId, Profile};
use tml_compiler::syntax::tolerant::{Attr, Tree, skip_name};
use tml_compiler::value;

/// What the cursor is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum At {
    /// The name after `<` of `element` (a tag being typed; its parent encloses it).
    ElementName { element: usize, word: Span },
    /// The name of an end tag; `open` is the element it closes or would close.
    EndTagName { word: Span, open: Option<usize> },
    /// An attribute name of `element`'s start tag (`word` is empty after whitespace).
    AttributeName { element: usize, word: Span },
    /// The value of attribute `attr` (an index for [`Tree::attr_at`]) of `element`.
    AttributeValue { element: usize, attr: usize },
    /// Between tags, inside `parent` (none at the top level).
    Content { parent: Option<usize> },
    /// Somewhere nothing is offered: a comment, between an attribute's name and value...
    Nowhere,
}

/// The offset moved into the text and down to a character boundary.
pub(crate) fn clamp(text: &str, offset: usize) -> usize {
    let mut o = offset.min(text.len());
    while !text.is_char_boundary(o) {
        o -= 1;
    }
    o
}

/// Where `offset` (already clamped) stands in the tree.
pub(crate) fn locate(tree: &Tree, o: usize) -> At {
    let o32 = o as u32;
    let inside =
        |(s, done): &(Span, bool)| s.start < o32 && (o32 < s.end || (!done && o32 == s.end));
    let after = |spans: &[(Span, bool)]| {
        let i = spans.partition_point(|(s, _)| s.start < o32);
        i.checked_sub(1).map(|i| spans[i])
    };
    if after(tree.quiet()).is_some_and(|q| inside(&q)) {
        return At::Nowhere;
    }
    if let Some(stray) = after(tree.stray_ends()).filter(|s| inside(s)) {
        let start = stray.0.start as usize;
        let name = Span::new(start + 2, skip_name(tree.text.as_bytes(), start + 2));
        if o32 < name.start || o32 > name.end {
            return At::Nowhere;
        }
        let open = match content(tree, start) {
            At::Content { parent } => parent,
            At::ElementName { .. }
            | At::EndTagName { .. }
            | At::AttributeName { .. }
            | At::AttributeValue { .. }
            | At::Nowhere => None,
        };
        return At::EndTagName { word: name, open };
    }
    let last = tree
        .elements
        .partition_point(|e| e.start_tag.start < o32)
        .checked_sub(1);
    if let Some(e) = last {
        let element = &tree.elements[e];
        let tag = element.start_tag;
        let in_tag = if element.tag_closed {
            o32 < tag.end
        } else {
            o32 <= tag.end
        };
        if in_tag {
            return in_start_tag(tree, e, o);
        }
    }
    content(tree, o)
}

fn in_start_tag(tree: &Tree, e: usize, o: usize) -> At {
    let o32 = o as u32;
    let element = &tree.elements[e];
    if o32 <= element.name.end {
        return At::ElementName {
            element: e,
            word: element.name,
        };
    }
    let first = tree.attr_indices(e).start;
    for (k, a) in tree.attrs(e).iter().enumerate() {
        if let Some(v) = a.value
            && v.start <= o32
            && o32 <= v.end
        {
            return At::AttributeValue {
                element: e,
                attr: first + k,
            };
        }
        if a.name.start <= o32 && o32 <= a.name.end {
            return At::AttributeName {
                element: e,
                word: a.name,
            };
        }
    }
    if tree.text.as_bytes()[o - 1].is_ascii_whitespace() {
        return At::AttributeName {
            element: e,
            word: Span::new(o, o),
        };
    }
    At::Nowhere
}

/// The place of `o` between tags: the innermost element whose content holds it, or its end tag.
fn content(tree: &Tree, o: usize) -> At {
    let o32 = o as u32;
    let last = tree
        .elements
        .partition_point(|e| e.start_tag.start < o32)
        .checked_sub(1);
    let mut at = last;
    while let Some(e) = at {
        let element = &tree.elements[e];
        if element.has_content() && element.start_tag.end <= o32 {
            match element.end_tag {
                Some(end) if o32 <= end.start => return At::Content { parent: Some(e) },
                Some(end) if o32 < end.end => {
                    let name = Span::new(
                        end.start as usize + 2,
                        end.start as usize + 2 + element.name.len(),
                    );
                    if name.start <= o32 && o32 <= name.end {
                        return At::EndTagName {
                            word: name,
                            open: Some(e),
                        };
                    }
                    return At::Nowhere;
                }
                Some(_) => {}
                None if o32 <= element.span.end => return At::Content { parent: Some(e) },
                None => {}
            }
        }
        at = element.parent;
    }
    At::Content { parent: None }
}

// ---- The document as the checker reads it ---------------------------------------------------

/// The action an `<argument>` element belongs to: its parent `<action>`, or, as the checker
/// adopts them, a self-closed (or unfinished) `<action>` it follows among its siblings.
pub(crate) fn argument_action(tree: &Tree, arg: usize) -> Option<usize> {
    let parent = tree.elements[arg].parent?;
    if tree.name(parent) == "action" {
        return Some(parent);
    }
    let mut previous = None;
    for child in tree.children(parent) {
        if child == arg {
            return previous;
        }
        let element = &tree.elements[child];
        match tree.name(child) {
            "action" if element.self_closing || !element.tag_closed => previous = Some(child),
            "argument" => {}
            _ => previous = None,
        }
    }
    None
}

/// The profile's action named by an `<action>` element.
pub(crate) fn action_of(tree: &Tree, profile: &Profile, action: usize) -> Option<ActionId> {
    let name = tree.attr_value(action, "name")?;
    profile.find_action(&name).map(|f| ActionId(f.id()))
}

/// The profile's argument an `<argument>` element gives: its action, index and how it was found.
pub(crate) fn argument_of(
    tree: &Tree,
    profile: &Profile,
    arg: usize,
) -> Option<(ActionId, usize, Found)> {
    let action = action_of(tree, profile, argument_action(tree, arg)?)?;
    let name = tree.attr_value(arg, "name")?;
    let found = profile.action(action).find_argument(&name)?;
    Some((action, found.id() as usize, found))
}

/// The arguments given to an `<action>` element (its own and adopted), as profile indices.
pub(crate) fn given_arguments(
    tree: &Tree,
    profile: &Profile,
    action_el: usize,
    action: ActionId,
    except: usize,
) -> Vec<usize> {
    let def = profile.action(action);
    let element = &tree.elements[action_el];
    let mut arguments: Vec<usize> = Vec::new();
    if element.has_content() {
        arguments.extend(tree.children(action_el));
    } else if let Some(parent) = element.parent {
        arguments.extend(
            tree.children(parent)
                .skip_while(|&c| c != action_el)
                .skip(1)
                .take_while(|&c| tree.name(c) == "argument"),
        );
    }
    arguments
        .into_iter()
        .filter(|&c| c != except && tree.name(c) == "argument")
        .filter_map(|c| tree.attr_value(c, "name"))
        .filter_map(|n| def.find_argument(&n).map(|f| f.id() as usize))
        .collect()
}

/// Whether a label is written or read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LabelRole {
    Write,
    Read,
}

/// The attribute of an `<argument>` element that names a memory label (`label`, or `value` for a
/// D0 `point_name`), and whether it writes or reads it. An argument the profile does not know
/// reads its `label`.
pub(crate) fn argument_label(
    tree: &Tree,
    profile: &Profile,
    arg: usize,
) -> Option<(usize, LabelRole)> {
    let Some((action, index, found)) = argument_of(tree, profile, arg) else {
        return tree.attr_index(arg, "label").map(|i| (i, LabelRole::Read));
    };
    let def = &profile.action(action).arguments[index];
    let legacy_value = matches!(found, Found::Legacy(_, l) if def.legacy[l].value_is_label);
    let attr = match tree.attr_index(arg, if legacy_value { "value" } else { "label" }) {
        Some(attr) => attr,
        // A name written as the `value` of an argument that stores a point (TML0311): the
        // checker reads it as the label meant, and so do references and rename.
        None if def.label == LabelUse::Write => {
            let attr = tree.attr_index(arg, "value")?;
            let text = tree.value(tree.attr_at(attr));
            value::reads_as_name(&text).then_some(attr)?
        }
        None => return None,
    };
    let role = match def.label {
        LabelUse::Write => LabelRole::Write,
        LabelUse::Read | LabelUse::None => LabelRole::Read,
    };
    Some((attr, role))
}

/// Every attribute that names a memory label, in document order: (label, index of the
/// attribute, written or read). Arguments write or read as their profile says; a condition's
/// `label` reads, and so does a `parameter` the profile does not have tested with `known`, which
/// the checker reads as the label it names (TML0401).
pub(crate) fn label_uses(tree: &Tree, profile: &Profile) -> Vec<(String, usize, LabelRole)> {
    (0..tree.elements.len())
        .filter_map(|e| match tree.name(e) {
            "argument" => argument_label(tree, profile, e),
            "condition" => condition_label(tree, profile, e).map(|a| (a, LabelRole::Read)),
            _ => None,
        })
        .map(|(attr, role)| {
            let label = tree.value(tree.attr_at(attr)).trim().to_string();
            (label, attr, role)
        })
        .collect()
}

/// The attribute of a `<condition>` that reads a label, as the checker reads one.
fn condition_label(tree: &Tree, profile: &Profile, e: usize) -> Option<usize> {
    if let Some(label) = tree.attr_index(e, "label") {
        return Some(label);
    }
    let parameter = tree.attr_index(e, "parameter")?;
    let known = tree
        .attr_value(e, "comparison")
        .is_some_and(|c| profile::names_fold(&c) == "known");
    let unknown = profile
        .find_parameter(tree.value(tree.attr_at(parameter)).trim())
        .is_none();
    let alone = tree.attr(e, "currentTask").is_none() && tree.attr(e, "current_task").is_none();
    (known && unknown && alone).then_some(parameter)
}

/// Every label-writing attribute (MEMORIZE_POINT's), as (label, index of the attribute).
pub(crate) fn label_writes(tree: &Tree, profile: &Profile) -> Vec<(String, usize)> {
    label_uses(tree, profile)
        .into_iter()
        .filter(|(_, _, role)| *role == LabelRole::Write)
        .map(|(label, attr, _)| (label, attr))
        .collect()
}

/// Every attribute that is a task reference, as (element, index of the attribute).
pub(crate) fn task_references(tree: &Tree, profile: &Profile) -> Vec<(usize, usize)> {
    // Arguments are most of a mission's elements, and only a profile's JUMP_TO_TASK action has
    // one that refers to a task.
    let jumps = profile
        .actions
        .iter()
        .any(|a| a.arguments.iter().any(|arg| is_jump_target(a, arg)));
    let mut found = Vec::new();
    for e in 0..tree.elements.len() {
        match tree.name(e) {
            "condition" | "termination" => {}
            "argument" if jumps => {}
            _ => continue,
        }
        for attr in tree.attr_indices(e) {
            let name = tree.text(tree.attr_at(attr).name);
            if matches!(name, "currentTask" | "current_task" | "task" | "value")
                && role(tree, profile, e, attr) == Role::TaskReference
            {
                found.push((e, attr));
            }
        }
    }
    found
}

/// The characters of an attribute's value as [`Tree::value`] reads them, each with the span of
/// the text it comes from (a reference such as `&amp;` gives one character for several bytes).
fn decoded(tree: &Tree, attr: &Attr) -> Vec<(char, Span)> {
    let Some(v) = attr.value else {
        return Vec::new();
    };
    let raw = tree.text(v);
    let base = v.start as usize;
    let literal = || {
        raw.char_indices()
            .map(|(i, c)| (c, Span::new(base + i, base + i + c.len_utf8())))
            .collect()
    };
    // As `Tree::value`: written as it is when its references do not all parse.
    if !raw.contains('&') || quick_xml::escape::unescape(raw).is_err() {
        return literal();
    }
    let mut out = Vec::with_capacity(raw.len());
    let mut chars = raw.char_indices();
    while let Some((i, c)) = chars.next() {
        let reference = (c == '&')
            .then(|| raw[i..].find(';').map(|k| i + k + 1))
            .flatten()
            .and_then(|end| Some((end, quick_xml::escape::unescape(&raw[i..end]).ok()?)));
        match reference {
            Some((end, text)) => {
                out.extend(text.chars().map(|d| (d, Span::new(base + i, base + end))));
                while chars.clone().next().is_some_and(|(k, _)| k < end) {
                    chars.next();
                }
            }
            None => out.push((c, Span::new(base + i, base + i + c.len_utf8()))),
        }
    }
    out
}

/// The span of the characters in `chars`, white space at either end left out; None when
/// nothing else is there.
fn trimmed_span(chars: &[(char, Span)]) -> Option<Span> {
    let first = chars.iter().position(|(c, _)| !c.is_whitespace())?;
    let last = chars.iter().rposition(|(c, _)| !c.is_whitespace())?;
    Some(Span::new(
        chars[first].1.start as usize,
        chars[last].1.end as usize,
    ))
}

/// Where an attribute's value is written without the white space around it (what the checker
/// compares); None when it is empty or blank.
pub(crate) fn trimmed_value(tree: &Tree, attr: usize) -> Option<Span> {
    trimmed_span(&decoded(tree, tree.attr_at(attr)))
}

/// The segments of a task reference as the checker reads them
/// (`check::references::path_segments`: split at `/`, trimmed, empty ones left out), each with
/// where it is written.
pub(crate) fn segments(tree: &Tree, attr: usize) -> Vec<(String, Span)> {
    let chars = decoded(tree, tree.attr_at(attr));
    chars
        .split(|(c, _)| *c == '/')
        .filter_map(|piece| {
            let at = trimmed_span(piece)?;
            let name: String = piece
                .iter()
                .filter(|(_, s)| at.start <= s.start && s.end <= at.end)
                .map(|(c, _)| *c)
                .collect();
            Some((name, at))
        })
        .collect()
}

/// `value` as the text of an attribute between `quote`s: `&`, `<` and that quote escaped.
pub(crate) fn escape(value: &str, quote: u8) -> String {
    let mut out = String::with_capacity(value.len());
    for c in value.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '"' if quote == b'"' => out.push_str("&quot;"),
            '\'' if quote == b'\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A task as the checker collects it: a `<task>` under the root element or under a task.
pub(crate) struct Task<'a> {
    pub element: usize,
    pub name: Cow<'a, str>,
    pub parent: Option<u32>,
}

/// The task tree, in document order.
pub(crate) fn tasks<'a>(tree: &Tree<'a>) -> Vec<Task<'a>> {
    let mut task_of = vec![u32::MAX; tree.elements.len()];
    let mut tasks = Vec::new();
    for (e, element) in tree.elements.iter().enumerate() {
        let Some(parent) = element.parent else {
            continue;
        };
        if tree.name(e) != "task" {
            continue;
        }
        let parent_task = match task_of[parent] {
            u32::MAX if tree.elements[parent].parent.is_none() => None,
            u32::MAX => continue,
            t => Some(t),
        };
        task_of[e] = tasks.len() as u32;
        let name = match tree.attr(e, "name").map(|a| tree.value(a)) {
            Some(Cow::Borrowed(s)) => Cow::Borrowed(s.trim()),
            Some(Cow::Owned(s)) => Cow::Owned(s.trim().to_string()),
            None => Cow::Borrowed(""),
        };
        tasks.push(Task {
            element: e,
            name,
            parent: parent_task,
        });
    }
    tasks
}

/// The task tree as `check::references::resolve_path` takes it: (name, parent) per task.
pub(crate) fn pairs<'t>(tasks: &'t [Task]) -> Vec<(&'t str, Option<u32>)> {
    tasks.iter().map(|t| (&*t.name, t.parent)).collect()
}

/// The tasks a reference denotes (the checker's resolution), as indices into `tasks`.
pub(crate) fn resolve(tasks: &[Task], path: &str) -> Vec<u32> {
    tml_compiler::check::references::resolve_path(&pairs(tasks), path)
}

/// Every task's path from the root, by task (parents come first: each extends its parent's).
pub(crate) fn paths(tasks: &[Task]) -> Vec<String> {
    let mut paths: Vec<String> = Vec::with_capacity(tasks.len());
    for t in tasks {
        let path = match t.parent {
            Some(p) => format!("{}/{}", paths[p as usize], t.name),
            None => t.name.to_string(),
        };
        paths.push(path);
    }
    paths
}

/// A task's path from the root.
pub(crate) fn path(tasks: &[Task], t: u32) -> String {
    let mut names: Vec<&str> = std::iter::successors(Some(t), |&t| tasks[t as usize].parent)
        .map(|t| &*tasks[t as usize].name)
        .collect();
    names.reverse();
    names.join("/")
}

/// What an attribute value means, as the checker reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Role {
    Action,
    Skill,
    /// The `name` of an `<argument>`; the action when known.
    ArgumentName(Option<ActionId>),
    /// The `value` of an argument the profile knows.
    ArgumentValue(ActionId, usize),
    Parameter,
    /// A condition's `comparison`: on a known parameter, or on a label (`known`).
    Comparison {
        parameter: Option<ParameterId>,
        label: bool,
    },
    /// A condition's `value`.
    ConditionValue {
        parameter: Option<ParameterId>,
        label: bool,
    },
    TaskReference,
    TaskName,
    /// An `<event>`'s `name`.
    EventName,
    Label(LabelRole),
    Mode,
    Other,
}

/// The role of attribute `attr` (a tree index) of element `e`.
pub(crate) fn role(tree: &Tree, profile: &Profile, e: usize, attr: usize) -> Role {
    let attr_name = tree.text(tree.attr_at(attr).name);
    let parameter = || {
        tree.attr_value(e, "parameter")
            .and_then(|p| profile.find_parameter(&p))
            .map(|f| ParameterId(f.id()))
    };
    match (tree.name(e), attr_name) {
        ("action", "name") => Role::Action,
        ("skill" | "behavior", "name") => Role::Skill,
        ("task", "name") => Role::TaskName,
        ("event", "name") => Role::EventName,
        ("argument", _) => {
            if let Some((label, role)) = argument_label(tree, profile, e)
                && label == attr
            {
                return Role::Label(role);
            }
            let def = argument_of(tree, profile, e);
            match (attr_name, def) {
                ("name", _) => Role::ArgumentName(
                    argument_action(tree, e).and_then(|a| action_of(tree, profile, a)),
                ),
                ("value", Some((action, index, _))) => {
                    let a = profile.action(action);
                    if is_jump_target(a, &a.arguments[index]) {
                        Role::TaskReference
                    } else {
                        Role::ArgumentValue(action, index)
                    }
                }
                _ => Role::Other,
            }
        }
        ("condition", "parameter") => Role::Parameter,
        ("condition", "comparison") => Role::Comparison {
            parameter: parameter(),
            label: tree.attr(e, "label").is_some(),
        },
        ("condition", "value") => {
            let label = tree.attr(e, "label").is_some();
            let parameter = parameter();
            let is_task = parameter.is_some_and(|p| profile.parameter(p).ty == ParamType::Task);
            if is_task && !label {
                Role::TaskReference
            } else {
                Role::ConditionValue { parameter, label }
            }
        }
        ("condition", "label") => Role::Label(LabelRole::Read),
        ("condition", "currentTask" | "current_task") => Role::TaskReference,
        ("termination", "task") => Role::TaskReference,
        ("termination", "mode") | ("ending", "step") => Role::Mode,
        _ => Role::Other,
    }
}

/// A profile action JUMP_TO_TASK's `task` argument: its value is a task reference. (The
/// built-in profile has no such action: JUMP_TO_TASK is a termination mode there.)
fn is_jump_target(action: &profile::Action, argument: &profile::Argument) -> bool {
    argument.name == "task" && profile::names_fold(&action.name) == "jump to task"
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The text with `$0` taken out, and where it stood.
    pub(crate) fn cursor(marked: &str) -> (String, usize) {
        let at = marked.find("$0").expect("a $0 marker");
        (marked.replacen("$0", "", 1), at)
    }

    fn at(marked: &str) -> (String, At) {
        let (text, o) = cursor(marked);
        let tree = Tree::new(&text);
        let at = locate(&tree, o);
        (text, at)
    }

    fn word(text: &str, s: Span) -> &str {
        &text[s.range()]
    }

    #[test]
    fn element_names() {
        for (marked, name, parent) in [
            ("<mission name=\"m\">\n  <ta$0", "ta", Some("mission")),
            (
                "<mission name=\"m\">\n  <$0\n</mission>",
                "",
                Some("mission"),
            ),
            (
                "<mission name=\"m\"><task name=\"a\"><$0</task></mission>",
                "",
                Some("task"),
            ),
            ("<$0", "", None),
            ("<<$0", "", None),
            (
                "<mission><task><act$0ion name=\"x\"/></task>",
                "action",
                Some("task"),
            ),
        ] {
            let (text, at) = at(marked);
            let tree = Tree::new(&text);
            let At::ElementName { element, word: w } = at else {
                panic!("{marked}: {at:?}");
            };
            assert_eq!(word(&text, w), name, "{marked}");
            let p = tree.elements[element].parent.map(|p| tree.name(p));
            assert_eq!(p, parent, "{marked}");
        }
    }

    #[test]
    fn attribute_names() {
        for (marked, element, typed) in [
            ("<mission name=\"m\"><task $0", "task", ""),
            ("<mission name=\"m\"><task na$0", "task", "na"),
            ("<condition parameter=\"x\" $0/>", "condition", ""),
            (
                "<condition parameter=\"x\"\n    comp$0arison=\"equal\"/>",
                "condition",
                "comparison",
            ),
        ] {
            let (text, at) = at(marked);
            let tree = Tree::new(&text);
            let At::AttributeName {
                element: e,
                word: w,
            } = at
            else {
                panic!("{marked}: {at:?}");
            };
            assert_eq!(tree.name(e), element, "{marked}");
            assert_eq!(word(&text, w), typed, "{marked}");
        }
    }

    #[test]
    fn attribute_values_closed_or_not() {
        for (marked, attr, value, others) in [
            ("<action name=\"GO$0\"/>", "name", "GO", 1),
            ("<action name=\"$0\"/>", "name", "", 1),
            ("<action name=\"GO$0", "name", "GO", 1),
            (
                "<action name=\"GO$0\n  <argument name=\"x\"/>",
                "name",
                "GO",
                1,
            ),
            ("<action name='GO$0_TO' >", "name", "GO_TO", 1),
            ("<argument name=\"direction\" value=\"$0", "value", "", 2),
            (
                "<argument value=\"$0\" name=\"direction\"/>",
                "value",
                "",
                2,
            ),
            (
                "<argument name=\"é😀\" value=\"fr$0 <next/>",
                "value",
                "fr ",
                2,
            ),
        ] {
            let (text, at) = at(marked);
            let tree = Tree::new(&text);
            let At::AttributeValue { element, attr: a } = at else {
                panic!("{marked}: {at:?}");
            };
            let a = tree.attr_at(a);
            assert_eq!(tree.text(a.name), attr, "{marked}");
            assert_eq!(word(&text, a.value.unwrap()), value, "{marked}");
            assert_eq!(tree.attrs(element).len(), others, "{marked}");
        }
    }

    #[test]
    fn content_end_tags_and_quiet_places() {
        let (text, at1) = at("<mission name=\"m\">\n  <task name=\"a\">$0</task>\n</mission>");
        let tree = Tree::new(&text);
        let At::Content { parent: Some(p) } = at1 else {
            panic!("{at1:?}");
        };
        assert_eq!(tree.name(p), "task");
        let (_, at2) = at("<mission name=\"m\">\n  <task name=\"a\"></task>$0\n</mission>");
        assert!(matches!(at2, At::Content { parent: Some(0) }), "{at2:?}");
        let (text, at3) = at("<mission name=\"m\">\n  <task name=\"a\">\n  </ta$0");
        let tree = Tree::new(&text);
        let At::EndTagName {
            word: w,
            open: Some(o),
        } = at3
        else {
            panic!("{at3:?}");
        };
        assert_eq!((word(&text, w), tree.name(o)), ("ta", "task"));
        let (_, at10) = at("<mission><task><$0/task></mission>");
        assert_eq!(at10, At::Nowhere);
        let (_, at4) = at("<mission><task></ta$0sk></mission>");
        assert!(
            matches!(at4, At::EndTagName { open: Some(1), .. }),
            "{at4:?}"
        );
        let (_, at5) = at("<mission><!-- <task name=\"$0\" --></mission>");
        assert_eq!(at5, At::Nowhere);
        let (_, at6) = at("<mission name$0=\"x\">");
        assert!(matches!(at6, At::AttributeName { .. }));
        let (_, at7) = at("<mission name=$0\"x\">");
        assert_eq!(at7, At::Nowhere);
        let (_, at8) = at("<mission name=\"x\"$0>");
        assert_eq!(at8, At::Nowhere);
        let (_, at9) = at("$0<mission/>");
        assert_eq!(at9, At::Content { parent: None });
    }

    #[test]
    fn tasks_are_read_from_a_tree_left_open() {
        let text = "<mission name=\"m\">\n  <task name=\"a\">\n    <action name=\"X\">\n  </task>\n  <task name=\"b\"/>\n";
        let tree = Tree::new(text);
        let ts = tasks(&tree);
        assert_eq!(ts.iter().map(|t| &*t.name).collect::<Vec<_>>(), ["a", "b"]);
    }
}
