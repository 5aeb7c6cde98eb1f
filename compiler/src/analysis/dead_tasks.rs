//! TML0800: tasks that can never run, because their conditions contradict each other (or a
//! value lies outside the parameter's range) or because they wait for a label that nothing can
//! have memorized before them. Only the outermost such task is reported: the tasks inside it are
//! dead for the same reason.

use super::labels::Unwritten;
use super::satisfiable::{Contradiction, describe};
use super::tree::Tree;
use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::ir::{ActionCall, Condition, Handle, Module, State, StateKind};
use crate::profile::Profile;

pub enum Why {
    Clash(Contradiction),
    Unwritten {
        condition: Handle<Condition>,
        writer: Option<Handle<ActionCall>>,
    },
}

impl Why {
    /// The condition that makes the task dead.
    pub fn condition(&self) -> Handle<Condition> {
        match self {
            Why::Clash(c) => c.primary(),
            Why::Unwritten { condition, .. } => *condition,
        }
    }
}

/// The states that can never run, and why.
pub struct Dead {
    /// Sorted by state.
    why: Vec<(Handle<State>, Why)>,
    /// Per state: it or an ancestor is dead.
    below: Vec<bool>,
}

impl Dead {
    pub fn new(
        module: &Module,
        tree: &Tree,
        clashes: Vec<(Handle<State>, Contradiction)>,
        unwritten: Vec<Unwritten>,
    ) -> Dead {
        let mut why: Vec<(Handle<State>, Why)> = clashes
            .into_iter()
            .map(|(s, c)| (s, Why::Clash(c)))
            .collect();
        why.extend(unwritten.into_iter().map(|u| {
            (
                u.state,
                Why::Unwritten {
                    condition: u.condition,
                    writer: u.writer,
                },
            )
        }));
        why.sort_by_key(|(s, _)| *s);
        why.dedup_by_key(|(s, _)| *s);
        let mut below = vec![false; module.states.len()];
        for &s in &tree.preorder {
            let parent = module.states[s].parent.is_some_and(|p| below[p.index()]);
            below[s.index()] = parent || why.binary_search_by_key(&s, |(d, _)| *d).is_ok();
        }
        Dead { why, below }
    }

    /// Whether the state or one of its ancestors can never run.
    pub fn within_dead(&self, s: Handle<State>) -> bool {
        self.below.get(s.index()).copied().unwrap_or(false)
    }

    /// The outermost dead state among `s` and its ancestors, and why it is dead.
    pub fn outermost(&self, module: &Module, s: Handle<State>) -> Option<(Handle<State>, &Why)> {
        module
            .ancestry(s)
            .filter_map(|a| {
                let i = self.why.binary_search_by_key(&a, |(d, _)| *d).ok()?;
                Some((a, &self.why[i].1))
            })
            .last()
    }

    pub fn report(&self, module: &Module, profile: &Profile, out: &mut Vec<Diagnostic>) {
        for (s, why) in &self.why {
            let outer = module.states[*s]
                .parent
                .is_some_and(|p| self.below[p.index()]);
            if !outer {
                out.push(diagnostic(module, profile, *s, why));
            }
        }
    }
}

fn diagnostic(module: &Module, profile: &Profile, s: Handle<State>, why: &Why) -> Diagnostic {
    let task = module.state_path(s);
    let span = |c| module.conditions.span(c);
    let mut d = match why {
        Why::Clash(Contradiction::Pair { first, second }) => Diagnostic::new(
            codes::DEAD_TASK,
            format!("task `{task}` can never run: its conditions contradict each other"),
            span(*second),
        )
        .with_primary_message(format!(
            "never holds together with {}",
            describe(module, profile, *first)
        ))
        .with_label(span(*first), "this condition")
        .with_help("remove or correct one of the two conditions"),
        Why::Clash(Contradiction::Alone { condition, why }) => Diagnostic::new(
            codes::DEAD_TASK,
            format!(
                "task `{task}` can never run: {} never holds",
                describe(module, profile, *condition)
            ),
            span(*condition),
        )
        .with_primary_message(why.clone())
        .with_help("compare with a value the parameter can take, or remove the condition"),
        Why::Unwritten { condition, writer } => {
            let label = match module.conditions[*condition] {
                Condition::Known { label, .. } => module
                    .labels
                    .get(label.0 as usize)
                    .map_or("?", String::as_str),
                Condition::Compare { .. } | Condition::InState { .. } | Condition::Const(_) => "?",
            };
            let mut d = Diagnostic::new(
                codes::DEAD_TASK,
                format!("task `{task}` can never run: label `{label}` is never known when it starts"),
                span(*condition),
            )
            .with_primary_message(format!("nothing can have memorized `{label}` before this task starts"))
            .with_help(format!(
                "memorize `{label}` before the task (move the MEMORIZE_POINT earlier), or remove the condition"
            ));
            if let Some(w) = writer {
                d = d.with_label(
                    module.actions.span(*w),
                    format!("`{label}` is memorized here, too late"),
                );
            }
            d
        }
    };
    d = d.with_note("a task whose conditions are false when it starts is skipped");
    if let StateKind::Compound(_) = module.states[s].kind {
        d = d.with_note("nor do the tasks inside it, unless an event jumps to one");
    }
    d
}
