//! What a run shows: the VM's events turned into JSON lines (one per event, with the simulated
//! time, the task by its path, the vehicle's position and battery) and counted for the summary.
//! Against the simulator the run also writes `sample` lines of the vehicle's state and `note`
//! lines of what the simulator noted.
//!
//! The sink and the vehicle's wrapper both report here, so a cancelled action's end sits where
//! the VM gave it up. Names come from the program's vocabulary and debug section; a stripped
//! program's tasks, events and labels are written `#N`.

use super::num;
use serde::Serialize;
use serde_json::{Map, Value as Json};
use std::io::Write;
use tml_runtime::Program;
use tml_runtime::program::{ArgValue, NONE, Name, Outcome};
use tml_runtime::vm::{By, End, Fault, Status, VmEvent};

/// The vehicle's state during a step: the same for every event of it.
#[derive(Clone, Copy, Default)]
pub struct Here {
    pub step: u64,
    pub t: f64,
    pub pos: [f64; 3],
    pub battery: Option<f64>,
}

/// How the run ended, as the driver saw it.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Finish {
    Outcome(Outcome),
    Budget,
    StepLimit,
    /// The simulator stopped the flight: a crash or an empty battery.
    Vehicle(VehicleFault),
    /// The simulated time ran out before the mission ended.
    TimeLimit,
}

#[derive(Clone, Copy, PartialEq, Eq)]
pub enum VehicleFault {
    Collision,
    BatteryEmpty,
}

pub struct Tracer<'p> {
    program: &'p Program,
    /// JSON lines not yet written; None when no trace is wanted.
    pub out: Option<Vec<u8>>,
    /// The last `action_start` line, held until the vehicle is asked to run it: the action it
    /// replaces is cancelled first, and its end comes before.
    pending: Vec<u8>,
    pub here: Here,
    /// Active states, root first.
    stack: Vec<u32>,
    /// By call: who requested it last.
    by: Vec<By>,
    /// The call the vehicle runs.
    running: u32,
    /// By label: the point memorized.
    points: Vec<Option<[f64; 3]>>,
    /// The reason word of the failure the vehicle just reported.
    pub reason: String,
    pub requests: u64,
    pub failed: u64,
    pub cancelled: u64,
    /// Events fired, with the time.
    pub fired: Vec<(u32, f64)>,
    pub finish: Option<Finish>,
    /// Task entries, events, faults and failures as the progress summary shows them, not yet printed;
    /// None when no progress is wanted.
    pub progress: Option<String>,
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

/// What a `sample` line shows beyond [`Here`].
pub struct SampleState<'a> {
    pub vel: [f64; 3],
    pub yaw: f64,
    pub mode: &'a str,
    /// The carried item's name.
    pub carrying: Option<&'a str>,
    /// Where the vehicle believes it is, when that is not where it is.
    pub estimate: Option<[f64; 3]>,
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

/// `x` to the nearest `1 / scale`, without a negative zero.
pub fn round(x: f64, scale: f64) -> f64 {
    let r = (x * scale).round() / scale;
    if r == 0.0 { 0.0 } else { r }
}

impl<'p> Tracer<'p> {
    pub fn program(&self) -> &'p Program {
        self.program
    }

    pub fn new(program: &'p Program, trace: bool) -> Self {
        Tracer {
            program,
            out: trace.then(Vec::new),
            pending: Vec::new(),
            here: Here::default(),
            stack: Vec::new(),
            by: vec![By::Task(NONE); program.calls.len()],
            running: NONE,
            points: vec![None; program.labels as usize],
            reason: String::new(),
            requests: 0,
            failed: 0,
            cancelled: 0,
            fired: Vec::new(),
            finish: None,
            progress: None,
        }
    }

    /// A line of the progress summary: the time, then `text`.
    fn progress(&mut self, text: std::fmt::Arguments<'_>) {
        if let Some(p) = &mut self.progress {
            use std::fmt::Write as _;
            let _ = writeln!(p, "{:>9} s  {text}", format!("{:.2}", self.here.t));
        }
    }

    fn write(&mut self, line: &Line<'_>) {
        self.settle();
        if let Some(out) = &mut self.out {
            // Serializing plain data into memory cannot fail.
            let _ = serde_json::to_writer(&mut *out, line);
            out.push(b'\n');
        }
    }

    /// Writes the held `action_start` line.
    fn settle(&mut self) {
        if let Some(out) = &mut self.out {
            out.append(&mut self.pending);
        }
    }

    /// A source task's path, `#N` without a debug section.
    pub fn task_name(&self, task: u32) -> Option<String> {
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

    fn state_task(&self, state: u32) -> Option<String> {
        match self.program.debug.as_ref() {
            Some(debug) => self.task_name(*debug.state_tasks.get(state as usize)?),
            None if state == 0 => None,
            None => Some(format!("state {state}")),
        }
    }

    /// The innermost active task.
    fn current(&self) -> Option<String> {
        self.stack.last().and_then(|&s| self.state_task(s))
    }

    /// The summary's lines on what the mission did: the actions it requested and the events
    /// that fired, for both kinds of run.
    pub fn activity(&self) -> String {
        let mut s = format!(
            "actions requested: {} ({} failed, {} cancelled)\n",
            self.requests, self.failed, self.cancelled
        );
        let fired: Vec<String> = self
            .fired
            .iter()
            .map(|&(e, t)| format!("{} at {} s", self.event_name(e), num(t)))
            .collect();
        if fired.is_empty() {
            s += "events fired: 0\n";
        } else {
            s += &format!("events fired: {} ({})\n", fired.len(), fired.join(", "));
        }
        s
    }

    pub fn event_name(&self, event: u32) -> String {
        self.program
            .debug
            .as_ref()
            .and_then(|d| d.event_names.get(event as usize).cloned())
            .unwrap_or_else(|| format!("#{event}"))
    }

    fn label_name(&self, label: u32) -> String {
        self.program
            .debug
            .as_ref()
            .and_then(|d| d.labels.get(label as usize).cloned())
            .unwrap_or_else(|| format!("#{label}"))
    }

    pub fn mission_start(&mut self) {
        let mut line = Line::new(self.here, "mission_start", None);
        line.mission = self.program.debug.as_ref().map(|d| d.mission.as_str());
        self.write(&line);
    }

    /// An action's line: its name, and the event when a handler requested it.
    fn action_line(&self, kind: &'static str, call: u32) -> Line<'p> {
        let by = self.by[call as usize];
        let task = match by {
            By::Task(state) => self.state_task(state),
            By::Event(_) => self.current(),
        };
        let mut line = Line::new(self.here, kind, task);
        let action = self.program.calls[call as usize].action;
        line.action = Some(
            self.program.vocabulary.actions[action as usize]
                .name
                .to_string(),
        );
        line.call = Some(call);
        if let By::Event(e) = by {
            line.event = Some(self.event_name(e));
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
            self.cancelled += 1;
            let mut line = self.action_line("action_end", call);
            line.outcome = Some("cancelled");
            let pending = std::mem::take(&mut self.pending);
            self.write(&line);
            self.pending = pending;
        }
    }

    pub fn event(&mut self, event: VmEvent<'_>) {
        let here = self.here;
        match event {
            VmEvent::Request { call, by, .. } => {
                self.requests += 1;
                self.by[call as usize] = by;
                let mut line = self.action_line("action_start", call);
                line.args = Some(self.arguments(call));
                self.settle();
                if self.out.is_some() {
                    let _ = serde_json::to_writer(&mut self.pending, &line);
                    self.pending.push(b'\n');
                }
            }
            VmEvent::ActionEnd { call, status } => {
                if self.running == call {
                    self.running = NONE;
                }
                let mut line = self.action_line("action_end", call);
                let reason = std::mem::take(&mut self.reason);
                match status {
                    Status::Failed(_) => {
                        self.failed += 1;
                        line.outcome = Some("failed");
                        line.reason = Some(&reason);
                    }
                    _ => line.outcome = Some("done"),
                }
                self.write(&line);
            }
            VmEvent::Fire { event } => {
                self.fired.push((event, here.t));
                let mut line = Line::new(here, "event", self.current());
                let name = self.event_name(event);
                let [x, y, z] = here.pos;
                self.progress(format_args!("event \"{name}\" at ({x:.2}, {y:.2}, {z:.2})"));
                line.name = Some(name);
                self.write(&line);
            }
            VmEvent::TaskEnter { state, run } => {
                self.stack.push(state);
                let mut line = Line::new(here, "task_enter", self.state_task(state));
                line.run = Some(run);
                if let Some(task) = &line.task {
                    let again = if run > 1 {
                        format!(" (run {run})")
                    } else {
                        String::new()
                    };
                    self.progress(format_args!("task {task}{again}"));
                }
                self.write(&line);
            }
            VmEvent::TaskExit { state } => {
                if self.stack.last() == Some(&state) {
                    self.stack.pop();
                }
                self.write(&Line::new(here, "task_exit", self.state_task(state)));
            }
            VmEvent::TaskSkip { state } => {
                self.write(&Line::new(here, "task_skip", self.state_task(state)));
            }
            VmEvent::Skill { skill, on } => {
                let kind = if on { "skill_on" } else { "skill_off" };
                let mut line = Line::new(here, kind, self.current());
                line.skill = self
                    .program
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
                line.label = Some(self.label_name(label));
                line.point = Some(point.map(|x| round(x, 1e6)));
                self.write(&line);
            }
            VmEvent::End { end } => {
                self.end(match end {
                    End::Outcome(o) => Finish::Outcome(o),
                    End::Fault(Fault::Budget) => Finish::Budget,
                });
            }
        }
    }

    /// The run's last line.
    pub fn end(&mut self, finish: Finish) {
        self.end_because(finish, None);
    }

    /// The run's last line, with why the vehicle stopped.
    pub fn end_because(&mut self, finish: Finish, reason: Option<&str>) {
        self.finish = Some(finish);
        let mut line = Line::new(self.here, "mission_end", None);
        line.reason = reason;
        line.status = Some(match finish {
            Finish::Outcome(Outcome::Completed) => "completed",
            Finish::Outcome(Outcome::Aborted) => "aborted",
            _ => "failed",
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

    /// A `note` line: something the simulator noted, with its own time.
    pub fn note(&mut self, t: f64, text: &str) {
        let mut line = Line::new(Here { t, ..self.here }, "note", self.current());
        line.text = Some(text);
        self.write(&line);
        if text.starts_with("fault:") || text.contains(" fails: ") {
            self.progress(format_args!("{text}"));
        }
    }

    /// The vehicle stopped the flight (a crash, an empty battery): a progress line.
    pub fn vehicle_fault(&mut self, message: &str) {
        let [x, y, z] = self.here.pos;
        self.progress(format_args!("fault: {message} at ({x:.2}, {y:.2}, {z:.2})"));
    }

    /// A `sample` line: the vehicle's state now.
    pub fn sample(&mut self, state: &SampleState<'_>) {
        if self.out.is_none() {
            return;
        }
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
        self.settle();
        if let Some(out) = &mut self.out {
            let _ = serde_json::to_writer(&mut *out, &line);
            out.push(b'\n');
        }
    }

    /// A call's arguments by name, labels with the point they hold now.
    fn arguments(&self, call: u32) -> Json {
        let p = self.program;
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
                    label.insert("label".into(), Json::from(self.label_name(l)));
                    let known = self.points.get(l as usize).copied().flatten();
                    label.insert("point".into(), known.map_or(Json::Null, point));
                    Json::Object(label)
                }
            };
            args.insert(arg.name.to_string(), value);
        }
        Json::Object(args)
    }

    /// Writes the lines gathered so far.
    pub fn flush(&mut self, to: &mut dyn Write) -> std::io::Result<()> {
        self.settle();
        if let Some(out) = &mut self.out {
            to.write_all(out)?;
            out.clear();
        }
        Ok(())
    }
}
