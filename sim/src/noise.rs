//! Seeded sensor noise, so that a noisy run can be replayed bit for bit from its seed.
//!
//! Each noise source is a subsystem with a ChaCha8 stream of its own: the 32-byte key is the
//! run's seed (8 bytes, little-endian) followed by [`KEY_TAG`], and the stream number (ChaCha's
//! 64-bit nonce) is the subsystem's constant, its name in ASCII. A subsystem whose setting is 0
//! has no stream and draws nothing; one that is on draws the same count every tick (whatever the
//! vehicle does), so a stream's n-th draw always belongs to the same tick and the same thing, and
//! turning one source on or off leaves every other source's draws as they were.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use tml_vehicle::geometry::V3;
use tml_vehicle::world::SensorSpec;

/// The key's last 24 bytes: fixed, so that a seed means the same noise in every build.
const KEY_TAG: [u8; 24] = *b"tml-sim sensor noise v1\0";

/// The subsystems' stream numbers.
pub(crate) const POSITION: u64 = u64::from_le_bytes(*b"position");
pub(crate) const MARKERS: u64 = u64::from_le_bytes(*b"markers\0");
pub(crate) const FOOTPRINT: u64 = u64::from_le_bytes(*b"footprnt");

/// One subsystem's stream of draws.
#[derive(Debug, Clone)]
pub(crate) struct Stream(ChaCha8Rng);

impl Stream {
    pub fn new(seed: u64, subsystem: u64) -> Stream {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        key[8..].copy_from_slice(&KEY_TAG);
        let mut rng = ChaCha8Rng::from_seed(key);
        rng.set_stream(subsystem);
        Stream(rng)
    }

    /// Whether an event of probability `p` happens: one 32-bit draw, exact (no rounding).
    pub fn chance(&mut self, p: f64) -> bool {
        (self.0.next_u32() as f64) < p * 4_294_967_296.0
    }

    /// A standard normal deviate, approximately: the sum of 12 uniforms less 6 (mean 0, variance
    /// 1, within +-6). Integer sums and one exact division: the same bits on every platform.
    pub fn gaussian(&mut self) -> f64 {
        let sum: u64 = (0..12).map(|_| u64::from(self.0.next_u32())).sum();
        // Each uniform is (u + 0.5) / 2^32, in (0, 1).
        (sum as f64 + 6.0) / 4_294_967_296.0 - 6.0
    }
}

/// The noise of the current tick, drawn as the tick begins.
#[derive(Debug, Clone)]
pub(crate) struct Noise {
    spec: SensorSpec,
    position: Option<Stream>,
    markers: Option<Stream>,
    footprint: Option<Stream>,
    /// The estimate's error this tick (x and y; z is 0).
    jitter: V3,
    /// By world marker, item and bucket: missed this tick.
    marker_missed: Vec<bool>,
    item_missed: Vec<bool>,
    bucket_missed: Vec<bool>,
}

impl Noise {
    pub fn new(
        seed: u64,
        spec: &SensorSpec,
        markers: usize,
        items: usize,
        buckets: usize,
    ) -> Noise {
        let stream = |on: bool, subsystem| on.then(|| Stream::new(seed, subsystem));
        Noise {
            spec: *spec,
            position: stream(spec.position_noise > 0.0, POSITION),
            markers: stream(spec.marker_miss > 0.0, MARKERS),
            footprint: stream(spec.item_miss > 0.0, FOOTPRINT),
            jitter: V3::zeros(),
            marker_missed: vec![false; markers],
            item_missed: vec![false; items],
            bucket_missed: vec![false; buckets],
        }
    }

    /// Whether the estimate carries a jitter (else it is left untouched, to the bit).
    pub fn jitters(&self) -> bool {
        self.position.is_some()
    }

    /// The estimate's error this tick, if it has one.
    pub fn jitter(&self) -> Option<V3> {
        self.jitters().then_some(self.jitter)
    }

    /// Draws this tick's noise. Per tick: position 24 words (x then y); markers one word per
    /// world marker in file order; footprint one per item, then one per bucket.
    pub fn draw(&mut self) {
        if let Some(s) = &mut self.position {
            let sd = self.spec.position_noise;
            let x = s.gaussian() * sd;
            let y = s.gaussian() * sd;
            self.jitter = V3::new(x, y, 0.0);
        }
        if let Some(s) = &mut self.markers {
            let p = self.spec.marker_miss;
            self.marker_missed.iter_mut().for_each(|m| *m = s.chance(p));
        }
        if let Some(s) = &mut self.footprint {
            let p = self.spec.item_miss;
            let all = self.item_missed.iter_mut().chain(&mut self.bucket_missed);
            all.for_each(|m| *m = s.chance(p));
        }
    }

    pub fn marker_missed(&self, marker: usize) -> bool {
        self.marker_missed[marker]
    }

    pub fn item_missed(&self, item: usize) -> bool {
        self.item_missed[item]
    }

    pub fn bucket_missed(&self, bucket: usize) -> bool {
        self.bucket_missed[bucket]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(position_noise: f64, marker_miss: f64, item_miss: f64) -> SensorSpec {
        SensorSpec {
            position_noise,
            marker_miss,
            item_miss,
            ..SensorSpec::default()
        }
    }

    fn draws(stream: &mut Stream, n: usize) -> Vec<u32> {
        (0..n).map(|_| stream.0.next_u32()).collect()
    }

    #[test]
    fn a_stream_is_its_seed_and_subsystem() {
        let mut a = Stream::new(7, POSITION);
        assert_eq!(draws(&mut a, 16), draws(&mut Stream::new(7, POSITION), 16));
        assert_ne!(draws(&mut a, 16), draws(&mut Stream::new(8, POSITION), 16));
        assert_ne!(draws(&mut a, 16), draws(&mut Stream::new(7, MARKERS), 16));
    }

    #[test]
    fn the_derivation_is_pinned() {
        // A change of key, stream or generator changes every recorded noisy run: keep these.
        // They are ChaCha8's first block words for that key, counter 0 and nonce `POSITION`
        // (checked with an independent implementation of the cipher).
        let mut s = Stream::new(0, POSITION);
        let first = [s.0.next_u32(), s.0.next_u32()];
        assert_eq!(first, [0xb6e1_496c, 0x86a0_8377], "{first:x?}");
    }

    #[test]
    fn the_gaussian_has_mean_zero_and_unit_spread() {
        let mut s = Stream::new(1, POSITION);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| s.gaussian()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var.sqrt() - 1.0).abs() < 0.03, "sd {}", var.sqrt());
        assert!(xs.iter().all(|x| x.abs() <= 6.0));
        let within_one = xs.iter().filter(|x| x.abs() < 1.0).count() as f64 / n as f64;
        assert!((within_one - 0.683).abs() < 0.02, "{within_one}");
    }

    #[test]
    fn chance_happens_at_its_rate_and_never_or_always_at_the_ends() {
        let mut s = Stream::new(3, MARKERS);
        let n = 20_000;
        let hits = (0..n).filter(|_| s.chance(0.3)).count() as f64 / n as f64;
        assert!((hits - 0.3).abs() < 0.015, "{hits}");
        assert!((0..1000).all(|_| s.chance(1.0)));
        assert!((0..1000).all(|_| !s.chance(0.0)));
    }

    #[test]
    fn noise_off_draws_nothing_and_leaves_everything_seen() {
        let mut n = Noise::new(5, &spec(0.0, 0.0, 0.0), 2, 1, 1);
        n.draw();
        assert!(!n.jitters() && n.jitter == V3::zeros());
        assert!(!n.marker_missed(0) && !n.item_missed(0) && !n.bucket_missed(0));
    }

    #[test]
    fn turning_one_source_on_leaves_the_others_draws_alone() {
        let mut alone = Noise::new(9, &spec(0.05, 0.0, 0.0), 3, 2, 2);
        let mut all = Noise::new(9, &spec(0.05, 0.5, 0.5), 3, 2, 2);
        let mut markers = Noise::new(9, &spec(0.0, 0.5, 0.0), 3, 2, 2);
        for _ in 0..500 {
            alone.draw();
            all.draw();
            markers.draw();
            assert_eq!(alone.jitter, all.jitter);
            assert_eq!(markers.marker_missed, all.marker_missed);
        }
    }

    #[test]
    fn the_jitter_has_the_spread_set() {
        let mut n = Noise::new(11, &spec(0.02, 0.0, 0.0), 0, 0, 0);
        let ticks = 10_000;
        let (mut sum, mut squares) = (V3::zeros(), 0.0);
        for _ in 0..ticks {
            n.draw();
            assert_eq!(n.jitter.z, 0.0);
            sum += n.jitter;
            squares += n.jitter.x.powi(2) + n.jitter.y.powi(2);
        }
        let mean = sum / ticks as f64;
        let sd = (squares / (2 * ticks) as f64).sqrt();
        assert!(mean.norm() < 0.001, "mean {mean:?}");
        assert!((sd - 0.02).abs() < 0.0008, "sd {sd}");
    }

    #[test]
    fn misses_happen_at_the_rate_set() {
        let mut n = Noise::new(13, &spec(0.0, 0.3, 0.6), 2, 1, 1);
        let ticks = 10_000;
        let (mut markers, mut footprint) = (0, 0);
        for _ in 0..ticks {
            n.draw();
            markers += n.marker_missed(0) as usize + n.marker_missed(1) as usize;
            footprint += n.item_missed(0) as usize + n.bucket_missed(0) as usize;
        }
        let rate = |k: usize| k as f64 / (2 * ticks) as f64;
        assert!((rate(markers) - 0.3).abs() < 0.02, "{}", rate(markers));
        assert!((rate(footprint) - 0.6).abs() < 0.02, "{}", rate(footprint));
    }
}
