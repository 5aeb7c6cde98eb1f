//! What both runs (`--script` and `--sim`) record as they fly: the trace when one is asked for,
//! and the activity (the summary's counts and the progress lines). The two sinks pass the VM's
//! events here and add what is their own (the simulator's notes, samples and plot marks).

use crate::Failure;
use crate::activity::Activity;
use crate::common::Output;
use tml_runtime::Program;
use tml_runtime::flight::Finish;
use tml_runtime::trace::{Here, Names, Tracer};
use tml_runtime::vm::VmEvent;

pub struct Record<'p> {
    pub tracer: Option<Tracer<'p>>,
    pub activity: Activity<'p>,
}

impl<'p> Record<'p> {
    pub fn new(program: &'p Program, trace: bool, progress: bool) -> Self {
        Record {
            tracer: trace.then(|| Tracer::new(program)),
            activity: Activity::new(Names::new(program), progress),
        }
    }

    pub fn begin(&mut self, here: Here) {
        if let Some(t) = &mut self.tracer {
            t.begin(here);
        }
        self.activity.begin(here);
    }

    pub fn event(&mut self, event: VmEvent<'_>) {
        if let Some(t) = &mut self.tracer {
            t.event(event);
        }
        self.activity.event(event);
    }

    pub fn requested(&mut self, call: u32) {
        if let Some(t) = &mut self.tracer {
            t.requested(call);
        }
    }

    pub fn cancelled(&mut self) {
        if let Some(t) = &mut self.tracer {
            t.cancelled();
        }
        self.activity.cancelled();
    }

    /// The running action failed for `reason`, in words.
    pub fn failed(&mut self, reason: &str) {
        if let Some(t) = &mut self.tracer {
            t.set_reason(reason);
        }
    }

    pub fn end(&mut self, finish: Finish, reason: Option<&str>) {
        if let Some(t) = &mut self.tracer {
            t.end(finish, reason);
        }
    }

    /// Writes the trace's lines gathered so far to `out`, when there are both.
    pub fn flush(&mut self, out: Option<&mut Output>) -> Result<(), Failure> {
        if let (Some(t), Some(out)) = (&mut self.tracer, out) {
            t.flush(out).map_err(|e| out.error(e))?;
        }
        Ok(())
    }
}
