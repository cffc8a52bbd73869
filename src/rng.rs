//! The project's seeded random number generator: xoshiro256** from the
//! `rand_xoshiro` crate, seeded by SplitMix64 (`seed_from_u64`), with a
//! 53-bit uniform sampler and a Box-Muller normal sampler on top.
//!
//! Synthetic scenes (pixel noise, dropped frames) and turbulent ensembles
//! must be reproducible across platforms and dependency upgrades. The stream
//! is therefore pinned by a test (`stream_is_pinned`): the first raw
//! outputs, uniforms and normals for a fixed seed, the same numbers the
//! hand-written generator this wraps used to give. If an upgrade of
//! `rand_xoshiro` ever changes them, that test fails before any golden file
//! does. No thesis equation is implemented here; what the numbers are used
//! for (which deviate goes where) is left to the callers. Not for
//! cryptography.

use rand_xoshiro::rand_core::{Rng as _, SeedableRng};
use rand_xoshiro::Xoshiro256StarStar;

/// Scale that turns the top 53 bits of a `u64` into a uniform in `[0, 1)`.
const UNIFORM_SCALE: f64 = 1.0 / (1u64 << 53) as f64;
/// Bits dropped from a raw output to keep the 53 a uniform needs.
const UNIFORM_SHIFT: u32 = 11;

/// Golden-ratio increment that spreads stream indices before mixing.
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// The seed of stream `index` of a run seeded with `seed` (an ensemble's
/// member, a sampler's walker): the SplitMix64 finaliser of
/// `seed ^ (index + 1) * golden`. Fixed, so the streams do not depend on
/// the thread count or the order they run in.
pub fn stream_seed(seed: u64, index: u64) -> u64 {
    let mut z = seed ^ index.wrapping_add(1).wrapping_mul(GOLDEN);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Seeded xoshiro256** generator with a cached second normal deviate.
#[derive(Debug, Clone)]
pub struct Rng {
    inner: Xoshiro256StarStar,
    spare_normal: Option<f64>,
}

impl Rng {
    /// A generator whose whole stream is fixed by `seed` (the four state
    /// words are the first four SplitMix64 outputs from `seed`).
    pub fn seed_from(seed: u64) -> Self {
        Rng {
            inner: Xoshiro256StarStar::seed_from_u64(seed),
            spare_normal: None,
        }
    }

    /// Next raw 64-bit output.
    pub fn next_u64(&mut self) -> u64 {
        self.inner.next_u64()
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> UNIFORM_SHIFT) as f64 * UNIFORM_SCALE
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform_in(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Standard normal deviate (Box-Muller, polar-free form; the second
    /// deviate of each pair is returned by the next call).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare_normal.take() {
            return z;
        }
        // 1 - uniform() lies in (0, 1], so the log is finite.
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (2.0 * std::f64::consts::PI * u2).sin_cos();
        self.spare_normal = Some(r * s);
        r * c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn same_seed_same_stream() {
        let mut a = Rng::seed_from(7);
        let mut b = Rng::seed_from(7);
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
    }

    /// The numbers the hand-written xoshiro256** + SplitMix64 generator gave
    /// before the crate replaced it; every seeded golden file rests on them.
    #[test]
    fn stream_is_pinned() {
        let mut r = Rng::seed_from(2012);
        let raw: Vec<u64> = (0..5).map(|_| r.next_u64()).collect();
        assert_eq!(
            raw,
            [
                93034279098887433,
                9394198562260374711,
                3182120309764486837,
                12518764090543685684,
                12091103769465659922,
            ]
        );
        let mut r = Rng::seed_from(0);
        let raw: Vec<u64> = (0..3).map(|_| r.next_u64()).collect();
        assert_eq!(
            raw,
            [
                11091344671253066420,
                13793997310169335082,
                1900383378846508768
            ]
        );
        let mut r = Rng::seed_from(2012);
        for want in [0.005043398375731756, 0.509260524498145, 0.17250308764784505] {
            assert_eq!(r.uniform(), want);
        }
        let mut r = Rng::seed_from(2012);
        for want in [
            -0.10038984606165685,
            -0.005847843474295951,
            -0.266754621583745,
            -0.5545644939341616,
        ] {
            assert_relative_eq!(r.normal(), want, max_relative = 1e-15);
        }
    }

    #[test]
    fn normal_has_unit_moments() {
        let mut r = Rng::seed_from(42);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let z = r.normal();
            s1 += z;
            s2 += z * z;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "var {var}");
    }
}
