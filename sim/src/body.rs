//! The vehicle's body: its true pose and velocity, where it believes it is, its flight mode and
//! the guidance it follows. `fly` is one tick of it: a point mass tracking the velocity its
//! guidance commands under the acceleration and yaw-rate limits, the wind on top, the vertical
//! speed forced while taking off and landing.

use crate::clock::DT;
use crate::guidance::Guide;
use crate::sensors::Camera;
use crate::state::FlightMode;
use tml_vehicle::geometry::{V2, V3};
use tml_vehicle::physics::ARRIVE_YAW;
use tml_vehicle::world::VehicleSpec;

#[derive(Debug, Clone)]
pub(crate) struct Body {
    spec: VehicleSpec,
    mode: FlightMode,
    /// True position; the vehicle believes it is at `pos + offset` (and this tick's jitter).
    pos: V3,
    offset: V3,
    /// The velocity relative to the air (wind comes on top).
    vel: V3,
    wind: V3,
    /// Degrees, not wrapped.
    yaw: f64,
    /// This tick's position noise, when there is any.
    jitter: Option<V3>,
    guide: Guide,
}

impl Body {
    /// Landed at `at`, heading `yaw`.
    pub(crate) fn new(spec: VehicleSpec, at: V3, yaw: f64) -> Body {
        Body {
            spec,
            mode: FlightMode::Landed,
            pos: at,
            offset: V3::zeros(),
            vel: V3::zeros(),
            wind: V3::zeros(),
            yaw,
            jitter: None,
            guide: Guide::holding(at, yaw),
        }
    }

    pub(crate) fn mode(&self) -> FlightMode {
        self.mode
    }

    pub(crate) fn airborne(&self) -> bool {
        self.mode.airborne()
    }

    /// The true position.
    pub(crate) fn position(&self) -> V3 {
        self.pos
    }

    /// How far the belief is off the true position (a localisation loss's drift).
    pub(crate) fn offset(&self) -> V3 {
        self.offset
    }

    pub(crate) fn yaw(&self) -> f64 {
        self.yaw
    }

    /// Over the ground: the wind included.
    pub(crate) fn velocity(&self) -> V3 {
        self.vel + self.wind
    }

    /// Where the vehicle believes it is: the true position, the drift and this tick's jitter.
    pub(crate) fn estimate(&self) -> V3 {
        let believed = self.pos + self.offset;
        match self.jitter {
            Some(jitter) => believed + jitter,
            None => believed,
        }
    }

    pub(crate) fn camera(&self) -> Camera {
        Camera {
            pos: self.pos,
            yaw_deg: self.yaw,
        }
    }

    pub(crate) fn set_jitter(&mut self, jitter: Option<V3>) {
        self.jitter = jitter;
    }

    pub(crate) fn set_wind(&mut self, wind: V2) {
        self.wind = V3::new(wind.x, wind.y, 0.0);
    }

    /// Integrates one tick, the belief drifting at `drift`; returns the distance moved.
    pub(crate) fn fly(&mut self, drift: V2) -> f64 {
        if !self.mode.airborne() {
            self.vel = V3::zeros();
            return 0.0;
        }
        let spec = self.spec;
        let want = self.guide.command(self.estimate(), &spec);
        let forced = match self.mode {
            FlightMode::TakingOff => Some(spec.takeoff_altitude / spec.takeoff_time),
            FlightMode::Landing => Some(-spec.landing_speed),
            FlightMode::Landed | FlightMode::Flying | FlightMode::Crashed => None,
        };
        let mut dv = want - self.vel;
        if forced.is_some() {
            dv.z = 0.0;
        }
        let most = spec.max_acceleration * DT;
        if dv.norm() > most {
            dv *= most / dv.norm();
        }
        self.vel += dv;
        if let Some(z) = forced {
            self.vel.z = z;
        }
        let step = (self.vel + self.wind) * DT;
        self.pos += step;
        self.offset += V3::new(drift.x, drift.y, 0.0) * DT;
        let turn = spec.max_yaw_rate_deg * DT;
        self.yaw += (self.guide.yaw() - self.yaw).clamp(-turn, turn);
        if self.mode == FlightMode::Landing && self.pos.z <= 0.0 {
            self.pos.z = 0.0;
            self.vel = V3::zeros();
            self.mode = FlightMode::Landed;
        }
        step.norm()
    }

    /// The flight ended: down if it was airborne, still, no wind.
    pub(crate) fn crash(&mut self) {
        if self.mode.airborne() {
            self.mode = FlightMode::Crashed;
        }
        self.vel = V3::zeros();
        self.wind = V3::zeros();
    }

    /// A marker fixed the belief: the error it had, if any.
    pub(crate) fn relocate(&mut self) -> Option<f64> {
        if self.offset == V3::zeros() {
            return None;
        }
        let error = self.offset.norm();
        self.offset = V3::zeros();
        Some(error)
    }

    /// Holds where it can stop, at its current heading.
    pub(crate) fn hold_here(&mut self) {
        self.guide
            .stop(self.estimate(), self.vel, self.yaw, &self.spec);
    }

    /// Climbs straight up to `z`.
    pub(crate) fn take_off(&mut self, z: f64) {
        let est = self.estimate();
        self.mode = FlightMode::TakingOff;
        self.guide = Guide::holding(V3::new(est.x, est.y, z), self.yaw);
    }

    /// The take-off is over: flying, level at `z`.
    pub(crate) fn took_off(&mut self, z: f64) {
        self.pos.z = z;
        self.vel.z = 0.0;
        self.mode = FlightMode::Flying;
        self.guide.hold_altitude(z + self.offset.z);
    }

    /// Descends where it is until it touches the ground.
    pub(crate) fn land(&mut self) {
        self.mode = FlightMode::Landing;
        self.hold_here();
    }

    /// A take-off or landing under way gives way to flying.
    pub(crate) fn level_off(&mut self) {
        if matches!(self.mode, FlightMode::TakingOff | FlightMode::Landing) {
            self.mode = FlightMode::Flying;
        }
    }

    /// Holds here, turning to `yaw`.
    pub(crate) fn turn_to(&mut self, yaw: f64) {
        self.hold_here();
        self.guide.set_yaw(yaw);
    }

    /// Turns on by `degrees` from its heading now.
    pub(crate) fn turn_on(&mut self, degrees: f64) {
        self.guide.set_yaw(self.yaw + degrees);
    }

    /// Follows `path` (non-empty) from here, turning to face each segment if `face`.
    pub(crate) fn follow(&mut self, path: Vec<V3>, face: bool) {
        let (est, yaw) = (self.estimate(), self.guide.yaw());
        self.guide.follow(est, path, face, yaw, &self.spec);
    }

    /// At the end of its path (or its held point), slow, facing as it should.
    pub(crate) fn arrived(&self) -> bool {
        self.guide
            .arrived(self.estimate(), self.vel + self.wind, self.yaw)
    }

    /// Heading where it is turning to.
    pub(crate) fn turned(&self) -> bool {
        (self.guide.yaw() - self.yaw).abs() < ARRIVE_YAW
    }
}
