//! Sync light: brightness trace inside a ROI and the switch-off frame.

use image::GrayImage;
use rayon::prelude::*;

use super::listing::decode_frame;
use super::{FrameFile, FramesError, Roi};
use crate::stats::median;

/// Default number of consecutive frames the light must stay below the
/// threshold for a switch-off to count (see [`find_switch_off`]).
pub const DEFAULT_SWITCH_HOLD: usize = 3;

/// Sync-light switch-off found by [`find_switch_off`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyncResult {
    /// First frame with the light off.
    pub frame: i64,
    /// Robust "on" brightness (median of the upper cluster).
    pub on_level: f64,
    /// Robust "off" brightness (median of the lower cluster).
    pub off_level: f64,
    /// Decision threshold: midpoint of the two levels.
    pub threshold: f64,
}

/// Mean gray level inside `roi`.
///
/// # Errors
/// [`FramesError::RoiOutside`] (without a path) when the ROI does not fit.
pub fn mean_in_roi(img: &GrayImage, roi: Roi) -> Result<f64, FramesError> {
    let (w, h) = img.dimensions();
    if !roi.fits(w, h) {
        return Err(FramesError::RoiOutside {
            roi,
            width: w,
            height: h,
            path: None,
        });
    }
    let stride = w as usize;
    let raw = img.as_raw();
    let mut sum = 0u64;
    for y in roi.y as usize..(roi.y + roi.h) as usize {
        let row = &raw[y * stride + roi.x as usize..y * stride + (roi.x + roi.w) as usize];
        sum += row.iter().map(|&v| u64::from(v)).sum::<u64>();
    }
    Ok(sum as f64 / roi.area() as f64)
}

/// [`mean_in_roi`] of the frame read from `path`, whose error names it.
pub(super) fn mean_in_frame_roi(
    img: &GrayImage,
    roi: Roi,
    path: &std::path::Path,
) -> Result<f64, FramesError> {
    mean_in_roi(img, roi).map_err(|e| match e {
        FramesError::RoiOutside {
            roi, width, height, ..
        } => FramesError::RoiOutside {
            roi,
            width,
            height,
            path: Some(path.to_path_buf()),
        },
        e => e,
    })
}

/// Mean intensity inside `roi` for every frame (decoded in parallel), in the
/// order of `frames`.
///
/// # Errors
/// [`FramesError::RoiOutside`] naming the ROI, the image size and the file;
/// [`FramesError::Decode`] for an unreadable frame.
pub fn brightness_trace(frames: &[FrameFile], roi: Roi) -> Result<Vec<(i64, f64)>, FramesError> {
    frames
        .par_iter()
        .map(|f| {
            let img = decode_frame(&f.path)?;
            Ok((f.frame, mean_in_frame_roi(&img, roi, &f.path)?))
        })
        .collect()
}

/// [`find_switch_off_with`] with `hold` = [`DEFAULT_SWITCH_HOLD`] (3).
///
/// # Errors
/// As [`find_switch_off_with`].
pub fn find_switch_off(trace: &[(i64, f64)]) -> Result<SyncResult, FramesError> {
    find_switch_off_with(trace, DEFAULT_SWITCH_HOLD)
}

/// Finds the first frame in which the sync light is off.
///
/// Levels: the brightness values are split in two clusters by 1-D 2-means
/// (started at min and max); `on_level` / `off_level` are the medians of the
/// upper / lower cluster and `threshold` their midpoint. The levels must be
/// distinct: their gap must exceed 5 × the pooled robust noise σ
/// (1.4826 × MAD within the clusters), otherwise the light never changed.
///
/// Switch-off frame: the first entry (in trace order) below the threshold
/// that follows at least one entry above it **and stays below for `hold`
/// consecutive entries** (itself included; `hold` is at least 1). Shorter dips
/// are treated as noise and skipped; a dip that reaches the end of the trace
/// before `hold` entries does not count. A light that is switched on again
/// later does not matter: the first switch-off is returned.
///
/// # Errors
/// [`FramesError::NoSwitchOff`] when the trace is too short, not finite,
/// never changes level, is never on before going off, or never stays off.
pub fn find_switch_off_with(trace: &[(i64, f64)], hold: usize) -> Result<SyncResult, FramesError> {
    let fail = |reason: String| Err(FramesError::NoSwitchOff { reason });
    let hold = hold.max(1);
    if trace.len() < 2 {
        return fail(format!(
            "trace has {} frame(s), need at least 2",
            trace.len()
        ));
    }
    if let Some((f, _)) = trace.iter().find(|(_, v)| !v.is_finite()) {
        return fail(format!("brightness of frame {f} is not finite"));
    }
    let vals: Vec<f64> = trace.iter().map(|t| t.1).collect();
    let (mut lo_c, mut hi_c) = vals
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if hi_c - lo_c <= 0.0 {
        return fail(format!(
            "brightness is constant ({lo_c:.2}): the light never changes"
        ));
    }
    let mut cut = 0.5 * (lo_c + hi_c);
    for _ in 0..100 {
        let (mut sl, mut nl, mut sh, mut nh) = (0.0, 0usize, 0.0, 0usize);
        for &v in &vals {
            if v < cut {
                sl += v;
                nl += 1;
            } else {
                sh += v;
                nh += 1;
            }
        }
        if nl == 0 || nh == 0 {
            break;
        }
        lo_c = sl / nl as f64;
        hi_c = sh / nh as f64;
        let new_cut = 0.5 * (lo_c + hi_c);
        if new_cut == cut {
            break;
        }
        cut = new_cut;
    }
    let mut lower: Vec<f64> = vals.iter().copied().filter(|&v| v < cut).collect();
    let mut upper: Vec<f64> = vals.iter().copied().filter(|&v| v >= cut).collect();
    // the values are finite, so a median is `None` only for an empty cluster
    let (Some(off_level), Some(on_level)) = (median(&mut lower), median(&mut upper)) else {
        return fail("brightness does not split into on and off levels".into());
    };
    let mut dev: Vec<f64> = lower
        .iter()
        .map(|v| (v - off_level).abs())
        .chain(upper.iter().map(|v| (v - on_level).abs()))
        .collect();
    let sigma = 1.4826 * median(&mut dev).unwrap_or(0.0);
    let gap = on_level - off_level;
    if gap <= 5.0 * sigma {
        return fail(format!(
            "no distinct on/off levels: gap {gap:.2} between clusters is within noise (sigma {sigma:.2}); the light never changes"
        ));
    }
    let threshold = 0.5 * (on_level + off_level);
    let mut seen_on = false;
    for i in 0..vals.len() {
        if vals[i] > threshold {
            seen_on = true;
        } else if seen_on
            && i + hold <= vals.len()
            && vals[i..i + hold].iter().all(|&v| v < threshold)
        {
            return Ok(SyncResult {
                frame: trace[i].0,
                on_level,
                off_level,
                threshold,
            });
        }
    }
    if !seen_on {
        fail(format!("the light is never on (threshold {threshold:.2})"))
    } else {
        fail(format!(
            "the light never stays off for {hold} frames after being on (threshold {threshold:.2})"
        ))
    }
}
