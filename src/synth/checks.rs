//! The checks of a scene's settings before it is made: every value within
//! a range whose scene the project's own readers accept ([`check_spec`]),
//! the frame count ([`MAX_SCENE_FRAMES`]) and frame numbers that fit
//! ([`scene_frame`]); and [`SynthError`], why a scene cannot be made.

use super::{SceneSpec, MAX_CAMERA2_OFFSET_FRAMES};
use crate::gridmap::grid_csv::GridDotsError;
use crate::pixel_log::PixelLogError;
use crate::value_text::show_value;
use thiserror::Error;

/// Largest standard deviation of the object's or the grid's pixel noise,
/// px: a hundred pixels, far beyond any centroid's scatter.
pub const MAX_NOISE_PX: f64 = 100.0;

/// Largest magnitude of a radial distortion coefficient (`k1`, `k2`, in
/// normalised image coordinates): real lenses stay well within 1.
pub const MAX_DISTORTION: f64 = 1.0;

/// Most frames a camera of a scene has (path duration x the rig's frame
/// rate): a hundred thousand, an hour of the study's 30 Hz, where each
/// frame is a row of every log, and a rendered image with --render.
pub const MAX_SCENE_FRAMES: f64 = 1e5;

/// A scene that cannot be made.
#[derive(Debug, Error, PartialEq)]
pub enum SynthError {
    /// A camera cannot be aimed (target at its centre or straight up).
    #[error("camera {0} cannot look at the aim point")]
    Aim(u8),
    /// A value out of range.
    #[error("{what} = {} is out of range: {why}", show_value(*value))]
    Range {
        /// Which setting.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The range.
        why: &'static str,
    },
    /// The object never appears in both cameras.
    #[error("the object is never in view of both cameras")]
    NeverSeen,
    /// A camera's grid dots that a grid-dot file cannot hold (none at all:
    /// the grid raised out of view).
    #[error("camera {camera}'s grid (grid_bottom_m = {} m)", show_value(*grid_bottom_m))]
    GridDots {
        /// 1 or 2.
        camera: usize,
        /// The grid's lowest row, m.
        grid_bottom_m: f64,
        /// What the grid-dot format refuses.
        source: GridDotsError,
    },
    /// A camera's detections that a pixel log cannot hold.
    #[error("camera {camera}'s pixel log")]
    Log {
        /// 1 or 2.
        camera: usize,
        /// What the pixel-log format refuses.
        source: PixelLogError,
    },
    /// A scene of more frames than [`MAX_SCENE_FRAMES`].
    #[error("the path lasts {duration_s} s: at the rig's {fps} Hz that is {frames} frames a camera, more than the limit {MAX_SCENE_FRAMES}; lower frame_rate_hz")]
    TooManyFrames {
        /// The path's duration, s.
        duration_s: f64,
        /// The rig's frame rate, Hz.
        fps: f64,
        /// Frames the scene would have.
        frames: f64,
    },
    /// A sync frame whose scene frames pass the largest frame number.
    #[error("{what} = {value}: the scene's frames from it ({value} + {frames}) pass the largest frame number {}", i64::MAX)]
    FrameNumber {
        /// `sync1` or `sync2`.
        what: &'static str,
        /// Its value.
        value: i64,
        /// Frames after it the scene numbers (lead frames and the path).
        frames: i64,
    },
}

crate::error::input_fault_always!(SynthError);

/// Camera frame number `sync + lead_frames + k`, checked: `None` past the
/// range of a frame number.
pub fn scene_frame(sync: i64, lead_frames: i64, k: i64) -> Option<i64> {
    sync.checked_add(lead_frames)?.checked_add(k)
}

/// Check that both cameras' frames, up to `sync + lead_frames + frames`,
/// have numbers.
fn check_frame_numbers(spec: &SceneSpec, frames: i64) -> Result<(), SynthError> {
    for (what, value) in [("sync1", spec.sync1), ("sync2", spec.sync2)] {
        let ends = [0, frames].map(|k| scene_frame(value, spec.lead_frames, k));
        if ends.contains(&None) {
            return Err(SynthError::FrameNumber {
                what,
                value,
                frames: spec.lead_frames.saturating_add(frames),
            });
        }
    }
    Ok(())
}

fn check(what: &'static str, value: f64, ok: bool, why: &'static str) -> Result<(), SynthError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(SynthError::Range { what, value, why })
    }
}

/// Check every setting of `spec` that has a range.
pub fn check_spec(spec: &SceneSpec) -> Result<(), SynthError> {
    check("f_px", spec.f_px, spec.f_px > 0.0, "must be > 0")?;
    check(
        "grid_spacing_m",
        spec.grid_spacing_m,
        spec.grid_spacing_m > 1e-3,
        "must be > 1 mm",
    )?;
    for (what, value) in [
        ("noise_px", spec.noise_px),
        ("grid_noise_px", spec.grid_noise_px),
    ] {
        check(
            what,
            value,
            (0.0..=MAX_NOISE_PX).contains(&value),
            "must be in [0, 100] px",
        )?;
    }
    for (what, value) in [("k1", spec.k1), ("k2", spec.k2)] {
        check(
            what,
            value,
            value.abs() <= MAX_DISTORTION,
            "must be in [-1, 1]",
        )?;
    }
    check(
        "grid_bottom_m",
        spec.grid_bottom_m,
        spec.grid_bottom_m >= 0.0,
        "must be >= 0",
    )?;
    check(
        "dropout",
        spec.dropout,
        (0.0..1.0).contains(&spec.dropout),
        "must be in [0, 1)",
    )?;
    check(
        "camera2_offset_frames",
        spec.camera2_offset_frames,
        spec.camera2_offset_frames.abs() <= MAX_CAMERA2_OFFSET_FRAMES,
        "must be in [-1, 1] frames",
    )?;
    Ok(())
}

/// The frames after the first that a camera of the scene has (the path's
/// duration at the rig's frame rate), checked against
/// [`MAX_SCENE_FRAMES`], with every frame number checked to fit.
pub(super) fn check_scene_frames(spec: &SceneSpec) -> Result<i64, SynthError> {
    let fps = spec.rig.frame_rate_hz;
    let duration_s = spec.path.duration_s();
    let frames_f = (duration_s * fps).floor();
    if !(0.0..=MAX_SCENE_FRAMES).contains(&frames_f) {
        return Err(SynthError::TooManyFrames {
            duration_s,
            fps,
            frames: frames_f,
        });
    }
    let frames = frames_f as i64;
    check_frame_numbers(spec, frames)?;
    Ok(frames)
}
