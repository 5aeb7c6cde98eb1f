//! What the sensors last fed the parameters, kept between ticks: the ArUco markers in view, the
//! nearest marker, the items and buckets below, the colour of the nearest frame. Each update
//! senses for the skills that are on only, so a parameter whose skill is off keeps its value.

use crate::faults::Faults;
use crate::noise::Noise;
use crate::sensors::{self, Camera};
use crate::surroundings::Surroundings;
use tml_vehicle::geometry::V3;
use tml_vehicle::world::World;

#[derive(Debug, Clone)]
pub(crate) struct Sensed {
    /// The ids of the ArUco markers in view: sorted, no duplicates.
    aruco: Vec<f64>,
    visual: Option<f64>,
    items: Vec<bool>,
    buckets: Vec<bool>,
    /// The `observed_color` word of the nearest frame in view.
    color: Option<u32>,
    /// By world frame: its colour's word in `observed_color`.
    color_words: Vec<Option<u32>>,
    /// By marker: whether it has been recognised yet.
    seen: Vec<bool>,
}

/// Which sensing skills are on.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Watching {
    pub aruco: bool,
    pub visual: bool,
    /// Self-location by markers.
    pub locate: bool,
    pub items: bool,
    pub buckets: bool,
}

/// What an update saw besides the values.
#[derive(Debug, Clone, Default)]
pub(crate) struct Sighting {
    /// Markers recognised for the first time, by id.
    pub first: Vec<u32>,
    /// A marker was in view while self-locating.
    pub located: bool,
}

impl Sensed {
    pub(crate) fn new(world: &World, color_words: Vec<Option<u32>>) -> Sensed {
        Sensed {
            aruco: Vec::with_capacity(world.markers.len()),
            visual: None,
            items: vec![false; world.items.len()],
            buckets: vec![false; world.buckets.len()],
            color: None,
            color_words,
            seen: vec![false; world.markers.len()],
        }
    }

    pub(crate) fn aruco(&self) -> &[f64] {
        &self.aruco
    }

    pub(crate) fn visual(&self) -> Option<f64> {
        self.visual
    }

    pub(crate) fn item(&self, i: usize) -> bool {
        self.items[i]
    }

    pub(crate) fn bucket(&self, i: usize) -> bool {
        self.buckets[i]
    }

    pub(crate) fn color(&self) -> Option<u32> {
        self.color
    }

    /// Senses from `cam` for the skills `on`, this tick's `noise` and `faults` hiding some.
    pub(crate) fn update(
        &mut self,
        around: &Surroundings,
        cam: Camera,
        airborne: bool,
        on: Watching,
        noise: &Noise,
        faults: &Faults,
    ) -> Sighting {
        let mut sighting = Sighting::default();
        if on.aruco || on.visual || on.locate {
            sighting = self.markers(around, cam, on, noise, faults);
        }
        let world = around.world();
        if on.items {
            for (i, item) in around.items().iter().enumerate() {
                self.items[i] = airborne
                    && around.carrying() != Some(i)
                    && !noise.item_missed(i)
                    && sensors::below(world, cam.pos, V3::from(item.position), 0.0);
            }
        }
        if on.buckets {
            for (i, b) in world.buckets.iter().enumerate() {
                self.buckets[i] = airborne
                    && !noise.bucket_missed(i)
                    && sensors::below(world, cam.pos, b.position.coords, b.radius);
            }
        }
        if !world.frames.is_empty() {
            let nearest = sensors::nearest_frame(world, around.present(), cam, |_| true);
            self.color = nearest.and_then(|f| self.color_words[f]);
        }
        sighting
    }

    fn markers(
        &mut self,
        around: &Surroundings,
        cam: Camera,
        on: Watching,
        noise: &Noise,
        faults: &Faults,
    ) -> Sighting {
        let (world, present) = (around.world(), around.present());
        if on.aruco {
            self.aruco.clear();
        }
        let mut nearest: Option<(f64, u32)> = None;
        let mut first = Vec::new();
        for (i, m) in world.markers.iter().enumerate() {
            if faults.dropped(m.id)
                || noise.marker_missed(i)
                || !sensors::marker_visible(world, present, cam, m)
            {
                continue;
            }
            if on.aruco {
                self.aruco.push(m.id as f64);
            }
            let d = (m.position.coords - cam.pos).norm();
            if nearest.is_none_or(|(best, _)| d < best) {
                nearest = Some((d, m.id));
            }
            if (on.aruco || on.visual) && !self.seen[i] {
                self.seen[i] = true;
                first.push(m.id);
            }
        }
        if on.aruco {
            self.aruco.sort_unstable_by(f64::total_cmp);
            self.aruco.dedup();
        }
        if on.visual {
            self.visual = nearest.map(|(_, id)| id as f64);
        }
        Sighting {
            first,
            located: on.locate && nearest.is_some(),
        }
    }
}
