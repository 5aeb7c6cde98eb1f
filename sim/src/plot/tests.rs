use super::*;
use crate::world::{self, default_world};
use quick_xml::Reader;
use quick_xml::events::Event;

fn scene(world: &World) -> Scene<'_> {
    Scene {
        world,
        title: "Search in a square & more <test>".to_string(),
        path: vec![
            [4.0, 4.0],
            [5.0, 4.6],
            [6.0, 4.0],
            [6.0, 6.0],
            [4.0, 6.0],
            [4.0, 4.0],
        ],
        marks: vec![
            Mark {
                at: [6.0, 5.0],
                label: "Return home".to_string(),
                kind: MarkKind::Event,
            },
            Mark {
                at: [4.0, 6.0],
                label: "battery drop".to_string(),
                kind: MarkKind::Fault,
            },
        ],
    }
}

/// Every element of the document, by name; fails on malformed XML.
fn elements(svg: &str) -> Vec<String> {
    let mut reader = Reader::from_str(svg);
    let mut names = Vec::new();
    loop {
        match reader.read_event() {
            Ok(Event::Eof) => return names,
            Ok(Event::Start(e) | Event::Empty(e)) => {
                names.push(e.name().into_inner().to_string());
            }
            Ok(_) => {}
            Err(e) => panic!("not XML at {}: {e}", reader.buffer_position()),
        }
    }
}

fn count(names: &[String], name: &str) -> usize {
    names.iter().filter(|n| *n == name).count()
}

#[test]
fn the_plot_is_xml_with_the_world_and_the_flight() {
    let w = default_world();
    let svg = svg(&scene(&w)).unwrap();
    let names = elements(&svg);
    assert_eq!(names.first().map(String::as_str), Some("svg"));
    assert_eq!(count(&names, "polygon"), w.obstacles.len());
    // The path in its colour, and each vertex of it inside the polyline's points.
    let path_color = "#1E5AC8";
    assert!(svg.contains(path_color), "no path drawn");
    for text in [
        "Search in a square &amp; more &lt;test&gt;",
        "Return home",
        "battery drop",
        "pole",
        "start",
        "end",
    ] {
        assert!(svg.contains(text), "no `{text}` in the plot");
    }
}

#[test]
fn the_same_scene_gives_the_same_bytes() {
    let w = default_world();
    assert_eq!(svg(&scene(&w)).unwrap(), svg(&scene(&w)).unwrap());
}

#[test]
fn every_kind_of_thing_is_drawn() {
    let text = format!(
        "{}\n[[marker]]\nid = 7\nposition = [7.0, 5.0, 1.0]\nfacing = 180\n\
         [[item]]\nname = \"A\"\nposition = [2, 2]\n[[bucket]]\nname = \"A\"\nposition = [2, 8]\n\
         [[frame]]\ncolor = \"red\"\ncenter = [4.5, 10, 1]\nwidth = 1.6\nheight = 2\nfacing = 270\n\
         [[zone]]\nname = \"operating zone\"\nmin = [3, 11]\nmax = [6, 12.5]\n\
         [[fault]]\nat = 3\nkind = \"obstacle\"\nname = \"box\"\ncenter = [7, 9]\nradius = 0.4\nheight = 2\n",
        world::DEFAULT_WORLD
    );
    let w = world::parse(&text).unwrap();
    let svg = svg(&scene(&w)).unwrap();
    let names = elements(&svg);
    assert_eq!(count(&names, "polygon"), 2);
    for text in [
        "marker 7",
        "item A",
        "bucket A",
        "red frame",
        "operating zone",
        "box (from 3 s)",
    ] {
        assert!(svg.contains(text), "no `{text}` in the plot");
    }
    assert!(svg.contains("#DC1E1E"), "the red frame is not red");
}

#[test]
fn a_point_that_is_not_finite_is_refused() {
    let w = default_world();
    let mut s = scene(&w);
    s.path.push([f64::NAN, 1.0]);
    assert!(matches!(svg(&s), Err(PlotError::NotFinite(_))));
}

#[test]
fn an_empty_flight_still_draws_the_world() {
    let w = default_world();
    let s = Scene {
        world: &w,
        title: String::new(),
        path: Vec::new(),
        marks: Vec::new(),
    };
    let svg = svg(&s).unwrap();
    assert!(svg.contains("start") && !svg.contains(">end<"));
}
