//! The mission as a hierarchical state machine: the IR that the analyses read, the optimizer
//! rewrites and the back end compiles.
//!
//! Nodes live in typed arenas ([`arena`]) with their source spans in side tables. A task is a
//! [`State`]: a compound state runs its children in sequence, a leaf state requests one action.
//! Entering a state evaluates its guard (false: the state is skipped), runs its entry effects
//! (skills on) and, for a leaf, requests its action; leaving it runs its exit effects (skills off)
//! and takes its sequence transition, or repeats it. Event handlers are [`EventTransition`]s,
//! live while their scope state is active, in priority order; their termination is resolved to
//! states. The meaning of every node is `docs/semantics.md`; [`crate::interp`] executes it.

pub mod arena;
pub mod dot;
mod lower;
pub mod text;
mod validate;

pub use arena::{Arena, Handle};
pub use lower::lower;
pub use validate::{ValidationError, validate};

use crate::mission::{Argument, Comparison, LabelId, TaskId};
use crate::profile::{ActionId, ParameterId, Profile, SkillId};
use smallvec::SmallVec;

/// A lowered mission.
#[derive(Debug, Clone)]
pub struct Module {
    pub name: String,
    pub states: Arena<State>,
    pub conditions: Arena<Condition>,
    pub actions: Arena<ActionCall>,
    pub bodies: Arena<HandlerBody>,
    /// In priority order: the first is the most urgent (document order).
    pub events: Arena<EventTransition>,
    /// The mission itself: a compound state holding the top-level tasks and the mission's skills.
    pub root: Handle<State>,
    /// The final states, in the order of [`Outcome::ALL`].
    pub finals: [Handle<State>; 3],
    /// Memory labels by [`LabelId`].
    pub labels: Vec<String>,
    /// The source task paths by [`TaskId`], for naming tasks in traces and diagnostics.
    pub task_paths: Vec<String>,
}

#[derive(Debug, Clone)]
pub struct State {
    pub name: String,
    /// The source tasks this state stands for, outermost first: one, or several once the
    /// optimizer has merged single-child compounds. Empty for the root and the final states.
    pub tasks: SmallVec<[TaskId; 1]>,
    pub parent: Option<Handle<State>>,
    pub kind: StateKind,
    /// A conjunction evaluated on every entry; empty is true.
    pub guard: Vec<Handle<Condition>>,
    /// How many times the state runs on one entry from its parent; at least 1.
    pub repeat: u32,
    pub entry: Vec<Effect>,
    /// Undoes `entry`, in reverse order.
    pub exit: Vec<Effect>,
    /// The sequence transition: the sibling entered when this state is done; `None` when the
    /// state is its parent's last child (the parent's body is then done).
    pub next: Option<Handle<State>>,
}

#[derive(Debug, Clone)]
pub enum StateKind {
    /// Children run in sequence.
    Compound(Vec<Handle<State>>),
    /// Requests one action.
    Leaf(Handle<ActionCall>),
    Final(Outcome),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Outcome {
    Completed,
    Aborted,
    Failed,
}

impl Outcome {
    pub const ALL: [Outcome; 3] = [Outcome::Completed, Outcome::Aborted, Outcome::Failed];

    pub fn name(self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::Aborted => "aborted",
            Outcome::Failed => "failed",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Effect {
    SkillOn(SkillId),
    SkillOff(SkillId),
}

#[derive(Debug, Clone, PartialEq)]
pub enum Condition {
    Compare {
        parameter: ParameterId,
        comparison: Comparison,
        value: Value,
    },
    /// Whether the label has been written.
    Known { label: LabelId, known: bool },
    /// Whether the state is active: the running task is it or inside it (`currentTask`,
    /// `CURRENT_TASK equal`); negated for `CURRENT_TASK not equal to`.
    InState { state: Handle<State>, negated: bool },
    /// A condition known statically (after folding).
    Const(bool),
}

/// A value compared with a parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Number(f64),
    /// Index into the parameter's `values`.
    Enum(usize),
    Bool(bool),
}

#[derive(Debug, Clone)]
pub struct ActionCall {
    pub action: ActionId,
    pub arguments: SmallVec<[Argument; 2]>,
}

impl ActionCall {
    /// The labels the action stores into when it is done (MEMORIZE_POINT's `label`).
    pub fn written_labels<'a>(
        &'a self,
        profile: &'a Profile,
    ) -> impl Iterator<Item = LabelId> + 'a {
        let def = profile.actions.get(self.action.0 as usize);
        self.arguments
            .iter()
            .filter_map(move |arg| match arg.value {
                crate::mission::ArgValue::Label(label)
                    if def?.arguments.get(arg.index)?.label == crate::profile::LabelUse::Write =>
                {
                    Some(label)
                }
                crate::mission::ArgValue::Label(_)
                | crate::mission::ArgValue::Number(_)
                | crate::mission::ArgValue::Point(_)
                | crate::mission::ArgValue::Enum(_)
                | crate::mission::ArgValue::Bool(_)
                | crate::mission::ArgValue::Text(_) => None,
            })
    }

    /// The same action with the same arguments, wherever it was written.
    pub fn same_as(&self, other: &ActionCall) -> bool {
        self.action == other.action
            && self.arguments.len() == other.arguments.len()
            && self
                .arguments
                .iter()
                .zip(&other.arguments)
                .all(|(a, b)| a.index == b.index && a.value == b.value)
    }
}

/// The actions an event handler performs, in order.
#[derive(Debug, Clone, Default)]
pub struct HandlerBody {
    pub actions: Vec<Handle<ActionCall>>,
}

#[derive(Debug, Clone)]
pub struct EventTransition {
    pub name: String,
    /// The event live while this state is active: the innermost `currentTask` state, or the root.
    pub scope: Handle<State>,
    /// The condition that set the scope, for diagnostics.
    pub scope_condition: Option<Handle<Condition>>,
    /// The rest of the event's conditions (a conjunction).
    pub guard: Vec<Handle<Condition>>,
    pub body: Handle<HandlerBody>,
    pub termination: Termination,
    /// The span of the `<termination>` element.
    pub termination_span: crate::span::Span,
}

/// Where control goes once a handler's actions are done.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    /// The interrupted leaf is done: its sequence (or repeat) transition is taken.
    Next,
    /// The interrupted leaf resumes: its action is requested again if it was preempted or failed.
    Continue,
    /// The state (or, for `None`, the interrupted leaf) is left and entered afresh.
    Repeat(Option<Handle<State>>),
    /// The state (or the interrupted leaf) is left, its remaining repetitions given up.
    Abort(Option<Handle<State>>),
    /// The target state is entered, leaving and entering the states between.
    Jump(Handle<State>),
    /// The mission ends in a final state.
    Final(Handle<State>),
}

impl Termination {
    /// Whether the mission ends with the handler (nothing of the task tree runs after it).
    pub fn ends_mission(&self) -> bool {
        match self {
            Termination::Final(_) => true,
            Termination::Next
            | Termination::Continue
            | Termination::Repeat(_)
            | Termination::Abort(_)
            | Termination::Jump(_) => false,
        }
    }
}

impl Module {
    pub fn final_state(&self, outcome: Outcome) -> Handle<State> {
        self.finals[outcome as usize]
    }

    pub fn children(&self, state: Handle<State>) -> &[Handle<State>] {
        match &self.states[state].kind {
            StateKind::Compound(children) => children,
            StateKind::Leaf(_) | StateKind::Final(_) => &[],
        }
    }

    /// The state and its ancestors, innermost first.
    pub fn ancestry(&self, state: Handle<State>) -> impl Iterator<Item = Handle<State>> + '_ {
        std::iter::successors(Some(state), |s| self.states[*s].parent)
    }

    /// Whether `inner` is `outer` or inside it.
    pub fn is_within(&self, inner: Handle<State>, outer: Handle<State>) -> bool {
        self.ancestry(inner).any(|s| s == outer)
    }

    /// The states of the task tree (the root and everything under it) in depth-first order.
    pub fn tree(&self) -> Vec<Handle<State>> {
        let mut order = Vec::with_capacity(self.states.len());
        let mut stack = vec![self.root];
        while let Some(s) = stack.pop() {
            order.push(s);
            stack.extend(self.children(s).iter().rev());
        }
        order
    }

    /// The leaf states of the task tree, in depth-first order.
    pub fn leaves(&self) -> impl Iterator<Item = Handle<State>> + '_ {
        self.tree()
            .into_iter()
            .filter(|s| matches!(self.states[*s].kind, StateKind::Leaf(_)))
    }

    /// The innermost source task's path, or the state's name when it stands for no task.
    pub fn state_path(&self, state: Handle<State>) -> &str {
        match self.states[state].tasks.last() {
            Some(task) => &self.task_paths[task.0 as usize],
            None => &self.states[state].name,
        }
    }
}
