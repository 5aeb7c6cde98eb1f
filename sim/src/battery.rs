//! The battery: a charge in percent, drained every tick by what the vehicle does (being airborne,
//! the skills on, an item carried, the distance moved) and dropped at once by a fault.

use crate::clock::DT;
use tml_vehicle::world::BatterySpec;

#[derive(Debug, Clone)]
pub(crate) struct Battery {
    spec: BatterySpec,
    charge: f64,
}

/// What draws on the battery during one tick.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Load {
    pub skills: usize,
    pub airborne: bool,
    pub carrying: bool,
    /// The distance moved, m.
    pub moved: f64,
    /// A fault's factor on the whole drain.
    pub factor: f64,
}

impl Battery {
    pub(crate) fn new(spec: BatterySpec) -> Battery {
        Battery {
            spec,
            charge: spec.initial,
        }
    }

    /// Percent.
    pub(crate) fn charge(&self) -> f64 {
        self.charge
    }

    /// A sudden loss of `percent`.
    pub(crate) fn lose(&mut self, percent: f64) {
        self.charge -= percent;
    }

    /// One tick's drain; true when it empties the battery (the charge is then 0).
    pub(crate) fn drain(&mut self, load: Load) -> bool {
        let b = self.spec;
        let mut rate = load.skills as f64 * b.per_second_per_skill;
        if load.airborne {
            rate += b.per_second_airborne;
        }
        if load.carrying {
            rate += b.per_second_per_item;
        }
        self.charge -= load.factor * (rate * DT + b.per_metre * load.moved);
        let empty = self.charge <= 0.0;
        if empty {
            self.charge = 0.0;
        }
        empty
    }
}
