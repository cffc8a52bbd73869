//! The sync light's switch-off to a fraction of a frame, from the partial
//! brightness of the frame during which it switched off (docs/design.md §13).
//!
//! Exposure assumption: frame `f` integrates light over `[f, f + e)` in
//! frame units, `e` the exposure as a share of the frame interval (1 = the
//! whole frame), and the light goes from its on level to its off level
//! instantly. The frame the light switches off in then has the lit share
//! `b = (B - off) / (on - off)` (its ROI brightness `B` between the levels of
//! [`super::find_switch_off`], clamped to `[0, 1]`), and the switch-off is at
//!
//! `s = F + e b`,
//!
//! with `F` that frame. `F` is the whole-frame switch-off frame `F0` (first
//! frame below the midpoint) when it is more lit (`b(F0)`) than `F0 - 1` is
//! dimmed (`1 - b(F0 - 1)`), else `F0 - 1`. With `e < 1` a switch-off
//! between exposures (`F + e` to `F + 1`) leaves no partial frame: it reads
//! as `F + e` and is flagged ([`FractionalSync::between_exposures`], both
//! frames within [`SATURATED_SHARE`] of fully lit and fully dark). Both cameras must share `e` for their syncs to pair (a
//! different `e` shifts each camera's mid-exposure by `e / 2`).
//!
//! **Uncertainty.** `sigma = e sqrt(s_B^2 + r^2) / (on - off)`: `s_B` the
//! noise of the region's mean brightness (1.4826 x the median distance of
//! the other frames from their level), `r` the rounding of 8-bit pixels:
//! `q` ([`QUANTISATION_SIGMA_GRAY`]) when the pixels are too quiet to dither
//! it (per-pixel noise `s_B sqrt(N)` below `q`, `N` the region's pixels: a
//! uniform light rounds alike everywhere), else `q / sqrt(N)`. A switch-off between exposures
//! adds the uniform spread `(1 - e) / sqrt(12)`. Left out: a light that
//! does not go off instantly (its decay shifts both cameras alike only if
//! they share the light and the exposure). No thesis equation; the study
//! read whole frames. Using the result is the caller's.

use super::object::QUANTISATION_SIGMA_GRAY;
use super::{FramesError, SyncResult};
use crate::stats::{median, MAD_TO_SIGMA};

/// Lit shares within this of 0 or 1 count as fully dark or lit when telling
/// whether the switch-off fell between exposures.
pub const SATURATED_SHARE: f64 = 0.02;

/// A switch-off to a fraction of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FractionalSync {
    /// Switch-off instant, fractional frame (`F + e b`).
    pub frame: f64,
    /// The frame `F` the light switched off in.
    pub partial_frame: i64,
    /// Its lit share `b`, in `[0, 1]`.
    pub lit_share: f64,
    /// The exposure `e` assumed, share of a frame.
    pub exposure: f64,
    /// No frame is partly lit and `e < 1`: the switch-off lies anywhere in
    /// `[frame, frame + 1 - e]`.
    pub between_exposures: bool,
    /// Standard uncertainty of `frame`, frames (see the module docs).
    pub sigma_frames: f64,
    /// Noise of the region's mean brightness, gray levels.
    pub noise_gray: f64,
}

/// Noise of the trace's levels, gray: 1.4826 x the median distance of each
/// frame but `skip` from the nearer of the two levels.
fn level_noise(trace: &[(i64, f64)], sync: &SyncResult, skip: [i64; 2]) -> f64 {
    let mut dev: Vec<f64> = trace
        .iter()
        .filter(|(f, _)| !skip.contains(f))
        .map(|(_, b)| (b - sync.on_level).abs().min((b - sync.off_level).abs()))
        .collect();
    MAD_TO_SIGMA * median(&mut dev).unwrap_or(0.0)
}

/// The lit share of brightness `b` between the levels of `sync`.
fn lit_share(b: f64, sync: &SyncResult) -> f64 {
    ((b - sync.off_level) / (sync.on_level - sync.off_level)).clamp(0.0, 1.0)
}

/// The switch-off of `sync` (found in `trace`, the mean brightness of a
/// region of `region_px` pixels) to a fraction of a frame, for exposure
/// `exposure` (share of a frame, in `(0, 1]`).
///
/// # Errors
/// [`FramesError::NoSwitchOff`] when the exposure is out of range or the
/// frame before the switch-off frame is not in the trace.
pub fn fractional_switch_off(
    trace: &[(i64, f64)],
    sync: &SyncResult,
    exposure: f64,
    region_px: usize,
) -> Result<FractionalSync, FramesError> {
    if !(exposure > 0.0 && exposure <= 1.0) {
        return Err(FramesError::NoSwitchOff {
            reason: format!("exposure {exposure} is not in (0, 1] of a frame"),
        });
    }
    let level = |frame: i64| trace.iter().find(|(f, _)| *f == frame).map(|t| t.1);
    let f0 = sync.frame;
    let (Some(prev), Some(cur)) = (level(f0 - 1), level(f0)) else {
        return Err(FramesError::NoSwitchOff {
            reason: format!(
                "frame {} (before the switch-off frame {f0}) is not among the frames: no partial frame to read",
                f0 - 1
            ),
        });
    };
    let (b_prev, b_cur) = (lit_share(prev, sync), lit_share(cur, sync));
    let (partial_frame, b) = if b_cur > 1.0 - b_prev {
        (f0, b_cur)
    } else {
        (f0 - 1, b_prev)
    };
    let between_exposures =
        exposure < 1.0 && b_prev > 1.0 - SATURATED_SHARE && b_cur < SATURATED_SHARE;
    let noise_gray = level_noise(trace, sync, [f0 - 1, f0]);
    let root_n = (region_px.max(1) as f64).sqrt();
    let rounding = if noise_gray * root_n >= QUANTISATION_SIGMA_GRAY {
        QUANTISATION_SIGMA_GRAY / root_n
    } else {
        QUANTISATION_SIGMA_GRAY
    };
    let read = exposure * noise_gray.hypot(rounding)
        / (sync.on_level - sync.off_level)
            .abs()
            .max(f64::MIN_POSITIVE);
    let spread = if between_exposures {
        (1.0 - exposure) / 12f64.sqrt()
    } else {
        0.0
    };
    Ok(FractionalSync {
        frame: partial_frame as f64 + exposure * b,
        partial_frame,
        lit_share: b,
        exposure,
        between_exposures,
        sigma_frames: read.hypot(spread),
        noise_gray,
    })
}

#[cfg(test)]
mod tests {
    use super::super::find_switch_off;
    use super::*;
    use approx::assert_relative_eq;

    /// A trace with the light (on 250, off 200) switching off at `s`.
    fn trace(s: f64, e: f64) -> Vec<(i64, f64)> {
        (0..30)
            .map(|f| {
                let share = ((s - f as f64) / e).clamp(0.0, 1.0);
                (f, 200.0 + 50.0 * share)
            })
            .collect()
    }

    #[test]
    fn reads_the_switch_off_instant_from_the_partial_frame() {
        for e in [1.0f64, 0.5, 0.25] {
            for s in [12.0f64, 12.1, 12.37, 12.45, 12.51, 12.8] {
                // Between exposures, or at a frame start with e < 1: no
                // partial frame (checked below).
                if s - s.floor() > e || (e < 1.0 && s.fract() == 0.0) {
                    continue;
                }
                let t = trace(s, e);
                let sync = find_switch_off(&t).unwrap();
                let fs = fractional_switch_off(&t, &sync, e, 1).unwrap();
                assert_relative_eq!(fs.frame, s, epsilon = 1e-9);
                assert!(!fs.between_exposures || e == 1.0, "s {s} e {e}");
                // At a frame start the fully lit frame before reads as well.
                let want = if s.fract() == 0.0 { 11 } else { 12 };
                assert_eq!(fs.partial_frame, want, "s {s} e {e}");
            }
        }
        // Between exposures: the earliest instant consistent with the frames.
        let t = trace(12.7, 0.5);
        let fs = fractional_switch_off(&t, &find_switch_off(&t).unwrap(), 0.5, 1).unwrap();
        assert_relative_eq!(fs.frame, 12.5, epsilon = 1e-9);
        assert!(fs.between_exposures);
        let sync = find_switch_off(&t).unwrap();
        assert!(fractional_switch_off(&t, &sync, 0.0, 1).is_err());
        assert!(fractional_switch_off(&t, &sync, f64::NAN, 1).is_err());
        assert!(fractional_switch_off(&t[13..], &sync, 1.0, 1).is_err());
    }

    #[test]
    fn the_stated_sigma_follows_the_brightness_noise() {
        // A light 50 gray levels bright, with seeded noise on the region's
        // mean: the reading's scatter over many traces is the stated sigma.
        let mut rng = crate::rng::Rng::seed_from(5);
        for noise in [0.0, 1.0, 3.0] {
            let (mut err2, mut var, n) = (0.0, 0.0, 400);
            for _ in 0..n {
                let s = 12.2 + 0.6 * rng.uniform();
                let t: Vec<(i64, f64)> = trace(s, 1.0)
                    .into_iter()
                    .map(|(f, b)| (f, b + noise * rng.normal()))
                    .collect();
                let fs = fractional_switch_off(&t, &find_switch_off(&t).unwrap(), 1.0, 1).unwrap();
                err2 += (fs.frame - s).powi(2);
                var += fs.sigma_frames.powi(2);
            }
            let (rms, sigma) = ((err2 / n as f64).sqrt(), (var / n as f64).sqrt());
            eprintln!("noise {noise}: error RMS {rms:.4} frame, stated {sigma:.4}");
            // Without noise only the rounding floor is stated (these traces
            // are not rounded, so the error is nil).
            if noise == 0.0 {
                assert!(rms < 1e-9 && (sigma - QUANTISATION_SIGMA_GRAY / 50.0).abs() < 1e-9);
            } else {
                assert!((0.7..=1.3).contains(&(rms / sigma)), "{rms} {sigma}");
            }
        }
        // Between exposures the uniform spread is stated.
        let t = trace(12.7, 0.5);
        let fs = fractional_switch_off(&t, &find_switch_off(&t).unwrap(), 0.5, 1).unwrap();
        assert!(fs.sigma_frames >= 0.5 / 12f64.sqrt());
    }
}
