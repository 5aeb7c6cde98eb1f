//! The vehicle as the trace sees it: whatever drives the VM (the scripted vehicle, the
//! simulator), with its requests, cancellations and failure reasons reported to the [`Tracer`]
//! on the way through, so that both kinds of run trace alike.

use crate::trace::Tracer;
use std::cell::RefCell;
use tml_runtime::vm::{CallRef, ParamRef, Status, Vehicle};

pub struct Observed<'a, 's, V> {
    pub inner: &'a mut V,
    pub tracer: &'a RefCell<Tracer<'s>>,
    /// The word for a failure's reason (an index into the program's `ACTION_FAILURE` words).
    pub reason: &'a dyn Fn(&V, u32) -> String,
}

impl<V: Vehicle> Vehicle for Observed<'_, '_, V> {
    fn request(&mut self, call: CallRef<'_>) {
        self.tracer.borrow_mut().requested(call.call());
        self.inner.request(call);
    }

    fn cancel(&mut self) {
        self.tracer.borrow_mut().cancelled();
        self.inner.cancel();
    }

    fn status(&mut self) -> Status {
        let status = self.inner.status();
        if let Status::Failed(reason) = status {
            self.tracer.borrow_mut().reason = (self.reason)(self.inner, reason);
        }
        status
    }

    fn set_skill(&mut self, skill: u32, on: bool) {
        self.inner.set_skill(skill, on);
    }

    fn parameter(&self, parameter: u32) -> Option<ParamRef<'_>> {
        self.inner.parameter(parameter)
    }

    fn position(&mut self) -> [f64; 3] {
        self.inner.position()
    }
}
