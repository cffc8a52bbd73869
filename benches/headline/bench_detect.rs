//! Decode vs decode+detect timing (`debristrack bench detect`): the
//! measurement loop, here in the command because it measures and proves
//! nothing the library needs.

use std::time::Instant;

use image::GrayImage;

use debristrack::detect::frames::{
    decode_frame, detect_object, FrameFile, FramesError, ObjectOptions,
};

/// Timing of [`bench_detect`] (single thread, so numbers are per core).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenchResult {
    /// Frames timed.
    pub frames: usize,
    /// Frames per second for decoding alone.
    pub decode_fps: f64,
    /// Frames per second for decoding followed by detection.
    pub decode_detect_fps: f64,
    /// Frames per second for detection alone (on the decoded frames).
    pub detect_fps: f64,
    /// `(decode + detect time) / decode time`; the target is ≤ 1.3.
    pub ratio: f64,
}

/// Times decoding and [`detect_object`] over `frames` on the calling thread:
/// a warm-up pass decodes every frame once (file cache), then a timed pass
/// decodes each frame and runs the detection on it, timing the two steps
/// separately, so `ratio` is `(decode + detect) / decode` from the same
/// pass. Detection outcomes (hit / missing / ...) are ignored; only time
/// counts.
///
/// # Errors
/// [`FramesError::NoFrames`] for an empty list, [`FramesError::Decode`] for
/// an unreadable frame.
pub fn bench_detect(
    frames: &[FrameFile],
    background: &GrayImage,
    opts: &ObjectOptions,
) -> Result<BenchResult, FramesError> {
    if frames.is_empty() {
        return Err(FramesError::NoFrames);
    }
    for f in frames {
        std::hint::black_box(decode_frame(&f.path)?);
    }
    let (mut decode, mut detect) = (0.0f64, 0.0f64);
    for f in frames {
        let t0 = Instant::now();
        let img = decode_frame(&f.path)?;
        let t1 = Instant::now();
        let _ = std::hint::black_box(detect_object(&img, background, opts));
        let t2 = Instant::now();
        decode += (t1 - t0).as_secs_f64();
        detect += (t2 - t1).as_secs_f64();
    }
    let n = frames.len() as f64;
    let (decode, detect) = (decode.max(1e-9), detect.max(1e-9));
    Ok(BenchResult {
        frames: frames.len(),
        decode_fps: n / decode,
        decode_detect_fps: n / (decode + detect),
        detect_fps: n / detect,
        ratio: (decode + detect) / decode,
    })
}
