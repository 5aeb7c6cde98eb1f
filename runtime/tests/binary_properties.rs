//! Properties: arbitrary bytes, and valid files with arbitrary bytes overwritten behind a fixed
//! checksum, never make loading or disassembling panic; any accepted file re-encodes to itself.

#[path = "support/programs.rs"]
mod programs;

use proptest::prelude::*;
use tml_runtime::{binary, disasm, load};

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
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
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
