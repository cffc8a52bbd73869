//! Listing numbered frame files in a folder and decoding one to 8-bit grey.

use std::path::{Path, PathBuf};

use image::GrayImage;

use super::FramesError;

/// One numbered image file of a frame sequence.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct FrameFile {
    /// Frame number taken from the file name.
    pub frame: i64,
    /// Path of the image file.
    pub path: PathBuf,
}

/// True for `.png`, `.jpg`, `.jpeg` in any letter case.
pub(crate) fn is_image_file(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .map(|e| {
            let e = e.to_ascii_lowercase();
            e == "png" || e == "jpg" || e == "jpeg"
        })
        .unwrap_or(false)
}

/// Frame number of a file: the LAST run of ASCII digits in the file stem
/// (`frame_00123.png` → 123, `cam1-000045.png` → 45). `None` if the stem has
/// no digits or the number does not fit an `i64`.
pub(crate) fn frame_number(path: &Path) -> Option<i64> {
    let stem = path.file_stem()?.to_str()?;
    let bytes = stem.as_bytes();
    let end = bytes.iter().rposition(|b| b.is_ascii_digit())? + 1;
    let start = bytes[..end]
        .iter()
        .rposition(|b| !b.is_ascii_digit())
        .map_or(0, |i| i + 1);
    stem[start..end].parse().ok()
}

/// Lists the frames of a folder, sorted by frame number.
///
/// Only PNG and JPEG files (`.png`, `.jpg`, `.jpeg`, any letter case) are
/// considered; **all other files and sub-folders are ignored** (notes, CSV
/// logs, `.DS_Store`, ...). The frame number is the last run of digits in the
/// file stem: `frame_00123.png`, `00123.jpg` and `cam1-000123.png` are all
/// frame 123. The order of files on disk does not matter.
///
/// # Errors
/// * [`FramesError::DirMissing`] / [`FramesError::DirUnreadable`] — the folder
///   does not exist or cannot be read;
/// * [`FramesError::NoImages`] — no image files in the folder;
/// * [`FramesError::NoFrameNumber`] — an image file name without a number
///   (names the file);
/// * [`FramesError::DuplicateFrame`] — two files with the same frame number
///   (names both).
pub fn list_frames(dir: &Path) -> Result<Vec<FrameFile>, FramesError> {
    if !dir.exists() {
        return Err(FramesError::DirMissing {
            dir: dir.to_path_buf(),
        });
    }
    let unreadable = |source| FramesError::DirUnreadable {
        dir: dir.to_path_buf(),
        source,
    };
    let mut frames = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(unreadable)? {
        let path = entry.map_err(unreadable)?.path();
        if !is_image_file(&path) || !path.is_file() {
            continue;
        }
        match frame_number(&path) {
            Some(frame) => frames.push(FrameFile { frame, path }),
            None => return Err(FramesError::NoFrameNumber { path }),
        }
    }
    if frames.is_empty() {
        return Err(FramesError::NoImages {
            dir: dir.to_path_buf(),
        });
    }
    frames.sort_by(|a, b| a.frame.cmp(&b.frame).then_with(|| a.path.cmp(&b.path)));
    if let Some(w) = frames.windows(2).find(|w| w[0].frame == w[1].frame) {
        return Err(FramesError::DuplicateFrame {
            frame: w[0].frame,
            first: w[0].path.clone(),
            second: w[1].path.clone(),
        });
    }
    Ok(frames)
}

/// Opens and decodes an image file (PNG or JPEG, by content) to 8-bit gray.
/// Gray 8-bit files are returned without conversion.
///
/// # Errors
/// [`FramesError::Decode`] naming the file (missing, truncated, corrupt).
pub fn decode_frame(path: &Path) -> Result<GrayImage, FramesError> {
    let err = |message: String| FramesError::Decode {
        path: path.to_path_buf(),
        message,
    };
    let reader = image::ImageReader::open(path)
        .map_err(|e| err(e.to_string()))?
        .with_guessed_format()
        .map_err(|e| err(e.to_string()))?;
    let img = reader.decode().map_err(|e| err(e.to_string()))?;
    Ok(img.into_luma8())
}
