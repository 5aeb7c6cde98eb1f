//! The paper's missions flown in the simulator through `tmlc` and `tmlrt --sim`, as a user
//! runs them: the section 5.1 search in an empty room, around the pole, without avoidance,
//! with the subject on three sides and with a failing battery; Example 3's take-off failure;
//! the IMAV 2016 mission; every Aerostack D1 file; determinism; the committed plots.
//!
//! Each flight takes tens of milliseconds, so every scenario runs through the binaries. The
//! files of `../shared/` are skipped with a notice when it is absent.

mod support;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Output;
use support::{root, text};
use tml_vehicle::world::{self, Shape, World};

/// A fresh directory for one test's files.
fn temp_dir(test: &str) -> PathBuf {
    support::temp_dir("tml-sim-test", test)
}

/// Runs a built binary with nothing on its standard input.
fn run(program: &str, args: &[&str]) -> Output {
    support::run(program, args, None)
}

/// A file of `../shared/`, or None with a notice (a failure under CI).
fn shared(path: &str) -> Option<PathBuf> {
    support::shared_path(path)
}

/// Compiles a mission file into `dir/name.bin`.
fn compile(dir: &Path, name: &str, mission: &Path) -> String {
    let out = dir.join(format!("{name}.bin"));
    let out = out.to_str().unwrap();
    let o = run(
        env!("CARGO_BIN_EXE_tmlc"),
        &[mission.to_str().unwrap(), "-o", out],
    );
    assert_eq!(o.status.code(), Some(0), "tmlc: {}", text(&o.stderr));
    out.to_string()
}

/// Writes `xml` as `dir/name.xml` and compiles it.
fn compile_text(dir: &Path, name: &str, xml: &str) -> String {
    let path = dir.join(format!("{name}.xml"));
    std::fs::write(&path, xml).unwrap();
    compile(dir, name, &path)
}

/// One flight: its exit code, its standard output and its trace.
struct Flown {
    code: i32,
    stdout: String,
    lines: Vec<Value>,
    trace: Vec<u8>,
    plot: Vec<u8>,
}

impl Flown {
    fn kinds(&self, kind: &str) -> Vec<&Value> {
        self.lines.iter().filter(|l| l["kind"] == kind).collect()
    }

    /// The `sample` lines' positions while airborne, with their time.
    fn airborne(&self) -> Vec<(f64, [f64; 3])> {
        self.kinds("sample")
            .into_iter()
            .filter(|s| ["taking_off", "flying", "landing"].contains(&s["mode"].as_str().unwrap()))
            .map(|s| (s["t"].as_f64().unwrap(), point(&s["pos"])))
            .collect()
    }

    fn last(&self) -> &Value {
        self.lines.last().expect("a line")
    }

    fn end_pos(&self) -> [f64; 3] {
        point(&self.last()["pos"])
    }

    fn fired(&self) -> Vec<&str> {
        self.kinds("event")
            .iter()
            .map(|e| e["name"].as_str().unwrap())
            .collect()
    }

    /// The time of the first note containing `text`.
    fn noted(&self, text: &str) -> Option<f64> {
        self.kinds("note")
            .into_iter()
            .find(|n| n["text"].as_str().unwrap().contains(text))
            .map(|n| n["t"].as_f64().unwrap())
    }

    /// The point memorized under `label`.
    fn memorized(&self, label: &str) -> [f64; 3] {
        let m = self.kinds("memorize");
        let m = m.iter().find(|m| m["label"] == label).expect("memorized");
        point(&m["point"])
    }
}

fn point(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("a point");
    [0, 1, 2].map(|i| a[i].as_f64().unwrap())
}

fn horizontal(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Flies `bin` in `world` (the default one when None) with a trace and a plot.
fn fly(dir: &Path, bin: &str, world: Option<&str>, extra: &[&str]) -> Flown {
    let name = format!(
        "{}-{}",
        Path::new(bin).file_stem().unwrap().to_string_lossy(),
        world.map_or("default".into(), |w| Path::new(w)
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .into_owned())
    );
    let trace = dir.join(format!("{name}.jsonl"));
    let plot = dir.join(format!("{name}.svg"));
    let mut args = vec![
        bin,
        "--sim",
        "--trace",
        trace.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ];
    if let Some(w) = world {
        args.extend(["--world", w]);
    }
    args.extend(extra);
    let o = run(env!("CARGO_BIN_EXE_tmlrt"), &args);
    let code = o.status.code().expect("an exit code, not a signal");
    assert!(
        [0, 3, 4].contains(&code),
        "{args:?}: exit {code}: {}",
        text(&o.stderr)
    );
    let trace = std::fs::read(&trace).expect("the trace is written");
    let lines = text(&trace)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    let flight = Flown {
        code,
        stdout: text(&o.stdout),
        lines,
        trace,
        plot: std::fs::read(&plot).expect("the plot is written"),
    };
    let every = extra
        .iter()
        .position(|a| *a == "--sample-every")
        .map_or(10, |i| {
            (extra[i + 1].parse::<f64>().unwrap() * 100.0).round() as u64
        });
    well_formed(&flight, every);
    flight
}

/// Every line has `t`, `kind`, `task`, `pos` and `battery`; time never goes back; one
/// `mission_start` first, one `mission_end` last; a sample every `every` ticks.
fn well_formed(f: &Flown, every: u64) {
    let mut t = 0.0;
    for line in &f.lines {
        let now = line["t"].as_f64().expect("`t`");
        assert!(now >= t, "time goes back at {line}");
        t = now;
        assert!(
            line["kind"].is_string() && line.get("task").is_some(),
            "{line}"
        );
        assert!(
            line["pos"].as_array().is_some_and(|p| p.len() == 3),
            "{line}"
        );
        assert!(line["battery"].is_f64(), "{line}");
    }
    assert_eq!(f.lines[0]["kind"], "mission_start");
    assert_eq!(f.kinds("mission_start").len(), 1);
    assert_eq!(f.kinds("mission_end").len(), 1);
    assert_eq!(f.last()["kind"], "mission_end");
    let samples = f.kinds("sample");
    for (i, s) in samples.iter().enumerate() {
        assert_eq!(s["step"].as_u64(), Some(every * i as u64), "{s}");
        for key in ["vel", "yaw", "mode", "carrying"] {
            assert!(s.get(key).is_some(), "{key} in {s}");
        }
    }
    let end = f.last()["step"].as_u64().unwrap();
    assert_eq!(
        samples.len() as u64,
        end / every + 1,
        "a sample every {every} ticks"
    );
}

fn world_file(path: &str) -> World {
    world::parse(&std::fs::read_to_string(root().join(path)).unwrap()).expect("the world parses")
}

/// The horizontal distance from `p` to obstacle `name`'s outline.
fn distance_to(world: &World, name: &str, p: [f64; 3]) -> f64 {
    let o = world.obstacles.iter().find(|o| o.name == name).unwrap();
    match o.shape {
        Shape::Box { center, size } => {
            let dx = ((p[0] - center.x).abs() - size.x / 2.0).max(0.0);
            let dy = ((p[1] - center.y).abs() - size.y / 2.0).max(0.0);
            dx.hypot(dy)
        }
        Shape::Cylinder { center, radius } => {
            ((p[0] - center.x).hypot(p[1] - center.y) - radius).max(0.0)
        }
    }
}

const SQUARE: [[f64; 3]; 4] = [
    [6.0, 4.0, 1.0],
    [6.0, 6.0, 1.0],
    [4.0, 6.0, 1.0],
    [4.0, 4.0, 1.0],
];

/// Our search mission, and the Aerostack original when `../shared` is there.
fn searches(dir: &Path) -> Vec<(&'static str, String)> {
    let mut all = vec![(
        "ours",
        compile(dir, "search", &root().join("missions/search_5_1.xml")),
    )];
    if let Some(p) = shared("corpus/aerostack/d1_search_in_a_square_gregale.xml") {
        all.push(("aerostack", compile(dir, "gregale", &p)));
    }
    all
}

#[test]
fn the_search_flies_the_plain_square_in_the_empty_room() {
    let dir = temp_dir("empty");
    for (who, bin) in searches(&dir) {
        let f = fly(&dir, &bin, Some("missions/worlds/empty_room.toml"), &[]);
        assert_eq!(f.code, 0, "{who}: {}", f.stdout);
        assert_eq!(f.last()["status"], "completed");
        let path = f.airborne();
        for corner in SQUARE {
            let nearest = path
                .iter()
                .map(|(_, p)| horizontal(*p, corner))
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 0.1, "{who}: {corner:?} missed by {nearest}");
        }
        for (t, p) in &path {
            let on_square = (3.9..=6.1).contains(&p[0]) && (3.9..=6.1).contains(&p[1]);
            assert!(on_square, "{who}: off the square at {t} s: {p:?}");
        }
        let end = f.end_pos();
        assert!(
            horizontal(end, [4.0, 4.0, 0.0]) < 0.3,
            "{who}: lands at {end:?}"
        );
        assert_eq!(end[2], 0.0);
        assert!(f.stdout.contains("final position: ("), "{}", f.stdout);
    }
}

#[test]
fn the_search_detours_around_the_pole_and_keeps_its_clearance() {
    let dir = temp_dir("pole");
    let world = world::default_world();
    let keep = world.vehicle.radius + world.vehicle.clearance;
    for (who, bin) in searches(&dir) {
        let f = fly(&dir, &bin, None, &["--sample-every", "0.01"]);
        assert_eq!(f.code, 0, "{who}: {}", f.stdout);
        let path = f.airborne();
        let nearest = path
            .iter()
            .map(|(_, p)| distance_to(&world, "pole", *p))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest >= keep,
            "{who}: {nearest} m from the pole, less than {keep}"
        );
        let detour = path
            .iter()
            .filter(|(_, p)| (4.5..5.5).contains(&p[0]) && p[1] < 5.0)
            .map(|(_, p)| p[1])
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            detour > 4.2,
            "{who}: the first leg does not swerve ({detour})"
        );
        assert!(horizontal(f.end_pos(), [4.0, 4.0, 0.0]) < 0.3, "{who}");
    }
}

#[test]
fn without_avoid_obstacles_the_search_crashes_into_the_pole() {
    let dir = temp_dir("crash");
    let xml = std::fs::read_to_string(root().join("missions/search_5_1.xml")).unwrap();
    let without = xml.replace("<skill name=\"AVOID_OBSTACLES\"/>", "");
    assert_ne!(without, xml);
    let bin = compile_text(&dir, "straight", &without);
    // The checks in flight would refuse the leg (tests/feasibility_in_flight.rs): this is the
    // crash they prevent.
    let f = fly(&dir, &bin, None, &["--no-flight-checks"]);
    assert_eq!(f.code, 4, "{}", f.stdout);
    let end = f.last();
    assert_eq!(end["status"], "failed");
    assert_eq!(end["fault"], "collision");
    assert!(
        f.stdout
            .contains("outcome: failed: collision with obstacle pole at ("),
        "{}",
        f.stdout
    );
    assert!(f.stdout.contains("crashed"), "{}", f.stdout);
    assert!(f.noted("collision with obstacle pole").is_some());
    let plot = text(&f.plot);
    assert!(
        plot.contains("collision with obstacle pole"),
        "the crash is marked"
    );
}

#[test]
fn the_subject_seen_on_each_side_sends_the_vehicle_home() {
    let dir = temp_dir("markers");
    let sides = [
        ("east", "Go to corner A", "Go to point A"),
        ("north", "Go to corner B", "Go to point B"),
        ("west", "Go to corner C", "Go to point C"),
    ];
    for (who, bin) in searches(&dir) {
        // Ours looks for marker 1 and ends the mission (END_MISSION: completed); the original
        // looks for marker 0 and aborts.
        let (event, marker, home, code, tasks) = match who {
            "ours" => (
                "Subject found",
                "marker 1 seen",
                "start",
                0,
                "Search the square/",
            ),
            _ => ("Return home", "marker 0 seen", "HOME", 3, "Searching/"),
        };
        for (side, our_leg, their_leg) in sides {
            let world = format!("missions/worlds/marker_{side}.toml");
            let f = fly(&dir, &bin, Some(&world), &[]);
            assert_eq!(f.code, code, "{who} {side}: {}", f.stdout);
            assert_eq!(f.fired(), [event], "{who} {side}");
            let fired = f.kinds("event")[0];
            let seen = f.noted(marker).expect("the marker is seen");
            assert_eq!(
                fired["t"].as_f64(),
                Some(seen),
                "{who} {side}: at the first sighting"
            );
            let leg = if who == "ours" { our_leg } else { their_leg };
            assert_eq!(fired["task"], format!("{tasks}{leg}"), "{who} {side}");
            let end = f.end_pos();
            let home = f.memorized(home);
            assert!(
                horizontal(end, home) < 0.3,
                "{who} {side}: lands at {end:?}"
            );
            assert_eq!(end[2], 0.0, "{who} {side}: on the ground");
        }
    }
}

#[test]
fn a_battery_drop_fires_low_battery_and_the_vehicle_lands() {
    let dir = temp_dir("battery");
    for (who, bin) in searches(&dir) {
        let f = fly(&dir, &bin, Some("missions/worlds/battery_drop.toml"), &[]);
        assert_eq!(f.code, 3, "{who}: {}", f.stdout);
        assert_eq!(f.fired(), ["Low battery"], "{who}");
        let dropped = f
            .noted("fault: the battery drops")
            .expect("the fault is noted");
        let fired = f.kinds("event")[0]["t"].as_f64().unwrap();
        assert!(
            fired >= dropped && fired < dropped + 0.05,
            "{who}: {fired} {dropped}"
        );
        assert_eq!(f.end_pos()[2], 0.0, "{who}: landed");
        let battery = f.last()["battery"].as_f64().unwrap();
        assert!(battery > 0.0 && battery < 20.0, "{who}: {battery}");
        assert!(f.stdout.contains("outcome: aborted"), "{}", f.stdout);
    }
}

#[test]
fn example_3_aborts_the_mission_on_a_take_off_failure() {
    let (Some(mission), Some(handler)) = (
        shared("paper/example1_mission.xml"),
        shared("paper/example3_event_fragment.xml"),
    ) else {
        return;
    };
    let dir = temp_dir("example3");
    // Example 3 is a fragment: its handler goes into Example 1, whose first task it names.
    let mission = std::fs::read_to_string(mission).unwrap();
    let handler = std::fs::read_to_string(handler).unwrap();
    let xml = mission.replace("</event_handling>", &format!("{handler}</event_handling>"));
    let bin = compile_text(&dir, "example3", &xml);
    let f = fly(
        &dir,
        &bin,
        Some("missions/worlds/takeoff_failure.toml"),
        &[],
    );
    assert_eq!(f.code, 3, "{}", f.stdout);
    assert_eq!(f.fired(), ["take off failure"]);
    let ends = f.kinds("action_end");
    assert_eq!(ends.len(), 1);
    assert_eq!(ends[0]["action"], "TAKE_OFF");
    assert_eq!(ends[0]["outcome"], "failed");
    assert!(f.airborne().is_empty(), "it never leaves the ground");
    // In the default world the same mission takes off and completes.
    let f = fly(&dir, &bin, None, &[]);
    assert_eq!(f.code, 0, "{}", f.stdout);
}

#[test]
fn imav_2016_delivers_item_a_and_lands_in_the_operating_zone() {
    let dir = temp_dir("imav");
    let bin = compile(&dir, "imav", &root().join("missions/imav2016.xml"));
    let world = world_file("missions/imav_world.toml");
    let f = fly(&dir, &bin, Some("missions/imav_world.toml"), &[]);
    assert_eq!(f.code, 0, "{}", f.stdout);
    assert!(
        f.stdout.contains("items delivered: 1 of 1 (A)"),
        "{}",
        f.stdout
    );
    let delivered = f
        .noted("item A delivered into bucket A")
        .expect("delivered");
    let fails: Vec<_> = f
        .kinds("action_end")
        .into_iter()
        .filter(|e| e["outcome"] != "done")
        .collect();
    assert!(fails.is_empty(), "{fails:?}");
    // Through the door (x 4.1..5.9 at the north wall, y 6.1): in, then out after the delivery.
    let door = &world.frames[0];
    let half = door.width / 2.0;
    let path = f.airborne();
    let crossings: Vec<(f64, f64)> = path
        .windows(2)
        .filter(|w| (w[0].1[1] - door.center.y).signum() != (w[1].1[1] - door.center.y).signum())
        .map(|w| (w[1].0, w[1].1[0]))
        .collect();
    assert_eq!(crossings.len(), 2, "in and out: {crossings:?}");
    for (t, x) in &crossings {
        assert!(
            (x - door.center.x).abs() < half - 0.3,
            "through the door at {t} s: x = {x}"
        );
    }
    assert!(crossings[1].0 > delivered, "it leaves after the delivery");
    let zone = world
        .zones
        .iter()
        .find(|z| z.name == "operating zone")
        .unwrap();
    let end = f.end_pos();
    let inside =
        (zone.min.x..=zone.max.x).contains(&end[0]) && (zone.min.y..=zone.max.y).contains(&end[1]);
    assert!(
        inside && end[2] == 0.0,
        "lands in the operating zone: {end:?}"
    );
}

#[test]
fn every_d1_file_flies_to_the_end_its_physics_dictates() {
    let Some(corpus) = shared("corpus/aerostack") else {
        return;
    };
    let dir = temp_dir("d1");
    // (file, exit code, why) in the default world (the section 5.1 room and its pole).
    let expected = [
        // AVOID_OBSTACLES on for the square: it goes round the pole and lands.
        ("d1_search_in_a_square_gregale.xml", 0, None),
        ("d1_square_with_pole.xml", 0, None),
        // MOVE (1, 0, 0) from the start without AVOID_OBSTACLES would fly straight at the pole,
        // 0.1 m from the line, below its top: the check in flight refuses it (the mission then
        // fails), and without that check it crashes.
        (
            "d1_wiki_example_gregale.xml",
            4,
            Some("collision with obstacle pole"),
        ),
    ];
    let mut files: Vec<String> = std::fs::read_dir(&corpus)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("d1_") && n.ends_with(".xml"))
        .collect();
    files.sort();
    let known: Vec<&str> = expected.iter().map(|e| e.0).collect();
    assert_eq!(
        files, known,
        "a new D1 file needs its expected outcome here"
    );
    for (file, code, crash) in expected {
        let bin = compile(&dir, file.trim_end_matches(".xml"), &corpus.join(file));
        let f = fly(&dir, &bin, None, &[]);
        assert_eq!(f.code, code, "{file}: {}", f.stdout);
        match crash {
            Some(why) => {
                assert_eq!(f.last()["status"], "failed", "{file}");
                assert!(f.stdout.contains("infeasible"), "{file}: {}", f.stdout);
                let unchecked = fly(&dir, &bin, None, &["--no-flight-checks"]);
                assert_eq!(unchecked.code, code, "{file}: {}", unchecked.stdout);
                assert_eq!(unchecked.last()["fault"], "collision", "{file}");
                assert!(
                    unchecked.stdout.contains(why),
                    "{file}: {}",
                    unchecked.stdout
                );
            }
            None => {
                assert_eq!(f.last()["status"], "completed", "{file}");
                assert_eq!(f.end_pos()[2], 0.0, "{file}: landed");
            }
        }
    }
}

#[test]
fn a_scenario_flown_twice_gives_the_same_bytes() {
    let dir = temp_dir("twice");
    let bin = compile(&dir, "search", &root().join("missions/search_5_1.xml"));
    for world in [None, Some("missions/worlds/marker_east.toml")] {
        let a = fly(&dir, &bin, world, &[]);
        let b = fly(&dir, &bin, world, &["--seed", "0"]);
        assert!(a.trace == b.trace, "{world:?}: the traces differ");
        assert!(a.plot == b.plot, "{world:?}: the plots differ");
        assert_eq!(a.stdout, b.stdout);
    }
    // Pacing to the wall clock changes nothing but the time it takes.
    let a = fly(&dir, &bin, None, &["--max-time", "0.3"]);
    let b = fly(&dir, &bin, None, &["--max-time", "0.3", "--realtime"]);
    assert_eq!(a.code, 4);
    assert!(
        a.stdout
            .contains("did not end within 0.3 simulated seconds"),
        "{}",
        a.stdout
    );
    assert_eq!(a.last()["fault"], "time_limit");
    assert!(a.trace == b.trace && a.plot == b.plot && a.stdout == b.stdout);
}

#[test]
fn the_trace_streams_to_standard_output() {
    let dir = temp_dir("stream");
    let bin = compile(&dir, "search", &root().join("missions/search_5_1.xml"));
    let file = fly(&dir, &bin, None, &[]);
    let o = run(
        env!("CARGO_BIN_EXE_tmlrt"),
        &[&bin, "--sim", "--trace", "-"],
    );
    assert_eq!(o.status.code(), Some(0));
    assert!(o.stdout == file.trace, "the same lines as the file");
    let summary = text(&o.stderr);
    assert!(
        summary.contains("task Search the square/Go to corner A"),
        "{summary}"
    );
    assert!(summary.contains("outcome: completed"), "{summary}");
}

#[test]
fn bad_worlds_and_options_are_usage_errors() {
    let dir = temp_dir("usage");
    let bin = compile(&dir, "search", &root().join("missions/search_5_1.xml"));
    let tmlrt = |args: &[&str]| run(env!("CARGO_BIN_EXE_tmlrt"), args);
    let world = "missions/broken/worlds/TML0901_misspelt_key.toml";
    let o = tmlrt(&[&bin, "--sim", "--world", world]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.contains("error[TML0901]"), "{err}");
    assert!(
        err.contains(&format!("{world}:")),
        "a line and column: {err}"
    );
    assert!(err.contains("help: "), "{err}");
    assert!(o.stdout.is_empty(), "nothing flies");
    for args in [
        &[&bin[..], "--sim", "--world", "missions/absent.toml"][..],
        &[&bin[..], "--sim", "--max-time", "0"][..],
        &[&bin[..], "--sim", "--max-time", "nan"][..],
        &[&bin[..], "--sim", "--sample-every", "0.001"][..],
        &[&bin[..], "--sim", "--seed", "-1"][..],
        &[&bin[..], "--world", "missions/default_world.toml"][..],
        &[&bin[..], "--sim", "--plot", &bin[..]][..],
        &[
            &bin[..],
            "--sim",
            "--script",
            "missions/scripts/search_5_1_found.toml",
        ][..],
    ] {
        let o = tmlrt(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
    }
}

#[test]
fn the_committed_plots_exist_and_parse() {
    let plots = root().join("docs/plots");
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let generate = std::fs::read_to_string(plots.join("generate.sh")).unwrap();
    let mut committed: Vec<String> = std::fs::read_dir(&plots)
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            name.strip_suffix(".svg").map(str::to_owned)
        })
        .collect();
    committed.sort();
    let mut shown: Vec<String> = readme
        .split("(docs/plots/")
        .skip(1)
        .filter_map(|rest| rest.split_once(".svg)").map(|(name, _)| name.to_owned()))
        .collect();
    shown.sort();
    shown.dedup();
    assert_eq!(
        committed, shown,
        "docs/plots/ holds exactly the plots the README shows"
    );
    assert!(committed.len() >= 10, "{committed:?}");
    for name in &committed {
        let svg = std::fs::read_to_string(plots.join(format!("{name}.svg"))).unwrap();
        let mut reader = quick_xml::Reader::from_str(&svg);
        let mut elements = 0;
        loop {
            match reader.read_event() {
                Ok(quick_xml::events::Event::Eof) => break,
                Ok(quick_xml::events::Event::Start(_) | quick_xml::events::Event::Empty(_)) => {
                    elements += 1
                }
                Ok(_) => {}
                Err(e) => panic!("{name}.svg does not parse: {e}"),
            }
        }
        assert!(svg.contains("<svg") && elements > 10, "{name}.svg");
        assert!(
            generate.contains(&format!("fly {name} ")),
            "docs/plots/generate.sh draws {name}.svg"
        );
    }
}
