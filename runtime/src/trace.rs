//! The trace of a run: the VM's events as JSON lines, one per event, with the simulated time,
//! the task by its path, the vehicle's position and battery. The format is `docs/script.md`'s
//! section "The trace", which `tmlrt --trace` writes against the scripted vehicle and the
//! simulator alike; against the simulator the run also writes `sample` lines of the vehicle's
//! state ([`Tracer::sample`]) and `note` lines of what it noted ([`Tracer::note`]).
//!
//! A [`Tracer`] is a flight's [`Observer`]: the VM's events and the vehicle's requests and
//! cancellations both reach it, so a cancelled action's end sits where the VM gave it up. Names
//! come from the program's vocabulary and debug section; a stripped program's tasks, events and
//! labels are written `#N`. Times are rounded to 10^-9 s, positions, batteries and points to
//! 10^-6 ([`round`]), so that a trace reads the same on every machine.

use crate::Program;
use crate::flight::{Finish, Observer, Stepped, VehicleFault};
use crate::program::{ArgValue, NONE, Name, Outcome};
use crate::vm::{By, CallRef, Status, VmEvent};
use serde::Serialize;
use serde_json::{Map, Value as Json};
use std::convert::Infallible;
use std::io::Write;

/// The vehicle's state during a step: the same for every event of it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Here {
    pub step: u64,
    pub t: f64,
    pub pos: [f64; 3],
    pub battery: Option<f64>,
}

impl Here {
    pub fn of(vehicle: &impl Stepped) -> Here {
        Here {
            step: vehicle.step(),
            t: vehicle.time(),
            pos: vehicle.here(),
            battery: vehicle.battery(),
        }
    }
}

/// What a `sample` line shows beyond [`Here`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleState<'a> {
    pub vel: [f64; 3],
    pub yaw: f64,
    pub mode: &'a str,
    /// The carried item's name.
    pub carrying: Option<&'a str>,
    /// Where the vehicle believes it is, when that is not where it is.
    pub estimate: Option<[f64; 3]>,
}

/// `x` to the nearest `1 / scale`, without a negative zero.
pub fn round(x: f64, scale: f64) -> f64 {
    let r = (x * scale).round() / scale;
    if r == 0.0 { 0.0 } else { r }
}

/// The names a run shows, from the program's debug section, `#N` without one.
#[derive(Debug, Clone, Copy)]
pub struct Names<'p> {
    program: &'p Program,
}

impl<'p> Names<'p> {
    pub fn new(program: &'p Program) -> Self {
        Names { program }
    }

    pub fn program(&self) -> &'p Program {
        self.program
    }

    /// The mission's name; `None` when the program is stripped.
    pub fn mission(&self) -> Option<&'p str> {
        self.program.debug.as_ref().map(|d| d.mission.as_str())
    }

    /// A source task's path; `None` for [`NONE`], the mission itself.
    pub fn task(&self, task: u32) -> Option<String> {
        if task == NONE {
            return None;
        }
        Some(
            self.program
                .debug
                .as_ref()
                .and_then(|d| d.task_paths.get(task as usize).cloned())
                .unwrap_or_else(|| format!("#{task}")),
        )
    }

    /// The task of a state (index into `Program::states`), `state N` without a debug section;
    /// `None` for the root.
    pub fn state_task(&self, state: u32) -> Option<String> {
        match self.program.debug.as_ref() {
            Some(debug) => self.task(*debug.state_tasks.get(state as usize)?),
            None if state == 0 => None,
            None => Some(format!("state {state}")),
        }
    }

    pub fn event(&self, event: u32) -> String {
        self.program
            .debug
            .as_ref()
            .and_then(|d| d.event_names.get(event as usize).cloned())
            .unwrap_or_else(|| format!("#{event}"))
    }

    pub fn label(&self, label: u32) -> String {
        self.program
            .debug
            .as_ref()
            .and_then(|d| d.labels.get(label as usize).cloned())
            .unwrap_or_else(|| format!("#{label}"))
    }
}

/// Writes a run's JSON lines into memory; [`Tracer::flush`] hands them on.
pub struct Tracer<'p> {
    names: Names<'p>,
    /// JSON lines not yet written.
    out: Vec<u8>,
    /// The last `action_start` line, held until the vehicle is asked to run it: the action it
    /// replaces is cancelled first, and its end comes before.
    pending: Vec<u8>,
    here: Here,
    /// Active states, root first.
    stack: Vec<u32>,
    /// By call: who requested it last.
    by: Vec<By>,
    /// The call the vehicle runs.
    running: u32,
    /// By label: the point memorized.
    points: Vec<Option<[f64; 3]>>,
    /// The reason word of the failure the vehicle just reported.
    reason: String,
}

#[derive(Serialize)]
struct Line<'a> {
    t: f64,
    step: u64,
    kind: &'a str,
    task: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    mission: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    run: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    action: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    call: Option<u32>,
    /// The event whose handler requested the action.
    #[serde(skip_serializing_if = "Option::is_none")]
    event: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    args: Option<Json>,
    #[serde(skip_serializing_if = "Option::is_none")]
    outcome: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    skill: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    label: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    point: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    status: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    fault: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    text: Option<&'a str>,
    pos: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    battery: Option<f64>,
}

impl<'a> Line<'a> {
    fn new(here: Here, kind: &'a str, task: Option<String>) -> Self {
        Line {
            t: round(here.t, 1e9),
            step: here.step,
            kind,
            task,
            mission: None,
            run: None,
            action: None,
            call: None,
            event: None,
            args: None,
            outcome: None,
            reason: None,
            skill: None,
            name: None,
            label: None,
            point: None,
            status: None,
            fault: None,
            text: None,
            pos: here.pos.map(|x| round(x, 1e6)),
            battery: here.battery.map(|x| round(x, 1e6)),
        }
    }
}

#[derive(Serialize)]
struct SampleLine<'a> {
    t: f64,
    step: u64,
    kind: &'a str,
    task: Option<String>,
    pos: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    estimate: Option<[f64; 3]>,
    vel: [f64; 3],
    yaw: f64,
    mode: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    battery: Option<f64>,
    carrying: Option<&'a str>,
}

impl<'p> Tracer<'p> {
    pub fn new(program: &'p Program) -> Self {
        Tracer {
            names: Names::new(program),
            out: Vec::new(),
            pending: Vec::new(),
            here: Here::default(),
            stack: Vec::new(),
            by: vec![By::Task(NONE); program.calls.len()],
            running: NONE,
            points: vec![None; program.labels as usize],
            reason: String::new(),
        }
    }

    pub fn names(&self) -> Names<'p> {
        self.names
    }

    /// The vehicle's state for the lines that follow.
    pub fn here(&self) -> Here {
        self.here
    }

    /// A step begins with the vehicle there; step 0 writes `mission_start`.
    pub fn begin(&mut self, here: Here) {
        self.here = here;
        if here.step == 0 {
            let mut line = Line::new(here, "mission_start", None);
            line.mission = self.names.mission();
            self.write(&line);
        }
    }

    /// The reason word of the failure the vehicle is reporting (written with its `action_end`).
    pub fn set_reason(&mut self, reason: &str) {
        self.reason.clear();
        self.reason.push_str(reason);
    }

    fn write<T: Serialize>(&mut self, line: &T) {
        self.settle();
        // Serializing plain data into memory cannot fail.
        let _ = serde_json::to_writer(&mut self.out, line);
        self.out.push(b'\n');
    }

    /// Writes the held `action_start` line.
    fn settle(&mut self) {
        self.out.append(&mut self.pending);
    }

    /// The innermost active task.
    fn current(&self) -> Option<String> {
        self.stack.last().and_then(|&s| self.names.state_task(s))
    }

    /// An action's line: its name, and the event when a handler requested it.
    fn action_line(&self, kind: &'static str, call: u32) -> Line<'p> {
        let by = self.by[call as usize];
        let task = match by {
            By::Task(state) => self.names.state_task(state),
            By::Event(_) => self.current(),
        };
        let mut line = Line::new(self.here, kind, task);
        let program = self.names.program();
        let action = program.calls[call as usize].action;
        line.action = Some(program.vocabulary.actions[action as usize].name.to_string());
        line.call = Some(call);
        if let By::Event(e) = by {
            line.event = Some(self.names.event(e));
        }
        line
    }

    /// The vehicle is asked to run a call.
    pub fn requested(&mut self, call: u32) {
        self.running = call;
        self.settle();
    }

    /// The vehicle gave up the running action: its end is written before the held request.
    pub fn cancelled(&mut self) {
        let call = std::mem::replace(&mut self.running, NONE);
        if call != NONE {
            let mut line = self.action_line("action_end", call);
            line.outcome = Some("cancelled");
            let pending = std::mem::take(&mut self.pending);
            self.write(&line);
            self.pending = pending;
        }
    }

    /// One of the VM's events; the run's end is [`Tracer::end`]'s.
    pub fn event(&mut self, event: VmEvent<'_>) {
        let here = self.here;
        match event {
            VmEvent::Request { call, by, .. } => {
                self.by[call as usize] = by;
                let mut line = self.action_line("action_start", call);
                line.args = Some(self.arguments(call));
                self.settle();
                let _ = serde_json::to_writer(&mut self.pending, &line);
                self.pending.push(b'\n');
            }
            VmEvent::ActionEnd { call, status } => {
                if self.running == call {
                    self.running = NONE;
                }
                let mut line = self.action_line("action_end", call);
                let reason = std::mem::take(&mut self.reason);
                match status {
                    Status::Failed(_) => {
                        line.outcome = Some("failed");
                        line.reason = Some(&reason);
                    }
                    Status::Done | Status::Running => line.outcome = Some("done"),
                }
                self.write(&line);
            }
            VmEvent::Fire { event } => {
                let mut line = Line::new(here, "event", self.current());
                line.name = Some(self.names.event(event));
                self.write(&line);
            }
            VmEvent::TaskEnter { state, run } => {
                self.stack.push(state);
                let mut line = Line::new(here, "task_enter", self.names.state_task(state));
                line.run = Some(run);
                self.write(&line);
            }
            VmEvent::TaskExit { state } => {
                if self.stack.last() == Some(&state) {
                    self.stack.pop();
                }
                self.write(&Line::new(here, "task_exit", self.names.state_task(state)));
            }
            VmEvent::TaskSkip { state } => {
                self.write(&Line::new(here, "task_skip", self.names.state_task(state)));
            }
            VmEvent::Skill { skill, on } => {
                let kind = if on { "skill_on" } else { "skill_off" };
                let mut line = Line::new(here, kind, self.current());
                line.skill = self
                    .names
                    .program()
                    .vocabulary
                    .skills
                    .get(skill as usize)
                    .map(Name::to_string);
                self.write(&line);
            }
            VmEvent::Memorize { label, point } => {
                if let Some(p) = self.points.get_mut(label as usize) {
                    *p = Some(point);
                }
                let mut line = Line::new(here, "memorize", self.current());
                line.label = Some(self.names.label(label));
                line.point = Some(point.map(|x| round(x, 1e6)));
                self.write(&line);
            }
            VmEvent::End { .. } => {}
        }
    }

    /// The run's last line: how it ended, with why the vehicle stopped when it did.
    pub fn end(&mut self, finish: Finish, reason: Option<&str>) {
        let mut line = Line::new(self.here, "mission_end", None);
        line.reason = reason;
        line.status = Some(match finish {
            Finish::Outcome(Outcome::Completed) => "completed",
            Finish::Outcome(Outcome::Aborted) => "aborted",
            Finish::Outcome(Outcome::Failed)
            | Finish::Budget
            | Finish::StepLimit
            | Finish::TimeLimit
            | Finish::Vehicle(_) => "failed",
        });
        line.fault = match finish {
            Finish::Budget => Some("budget"),
            Finish::StepLimit => Some("step_limit"),
            Finish::TimeLimit => Some("time_limit"),
            Finish::Vehicle(VehicleFault::Collision) => Some("collision"),
            Finish::Vehicle(VehicleFault::BatteryEmpty) => Some("battery_empty"),
            Finish::Outcome(_) => None,
        };
        self.write(&line);
    }

    /// A `note` line: something the vehicle noted, with its own time.
    pub fn note(&mut self, t: f64, text: &str) {
        let mut line = Line::new(Here { t, ..self.here }, "note", self.current());
        line.text = Some(text);
        self.write(&line);
    }

    /// A `sample` line: the vehicle's state now.
    pub fn sample(&mut self, state: &SampleState<'_>) {
        let line = SampleLine {
            t: round(self.here.t, 1e9),
            step: self.here.step,
            kind: "sample",
            task: self.current(),
            pos: self.here.pos.map(|x| round(x, 1e6)),
            estimate: state.estimate.map(|p| p.map(|x| round(x, 1e6))),
            vel: state.vel.map(|x| round(x, 1e6)),
            yaw: round(state.yaw, 1e6),
            mode: state.mode,
            battery: self.here.battery.map(|x| round(x, 1e6)),
            carrying: state.carrying,
        };
        self.write(&line);
    }

    /// A call's arguments by name, labels with the point they hold now.
    fn arguments(&self, call: u32) -> Json {
        let p = self.names.program();
        let record = p.calls[call as usize];
        let def = &p.vocabulary.actions[record.action as usize];
        let point = |x: [f64; 3]| Json::from(x.map(|c| round(c, 1e6)).to_vec());
        let mut args = Map::new();
        for a in &p.arguments[record.arguments.indices()] {
            let arg = &def.arguments[a.index as usize];
            let value = match a.value {
                ArgValue::Number(i) => Json::from(p.numbers[i as usize]),
                ArgValue::Point(i) => point(p.points[i as usize]),
                ArgValue::Enum(v) => Json::from(arg.values[v as usize].to_string()),
                ArgValue::Bool(b) => Json::from(b),
                ArgValue::Text(i) => Json::from(p.texts[i as usize].as_str()),
                ArgValue::Label(l) => {
                    let mut label = Map::new();
                    label.insert("label".into(), Json::from(self.names.label(l)));
                    let known = self.points.get(l as usize).copied().flatten();
                    label.insert("point".into(), known.map_or(Json::Null, point));
                    Json::Object(label)
                }
            };
            args.insert(arg.name.to_string(), value);
        }
        Json::Object(args)
    }

    /// Writes the lines gathered so far (a held `action_start` included).
    pub fn flush(&mut self, to: &mut dyn Write) -> std::io::Result<()> {
        self.settle();
        to.write_all(&self.out)?;
        self.out.clear();
        Ok(())
    }
}

/// The trace of a flight, failure reasons left empty (the caller knows the vehicle's words:
/// [`Tracer::set_reason`]).
impl<V: Stepped> Observer<V> for Tracer<'_> {
    type Error = Infallible;

    fn begin(&mut self, vehicle: &mut V) -> Result<(), Infallible> {
        Tracer::begin(self, Here::of(vehicle));
        Ok(())
    }

    fn event(&mut self, _: u64, event: VmEvent<'_>) {
        Tracer::event(self, event);
    }

    fn request(&mut self, call: CallRef<'_>) {
        self.requested(call.call());
    }

    fn cancel(&mut self) {
        self.cancelled();
    }

    fn end(&mut self, vehicle: &mut V, finish: Finish) -> Result<(), Infallible> {
        let reason = match finish {
            Finish::Vehicle(_) => vehicle.fault().map(|s| s.message),
            Finish::Outcome(_) | Finish::Budget | Finish::StepLimit | Finish::TimeLimit => None,
        };
        Tracer::end(self, finish, reason);
        Ok(())
    }
}
