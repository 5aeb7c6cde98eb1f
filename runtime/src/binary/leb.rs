//! The encoding's primitives: fixed-width little-endian integers, unsigned LEB128 varints (as in
//! WebAssembly, but only in their shortest form, so that every value has one encoding) and
//! numbers as short decimals where they are exactly one.

use crate::program::NONE;

#[derive(Default)]
pub(super) struct Out(pub(super) Vec<u8>);

impl Out {
    pub(super) fn u16(&mut self, v: u16) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    pub(super) fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    pub(super) fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_bits().to_le_bytes());
    }

    /// A number: the varint `zigzag(m) << 4 | e` when `x` is exactly `m / 10^e` ([`decimal`]),
    /// else the varint 15 and the 8 bytes of its bits.
    pub(super) fn number(&mut self, x: f64) {
        match decimal(x) {
            Some(d) => self.varint64(code(d)),
            None => {
                self.varint64(RAW);
                self.f64(x);
            }
        }
    }

    pub(super) fn varint(&mut self, v: u32) {
        self.varint64(u64::from(v));
    }

    pub(super) fn varint64(&mut self, mut v: u64) {
        loop {
            let byte = (v & 0x7F) as u8;
            v >>= 7;
            if v == 0 {
                self.0.push(byte);
                return;
            }
            self.0.push(byte | 0x80);
        }
    }

    /// An index or [`NONE`]: 0 for `NONE`, else the index plus one.
    pub(super) fn option(&mut self, v: u32) {
        self.varint64(if v == NONE { 0 } else { u64::from(v) + 1 });
    }

    /// A count, then that many varints.
    pub(super) fn list(&mut self, vs: &[u32]) {
        self.varint(vs.len() as u32);
        vs.iter().for_each(|v| self.varint(*v));
    }

    /// A varint byte length, then the UTF-8 bytes.
    pub(super) fn string(&mut self, s: &str) {
        self.varint(s.len() as u32);
        self.0.extend_from_slice(s.as_bytes());
    }
}

/// The exponent code of a number stored as its 8 bytes.
pub(super) const RAW: u64 = 15;
/// The largest decimal exponent, and the largest mantissa: both exact in an `f64`, so that
/// `m / 10^e` is the correctly rounded value of the decimal, the one a parser gives.
const MAX_EXPONENT: usize = 14;
const MAX_MANTISSA: f64 = 9_007_199_254_740_992.0; // 2^53

const POWERS: [f64; MAX_EXPONENT + 1] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14,
];

/// The smallest `e` and its `m` with `m / 10^e == x` to the bit, where `m = round(x * 10^e)`;
/// `None` for numbers that are no such decimal (and for `-0`, infinities and NaN).
pub(super) fn decimal(x: f64) -> Option<(i64, u8)> {
    for (e, &power) in POWERS.iter().enumerate() {
        let m = (x * power).round();
        if !m.is_finite() || m.abs() > MAX_MANTISSA {
            return None;
        }
        if (m / power).to_bits() == x.to_bits() {
            return Some((m as i64, e as u8));
        }
    }
    None
}

/// The number a decimal code stands for, if the code is one (`e` ≤ 14, `|m|` ≤ 2^53).
pub(super) fn from_decimal(code: u64) -> Option<f64> {
    let e = (code & 15) as usize;
    let m = unzigzag(code >> 4);
    let power = *POWERS.get(e)?;
    (m.unsigned_abs() <= 1 << 53).then(|| m as f64 / power)
}

/// The varint code of a decimal `(m, e)`.
pub(super) fn code((m, e): (i64, u8)) -> u64 {
    zigzag(m) << 4 | u64::from(e)
}

fn zigzag(m: i64) -> u64 {
    ((m << 1) ^ (m >> 63)) as u64
}

fn unzigzag(z: u64) -> i64 {
    (z >> 1) as i64 ^ -((z & 1) as i64)
}

/// Decodes a shortest-form varint of at most `max_bits` bits (at most 63) from `bytes`: the
/// value and the number of bytes it took, or why it is refused (with the offset in `bytes`).
pub(super) fn decode(bytes: &[u8], max_bits: u32) -> Result<(u64, usize), (usize, &'static str)> {
    debug_assert!(max_bits <= 63);
    let max_len = max_bits.div_ceil(7) as usize;
    let mut value: u64 = 0;
    for (i, &byte) in bytes.iter().enumerate().take(max_len) {
        value |= u64::from(byte & 0x7F) << (7 * i);
        if byte & 0x80 == 0 {
            if i > 0 && byte == 0 {
                return Err((i, "a varint is not in its shortest form"));
            }
            if value >> max_bits != 0 {
                return Err((0, "a varint's value is too large"));
            }
            return Ok((value, i + 1));
        }
    }
    if bytes.len() < max_len {
        Err((bytes.len(), "a varint runs past the end of the section"))
    } else {
        Err((max_len - 1, "a varint is too long"))
    }
}
