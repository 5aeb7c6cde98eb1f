//! The IR validator: the invariants every pass must keep, checked after lowering and after every
//! optimizer pass (in tests and debug builds). An error here is a compiler bug, never a user's.

use super::{Condition, Effect, Handle, Module, State, StateKind, Termination};
use crate::profile::Profile;
use std::fmt;

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ValidationError {
    pub message: String,
}

impl fmt::Display for ValidationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid IR: {}", self.message)
    }
}

impl std::error::Error for ValidationError {}

macro_rules! ensure {
    ($cond:expr, $($fmt:tt)+) => {
        if !$cond {
            return Err(ValidationError { message: format!($($fmt)+) });
        }
    };
}

/// Checks that `module` is a well-formed state machine over `profile`'s vocabulary.
pub fn validate(module: &Module, profile: &Profile) -> Result<(), ValidationError> {
    let states = &module.states;
    ensure!(
        states.contains(module.root),
        "root {:?} out of range",
        module.root
    );
    ensure!(
        states[module.root].parent.is_none(),
        "the root has a parent"
    );
    ensure!(
        matches!(states[module.root].kind, StateKind::Compound(_)),
        "the root is not compound"
    );
    for (i, f) in module.finals.iter().enumerate() {
        ensure!(states.contains(*f), "final {f:?} out of range");
        ensure!(
            matches!(states[*f].kind, StateKind::Final(o) if o as usize == i),
            "final {f:?} is not the final state of outcome {i}"
        );
    }
    let order = tree_once(module)?;
    let mut tree = vec![false; module.states.len()];
    for &s in &order {
        tree[s.index()] = true;
    }
    let tree = InTree(tree);
    for &s in &order {
        state(module, profile, s)?;
        guard(module, profile, &module.states[s].guard, &tree)?;
    }
    for (e, event) in module.events.iter() {
        ensure!(
            tree.contains(&event.scope),
            "event {e:?} is scoped in {:?}, which is not in the task tree",
            event.scope
        );
        guard(module, profile, &event.guard, &tree)?;
        if let Some(c) = event.scope_condition {
            ensure!(
                module.conditions.contains(c),
                "event {e:?}: scope condition out of range"
            );
        }
        let body = module
            .bodies
            .get(event.body)
            .ok_or_else(|| ValidationError {
                message: format!("event {e:?}: body out of range"),
            })?;
        for &a in &body.actions {
            action(module, profile, a)?;
        }
        let target = match event.termination {
            Termination::Repeat(t) | Termination::Abort(t) => t,
            Termination::Jump(t) => Some(t),
            Termination::Final(f) => {
                ensure!(
                    module.finals.contains(&f),
                    "event {e:?} ends in {f:?}, not a final state"
                );
                None
            }
            Termination::Next | Termination::Continue => None,
        };
        if let Some(t) = target {
            ensure!(
                tree.contains(&t) && t != module.root,
                "event {e:?} targets {t:?}, which is not a task state"
            );
        }
    }
    Ok(())
}

struct InTree(Vec<bool>);

impl InTree {
    fn contains(&self, s: &Handle<State>) -> bool {
        self.0.get(s.index()).copied().unwrap_or(false)
    }
}

/// The task tree, checking that every state in it is reached once, through its parent.
fn tree_once(module: &Module) -> Result<Vec<Handle<State>>, ValidationError> {
    let mut seen = vec![false; module.states.len()];
    let mut order = Vec::new();
    let mut stack = vec![module.root];
    while let Some(s) = stack.pop() {
        ensure!(module.states.contains(s), "state {s:?} out of range");
        ensure!(
            !seen[s.index()],
            "state {s:?} appears twice in the task tree"
        );
        seen[s.index()] = true;
        order.push(s);
        let children = module.children(s);
        for (i, &c) in children.iter().enumerate() {
            ensure!(
                module.states.contains(c),
                "child {c:?} of {s:?} out of range"
            );
            ensure!(
                module.states[c].parent == Some(s),
                "{c:?} is a child of {s:?} but names {:?} as its parent",
                module.states[c].parent
            );
            ensure!(
                module.states[c].next == children.get(i + 1).copied(),
                "{c:?}'s sequence transition is {:?}, not its next sibling",
                module.states[c].next
            );
        }
        stack.extend(children.iter().rev());
    }
    Ok(order)
}

fn state(module: &Module, profile: &Profile, s: Handle<State>) -> Result<(), ValidationError> {
    let st = &module.states[s];
    ensure!(st.repeat >= 1, "{s:?} repeats {} times", st.repeat);
    match &st.kind {
        StateKind::Compound(children) => {
            ensure!(!children.is_empty(), "compound {s:?} has no children");
        }
        StateKind::Leaf(a) => action(module, profile, *a)?,
        StateKind::Final(_) => ensure!(false, "final state {s:?} inside the task tree"),
    }
    for t in &st.tasks {
        ensure!(
            (t.0 as usize) < module.task_paths.len(),
            "{s:?} stands for task {} out of range",
            t.0
        );
    }
    let undo: Vec<Effect> = st
        .entry
        .iter()
        .rev()
        .map(|e| match *e {
            Effect::SkillOn(k) => Effect::SkillOff(k),
            Effect::SkillOff(k) => Effect::SkillOn(k),
        })
        .collect();
    ensure!(
        undo == st.exit,
        "{s:?}'s exit effects do not undo its entry effects"
    );
    for e in &st.entry {
        let (Effect::SkillOn(k) | Effect::SkillOff(k)) = *e;
        ensure!(
            (k.0 as usize) < profile.skills.len(),
            "{s:?} switches unknown skill {}",
            k.0
        );
    }
    Ok(())
}

fn guard(
    module: &Module,
    profile: &Profile,
    guard: &[Handle<Condition>],
    tree: &InTree,
) -> Result<(), ValidationError> {
    for &c in guard {
        let cond = module.conditions.get(c).ok_or_else(|| ValidationError {
            message: format!("condition {c:?} out of range"),
        })?;
        match cond {
            Condition::Compare { parameter, .. } => ensure!(
                (parameter.0 as usize) < profile.parameters.len(),
                "condition {c:?} tests unknown parameter {}",
                parameter.0
            ),
            Condition::Known { label, .. } => ensure!(
                (label.0 as usize) < module.labels.len(),
                "condition {c:?} tests unknown label {}",
                label.0
            ),
            Condition::InState { state, .. } => {
                ensure!(
                    module.states.contains(*state),
                    "condition {c:?}: state out of range"
                );
                ensure!(
                    tree.contains(state),
                    "condition {c:?} tests {state:?}, which is not in the task tree"
                );
            }
            Condition::Const(_) => {}
        }
    }
    Ok(())
}

fn action(
    module: &Module,
    profile: &Profile,
    a: Handle<super::ActionCall>,
) -> Result<(), ValidationError> {
    let call = module.actions.get(a).ok_or_else(|| ValidationError {
        message: format!("action {a:?} out of range"),
    })?;
    ensure!(
        (call.action.0 as usize) < profile.actions.len(),
        "action {a:?} names unknown action {}",
        call.action.0
    );
    let def = profile.action(call.action);
    for arg in &call.arguments {
        ensure!(
            arg.index < def.arguments.len(),
            "action {a:?} has argument {} of {}, which has {}",
            arg.index,
            def.name,
            def.arguments.len()
        );
        if let crate::mission::ArgValue::Label(l) = arg.value {
            ensure!(
                (l.0 as usize) < module.labels.len(),
                "action {a:?} names unknown label {}",
                l.0
            );
        }
    }
    Ok(())
}
