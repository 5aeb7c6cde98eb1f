//! The script played as a vehicle: the driver calls [`ScriptedVehicle::advance`] before each
//! step, which applies the parameter changes due, drains the battery and moves the vehicle along
//! its running action; the VM then sees one consistent observation for the whole step.

use super::motion;
use super::{Ending, NEVER, Reply, Script, Site, Value};
use crate::behavior::Behavior;
use crate::flight::Stepped;
use crate::program::NONE;
use crate::vm::{CallRef, ParamRef, Status, Vehicle};

/// An action the vehicle is running.
#[derive(Debug, Clone)]
struct Running {
    started: u64,
    reply: Reply,
    from: [f64; 3],
    to: Option<[f64; 3]>,
    turn: Option<f64>,
}

/// The scripted vehicle at one step of a run.
#[derive(Debug, Clone)]
pub struct ScriptedVehicle<'s> {
    script: &'s Script,
    step: u64,
    /// By vocabulary parameter.
    values: Vec<Option<Value>>,
    next_change: usize,
    /// The level and the step it was set at; None while unknown.
    battery: Option<(f64, u64)>,
    pos: [f64; 3],
    yaw: f64,
    running: Option<Running>,
    /// What `status` says when nothing runs: the last action's end.
    last: Status,
    /// The reason word of the last failure.
    reason: String,
    /// Per `[[request]]`: the requests matching it so far.
    counts: Vec<u64>,
}

impl<'s> ScriptedVehicle<'s> {
    pub(super) fn new(script: &'s Script) -> Self {
        let mut vehicle = ScriptedVehicle {
            script,
            step: 0,
            values: vec![None; script.parameters],
            next_change: 0,
            battery: Some((script.battery, 0)),
            pos: script.start,
            yaw: script.yaw,
            running: None,
            last: Status::Done,
            reason: String::new(),
            counts: vec![0; script.requests.len()],
        };
        vehicle.advance(0);
        vehicle
    }

    /// Moves time on to `step` (never back): the changes due apply, the battery drains and the
    /// vehicle moves.
    pub fn advance(&mut self, step: u64) {
        let script = self.script;
        self.step = self.step.max(step);
        while let Some(change) = script.changes.get(self.next_change) {
            if change.step > self.step {
                break;
            }
            self.next_change += 1;
            if Some(change.parameter) == script.battery_parameter {
                self.battery = match change.value {
                    Some(Value::Number(level)) => Some((level, change.step)),
                    _ => None,
                };
            } else {
                self.values[change.parameter as usize] = change.value.clone();
            }
        }
        if let (Some(p), Some(level)) = (script.battery_parameter, self.battery()) {
            self.values[p as usize] = Some(Value::Number(level));
        }
        if let Some(run) = &self.running
            && script.motion
            && run.reply.outcome == Ending::Done
            && let Some(to) = run.to
        {
            let fraction = if run.reply.steps == NEVER {
                0.0
            } else {
                (self.step - run.started) as f64 / run.reply.steps as f64
            };
            self.pos = motion::between(run.from, to, fraction);
        }
    }

    /// The step the vehicle is at.
    pub fn step(&self) -> u64 {
        self.step
    }

    /// The simulated time, in seconds.
    pub fn time(&self) -> f64 {
        self.script.time(self.step)
    }

    /// Where the vehicle is now.
    pub fn here(&self) -> [f64; 3] {
        self.pos
    }

    /// The heading, in degrees counter-clockwise from the x axis.
    pub fn yaw(&self) -> f64 {
        self.yaw
    }

    /// The battery's charge in percent, None when the script made it unknown.
    pub fn battery(&self) -> Option<f64> {
        let (level, since) = self.battery?;
        let drained = self.script.drain * self.script.time(self.step - since.min(self.step));
        Some((level - drained).max(0.0))
    }

    /// The reason word of the last failure the vehicle reported.
    pub fn failure_reason(&self) -> &str {
        &self.reason
    }

    /// How the request of a call is answered: the first `[[request]]` matching it (every
    /// matching one counts it), else its action's reply.
    fn reply(&mut self, call: u32, action: u32) -> Reply {
        let script = self.script;
        let site = script
            .sites
            .get(call as usize)
            .copied()
            .unwrap_or(Site::Unused);
        let base = script
            .actions
            .get(action as usize)
            .unwrap_or(&script.fallback);
        let mut chosen: Option<Reply> = None;
        for (o, count) in script.requests.iter().zip(self.counts.iter_mut()) {
            let task = o.task.is_none_or(|t| match site {
                Site::Task(task) => script.within(task, t),
                _ => false,
            });
            let event = o.event.is_none_or(|e| site == Site::Event(e));
            if o.action.is_some_and(|a| a != action) || !task || !event {
                continue;
            }
            *count += 1;
            if chosen.is_none() && o.nth.is_none_or(|n| n == *count) {
                chosen = Some(Reply {
                    steps: o.steps.unwrap_or(base.steps),
                    outcome: o.outcome.clone().unwrap_or_else(|| base.outcome.clone()),
                });
            }
        }
        chosen.unwrap_or_else(|| base.clone())
    }
}

impl Vehicle for ScriptedVehicle<'_> {
    fn request(&mut self, call: CallRef<'_>) {
        let action = call.action();
        let reply = self.reply(call.call(), action);
        let (to, turn) = match self.script.motions.get(action as usize) {
            Some(bound) => motion::target(
                bound,
                &call,
                self.pos,
                self.yaw,
                self.script.take_off_altitude,
            ),
            None => (None, None),
        };
        self.running = Some(Running {
            started: self.step,
            reply,
            from: self.pos,
            to,
            turn,
        });
    }

    fn cancel(&mut self) {
        self.running = None;
    }

    fn status(&mut self) -> Status {
        let Some(run) = &self.running else {
            return self.last;
        };
        if run.reply.steps == NEVER || self.step - run.started < run.reply.steps {
            return Status::Running;
        }
        self.last = match &run.reply.outcome {
            Ending::Done => {
                if self.script.motion {
                    if let Some(to) = run.to {
                        self.pos = to;
                    }
                    if let Some(turn) = run.turn {
                        self.yaw = turn;
                    }
                }
                Status::Done
            }
            Ending::Failed { reason, index } => {
                self.reason.clone_from(reason);
                Status::Failed(*index)
            }
        };
        self.running = None;
        self.last
    }

    fn set_skill(&mut self, _skill: u32, _on: bool) {}

    fn parameter(&self, parameter: u32) -> Option<ParamRef<'_>> {
        Some(match self.values.get(parameter as usize)?.as_ref()? {
            Value::Number(x) => ParamRef::Number(*x),
            Value::Set(items) => ParamRef::Set(items),
            Value::Enum(v) if *v != NONE => ParamRef::Enum(*v),
            Value::Enum(_) => return None,
            Value::Bool(b) => ParamRef::Bool(*b),
        })
    }

    fn position(&mut self) -> [f64; 3] {
        self.pos
    }

    /// All of them: the script answers every request, whatever it does.
    fn behaviors(&self) -> &[Behavior] {
        &Behavior::ALL
    }
}

impl Stepped for ScriptedVehicle<'_> {
    fn step(&self) -> u64 {
        self.step
    }

    fn next_step(&mut self) {
        self.advance(self.step + 1);
    }

    fn time(&self) -> f64 {
        ScriptedVehicle::time(self)
    }

    fn here(&self) -> [f64; 3] {
        self.pos
    }

    fn battery(&self) -> Option<f64> {
        ScriptedVehicle::battery(self)
    }
}
