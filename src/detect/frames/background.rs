//! Background model: a given image or a per-pixel median of sampled frames.

use std::path::Path;

use image::GrayImage;
use rayon::prelude::*;

use super::listing::decode_frame;
use super::{FrameFile, FramesError};

/// Default number of frames sampled for the median background.
pub const DEFAULT_BACKGROUND_SAMPLES: usize = 15;

/// Largest number of frames used for a median background.
const MAX_BACKGROUND_SAMPLES: usize = 63;

/// Indices of the frames a median background of up to `max_samples`
/// frames samples from a sequence of `len` frames: evenly spread, first
/// and last included (the middle one for a single sample); `max_samples`
/// is clamped to `1..=63`. Empty for `len == 0`.
pub fn sample_indices(len: usize, max_samples: usize) -> Vec<usize> {
    if len == 0 {
        return Vec::new();
    }
    let n = max_samples.clamp(1, MAX_BACKGROUND_SAMPLES).min(len);
    if n == 1 {
        vec![len / 2]
    } else {
        (0..n).map(|i| i * (len - 1) / (n - 1)).collect()
    }
}

/// Loads a background image from a file (e.g. the grid picture or an empty
/// frame), converted to 8-bit gray.
///
/// # Errors
/// [`FramesError::Decode`] naming the file.
pub fn load_background(path: &Path) -> Result<GrayImage, FramesError> {
    decode_frame(path)
}

/// Per-pixel median of up to `max_samples` frames sampled evenly over the
/// sequence (first and last included); `max_samples` is clamped to `1..=63`
/// and [`DEFAULT_BACKGROUND_SAMPLES`] (15) is a good choice.
///
/// Only the sampled frames are decoded (in parallel), never the whole
/// sequence; memory is `samples x width x height` bytes. The moving object
/// vanishes from the median as long as it covers any given pixel in fewer
/// than half of the sampled frames.
///
/// # Errors
/// [`FramesError::NoFrames`] for an empty list, [`FramesError::Decode`] when
/// no sampled frame can be read (unreadable ones are otherwise left out), [`FramesError::SizeMismatch`] when sampled frames
/// differ in size.
pub fn median_background(
    frames: &[FrameFile],
    max_samples: usize,
) -> Result<GrayImage, FramesError> {
    build_median_background(frames, max_samples).map(|m| m.image)
}

/// A median background and how many frames it is the median of.
#[derive(Debug, Clone)]
pub struct MedianBackground {
    /// The per-pixel median.
    pub image: GrayImage,
    /// The frames it is the median of: at most the sample count and the
    /// frame count, fewer when sampled frames could not be read.
    pub frames_used: usize,
}

/// [`median_background`], with the number of frames actually used (for a
/// message that states the real count).
///
/// # Errors
/// As [`median_background`].
pub fn build_median_background(
    frames: &[FrameFile],
    max_samples: usize,
) -> Result<MedianBackground, FramesError> {
    if frames.is_empty() {
        return Err(FramesError::NoFrames);
    }
    let picks: Vec<&FrameFile> = sample_indices(frames.len(), max_samples)
        .into_iter()
        .map(|i| &frames[i])
        .collect();
    // An unreadable sampled frame is left out of the median (the folder run
    // reports it, or fails on it with `strict`); only when none decodes is
    // that an error.
    let decoded: Vec<Result<GrayImage, FramesError>> =
        picks.par_iter().map(|f| decode_frame(&f.path)).collect();
    let mut first_error = None;
    let mut images = Vec::with_capacity(decoded.len());
    let mut kept: Vec<&FrameFile> = Vec::with_capacity(decoded.len());
    for (d, f) in decoded.into_iter().zip(&picks) {
        match d {
            Ok(img) => {
                images.push(img);
                kept.push(f);
            }
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    if images.is_empty() {
        return Err(first_error.unwrap_or(FramesError::NoFrames));
    }
    let picks = kept;
    let (w, h) = images[0].dimensions();
    for (img, f) in images.iter().zip(&picks) {
        if img.dimensions() != (w, h) {
            return Err(FramesError::SizeMismatch {
                path: f.path.clone(),
                width: img.width(),
                height: img.height(),
                expected_width: w,
                expected_height: h,
            });
        }
    }
    Ok(MedianBackground {
        image: median_of_images(&images)?,
        frames_used: images.len(),
    })
}

/// Per-pixel median of equally sized images (for an even count the lower of
/// the two middle values).
///
/// # Errors
/// [`FramesError::NoFrames`] for an empty slice, [`FramesError::SizeMismatch`]
/// when sizes differ.
pub fn median_of_images(images: &[GrayImage]) -> Result<GrayImage, FramesError> {
    let first = images.first().ok_or(FramesError::NoFrames)?;
    let (w, h) = first.dimensions();
    if let Some(bad) = images.iter().find(|i| i.dimensions() != (w, h)) {
        return Err(FramesError::SizeMismatch {
            path: Default::default(),
            width: bad.width(),
            height: bad.height(),
            expected_width: w,
            expected_height: h,
        });
    }
    let n = images.len();
    let mid = (n - 1) / 2;
    let mut out = GrayImage::new(w, h);
    let row_len = w as usize;
    out.as_mut()
        .par_chunks_mut(row_len.max(1))
        .enumerate()
        .for_each(|(y, row)| {
            let mut vals = vec![0u8; n];
            let off = y * row_len;
            for (x, px) in row.iter_mut().enumerate() {
                for (v, img) in vals.iter_mut().zip(images) {
                    *v = img.as_raw()[off + x];
                }
                *px = *vals.select_nth_unstable(mid).1;
            }
        });
    Ok(out)
}
