//! TML0801: events that can never fire. Their conditions contradict each other (two
//! `currentTask`s on tasks apart count); the task their `currentTask` names never runs; or a
//! parameter they test is fed by a skill that no task of their scope switches on, so it never
//! has a value while they watch.

use super::cfg::{Cfg, Seen, can_hold, is_reached};
use super::dead_tasks::Dead;
use super::satisfiable::{Contradiction, describe};
use super::tree::{Skills, Tree};
use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::ir::{Condition, EventTransition, Handle, Module};
use crate::profile::Profile;

pub struct Context<'a> {
    pub module: &'a Module,
    pub profile: &'a Profile,
    pub tree: &'a Tree,
    pub skills: &'a Skills,
    pub cfg: &'a Cfg,
    pub dead: &'a Dead,
    pub reached: &'a Seen,
}

/// `clashes[e]`: the contradiction among event `e`'s conditions, if any.
pub fn report(cx: &Context, clashes: &[Option<Contradiction>], out: &mut Vec<Diagnostic>) {
    for (e, event) in cx.module.events.iter() {
        let found = match clashes.get(e.index()).and_then(Option::as_ref) {
            Some(clash) => Some(contradiction(cx.module, cx.profile, event, clash)),
            None => dead_scope(cx, event).or_else(|| unfed(cx, e, event)),
        };
        out.extend(found);
    }
}

/// Only the contradictions (when the graph checks are skipped, TML0805).
pub fn report_clashes(
    module: &Module,
    profile: &Profile,
    clashes: &[Option<Contradiction>],
    out: &mut Vec<Diagnostic>,
) {
    for (e, event) in module.events.iter() {
        if let Some(clash) = clashes.get(e.index()).and_then(Option::as_ref) {
            out.push(contradiction(module, profile, event, clash));
        }
    }
}

fn headline(event: &EventTransition, why: impl std::fmt::Display) -> String {
    format!("event `{}` can never fire: {why}", event.name)
}

fn contradiction(
    m: &Module,
    p: &Profile,
    event: &EventTransition,
    clash: &Contradiction,
) -> Diagnostic {
    let span = |c| m.conditions.span(c);
    match clash {
        Contradiction::Pair { first, second } => Diagnostic::new(
            codes::DEAD_EVENT,
            headline(event, "its conditions contradict each other"),
            span(*second),
        )
        .with_primary_message(format!(
            "never holds together with {}",
            describe(m, p, *first)
        ))
        .with_label(span(*first), "this condition")
        .with_help("remove or correct one of the two conditions"),
        Contradiction::Alone { condition, why } => Diagnostic::new(
            codes::DEAD_EVENT,
            headline(
                event,
                format_args!("{} never holds", describe(m, p, *condition)),
            ),
            span(*condition),
        )
        .with_primary_message(why.clone())
        .with_help("compare with a value the parameter can take, or remove the condition"),
    }
}

/// The event's `currentTask` names a task that never runs.
fn dead_scope(cx: &Context, event: &EventTransition) -> Option<Diagnostic> {
    let m = cx.module;
    let scope_condition = event.scope_condition?;
    if !cx.dead.within_dead(event.scope) {
        return None;
    }
    let revived = cx
        .tree
        .leaves_in(event.scope)
        .iter()
        .any(|&l| is_reached(cx.reached, cx.tree.running(l)));
    if revived {
        return None;
    }
    let (outer, why) = cx.dead.outermost(m, event.scope)?;
    let task = m.state_path(event.scope);
    let reason = if outer == event.scope {
        "this condition keeps it from running".to_string()
    } else {
        format!(
            "this condition keeps `{}`, and so `{task}`, from running",
            m.state_path(outer)
        )
    };
    Some(
        Diagnostic::new(
            codes::DEAD_EVENT,
            headline(event, format_args!("task `{task}` never runs")),
            m.conditions.span(scope_condition),
        )
        .with_primary_message(format!("`{task}` can never run"))
        .with_label(m.conditions.span(why.condition()), reason)
        .with_help("correct the task's conditions, or remove the event"),
    )
}

/// A parameter the event tests has no value anywhere in its scope (its skill is never on), or
/// no leaf of the scope meets all its conditions at once.
fn unfed(cx: &Context, e: Handle<EventTransition>, event: &EventTransition) -> Option<Diagnostic> {
    let (m, p, tree) = (cx.module, cx.profile, cx.tree);
    if !cx.cfg.fires(e).is_empty() {
        return None;
    }
    let leaves = tree.leaves_in(event.scope);
    if leaves.is_empty() {
        return None;
    }
    let holds = |c| {
        leaves
            .iter()
            .any(|&l| can_hold(m, p, tree, cx.skills, c, l))
    };
    let scope_label = |d: Diagnostic| match event.scope_condition {
        Some(sc) => d.with_label(
            m.conditions.span(sc),
            format!(
                "the event watches only while `{}` runs",
                m.state_path(event.scope)
            ),
        ),
        None => d,
    };
    if let Some(&c) = event.guard.iter().find(|&&c| !holds(c)) {
        return Some(scope_label(never_holds(cx, event, c)));
    }
    let last = event.guard.iter().rev().find(|&&c| {
        !matches!(
            m.conditions[c],
            Condition::Known { .. } | Condition::Const(true)
        )
    })?;
    let d = Diagnostic::new(
        codes::DEAD_EVENT,
        headline(event, "no task it watches meets all its conditions at once"),
        m.conditions.span(*last),
    )
    .with_primary_message("each condition holds somewhere, but never all together")
    .with_note("a parameter fed by a skill has no value while the skill is off");
    Some(scope_label(d))
}

/// The event's condition `c` holds at no leaf of its scope.
fn never_holds(cx: &Context, event: &EventTransition, c: Handle<Condition>) -> Diagnostic {
    let (m, p) = (cx.module, cx.profile);
    let span = m.conditions.span(c);
    let skilled = match m.conditions[c] {
        Condition::Compare { parameter, .. } => p
            .parameters
            .get(parameter.0 as usize)
            .and_then(|def| Some((def, &p.skills.get(def.skill?.0 as usize)?.name))),
        Condition::Known { .. } | Condition::InState { .. } | Condition::Const(_) => None,
    };
    let Some((def, skill)) = skilled else {
        return Diagnostic::new(
            codes::DEAD_EVENT,
            headline(
                event,
                format_args!("{} never holds while it watches", describe(m, p, c)),
            ),
            span,
        )
        .with_primary_message("no task the event watches meets this condition");
    };
    let place = match event.scope_condition {
        Some(_) => format!(
            "in task `{}` (or in the mission)",
            m.state_path(event.scope)
        ),
        None => "in the mission, or in the tasks during which the event should fire".to_string(),
    };
    Diagnostic::new(
        codes::DEAD_EVENT,
        headline(event, format_args!("`{}` has no value while `{skill}` is off", def.name)),
        span,
    )
    .with_primary_message(format!("`{}` needs skill `{skill}`, which no task here switches on", def.name))
    .with_note("a parameter fed by a skill has no value while the skill is off, and a comparison with no value is false")
    .with_help(format!("switch the skill on where the event should fire: `<skill name=\"{skill}\"/>` {place}"))
}
