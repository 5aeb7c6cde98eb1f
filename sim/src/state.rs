//! What the simulator reports of itself: the true state at a tick, the fault that ended the
//! flight, notes of what happened and where the items are. Plain data, for traces and plots.

/// The vehicle's flight mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlightMode {
    Landed,
    TakingOff,
    Flying,
    Landing,
    Crashed,
}

impl FlightMode {
    pub fn as_str(self) -> &'static str {
        match self {
            FlightMode::Landed => "landed",
            FlightMode::TakingOff => "taking_off",
            FlightMode::Flying => "flying",
            FlightMode::Landing => "landing",
            FlightMode::Crashed => "crashed",
        }
    }

    /// Off the ground and under control (what collisions and the airborne drain apply to).
    pub fn airborne(self) -> bool {
        matches!(
            self,
            FlightMode::TakingOff | FlightMode::Flying | FlightMode::Landing
        )
    }
}

/// The true state at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub pos: [f64; 3],
    pub vel: [f64; 3],
    /// In (-180, 180].
    pub yaw_deg: f64,
    pub mode: FlightMode,
    pub battery: f64,
    /// The carried item, by index into `World::items`.
    pub carrying: Option<usize>,
    /// Where the vehicle believes it is (differs from `pos` under a localisation loss).
    pub estimate: [f64; 3],
}

/// Why the flight ended early: a crash or an empty battery.
#[derive(Debug, Clone, PartialEq)]
pub struct SimFault {
    pub t: f64,
    pub pos: [f64; 3],
    pub kind: SimFaultKind,
    pub message: String,
}

#[derive(Debug, Clone, PartialEq)]
pub enum SimFaultKind {
    /// `obstacle` names the obstacle hit; `None` for a wall, the ceiling or the ground.
    Collision {
        obstacle: Option<String>,
    },
    BatteryEmpty,
}

/// Something that happened, in deterministic words.
#[derive(Debug, Clone, PartialEq)]
pub struct Note {
    pub t: f64,
    pub text: String,
}

/// An item now.
#[derive(Debug, Clone, PartialEq)]
pub struct ItemState {
    pub name: String,
    pub position: [f64; 3],
    pub carried: bool,
    /// Dropped inside a bucket of its name.
    pub delivered: bool,
}
