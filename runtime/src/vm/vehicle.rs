//! The VM's one window on the world: the [`Vehicle`] trait, and the borrowed views it is given
//! ([`CallRef`], [`ArgRef`]) and gives back ([`ParamRef`], [`Status`]). Everything is by index
//! into the program's vocabulary, so that the vehicle binds names once, at load time, and a step
//! neither allocates nor compares strings.

use crate::behavior::Behavior;
use crate::program::{ArgValue, Call, Program};

/// The status of the action the vehicle is running, as it reports it at a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Running,
    Done,
    /// Failed, with the reason as an index into the `values` of the program's
    /// [`crate::program::Source::ActionFailure`] parameter (`ACTION_FAILURE`: `timeout`,
    /// `general`), or [`NONE`] for a reason it does not list (the parameter then has no value,
    /// `docs/semantics.md` S6d).
    Failed(u32),
}

/// A parameter's value at this step, borrowed from the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamRef<'a> {
    Number(f64),
    /// Sorted, without duplicates (`equal v` holds only for exactly `[v]`, S6c).
    Set(&'a [f64]),
    /// Index into the parameter's `values`.
    Enum(u32),
    Bool(bool),
}

/// What the VM drives: a simulator, a real vehicle's executive, or a script in tests.
///
/// The VM calls it only from [`crate::vm::Machine::step`], and a step must see one consistent
/// observation: [`Vehicle::status`] is read once per step from step 1 on (never at step 0, when
/// nothing runs yet), [`Vehicle::parameter`] any number of times, and both must describe the same
/// instant. Whoever drives the machine advances the vehicle between steps.
///
/// Exactly one action runs at a time: the last one requested. The VM calls [`Vehicle::cancel`]
/// before a request that replaces an action the vehicle has not reported finished (a handler's
/// action preempting the task's, a termination moving on while the task's action still runs),
/// and when the mission ends with one running; so `request` is only ever called with nothing
/// running. Actions that do not command the vehicle (`Action::commands_vehicle` false:
/// MEMORIZE_POINT) are requested of the vehicle only by the task tree; in an event handler the
/// VM performs them itself at once (S9a), reading [`Vehicle::position`].
pub trait Vehicle {
    /// Starts an action. Its status is read from the next step on.
    fn request(&mut self, call: CallRef<'_>);

    /// Gives up the running action (it will not be asked for its status again).
    fn cancel(&mut self);

    /// The status of the last action requested, at this step.
    fn status(&mut self) -> Status;

    /// Switches a skill (index into `Vocabulary::skills`) on or off. Called when the first
    /// active task listing it is entered and when the last one is left (S4), never twice in a
    /// row with the same value for one skill.
    fn set_skill(&mut self, skill: u32, on: bool);

    /// A vehicle parameter's value at this step (index into `Vocabulary::parameters`), or `None`
    /// when it has none. Only parameters whose source is `Source::Vehicle` are asked for, and
    /// only while the skill feeding them (if any) is on.
    fn parameter(&self, parameter: u32) -> Option<ParamRef<'_>>;

    /// Where the vehicle is now, for the memory actions (MEMORIZE_POINT writes it to a label
    /// when it is done, S5, S9a).
    fn position(&mut self) -> [f64; 3];

    /// The behaviours this vehicle can carry out. Whoever starts a flight refuses, before it,
    /// a program with an action of any other ([`crate::behavior::refuse_unsupported`]).
    fn behaviors(&self) -> &[Behavior];
}

/// An action call with its arguments resolved: constants looked up, labels read from memory.
#[derive(Clone, Copy)]
pub struct CallRef<'a> {
    program: &'a Program,
    call: u32,
    points: &'a [Option<[f64; 3]>],
}

impl<'a> CallRef<'a> {
    pub(crate) fn new(program: &'a Program, call: u32, points: &'a [Option<[f64; 3]>]) -> Self {
        CallRef {
            program,
            call,
            points,
        }
    }

    /// The call's index in `Program::calls`.
    pub fn call(&self) -> u32 {
        self.call
    }

    /// The action: an index into `Vocabulary::actions`.
    pub fn action(&self) -> u32 {
        self.record().action
    }

    /// The arguments as written (the vehicle supplies defaults): (index into the action's
    /// `arguments`, value).
    pub fn arguments(&self) -> impl ExactSizeIterator<Item = (u32, ArgRef<'a>)> + 'a {
        let program = self.program;
        let points = self.points;
        program.arguments[self.record().arguments.indices()]
            .iter()
            .map(move |a| {
                let value = match a.value {
                    ArgValue::Number(i) => ArgRef::Number(program.numbers[i as usize]),
                    ArgValue::Point(i) => ArgRef::Point(program.points[i as usize]),
                    ArgValue::Enum(v) => ArgRef::Enum(v),
                    ArgValue::Bool(b) => ArgRef::Bool(b),
                    ArgValue::Text(i) => ArgRef::Text(&program.texts[i as usize]),
                    ArgValue::Label(label) => ArgRef::Label {
                        label,
                        point: points[label as usize],
                    },
                };
                (a.index, value)
            })
    }

    fn record(&self) -> &'a Call {
        &self.program.calls[self.call as usize]
    }
}

impl std::fmt::Debug for CallRef<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CallRef")
            .field("call", &self.call)
            .field("action", &self.action())
            .field("arguments", &self.arguments().collect::<Vec<_>>())
            .finish()
    }
}

/// One argument's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArgRef<'a> {
    Number(f64),
    Point([f64; 3]),
    /// Index into the argument's `values`.
    Enum(u32),
    Bool(bool),
    Text(&'a str),
    /// A memory label and the point memorized in it, `None` while it is unknown (for the label
    /// MEMORIZE_POINT writes, the point it held before, if any).
    Label {
        label: u32,
        point: Option<[f64; 3]>,
    },
}
