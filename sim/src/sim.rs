//! The simulator: the world, the vehicle's state in it and the fixed-step loop. A tick applies the
//! faults due, moves the vehicle (a point mass tracking the velocity its guidance commands, under
//! the acceleration, speed, climb and yaw-rate limits), drains the battery, checks collisions,
//! updates the sensors and advances the running action (`actions`). The tick's sensor noise
//! (`noise`) is drawn before anything else.

use crate::actions::Running;
use crate::binding::Names;
use crate::faults::{Applied, Faults, ticks};
use crate::guidance::Guide;
use crate::noise::Noise;
use crate::sensors::{self, Camera};
use crate::state::{FlightMode, ItemState, Note, Sample, SimFault, SimFaultKind};
use tml_runtime::Program;
use tml_runtime::vm::Status;
use tml_vehicle::feasibility::Limits;
use tml_vehicle::geometry::{V3, solid_distance, wrap_deg};
use tml_vehicle::world::World;

pub struct Sim {
    pub(crate) world: World,
    pub(crate) names: Names,
    pub(crate) tick: u64,
    pub(crate) mode: FlightMode,
    /// True position; the vehicle believes it is at `pos + offset`.
    pub(crate) pos: V3,
    pub(crate) offset: V3,
    /// The velocity the vehicle flies relative to the air (wind comes on top).
    pub(crate) vel: V3,
    pub(crate) wind: V3,
    /// Degrees, not wrapped.
    pub(crate) yaw: f64,
    pub(crate) battery: f64,
    /// By vocabulary skill.
    pub(crate) skills: Vec<bool>,
    /// By world obstacle: whether it exists now.
    pub(crate) present: Vec<bool>,
    appear: Vec<Option<u64>>,
    pub(crate) items: Vec<ItemState>,
    pub(crate) carrying: Option<usize>,
    pub(crate) sensed: Sensed,
    pub(crate) faults: Faults,
    pub(crate) guide: Guide,
    pub(crate) action: Option<Running>,
    /// What `status` says when nothing runs.
    pub(crate) last: Status,
    pub(crate) fault: Option<SimFault>,
    pub(crate) notes: Vec<Note>,
    /// Seeded from the run's seed, a stream per noise source.
    noise: Noise,
    /// Whether requests are checked for feasibility before they start (`flight_checks`).
    pub(crate) flight_checks: bool,
    /// The checks' parameters: this world's vehicle.
    pub(crate) limits: Limits,
}

/// The sensed values the parameters read, kept between ticks.
#[derive(Debug, Clone)]
pub(crate) struct Sensed {
    /// The ids of the ArUco markers in view: sorted, no duplicates.
    pub aruco: Vec<f64>,
    pub visual: Option<f64>,
    pub items: Vec<bool>,
    pub buckets: Vec<bool>,
    /// The `observed_color` word of the nearest frame in view.
    pub color: Option<u32>,
    /// By marker: whether it has been recognised yet (for notes).
    seen: Vec<bool>,
}

impl Sim {
    pub const HZ: u64 = 100;
    pub(crate) const DT: f64 = 1.0 / Sim::HZ as f64;

    pub fn new(world: &World, program: &Program, seed: u64) -> Sim {
        let start = world.start;
        let mut sim = Sim {
            names: Names::bind(world, program),
            tick: 0,
            mode: FlightMode::Landed,
            pos: start.position.coords,
            offset: V3::zeros(),
            vel: V3::zeros(),
            wind: V3::zeros(),
            yaw: start.yaw_deg,
            battery: world.battery.initial,
            skills: vec![false; program.vocabulary.skills.len()],
            present: world
                .obstacles
                .iter()
                .map(|o| o.appears_at.is_none_or(|t| ticks(t) == 0))
                .collect(),
            appear: world
                .obstacles
                .iter()
                .map(|o| o.appears_at.map(ticks).filter(|&t| t > 0))
                .collect(),
            items: world
                .items
                .iter()
                .map(|i| ItemState {
                    name: i.name.clone(),
                    position: i.position.coords.into(),
                    carried: false,
                    delivered: false,
                })
                .collect(),
            carrying: None,
            sensed: Sensed {
                aruco: Vec::with_capacity(world.markers.len()),
                visual: None,
                items: vec![false; world.items.len()],
                buckets: vec![false; world.buckets.len()],
                color: None,
                seen: vec![false; world.markers.len()],
            },
            faults: Faults::new(world, program),
            guide: Guide::holding(start.position.coords, start.yaw_deg),
            action: None,
            last: Status::Done,
            fault: None,
            notes: Vec::new(),
            noise: Noise::new(
                seed,
                &world.sensors,
                world.markers.len(),
                world.items.len(),
                world.buckets.len(),
            ),
            flight_checks: true,
            limits: Limits::of_world(world),
            world: world.clone(),
        };
        sim.noise.draw();
        sim.apply_faults();
        sim
    }

    /// Advances one tick (`1 / HZ` s). After a fault nothing moves any more.
    pub fn tick(&mut self) {
        self.tick += 1;
        if self.fault.is_some() {
            return;
        }
        self.noise.draw();
        self.apply_faults();
        let moved = self.fly();
        self.drain(moved);
        self.check_collisions();
        if self.fault.is_some() {
            return;
        }
        if let Some(i) = self.carrying {
            self.items[i].position = self.pos.into();
        }
        self.sense();
        self.advance_action();
    }

    pub fn ticks(&self) -> u64 {
        self.tick
    }

    pub fn time(&self) -> f64 {
        self.tick as f64 / Sim::HZ as f64
    }

    pub fn state(&self) -> Sample {
        Sample {
            t: self.time(),
            pos: self.pos.into(),
            vel: (self.vel + self.wind).into(),
            yaw_deg: wrap_deg(self.yaw),
            mode: self.mode,
            battery: self.battery,
            carrying: self.carrying,
            estimate: self.estimate().into(),
        }
    }

    pub fn fault(&self) -> Option<&SimFault> {
        self.fault.as_ref()
    }

    /// What happened since the last call, oldest first.
    pub fn take_notes(&mut self) -> impl Iterator<Item = Note> {
        self.notes.drain(..)
    }

    pub fn items(&self) -> &[ItemState] {
        &self.items
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    /// Where the vehicle believes it is: the true position, a localisation loss's drift and
    /// this tick's position noise.
    pub(crate) fn estimate(&self) -> V3 {
        let believed = self.pos + self.offset;
        if self.noise.jitters() {
            believed + self.noise.jitter
        } else {
            believed
        }
    }

    pub(crate) fn note(&mut self, text: String) {
        self.notes.push(Note {
            t: self.time(),
            text,
        });
    }

    pub(crate) fn skill_on(&self, skill: Option<u32>) -> bool {
        skill.is_some_and(|s| self.skills.get(s as usize).copied().unwrap_or(false))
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
        self.battery -= drops;
        for text in texts {
            self.note(text);
        }
        for i in 0..self.appear.len() {
            if self.appear[i] == Some(tick) {
                self.present[i] = true;
                let name = self.world.obstacles[i].name.clone();
                self.note(format!("obstacle {name} appears"));
                self.replan(&name);
            }
        }
        let w = self.faults.wind();
        self.wind = V3::new(w.x, w.y, 0.0);
    }

    /// Integrates one tick; returns the distance moved.
    fn fly(&mut self) -> f64 {
        if !self.mode.airborne() {
            self.vel = V3::zeros();
            return 0.0;
        }
        let spec = self.world.vehicle;
        let dt = Sim::DT;
        let est = self.estimate();
        let want = self.guide.command(est, &spec);
        let forced = match self.mode {
            FlightMode::TakingOff => Some(spec.takeoff_altitude / spec.takeoff_time),
            FlightMode::Landing => Some(-spec.landing_speed),
            FlightMode::Landed | FlightMode::Flying | FlightMode::Crashed => None,
        };
        let mut dv = want - self.vel;
        if forced.is_some() {
            dv.z = 0.0;
        }
        let most = spec.max_acceleration * dt;
        if dv.norm() > most {
            dv *= most / dv.norm();
        }
        self.vel += dv;
        if let Some(z) = forced {
            self.vel.z = z;
        }
        let step = (self.vel + self.wind) * dt;
        self.pos += step;
        let drift = self.faults.drift();
        self.offset += V3::new(drift.x, drift.y, 0.0) * dt;
        let turn = spec.max_yaw_rate_deg * dt;
        self.yaw += (self.guide.yaw - self.yaw).clamp(-turn, turn);
        if self.mode == FlightMode::Landing && self.pos.z <= 0.0 {
            self.pos.z = 0.0;
            self.vel = V3::zeros();
            self.mode = FlightMode::Landed;
        }
        step.norm()
    }

    fn drain(&mut self, moved: f64) {
        let b = self.world.battery;
        let skills = self.skills.iter().filter(|&&s| s).count() as f64;
        let mut rate = skills * b.per_second_per_skill;
        if self.mode.airborne() {
            rate += b.per_second_airborne;
        }
        if self.carrying.is_some() {
            rate += b.per_second_per_item;
        }
        self.battery -= self.faults.drain_factor * (rate * Sim::DT + b.per_metre * moved);
        if self.battery <= 0.0 {
            self.battery = 0.0;
            let falls = if self.mode.airborne() {
                "; the vehicle falls"
            } else {
                ""
            };
            self.stop(
                SimFaultKind::BatteryEmpty,
                format!("the battery is empty{falls}"),
            );
        }
    }

    fn check_collisions(&mut self) {
        if self.fault.is_some() || !self.mode.airborne() {
            return;
        }
        let r = self.world.vehicle.radius;
        let p = self.pos;
        let hit = self
            .world
            .obstacles
            .iter()
            .zip(&self.present)
            .find(|(o, present)| **present && solid_distance(o, p) < r);
        if let Some((o, _)) = hit {
            let name = o.name.clone();
            let message = format!("collision with obstacle {name}");
            self.stop(
                SimFaultKind::Collision {
                    obstacle: Some(name),
                },
                message,
            );
            return;
        }
        let b = self.world.bounds;
        let surface =
            if p.x - r < b.min.x || p.x + r > b.max.x || p.y - r < b.min.y || p.y + r > b.max.y {
                Some("a wall")
            } else if p.z + r > b.ceiling {
                Some("the ceiling")
            } else if self.mode == FlightMode::Flying && p.z <= 0.0 {
                Some("the ground")
            } else {
                None
            };
        if let Some(s) = surface {
            self.stop(
                SimFaultKind::Collision { obstacle: None },
                format!("collision with {s}"),
            );
        }
    }

    /// Ends the flight with a fault.
    fn stop(&mut self, kind: SimFaultKind, message: String) {
        if self.mode.airborne() {
            self.mode = FlightMode::Crashed;
        }
        self.vel = V3::zeros();
        self.wind = V3::zeros();
        let general = self.names.general;
        if let Some(run) = &mut self.action {
            run.outcome.get_or_insert(Status::Failed(general));
        }
        let [x, y, z]: [f64; 3] = self.pos.into();
        self.note(format!("{message} at ({x:.2}, {y:.2}, {z:.2})"));
        self.fault = Some(SimFault {
            t: self.time(),
            pos: self.pos.into(),
            kind,
            message,
        });
    }

    /// Updates what the sensors feed, for the skills that are on.
    pub(crate) fn sense(&mut self) {
        let sk = self.names.skills;
        let (aruco, visual) = (self.skill_on(sk.aruco), self.skill_on(sk.visual));
        let locate = sk.self_locate.iter().any(|&s| self.skill_on(s));
        let cam = Camera {
            pos: self.pos,
            yaw_deg: self.yaw,
        };
        if aruco || visual || locate {
            self.sense_markers(cam, aruco, visual, locate);
        }
        let airborne = self.mode.airborne();
        if self.skill_on(sk.items) {
            for i in 0..self.items.len() {
                let at = V3::from(self.items[i].position);
                self.sensed.items[i] = airborne
                    && self.carrying != Some(i)
                    && !self.noise.item_missed(i)
                    && sensors::below(&self.world, self.pos, at, 0.0);
            }
        }
        if self.skill_on(sk.buckets) {
            for (i, b) in self.world.buckets.iter().enumerate() {
                self.sensed.buckets[i] = airborne
                    && !self.noise.bucket_missed(i)
                    && sensors::below(&self.world, self.pos, b.position.coords, b.radius);
            }
        }
        if !self.world.frames.is_empty() {
            let nearest = self.nearest_frame(cam, |_| true);
            self.sensed.color = nearest.and_then(|f| self.names.color_words[f]);
        }
    }

    fn sense_markers(&mut self, cam: Camera, aruco: bool, visual: bool, locate: bool) {
        if aruco {
            self.sensed.aruco.clear();
        }
        let mut nearest: Option<(f64, u32)> = None;
        let mut first = Vec::new();
        for (i, m) in self.world.markers.iter().enumerate() {
            if self.faults.dropped(m.id)
                || self.noise.marker_missed(i)
                || !sensors::marker_visible(&self.world, &self.present, cam, m)
            {
                continue;
            }
            if aruco {
                self.sensed.aruco.push(m.id as f64);
            }
            let d = (m.position.coords - cam.pos).norm();
            if nearest.is_none_or(|(best, _)| d < best) {
                nearest = Some((d, m.id));
            }
            if (aruco || visual) && !self.sensed.seen[i] {
                self.sensed.seen[i] = true;
                first.push(m.id);
            }
        }
        if aruco {
            self.sensed.aruco.sort_unstable_by(f64::total_cmp);
            self.sensed.aruco.dedup();
        }
        if visual {
            self.sensed.visual = nearest.map(|(_, id)| id as f64);
        }
        for id in first {
            self.note(format!("marker {id} seen"));
        }
        if locate && nearest.is_some() && self.offset != V3::zeros() {
            let e = self.offset.norm();
            self.offset = V3::zeros();
            self.note(format!("position corrected by a marker (error {e:.2} m)"));
        }
    }

    /// The nearest frame in view among those `wanted` (by index).
    pub(crate) fn nearest_frame(
        &self,
        cam: Camera,
        wanted: impl Fn(usize) -> bool,
    ) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        for (i, f) in self.world.frames.iter().enumerate() {
            if !wanted(i) {
                continue;
            }
            if let Some(d) = sensors::frame_seen(&self.world, &self.present, cam, f)
                && best.is_none_or(|(b, _)| d < b)
            {
                best = Some((d, i));
            }
        }
        best.map(|(_, i)| i)
    }

    pub(crate) fn camera(&self) -> Camera {
        Camera {
            pos: self.pos,
            yaw_deg: self.yaw,
        }
    }
}
