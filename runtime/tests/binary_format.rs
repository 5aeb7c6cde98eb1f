//! The decoder's refusals: every header field, the section table, reserved bytes and tags, each
//! with its offset; and hostile counts refused before anything is allocated for them (a counting
//! allocator measures what loading allocates).

#[path = "support/programs.rs"]
mod programs;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use tml_runtime::{LoadError, binary, load};

struct Counting;

thread_local! {
    static ALLOCATED: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATED.try_with(|a| a.set(a.get() + layout.size()));
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATED.try_with(|a| a.set(a.get() + new_size));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Loads and returns the error with the bytes this thread allocated meanwhile.
fn refused(bytes: &[u8]) -> (LoadError, usize) {
    let before = ALLOCATED.with(Cell::get);
    let e = load(bytes).map(|_| ()).expect_err("refused");
    (e, ALLOCATED.with(Cell::get) - before)
}

fn section_at(bytes: &[u8], kind: u16) -> usize {
    let count = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    (0..count)
        .map(|i| 24 + 12 * i)
        .find(|&at| u16::from_le_bytes([bytes[at], bytes[at + 1]]) == kind)
        .map(|at| u32::from_le_bytes(bytes[at + 4..at + 8].try_into().unwrap()) as usize)
        .expect("the section is present")
}

fn patch(bytes: &[u8], at: usize, with: &[u8]) -> Vec<u8> {
    let mut out = bytes.to_vec();
    out[at..at + with.len()].copy_from_slice(with);
    programs::fix_checksum(&mut out);
    out
}

fn assert_refused(bytes: &[u8], offset: usize, reason: &str) {
    let (e, _) = refused(bytes);
    assert_eq!(e.offset, offset, "{e}");
    assert!(e.reason.contains(reason), "{e} does not say {reason:?}");
}

#[test]
fn the_header_fields() {
    let good = binary::write(&programs::imav());
    assert_refused(&good[..10], 10, "shorter than the 24-byte header");
    assert_refused(
        &patch(&good, 0, b"TMLX"),
        0,
        "the magic bytes are not `TMLB`",
    );
    assert_refused(
        &patch(&good, 4, &2u16.to_le_bytes()),
        4,
        "format version 2 is not supported (this reader reads version 1)",
    );
    assert_refused(
        &patch(&good, 6, &3u16.to_le_bytes()),
        6,
        "unknown header flags 0x0003",
    );
    assert_refused(
        &patch(&good, 6, &0u16.to_le_bytes()),
        8,
        "a debug section is present but header flag 0 says there is none",
    );
    let stripped = binary::write(&binary::strip(&programs::imav()));
    assert_refused(
        &patch(&stripped, 6, &1u16.to_le_bytes()),
        8,
        "header flag 0 announces a debug section",
    );
    assert_refused(
        &patch(&good, 10, &[0, 1]),
        10,
        "reserved header bytes 10..12",
    );
    assert_refused(
        &patch(&good, 12, &(good.len() as u32 + 1).to_le_bytes()),
        12,
        &format!(
            "the header says the file is {} bytes, but it is {}",
            good.len() + 1,
            good.len()
        ),
    );
    let mut bad_crc = good.clone();
    bad_crc[16] ^= 1;
    assert_refused(&bad_crc, 16, "checksum mismatch");
    assert_refused(
        &patch(&good, 20, &[0, 0, 0, 9]),
        20,
        "reserved header bytes 20..24",
    );
}

#[test]
fn the_section_table() {
    let good = binary::write(&programs::imav());
    let entry = |i: usize| 24 + 12 * i;
    assert_refused(
        &patch(&good, entry(14), &16u16.to_le_bytes()),
        entry(14),
        "unknown section kind 16",
    );
    assert_refused(
        &patch(&good, entry(1), &1u16.to_le_bytes()),
        entry(1),
        "section vocabulary after section vocabulary",
    );
    assert_refused(
        &patch(&good, entry(0) + 2, &[1]),
        entry(0) + 2,
        "reserved section table bytes",
    );
    assert_refused(
        &patch(&good, entry(0) + 4, &0u32.to_le_bytes()),
        entry(0) + 4,
        "section vocabulary starts at byte 0, not at 204",
    );
    assert_refused(
        &patch(&good, entry(14) + 8, &u32::MAX.to_le_bytes()),
        entry(14) + 8,
        "runs past the end of the file",
    );
    // A shorter last section leaves bytes after it.
    let debug_len = u32::from_le_bytes(good[entry(14) + 8..entry(14) + 12].try_into().unwrap());
    assert_refused(
        &patch(&good, entry(14) + 8, &(debug_len - 1).to_le_bytes()),
        good.len() - 1,
        "1 bytes follow the last section",
    );
    // A section missing: the table claims 13 sections with labels' entry dropped.
    let stripped = binary::write(&binary::strip(&programs::imav()));
    let mut fewer = stripped.clone();
    fewer[8..10].copy_from_slice(&13u16.to_le_bytes());
    let (e, _) = refused(&{
        programs::fix_checksum(&mut fewer);
        fewer
    });
    assert!(e.reason.contains("starts at byte"), "{e}");
}

#[test]
fn records_reserved_bytes_and_tags() {
    let good = binary::write(&programs::imav());
    let states = section_at(&good, 5);
    assert_refused(
        &patch(&good, states + 4, &[2]),
        states + 4,
        "in section states: unknown state kind 2",
    );
    assert_refused(
        &patch(&good, states + 6, &[1]),
        states + 6,
        "in section states: a reserved byte is not zero",
    );
    let leaf = states + 52; // state 1 is a leaf
    assert_refused(
        &patch(&good, leaf + 12, &[1]),
        leaf + 12,
        "a leaf's reserved payload word is not zero",
    );
    let conditions = section_at(&good, 7);
    assert_refused(
        &patch(&good, conditions, &[9]),
        conditions,
        "unknown condition kind 9",
    );
    assert_refused(
        &patch(&good, conditions + 3, &[2]),
        conditions + 3,
        "flag byte 2 is neither 0 nor 1",
    );
    let c1 = conditions + 12; // a comparison
    assert_refused(&patch(&good, c1 + 1, &[7]), c1 + 1, "unknown comparison 7");
    assert_refused(&patch(&good, c1 + 2, &[3]), c1 + 2, "unknown value kind 3");
    let effects = section_at(&good, 9);
    assert_refused(
        &patch(&good, effects, &[2]),
        effects,
        "unknown effect kind 2",
    );
    let arguments = section_at(&good, 11);
    assert_refused(
        &patch(&good, arguments + 4, &[6]),
        arguments + 4,
        "unknown argument kind 6",
    );
    let events = section_at(&good, 13);
    assert_refused(
        &patch(&good, events + 20, &[6]),
        events + 20,
        "unknown termination kind 6",
    );
    assert_refused(
        &patch(&good, events + 21, &[3]),
        events + 21,
        "unknown outcome 3",
    );
    assert_refused(
        &patch(&good, events + 28 + 21, &[1]),
        events + 28 + 21,
        "the outcome byte of a non-ending termination is not zero",
    );
    let numbers = section_at(&good, 2);
    let entry = 24 + 12;
    let len = u32::from_le_bytes(good[entry + 8..entry + 12].try_into().unwrap());
    let mut odd = patch(&good, entry + 8, &(len - 1).to_le_bytes());
    // the points section now starts one byte early
    odd = patch(
        &odd,
        entry + 12 + 4,
        &((numbers + len as usize - 1) as u32).to_le_bytes(),
    );
    let points_len = u32::from_le_bytes(good[entry + 20..entry + 24].try_into().unwrap());
    odd = patch(&odd, entry + 20, &(points_len + 1).to_le_bytes());
    let (e, _) = refused(&odd);
    assert!(
        e.reason.contains("is not a multiple of its 8-byte record"),
        "{e}"
    );
    let vocabulary = section_at(&good, 1);
    assert_refused(
        &patch(&good, vocabulary + 8, &[0xff]),
        vocabulary + 8,
        "a string is not valid UTF-8",
    );
}

#[test]
fn hostile_counts_are_refused_before_allocating() {
    // 40 bytes whose header claims 65535 sections.
    let mut tiny = vec![0u8; 40];
    tiny[..4].copy_from_slice(b"TMLB");
    tiny[4..6].copy_from_slice(&1u16.to_le_bytes());
    tiny[8..10].copy_from_slice(&u16::MAX.to_le_bytes());
    tiny[12..16].copy_from_slice(&40u32.to_le_bytes());
    tiny[24..28].copy_from_slice(&u32::MAX.to_le_bytes());
    programs::fix_checksum(&mut tiny);
    let (e, allocated) = refused(&tiny);
    assert_eq!(e.offset, 8, "{e}");
    assert!(allocated < 4096, "{allocated} bytes allocated");

    let good = binary::write(&programs::imav());
    let max = u32::MAX.to_le_bytes();
    let texts = section_at(&good, 4);
    let vocabulary = section_at(&good, 1);
    let debug = section_at(&good, 15);
    for (what, at) in [
        ("texts count", texts),
        ("actions count", vocabulary),
        ("first action name length", vocabulary + 4),
        ("debug file name length", debug),
    ] {
        let bytes = patch(&good, at, &max);
        let (e, allocated) = refused(&bytes);
        assert_eq!(e.offset, at, "{what}: {e}");
        assert!(
            e.reason.contains("a count of 4294967295 records"),
            "{what}: {e}"
        );
        assert!(
            allocated < 16 * good.len(),
            "{what}: {allocated} bytes allocated for a {}-byte file",
            good.len()
        );
    }
    let entry = 24 + 12 * 14;
    let (e, allocated) = refused(&patch(&good, entry + 8, &max));
    assert!(e.reason.contains("runs past the end"), "{e}");
    assert!(allocated < 4096, "{allocated}");
}

#[test]
fn loading_allocates_in_proportion_to_the_file() {
    let bytes = binary::write(&programs::large(40));
    let before = ALLOCATED.with(Cell::get);
    let v = load(&bytes).unwrap();
    let allocated = ALLOCATED.with(Cell::get) - before;
    assert!(
        allocated < 8 * bytes.len(),
        "{allocated} bytes allocated for {}",
        bytes.len()
    );
    drop(v);
}
