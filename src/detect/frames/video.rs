//! Video files as frame sequences, decoded by the `ffmpeg` program (Debian
//! package `ffmpeg`): [`probe_video`] asks `ffprobe` for the size and the
//! number of video packets, and [`VideoFrames`] streams raw 8-bit gray frames
//! through a pipe (`ffmpeg -f rawvideo -pix_fmt gray -fps_mode passthrough`),
//! one frame of memory at a time; no frame is written to disk.
//!
//! Frame numbers: the `i`-th decoded frame (0-based) is frame
//! `first_frame + i`. `-fps_mode passthrough` keeps ffmpeg from dropping or
//! duplicating frames to reach a constant rate, and the decoded count is
//! checked against the packet count at the end of the stream
//! ([`VideoError::FrameCount`]), so a frame number is never off by a
//! dropped or repeated frame.
//!
//! No thesis equation. What is done with the frames is the caller's.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdout, Command, Stdio};
use std::thread::JoinHandle;

use image::GrayImage;

/// The Debian package that holds `ffmpeg` and `ffprobe`.
pub const FFMPEG_PACKAGE: &str = "ffmpeg";

/// Most bytes of ffmpeg's error output a message quotes.
const MAX_FFMPEG_MESSAGE: usize = 2000;

/// Largest frame side accepted from a probe, px (a guard against a corrupt
/// header asking for an absurd buffer).
const MAX_VIDEO_SIDE_PX: u32 = 16_384;

/// File extensions read as videos (any letter case).
pub const VIDEO_EXTENSIONS: [&str; 6] = ["mp4", "avi", "mov", "mkv", "m4v", "webm"];

/// Faults of reading a video through ffmpeg; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum VideoError {
    /// `ffmpeg` / `ffprobe` is not on the PATH.
    #[error("cannot run `{program}` to read video {}: install the Debian package `{FFMPEG_PACKAGE}` (apt-get install ffmpeg)", path.display())]
    FfmpegMissing {
        /// The program.
        program: String,
        /// The video.
        path: PathBuf,
    },
    /// The program could not be started for another reason.
    #[error("cannot start `{program}` for video {}", path.display())]
    Spawn {
        /// The program.
        program: String,
        /// The video.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// ffmpeg or ffprobe cannot open or decode the file.
    #[error("ffmpeg cannot read video {}: {message}", path.display())]
    Unreadable {
        /// The video.
        path: PathBuf,
        /// ffmpeg's own message (or what was missing from its answer).
        message: String,
    },
    /// The decoder ended in the middle of a frame.
    #[error("video {}: frame {index} (0-based) is truncated: {got} of {expected} bytes", path.display())]
    Truncated {
        /// The video.
        path: PathBuf,
        /// Decode index.
        index: u64,
        /// Bytes received.
        got: usize,
        /// Bytes of a frame.
        expected: usize,
    },
    /// The decoded frame count differs from the file's packet count.
    #[error("video {}: ffmpeg decoded {decoded} frames but the file holds {packets} video packets; frame numbers would not be exact", path.display())]
    FrameCount {
        /// The video.
        path: PathBuf,
        /// Frames decoded.
        decoded: u64,
        /// Packets counted by ffprobe.
        packets: u64,
    },
    /// Frame numbers from `first_frame` that pass the largest frame number.
    #[error("video {}: its {frames} frames numbered from {first_frame} (--first-frame or first_frame) pass the largest frame number {}", path.display(), i64::MAX)]
    FrameNumber {
        /// The video.
        path: PathBuf,
        /// The first frame's number.
        first_frame: i64,
        /// Frames in the video.
        frames: u64,
    },
}

/// The number of decode index `index` of a video whose frames are
/// numbered from `first_frame`; `None` past `i64::MAX`.
pub fn frame_number(first_frame: i64, index: u64) -> Option<i64> {
    first_frame.checked_add(i64::try_from(index).ok()?)
}

/// Check that every frame of `info`, numbered from `first_frame`, has a
/// number (the last is `first_frame + frames - 1`).
pub fn check_frame_numbers(info: &VideoInfo, first_frame: i64) -> Result<(), VideoError> {
    match frame_number(first_frame, info.frames.saturating_sub(1)) {
        Some(_) => Ok(()),
        None => Err(VideoError::FrameNumber {
            path: info.path.clone(),
            first_frame,
            frames: info.frames,
        }),
    }
}

/// Size and length of a video, from `ffprobe`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VideoInfo {
    /// The file.
    pub path: PathBuf,
    /// Frame width, px.
    pub width: u32,
    /// Frame height, px.
    pub height: u32,
    /// Video packets (one per frame for the intra and H.264 files cameras
    /// write).
    pub frames: u64,
}

/// True when `path`'s extension is one of [`VIDEO_EXTENSIONS`].
pub fn is_video_file(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| VIDEO_EXTENSIONS.contains(&e.to_ascii_lowercase().as_str()))
}

fn spawn(program: &str, args: &[&std::ffi::OsStr], path: &Path) -> Result<Child, VideoError> {
    Command::new(program)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|source| {
            if source.kind() == std::io::ErrorKind::NotFound {
                VideoError::FfmpegMissing {
                    program: program.to_string(),
                    path: path.to_path_buf(),
                }
            } else {
                VideoError::Spawn {
                    program: program.to_string(),
                    path: path.to_path_buf(),
                    source,
                }
            }
        })
}

/// ffmpeg's error text, trimmed and bounded.
fn trimmed(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(bytes);
    let text = text.trim();
    match text.char_indices().nth(MAX_FFMPEG_MESSAGE) {
        Some((i, _)) => format!("{}...", &text[..i]),
        None => text.to_string(),
    }
}

/// Probes `path` with `ffprobe`: width, height and packet count of its
/// first video stream.
///
/// # Errors
/// [`VideoError::FfmpegMissing`] (names the Debian package),
/// [`VideoError::Unreadable`] with ffprobe's message.
pub fn probe_video(path: &Path) -> Result<VideoInfo, VideoError> {
    let args: [&std::ffi::OsStr; 10] = [
        "-v".as_ref(),
        "error".as_ref(),
        "-select_streams".as_ref(),
        "v:0".as_ref(),
        "-count_packets".as_ref(),
        "-show_entries".as_ref(),
        "stream=width,height,nb_read_packets".as_ref(),
        "-of".as_ref(),
        "default=noprint_wrappers=1".as_ref(),
        path.as_os_str(),
    ];
    let out = spawn("ffprobe", &args, path)?
        .wait_with_output()
        .map_err(|source| VideoError::Spawn {
            program: "ffprobe".into(),
            path: path.to_path_buf(),
            source,
        })?;
    let unreadable = |message: String| VideoError::Unreadable {
        path: path.to_path_buf(),
        message,
    };
    if !out.status.success() {
        return Err(unreadable(trimmed(&out.stderr)));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let field = |key: &str| -> Option<u64> {
        text.lines()
            .find_map(|l| l.trim().strip_prefix(key)?.strip_prefix('='))
            .and_then(|v| v.trim().parse().ok())
    };
    let (Some(w), Some(h), Some(frames)) =
        (field("width"), field("height"), field("nb_read_packets"))
    else {
        return Err(unreadable(format!(
            "no video stream with a size and packet count (ffprobe said {:?})",
            trimmed(text.as_bytes())
        )));
    };
    let side = |v: u64| {
        u32::try_from(v)
            .ok()
            .filter(|&s| s > 0 && s <= MAX_VIDEO_SIDE_PX)
    };
    let (Some(width), Some(height)) = (side(w), side(h)) else {
        return Err(unreadable(format!(
            "frame size {w}x{h} is outside 1..={MAX_VIDEO_SIDE_PX} px"
        )));
    };
    Ok(VideoInfo {
        path: path.to_path_buf(),
        width,
        height,
        frames,
    })
}

/// A running ffmpeg decoder yielding `(frame, image)` in decode order; the
/// child is killed and reaped when the stream is dropped.
pub struct VideoFrames {
    info: VideoInfo,
    first_frame: i64,
    child: Child,
    stdout: ChildStdout,
    stderr: Option<JoinHandle<Vec<u8>>>,
    index: u64,
    done: bool,
}

impl VideoFrames {
    /// Starts decoding `info.path`; frame numbers start at `first_frame`.
    ///
    /// # Errors
    /// [`VideoError::FfmpegMissing`] / [`VideoError::Spawn`].
    pub fn open(info: &VideoInfo, first_frame: i64) -> Result<VideoFrames, VideoError> {
        let path = info.path.as_path();
        let args: [&std::ffi::OsStr; 16] = [
            "-v".as_ref(),
            "error".as_ref(),
            "-nostdin".as_ref(),
            "-i".as_ref(),
            path.as_os_str(),
            "-map".as_ref(),
            "0:v:0".as_ref(),
            "-fps_mode".as_ref(),
            "passthrough".as_ref(),
            "-f".as_ref(),
            "rawvideo".as_ref(),
            "-pix_fmt".as_ref(),
            "gray".as_ref(),
            "-an".as_ref(),
            "-sn".as_ref(),
            "-".as_ref(),
        ];
        let mut child = spawn("ffmpeg", &args, path)?;
        let (Some(stdout), Some(mut err)) = (child.stdout.take(), child.stderr.take()) else {
            let _ = child.kill();
            let _ = child.wait();
            return Err(VideoError::Unreadable {
                path: path.to_path_buf(),
                message: "ffmpeg's pipes could not be opened".into(),
            });
        };
        // Read ffmpeg's messages on their own thread so that a chatty decoder
        // never blocks on a full pipe.
        let stderr = std::thread::spawn(move || {
            let mut buf = Vec::new();
            let _ = err.read_to_end(&mut buf);
            buf
        });
        Ok(VideoFrames {
            info: info.clone(),
            first_frame,
            child,
            stdout,
            stderr: Some(stderr),
            index: 0,
            done: false,
        })
    }

    /// The frame number of decode index `i`.
    fn number(&self, i: u64) -> Result<i64, VideoError> {
        frame_number(self.first_frame, i).ok_or_else(|| VideoError::FrameNumber {
            path: self.info.path.clone(),
            first_frame: self.first_frame,
            frames: i.saturating_add(1),
        })
    }

    /// Waits for ffmpeg at the end of its output and checks its verdict and
    /// the frame count.
    fn finish(&mut self) -> Result<(), VideoError> {
        let status = self.child.wait().map_err(|source| VideoError::Spawn {
            program: "ffmpeg".into(),
            path: self.info.path.clone(),
            source,
        })?;
        let message = self
            .stderr
            .take()
            .and_then(|h| h.join().ok())
            .unwrap_or_default();
        if !status.success() {
            return Err(VideoError::Unreadable {
                path: self.info.path.clone(),
                message: trimmed(&message),
            });
        }
        if self.index != self.info.frames {
            return Err(VideoError::FrameCount {
                path: self.info.path.clone(),
                decoded: self.index,
                packets: self.info.frames,
            });
        }
        Ok(())
    }

    fn read_frame(&mut self) -> Result<Option<GrayImage>, VideoError> {
        let expected = self.info.width as usize * self.info.height as usize;
        let mut buf = vec![0u8; expected];
        let mut got = 0;
        while got < expected {
            match self.stdout.read(&mut buf[got..]) {
                Ok(0) => break,
                Ok(n) => got += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => {
                    return Err(VideoError::Unreadable {
                        path: self.info.path.clone(),
                        message: e.to_string(),
                    })
                }
            }
        }
        if got == 0 {
            self.finish()?;
            return Ok(None);
        }
        if got < expected {
            let _ = self.finish();
            return Err(VideoError::Truncated {
                path: self.info.path.clone(),
                index: self.index,
                got,
                expected,
            });
        }
        Ok(GrayImage::from_raw(self.info.width, self.info.height, buf))
    }
}

impl Iterator for VideoFrames {
    type Item = Result<(i64, GrayImage), VideoError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        match self.read_frame() {
            Ok(Some(img)) => {
                let frame = self.number(self.index);
                self.index += 1;
                if frame.is_err() {
                    self.done = true;
                }
                Some(frame.map(|f| (f, img)))
            }
            Ok(None) => {
                self.done = true;
                None
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

impl Drop for VideoFrames {
    fn drop(&mut self) {
        if matches!(self.child.try_wait(), Ok(None)) {
            let _ = self.child.kill();
        }
        let _ = self.child.wait();
        if let Some(h) = self.stderr.take() {
            let _ = h.join();
        }
    }
}
