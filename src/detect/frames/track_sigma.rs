//! The data-driven part of a camera run's pixel sigma: the scatter of the
//! run's 2D track about a smooth local fit, as DLTdv-style tools estimate
//! it, added to each frame's image-noise term.
//!
//! Method ([`apply_track_scatter`]): the hits of one camera run, sorted by
//! frame, are the samples `(frame, [u, v])` of
//! [`crate::local_fit::estimate_track_noise`]; each is predicted from its
//! neighbours within four frames by a quartic fitted without it, and the
//! per-axis scatter `s` is the RMS of those prediction errors with glitch
//! frames left out ([`crate::local_fit::Scatter::sigma`]). What image
//! noise already explains is taken off:
//! `excess² = max(0, s² − mean(noise_i²))`, and every frame's sigma becomes
//! `sigma_i = sqrt(noise_i² + excess²)`, with `noise_i` the frame's
//! image-noise term ([`super::ObjectHit::sigma_px`]). The excess is what a
//! real video adds and the noise model misses: compression, blur, the
//! silhouette's pixel edge, a weighting bias that changes from frame to
//! frame.
//!
//! A run with fewer than [`MIN_SCATTER_FRAMES`] predictable frames (a
//! quartic needs six neighbours) keeps the noise term alone. The fit
//! assumes the object moves smoothly over the window: motion sharper than
//! a quartic over 9 frames counts as scatter (a larger, safe sigma); an
//! error that stays the same from frame to frame (a constant bias) does not
//! show as scatter and is not covered. No thesis equation.

use super::run::ObjectPoint;
use crate::local_fit::{estimate_track_noise, Sample};

/// Fewest frames of a run whose scatter is used.
pub const MIN_SCATTER_FRAMES: usize = 5;

/// What [`apply_track_scatter`] found for a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSigma {
    /// Frames whose position could be predicted from their neighbours.
    pub frames: usize,
    /// Per-axis scatter of the track about its local fit, px.
    pub scatter_px: f64,
    /// RMS of the frames' image-noise terms, px.
    pub noise_rms_px: f64,
    /// The excess added in quadrature to every frame's noise term, px.
    pub excess_px: f64,
}

/// Adds the track's excess scatter to every hit's `sigma_px` (module docs)
/// and returns what was found; `None` (sigmas untouched) when the run has
/// too few predictable frames. `hits` must be sorted by frame, their
/// `sigma_px` still the noise term.
pub fn apply_track_scatter(hits: &mut [ObjectPoint]) -> Option<TrackSigma> {
    let samples: Vec<Sample> = hits
        .iter()
        .map(|h| Sample {
            t: h.frame as f64,
            y: h.uv_px,
        })
        .collect();
    let s = estimate_track_noise(&samples)?;
    if s.samples < MIN_SCATTER_FRAMES {
        return None;
    }
    let scatter_px = s.sigma;
    let n = hits.len().max(1) as f64;
    let noise_var = hits.iter().map(|h| h.noise_sigma_px.powi(2)).sum::<f64>() / n;
    let excess_var = (scatter_px * scatter_px - noise_var).max(0.0);
    for h in hits.iter_mut() {
        h.sigma_px = (h.noise_sigma_px.powi(2) + excess_var).sqrt();
    }
    Some(TrackSigma {
        frames: s.samples,
        scatter_px,
        noise_rms_px: noise_var.sqrt(),
        excess_px: excess_var.sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use approx::assert_relative_eq;

    fn track(jitter: f64, noise_px: f64, frames: i64) -> Vec<ObjectPoint> {
        let mut rng = Rng::seed_from(3);
        (0..frames)
            .map(|f| {
                let t = f as f64;
                ObjectPoint {
                    frame: f,
                    uv_px: [
                        100.0 + 7.0 * t - 0.05 * t * t + jitter * rng.normal(),
                        50.0 + 0.1 * t * t + jitter * rng.normal(),
                    ],
                    sigma_px: noise_px,
                    noise_sigma_px: noise_px,
                }
            })
            .collect()
    }

    /// A jitter of 0.1 px beyond a stated 0.01 px comes back as the sigma.
    #[test]
    fn excess_scatter_joins_the_noise_term() {
        let mut hits = track(0.1, 0.01, 300);
        let t = apply_track_scatter(&mut hits).unwrap();
        assert_eq!(t.frames, 296);
        assert!((t.scatter_px - 0.1).abs() < 0.015, "{t:?}");
        assert_relative_eq!(t.noise_rms_px, 0.01, epsilon = 1e-12);
        assert_relative_eq!(
            hits[7].sigma_px,
            (0.01f64.powi(2) + t.excess_px.powi(2)).sqrt(),
            epsilon = 1e-12
        );
        assert!(hits[7].sigma_px > 0.08, "{:?}", hits[7]);
    }

    /// A track no rougher than its noise term keeps the noise term.
    #[test]
    fn smooth_track_keeps_the_noise_term() {
        let mut hits = track(0.0, 0.05, 40);
        let t = apply_track_scatter(&mut hits).unwrap();
        assert_eq!(t.excess_px, 0.0);
        assert!(hits.iter().all(|h| h.sigma_px == 0.05));
    }

    /// One frame, or a handful, has no track to scatter about.
    #[test]
    fn short_run_is_left_alone() {
        let mut hits = track(0.3, 0.01, 1);
        assert!(apply_track_scatter(&mut hits).is_none());
        let mut hits = track(0.3, 0.01, 6);
        assert!(apply_track_scatter(&mut hits).is_none());
        assert!(hits.iter().all(|h| h.sigma_px == 0.01));
    }
}
