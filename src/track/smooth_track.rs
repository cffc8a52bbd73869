//! A camera's pixel log smoothed by local polynomial fits
//! ([`crate::local_fit`]), and its pixel noise estimated from the scatter
//! about them, for the sync refinement ([`super::refine_sync`],
//! docs/design.md §13).
//!
//! Each logged pixel is replaced by the value at its frame of the local fit
//! of degree [`SMOOTH_DEGREE`] through the samples within
//! [`SMOOTH_HALF_WIDTH_FRAMES`] of it; pixels whose window cannot fix the
//! polynomial are dropped. The refinement then interpolates the smoothed
//! camera-2 log at camera-1 instants as the raw one ([`super::interpolate`]):
//! the interpolant through fixed smoothed values is continuous in the
//! instant, where a local fit evaluated at a moving instant would jump as
//! samples enter and leave its window.
//!
//! Why these constants:
//!
//! * **Smoothing: degree 2, half-width 3 frames** ([`SMOOTH_DEGREE`],
//!   [`SMOOTH_HALF_WIDTH_FRAMES`]): a 7-point Savitzky-Golay fit inside the
//!   log, one-sided with 4 to 6 points at its ends. Centred, the fitted
//!   pixel's variance is `1/3` of a raw one's (a cubic has the same centre
//!   weights and is noisier at the ends). The fit misses some of the image
//!   curvature, but the same filter on both cameras amounts to smoothing
//!   the 3D path, so the smoothed rays still meet and the bias mostly
//!   leaves the miss: `bench sync --noise-px 0.001 --seeds 5` shows 0.0012
//!   frame of sync error left. Chosen on `bench sync --offset-frames 0.6
//!   --noise-px 0.5 --seeds 40` (not the default scenes), refined sync2
//!   error RMS: 0.0159 frame here; a line over ±2 frames 0.0308 (biased);
//!   a quadratic over ±4 0.0160; cubics over ±4 and ±5 0.0186 and 0.0185.
//! * **Noise**: [`crate::pixel_log::estimate_pixel_noise`] (leave-one-out
//!   scatter about quartics over ±4 frames, per axis, glitches left out),
//!   the estimate `detect-object` and the rig-health block use. The
//!   smoothing's quadratic, predicting a left-out pixel from its
//!   neighbours, would count the spiral's curvature as noise (more than
//!   doubling it, and the sync's sigma with it); the quartic reads it
//!   within a few percent (`cargo test --lib track::tests_sync` prints
//!   both), at about 25% scatter per camera on a 12-frame flight.
//!
//! No thesis equation. Which noise to use, and the refinement itself, are
//! the caller's.

use crate::local_fit::{fit_at, Sample};
use crate::pixel_log::{track_samples, PixelObs};

/// Degree of the local fits.
pub const SMOOTH_DEGREE: usize = 2;
/// Half-width of their window, frames.
pub const SMOOTH_HALF_WIDTH_FRAMES: f64 = 3.0;

/// `obs` (sorted by frame) with each pixel replaced by its local fit (see
/// the module); the pixel sigma is cleared, frame and line kept.
pub fn smooth_log(obs: &[PixelObs]) -> Vec<PixelObs> {
    let samples = track_samples(obs);
    obs.iter()
        .zip(&samples)
        .filter_map(|(o, s)| {
            let f = fit_at(&samples, s.t, SMOOTH_HALF_WIDTH_FRAMES, SMOOTH_DEGREE)?;
            Some(PixelObs {
                u_px: f.value[0],
                v_px: f.value[1],
                sigma_px: None,
                ..*o
            })
        })
        .collect()
}

/// The weights of raw pixel `index` of `obs` (sorted by frame) in the
/// smoothed pixels of [`smooth_log`]: `(frame, w)` for each smoothed pixel
/// it enters, so nudging that pixel by `e` moves them by `w e` (the fits
/// are linear in the pixels, the same for both axes).
pub fn find_smoothing_weights(obs: &[PixelObs], index: usize) -> Vec<(i64, f64)> {
    let Some(centre) = obs.get(index) else {
        return Vec::new();
    };
    let t = centre.frame as f64;
    // Only samples within two half-widths enter the fits that see it.
    let reach = 2.0 * SMOOTH_HALF_WIDTH_FRAMES;
    let lo = obs.partition_point(|o| (o.frame as f64) < t - reach);
    let hi = obs.partition_point(|o| (o.frame as f64) <= t + reach);
    let unit: Vec<Sample> = (lo..hi)
        .map(|i| Sample {
            t: obs[i].frame as f64,
            y: [f64::from(u8::from(i == index)), 0.0],
        })
        .collect();
    unit.iter()
        .filter(|s| (s.t - t).abs() <= SMOOTH_HALF_WIDTH_FRAMES)
        .filter_map(|s| {
            let f = fit_at(&unit, s.t, SMOOTH_HALF_WIDTH_FRAMES, SMOOTH_DEGREE)?;
            // Frames are whole numbers held exactly in f64.
            Some((s.t as i64, f.value[0]))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use approx::assert_relative_eq;

    fn log(frames: impl Iterator<Item = i64>, f: impl Fn(f64) -> [f64; 2]) -> Vec<PixelObs> {
        frames
            .map(|k| {
                let [u, v] = f(k as f64);
                PixelObs {
                    frame: k,
                    u_px: u,
                    v_px: v,
                    line: k as usize + 2,
                    sigma_px: Some(0.2),
                }
            })
            .collect()
    }

    #[test]
    fn a_quadratic_track_is_kept_and_a_lone_pixel_dropped() {
        let quad = |x: f64| [5.0 + 3.0 * x - 0.2 * x * x, 1.0 + 0.1 * x * x];
        let mut obs = log((0..20).chain([40]), quad);
        let smooth = smooth_log(&obs);
        assert_eq!(smooth.len(), 20);
        for (s, o) in smooth.iter().zip(&obs) {
            assert_relative_eq!(s.u_px, o.u_px, epsilon = 1e-9);
            assert_relative_eq!(s.v_px, o.v_px, epsilon = 1e-9);
            assert_eq!((s.frame, s.line, s.sigma_px), (o.frame, o.line, None));
        }
        // The weights of a pixel: the centre weight of the 7-point
        // quadratic is 7/21, the one 3 frames away -2/21; a nudge moves the
        // smoothed pixels by them.
        let w = find_smoothing_weights(&obs, 10);
        assert_eq!(w.len(), 7);
        assert_eq!(w[3].0, 10);
        assert_relative_eq!(w[3].1, 1.0 / 3.0, epsilon = 1e-9);
        assert_relative_eq!(w[0].1, -2.0 / 21.0, epsilon = 1e-9);
        obs[10].v_px += 1.0;
        let moved = smooth_log(&obs);
        for (frame, wk) in w {
            let k = frame as usize;
            assert_relative_eq!(moved[k].v_px - smooth[k].v_px, wk, epsilon = 1e-9);
            assert_relative_eq!(moved[k].u_px, smooth[k].u_px, epsilon = 1e-9);
        }
        assert!(find_smoothing_weights(&obs, 99).is_empty());
    }

    #[test]
    fn smoothing_cuts_the_noise_and_the_scatter_estimates_it() {
        let mut rng = Rng::seed_from(11);
        let truth = |x: f64| [300.0 + 40.0 * (0.2 * x).sin(), 200.0 + 0.5 * x * x];
        let obs: Vec<PixelObs> = log(0..300, truth)
            .into_iter()
            .map(|o| PixelObs {
                u_px: o.u_px + 0.3 * rng.normal(),
                v_px: o.v_px + 0.3 * rng.normal(),
                ..o
            })
            .collect();
        let smooth = smooth_log(&obs);
        let err2: f64 = smooth[3..297]
            .iter()
            .map(|o| {
                let t = truth(o.frame as f64);
                (o.u_px - t[0]).powi(2) + (o.v_px - t[1]).powi(2)
            })
            .sum::<f64>()
            / (2.0 * 294.0);
        // Variance 1/3 of the raw 0.09 px^2, give or take the sampling.
        assert!((err2 / 0.09 - 1.0 / 3.0).abs() < 0.07, "{err2}");
        let noise = crate::pixel_log::estimate_pixel_noise(&obs).unwrap();
        assert!((noise - 0.3).abs() < 0.03, "{noise}");
        assert!(crate::pixel_log::estimate_pixel_noise(&obs[..5]).is_none());
    }
}
