//! The program: a mission's state machine as flat tables indexed by `u32`. It is what the
//! compiler's back end builds, what the binary format (`docs/bytecode.md`) stores compactly and
//! what the VM runs. Nothing here refers to the compiler: the vocabulary (actions, skills,
//! parameters) is carried as [`Name`]s, for the vehicle to bind at load time.
//!
//! A `Program` may be built by anyone and so may be wrong; only a [`crate::Verified`] one (every
//! index in range, every range inside its table, the tree a tree) can be run.

pub use crate::behavior::{Behavior, Role};

/// "No such index": the root's parent, a last child's sequence transition.
pub const NONE: u32 = u32::MAX;

/// A slice of one of the program's flat tables: `start..start + len`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Range {
    pub start: u32,
    pub len: u32,
}

impl Range {
    pub const EMPTY: Range = Range { start: 0, len: 0 };

    pub fn new(start: usize, len: usize) -> Range {
        Range {
            start: start as u32,
            len: len as u32,
        }
    }

    pub fn indices(self) -> std::ops::Range<usize> {
        self.start as usize..self.start as usize + self.len as usize
    }
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Program {
    pub vocabulary: Vocabulary,
    /// Number and point constants, by index.
    pub numbers: Vec<f64>,
    pub points: Vec<[f64; 3]>,
    pub texts: Vec<String>,
    /// State 0 is the root (the mission); the others follow in depth-first order.
    pub states: Vec<State>,
    /// Child lists of compound states, as ranges into this table (state indices).
    pub children: Vec<u32>,
    pub conditions: Vec<Condition>,
    /// Guards (of states and events) as ranges into this table (condition indices).
    pub guards: Vec<u32>,
    /// Entry and exit effects, as ranges into this table.
    pub effects: Vec<Effect>,
    pub calls: Vec<Call>,
    /// Arguments of calls, as ranges into this table.
    pub arguments: Vec<Argument>,
    /// Handler bodies, as ranges into this table (call indices).
    pub body_calls: Vec<u32>,
    /// In priority order.
    pub events: Vec<Event>,
    /// How many memory labels the mission has.
    pub labels: u32,
    /// Names and source locations; absent in a stripped program.
    pub debug: Option<Debug>,
}

/// A name the vehicle binds: its CRC-32, which is all a stripped program keeps, and its text
/// when the program has its debug section.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Name {
    pub hash: u32,
    pub text: Option<String>,
}

impl Name {
    pub fn new(text: &str) -> Name {
        Name {
            hash: Name::hash_of(text),
            text: Some(text.to_string()),
        }
    }

    /// The CRC-32 (IEEE) of the name's UTF-8 bytes.
    pub fn hash_of(text: &str) -> u32 {
        crc32fast::hash(text.as_bytes())
    }

    pub fn is(&self, text: &str) -> bool {
        self.hash == Name::hash_of(text)
    }

    /// [`Name::is`], or equal but for ASCII case when the text is known (a script's words).
    pub fn matches(&self, word: &str) -> bool {
        self.is(word)
            || self
                .text
                .as_ref()
                .is_some_and(|t| t.eq_ignore_ascii_case(word))
    }
}

impl From<&str> for Name {
    fn from(text: &str) -> Name {
        Name::new(text)
    }
}

/// The names' texts (or hashes) with `separator` between them.
pub fn join(names: &[Name], separator: &str) -> String {
    let texts: Vec<String> = names.iter().map(Name::to_string).collect();
    texts.join(separator)
}

impl std::fmt::Display for Name {
    /// The text, or `#` and the hash in hex when the name was stripped.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.text {
            Some(text) => f.write_str(text),
            None => write!(f, "#{:08x}", self.hash),
        }
    }
}

/// The names the program uses, in the order its indices count them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Vocabulary {
    pub actions: Vec<Action>,
    pub skills: Vec<Name>,
    pub parameters: Vec<Parameter>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Action {
    pub name: Name,
    /// What it does physically: a vehicle binds the action by this, never by its name.
    pub behavior: Behavior,
    pub arguments: Vec<ArgumentDef>,
}

impl Action {
    /// Whether it commands the vehicle: false for a memorizing action, which an event performs
    /// at once without preempting the running action (`docs/semantics.md` S9a).
    pub fn commands_vehicle(&self) -> bool {
        self.behavior.commands_vehicle()
    }

    /// The index of the argument playing `role` in the behaviour, if any.
    pub fn argument_for(&self, role: Role) -> Option<u32> {
        self.arguments
            .iter()
            .position(|a| a.role == role)
            .map(|i| i as u32)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct ArgumentDef {
    pub name: Name,
    /// A label given to this argument is written when the action is done (MEMORIZE_POINT).
    pub writes_label: bool,
    /// What it means to the action's behaviour.
    pub role: Role,
    /// For enumeration arguments, the words by index.
    pub values: Vec<Name>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum ParamType {
    Number = 0,
    Set = 1,
    Enum = 2,
    Bool = 3,
    Task = 4,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Source {
    Vehicle = 0,
    CurrentTask = 1,
    ActionOutcome = 2,
    ActionFailure = 3,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: Name,
    pub ty: ParamType,
    pub source: Source,
    /// The skill (index into `Vocabulary::skills`) whose activity feeds it, or [`NONE`].
    pub skill: u32,
    /// For enumerations, the words by index (for `action_outcome`: `success` and `failure`).
    pub values: Vec<Name>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StateKind {
    /// Children (state indices) in `Program::children`.
    Compound(Range),
    /// The call in `Program::calls`.
    Leaf(u32),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct State {
    /// [`NONE`] for the root.
    pub parent: u32,
    pub kind: StateKind,
    /// The sequence transition: the next sibling, or [`NONE`] for a last child.
    pub next: u32,
    /// At least 1.
    pub repeat: u32,
    pub guard: Range,
    pub entry: Range,
    pub exit: Range,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Comparison {
    Equal = 0,
    NotEqual = 1,
    Less = 2,
    LessOrEqual = 3,
    Greater = 4,
    GreaterOrEqual = 5,
    Includes = 6,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// Index into `Program::numbers`.
    Number(u32),
    /// Index into the parameter's `values`.
    Enum(u32),
    Bool(bool),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Condition {
    Compare {
        parameter: u32,
        comparison: Comparison,
        value: Value,
    },
    Known {
        label: u32,
        known: bool,
    },
    /// The state is on the active path (negated: is not).
    InState {
        state: u32,
        negated: bool,
    },
    Const(bool),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Effect {
    /// Skill indices.
    SkillOn(u32),
    SkillOff(u32),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Call {
    /// Index into `Vocabulary::actions`.
    pub action: u32,
    pub arguments: Range,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Argument {
    /// Index into the action's `arguments`.
    pub index: u32,
    pub value: ArgValue,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArgValue {
    /// Index into `Program::numbers`.
    Number(u32),
    /// Index into `Program::points`.
    Point(u32),
    /// Index into the argument's `values`.
    Enum(u32),
    Bool(bool),
    /// Index into `Program::texts`.
    Text(u32),
    /// A memory label.
    Label(u32),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Outcome {
    Completed = 0,
    Aborted = 1,
    Failed = 2,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    Next,
    Continue,
    /// A state, or [`NONE`] for the interrupted leaf.
    Repeat(u32),
    Abort(u32),
    Jump(u32),
    End(Outcome),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Event {
    /// The state while which the event is live.
    pub scope: u32,
    pub guard: Range,
    /// Calls in `Program::body_calls`.
    pub body: Range,
    pub termination: Termination,
}

/// What a stripped program loses: names and where each thing was written.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Debug {
    /// The mission file's name as given to the compiler.
    pub file: String,
    pub mission: String,
    /// By source task index: the task's path (`a/b/c`).
    pub task_paths: Vec<String>,
    /// By state: the innermost source task it stands for ([`NONE`] for the root).
    pub state_tasks: Vec<u32>,
    /// By event index.
    pub event_names: Vec<String>,
    pub labels: Vec<String>,
    /// By state, call, condition and event index: where it was written.
    pub state_locations: Vec<Location>,
    pub call_locations: Vec<Location>,
    pub condition_locations: Vec<Location>,
    pub event_locations: Vec<Location>,
}

impl Debug {
    /// The path of the innermost task state `s` stands for, if it stands for one.
    pub fn task_of(&self, s: u32) -> Option<&str> {
        let task = *self.state_tasks.get(s as usize)?;
        self.task_paths.get(task as usize).map(String::as_str)
    }
}

/// A line and column in the mission file, both from 1 (columns in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Location {
    pub line: u32,
    pub column: u32,
}

/// Binding by name: how a vehicle finds, once at load time, the indices of the names it knows.
/// They compare hashes, so they work on a stripped program too (the verifier makes the hashes
/// of each list distinct).
impl Vocabulary {
    /// Every name, in the order the binary format stores them: each action, then its arguments
    /// each followed by its words; the skills; each parameter followed by its words.
    pub fn names(&self) -> impl Iterator<Item = &Name> {
        let actions = self.actions.iter().flat_map(|a| {
            std::iter::once(&a.name).chain(
                a.arguments
                    .iter()
                    .flat_map(|arg| std::iter::once(&arg.name).chain(&arg.values)),
            )
        });
        let parameters = self
            .parameters
            .iter()
            .flat_map(|p| std::iter::once(&p.name).chain(&p.values));
        actions.chain(&self.skills).chain(parameters)
    }

    /// [`Vocabulary::names`], to change them.
    pub fn names_mut(&mut self) -> impl Iterator<Item = &mut Name> {
        let actions = self.actions.iter_mut().flat_map(|a| {
            std::iter::once(&mut a.name).chain(
                a.arguments
                    .iter_mut()
                    .flat_map(|arg| std::iter::once(&mut arg.name).chain(&mut arg.values)),
            )
        });
        let parameters = self
            .parameters
            .iter_mut()
            .flat_map(|p| std::iter::once(&mut p.name).chain(&mut p.values));
        actions.chain(&mut self.skills).chain(parameters)
    }

    pub fn action(&self, name: &str) -> Option<u32> {
        position(self.actions.iter().map(|a| &a.name), name)
    }

    pub fn skill(&self, name: &str) -> Option<u32> {
        position(self.skills.iter(), name)
    }

    pub fn parameter(&self, name: &str) -> Option<u32> {
        position(self.parameters.iter().map(|p| &p.name), name)
    }
}

impl Action {
    /// The index of the argument called `name` in [`Action::arguments`].
    pub fn argument(&self, name: &str) -> Option<u32> {
        position(self.arguments.iter().map(|a| &a.name), name)
    }
}

impl ArgumentDef {
    /// The index of the enumeration word `word` in [`ArgumentDef::values`].
    pub fn value(&self, word: &str) -> Option<u32> {
        position(self.values.iter(), word)
    }
}

impl Parameter {
    /// The index of the enumeration word `word` in [`Parameter::values`].
    pub fn value(&self, word: &str) -> Option<u32> {
        position(self.values.iter(), word)
    }
}

fn position<'a>(mut names: impl Iterator<Item = &'a Name>, name: &str) -> Option<u32> {
    let hash = Name::hash_of(name);
    names.position(|n| n.hash == hash).map(|i| i as u32)
}
