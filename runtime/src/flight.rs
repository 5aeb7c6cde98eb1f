//! The one flight loop: the VM and a vehicle in lockstep, one VM step per vehicle step, until the
//! mission ends, the vehicle faults or a limit is reached. `tmlrt`, the benches and the tests all
//! fly through [`fly`]; what a run shows (a trace, a summary, a plot, progress lines, a test's
//! records) is an [`Observer`] the caller passes, so the loop knows nothing of any of them.
//!
//! A step is: the observer's [`Observer::begin`], the vehicle's fault and the limit checked, one
//! [`Machine::step`] (with the vehicle's requests, cancellations and statuses and the VM's events
//! reported on the way), [`Observer::stepped`], then [`Stepped::next_step`]. The loop allocates
//! nothing and reads no clock: the same program, vehicle and observer give the same flight.

use crate::program::Outcome;
use crate::vm::{CallRef, Fault, Machine, ParamRef, Status, StepResult, Vehicle, VmEvent};
use std::cell::RefCell;
use std::convert::Infallible;

/// A vehicle that advances in whole steps: the simulator's tick, the scripted vehicle's step.
pub trait Stepped: Vehicle {
    /// The step the vehicle is at, from 0.
    fn step(&self) -> u64;

    /// Moves on to the next step.
    fn next_step(&mut self);

    /// The simulated time at this step, in seconds.
    fn time(&self) -> f64;

    /// Where the vehicle is (where it believes it is is [`Vehicle::position`]).
    fn here(&self) -> [f64; 3];

    /// The battery's charge in percent, `None` while unknown.
    fn battery(&self) -> Option<f64> {
        None
    }

    /// What stopped the vehicle, if anything has: the flight ends there.
    fn fault(&self) -> Option<Stop<'_>> {
        None
    }
}

/// The vehicle stopped: why, in a word and in words.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stop<'a> {
    pub fault: VehicleFault,
    pub message: &'a str,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VehicleFault {
    Collision,
    BatteryEmpty,
}

/// How far a flight may go. Both count the vehicle's steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// Steps 0 to `n` are run; a mission that has not ended then stops at step `n`
    /// ([`Finish::StepLimit`], `docs/semantics.md` S12, `tmlrt --script --max-steps`).
    Steps(u64),
    /// A mission that has not ended when the vehicle reaches step `n` stops there, before the VM
    /// steps ([`Finish::TimeLimit`], `tmlrt --sim --max-time`).
    Until(u64),
}

/// How a flight ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Finish {
    /// The mission ended.
    Outcome(Outcome),
    /// A step ran out of the VM's instruction budget.
    Budget,
    StepLimit,
    TimeLimit,
    /// The vehicle stopped the flight.
    Vehicle(VehicleFault),
}

/// What a flight reports to, as it goes. Every method does nothing unless written; the fallible
/// ones stop the flight with their error.
pub trait Observer<V: ?Sized> {
    type Error;

    /// A step begins: the vehicle is at it, the VM has not seen it, its fault and the limit are
    /// not checked yet. The observer may take what the vehicle has to give (notes) but does not
    /// drive it.
    fn begin(&mut self, vehicle: &mut V) -> Result<(), Self::Error> {
        let _ = vehicle;
        Ok(())
    }

    /// An event of the VM, with its step (as [`crate::vm::Sink`] has it).
    fn event(&mut self, step: u64, event: VmEvent<'_>) {
        let _ = (step, event);
    }

    /// The vehicle is asked to run a call (before it is).
    fn request(&mut self, call: CallRef<'_>) {
        let _ = call;
    }

    /// The vehicle is asked to give up the running action (before it does).
    fn cancel(&mut self) {}

    /// The vehicle reported the running action's status.
    fn status(&mut self, vehicle: &V, status: Status) {
        let _ = (vehicle, status);
    }

    /// The VM stepped; the vehicle has not moved on.
    fn stepped(&mut self, vehicle: &mut V) -> Result<(), Self::Error> {
        let _ = vehicle;
        Ok(())
    }

    /// The flight ended: the last call. An end of the VM's follows its [`VmEvent::End`].
    fn end(&mut self, vehicle: &mut V, finish: Finish) -> Result<(), Self::Error> {
        let _ = (vehicle, finish);
        Ok(())
    }
}

/// No one watches.
impl<V: ?Sized> Observer<V> for () {
    type Error = Infallible;
}

/// Flies the machine's mission against `vehicle` until it ends, the vehicle faults or `limit` is
/// reached; the vehicle is left at the step the flight ended at.
pub fn fly<V: Stepped, O: Observer<V>>(
    machine: &mut Machine<'_>,
    vehicle: &mut V,
    limit: Limit,
    observer: &mut O,
) -> Result<Finish, O::Error> {
    loop {
        observer.begin(vehicle)?;
        let stop = match (vehicle.fault(), limit) {
            (Some(stop), _) => Some(Finish::Vehicle(stop.fault)),
            (None, Limit::Until(n)) => (vehicle.step() >= n).then_some(Finish::TimeLimit),
            (None, Limit::Steps(_)) => None,
        };
        if let Some(finish) = stop {
            observer.end(vehicle, finish)?;
            return Ok(finish);
        }
        let result = {
            let observer = RefCell::new(&mut *observer);
            let mut watched = Watched {
                vehicle: &mut *vehicle,
                observer: &observer,
            };
            let mut sink = |step: u64, event: VmEvent<'_>| observer.borrow_mut().event(step, event);
            machine.step(&mut watched, &mut sink)
        };
        observer.stepped(vehicle)?;
        let finish = match result {
            StepResult::Running => match limit {
                Limit::Steps(n) => (vehicle.step() >= n).then_some(Finish::StepLimit),
                Limit::Until(_) => None,
            },
            StepResult::Ended(outcome) => Some(Finish::Outcome(outcome)),
            StepResult::Faulted(Fault::Budget) => Some(Finish::Budget),
        };
        if let Some(finish) = finish {
            observer.end(vehicle, finish)?;
            return Ok(finish);
        }
        vehicle.next_step();
    }
}

/// The vehicle as the VM sees it, reporting to the observer on the way through.
struct Watched<'a, 'o, V, O> {
    vehicle: &'a mut V,
    observer: &'a RefCell<&'o mut O>,
}

impl<V: Vehicle, O: Observer<V>> Vehicle for Watched<'_, '_, V, O> {
    fn request(&mut self, call: CallRef<'_>) {
        self.observer.borrow_mut().request(call);
        self.vehicle.request(call);
    }

    fn cancel(&mut self) {
        self.observer.borrow_mut().cancel();
        self.vehicle.cancel();
    }

    fn status(&mut self) -> Status {
        let status = self.vehicle.status();
        self.observer.borrow_mut().status(self.vehicle, status);
        status
    }

    fn set_skill(&mut self, skill: u32, on: bool) {
        self.vehicle.set_skill(skill, on);
    }

    fn parameter(&self, parameter: u32) -> Option<ParamRef<'_>> {
        self.vehicle.parameter(parameter)
    }

    fn position(&mut self) -> [f64; 3] {
        self.vehicle.position()
    }

    fn behaviors(&self) -> &[crate::behavior::Behavior] {
        self.vehicle.behaviors()
    }
}
