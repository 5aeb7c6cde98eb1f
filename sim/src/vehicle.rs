//! The simulator as the VM's vehicle: requests start actions, statuses report them, parameters
//! read what the sensors last fed (a parameter whose skill is off keeps its last value). A tick is
//! a flight's step.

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
        self.action_status()
    }

    fn set_skill(&mut self, skill: u32, on: bool) {
        self.switch_skill(skill, on);
    }

    fn parameter(&self, parameter: u32) -> Option<ParamRef<'_>> {
        self.reading(parameter)
    }

    fn position(&mut self) -> [f64; 3] {
        self.estimate()
    }

    /// All of them: `actions` binds each behaviour to a task of its own.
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
        self.true_position()
    }

    fn battery(&self) -> Option<f64> {
        Some(self.charge())
    }

    fn fault(&self) -> Option<Stop<'_>> {
        let f = Sim::fault(self)?;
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
