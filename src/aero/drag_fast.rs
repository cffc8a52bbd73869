//! A fast tabulated copy of any drag curve, for the simulator's inner loop.
//!
//! The correlations cost two `powf` per call. [`FastDragCurve`] samples the
//! curve once at `2^e (1 + k / 64)` for every octave `e` of a Reynolds range
//! and interpolates linearly in `Re` inside each 1/64-octave bin: the bin is
//! found from the bits of the `f64` (exponent and top mantissa bits), with no
//! logarithm. A bin spans 1.6 % of `Re`, so for the smooth standard curve the
//! interpolation error is far below the correlation's own (a test bounds it).

use super::DragCurve;

/// Bins per octave of `Re` (a power of two).
pub const BINS_PER_OCTAVE_LOG2: u32 = 6;
const BINS: usize = 1 << BINS_PER_OCTAVE_LOG2;
/// Lowest octave tabulated: `Re >= 2^MIN_OCTAVE` (below, the end value).
pub const MIN_OCTAVE: i64 = -10;
/// Highest octave tabulated: `Re < 2^(MAX_OCTAVE + 1)` (above, the end value).
pub const MAX_OCTAVE: i64 = 24;
const MANTISSA_BITS: u32 = 52;

/// A drag curve sampled on 1/64-octave bins.
#[derive(Debug, Clone)]
pub struct FastDragCurve {
    cd: Vec<f64>,
    source: String,
}

impl FastDragCurve {
    /// Tabulate `curve` over `[2^MIN_OCTAVE, 2^(MAX_OCTAVE + 1)]`.
    pub fn new(curve: &dyn DragCurve) -> Self {
        let n = (MAX_OCTAVE - MIN_OCTAVE + 1) as usize * BINS + 1;
        let cd = (0..n)
            .map(|k| {
                let e = MIN_OCTAVE + (k / BINS) as i64;
                let m = 1.0 + (k % BINS) as f64 / BINS as f64;
                curve.cd(m * 2f64.powi(e as i32))
            })
            .collect();
        FastDragCurve {
            cd,
            source: curve.describe(),
        }
    }
}

impl FastDragCurve {
    /// The same table with every `Cd` times `k` (a calibration multiplier,
    /// `parameters.cd_scale`); `k = 1` returns it unchanged.
    pub fn scaled(mut self, k: f64) -> Self {
        if k != 1.0 {
            self.cd.iter_mut().for_each(|c| *c *= k);
            self.source = format!("{} times {k} (cd_scale)", self.source);
        }
        self
    }
}

impl DragCurve for FastDragCurve {
    #[inline]
    fn cd(&self, re: f64) -> f64 {
        let last = self.cd.len() - 1;
        if re.is_nan() {
            return f64::NAN;
        }
        if re < f64::MIN_POSITIVE {
            return self.cd[0];
        }
        let bits = re.to_bits();
        let e = ((bits >> MANTISSA_BITS) & 0x7ff) as i64 - 1023;
        if e < MIN_OCTAVE {
            return self.cd[0];
        }
        if e > MAX_OCTAVE {
            return self.cd[last];
        }
        let frac = bits & ((1u64 << MANTISSA_BITS) - 1);
        let shift = MANTISSA_BITS - BINS_PER_OCTAVE_LOG2;
        let sub = (frac >> shift) as usize;
        let t = (frac & ((1u64 << shift) - 1)) as f64 / (1u64 << shift) as f64;
        let k = (e - MIN_OCTAVE) as usize * BINS + sub;
        match (self.cd.get(k), self.cd.get(k + 1)) {
            (Some(a), Some(b)) => a + (b - a) * t,
            _ => self.cd[last],
        }
    }

    fn describe(&self) -> String {
        format!(
            "{} (sampled every 1/64 octave of Re for speed)",
            self.source
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::StandardDragCurve;

    #[test]
    fn follows_the_standard_curve() {
        let fast = FastDragCurve::new(&StandardDragCurve);
        let mut worst: f64 = 0.0;
        let mut re = 0.01;
        while re < 1e6 {
            let a = StandardDragCurve.cd(re);
            let b = fast.cd(re);
            worst = worst.max(((a - b) / a).abs());
            re *= 1.0137;
        }
        assert!(worst < 1e-4, "worst relative error {worst}");
        assert_eq!(fast.cd(0.0), fast.cd(1e-300));
        assert!(fast.cd(f64::NAN).is_nan());
        assert!(fast.cd(1e300).is_finite());
    }
}
