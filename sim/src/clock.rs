//! The simulator's time: whole ticks at a fixed rate, and seconds as ticks.

/// Ticks per second.
pub(crate) const HZ: u64 = 100;
/// A tick, s.
pub(crate) const DT: f64 = 1.0 / HZ as f64;

/// `seconds` as whole ticks, rounded (never negative).
pub(crate) fn ticks(seconds: f64) -> u64 {
    (seconds * HZ as f64).round().max(0.0) as u64
}

/// The time at `tick`, s.
pub(crate) fn seconds(tick: u64) -> f64 {
    tick as f64 / HZ as f64
}
