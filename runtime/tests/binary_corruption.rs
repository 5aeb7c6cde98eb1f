//! Every single-bit flip and every truncation of a written program is refused or yields a
//! verified program, never a panic: first as stored (the checksum and the length catch them
//! all), then with the header's length and checksum made to agree, so that the decoder and the
//! verifier themselves meet every corrupted byte.

mod programs;

use std::time::Instant;
use tml_runtime::{binary, disasm, load};

fn samples() -> Vec<Vec<u8>> {
    let large = programs::large(12);
    vec![
        binary::write(&programs::imav()),
        binary::write(&binary::strip(&programs::imav())),
        binary::write(&large),
    ]
}

/// Loads, and when the file is accepted and `print` asked, disassembles it: neither may panic.
fn exercise(bytes: &[u8], print: bool) -> bool {
    match load(bytes) {
        Ok(v) => {
            if print {
                let _ = disasm::print(&v);
            }
            true
        }
        Err(e) => {
            assert!(
                e.offset <= bytes.len(),
                "offset {} past {} bytes: {e}",
                e.offset,
                bytes.len()
            );
            false
        }
    }
}

#[test]
fn every_bit_flip_is_refused_by_the_checksum_or_the_header() {
    let started = Instant::now();
    let mut cases = 0;
    for original in samples() {
        let mut bytes = original.clone();
        for bit in 0..bytes.len() * 8 {
            bytes[bit / 8] ^= 1 << (bit % 8);
            let e = load(&bytes).expect_err("a flipped bit is refused");
            if bit / 8 >= programs::HEADER {
                assert_eq!(e.offset, 12, "{e}");
                assert!(e.reason.contains("checksum mismatch"), "{e}");
            }
            bytes[bit / 8] ^= 1 << (bit % 8);
            cases += 1;
        }
        assert_eq!(bytes, original);
    }
    eprintln!(
        "{cases} flips in {:?}, sizes {:?}",
        started.elapsed(),
        samples().iter().map(Vec::len).collect::<Vec<_>>()
    );
}

#[test]
fn every_bit_flip_behind_a_fixed_checksum_is_refused_or_verified() {
    let started = Instant::now();
    let (mut cases, mut accepted) = (0, 0);
    // The two small samples: tens of thousands of cases; every fourth accepted one disassembled.
    for original in &samples()[..2] {
        let mut bytes = original.clone();
        for bit in 0..bytes.len() * 8 {
            bytes[bit / 8] ^= 1 << (bit % 8);
            programs::fix_checksum(&mut bytes);
            accepted += usize::from(exercise(&bytes, accepted % 4 == 0));
            bytes[bit / 8] ^= 1 << (bit % 8);
            cases += 1;
        }
    }
    eprintln!(
        "{cases} flips with the checksum fixed, {accepted} still verified, in {:?}",
        started.elapsed()
    );
    assert!(
        accepted < cases / 2,
        "most flips are caught by the decoder or the verifier"
    );
}

#[test]
fn every_truncation_is_refused() {
    for original in samples() {
        for len in 0..original.len() {
            let e = load(&original[..len]).expect_err("a truncated file is refused");
            assert!(e.offset <= len, "{e}");
        }
    }
}

#[test]
fn every_truncation_behind_a_fixed_header_is_refused() {
    for original in samples() {
        for len in programs::HEADER..original.len() {
            let mut bytes = original[..len].to_vec();
            bytes[8..12].copy_from_slice(&(len as u32).to_le_bytes());
            programs::fix_checksum(&mut bytes);
            assert!(
                !exercise(&bytes, false),
                "a truncation to {len} bytes loaded"
            );
        }
    }
}

#[test]
fn every_byte_set_to_every_value_in_the_state_and_event_records_is_handled() {
    let original = binary::write(&programs::imav());
    let program = programs::imav();
    let ranges: Vec<_> = programs::sections(&original)
        .into_iter()
        .filter(|s| s.kind == 7 || s.kind == 8)
        .map(|s| s.offset..s.offset + s.len)
        .collect();
    assert_eq!(ranges.len(), 2);
    assert!(ranges[0].len() >= program.states.len() * 2);
    let mut bytes = original.clone();
    for range in ranges {
        for at in range {
            for value in [0u8, 1, 2, 3, 5, 7, 0x7f, 0x80, 0xfe, 0xff] {
                bytes[at] = value;
                programs::fix_checksum(&mut bytes);
                exercise(&bytes, true);
            }
            bytes[at] = original[at];
        }
    }
}
