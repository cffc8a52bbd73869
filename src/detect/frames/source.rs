//! Where a camera's frames come from: a folder of numbered PNG/JPEG files
//! or a video file decoded by ffmpeg ([`super::video`]). [`FrameSource`]
//! gives both the same three jobs: the median background, the object in
//! every frame, and the sync light's brightness trace.
//!
//! Frame numbers: a folder's come from the file names (see
//! [`super::list_frames`]); a video's `i`-th decoded frame (0-based) is
//! frame `first_frame + i`.
//!
//! Memory: a video is streamed, [`VIDEO_FRAMES_PER_THREAD`] frames per
//! worker thread at a time; its median background keeps only the sampled
//! frames (as the folder's does). No thesis equation. Writing logs is the
//! caller's.

use std::path::{Path, PathBuf};

use image::GrayImage;
use rayon::prelude::*;

use super::background::{build_median_background, median_of_images, sample_indices};
use super::run::{check_roi, collect, detect_objects, judge_frame};
use super::sync::brightness_trace;
use super::video::{check_frame_numbers, is_video_file, probe_video, VideoFrames, VideoInfo};
use super::{list_frames, FrameFile, FramesError, MedianBackground, ObjectOptions, ObjectRun, Roi};

/// Decoded video frames held per worker thread while the object is found
/// in them (memory ≈ threads × this × frame size).
pub const VIDEO_FRAMES_PER_THREAD: usize = 4;

/// A camera's frames: a folder of images or a video.
#[derive(Debug, Clone)]
pub enum FrameSource {
    /// Numbered image files of a folder, sorted by frame.
    Folder {
        /// The folder.
        dir: PathBuf,
        /// Its frames.
        files: Vec<FrameFile>,
    },
    /// A video file.
    Video {
        /// Size and length.
        info: VideoInfo,
        /// Frame number of the first decoded frame.
        first_frame: i64,
    },
}

impl FrameSource {
    /// Opens `path`: a folder is listed, a file with a video extension
    /// (`.mp4`, `.avi`, ...; see [`super::VIDEO_EXTENSIONS`]) is probed with
    /// ffprobe; its frames are numbered from `first_frame`.
    ///
    /// # Errors
    /// As [`list_frames`], or [`FramesError::Video`] (ffmpeg missing, file
    /// unreadable), [`FramesError::VideoMissing`] for a video name that does
    /// not exist; [`FramesError::NotFrames`] for another kind of file.
    pub fn open(path: &Path, first_frame: i64) -> Result<FrameSource, FramesError> {
        if is_video_file(path) && !path.exists() {
            return Err(FramesError::VideoMissing {
                path: path.to_path_buf(),
            });
        }
        if path.is_file() {
            if !is_video_file(path) {
                return Err(FramesError::NotFrames {
                    path: path.to_path_buf(),
                });
            }
            let info = probe_video(path)?;
            check_frame_numbers(&info, first_frame)?;
            return Ok(FrameSource::Video { info, first_frame });
        }
        Ok(FrameSource::Folder {
            dir: path.to_path_buf(),
            files: list_frames(path)?,
        })
    }

    /// The folder or the video file.
    pub fn path(&self) -> &Path {
        match self {
            FrameSource::Folder { dir, .. } => dir,
            FrameSource::Video { info, .. } => &info.path,
        }
    }

    /// The image files of a folder (empty for a video).
    pub fn files(&self) -> &[FrameFile] {
        match self {
            FrameSource::Folder { files, .. } => files,
            FrameSource::Video { .. } => &[],
        }
    }

    /// True for a video.
    pub fn is_video(&self) -> bool {
        matches!(self, FrameSource::Video { .. })
    }

    /// Number of frames (a video's packet count).
    pub fn len(&self) -> usize {
        match self {
            FrameSource::Folder { files, .. } => files.len(),
            FrameSource::Video { info, .. } => usize::try_from(info.frames).unwrap_or(usize::MAX),
        }
    }

    /// True when there are no frames.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn stream(&self) -> Result<Option<(VideoFrames, &Path)>, FramesError> {
        match self {
            FrameSource::Folder { .. } => Ok(None),
            FrameSource::Video { info, first_frame } => {
                Ok(Some((VideoFrames::open(info, *first_frame)?, &info.path)))
            }
        }
    }

    /// The per-pixel median of up to `max_samples` frames spread over the
    /// sequence (see [`super::median_background`]; the same frames are
    /// sampled from a video as from a folder of the same length).
    ///
    /// # Errors
    /// As [`super::median_background`], and the video's faults.
    pub fn median_background(&self, max_samples: usize) -> Result<MedianBackground, FramesError> {
        let Some((stream, _)) = self.stream()? else {
            return build_median_background(self.files(), max_samples);
        };
        let picks = sample_indices(self.len(), max_samples);
        let mut images = Vec::with_capacity(picks.len());
        let mut next = picks.iter().peekable();
        for (i, item) in stream.enumerate() {
            let (_, img) = item?;
            if next.peek() == Some(&&i) {
                images.push(img);
                while next.peek() == Some(&&i) {
                    next.next();
                }
            }
        }
        Ok(MedianBackground {
            image: median_of_images(&images)?,
            frames_used: images.len(),
        })
    }

    /// The object in every frame (see [`super::detect_objects`]; `strict`
    /// matters only for a folder: a video that cannot be decoded fails).
    ///
    /// # Errors
    /// As [`super::detect_objects`], and the video's faults.
    pub fn detect_objects(
        &self,
        background: &GrayImage,
        opts: &ObjectOptions,
        strict: bool,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<ObjectRun, FramesError> {
        let Some((mut stream, path)) = self.stream()? else {
            return detect_objects(self.files(), background, opts, strict, progress);
        };
        check_roi(background, opts)?;
        let chunk = rayon::current_num_threads().max(1) * VIDEO_FRAMES_PER_THREAD;
        let mut outcomes = Vec::with_capacity(self.len());
        loop {
            let batch: Vec<(i64, GrayImage)> =
                stream.by_ref().take(chunk).collect::<Result<_, _>>()?;
            if batch.is_empty() {
                break;
            }
            let judged = batch
                .par_iter()
                .map(|(frame, img)| judge_frame(*frame, img, background, opts, path))
                .collect::<Result<Vec<_>, _>>()?;
            outcomes.extend(judged);
            progress(outcomes.len());
        }
        Ok(collect(outcomes))
    }

    /// Mean gray level inside `roi` for every frame, in frame order (see
    /// [`super::brightness_trace`]).
    ///
    /// # Errors
    /// As [`super::brightness_trace`], and the video's faults.
    pub fn brightness_trace(&self, roi: Roi) -> Result<Vec<(i64, f64)>, FramesError> {
        let Some((stream, path)) = self.stream()? else {
            return brightness_trace(self.files(), roi);
        };
        let mut trace = Vec::with_capacity(self.len());
        for item in stream {
            let (frame, img) = item?;
            trace.push((frame, super::sync::mean_in_frame_roi(&img, roi, path)?));
        }
        Ok(trace)
    }

    /// Calls `each` with every frame whose number is in `wanted` (sorted),
    /// decoded, in frame order (for check pictures).
    ///
    /// # Errors
    /// A frame that cannot be decoded, and the video's faults; `each`'s own.
    pub fn for_frames<E: From<FramesError>>(
        &self,
        wanted: &[i64],
        mut each: impl FnMut(i64, &GrayImage) -> Result<(), E>,
    ) -> Result<(), E> {
        match self.stream()? {
            None => {
                for f in self.files().iter().filter(|f| wanted.contains(&f.frame)) {
                    each(f.frame, &super::decode_frame(&f.path)?)?;
                }
            }
            Some((stream, _)) => {
                for item in stream {
                    let (frame, img) = item.map_err(FramesError::from)?;
                    if wanted.binary_search(&frame).is_ok() {
                        each(frame, &img)?;
                    }
                }
            }
        }
        Ok(())
    }
}
