//! Seeded sensor noise through whole flights: the same seed flies the same noise, another seed
//! other noise, noise-free worlds ignore the seed, the noise has the spread set, and a mission
//! still sees what it looks for, later.

mod support;

use nalgebra::Point3;
use std::convert::Infallible;
use support::flying::{compile, fly, mission, tasks};
use tml_runtime::flight::{self, Finish, Limit, Observer};
use tml_runtime::vm::{Machine, ParamRef, Vehicle};
use tml_sim::{FlightMode, Sim};
use tml_vehicle::test_world::{empty_room, room};
use tml_vehicle::world::{self, Item, Marker, World};

const SEARCH: &str = include_str!("../missions/search_5_1.xml");
const NOISY_ROOM: &str = include_str!("../missions/worlds/noisy_room.toml");

fn noisy(mut w: World, position_noise: f64, marker_miss: f64, item_miss: f64) -> World {
    w.sensors.position_noise = position_noise;
    w.sensors.marker_miss = marker_miss;
    w.sensors.item_miss = item_miss;
    w
}

/// The room with the subject north of the square (as `missions/worlds/marker_north.toml`).
fn subject_north(w: World) -> World {
    let mut w = w;
    for (id, x, y) in [(0, 5.85, 10.2), (1, 6.15, 10.5)] {
        w.markers.push(Marker {
            id,
            position: Point3::new(x, y, 1.0),
            facing_deg: 270.0,
        });
    }
    w
}

#[test]
fn the_same_seed_flies_the_same_noise() {
    let w = subject_north(noisy(room(), 0.02, 0.3, 0.0));
    let v = compile(SEARCH);
    let (a, b) = (fly(&w, &v, 42, 120.0), fly(&w, &v, 42, 120.0));
    assert_eq!(a.samples, b.samples);
    assert_eq!(a.notes, b.notes);
    assert_eq!(a.fired, b.fired);
}

#[test]
fn another_seed_flies_other_noise() {
    let w = subject_north(noisy(room(), 0.02, 0.3, 0.0));
    let v = compile(SEARCH);
    let (a, b) = (fly(&w, &v, 42, 120.0), fly(&w, &v, 43, 120.0));
    let estimates =
        |r: &support::flying::Run| r.samples.iter().map(|s| s.estimate).collect::<Vec<_>>();
    assert_ne!(estimates(&a), estimates(&b));
    assert_ne!(a.samples, b.samples);
}

#[test]
fn without_noise_the_seed_does_not_matter() {
    let w = subject_north(room());
    let v = compile(SEARCH);
    let base = fly(&w, &v, 0, 120.0);
    for seed in [1, 42, u64::MAX] {
        let run = fly(&w, &v, seed, 120.0);
        assert_eq!(run.samples, base.samples, "seed {seed}");
        assert_eq!(run.notes, base.notes, "seed {seed}");
    }
    assert!(base.samples.iter().all(|s| s.estimate == s.pos));
}

#[test]
fn the_estimate_is_off_by_the_spread_set_and_the_vehicle_holds_its_point() {
    let sd = 0.05;
    let w = noisy(empty_room(), sd, 0.0, 0.0);
    let wait = r#"<action name="WAIT"><argument name="duration" value="30"/></action>"#;
    let v = compile(&mission(
        &tasks(&[r#"<action name="TAKE_OFF"/>"#, wait]),
        "",
    ));
    let run = fly(&w, &v, 7, 40.0);
    let errors: Vec<[f64; 2]> = run
        .samples
        .iter()
        .map(|s| [s.estimate[0] - s.pos[0], s.estimate[1] - s.pos[1]])
        .collect();
    assert!(errors.len() > 3000);
    let n = errors.len() as f64;
    for axis in 0..2 {
        let mean = errors.iter().map(|e| e[axis]).sum::<f64>() / n;
        let spread = (errors.iter().map(|e| (e[axis] - mean).powi(2)).sum::<f64>() / n).sqrt();
        assert!(mean.abs() < 0.005, "axis {axis}: mean {mean}");
        assert!((spread - sd).abs() < 0.005, "axis {axis}: spread {spread}");
    }
    assert!(run.samples.iter().all(|s| s.estimate[2] == s.pos[2]));
    // It holds the point it believed it was at (a noisy estimate, so within a few spreads of
    // the start) and jitters about it far less than the noise: the guidance averages it out.
    let held: Vec<[f64; 2]> = run
        .samples
        .iter()
        .filter(|s| s.t > 4.0)
        .map(|s| [s.pos[0], s.pos[1]])
        .collect();
    let k = held.len() as f64;
    let centre = [0, 1].map(|a| held.iter().map(|p| p[a]).sum::<f64>() / k);
    assert!(
        (centre[0] - 4.0).hypot(centre[1] - 4.0) < 4.0 * sd,
        "{centre:?}"
    );
    let jitter = (held
        .iter()
        .map(|p| (p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2))
        .sum::<f64>()
        / k)
        .sqrt();
    assert!(jitter < sd / 2.0, "jitter {jitter}");
}

/// A hover of 30 s with a marker ahead and an item below, the recognition skills on; per tick
/// after the take-off, whether the marker and the item were recognized.
fn recognitions(w: &World, seed: u64) -> Vec<(bool, bool)> {
    let body = r#"<task name="look"><skill name="RECOGNIZE_ARUCO_MARKERS"/><skill name="RECOGNIZE_ITEMS"/>
        <task name="up"><action name="TAKE_OFF"/></task>
        <task name="hover"><action name="WAIT"><argument name="duration" value="30"/></action></task></task>"#;
    // Never fires: it only makes the two parameters part of the program.
    let events = r#"<event name="never">
        <condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="includes" value="99"/>
        <condition parameter="Item A found" comparison="equal" value="yes"/>
        <termination mode="ABORT_MISSION"/></event>"#;
    let v = compile(&mission(body, events));
    let vocabulary = &v.program().vocabulary;
    let markers = vocabulary.parameter("RECOGNIZED_ARUCO_MARKERS").unwrap();
    let item = vocabulary.parameter("Item A found").unwrap();
    let mut sim = Sim::new(w, v.program(), seed);
    let mut machine = Machine::new(&v);
    let mut seen = Recognitions {
        markers,
        item,
        out: Vec::new(),
    };
    let Ok(finish) = flight::fly(&mut machine, &mut sim, Limit::Until(3300), &mut seen);
    assert!(
        matches!(finish, Finish::Outcome(_) | Finish::TimeLimit),
        "{finish:?}: {:?}",
        sim.fault()
    );
    seen.out
}

/// Per tick after the take-off, whether the marker and the item were recognized.
struct Recognitions {
    markers: u32,
    item: u32,
    out: Vec<(bool, bool)>,
}

impl Observer<Sim> for Recognitions {
    type Error = Infallible;

    fn begin(&mut self, sim: &mut Sim) -> Result<(), Infallible> {
        if sim.ticks() > 350 {
            let seen =
                matches!(sim.parameter(self.markers), Some(ParamRef::Set(ids)) if ids == [7.0]);
            let found = matches!(sim.parameter(self.item), Some(ParamRef::Bool(true)));
            self.out.push((seen, found));
        }
        Ok(())
    }
}

fn marker_and_item() -> World {
    let mut w = empty_room();
    w.markers.push(Marker {
        id: 7,
        position: Point3::new(7.0, 4.0, 0.7),
        facing_deg: 180.0,
    });
    w.items.push(Item {
        name: "A".into(),
        position: Point3::new(4.0, 4.1, 0.0),
    });
    w
}

fn rate(ticks: &[(bool, bool)], which: fn(&(bool, bool)) -> bool) -> f64 {
    ticks.iter().filter(|t| which(t)).count() as f64 / ticks.len() as f64
}

#[test]
fn markers_and_items_are_missed_at_the_rates_set() {
    let clean = recognitions(&marker_and_item(), 5);
    assert!(clean.len() > 2900);
    assert!(
        clean.iter().all(|&(m, i)| m && i),
        "noise-free: always seen"
    );
    let ticks = recognitions(&noisy(marker_and_item(), 0.0, 0.3, 0.6), 5);
    let (markers, items) = (rate(&ticks, |t| t.0), rate(&ticks, |t| t.1));
    assert!((markers - 0.7).abs() < 0.03, "markers seen {markers}");
    assert!((items - 0.4).abs() < 0.03, "items seen {items}");
}

#[test]
fn turning_one_noise_source_on_leaves_the_others_alone() {
    let w = noisy(marker_and_item(), 0.0, 0.3, 0.0);
    let both = noisy(marker_and_item(), 0.0, 0.3, 0.6);
    let markers = |w: &World| recognitions(w, 9).iter().map(|t| t.0).collect::<Vec<_>>();
    assert_eq!(markers(&w), markers(&both));
    let v = compile(SEARCH);
    let positions = subject_north(noisy(room(), 0.02, 0.0, 0.0));
    let with_misses = subject_north(noisy(room(), 0.02, 0.0, 0.5));
    let (a, b) = (fly(&positions, &v, 3, 30.0), fly(&with_misses, &v, 3, 30.0));
    assert_eq!(a.samples, b.samples);
}

fn first_sighting(run: &support::flying::Run) -> f64 {
    run.notes
        .iter()
        .find(|n| n.text == "marker 1 seen")
        .map(|n| n.t)
        .expect("marker 1 is seen")
}

#[test]
fn a_search_with_half_its_sightings_missed_still_finds_the_subject_later() {
    let v = compile(SEARCH);
    let clean = fly(&subject_north(room()), &v, 0, 120.0);
    let t0 = first_sighting(&clean);
    assert_eq!(clean.fired.len(), 1);
    let w = subject_north(noisy(room(), 0.0, 0.5, 0.0));
    let mut later = 0;
    for seed in 1..=6 {
        let run = fly(&w, &v, seed, 120.0);
        let t = first_sighting(&run);
        assert!(
            t >= t0 && t < t0 + 0.5,
            "seed {seed}: seen at {t}, noise-free at {t0}"
        );
        later += usize::from(t > t0);
        assert_eq!(run.fired, clean.fired, "seed {seed}: the event fires");
        let end = run.last();
        assert_eq!(end.mode, FlightMode::Landed);
        assert!((end.pos[0] - 4.0).hypot(end.pos[1] - 4.0) < 0.3, "{end:?}");
    }
    assert!(
        later >= 2,
        "the misses delay the sighting: {later} of 6 later"
    );
}

#[test]
fn the_search_flies_the_noisy_room() {
    let w = world::parse(NOISY_ROOM).expect("noisy_room.toml parses");
    assert_eq!(
        (w.sensors.position_noise, w.sensors.marker_miss),
        (0.02, 0.3)
    );
    let v = compile(SEARCH);
    for seed in [0, 1, 2] {
        let run = fly(&w, &v, seed, 120.0);
        assert!(run.fault.is_none(), "seed {seed}: {:?}", run.fault);
        assert_eq!(run.outcome, Some(tml_runtime::program::Outcome::Completed));
        let end = run.last();
        assert!((end.pos[0] - 4.0).hypot(end.pos[1] - 4.0) < 0.3, "{end:?}");
    }
}
