//! The simulator: `Sim` composes the parts, each kept by its own module (the body, the world now,
//! the battery, the skills, what was sensed, the faults, the noise, the action running), and
//! orchestrates the 100 Hz tick: the tick's sensor noise is drawn, the faults due apply, the body
//! flies, the battery drains, a collision ends the flight, the sensors update and the running
//! action advances.

use crate::actions::{Actions, Parts};
use crate::battery::{Battery, Load};
use crate::binding::{Feed, Names};
use crate::body::Body;
use crate::clock;
use crate::faults::{Applied, Faults};
use crate::noise::Noise;
use crate::notes::Notes;
use crate::sensed::{Sensed, Watching};
use crate::skills::Switches;
use crate::state::{FlightMode, ItemState, Note, Sample, SimFault, SimFaultKind};
use crate::surroundings::{Hit, Surroundings};
use tml_runtime::Program;
use tml_runtime::vm::{CallRef, ParamRef, Status};
use tml_vehicle::feasibility::Limits;
use tml_vehicle::geometry::wrap_deg;
use tml_vehicle::world::World;

pub struct Sim {
    names: Names,
    tick: u64,
    around: Surroundings,
    body: Body,
    battery: Battery,
    skills: Switches,
    sensed: Sensed,
    faults: Faults,
    /// Seeded from the run's seed, a stream per noise source.
    noise: Noise,
    actions: Actions,
    /// Whether requests are checked for feasibility before they start (`flight_checks`), and
    /// the checks' parameters: this world's vehicle.
    flight_checks: bool,
    limits: Limits,
    notes: Notes,
    fault: Option<SimFault>,
}

/// The parts an action works on, lent field by field so that the others stay free.
macro_rules! parts {
    ($sim:ident) => {
        Parts {
            tick: $sim.tick,
            names: &$sim.names,
            body: &mut $sim.body,
            around: &mut $sim.around,
            notes: &mut $sim.notes,
            checks: $sim.flight_checks.then_some(&$sim.limits),
            battery: $sim.battery.charge(),
            skills: &$sim.skills,
        }
    };
}

impl Sim {
    pub const HZ: u64 = clock::HZ;

    pub fn new(world: &World, program: &Program, seed: u64) -> Sim {
        let start = world.start;
        let names = Names::bind(world, program);
        let mut sim = Sim {
            tick: 0,
            around: Surroundings::new(world),
            body: Body::new(world.vehicle, start.position.coords, start.yaw_deg),
            battery: Battery::new(world.battery),
            skills: Switches::new(program.vocabulary.skills.len()),
            sensed: Sensed::new(world, names.color_words.clone()),
            faults: Faults::new(world, program),
            noise: Noise::new(
                seed,
                &world.sensors,
                world.markers.len(),
                world.items.len(),
                world.buckets.len(),
            ),
            actions: Actions::new(),
            flight_checks: true,
            limits: Limits::of_world(world),
            notes: Notes::default(),
            fault: None,
            names,
        };
        sim.draw_noise();
        sim.apply_faults();
        sim
    }

    /// Advances one tick (`1 / HZ` s). After a fault nothing moves any more.
    pub fn tick(&mut self) {
        self.tick += 1;
        if self.fault.is_some() {
            return;
        }
        self.draw_noise();
        self.apply_faults();
        let moved = self.body.fly(self.faults.drift());
        self.drain(moved);
        self.check_collisions();
        if self.fault.is_some() {
            return;
        }
        self.around.carry_along(self.body.position());
        self.sense();
        self.actions.advance(parts!(self));
    }

    pub fn ticks(&self) -> u64 {
        self.tick
    }

    pub fn time(&self) -> f64 {
        clock::seconds(self.tick)
    }

    pub fn state(&self) -> Sample {
        let body = &self.body;
        Sample {
            t: self.time(),
            pos: body.position().into(),
            vel: body.velocity().into(),
            yaw_deg: wrap_deg(body.yaw()),
            mode: body.mode(),
            battery: self.battery.charge(),
            carrying: self.around.carrying(),
            estimate: body.estimate().into(),
        }
    }

    pub fn fault(&self) -> Option<&SimFault> {
        self.fault.as_ref()
    }

    /// What happened since the last call, oldest first.
    pub fn take_notes(&mut self) -> impl Iterator<Item = Note> {
        self.notes.take()
    }

    pub fn items(&self) -> &[ItemState] {
        self.around.items()
    }

    pub fn world(&self) -> &World {
        self.around.world()
    }

    /// Whether requests are checked before they start (on unless switched off).
    pub fn flight_checks(&self) -> bool {
        self.flight_checks
    }

    /// Switches the checks in flight on or off (`tmlrt --sim --no-flight-checks`).
    pub fn set_flight_checks(&mut self, on: bool) {
        self.flight_checks = on;
    }

    pub(crate) fn start_action(&mut self, call: CallRef<'_>) {
        let down = self.fault.is_some();
        let faults = &mut self.faults;
        self.actions.request(call, down, faults, parts!(self));
    }

    pub(crate) fn cancel_action(&mut self) {
        self.actions.cancel(&mut self.body);
    }

    pub(crate) fn action_status(&mut self) -> Status {
        self.actions.status()
    }

    pub(crate) fn switch_skill(&mut self, skill: u32, on: bool) {
        self.skills.set(skill, on);
        if on && self.fault.is_none() {
            self.sense();
        }
    }

    /// What a vocabulary parameter reads now.
    pub(crate) fn reading(&self, parameter: u32) -> Option<ParamRef<'_>> {
        let s = &self.sensed;
        match *self.names.feeds.get(parameter as usize)? {
            Feed::Unknown => None,
            Feed::Battery => Some(ParamRef::Number(self.battery.charge())),
            Feed::Aruco => Some(ParamRef::Set(s.aruco())),
            Feed::Visual => s.visual().map(ParamRef::Number),
            Feed::Item(i) => Some(ParamRef::Bool(s.item(i))),
            Feed::Bucket(i) => Some(ParamRef::Bool(s.bucket(i))),
            Feed::Color => s.color().map(ParamRef::Enum),
        }
    }

    /// Where the vehicle believes it is.
    pub(crate) fn estimate(&self) -> [f64; 3] {
        self.body.estimate().into()
    }

    /// Where it truly is.
    pub(crate) fn true_position(&self) -> [f64; 3] {
        self.body.position().into()
    }

    pub(crate) fn charge(&self) -> f64 {
        self.battery.charge()
    }

    fn note(&mut self, text: String) {
        self.notes.add(self.tick, text);
    }

    fn draw_noise(&mut self) {
        self.noise.draw();
        self.body.set_jitter(self.noise.jitter());
    }

    fn apply_faults(&mut self) {
        let tick = self.tick;
        let mut drops = 0.0;
        let mut texts = Vec::new();
        self.faults.advance(tick, |text, applied| {
            if let Applied::BatteryDrop(p) = applied {
                drops += p;
            }
            texts.push(text);
        });
        self.battery.lose(drops);
        for text in texts {
            self.note(text);
        }
        let mut from = 0;
        while let Some(i) = self.around.reveal(tick, from) {
            let name = self.around.world().obstacles[i].name.clone();
            self.note(format!("obstacle {name} appears"));
            self.actions.replan(&name, parts!(self));
            from = i + 1;
        }
        self.body.set_wind(self.faults.wind());
    }

    fn drain(&mut self, moved: f64) {
        let airborne = self.body.airborne();
        let load = Load {
            skills: self.skills.count(),
            airborne,
            carrying: self.around.carrying().is_some(),
            moved,
            factor: self.faults.drain_factor(),
        };
        if self.battery.drain(load) {
            let falls = if airborne { "; the vehicle falls" } else { "" };
            self.stop(
                SimFaultKind::BatteryEmpty,
                format!("the battery is empty{falls}"),
            );
        }
    }

    fn check_collisions(&mut self) {
        if self.fault.is_some() || !self.body.airborne() {
            return;
        }
        let p = self.body.position();
        let (kind, message) = match self.around.hit(p, self.world().vehicle.radius) {
            Some(Hit::Obstacle(name)) => (
                SimFaultKind::Collision {
                    obstacle: Some(name.to_string()),
                },
                format!("collision with obstacle {name}"),
            ),
            Some(Hit::Surface(s)) => (
                SimFaultKind::Collision { obstacle: None },
                format!("collision with {s}"),
            ),
            None if self.body.mode() == FlightMode::Flying && p.z <= 0.0 => (
                SimFaultKind::Collision { obstacle: None },
                "collision with the ground".to_string(),
            ),
            None => return,
        };
        self.stop(kind, message);
    }

    /// Ends the flight with a fault.
    fn stop(&mut self, kind: SimFaultKind, message: String) {
        self.body.crash();
        self.actions.interrupt(self.names.general);
        let pos = self.body.position();
        let [x, y, z]: [f64; 3] = pos.into();
        self.note(format!("{message} at ({x:.2}, {y:.2}, {z:.2})"));
        self.fault = Some(SimFault {
            t: self.time(),
            pos: pos.into(),
            kind,
            message,
        });
    }

    /// Updates what the sensors feed, for the skills that are on.
    fn sense(&mut self) {
        let (sk, on) = (self.names.skills, &self.skills);
        let watching = Watching {
            aruco: on.is_on(sk.aruco),
            visual: on.is_on(sk.visual),
            locate: sk.self_locate.iter().any(|&s| on.is_on(s)),
            items: on.is_on(sk.items),
            buckets: on.is_on(sk.buckets),
        };
        let sighting = self.sensed.update(
            &self.around,
            self.body.camera(),
            self.body.airborne(),
            watching,
            &self.noise,
            &self.faults,
        );
        for id in sighting.first {
            self.note(format!("marker {id} seen"));
        }
        if sighting.located
            && let Some(e) = self.body.relocate()
        {
            self.note(format!("position corrected by a marker (error {e:.2} m)"));
        }
    }
}
