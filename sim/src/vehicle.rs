//! The simulator as the VM's vehicle: requests start actions, statuses report them, parameters
//! read what the sensors last fed (a parameter whose skill is off keeps its last value). A tick is
//! a flight's step.

use crate::binding::Feed;
use crate::sim::Sim;
use crate::state::SimFaultKind;
use tml_runtime::behavior::Behavior;
use tml_runtime::flight::{Stepped, Stop, VehicleFault};
use tml_runtime::vm::{CallRef, ParamRef, Status, Vehicle};

impl Vehicle for Sim {
    fn request(&mut self, call: CallRef<'_>) {
        self.start_action(call);
    }

    fn cancel(&mut self) {
        self.cancel_action();
    }

    fn status(&mut self) -> Status {
        self.status_now()
    }

    fn set_skill(&mut self, skill: u32, on: bool) {
        if let Some(s) = self.skills.get_mut(skill as usize) {
            *s = on;
        }
        if on && self.fault.is_none() {
            self.sense();
        }
    }

    fn parameter(&self, parameter: u32) -> Option<ParamRef<'_>> {
        let s = &self.sensed;
        match *self.names.feeds.get(parameter as usize)? {
            Feed::Unknown => None,
            Feed::Battery => Some(ParamRef::Number(self.battery)),
            Feed::Aruco => Some(ParamRef::Set(&s.aruco)),
            Feed::Visual => s.visual.map(ParamRef::Number),
            Feed::Item(i) => Some(ParamRef::Bool(s.items[i])),
            Feed::Bucket(i) => Some(ParamRef::Bool(s.buckets[i])),
            Feed::Color => s.color.map(ParamRef::Enum),
        }
    }

    fn position(&mut self) -> [f64; 3] {
        self.estimate().into()
    }

    /// All of them: `actions.rs` binds each behaviour to a task of its own.
    fn behaviors(&self) -> &[Behavior] {
        &Behavior::ALL
    }
}

impl Stepped for Sim {
    fn step(&self) -> u64 {
        self.ticks()
    }

    fn next_step(&mut self) {
        self.tick();
    }

    fn time(&self) -> f64 {
        Sim::time(self)
    }

    fn here(&self) -> [f64; 3] {
        self.pos.into()
    }

    fn battery(&self) -> Option<f64> {
        Some(self.battery)
    }

    fn fault(&self) -> Option<Stop<'_>> {
        let f = self.fault.as_ref()?;
        let fault = match f.kind {
            SimFaultKind::Collision { .. } => VehicleFault::Collision,
            SimFaultKind::BatteryEmpty => VehicleFault::BatteryEmpty,
        };
        Some(Stop {
            fault,
            message: &f.message,
        })
    }
}
