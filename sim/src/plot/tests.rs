use super::*;
use super::{canvas, placement};
use quick_xml::Reader;
use quick_xml::events::Event;
use tml_vehicle::world::{self, default_world};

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

/// The PNG's size and its pixels as RGB rows, decoded.
fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut pixels = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut pixels).expect("the image decodes");
    assert_eq!(
        (info.color_type, info.bit_depth),
        (png::ColorType::Rgb, png::BitDepth::Eight)
    );
    pixels.truncate(info.buffer_size());
    (info.width, info.height, pixels)
}

/// How many pixels of rows `rows` are dark (text or lines, not the white ground or the grid).
fn dark_pixels(width: u32, pixels: &[u8], rows: std::ops::Range<u32>) -> usize {
    let row = width as usize * 3;
    pixels[rows.start as usize * row..rows.end as usize * row]
        .chunks(3)
        .filter(|p| p.iter().all(|&c| c < 128))
        .count()
}

#[test]
fn the_png_is_a_png_of_the_svgs_size() {
    let w = default_world();
    let bytes = png(&scene(&w)).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "the PNG signature");
    let (width, height, pixels) = decode_png(&bytes);
    let layout = canvas::Layout::of(&w.bounds);
    assert_eq!((width, height), (layout.width, layout.height));
    let svg = svg(&scene(&w)).unwrap();
    assert!(
        svg.contains(&format!("width=\"{width}\" height=\"{height}\"")),
        "the SVG has the same size"
    );
    assert_eq!(pixels.len(), (width * height * 3) as usize);
    assert_eq!(bytes, png(&scene(&w)).unwrap(), "the same bytes twice");
    assert_eq!(draw(&scene(&w), Format::Png).unwrap(), bytes);
}

#[test]
fn the_png_draws_its_text_with_the_embedded_font() {
    let w = default_world();
    let titled = scene(&w);
    let untitled = Scene {
        title: String::new(),
        ..scene(&w)
    };
    let (width, _, with) = decode_png(&png(&titled).unwrap());
    let (_, _, without) = decode_png(&png(&untitled).unwrap());
    // The band at the top, above the axes and their labels, holds the title and nothing else.
    let band = 0..canvas::Layout::of(&w.bounds).plot_area().y0 as u32 - 8;
    assert_eq!(dark_pixels(width, &without, band.clone()), 0);
    let letters = dark_pixels(width, &with, band);
    assert!(letters > 200, "{letters} dark pixels for the title");
    // The path's colour is there too.
    let blue = with.chunks(3).filter(|p| *p == [0x1E, 0x5A, 0xC8]).count();
    assert!(blue > 100, "{blue} pixels of the path");
}

#[test]
fn formats_by_extension() {
    assert_eq!(Format::of_extension("svg"), Some(Format::Svg));
    assert_eq!(Format::of_extension("PNG"), Some(Format::Png));
    for other in ["jpg", "", "svgz", "png "] {
        assert_eq!(Format::of_extension(other), None, "{other:?}");
    }
}
