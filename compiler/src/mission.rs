//! The checked mission: every name resolved against the profile, every argument typed, every
//! task reference resolved to a task. Spans point back at the source for later diagnostics.
//!
//! Tasks live in one arena in document (depth-first) order, addressed by [`TaskId`]; a task's
//! children always have larger ids than the task itself.

use crate::profile::{ActionId, ParameterId, SkillId};
use crate::span::Span;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TaskId(pub u32);

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct LabelId(pub u32);

#[derive(Debug, Clone)]
pub struct Mission {
    pub name: String,
    pub name_span: Span,
    pub skills: Vec<SkillUse>,
    pub tasks: Vec<Task>,
    pub roots: Vec<TaskId>,
    pub events: Vec<Event>,
    pub labels: Vec<Label>,
}

#[derive(Debug, Clone)]
pub struct Task {
    pub name: String,
    pub name_span: Span,
    pub span: Span,
    pub parent: Option<TaskId>,
    pub skills: Vec<SkillUse>,
    pub repeat: Option<Repeat>,
    pub conditions: Vec<Condition>,
    pub body: Body,
}

#[derive(Debug, Clone)]
pub enum Body {
    Action(Action),
    Tasks(Vec<TaskId>),
}

#[derive(Debug, Clone, Copy)]
pub struct SkillUse {
    pub skill: SkillId,
    pub span: Span,
}

#[derive(Debug, Clone, Copy)]
pub struct Repeat {
    pub times: u32,
    pub span: Span,
}

#[derive(Debug, Clone)]
pub struct Action {
    pub action: ActionId,
    pub span: Span,
    pub name_span: Span,
    /// The arguments given (or implied by a legacy name), in the order written.
    pub arguments: smallvec::SmallVec<[Argument; 2]>,
}

#[derive(Debug, Clone)]
pub struct Argument {
    /// Index into the profile action's `arguments`.
    pub index: usize,
    pub value: ArgValue,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ArgValue {
    Number(f64),
    Point([f64; 3]),
    /// Index into the profile argument's `values`.
    Enum(usize),
    Bool(bool),
    Text(String),
    /// Read from (or, for MEMORIZE_POINT, written to) the mission's memory.
    Label(LabelId),
}

#[derive(Debug, Clone)]
pub struct Label {
    pub name: String,
    /// Where the label first appears.
    pub span: Span,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Comparison {
    Equal,
    NotEqual,
    Less,
    LessOrEqual,
    Greater,
    GreaterOrEqual,
    Includes,
}

impl Comparison {
    pub const ALL: [(Comparison, &'static str); 7] = [
        (Comparison::Equal, "equal"),
        (Comparison::NotEqual, "not equal to"),
        (Comparison::Less, "less than"),
        (Comparison::LessOrEqual, "less than or equal to"),
        (Comparison::Greater, "greater than"),
        (Comparison::GreaterOrEqual, "greater than or equal to"),
        (Comparison::Includes, "includes"),
    ];

    /// What a condition with this comparison means, in words.
    pub fn meaning(self) -> &'static str {
        match self {
            Comparison::Equal => "holds while the parameter has the value",
            Comparison::NotEqual => "holds while the parameter has another value",
            Comparison::Less => "holds while the parameter is below the value",
            Comparison::LessOrEqual => "holds while the parameter is at most the value",
            Comparison::Greater => "holds while the parameter is above the value",
            Comparison::GreaterOrEqual => "holds while the parameter is at least the value",
            Comparison::Includes => "holds while the set parameter contains the value",
        }
    }

    pub fn spelling(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(c, _)| *c == self)
            .map(|(_, s)| *s)
            .unwrap_or("equal")
    }
}

#[derive(Debug, Clone)]
pub enum Condition {
    Compare {
        parameter: ParameterId,
        comparison: Comparison,
        value: CondValue,
        span: Span,
    },
    Known {
        label: LabelId,
        known: bool,
        span: Span,
    },
    CurrentTask {
        task: TaskId,
        span: Span,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub enum CondValue {
    Number(f64),
    Enum(usize),
    Bool(bool),
    Task(TaskId),
}

#[derive(Debug, Clone)]
pub struct Event {
    pub name: String,
    pub name_span: Span,
    pub span: Span,
    pub conditions: Vec<Condition>,
    pub actions: Vec<Action>,
    pub termination: Termination,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    NextTask,
    RepeatTask,
    AbortMission,
    EndMission,
    Continue,
    AbortTask,
    JumpToTask,
}

impl Mode {
    pub const ALL: [(Mode, &'static str); 7] = [
        (Mode::NextTask, "NEXT_TASK"),
        (Mode::RepeatTask, "REPEAT_TASK"),
        (Mode::AbortMission, "ABORT_MISSION"),
        (Mode::EndMission, "END_MISSION"),
        (Mode::Continue, "CONTINUE"),
        (Mode::AbortTask, "ABORT_TASK"),
        (Mode::JumpToTask, "JUMP_TO_TASK"),
    ];

    /// What a handler ending in this mode does, in words.
    pub fn meaning(self) -> &'static str {
        match self {
            Mode::NextTask => "go on with the task after the interrupted one",
            Mode::RepeatTask => "run the interrupted task again, from its start",
            Mode::AbortMission => "stop the mission, aborted",
            Mode::EndMission => "stop the mission as finished",
            Mode::Continue => {
                "resume the interrupted task (its action is asked for again if it was preempted \
                 or failed)"
            }
            Mode::AbortTask => "give up the interrupted task and go on with what follows it",
            Mode::JumpToTask => "continue at the task given by the `task` attribute",
        }
    }
}

#[derive(Debug, Clone, Copy)]
pub struct Termination {
    pub mode: Mode,
    /// The JUMP_TO_TASK target.
    pub target: Option<TaskId>,
    pub span: Span,
}

impl Mission {
    pub fn task(&self, id: TaskId) -> &Task {
        &self.tasks[id.0 as usize]
    }

    /// The task's path from the root, names joined by `/`.
    pub fn path(&self, id: TaskId) -> String {
        path(&self.tasks, id)
    }

    /// The task and its ancestors, innermost first.
    pub fn ancestry(&self, id: TaskId) -> impl Iterator<Item = TaskId> + '_ {
        ancestry(&self.tasks, id)
    }
}

/// The task and its ancestors in a task arena, innermost first.
pub fn ancestry(tasks: &[Task], id: TaskId) -> impl Iterator<Item = TaskId> + '_ {
    std::iter::successors(Some(id), |t| tasks[t.0 as usize].parent)
}

/// The task's path from the root in a task arena, names joined by `/`.
pub fn path(tasks: &[Task], id: TaskId) -> String {
    let mut names: Vec<&str> = ancestry(tasks, id)
        .map(|t| tasks[t.0 as usize].name.as_str())
        .collect();
    names.reverse();
    names.join("/")
}
