//! Local polynomial least-squares fits of a sampled 2D track (a moving
//! Savitzky-Golay fit that tolerates missing and uneven samples), and the
//! scatter of the samples about it.
//!
//! * **Fit at an instant.** [`fit_at`] takes the samples `(t_i, y_i)` with
//!   `|t_i - t| <= half_width`, fits a polynomial of `degree` in `t_i - t` by
//!   least squares (nalgebra's SVD, so a badly spread window is refused, not
//!   solved wildly) and returns its value and slope at `t`, with the
//!   variance factor `q = e0^T (X^T X)^-1 e0`: with independent sample noise
//!   of variance `s^2` per axis, the fitted value's variance is `q s^2`.
//! * **Scatter.** [`estimate_scatter`] predicts each sample from its
//!   neighbours alone (leave-one-out fit at `t_i`). The prediction error
//!   `r_i` has variance `(1 + q_i) s^2`, so `s^2` is estimated from
//!   `r_i^2 / (1 + q_i)`, pooled over both axes: as an RMS, and robustly
//!   as a median over [`CHI2_1_MEDIAN`] (a glitch frame does not inflate it).
//!
//! No thesis equation: the study read its positions by hand. What window,
//! degree and which estimate to use is the caller's; the fit assumes the
//! track is smooth (a polynomial of `degree`) over the window, so a window
//! too wide for the motion's curvature shows up as extra scatter.

use nalgebra::{DMatrix, DVector};

/// Median of a chi-square variable with one degree of freedom: a median
/// of squared standard normals, divided by this, estimates their variance.
pub const CHI2_1_MEDIAN: f64 = 0.454_936_423_119_572_7;

/// Half-width, frames, of the local fit a camera's 2D track is observed
/// about for its pixel noise ([`estimate_track_noise`]): each pixel is
/// predicted from up to four frames either side by a quartic
/// ([`TRACK_NOISE_DEGREE`]). A lower degree over fewer frames reads a
/// fast, turning flight's curvature as noise: on `bench sync`'s noise-free
/// 12-frame spiral at 30 Hz the scatter about a quartic over ±4 frames is
/// 0.025 px (RMS), about a quadratic over ±2 0.075 px and over ±3 more; at
/// 0.3 px of noise both read 0.30. One estimate serves `detect-object`'s
/// sigma_px, the rig-health check and the sync refinement, so all three see
/// the same scatter.
pub const TRACK_NOISE_HALF_WIDTH_FRAMES: f64 = 4.0;
/// Degree of that fit.
pub const TRACK_NOISE_DEGREE: usize = 4;
/// Scaled prediction errors beyond this many robust sigmas are left out
/// of [`Scatter::sigma`] (a glitch frame; a Gaussian error is that far off
/// once in about 16,000).
pub const GLITCH_SIGMAS: f64 = 4.0;

/// Relative singular-value cut-off below which a window's design matrix
/// is taken as singular (samples too few or too bunched for the degree).
const RANK_TOLERANCE: f64 = 1e-10;

/// One sample of a 2D track: time (frames, or any unit) and value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time of the sample.
    pub t: f64,
    /// Value (e.g. `[u, v]` in px).
    pub y: [f64; 2],
}

/// A local fit evaluated at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFit {
    /// Fitted value at the instant.
    pub value: [f64; 2],
    /// Fitted slope at the instant, value per unit of `t`.
    pub slope: [f64; 2],
    /// Variance factor of the value (see the module docs).
    pub variance_factor: f64,
    /// Samples in the window.
    pub samples: usize,
}

/// The local fit of `samples` (sorted by `t`) at `t`, over the samples
/// within `half_width` of it, leaving out the sample at index `skip`.
/// `None` when the window holds fewer than `degree + 2` samples (one spare
/// degree of freedom) or they cannot fix the polynomial.
pub fn fit_at_skipping(
    samples: &[Sample],
    t: f64,
    half_width: f64,
    degree: usize,
    skip: Option<usize>,
) -> Option<LocalFit> {
    let lo = samples.partition_point(|s| s.t < t - half_width);
    let hi = samples.partition_point(|s| s.t <= t + half_width);
    let picked: Vec<&Sample> = (lo..hi)
        .filter(|i| Some(*i) != skip)
        .map(|i| &samples[i])
        .collect();
    let cols = degree + 1;
    if picked.len() < cols + 1 {
        return None;
    }
    // Scaled time keeps the design matrix well conditioned.
    let scale = half_width.max(f64::MIN_POSITIVE);
    let x = DMatrix::from_fn(picked.len(), cols, |r, c| {
        ((picked[r].t - t) / scale).powi(c as i32)
    });
    let svd = x.clone().svd(true, true);
    let top = svd.singular_values.max();
    if top.is_nan() || top <= 0.0 || svd.singular_values.min() <= RANK_TOLERANCE * top {
        return None;
    }
    let mut value = [0.0; 2];
    let mut slope = [0.0; 2];
    for k in 0..2 {
        let y = DVector::from_iterator(picked.len(), picked.iter().map(|s| s.y[k]));
        let coef = svd.solve(&y, RANK_TOLERANCE * top).ok()?;
        value[k] = coef[0];
        slope[k] = if cols > 1 { coef[1] / scale } else { 0.0 };
    }
    let xtx = x.transpose() * &x;
    let inv = xtx.try_inverse()?;
    Some(LocalFit {
        value,
        slope,
        variance_factor: inv[(0, 0)],
        samples: picked.len(),
    })
}

/// The local fit of `samples` (sorted by `t`) at `t`; see
/// [`fit_at_skipping`].
pub fn fit_at(samples: &[Sample], t: f64, half_width: f64, degree: usize) -> Option<LocalFit> {
    fit_at_skipping(samples, t, half_width, degree, None)
}

/// The scatter of a track's samples about its local fit (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scatter {
    /// The estimate to use: the RMS of the scaled prediction errors within
    /// [`GLITCH_SIGMAS`] robust sigmas (unbiased for Gaussian noise, and a
    /// glitch frame does not inflate it).
    pub sigma: f64,
    /// RMS estimate of the per-axis sample noise, every error counted.
    pub rms_sigma: f64,
    /// Median-based estimate of the same (robust to a few glitches; on a
    /// short track the median of a few dozen squares reads high, by about
    /// 4 % at 24 of them).
    pub robust_sigma: f64,
    /// Samples that could be predicted from their neighbours.
    pub samples: usize,
}

/// The per-axis scatter of `samples` (sorted by `t`) about the local fit
/// of their neighbours; `None` when no sample can be predicted.
pub fn estimate_scatter(samples: &[Sample], half_width: f64, degree: usize) -> Option<Scatter> {
    let mut scaled: Vec<f64> = Vec::with_capacity(2 * samples.len());
    for (i, s) in samples.iter().enumerate() {
        let Some(f) = fit_at_skipping(samples, s.t, half_width, degree, Some(i)) else {
            continue;
        };
        for k in 0..2 {
            let r = s.y[k] - f.value[k];
            scaled.push(r * r / (1.0 + f.variance_factor));
        }
    }
    if scaled.is_empty() {
        return None;
    }
    let n = scaled.len() as f64;
    let rms_sigma = (scaled.iter().sum::<f64>() / n).sqrt();
    let robust_var = crate::stats::median(&mut scaled)? / CHI2_1_MEDIAN;
    let cut = GLITCH_SIGMAS * GLITCH_SIGMAS * robust_var;
    let (kept_sum, kept) = scaled
        .iter()
        .filter(|v| **v <= cut)
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    let sigma = (kept_sum / kept.max(1) as f64).sqrt();
    Some(Scatter {
        sigma,
        rms_sigma,
        robust_sigma: robust_var.sqrt(),
        samples: scaled.len() / 2,
    })
}

/// The per-axis pixel noise of a camera's 2D track, `samples` sorted by
/// frame: [`estimate_scatter`] about quartics over
/// [`TRACK_NOISE_HALF_WIDTH_FRAMES`] either side.
pub fn estimate_track_noise(samples: &[Sample]) -> Option<Scatter> {
    estimate_scatter(samples, TRACK_NOISE_HALF_WIDTH_FRAMES, TRACK_NOISE_DEGREE)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use approx::assert_relative_eq;

    fn cubic(t: f64) -> [f64; 2] {
        [
            3.0 + 2.0 * t - 0.5 * t * t + 0.01 * t * t * t,
            -1.0 + 0.3 * t * t,
        ]
    }

    #[test]
    fn exact_on_a_polynomial_of_its_degree_with_a_gap() {
        let samples: Vec<Sample> = (0..12)
            .filter(|i| *i != 5)
            .map(|i| Sample {
                t: f64::from(i),
                y: cubic(f64::from(i)),
            })
            .collect();
        let f = fit_at(&samples, 5.37, 3.0, 3).unwrap();
        let want = cubic(5.37);
        assert_relative_eq!(f.value[0], want[0], epsilon = 1e-9);
        assert_relative_eq!(f.value[1], want[1], epsilon = 1e-9);
        let slope = 2.0 - 5.37 + 0.03 * 5.37 * 5.37;
        assert_relative_eq!(f.slope[0], slope, epsilon = 1e-8);
        assert_eq!(f.samples, 5); // frames 3, 4, 6, 7, 8
    }

    #[test]
    fn variance_factor_of_a_centred_quadratic_on_seven_points() {
        // Savitzky-Golay: the centre weight of the 7-point quadratic is 7/21.
        let samples: Vec<Sample> = (-3..=3)
            .map(|i| Sample {
                t: f64::from(i),
                y: [0.0; 2],
            })
            .collect();
        let f = fit_at(&samples, 0.0, 3.0, 2).unwrap();
        assert_relative_eq!(f.variance_factor, 1.0 / 3.0, epsilon = 1e-12);
    }

    #[test]
    fn too_few_samples_is_none() {
        let samples: Vec<Sample> = (0..3)
            .map(|i| Sample {
                t: f64::from(i),
                y: [0.0; 2],
            })
            .collect();
        assert!(fit_at(&samples, 1.0, 3.0, 2).is_none());
        assert!(estimate_scatter(&samples, 3.0, 2).is_none());
    }

    #[test]
    fn scatter_recovers_the_noise_of_a_curved_track() {
        let mut rng = Rng::seed_from(5);
        let samples: Vec<Sample> = (0..400)
            .map(|i| {
                let t = f64::from(i) * 0.1;
                let y = cubic(t);
                Sample {
                    t: f64::from(i),
                    y: [y[0] + 0.2 * rng.normal(), y[1] + 0.2 * rng.normal()],
                }
            })
            .collect();
        let s = estimate_scatter(&samples, 3.0, 2).unwrap();
        // The two end samples have too few neighbours on one side.
        assert_eq!(s.samples, 398);
        assert!((s.rms_sigma - 0.2).abs() < 0.02, "{s:?}");
        assert!((s.robust_sigma - 0.2).abs() < 0.03, "{s:?}");
        assert!((s.sigma - 0.2).abs() < 0.02, "{s:?}");
    }

    #[test]
    fn a_glitch_frame_does_not_inflate_the_track_noise() {
        let mut rng = Rng::seed_from(8);
        let mut samples: Vec<Sample> = (0..40)
            .map(|i| {
                let y = cubic(f64::from(i) * 0.1);
                Sample {
                    t: f64::from(i),
                    y: [y[0] + 0.1 * rng.normal(), y[1] + 0.1 * rng.normal()],
                }
            })
            .collect();
        let clean = estimate_track_noise(&samples).unwrap();
        samples[20].y[0] += 5.0;
        let glitched = estimate_track_noise(&samples).unwrap();
        assert!(glitched.rms_sigma > 3.0 * clean.rms_sigma, "{glitched:?}");
        // Its neighbours' predictions still carry part of it.
        assert!(glitched.sigma < 1.5 * clean.sigma, "{clean:?} {glitched:?}");
        assert!((clean.sigma - 0.1).abs() < 0.03, "{clean:?}");
    }
}
