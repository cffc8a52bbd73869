//! Frame-sequence processing for the stereo cameras: listing numbered image
//! files or decoding a video ([`FrameSource`]), building a background model, detecting the (single) moving debris
//! object in each frame with a sub-pixel centroid, and locating the frame in
//! which the synchronisation light switches off.
//!
//! Pixel coordinates used throughout: `u` is the column, `v` the row, and the
//! centre of the top-left pixel is at `(0.0, 0.0)` (pixel `(i, j)` covers
//! `[i - 0.5, i + 0.5] x [j - 0.5, j + 0.5]`).
//!
//! Typical use (the caller writes the `frame,u_px,v_px,sigma_px` CSV and
//! draws the progress bar):
//!
//! ```text
//! let frames = list_frames(dir)?;                       // sorted by frame
//! let bg = load_background(grid_png)?;                  // or:
//! let bg = median_background(&frames, DEFAULT_BACKGROUND_SAMPLES)?;
//! let run = detect_objects(&frames, &bg, &ObjectOptions::default(),
//!                          false, &|done| bar.set_position(done as u64))?;
//! for p in &run.hits { /* CSV row p.frame, p.uv_px, p.sigma_px */ }
//! let trace = brightness_trace(&frames, Roi::new(x, y, w, h))?;
//! let sync = find_switch_off(&trace)?;                  // sync.frame
//! ```
//!
//! The module depends on `image`, `imageproc` (morphology, overlay drawing),
//! `rayon`, `thiserror` and [`crate::stats`].

use std::fmt;
use std::path::PathBuf;

mod background;
mod centroid;
mod listing;
mod object;
mod overlay;
mod run;
mod runs;
mod source;
mod sync;
mod sync_fraction;
mod trace_csv;
mod track_sigma;
mod video;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_io;

pub use background::{
    build_median_background, load_background, median_background, median_of_images, sample_indices,
    MedianBackground, DEFAULT_BACKGROUND_SAMPLES,
};
pub use image::GrayImage;
pub use listing::{decode_frame, list_frames, FrameFile};
pub use object::{
    detect_object, NoObject, ObjectHit, ObjectOptions, Polarity, Threshold, QUANTISATION_SIGMA_GRAY,
};
pub use overlay::{draw_hit_overlay, write_hit_overlays, OverlayWriteError, HIT_CROSS_HALF_PX};
pub use run::{
    detect_objects, detect_objects_sequential, ObjectPoint, ObjectRun, PIXEL_CENTRE_OFFSET,
};
pub use source::{FrameSource, VIDEO_FRAMES_PER_THREAD};
pub use sync::{
    brightness_trace, find_switch_off, find_switch_off_with, mean_in_roi, SyncResult,
    DEFAULT_SWITCH_HOLD,
};
pub use sync_fraction::{fractional_switch_off, FractionalSync};
pub use trace_csv::{plan_frames, write_brightness_trace, TraceWriteError};
pub use track_sigma::{apply_track_scatter, TrackSigma, MIN_SCATTER_FRAMES};
pub use video::{
    is_video_file, probe_video, VideoError, VideoFrames, VideoInfo, FFMPEG_PACKAGE,
    VIDEO_EXTENSIONS,
};

/// A rectangular region of interest in pixels: columns `x..x + w`, rows
/// `y..y + h`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Roi {
    /// Left column (inclusive).
    pub x: u32,
    /// Top row (inclusive).
    pub y: u32,
    /// Width in pixels (> 0).
    pub w: u32,
    /// Height in pixels (> 0).
    pub h: u32,
}

impl Roi {
    /// Creates a ROI from `x, y, w, h`.
    pub fn new(x: u32, y: u32, w: u32, h: u32) -> Self {
        Roi { x, y, w, h }
    }

    /// The whole image `width x height`.
    pub fn full(width: u32, height: u32) -> Self {
        Roi::new(0, 0, width, height)
    }

    /// True when the ROI is non-empty and lies entirely inside a
    /// `width x height` image.
    pub fn fits(&self, width: u32, height: u32) -> bool {
        self.w > 0
            && self.h > 0
            && u64::from(self.x) + u64::from(self.w) <= u64::from(width)
            && u64::from(self.y) + u64::from(self.h) <= u64::from(height)
    }

    /// Number of pixels in the ROI.
    pub fn area(&self) -> usize {
        self.w as usize * self.h as usize
    }
}

impl fmt::Display for Roi {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "x={},y={},w={},h={}", self.x, self.y, self.w, self.h)
    }
}

/// Errors of the frame-processing module; each names the file, frame or ROI
/// at fault.
#[derive(Debug, thiserror::Error)]
pub enum FramesError {
    /// The frame folder does not exist.
    #[error("frame folder {} does not exist", dir.display())]
    DirMissing {
        /// The folder.
        dir: PathBuf,
    },
    /// The frame folder (or an entry in it) cannot be read.
    #[error("cannot read frame folder {}", dir.display())]
    DirUnreadable {
        /// The folder.
        dir: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The folder holds no PNG/JPEG files.
    #[error("frame folder {} contains no image files (.png, .jpg, .jpeg)", dir.display())]
    NoImages {
        /// The folder.
        dir: PathBuf,
    },
    /// An image file name carries no frame number.
    #[error("image file {} has no frame number in its name (expected e.g. frame_00123.png)", path.display())]
    NoFrameNumber {
        /// The file.
        path: PathBuf,
    },
    /// An image file name's frame number does not fit a 64-bit integer.
    #[error("image file {}: frame number {} is too large (at most {} = i64::MAX)", path.display(), shown_digits(digits), i64::MAX)]
    FrameNumberTooLarge {
        /// The file.
        path: PathBuf,
        /// The digits of the number.
        digits: String,
    },
    /// Two image files carry the same frame number.
    #[error("frame {frame} appears twice: {} and {}", first.display(), second.display())]
    DuplicateFrame {
        /// The frame number.
        frame: i64,
        /// One file.
        first: PathBuf,
        /// The other file.
        second: PathBuf,
    },
    /// An image cannot be opened or decoded (missing, truncated, corrupt).
    #[error("cannot decode image {}: {message}", path.display())]
    Decode {
        /// The file.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// An image has a different size from the background / other frames.
    #[error("image {} is {width}x{height} but {expected_width}x{expected_height} was expected", path.display())]
    SizeMismatch {
        /// The file (empty when not from a file).
        path: PathBuf,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// Expected width.
        expected_width: u32,
        /// Expected height.
        expected_height: u32,
    },
    /// A ROI does not fit inside the image.
    #[error(
        "ROI {roi} lies outside the {width}x{height} image{}",
        path_suffix(path)
    )]
    RoiOutside {
        /// The ROI.
        roi: Roi,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
        /// The image file, when known.
        path: Option<PathBuf>,
    },
    /// A video cannot be read (ffmpeg missing, file unreadable, frames lost).
    #[error(transparent)]
    Video(#[from] VideoError),
    /// A video file that does not exist.
    #[error("video file {} does not exist", path.display())]
    VideoMissing {
        /// The file.
        path: PathBuf,
    },
    /// A file given as frames is neither a folder nor a video.
    #[error("{} is neither a folder of frames nor a video ({})", path.display(), VIDEO_EXTENSIONS.map(|e| format!(".{e}")).join(", "))]
    NotFrames {
        /// The file.
        path: PathBuf,
    },
    /// No frames were given.
    #[error("no frames given")]
    NoFrames,
    /// The brightness trace holds no switch-off of the sync light.
    #[error("no sync-light switch-off found: {reason}")]
    NoSwitchOff {
        /// Why.
        reason: String,
    },
}

impl crate::error::InputFault for FramesError {
    /// Every frame fault is the input's, except ffmpeg missing or failing to
    /// start (the machine's).
    fn is_input_fault(&self) -> bool {
        use crate::detect::frames::{FramesError, VideoError};
        !matches!(
            self,
            FramesError::Video(VideoError::FfmpegMissing { .. } | VideoError::Spawn { .. })
        )
    }
}

/// Most digits of a frame number a message quotes in full.
const MAX_SHOWN_DIGITS: usize = 24;

/// `digits` as a message quotes them: in full up to [`MAX_SHOWN_DIGITS`],
/// else the first ones and the count.
fn shown_digits(digits: &str) -> String {
    if digits.len() <= MAX_SHOWN_DIGITS {
        digits.to_string()
    } else {
        format!(
            "{}... ({} digits)",
            &digits[..MAX_SHOWN_DIGITS],
            digits.len()
        )
    }
}

fn path_suffix(path: &Option<PathBuf>) -> String {
    match path {
        Some(p) => format!(" {}", p.display()),
        None => String::new(),
    }
}
