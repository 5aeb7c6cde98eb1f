//! The decoder's refusals: every header field, the section table, reserved bytes and tags, each
//! with its offset; and hostile counts refused before anything is allocated for them (a counting
//! allocator measures what loading allocates).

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

use programs::{HEADER, section_at, sections};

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
    assert_refused(&good[..10], 10, "shorter than the 16-byte header");
    assert_refused(
        &patch(&good, 0, b"TMLX"),
        0,
        "the magic bytes are not `TMLB`",
    );
    assert_refused(
        &patch(&good, 4, &1u16.to_le_bytes()),
        4,
        "format version 1 is not supported (this reader reads version 3)",
    );
    assert_refused(
        &patch(&good, 6, &3u16.to_le_bytes()),
        6,
        "unknown header flags 0x0003",
    );
    assert_refused(
        &patch(&good, 6, &0u16.to_le_bytes()),
        6,
        "a debug section is present but header flag 0 says there is none",
    );
    let stripped = binary::write(&binary::strip(&programs::imav()));
    assert_refused(
        &patch(&stripped, 6, &1u16.to_le_bytes()),
        6,
        "header flag 0 announces a debug section",
    );
    assert_refused(
        &patch(&good, 8, &(good.len() as u32 + 1).to_le_bytes()),
        8,
        &format!(
            "the header says the file is {} bytes, but it is {}",
            good.len() + 1,
            good.len()
        ),
    );
    let mut bad_crc = good.clone();
    bad_crc[12] ^= 1;
    assert_refused(&bad_crc, 12, "checksum mismatch");
}

#[test]
fn the_section_table() {
    let good = binary::write(&programs::imav());
    let table = sections(&good);
    let last = *table.last().unwrap();
    assert_refused(
        &patch(&good, last.entry, &[11]),
        last.entry,
        "unknown section kind 11",
    );
    assert_refused(
        &patch(&good, table[1].entry, &[1]),
        table[1].entry,
        "section vocabulary after section vocabulary",
    );
    assert_refused(
        &patch(&good, table[0].len_at, &[0]),
        table[0].len_at,
        "section vocabulary is empty",
    );
    // The last length one byte short leaves a byte after the last section.
    let mut shorter = good.clone();
    shorter[last.len_at] -= 1;
    programs::fix_checksum(&mut shorter);
    assert!(
        !last.len.is_multiple_of(128),
        "the length's low byte can be decremented"
    );
    assert_refused(&shorter, good.len() - 1, "1 bytes follow the last section");
    let mut longer = good.clone();
    longer[last.len_at] += 1;
    programs::fix_checksum(&mut longer);
    let (e, _) = refused(&longer);
    assert!(e.reason.contains("runs past the end of the file"), "{e}");
    // A count claiming more sections than there are bytes for.
    let (e, _) = refused(&patch(&good, HEADER, &[0x7f]));
    assert!(e.reason.contains("in the section table"), "{e}");
}

#[test]
fn records_flags_and_varints() {
    let good = binary::write(&programs::imav());
    let states = section_at(&good, 7);
    assert_refused(
        &patch(&good, states, &[0x10]),
        states,
        "in section states: unknown state flags 0x10",
    );
    let conditions = section_at(&good, 5);
    // The first comparison (head byte 0b0vvccc00); comparison 7 does not exist.
    let mut at = conditions;
    while good[at] & 3 != 0 {
        at = match good[at] & 3 {
            3 => at + 1,
            _ => programs::varint(&good, at + 1).1,
        };
    }
    let head = good[at];
    assert_refused(
        &patch(&good, at, &[head | 7 << 2]),
        at,
        "unknown comparison 7",
    );
    assert_refused(
        &patch(&good, at, &[head | 3 << 5]),
        at,
        "unknown value kind 3",
    );
    assert_refused(
        &patch(&good, conditions, &[0x80 | 1]),
        conditions,
        "unknown condition bits",
    );
    let calls = section_at(&good, 6);
    // call 0: action, argument count; the first call with an argument is found by scanning.
    let program = programs::imav();
    let first = program
        .calls
        .iter()
        .position(|c| c.arguments.len > 0)
        .unwrap();
    let layout_ok = binary::read(&good).unwrap();
    assert_eq!(layout_ok.calls.len(), program.calls.len());
    let mut at = calls;
    for _ in 0..first {
        let (_, next) = programs::varint(&good, at);
        let (n, mut next) = programs::varint(&good, next);
        for _ in 0..n {
            next = programs::varint(&good, next).1;
            next = programs::varint(&good, next).1;
        }
        at = next;
    }
    let argument = programs::varint(&good, programs::varint(&good, at).1).1;
    assert_refused(
        &patch(&good, argument, &[good[argument] & !7 | 6]),
        argument,
        "unknown argument kind 6",
    );
    let events = section_at(&good, 8);
    let termination = programs::varint(&good, events).1;
    assert_refused(
        &patch(&good, termination, &[6]),
        termination,
        "unknown termination kind 6",
    );
    assert_refused(
        &patch(&good, termination, &[5 | 3 << 3]),
        termination,
        "unknown outcome 3",
    );
    assert_refused(
        &patch(&good, termination, &[1 | 1 << 3]),
        termination,
        "unknown termination bits",
    );
}

/// The file with the labels section (one varint) replaced by `content`, the section's length,
/// the file's length and the checksum fixed up: only what is in the section can be refused.
fn with_labels(good: &[u8], content: &[u8]) -> (Vec<u8>, usize) {
    let labels = *sections(good).iter().find(|s| s.kind == 9).unwrap();
    assert_eq!(labels.len, 1, "the labels section is one byte");
    assert!(
        labels.len + content.len() < 128,
        "its length stays one byte"
    );
    let mut bytes = good[..labels.offset].to_vec();
    bytes[labels.len_at] = content.len() as u8;
    bytes.extend_from_slice(content);
    bytes.extend_from_slice(&good[labels.offset + 1..]);
    let total = bytes.len() as u32;
    bytes[8..12].copy_from_slice(&total.to_le_bytes());
    programs::fix_checksum(&mut bytes);
    (bytes, labels.offset)
}

#[test]
fn varints_have_one_encoding() {
    let good = binary::write(&programs::imav());
    let (same, _) = with_labels(&good, &[2]);
    assert_eq!(same, good, "the program has 2 labels");
    // 2 as 0x82 0x00: the same value in a longer form, refused at its last byte.
    let (overlong, at) = with_labels(&good, &[0x82, 0x00]);
    assert_refused(
        &overlong,
        at + 1,
        "in section labels: a varint is not in its shortest form",
    );
    // Six bytes for a 32-bit field: refused at the fifth, the last a 32-bit varint may take.
    let (long, at) = with_labels(&good, &[0x82, 0x80, 0x80, 0x80, 0x80, 0x00]);
    assert_refused(&long, at + 4, "in section labels: a varint is too long");
    // 2^35 - 1 in five bytes: wider than the field.
    let (wide, at) = with_labels(&good, &[0xff, 0xff, 0xff, 0xff, 0x7f]);
    assert_refused(
        &wide,
        at,
        "in section labels: a varint's value is too large",
    );
    let (cut, at) = with_labels(&good, &[0x82]);
    assert_refused(
        &cut,
        at + 1,
        "in section labels: a varint runs past the end of the section",
    );
}

#[test]
fn numbers_have_one_encoding() {
    let good = binary::write(&programs::imav());
    let numbers = section_at(&good, 2);
    // 25 is stored as the decimal 25e0: the varint (50 << 4) | 0 = 800 = 0xa0 0x06.
    assert_eq!(&good[numbers..numbers + 2], &[0xa0, 0x06]);
    // 250e-1 is the same number in a longer form: refused.
    assert_refused(
        &patch(&good, numbers, &[0xc1, 0x3e]),
        numbers,
        "not in its shortest encoding",
    );
}

#[test]
fn hostile_counts_are_refused_before_allocating() {
    // A header and a section table claiming 2^32 - 1 sections in 5 bytes.
    let mut tiny = vec![0u8; 21];
    tiny[..4].copy_from_slice(b"TMLB");
    tiny[4..6].copy_from_slice(&binary::VERSION.to_le_bytes());
    tiny[8..12].copy_from_slice(&21u32.to_le_bytes());
    tiny[16..21].copy_from_slice(&[0xff, 0xff, 0xff, 0xff, 0x0f]);
    programs::fix_checksum(&mut tiny);
    let (e, allocated) = refused(&tiny);
    assert_eq!(e.offset, HEADER, "{e}");
    assert!(allocated < 4096, "{allocated} bytes allocated");

    let good = binary::write(&programs::imav());
    let max = [0xff, 0xff, 0xff, 0xff, 0x0f];
    let texts = section_at(&good, 4);
    let vocabulary = section_at(&good, 1);
    for (what, at) in [("text length", texts), ("actions count", vocabulary)] {
        let mut bytes = good.clone();
        bytes.splice(at..at + 1, max);
        let len = bytes.len() as u32;
        bytes[8..12].copy_from_slice(&len.to_le_bytes());
        programs::fix_checksum(&mut bytes);
        let (e, allocated) = refused(&bytes);
        assert!(
            allocated < 16 * good.len(),
            "{what}: {allocated} bytes allocated for a {}-byte file: {e}",
            good.len()
        );
    }
}

#[test]
fn loading_allocates_in_proportion_to_the_file() {
    // Without the debug section: a small multiple of the file. With it, the check that its
    // deflate stream is the writer's adds the compressor's fixed tables (under 512 KiB).
    for (debug, fixed) in [(false, 0), (true, 512 * 1024)] {
        let program = programs::large(40);
        let program = if debug {
            program
        } else {
            binary::strip(&program)
        };
        let bytes = binary::write(&program);
        let before = ALLOCATED.with(Cell::get);
        let v = load(&bytes).unwrap();
        let allocated = ALLOCATED.with(Cell::get) - before;
        assert!(
            allocated < 64 * bytes.len() + fixed,
            "{allocated} bytes allocated for {} (debug: {debug})",
            bytes.len()
        );
        drop(v);
    }
}
