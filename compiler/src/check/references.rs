//! Task references: `currentTask`, JUMP_TO_TASK's `task`, CURRENT_TASK values.
//!
//! A reference is a `/`-separated path of task names. It denotes every task whose chain of
//! names from the root ends with those segments; a chain that is the whole path from the root
//! wins over chains that only end with it. Names repeat in real files, so a reference that
//! still denotes several tasks is an error listing them all.

use super::Checker;
use crate::codes;
use crate::diagnostic::{Applicability, Diagnostic};
use crate::mission::TaskId;
use crate::profile::names_fold;
use crate::span::Span;
use std::hash::{BuildHasher, BuildHasherDefault};

const MAX_LISTED: usize = 8;

impl Checker<'_, '_> {
    pub(super) fn resolve(&mut self, path: &str, span: Span) -> Option<TaskId> {
        let segments = path_segments(path);
        if segments.is_empty() {
            self.report(
                Diagnostic::new(codes::UNKNOWN_TASK, "an empty task reference", span)
                    .with_help("write the task's path, as in \"Parent task/Task\""),
            );
            return None;
        }
        let exact = self.matches(&segments, |a, b| a == b);
        match exact.as_slice() {
            [one] => return Some(*one),
            [] => {}
            many => {
                self.ambiguous(path, span, many.to_vec());
                return None;
            }
        }
        let folded = self.matches(&segments, |a, b| names_fold(a) == names_fold(b));
        match folded.as_slice() {
            [one] => {
                let fixed = self.written_path(*one, segments.len());
                self.report(
                    Diagnostic::new(
                        codes::TASK_CASE,
                        format!(
                            "task reference `{}` differs from the task's name in case",
                            path.trim()
                        ),
                        span,
                    )
                    .with_label(self.tasks[one.0 as usize].name_span, "this task")
                    .with_replacement(
                        format!("write `{fixed}`"),
                        span,
                        fixed,
                        Applicability::MachineApplicable,
                    ),
                );
                Some(*one)
            }
            [] => {
                self.unknown(path, span);
                None
            }
            many => {
                self.ambiguous(path, span, many.to_vec());
                None
            }
        }
    }

    /// Tasks whose name chain ends with `segments`, root-anchored ones preferred.
    fn matches(&mut self, segments: &[&str], same: impl Fn(&str, &str) -> bool) -> Vec<TaskId> {
        let last = segments[segments.len() - 1];
        let candidates: Vec<u32> = if same("a", "A") {
            let key = names_fold(last);
            (0..self.tasks.len())
                .filter(|&i| names_fold(&self.tasks[i].name) == key)
                .map(|i| i as u32)
                .collect()
        } else {
            self.tasks_named(last).into_iter().map(|t| t.0).collect()
        };
        let tasks = &self.tasks;
        chain_matches(
            segments,
            candidates,
            |i| {
                let task = &tasks[i as usize];
                (task.name.as_str(), task.parent.map(|p| p.0))
            },
            same,
        )
        .into_iter()
        .map(TaskId)
        .collect()
    }

    /// The tasks called `name`, in document order, from an index built on the first reference.
    fn tasks_named(&mut self, name: &str) -> Vec<TaskId> {
        let tasks = &self.tasks;
        let index = self
            .tasks_by_name
            .get_or_insert_with(|| TaskNames::new(tasks));
        let mut out = Vec::new();
        let mut at = index.heads.get(&hash(name)).copied();
        while let Some(i) = at {
            if tasks[i as usize].name == name {
                out.push(TaskId(i));
            }
            at = index.next[i as usize];
        }
        out
    }

    fn path_of(&self, id: TaskId) -> String {
        crate::mission::path(&self.tasks, id)
    }

    /// The last `segments` names of the task's chain, as the mission spells them.
    fn written_path(&self, id: TaskId, segments: usize) -> String {
        let path = self.path_of(id);
        let parts: Vec<&str> = path.split('/').collect();
        parts[parts.len().saturating_sub(segments)..].join("/")
    }

    fn ambiguous(&mut self, path: &str, span: Span, candidates: Vec<TaskId>) {
        let mut d = Diagnostic::new(
            codes::AMBIGUOUS_TASK,
            format!(
                "task reference `{}` matches {} tasks",
                path.trim(),
                candidates.len()
            ),
            span,
        );
        for id in candidates.iter().take(MAX_LISTED) {
            d = d.with_label(
                self.tasks[id.0 as usize].name_span,
                format!("`{}`", self.path_of(*id)),
            );
        }
        let listed: Vec<String> = candidates
            .iter()
            .take(MAX_LISTED)
            .map(|id| format!("`{}`", self.path_of(*id)))
            .collect();
        d = d.with_note(format!(
            "candidates: {}{}",
            listed.join(", "),
            if candidates.len() > MAX_LISTED {
                ", ..."
            } else {
                ""
            }
        ));
        for id in candidates.iter().take(MAX_LISTED) {
            let path = self.path_of(*id);
            d = d.with_replacement(
                format!("write `{path}`"),
                span,
                path,
                Applicability::MaybeIncorrect,
            );
        }
        let distinct: std::collections::BTreeSet<String> =
            candidates.iter().map(|id| self.path_of(*id)).collect();
        d = if distinct.len() == candidates.len() {
            d.with_help("write more of the path, from the root task down, separated by `/`")
        } else {
            d.with_help(
                "tasks with the same path cannot be told apart: give one of them another name",
            )
        };
        self.report(d);
    }

    fn unknown(&mut self, path: &str, span: Span) {
        let mut d = Diagnostic::new(
            codes::UNKNOWN_TASK,
            format!("no task matches the reference `{}`", path.trim()),
            span,
        );
        let paths: Vec<String> = (0..self.tasks.len())
            .map(|i| self.path_of(TaskId(i as u32)))
            .collect();
        let last = path.rsplit('/').next().unwrap_or(path).trim();
        let names: Vec<&str> = self.tasks.iter().map(|t| t.name.as_str()).collect();
        if let Some(better) = crate::suggest::closest(path.trim(), paths.iter().map(String::as_str))
        {
            d = d.with_replacement(
                format!("did you mean `{better}`?"),
                span,
                better,
                Applicability::MaybeIncorrect,
            );
        } else if let Some(name) = crate::suggest::closest(last, names.iter().copied()) {
            let i = names.iter().position(|n| *n == name).unwrap_or(0);
            let better = paths[i].clone();
            d = d.with_replacement(
                format!("did you mean `{better}`?"),
                span,
                better,
                Applicability::MaybeIncorrect,
            );
        }
        self.report(d.with_note("a reference is a path of task names from the root, separated by `/`; its last names are enough when they are unique"));
    }
}

/// The names of a task reference: its `/`-separated segments, trimmed, empty ones left out.
pub fn path_segments(path: &str) -> Vec<&str> {
    path.split('/')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect()
}

/// Of `candidates`, the tasks whose chain of names from the root ends with `segments` (compared
/// with `same`): the one whose whole chain is the path when exactly one is, else every match,
/// root-anchored ones first. `task` gives a task's name and parent; `segments` is not empty.
pub fn chain_matches<'t>(
    segments: &[&str],
    candidates: impl IntoIterator<Item = u32>,
    task: impl Fn(u32) -> (&'t str, Option<u32>),
    same: impl Fn(&str, &str) -> bool,
) -> Vec<u32> {
    let mut anchored = Vec::new();
    let mut suffix = Vec::new();
    for id in candidates {
        let chain: Vec<u32> = std::iter::successors(Some(id), |&t| task(t).1)
            .take(segments.len() + 1)
            .collect();
        let ends_with_path = chain.len() >= segments.len()
            && chain
                .iter()
                .zip(segments.iter().rev())
                .all(|(&t, segment)| same(task(t).0, segment));
        if ends_with_path {
            if chain.len() == segments.len() {
                anchored.push(id)
            } else {
                suffix.push(id)
            }
        }
    }
    if anchored.len() == 1 {
        anchored
    } else {
        anchored.into_iter().chain(suffix).collect()
    }
}

/// The tasks a reference denotes in a task tree given as (name, parent) per task, as the checker
/// resolves it: exact names first, names that differ only in case (and `_`/space runs) when
/// none matches exactly. Several when ambiguous, none when unknown or empty.
pub fn resolve_path(tasks: &[(&str, Option<u32>)], path: &str) -> Vec<u32> {
    let segments = path_segments(path);
    let Some(&last) = segments.last() else {
        return Vec::new();
    };
    let task = |i: u32| tasks[i as usize];
    let exact = (0..tasks.len() as u32).filter(|&i| tasks[i as usize].0 == last);
    let found = chain_matches(&segments, exact, task, |a, b| a == b);
    if !found.is_empty() {
        return found;
    }
    let key = names_fold(last);
    let folded = (0..tasks.len() as u32).filter(|&i| names_fold(tasks[i as usize].0) == key);
    chain_matches(&segments, folded, task, |a, b| {
        names_fold(a) == names_fold(b)
    })
}

/// Tasks by name without a key string or a vector per name: the first task of each name hash,
/// and for each task the next one with the same hash.
pub(super) struct TaskNames {
    heads: rustc_hash::FxHashMap<u64, u32>,
    next: Vec<Option<u32>>,
}

impl TaskNames {
    fn new(tasks: &[crate::mission::Task]) -> Self {
        let mut heads = rustc_hash::FxHashMap::default();
        let mut next = vec![None; tasks.len()];
        for (i, task) in tasks.iter().enumerate().rev() {
            next[i] = heads.insert(hash(&task.name), i as u32);
        }
        TaskNames { heads, next }
    }
}

fn hash(name: &str) -> u64 {
    BuildHasherDefault::<rustc_hash::FxHasher>::default().hash_one(name)
}

#[cfg(test)]
mod tests {
    use super::resolve_path;

    #[test]
    fn paths_resolve_as_the_checker_resolves_them() {
        // Survey/Corner, Back, Back/Corner, Back/corner b, Back/Survey
        let tasks = [
            ("Survey", None),
            ("Corner", Some(0)),
            ("Back", None),
            ("Corner", Some(2)),
            ("corner b", Some(2)),
            ("Survey", Some(2)),
        ];
        for (path, want) in [
            ("Survey/Corner", &[1][..]),
            (" Back / Corner ", &[3]),
            ("Corner", &[1, 3]),
            // The root-anchored chain wins over one that only ends with the path.
            ("Survey", &[0]),
            ("CORNER_B", &[4]),
            ("back/CORNER B", &[4]),
            ("Nowhere", &[]),
            ("/", &[]),
            ("", &[]),
        ] {
            assert_eq!(resolve_path(&tasks, path), want, "{path}");
        }
    }
}
