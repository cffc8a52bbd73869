//! Object detection over a whole frame sequence, in parallel; the run's
//! pixel sigmas then get the track's scatter ([`super::track_sigma`]).
//! No thesis equation.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use image::GrayImage;
use rayon::prelude::*;

use super::listing::decode_frame;
use super::object::{detect_object, NoObject, ObjectOptions};
use super::track_sigma::{apply_track_scatter, TrackSigma};
use super::{FrameFile, FramesError, Roi};

/// Added to [`super::ObjectHit::centroid`] (pixel centres at integers) to
/// give the pixel-log convention of the crate (origin at the top-left
/// corner of the top-left pixel, pixel centres at half-integers), which the
/// grid detector and the synthetic renderer use too.
pub const PIXEL_CENTRE_OFFSET: f64 = 0.5;

fn to_log_convention(c: [f64; 2]) -> [f64; 2] {
    [c[0] + PIXEL_CENTRE_OFFSET, c[1] + PIXEL_CENTRE_OFFSET]
}

/// The object in one frame, as a pixel log records it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectPoint {
    /// Frame number.
    pub frame: i64,
    /// Centroid `[u, v]` in the pixel-log convention (pixel centres at
    /// half-integers; see `PIXEL_CENTRE_OFFSET`), px.
    pub uv_px: [f64; 2],
    /// Standard uncertainty of `u` and of `v`, px: the image-noise term
    /// `noise_sigma_px` and, once the whole run is detected, the track's
    /// excess scatter in quadrature ([`super::apply_track_scatter`]).
    pub sigma_px: f64,
    /// The image-noise term alone ([`super::ObjectHit::sigma_px`]), px.
    pub noise_sigma_px: f64,
}

/// An object detection (pixel-log convention) as a pixel-log row with its
/// `sigma_px`; `line` is 0.
impl From<ObjectPoint> for crate::pixel_log::PixelObs {
    fn from(p: ObjectPoint) -> Self {
        crate::pixel_log::PixelObs {
            sigma_px: Some(p.sigma_px),
            ..crate::pixel_log::PixelObs::from((p.frame, p.uv_px))
        }
    }
}

/// Result of [`detect_objects`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ObjectRun {
    /// The object in every frame with exactly one, sorted by frame.
    pub hits: Vec<ObjectPoint>,
    /// `(frame, reason)` for decoded frames without a usable object (missing,
    /// ambiguous, too dark, overexposed), sorted by frame.
    pub skipped: Vec<(i64, String)>,
    /// `(file, decoder message)` for unreadable / truncated images (only when
    /// not `strict`), in frame order.
    pub bad_files: Vec<(PathBuf, String)>,
    /// The track scatter added to the hits' `sigma_px`; `None` when the run
    /// is too short for it (see [`super::apply_track_scatter`]).
    pub track_sigma: Option<TrackSigma>,
}

/// What one frame gave.
pub(crate) enum Outcome {
    Hit(ObjectPoint),
    Skip(i64, String),
    Bad(PathBuf, String),
}

fn one(
    f: &FrameFile,
    background: &GrayImage,
    opts: &ObjectOptions,
    strict: bool,
) -> Result<Outcome, FramesError> {
    let img = match decode_frame(&f.path) {
        Ok(img) => img,
        Err(FramesError::Decode { path, message }) if !strict => {
            return Ok(Outcome::Bad(path, message))
        }
        Err(e) => return Err(e),
    };
    judge_frame(f.frame, &img, background, opts, &f.path)
}

/// Runs [`detect_object`] on decoded frame `frame` (read from `path`, named
/// in errors) and sorts the result into hit, skip or fault.
pub(crate) fn judge_frame(
    frame: i64,
    img: &GrayImage,
    background: &GrayImage,
    opts: &ObjectOptions,
    path: &Path,
) -> Result<Outcome, FramesError> {
    match detect_object(img, background, opts) {
        Ok(hit) => Ok(Outcome::Hit(ObjectPoint {
            frame,
            uv_px: to_log_convention(hit.centroid),
            sigma_px: hit.sigma_px,
            noise_sigma_px: hit.sigma_px,
        })),
        Err(NoObject::SizeMismatch { width, height, .. }) => Err(FramesError::SizeMismatch {
            path: path.to_path_buf(),
            width,
            height,
            expected_width: background.width(),
            expected_height: background.height(),
        }),
        Err(NoObject::RoiOutside { roi, width, height }) => Err(FramesError::RoiOutside {
            roi,
            width,
            height,
            path: Some(path.to_path_buf()),
        }),
        Err(reason) => Ok(Outcome::Skip(frame, reason.to_string())),
    }
}

pub(crate) fn check_roi(background: &GrayImage, opts: &ObjectOptions) -> Result<(), FramesError> {
    let (w, h) = background.dimensions();
    let roi = opts.roi.unwrap_or(Roi::full(w, h));
    if roi.fits(w, h) {
        Ok(())
    } else {
        Err(FramesError::RoiOutside {
            roi,
            width: w,
            height: h,
            path: None,
        })
    }
}

pub(crate) fn collect(outcomes: Vec<Outcome>) -> ObjectRun {
    let mut run = ObjectRun::default();
    for o in outcomes {
        match o {
            Outcome::Hit(p) => run.hits.push(p),
            Outcome::Skip(f, r) => run.skipped.push((f, r)),
            Outcome::Bad(p, m) => run.bad_files.push((p, m)),
        }
    }
    run.hits.sort_by_key(|h| h.frame);
    run.skipped.sort_by_key(|s| s.0);
    run.track_sigma = apply_track_scatter(&mut run.hits);
    run
}

/// Decodes every frame and runs [`detect_object`] on it, in parallel (rayon),
/// keeping no decoded frame beyond its own detection (memory ≈ one frame per
/// worker thread).
///
/// `progress` is called after each frame with the number of frames finished
/// so far (from worker threads, in no particular order; the largest value
/// seen is the progress). Frames without a usable object go to `skipped`
/// with a human-readable reason. An unreadable or truncated image goes to
/// `bad_files` and is skipped, unless `strict`, in which case the run fails
/// with [`FramesError::Decode`] naming the file.
///
/// # Errors
/// [`FramesError::Decode`] (strict only), [`FramesError::SizeMismatch`] for a
/// frame of a different size from the background, [`FramesError::RoiOutside`]
/// when the ROI does not fit the background.
pub fn detect_objects(
    frames: &[FrameFile],
    background: &GrayImage,
    opts: &ObjectOptions,
    strict: bool,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<ObjectRun, FramesError> {
    check_roi(background, opts)?;
    let done = AtomicUsize::new(0);
    let outcomes = frames
        .par_iter()
        .map(|f| {
            let o = one(f, background, opts, strict);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            o
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(collect(outcomes))
}

/// Same as [`detect_objects`] on the calling thread only (for comparison and
/// benchmarking); gives identical results.
///
/// # Errors
/// As [`detect_objects`].
pub fn detect_objects_sequential(
    frames: &[FrameFile],
    background: &GrayImage,
    opts: &ObjectOptions,
    strict: bool,
    progress: &dyn Fn(usize),
) -> Result<ObjectRun, FramesError> {
    check_roi(background, opts)?;
    let mut outcomes = Vec::with_capacity(frames.len());
    for (i, f) in frames.iter().enumerate() {
        outcomes.push(one(f, background, opts, strict)?);
        progress(i + 1);
    }
    Ok(collect(outcomes))
}
