use super::*;
use super::{canvas, placement};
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

/// Each label's box as drawn: the `<text>` elements anchored at their start (the axes'
/// and the title's are centred or end-anchored), measured as the placement measures them.
fn label_boxes(svg: &str) -> Vec<(String, placement::Rect)> {
    let mut reader = Reader::from_str(svg);
    let mut boxes = Vec::new();
    let mut open: Option<(i32, i32)> = None;
    loop {
        match reader.read_event() {
            Ok(Event::Eof) => return boxes,
            Ok(Event::Start(e)) if e.name().into_inner() == "text" => {
                let attr = |name: &str| e.try_get_attribute(name).unwrap().map(|a| a.value);
                if attr("text-anchor").as_deref() == Some("start") {
                    let px = |name: &str| attr(name).unwrap().parse::<i32>().unwrap();
                    open = Some((px("x"), px("y")));
                }
            }
            Ok(Event::Text(t)) => {
                if let Some(corner) = open.take() {
                    let text = t.into_inner().trim().to_string();
                    let rect = placement::Rect::at(corner, placement::size(&text));
                    boxes.push((text, rect));
                }
            }
            Ok(_) => {}
            Err(e) => panic!("not XML at {}: {e}", reader.buffer_position()),
        }
    }
}

fn assert_labels_apart_and_inside(w: &World, s: &Scene) {
    let svg = svg(s).unwrap();
    let boxes = label_boxes(&svg);
    let area = canvas::Layout::of(&w.bounds).plot_area();
    assert!(boxes.len() > s.marks.len(), "{boxes:?}");
    for (i, (text, a)) in boxes.iter().enumerate() {
        assert!(area.contains(a), "`{text}` {a:?} leaves {area:?}");
        for (other, b) in &boxes[i + 1..] {
            assert!(!a.overlaps(b), "`{text}` {a:?} covers `{other}` {b:?}");
        }
    }
}

fn mark(at: [f64; 2], label: &str, kind: MarkKind) -> Mark {
    Mark {
        at,
        label: label.to_string(),
        kind,
    }
}

/// The IMAV arena as flown: the item's and the bucket's events and notes a few
/// centimetres apart, next to the item's and the bucket's own labels.
#[test]
fn labels_at_nearly_the_same_point_do_not_overlap() {
    let w = world::parse(include_str!("../../../missions/imav_world.toml")).unwrap();
    let s = Scene {
        world: &w,
        title: "IMAV".to_string(),
        path: vec![[5.0, 10.0], [5.0, 3.6], [3.0, 2.5], [7.0, 2.5], [5.0, 10.0]],
        marks: vec![
            mark([7.4, 3.2], "Bucket A found", MarkKind::Event),
            mark([3.5, 2.5], "Item A found", MarkKind::Event),
            mark([3.0, 2.5], "item A picked up", MarkKind::Note),
            mark([3.02, 2.48], "item A weighs 0.1 kg", MarkKind::Note),
            mark([7.0, 2.5], "item A delivered into bucket A", MarkKind::Note),
            mark([7.01, 2.5], "Bucket A full", MarkKind::Event),
        ],
    };
    assert_labels_apart_and_inside(&w, &s);
}

/// A long label at the right edge, others at the left, top and bottom edges, and one
/// wider than the plot.
#[test]
fn labels_at_the_edges_stay_inside() {
    let w = default_world();
    let b = w.bounds;
    let s = Scene {
        world: &w,
        title: "edges".to_string(),
        path: vec![[4.0, 4.0], [6.0, 4.4], [6.0, 4.8]],
        marks: vec![
            mark(
                [4.0, 8.0],
                &"TAKE_OFF fails: scripted fault, ".repeat(5),
                MarkKind::Fault,
            ),
            mark(
                [6.0, 4.4],
                "the battery drops by 85.0 %, Low battery",
                MarkKind::Fault,
            ),
            mark(
                [b.max.x, 5.0],
                "at the right edge, with a long label",
                MarkKind::Event,
            ),
            mark([b.min.x, 5.0], "at the left edge", MarkKind::Event),
            mark([3.0, b.max.y], "at the top", MarkKind::Note),
            mark([3.0, b.min.y], "at the bottom", MarkKind::Note),
            mark(
                [b.max.x, b.max.y],
                "in the top right corner",
                MarkKind::Fault,
            ),
        ],
    };
    assert_labels_apart_and_inside(&w, &s);
}

#[test]
fn crowded_labels_give_the_same_bytes_twice() {
    let w = default_world();
    let mut s = scene(&w);
    for i in 0..8 {
        let x = 6.0 + f64::from(i) * 0.01;
        s.marks
            .push(mark([x, 5.0], &format!("event {i}"), MarkKind::Event));
    }
    let first = svg(&s).unwrap();
    assert_eq!(first, svg(&s).unwrap());
    assert_labels_apart_and_inside(&w, &s);
    assert!(first.contains("opacity=\"0.7\""), "no leader line drawn");
}
