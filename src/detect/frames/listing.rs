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

/// What a file name says about its frame number.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum FrameName {
    /// The number.
    Number(i64),
    /// No digits in the stem.
    Missing,
    /// Digits whose value does not fit an `i64`.
    TooLarge(String),
}

/// Frame number of a file: the LAST run of ASCII digits in the file stem
/// (`frame_00123.png` → 123, `cam1-000045.png` → 45; leading zeros are
/// fine however many).
pub(crate) fn frame_number(path: &Path) -> FrameName {
    let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else {
        return FrameName::Missing;
    };
    let bytes = stem.as_bytes();
    let Some(end) = bytes
        .iter()
        .rposition(|b| b.is_ascii_digit())
        .map(|i| i + 1)
    else {
        return FrameName::Missing;
    };
    let start = bytes[..end]
        .iter()
        .rposition(|b| !b.is_ascii_digit())
        .map_or(0, |i| i + 1);
    let digits = &stem[start..end];
    match digits.parse() {
        Ok(n) => FrameName::Number(n),
        Err(_) => FrameName::TooLarge(digits.to_string()),
    }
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
/// * [`FramesError::FrameNumberTooLarge`] — a frame number beyond `i64`
///   (names the file and the number);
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
            FrameName::Number(frame) => frames.push(FrameFile { frame, path }),
            FrameName::Missing => return Err(FramesError::NoFrameNumber { path }),
            FrameName::TooLarge(digits) => {
                return Err(FramesError::FrameNumberTooLarge { path, digits })
            }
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
