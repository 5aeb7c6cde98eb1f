//! The mission element and the task tree: structure, skills, `repeat`, element order.

use super::{Adopted, Checker, Site};
use crate::codes;
use crate::diagnostic::{Applicability, Diagnostic, Edit};
use crate::fix::indent::{self, Child, Place};
use crate::mission::{Body, Mission, Repeat, SkillUse, Task, TaskId};
use crate::profile::{Found, SkillId};
use crate::span::Span;
use crate::syntax::ElementId;
use crate::value;

pub(super) struct MissionHead {
    name: String,
    name_span: Span,
    skills: Vec<SkillUse>,
    roots: Vec<TaskId>,
}

/// Where each child element kind belongs in a task's canonical order.
fn rank(name: &str) -> u8 {
    match name {
        "skill" | "behavior" => 0,
        "repeat" => 1,
        "condition" => 2,
        _ => 3,
    }
}

impl<'a> Checker<'_, 'a> {
    pub(super) fn mission(&mut self, root: ElementId) -> MissionHead {
        self.check_attributes(root);
        let name_attr = self.attr(root, "name");
        let (name, name_span) = name_attr
            .map(|a| (a.value.trim().to_string(), a.value_span))
            .unwrap_or_default();
        let children = self.children(root);
        let mut roots = Vec::new();
        for &child in &children {
            if self.name(child) == "task" {
                roots.push(self.collect(child, None));
            }
        }
        let mut skills = Vec::new();
        let mut event_handling: Option<ElementId> = None;
        let mut seen_task: Option<ElementId> = None;
        for &child in &children {
            match self.name(child) {
                "skill" | "behavior" => {
                    if let Some(task) = seen_task {
                        self.out_of_order(child, task);
                    }
                    if let Some(skill) = self.skill(child) {
                        skills.push(skill);
                    }
                }
                "task" => {
                    seen_task.get_or_insert(child);
                    let id = TaskId(self.task_of_element[child.0 as usize]);
                    self.task(child, id);
                }
                "event_handling" => {
                    if let Some(first) = event_handling {
                        self.duplicate(child, first);
                    } else {
                        event_handling = Some(child);
                        self.event_handling(child);
                    }
                }
                _ => {}
            }
        }
        if roots.is_empty() {
            self.report(
                Diagnostic::new(
                    codes::NO_TASKS,
                    "the mission has no task",
                    self.doc.element(root).name_span,
                )
                .with_help("add at least one <task name=\"...\"> with an <action>"),
            );
        }
        MissionHead {
            name,
            name_span,
            skills,
            roots,
        }
    }

    pub(super) fn finish(&mut self, head: MissionHead) -> Mission {
        Mission {
            name: head.name,
            name_span: head.name_span,
            skills: head.skills,
            tasks: std::mem::take(&mut self.tasks),
            roots: head.roots,
            events: std::mem::take(&mut self.events),
            labels: std::mem::take(&mut self.labels),
        }
    }

    /// First pass: the task tree's shape and names, so references can resolve anywhere.
    fn collect(&mut self, el: ElementId, parent: Option<TaskId>) -> TaskId {
        let id = TaskId(self.tasks.len() as u32);
        let element = self.doc.element(el);
        let (name, name_span) = match self.attr(el, "name") {
            Some(a) => (a.value.trim(), a.value_span),
            None => ("", element.name_span),
        };
        self.tasks.push(Task {
            name: name.to_string(),
            name_span,
            span: element.span,
            parent,
            skills: Vec::new(),
            repeat: None,
            conditions: Vec::new(),
            body: Body::Tasks(Vec::new()),
        });
        self.task_of_element[el.0 as usize] = id.0;
        let doc = self.doc;
        let mut children = Vec::new();
        for child in doc.children(el) {
            if doc.element(child).name == "task" {
                children.push(self.collect(child, Some(id)));
            }
        }
        self.tasks[id.0 as usize].body = Body::Tasks(children);
        id
    }

    fn task(&mut self, el: ElementId, id: TaskId) {
        self.check_attributes(el);
        let children = self.children(el);
        let mut highest: Option<ElementId> = None;
        let mut repeat_el: Option<ElementId> = None;
        let mut action: Option<(ElementId, Adopted)> = None;
        let mut first_subtask: Option<ElementId> = None;
        let mut skills = Vec::new();
        let mut conditions = Vec::new();
        let groups = self.group_arguments(&children);
        for (child, adopted) in groups {
            let name = self.name(child);
            if let Some(high) = highest
                && rank(name) < rank(self.name(high))
            {
                self.out_of_order(child, high);
            }
            if highest.is_none_or(|h| rank(name) > rank(self.name(h))) {
                highest = Some(child);
            }
            match name {
                "skill" | "behavior" => skills.extend(self.skill(child)),
                "repeat" => {
                    if let Some(first) = repeat_el {
                        self.duplicate(child, first);
                    } else {
                        repeat_el = Some(child);
                        self.tasks[id.0 as usize].repeat = self.repeat(child);
                    }
                }
                "condition" => conditions.extend(self.condition(child, Site::Task(id))),
                "action" => {
                    if let Some((first, _)) = &action {
                        let first = *first;
                        self.report(
                            Diagnostic::new(
                                codes::SEVERAL_ACTIONS,
                                "a task has more than one action",
                                self.doc.element(child).name_span,
                            )
                            .with_label(self.doc.element(first).name_span, "the task's action")
                            .with_help(
                                "a task performs one action: put each action in a task of its own",
                            ),
                        );
                    } else {
                        action = Some((child, adopted));
                    }
                }
                "task" => {
                    first_subtask.get_or_insert(child);
                    let child_id = TaskId(self.task_of_element[child.0 as usize]);
                    self.task(child, child_id);
                }
                _ => {}
            }
        }
        let task_name_span = self.doc.element(el).name_span;
        // An unknown or misplaced child (a misspelt `<action>`) was reported already.
        let dropped = self.doc.children(el).count() > children.len();
        match (&action, first_subtask) {
            (Some((action_el, _)), Some(subtask)) => {
                let action_span = self.doc.element(*action_el).name_span;
                self.report(
                    Diagnostic::new(
                        codes::ACTION_AND_SUBTASKS,
                        "a task has both an action and subtasks",
                        task_name_span,
                    )
                    .with_label(action_span, "its action")
                    .with_label(self.doc.element(subtask).name_span, "its first subtask")
                    .with_help("move the action into a subtask of its own"),
                );
            }
            (None, None) if !dropped => self.report(
                Diagnostic::new(
                    codes::EMPTY_TASK,
                    "a task has neither an action nor subtasks",
                    self.tasks[id.0 as usize].name_span,
                )
                .with_help("give it an <action name=\"...\"/> or subtasks, or remove it"),
            ),
            _ => {}
        }
        let body_action =
            action.and_then(|(el, adopted)| self.action(el, &adopted, Site::Task(id)));
        let task = &mut self.tasks[id.0 as usize];
        task.skills = skills;
        task.conditions = conditions;
        if first_subtask.is_none()
            && let Some(action) = body_action
        {
            task.body = Body::Action(action);
        }
    }

    /// Pairs each `<action>` with the `<argument>`s that stand right after it when it is
    /// self-closed (the paper's Appendix A slip); reports arguments that belong to no action.
    pub(super) fn group_arguments(
        &mut self,
        children: &[ElementId],
    ) -> smallvec::SmallVec<[(ElementId, Adopted); 16]> {
        let mut out: smallvec::SmallVec<[(ElementId, Adopted); 16]> = smallvec::SmallVec::new();
        for &child in children {
            if self.name(child) != "argument" {
                out.push((child, Adopted::new()));
                continue;
            }
            match out.last_mut() {
                Some((prev, adopted))
                    if self.doc.element(*prev).name == "action"
                        && self.doc.element(*prev).self_closing =>
                {
                    adopted.push(child);
                }
                _ => {
                    let mut d = Diagnostic::new(
                        codes::STRAY_ARGUMENT,
                        "an <argument> outside any action",
                        self.doc.element(child).name_span,
                    );
                    if let Some((message, edits, applicability)) =
                        self.stray_argument_fix(child, children)
                    {
                        d = d.with_suggestion(message, edits, applicability);
                    } else {
                        d = d.with_help("move it inside the <action> it belongs to");
                    }
                    self.report(d);
                }
            }
        }
        for (action, adopted) in &out {
            if !adopted.is_empty() {
                self.adopted_arguments(*action, adopted);
            }
        }
        out
    }

    /// With one action beside it: move the stray argument into that action, or remove it when
    /// the action already has an argument of that name (surely, if with the same value).
    fn stray_argument_fix(
        &self,
        argument: ElementId,
        siblings: &[ElementId],
    ) -> Option<(String, Vec<Edit>, Applicability)> {
        let doc = self.doc;
        let mut actions = siblings.iter().filter(|&&c| self.name(c) == "action");
        let (&action, None) = (actions.next()?, actions.next()) else {
            return None;
        };
        let name = doc.attribute(argument, "name")?.value.trim().to_string();
        let value = |el: ElementId| doc.attribute(el, "value").map(|a| a.value.to_string());
        let removal = Edit::new(whole_lines(doc.source, doc.element(argument).span), "");
        let twin = doc.children(action).find(|&c| {
            doc.element(c).name == "argument"
                && doc
                    .attribute(c, "name")
                    .is_some_and(|a| a.value.trim() == name)
        });
        if let Some(twin) = twin {
            let same = value(twin) == value(argument);
            let applicability = if same {
                Applicability::MachineApplicable
            } else {
                Applicability::MaybeIncorrect
            };
            let message = format!("remove it: the action already has its `{name}`");
            return Some((message, vec![removal], applicability));
        }
        let text = doc.text(doc.element(argument).span);
        let insertion =
            indent::insert_children(doc, self.layout(), action, Place::Last, &[Child::new(text)]);
        let mut edits = vec![removal, insertion];
        edits.sort_by_key(|e| e.span.start);
        let message = "move the argument inside the action".to_string();
        Some((message, edits, Applicability::MachineApplicable))
    }

    /// TML0113, with the fix that opens the action, indents the arguments one level deeper where
    /// each begins its line, and closes the action after them.
    fn adopted_arguments(&mut self, action: ElementId, adopted: &[ElementId]) {
        let (first, last) = (adopted[0], adopted[adopted.len() - 1]);
        let tag = self.doc.element(action).start_tag;
        let close = Span::new(tag.end as usize - 2, tag.end as usize);
        let after = self.doc.element(last).span.end as usize;
        let layout = self.layout();
        let own_lines = layout.begins_line(tag.start as usize)
            && adopted
                .iter()
                .all(|&a| layout.begins_line(self.doc.element(a).span.start as usize));
        let mut edits = vec![Edit::new(close, ">")];
        let closing = if own_lines {
            edits.extend(
                layout
                    .lines_after(tag.end as usize, after)
                    .map(|line| Edit::insert(line, layout.unit())),
            );
            format!(
                "{}{}</action>",
                layout.eol(),
                layout.indent_of(tag.start as usize)
            )
        } else {
            "</action>".to_string()
        };
        edits.push(Edit::insert(after, closing));
        let what = if adopted.len() == 1 {
            "an <argument> stands"
        } else {
            "<argument>s stand"
        };
        self.report(
            Diagnostic::new(
                codes::ARGUMENT_AFTER_ACTION,
                format!("{what} after a self-closed <action/>"),
                self.doc.element(first).start_tag,
            )
            .with_primary_message("outside the action")
            .with_label(close, "the action is closed here, before its argument")
            .with_note("the argument is taken as this action's, as the author surely meant")
            .with_suggestion(
                "move the argument inside the action",
                edits,
                Applicability::MachineApplicable,
            ),
        );
    }

    pub(super) fn skill(&mut self, el: ElementId) -> Option<SkillUse> {
        self.check_attributes(el);
        let attr = self.attr(el, "name")?;
        let legacy_element = self.name(el) == "behavior";
        let span = attr.value_span;
        let written = attr.value.trim();
        let found = self.profile.find_skill(written);
        let id = match found {
            None => {
                let mut d = Diagnostic::new(
                    codes::UNKNOWN_SKILL,
                    format!("the vehicle profile has no skill `{written}`"),
                    span,
                );
                if let Some(better) = self.profile.skill_names.closest(written) {
                    d = d.with_replacement(
                        format!("did you mean `{better}`?"),
                        span,
                        better,
                        Applicability::MaybeIncorrect,
                    );
                }
                self.report(d.with_note(format!(
                        "the profile `{}` has: {}",
                        self.profile.name,
                        self.profile
                            .skill_spellings()
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                return None;
            }
            Some(found) => SkillId(found.id()),
        };
        let canonical = self.profile.skill(id).name.clone();
        if legacy_element || matches!(found, Some(Found::Legacy(..))) {
            // The element and the name, each only where it is not D1 already, so that nothing
            // else the author wrote in it is touched.
            let element = self.doc.element(el);
            let mut edits = Vec::new();
            if legacy_element {
                edits.push(Edit::new(element.name_span, "skill"));
                edits.extend(self.end_name_span(el).map(|s| Edit::new(s, "skill")));
            }
            if !matches!(found, Some(Found::Current(_))) {
                edits.push(Edit::new(span, canonical.clone()));
            }
            edits.sort_by_key(|e| e.span.start);
            let replacement = format!("<skill name=\"{canonical}\"/>");
            self.report(
                Diagnostic::new(
                    codes::DEPRECATED_D0,
                    format!(
                        "`<{} name=\"{written}\">` is the D0 form of `{replacement}`",
                        element.name
                    ),
                    if legacy_element {
                        element.name_span
                    } else {
                        span
                    },
                )
                .with_suggestion(
                    format!("write `{replacement}`"),
                    edits,
                    Applicability::MachineApplicable,
                ),
            );
        } else if let Some(Found::Case(..)) = found {
            self.report(
                Diagnostic::new(
                    codes::NAME_CASE,
                    format!("skill `{written}` is spelt `{canonical}`"),
                    span,
                )
                .with_replacement(
                    format!("write `{canonical}`"),
                    span,
                    canonical.clone(),
                    Applicability::MachineApplicable,
                ),
            );
        }
        Some(SkillUse { skill: id, span })
    }

    fn repeat(&mut self, el: ElementId) -> Option<Repeat> {
        self.check_attributes(el);
        let attr = self.attr(el, "times")?;
        match value::parse_positive_integer(&attr.value) {
            Some(times) => Some(Repeat {
                times,
                span: attr.value_span,
            }),
            None => {
                let mut d = Diagnostic::new(
                    codes::INVALID_REPEAT,
                    format!(
                        "`repeat times` must be a positive integer, not `{}`",
                        attr.value
                    ),
                    attr.value_span,
                );
                if let Ok(v) = value::parse_number(&attr.value) {
                    if v >= 1.0 && v < u32::MAX as f64 {
                        let n = v.round() as u32;
                        d = d.with_replacement(
                            format!("write `{n}`"),
                            attr.value_span,
                            n.to_string(),
                            Applicability::MaybeIncorrect,
                        );
                    } else if v < 1.0 {
                        d = d.with_help(
                            "a task runs at least once; to skip it, give it a <condition>",
                        );
                    }
                }
                self.report(d);
                None
            }
        }
    }

    pub(super) fn out_of_order(&mut self, el: ElementId, before: ElementId) {
        let (name, other) = (self.name(el), self.name(before));
        self.report(
            Diagnostic::new(
                codes::ELEMENT_ORDER,
                format!("`<{name}>` stands after `<{other}>`"),
                self.doc.element(el).name_span,
            )
            .with_label(self.doc.element(before).name_span, format!("this `<{other}>` should follow it"))
            .with_note("the order does not change the meaning; TML writes skills, repeat, conditions, then the body")
            .with_suggestion(
                format!("move `<{name}>` before `<{other}>`"),
                self.move_before(el, before),
                Applicability::MachineApplicable,
            ),
        );
    }

    /// The edits that move `el` before `target`: on a line of its own at `target`'s
    /// indentation where both stand on lines of their own, else inline.
    fn move_before(&self, el: ElementId, target: ElementId) -> Vec<Edit> {
        let (doc, layout) = (self.doc, self.layout());
        let span = doc.element(el).span;
        let at = doc.element(target).span.start as usize;
        let (start, end) = (span.start as usize, span.end as usize);
        let text = doc.text(span);
        if !(layout.begins_line(start) && layout.ends_line(end) && layout.begins_line(at)) {
            return vec![Edit::insert(at, text), Edit::new(span, "")];
        }
        let (from, to) = (layout.indent_of(start), layout.indent_of(at));
        let mut moved = to.to_string();
        for (i, line) in text.split_inclusive('\n').enumerate() {
            match line.strip_prefix(from) {
                Some(rest) if i > 0 => {
                    moved.push_str(to);
                    moved.push_str(rest);
                }
                _ => moved.push_str(line),
            }
        }
        moved.push_str(layout.eol());
        let line = layout.line_start(at);
        vec![
            Edit::insert(line, moved),
            Edit::new(whole_lines(doc.source, span), ""),
        ]
    }

    pub(super) fn duplicate(&mut self, el: ElementId, first: ElementId) {
        let name = self.name(el);
        self.report(
            Diagnostic::new(
                codes::DUPLICATE_ELEMENT,
                format!("`<{name}>` may appear only once here"),
                self.doc.element(el).name_span,
            )
            .with_label(self.doc.element(first).name_span, "first given here")
            .with_replacement(
                "remove this one",
                self.doc.element(el).span,
                "",
                Applicability::MaybeIncorrect,
            ),
        );
    }
}

/// `span` widened to its whole lines, with the line break, when nothing else stands on them.
fn whole_lines(source: &str, span: Span) -> Span {
    let (start, end) = (span.start as usize, span.end as usize);
    let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = source[end..]
        .find('\n')
        .map_or(source.len(), |i| end + i + 1);
    let blank = |s: &str| s.chars().all(char::is_whitespace);
    if blank(&source[line_start..start]) && blank(&source[end..line_end]) {
        Span::new(line_start, line_end)
    } else {
        span
    }
}
