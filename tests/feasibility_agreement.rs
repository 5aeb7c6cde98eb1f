//! The compile-time feasibility checker against the simulator: over generated
//! missions in generated worlds, no mission that `tmlc --world` accepts (no TML1000-TML1005
//! error) crashes or empties its battery when flown with the in-flight checks off, so that the
//! compile-time checks alone are what keeps it safe. The share of rejected missions that would
//! in fact have flown is printed (`-- --nocapture`) and reported in `docs/feasibility.md`
//! ("Agreement with the simulator").
//!
//! Generation is plain and seeded (one ChaCha8 stream): the same pairs on every run.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::fmt::Write;
use tml_compiler::compile::{self, Feasibility, Options};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_runtime::Verified;
use tml_runtime::flight::{self, Finish, Limit};
use tml_runtime::program::Outcome;
use tml_runtime::vm::Machine;
use tml_sim::{Sim, SimFaultKind};
use tml_vehicle::world::{self, World};

const PAIRS: usize = 1000;
const SEED: u64 = 0x7e57_fea5;
/// Longer than any generated mission flies (at most 9 legs, 8 waits of 40 s, the timeouts).
const FLIGHT_SECONDS: f64 = 2400.0;

/// The room of `missions/default_world.toml`.
const X: [f64; 2] = [0.0, 9.0];
const Y: [f64; 2] = [-1.0, 13.0];
const CEILING: f64 = 3.0;
const START: [f64; 2] = [4.0, 4.0];

/// Uniform draws from one seeded stream.
struct Draw(ChaCha8Rng);

impl Draw {
    fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    fn below(&mut self, n: usize) -> usize {
        ((self.unit() * n as f64) as usize).min(n - 1)
    }
}

// ---- Worlds ---------------------------------------------------------------------------------

/// A world file: the default room and start, 0-6 obstacles clear of the start, a battery of
/// 15-100 % draining at 0.5-3 times the default rates.
fn world_toml(d: &mut Draw, n: usize) -> String {
    let mut t = format!(
        "[world]\nname = \"generated {n}\"\n\n[bounds]\nx = [{:.1}, {:.1}]\ny = [{:.1}, {:.1}]\n\
         ceiling = {CEILING:.1}\n\n[start]\nposition = [{:.1}, {:.1}, 0.0]\nyaw = 0.0\n\n",
        X[0], X[1], Y[0], Y[1], START[0], START[1]
    );
    // Skewed low (a mean of 43 %), so that some missions run out.
    let initial = 15.0 + 85.0 * d.unit().powi(2);
    let _ = writeln!(t, "[battery]\ninitial = {initial:.2}");
    for (key, default) in [
        ("drain_per_second", 0.03),
        ("drain_per_metre", 0.05),
        ("drain_per_skill_second", 0.005),
        ("drain_per_item_second", 0.01),
    ] {
        let _ = writeln!(t, "{key} = {:.5}", default * d.range(0.5, 3.0));
    }
    for i in 0..d.below(7) {
        if let Some(o) = obstacle(d, i) {
            t.push_str(&o);
        }
    }
    t
}

/// A box or a cylinder 0.2-1.5 m across, 0.5-3 m high, inside the room and at least 0.6 m
/// (the radius, the clearance and 0.1 m) from the start; `None` when ten tries found no place.
fn obstacle(d: &mut Draw, i: usize) -> Option<String> {
    let height = d.range(0.5, 3.0);
    let cylinder = d.chance(0.4);
    let cm = |v: f64| (v * 100.0).round() / 100.0;
    let (hx, hy) = if cylinder {
        let r = cm(d.range(0.1, 0.75));
        (r, r)
    } else {
        (cm(d.range(0.1, 0.75)), cm(d.range(0.1, 0.75)))
    };
    for _ in 0..10 {
        // Rounded inwards: the footprint stays inside the bounds as written.
        let c = [
            cm(d.range(X[0] + hx + 0.01, X[1] - hx - 0.01)),
            cm(d.range(Y[0] + hy + 0.01, Y[1] - hy - 0.01)),
        ];
        let gap = if cylinder {
            (c[0] - START[0]).hypot(c[1] - START[1]) - hx
        } else {
            let dx = ((c[0] - START[0]).abs() - hx).max(0.0);
            let dy = ((c[1] - START[1]).abs() - hy).max(0.0);
            dx.hypot(dy)
        };
        if gap < 0.6 {
            continue;
        }
        let shape = if cylinder {
            format!("radius = {hx:.2}")
        } else {
            format!("size = [{:.2}, {:.2}]", 2.0 * hx, 2.0 * hy)
        };
        return Some(format!(
            "\n[[obstacle]]\nname = \"o{i}\"\ncenter = [{:.2}, {:.2}]\n{shape}\nheight = {height:.2}\n",
            c[0], c[1]
        ));
    }
    None
}

// ---- Missions -------------------------------------------------------------------------------

/// A mission: take off, 1-8 motion actions, land; AVOID_OBSTACLES on for the whole mission, on
/// some of its tasks, or off; sometimes a "battery below X: land" event.
fn mission_xml(d: &mut Draw, n: usize) -> String {
    let avoid = d.below(3); // 0 off, 1 the whole mission, 2 some tasks
    // A quarter of the missions hover long, to run some batteries out.
    let endurance = d.chance(0.25);
    let mut x = format!("<mission name=\"generated {n}\">\n");
    if avoid == 1 {
        x.push_str("  <skill name=\"AVOID_OBSTACLES\"/>\n");
    }
    x.push_str(&task("Take off", false, "<action name=\"TAKE_OFF\"/>"));
    for i in 0..1 + d.below(8) {
        let skill = avoid == 2 && d.chance(0.5);
        let action = if endurance && d.chance(0.5) {
            wait(d)
        } else {
            motion(d)
        };
        x.push_str(&task(&format!("Leg {}", i + 1), skill, &action));
    }
    x.push_str(&task("Land", false, "<action name=\"LAND\"/>"));
    if d.chance(0.3) {
        let _ = write!(
            x,
            "  <event_handling>\n    <event name=\"Low battery\">\n      <condition \
             parameter=\"BATTERY_CHARGE_PERCENTAGE\" comparison=\"less than\" value=\"{:.0}\"/>\n      \
             <action name=\"LAND\"/>\n      <termination mode=\"ABORT_MISSION\"/>\n    </event>\n  \
             </event_handling>\n",
            d.range(5.0, 30.0)
        );
    }
    x.push_str("</mission>\n");
    x
}

fn task(name: &str, avoid: bool, action: &str) -> String {
    let skill = if avoid {
        "<skill name=\"AVOID_OBSTACLES\"/>"
    } else {
        ""
    };
    format!("  <task name=\"{name}\">{skill}{action}</task>\n")
}

fn action(name: &str, arguments: &[(&str, String)]) -> String {
    let mut a = format!("<action name=\"{name}\">");
    for (k, v) in arguments {
        let _ = write!(a, "<argument name=\"{k}\" value=\"{v}\"/>");
    }
    a + "</action>"
}

fn motion(d: &mut Draw) -> String {
    match d.below(7) {
        0 | 1 => action("GO_TO_POINT", &[("coordinates", point(d))]),
        2 => action("GO_TO_POINT", &[("relative coordinates", displacement(d))]),
        3 if d.chance(0.5) => action("MOVE", &[("coordinates", displacement(d))]),
        3 => {
            let direction = ["forward", "backward", "left", "right", "up", "down"][d.below(6)];
            let far = if matches!(direction, "up" | "down") {
                1.5
            } else {
                4.0
            };
            let distance = format!("{:.2}", d.range(0.2, far));
            action(
                "MOVE",
                &[("direction", direction.into()), ("distance", distance)],
            )
        }
        4 => action(
            "MOVE_FORWARDS",
            &[("distance", format!("{:.2}", d.range(0.2, 5.0)))],
        ),
        5 if d.chance(0.5) => {
            let key = ["orientation angle", "rotation angle"][d.below(2)];
            action(
                "ROTATE_YAW",
                &[(key, format!("{:.1}", d.range(-180.0, 180.0)))],
            )
        }
        5 => action("STABILIZE", &[]),
        _ => wait(d),
    }
}

fn wait(d: &mut Draw) -> String {
    action(
        "WAIT",
        &[("duration", format!("{:.1}", d.range(1.0, 110.0)))],
    )
}

/// Inside the room, or one time in six up to 1.5 m beyond a wall or 0.5 m above the ceiling.
fn point(d: &mut Draw) -> String {
    let out = if d.chance(0.125) { 1.5 } else { 0.0 };
    let (x, y) = (
        d.range(X[0] - out, X[1] + out),
        d.range(Y[0] - out, Y[1] + out),
    );
    let z = d.range(0.3, CEILING - 0.5 + out / 1.5);
    format!("({x:.2}, {y:.2}, {z:.2})")
}

fn displacement(d: &mut Draw) -> String {
    let (x, y, z) = (d.range(-3.0, 3.0), d.range(-3.0, 3.0), d.range(-0.6, 0.6));
    format!("({x:.2}, {y:.2}, {z:.2})")
}

// ---- Checking and flying --------------------------------------------------------------------

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Flew {
    Crashed,
    BatteryEmpty,
    Completed,
    /// Aborted, failed (a timeout, no path) or still running at the end.
    OtherFailure,
}

impl Flew {
    fn safe(self) -> bool {
        matches!(self, Flew::Completed | Flew::OtherFailure)
    }
}

/// The feasibility errors (TML1000-TML1005) of the mission in the world, and the program to fly
/// (compiled without the checks when they refuse it).
fn compile(xml: &str, world: &World, profile: &Profile) -> (Vec<String>, Verified) {
    let checked = compile::compile_source_in(
        xml,
        profile,
        &InputLimits::default(),
        Options::default(),
        Feasibility::In(world),
    );
    let errors: Vec<String> = checked
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.code.to_string())
        .collect();
    let other: Vec<_> = checked
        .diagnostics
        .iter()
        .filter(|d| d.is_error() && !is_feasibility(&d.code.to_string()))
        .collect();
    assert!(other.is_empty(), "the generator wrote\n{xml}\n{other:#?}");
    let module = match checked.module {
        Some(m) => m,
        None => compile::compile_source(xml, profile, &InputLimits::default(), Options::default())
            .module
            .expect("compiles without the feasibility checks"),
    };
    let program = tml_compiler::back::emit(&module, profile, None);
    (errors, tml_runtime::verify(program).expect("verifies"))
}

fn is_feasibility(code: &str) -> bool {
    ("TML1000"..="TML1005").contains(&code)
}

/// Flies the program with the in-flight checks off, to the end, a fault or the time limit.
fn fly(world: &World, verified: &Verified) -> (Flew, String) {
    let mut sim = Sim::new(world, verified.program(), 1);
    sim.set_flight_checks(false);
    let mut machine = Machine::new(verified);
    let limit = Limit::Until((FLIGHT_SECONDS * Sim::HZ as f64) as u64);
    let Ok(finish) = flight::fly(&mut machine, &mut sim, limit, &mut ());
    if let Some(f) = sim.fault() {
        let flew = match f.kind {
            SimFaultKind::Collision { .. } => Flew::Crashed,
            SimFaultKind::BatteryEmpty => Flew::BatteryEmpty,
        };
        return (flew, format!("{} at t = {:.2} s", f.message, f.t));
    }
    match finish {
        Finish::Outcome(Outcome::Completed) => (Flew::Completed, "completed".into()),
        Finish::Budget => panic!("VM fault: the instruction budget"),
        o => (Flew::OtherFailure, format!("{o:?}")),
    }
}

#[derive(Default)]
struct Tally {
    accepted: BTreeMap<Flew, usize>,
    rejected: BTreeMap<Flew, usize>,
    /// By code: (rejected missions drawing it, those of them that flew safely).
    codes: BTreeMap<String, (usize, usize)>,
    unsafe_accepted: usize,
    counterexample: Option<String>,
}

impl Tally {
    fn add(&mut self, errors: &[String], flew: Flew) {
        let side = if errors.is_empty() {
            &mut self.accepted
        } else {
            &mut self.rejected
        };
        *side.entry(flew).or_default() += 1;
        let mut codes = errors.to_vec();
        codes.sort();
        codes.dedup();
        for c in codes {
            let e = self.codes.entry(c).or_default();
            e.0 += 1;
            e.1 += usize::from(flew.safe());
        }
    }

    fn total(map: &BTreeMap<Flew, usize>) -> usize {
        map.values().sum()
    }

    fn report(&self) -> String {
        let (a, r) = (Self::total(&self.accepted), Self::total(&self.rejected));
        let safe: usize = self
            .rejected
            .iter()
            .filter(|(f, _)| f.safe())
            .map(|(_, n)| n)
            .sum();
        let mut s = format!(
            "{} pairs: {a} accepted {:?}, {r} rejected {:?}\n\
             rejected that flew safely: {safe} of {r} = {:.1} %\n",
            a + r,
            self.accepted,
            self.rejected,
            100.0 * safe as f64 / r.max(1) as f64
        );
        let done = self.rejected.get(&Flew::Completed).copied().unwrap_or(0);
        let _ = writeln!(
            s,
            "rejected that completed: {done} of {r} = {:.1} %",
            100.0 * done as f64 / r.max(1) as f64
        );
        for (code, (n, ok)) in &self.codes {
            let _ = writeln!(s, "  {code}: {n} rejected, {ok} of them flew safely");
        }
        s
    }
}

#[test]
fn no_accepted_mission_crashes_or_empties_its_battery() {
    let mut d = Draw(ChaCha8Rng::seed_from_u64(SEED));
    let profile = Profile::builtin();
    let mut tally = Tally::default();
    for n in 0..PAIRS {
        let toml = world_toml(&mut d, n);
        let world =
            world::parse(&toml).unwrap_or_else(|e| panic!("the generator wrote\n{toml}\n{e:?}"));
        let xml = mission_xml(&mut d, n);
        let (errors, verified) = compile(&xml, &world, &profile);
        let (flew, how) = fly(&world, &verified);
        if errors.is_empty() && !flew.safe() {
            tally.unsafe_accepted += 1;
        }
        if errors.is_empty() && !flew.safe() && tally.counterexample.is_none() {
            tally.counterexample = Some(format!(
                "pair {n}: accepted, but {flew:?}: {how}\n--- mission\n{xml}--- world\n{toml}"
            ));
        }
        tally.add(&errors, flew);
    }
    let report = tally.report();
    println!("{report}");
    if let Some(c) = &tally.counterexample {
        let n = tally.unsafe_accepted;
        panic!("{report}\n{n} accepted missions crashed or ran out; the first:\n{c}");
    }
    let (a, r) = (Tally::total(&tally.accepted), Tally::total(&tally.rejected));
    assert!(a * 5 >= PAIRS, "too few accepted to say much:\n{report}");
    assert!(r * 5 >= PAIRS, "too few rejected to say much:\n{report}");
}
