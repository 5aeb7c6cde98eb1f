//! The encoding round-trips, is deterministic, and loads; stripping drops exactly the debug
//! section; the disassembly names everything.

mod programs;

use tml_runtime::{binary, disasm, load, verify};

fn all() -> Vec<(&'static str, tml_runtime::Program)> {
    vec![
        ("simple", programs::simple()),
        ("imav", programs::imav()),
        ("large", programs::large(40)),
    ]
}

#[test]
fn write_then_read_is_the_same_program() {
    for (name, program) in all() {
        for p in [program.clone(), binary::strip(&program)] {
            let bytes = binary::write(&p);
            assert_eq!(binary::read(&bytes).as_ref(), Ok(&p), "{name}");
            assert_eq!(binary::write(&p), bytes, "{name}: writing is deterministic");
            let loaded = load(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(loaded.program(), &p);
        }
    }
}

#[test]
fn the_built_programs_verify() {
    for (name, program) in all() {
        let v = verify(program).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(v.max_depth() >= 2);
    }
    assert_eq!(verify(programs::imav()).unwrap().max_depth(), 4);
    assert_eq!(verify(programs::simple()).unwrap().max_depth(), 2);
}

#[test]
fn stripping_drops_the_debug_section_and_its_flag() {
    let program = programs::imav();
    let full = binary::write(&program);
    let stripped = binary::write(&binary::strip(&program));
    assert!(stripped.len() < full.len());
    assert_eq!(u16::from_le_bytes([full[6], full[7]]), 1);
    assert_eq!(u16::from_le_bytes([stripped[6], stripped[7]]), 0);
    let kinds =
        |bytes: &[u8]| -> Vec<u8> { programs::sections(bytes).iter().map(|s| s.kind).collect() };
    assert_eq!(kinds(&full).last(), Some(&10));
    assert_eq!(kinds(&stripped), kinds(&full)[..kinds(&full).len() - 1]);
    assert_eq!(binary::read(&stripped).unwrap().debug, None);
    let stripped = binary::strip(&program);
    assert_eq!(stripped.debug, None);
    assert!(stripped.vocabulary.names().all(|n| n.text.is_none()));
    assert_eq!(stripped.states, program.states);
}

#[test]
fn the_checksum_is_crc32_ieee_over_everything_after_the_header() {
    let bytes = binary::write(&programs::simple());
    let stored = u32::from_le_bytes(bytes[12..16].try_into().unwrap());
    assert_eq!(stored, programs::crc32(&bytes[16..]));
    assert_eq!(programs::crc32(b"123456789"), 0xCBF4_3926);
    assert_eq!(&bytes[..4], b"TMLB");
    assert_eq!(
        u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize,
        bytes.len()
    );
}

#[test]
fn the_layout_is_contiguous_and_in_kind_order() {
    let bytes = binary::write(&programs::imav());
    let table = programs::sections(&bytes);
    assert!(table.windows(2).all(|w| w[0].kind < w[1].kind));
    assert!(
        table
            .windows(2)
            .all(|w| w[0].offset + w[0].len == w[1].offset)
    );
    let last = table.last().unwrap();
    assert_eq!(last.offset + last.len, bytes.len());
}

#[test]
fn stripped_names_bind_by_hash() {
    let p = binary::strip(&programs::imav());
    let v = &p.vocabulary;
    let land = v.action("LAND").expect("bound by hash");
    assert!(v.actions[land as usize].name.text.is_none());
    assert_eq!(
        v.actions[land as usize].name.to_string(),
        format!("#{:08x}", crc32fast::hash(b"LAND"))
    );
    assert_eq!(v.action("LANDING"), None);
}

#[test]
fn the_disassembly_lists_every_table_with_locations() {
    let text = disasm::print(&verify(programs::imav()).unwrap());
    for needle in [
        "mission \"test mission\" from mission.xml",
        "12 states, ",
        "action 3 MEMORIZE_POINT (memorize) (instant: does not command the vehicle)",
        "argument 0 direction {front, back, left, right}",
        "parameter 1 aruco_visual_markers: set of numbers from the vehicle, while skill RECOGNIZE_ARUCO_MARKERS is on",
        "point 2 = (8.25, 3, 2)",
        "text 0 = \"searching\"",
        "label 0 = home",
        "s0 (mission) compound of 5, entry on AVOID_OBSTACLES, exit off AVOID_OBSTACLES",
        "    s3 \"search\" compound of 4, repeat 3, if c",
        "home is known",
        "      s7 \"search/look\" compound of 2, repeat 2, entry on RECOGNIZE_ARUCO_MARKERS",
        "        s8 \"search/look/flip\" leaf: call ",
        "FLIP(direction = left)",
        "SAY(message = \"searching\", loud = yes)",
        "GO_TO_POINT(coordinates = home)",
        "GO_TO_POINT(coordinates = (4, -2, 1.5), speed = 1.5)",
        "battery_charge_percentage > 25",
        "aruco_visual_markers includes 7",
        "e0 \"low battery\" in s0 (mission) when c",
        "then end aborted",
        "then abort s3 \"search\"",
        "then repeat the interrupted leaf",
        "then continue",
        "then next",
        "then jump to s10 \"back\"",
        "then repeat s7 \"search/look\"",
        "not in s7",
        "@ mission.xml:",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    let stripped = disasm::print(&verify(binary::strip(&programs::imav())).unwrap());
    assert!(!stripped.contains("@ "), "{stripped}");
    assert!(stripped.contains("mission (stripped: no debug section)"));
    assert!(stripped.contains("    s3 compound of 4"));
    let hash = |name: &str| crc32fast::hash(name.as_bytes());
    let go_home = format!(
        "#{:08x}(#{:08x} = label 0)",
        hash("GO_TO_POINT"),
        hash("coordinates")
    );
    assert!(stripped.contains(&go_home), "{stripped}");
    assert_eq!(text, disasm::print(&verify(programs::imav()).unwrap()));
}
