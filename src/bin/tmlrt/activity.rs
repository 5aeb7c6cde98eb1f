//! What the summary and the progress lines say of a run: the actions requested, failed and
//! cancelled and the events fired, counted for the summary; and as the flight goes, the tasks
//! entered, the events, the faults and the failures, a line each with the simulated time.

use super::num;
use std::fmt::Write as _;
use tml_runtime::trace::{Here, Names};
use tml_runtime::vm::{Status, VmEvent};

pub struct Activity<'p> {
    names: Names<'p>,
    here: Here,
    requests: u64,
    failed: u64,
    cancelled: u64,
    /// Events fired, with the time.
    pub fired: Vec<(u32, f64)>,
    /// Progress lines not yet printed; None when no progress is wanted.
    pub progress: Option<String>,
}

impl<'p> Activity<'p> {
    pub fn new(names: Names<'p>, progress: bool) -> Self {
        Activity {
            names,
            here: Here::default(),
            requests: 0,
            failed: 0,
            cancelled: 0,
            fired: Vec::new(),
            progress: progress.then(String::new),
        }
    }

    pub fn names(&self) -> Names<'p> {
        self.names
    }

    /// A step begins with the vehicle there.
    pub fn begin(&mut self, here: Here) {
        self.here = here;
    }

    /// A line of progress: the time, then `text`.
    fn progress(&mut self, text: std::fmt::Arguments<'_>) {
        if let Some(p) = &mut self.progress {
            let _ = writeln!(p, "{:>9} s  {text}", format!("{:.2}", self.here.t));
        }
    }

    pub fn event(&mut self, event: VmEvent<'_>) {
        match event {
            VmEvent::Request { .. } => self.requests += 1,
            VmEvent::ActionEnd { status, .. } => match status {
                Status::Failed(_) => self.failed += 1,
                Status::Done | Status::Running => {}
            },
            VmEvent::Fire { event } => {
                self.fired.push((event, self.here.t));
                let name = self.names.event(event);
                let [x, y, z] = self.here.pos;
                self.progress(format_args!("event \"{name}\" at ({x:.2}, {y:.2}, {z:.2})"));
            }
            VmEvent::TaskEnter { state, run } => {
                if let Some(task) = self.names.state_task(state) {
                    let again = if run > 1 {
                        format!(" (run {run})")
                    } else {
                        String::new()
                    };
                    self.progress(format_args!("task {task}{again}"));
                }
            }
            VmEvent::TaskExit { .. }
            | VmEvent::TaskSkip { .. }
            | VmEvent::Skill { .. }
            | VmEvent::Memorize { .. }
            | VmEvent::End { .. } => {}
        }
    }

    /// The vehicle gave up the running action (the VM cancels only a running one).
    pub fn cancelled(&mut self) {
        self.cancelled += 1;
    }

    /// Something the vehicle noted: a line of progress for a fault or a failure.
    pub fn note(&mut self, text: &str) {
        if text.starts_with("fault:") || text.contains(" fails: ") {
            self.progress(format_args!("{text}"));
        }
    }

    /// The vehicle stopped the flight (a crash, an empty battery).
    pub fn vehicle_fault(&mut self, message: &str) {
        let [x, y, z] = self.here.pos;
        self.progress(format_args!("fault: {message} at ({x:.2}, {y:.2}, {z:.2})"));
    }

    /// The summary's lines on what the mission did: the actions it requested and the events
    /// that fired.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "actions requested: {} ({} failed, {} cancelled)\n",
            self.requests, self.failed, self.cancelled
        );
        let fired: Vec<String> = self
            .fired
            .iter()
            .map(|&(e, t)| format!("{} at {} s", self.names.event(e), num(t)))
            .collect();
        if fired.is_empty() {
            s += "events fired: 0\n";
        } else {
            s += &format!("events fired: {} ({})\n", fired.len(), fired.join(", "));
        }
        s
    }
}
