//! A rough speed check (run with `--release -- --ignored --nocapture`): simulated seconds per
//! wall second for the paper's mission, with and without the pole (planning).

mod support;

use support::test_world::{empty_room, room};
use support::{compile, fly};

#[test]
#[ignore]
fn speed() {
    let xml = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/corpus/aerostack/d1_search_in_a_square_gregale.xml"
    ))
    .expect("the paper's mission");
    let v = compile(&xml);
    for (name, w) in [("empty", empty_room()), ("pole", room())] {
        let start = std::time::Instant::now();
        let mut simulated = 0.0;
        for _ in 0..20 {
            simulated += fly(&w, &v, 0, 300.0).last().t;
        }
        let wall = start.elapsed().as_secs_f64();
        println!("{name}: {:.0}x real time", simulated / wall);
    }
}
