//! The actions carried out: each request becomes a task (`task`) that the vehicle works at tick
//! by tick (`work`) until it is done or fails for a physical reason (`docs/simulator.md` lists
//! them); its motions are first put to the checks in flight (`steps`). A failure found at the
//! request is reported at the next status read, like any other. An action works on the parts of
//! the simulator it is lent for the call (`Parts`).

mod steps;
mod task;
mod work;

use crate::binding::Names;
use crate::body::Body;
use crate::clock::ticks;
use crate::faults::Faults;
use crate::notes::Notes;
use crate::skills::Switches;
use crate::surroundings::Surroundings;
use std::sync::Arc;
use task::Task;
use tml_runtime::behavior::Behavior;
use tml_runtime::vm::{CallRef, Status};
use tml_vehicle::feasibility::Limits;

/// PICK_UP_ITEM reaches this far beyond the recognition footprint, m: a point memorized when an
/// item came into the footprint is reached only to within the arrival tolerance.
const PICK_REACH: f64 = 0.1;
/// Picking up and dropping take these times, s.
const PICK_TIME: f64 = 1.0;
const DROP_TIME: f64 = 0.5;
/// STABILIZE: steady below `ARRIVE_SPEED` for this long, s, or done anyway after `STABILIZE_MAX`.
const STEADY_TIME: f64 = 0.5;

/// The simulator's parts an action works on, lent for one call.
pub(crate) struct Parts<'a> {
    pub tick: u64,
    pub names: &'a Names,
    pub body: &'a mut Body,
    pub around: &'a mut Surroundings,
    pub notes: &'a mut Notes,
    /// The checks in flight's limits; `None` when they are off.
    pub checks: Option<&'a Limits>,
    /// What the checks read of the battery and the skills.
    pub battery: f64,
    pub skills: &'a Switches,
}

impl Parts<'_> {
    fn note(&mut self, text: String) {
        self.notes.add(self.tick, text);
    }

    fn avoid(&self) -> bool {
        self.skills.is_on(self.names.skills.avoid)
    }

    fn fail(&self, why: &str) -> Failure {
        Failure {
            reason: self.names.general,
            why: why.to_string(),
        }
    }
}

/// The action running, or how the last one ended.
#[derive(Debug, Clone)]
pub(crate) struct Actions {
    running: Option<Running>,
    /// What `status` says when nothing runs.
    last: Status,
}

#[derive(Debug, Clone)]
struct Running {
    name: Arc<str>,
    started: u64,
    /// Set once it ended; reported at the next status read.
    outcome: Option<Status>,
    task: Task,
    /// Whether `action_timeout` applies.
    timed: bool,
}

/// Why an action cannot go on, with the reason word's index.
struct Failure {
    reason: u32,
    why: String,
}

impl Actions {
    pub(crate) fn new() -> Actions {
        Actions {
            running: None,
            last: Status::Done,
        }
    }

    /// Starts what `call` asks, in place of any action running. `down`: the flight has ended;
    /// `faults` may hold a failure armed for it.
    pub(crate) fn request(
        &mut self,
        call: CallRef<'_>,
        down: bool,
        faults: &mut Faults,
        mut p: Parts<'_>,
    ) {
        let action = call.action() as usize;
        let names = p.names;
        let Some(bound) = names.actions.get(action).and_then(Option::as_ref) else {
            p.note("an action the simulator does not know fails".into());
            self.running = Some(Running {
                name: "?".into(),
                started: p.tick,
                outcome: Some(Status::Failed(names.general)),
                task: Task::Instant,
                timed: false,
            });
            return;
        };
        let mut run = Running {
            name: bound.name.clone(),
            started: p.tick,
            outcome: None,
            task: Task::Instant,
            timed: !matches!(
                bound.kind,
                Behavior::Hover | Behavior::Explore | Behavior::Stabilize | Behavior::Memorize
            ),
        };
        let started = if down {
            Err(p.fail("the vehicle is down"))
        } else if let Some(armed) = faults.take_failure(action as u32) {
            Err(Failure {
                reason: armed.reason,
                why: format!("scripted fault: {}", armed.text),
            })
        } else {
            task::take_over(p.body, bound.kind);
            task::begin(bound, &call, &p).and_then(|task| steps::check(&task, &p).map(|()| task))
        };
        match started {
            Ok(task) => {
                task::engage(&task, p.body);
                run.task = task;
                run.outcome = match run.task {
                    Task::Instant => Some(Status::Done),
                    Task::Route(_) => outcome_of(&mut run, &mut p),
                    _ => None,
                };
            }
            Err(f) => {
                p.note(format!("{} fails: {}", bound.name, f.why));
                run.outcome = Some(Status::Failed(f.reason));
            }
        }
        self.running = Some(run);
    }

    /// Drops the action running; the vehicle holds where it can stop.
    pub(crate) fn cancel(&mut self, body: &mut Body) {
        self.running = None;
        body.level_off();
        body.hold_here();
    }

    /// The running action's status; once it ended, its outcome, reported once.
    pub(crate) fn status(&mut self) -> Status {
        match &self.running {
            Some(run) => match run.outcome {
                Some(s) => {
                    self.last = s;
                    self.running = None;
                    s
                }
                None => Status::Running,
            },
            None => self.last,
        }
    }

    /// The flight ended: the action running fails with `reason` unless it already ended.
    pub(crate) fn interrupt(&mut self, reason: u32) {
        if let Some(run) = &mut self.running {
            run.outcome.get_or_insert(Status::Failed(reason));
        }
    }

    /// One tick of the running action, after the vehicle moved and sensed.
    pub(crate) fn advance(&mut self, mut p: Parts<'_>) {
        let Some(run) = &mut self.running else {
            return;
        };
        if run.outcome.is_some() {
            return;
        }
        let limit = ticks(p.around.world().vehicle.action_timeout);
        run.outcome = if run.timed && p.tick - run.started > limit {
            p.note(format!("{} fails: timed out", run.name));
            p.body.hold_here();
            Some(Status::Failed(p.names.timeout))
        } else {
            outcome_of(run, &mut p)
        };
    }

    /// Obstacle `obstacle` appeared: a planned leg being flown is planned again from here.
    pub(crate) fn replan(&mut self, obstacle: &str, mut p: Parts<'_>) {
        if let Some(run) = &mut self.running {
            work::replan(run, obstacle, &mut p);
        }
    }
}

/// Works at the task for a tick: its outcome once it ended.
fn outcome_of(run: &mut Running, p: &mut Parts<'_>) -> Option<Status> {
    match work::work(run, p) {
        Ok(done) => done.then_some(Status::Done),
        Err(f) => {
            p.note(format!("{} fails: {}", run.name, f.why));
            p.body.hold_here();
            Some(Status::Failed(f.reason))
        }
    }
}
