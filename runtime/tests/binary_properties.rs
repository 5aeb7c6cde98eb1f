//! Properties: arbitrary bytes, and valid files with arbitrary bytes overwritten behind a fixed
//! checksum, never make loading or disassembling panic; any accepted file re-encodes to itself.
//! Bytes drawn at random almost never start with the magic bytes, so the "arbitrary" input is
//! mostly a valid file whose body is mutated behind a header made valid again (length and
//! checksum): it reaches the section table and the sections, which a test measures.

mod programs;

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use tml_runtime::{binary, disasm, load};

/// One change to a file's body (after the header).
#[derive(Clone, Debug)]
enum Mutation {
    Overwrite(prop::sample::Index, u8),
    Insert(prop::sample::Index, u8),
    Delete(prop::sample::Index),
    Truncate(prop::sample::Index),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        16 => (any::<prop::sample::Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::Overwrite(i, b)),
        1 => (any::<prop::sample::Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::Insert(i, b)),
        1 => any::<prop::sample::Index>().prop_map(Mutation::Delete),
        1 => any::<prop::sample::Index>().prop_map(Mutation::Truncate),
    ]
}

/// A built program's file with its body mutated, then its length and checksum fixed up, so that
/// the header is valid and the decoder reads on.
fn mutated_file() -> impl Strategy<Value = Vec<u8>> {
    (0usize..3, proptest::collection::vec(mutation(), 1..4)).prop_map(|(which, mutations)| {
        let program = match which {
            0 => programs::imav(),
            1 => binary::strip(&programs::imav()),
            _ => programs::simple(),
        };
        let mut bytes = binary::write(&program);
        let header = programs::HEADER;
        for m in mutations {
            let body = bytes.len() - header;
            match m {
                Mutation::Overwrite(at, b) if body > 0 => bytes[header + at.index(body)] = b,
                Mutation::Insert(at, b) => bytes.insert(header + at.index(body + 1), b),
                Mutation::Delete(at) if body > 0 => {
                    bytes.remove(header + at.index(body));
                }
                Mutation::Truncate(at) => bytes.truncate(header + at.index(body + 1)),
                Mutation::Overwrite(..) | Mutation::Delete(_) => {}
            }
        }
        let len = bytes.len() as u32;
        bytes[8..12].copy_from_slice(&len.to_le_bytes());
        programs::fix_checksum(&mut bytes);
        bytes
    })
}

/// Mostly mutated files, and raw bytes in one case in eight.
fn arbitrary_file() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        1 => proptest::collection::vec(any::<u8>(), 0..600),
        7 => mutated_file(),
    ]
}

/// How far loading a file got.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Reached {
    /// Refused by the header (magic, version, flags, length, checksum).
    Header,
    /// Refused by the section table.
    Table,
    /// Refused inside a section, or by the verifier.
    Sections,
    Loaded,
}

fn reached(bytes: &[u8]) -> Reached {
    let e = match load(bytes) {
        Ok(_) => return Reached::Loaded,
        Err(e) => e,
    };
    let header = [
        "shorter than the 16-byte header",
        "the magic bytes are not",
        "is not supported (this reader reads version",
        "unknown header flags",
        "the header says the file is",
        "checksum mismatch",
    ];
    let table = [
        "in the section table",
        "runs past the end of the file",
        "follow the last section",
    ];
    if header.iter().any(|h| e.reason.contains(h)) {
        Reached::Header
    } else if table.iter().any(|t| e.reason.contains(t)) {
        Reached::Table
    } else {
        Reached::Sections
    }
}

fn check(bytes: &[u8]) {
    if let Ok(v) = load(bytes) {
        let _ = disasm::print(&v);
        assert_eq!(
            binary::write(v.program()),
            bytes,
            "an accepted file is the encoding of its program"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in arbitrary_file()) {
        check(&bytes);
    }

    #[test]
    fn arbitrary_bytes_behind_a_valid_header_never_panic(
        tail in proptest::collection::vec(any::<u8>(), 0..600),
        count in 0u8..12,
        flags in 0u16..2,
    ) {
        let mut bytes = b"TMLB".to_vec();
        bytes.extend_from_slice(&binary::VERSION.to_le_bytes());
        bytes.extend_from_slice(&flags.to_le_bytes());
        bytes.extend_from_slice(&[0; 8]);
        bytes.push(count);
        bytes.extend_from_slice(&tail);
        let len = bytes.len() as u32;
        bytes[8..12].copy_from_slice(&len.to_le_bytes());
        programs::fix_checksum(&mut bytes);
        check(&bytes);
    }

    #[test]
    fn overwritten_bytes_behind_a_fixed_checksum_never_panic(
        edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8),
        which in 0usize..3,
    ) {
        let program = match which {
            0 => programs::imav(),
            1 => binary::strip(&programs::imav()),
            _ => programs::simple(),
        };
        let mut bytes = binary::write(&program);
        for (at, value) in edits {
            let at = programs::HEADER + at.index(bytes.len() - programs::HEADER);
            bytes[at] = value;
        }
        programs::fix_checksum(&mut bytes);
        check(&bytes);
    }
}

/// What the property draws gets past the first checks: over a thousand inputs, few are refused
/// by the header, and most reach the sections (some load). Raw random bytes, for comparison, all
/// stop at the header.
#[test]
fn arbitrary_input_reaches_the_sections() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let count = |strategy: &dyn Fn(&mut proptest::test_runner::TestRunner) -> Vec<u8>,
                 runner: &mut proptest::test_runner::TestRunner| {
        let mut by = std::collections::BTreeMap::new();
        for _ in 0..1000 {
            *by.entry(reached(&strategy(runner))).or_insert(0) += 1;
        }
        by
    };
    let drawn = count(
        &|r| arbitrary_file().new_tree(r).unwrap().current(),
        &mut runner,
    );
    eprintln!("how far 1000 drawn inputs got: {drawn:?}");
    let at = |r| drawn.get(&r).copied().unwrap_or(0);
    assert!(at(Reached::Header) <= 200, "{drawn:?}");
    assert!(
        at(Reached::Sections) + at(Reached::Loaded) >= 400,
        "{drawn:?}"
    );
    assert!(at(Reached::Loaded) >= 10, "{drawn:?}");
    let raw = count(
        &|r| {
            proptest::collection::vec(any::<u8>(), 0..600)
                .new_tree(r)
                .unwrap()
                .current()
        },
        &mut runner,
    );
    assert_eq!(raw.get(&Reached::Header), Some(&1000), "{raw:?}");
}
