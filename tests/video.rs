//! Video input: frames decoded by ffmpeg are the frames expected, with
//! exact frame numbers, and `detect-object` on a near-lossless H.264 copy of
//! the bundled frames gives the folder's log.
//!
//! Needs `ffmpeg` (Debian package `ffmpeg`; `.ci/run` installs it). Without
//! it the tests that encode videos are skipped with a note, except under CI
//! (`CI` set), where they fail.

mod common;

use common::{have_ffmpeg, root, text};
use debristrack::detect::frames::{probe_video, GrayImage, VideoFrames};
use std::path::Path;
use std::process::Command;

/// Encode the image files `pattern` (printf form, first number `start`)
/// into `out` with the codec arguments `codec`.
fn encode(pattern: &Path, start: i64, codec: &[&str], out: &Path) {
    let o = Command::new("ffmpeg")
        .args(["-v", "error", "-y", "-framerate", "30", "-start_number"])
        .arg(start.to_string())
        .arg("-i")
        .arg(pattern)
        .args(codec)
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "ffmpeg: {}", text(&o.stderr));
}

/// H.264 settings that keep the log within 0.05 px (as the README says).
const H264_LOSSLESS: [&str; 6] = ["-c:v", "libx264", "-qp", "0", "-pix_fmt", "gray"];
/// MJPEG at its best quality.
const MJPEG_BEST: [&str; 6] = ["-c:v", "mjpeg", "-q:v", "1", "-pix_fmt", "yuvj420p"];

/// Bits of the frame index drawn as blocks across a coded frame.
const CODE_BITS: u32 = 8;
/// Width of one bit's block, px.
const BLOCK_PX: u32 = 16;

fn coded_frame(index: u32) -> GrayImage {
    GrayImage::from_fn(CODE_BITS * BLOCK_PX, BLOCK_PX * 2, |x, _| {
        let bit = (index >> (x / BLOCK_PX)) & 1;
        image::Luma([if bit == 1 { 230 } else { 25 }])
    })
}

fn read_code(img: &GrayImage) -> u32 {
    (0..CODE_BITS)
        .map(|b| {
            let px = img.get_pixel(b * BLOCK_PX + BLOCK_PX / 2, BLOCK_PX)[0];
            u32::from(px > 128) << b
        })
        .sum()
}

#[test]
fn decoded_frames_are_the_frames_expected() {
    if !have_ffmpeg() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (count, start) = (45u32, 7i64);
    for i in 0..count {
        let path = dir.path().join(format!("f_{:05}.png", i as i64 + start));
        coded_frame(i).save(path).unwrap();
    }
    let pattern = dir.path().join("f_%05d.png");
    for (name, codec) in [("c.mp4", H264_LOSSLESS), ("c.avi", MJPEG_BEST)] {
        let video = dir.path().join(name);
        encode(&pattern, start, &codec, &video);
        let info = probe_video(&video).unwrap();
        assert_eq!(info.frames, u64::from(count), "{name}");
        let frames: Vec<(i64, GrayImage)> = VideoFrames::open(&info, start)
            .unwrap()
            .collect::<Result<_, _>>()
            .unwrap();
        assert_eq!(frames.len(), count as usize, "{name}");
        for (i, (frame, img)) in frames.iter().enumerate() {
            assert_eq!(*frame, start + i as i64, "{name}");
            assert_eq!(read_code(img), i as u32, "{name}: frame {frame}");
        }
    }
}

/// `frame -> (u, v)` of a pixel log.
fn read_log(path: &Path) -> Vec<(i64, f64, f64)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].parse().unwrap(),
                f[1].parse().unwrap(),
                f[2].parse().unwrap(),
            )
        })
        .collect()
}

/// Largest |du|, |dv| between two logs with the same frames.
fn largest_gap(a: &[(i64, f64, f64)], b: &[(i64, f64, f64)]) -> f64 {
    assert_eq!(
        a.iter().map(|r| r.0).collect::<Vec<_>>(),
        b.iter().map(|r| r.0).collect::<Vec<_>>()
    );
    a.iter()
        .zip(b)
        .map(|(p, q)| (p.1 - q.1).abs().max((p.2 - q.2).abs()))
        .fold(0.0, f64::max)
}

fn detect(frames: &Path, first: Option<&str>, out: &Path) {
    let mut args = vec![
        "detect-object".to_string(),
        "--frames".into(),
        frames.display().to_string(),
        "--exclude".into(),
        "0,0,30,30".into(),
        "-o".into(),
        out.display().to_string(),
    ];
    if let Some(f) = first {
        args.extend(["--first-frame".into(), f.into()]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = common::run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
}

#[test]
fn h264_and_mjpeg_logs_match_the_frames() {
    if !have_ffmpeg() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let frames = root().join("samples/rendered/frames1");
    let pattern = frames.join("frame_%05d.png");
    let folder_log = dir.path().join("folder.csv");
    detect(&frames, None, &folder_log);
    let want = read_log(&folder_log);
    assert!(want.len() >= 10, "{want:?}");
    let h264 = dir.path().join("cam1.mp4");
    encode(&pattern, 12, &H264_LOSSLESS, &h264);
    let log = dir.path().join("h264.csv");
    detect(&h264, Some("12"), &log);
    let gap = largest_gap(&want, &read_log(&log));
    assert!(gap <= 0.05, "H.264: {gap} px");
    // MJPEG is lossy at any quality: the frames and numbers must be exact,
    // the centroids close.
    let avi = dir.path().join("cam1.avi");
    encode(&pattern, 12, &MJPEG_BEST, &avi);
    let log = dir.path().join("mjpeg.csv");
    detect(&avi, Some("12"), &log);
    let gap = largest_gap(&want, &read_log(&log));
    assert!(gap <= 0.1, "MJPEG: {gap} px");
}

#[test]
fn unreadable_video_and_missing_ffmpeg_are_clear() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("broken.mp4");
    std::fs::write(&bad, b"not a video at all").unwrap();
    let bad_text = bad.display().to_string();
    let roi = ["--roi", "8,8,12,12"];
    if have_ffmpeg() {
        let mut args = vec!["detect-sync", "--frames", &bad_text];
        args.extend(roi);
        let o = common::run(&args);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(
            e.contains("ffmpeg cannot read video") && e.contains("broken.mp4"),
            "{e}"
        );
    }
    // No ffmpeg on the PATH: exit 1, naming the Debian package.
    let empty = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_debristrack"))
        .env("PATH", empty.path())
        .args(["detect-sync", "--frames", &bad_text, roi[0], roi[1]])
        .output()
        .unwrap();
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("Debian package `ffmpeg`"), "{e}");
    // --first-frame is for videos only.
    let frames = root().join("samples/rendered/frames1");
    let f = frames.display().to_string();
    let o = common::run(&[
        "detect-sync",
        "--frames",
        &f,
        "--first-frame",
        "3",
        roi[0],
        roi[1],
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
}

/// H.264 at the default quality and lossy MJPEG.
const LOSSY: [(&str, [&str; 6]); 2] = [
    (
        "c.mp4",
        ["-c:v", "libx264", "-crf", "28", "-pix_fmt", "yuv420p"],
    ),
    (
        "c.avi",
        ["-c:v", "mjpeg", "-q:v", "10", "-pix_fmt", "yuvj420p"],
    ),
];

/// On compressed video of a disk render with known truth, the stated
/// sigma_px (image noise and the track's scatter) is within a factor of two
/// of the actual centroid error, where the image-noise term alone is
/// several times too small.
#[test]
fn data_driven_sigma_covers_compression() {
    use debristrack::detect::frames::{FrameSource, ObjectOptions, DEFAULT_BACKGROUND_SAMPLES};
    use debristrack::synth::render::disk::DiskSpec;
    if !have_ffmpeg() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let spec = DiskSpec::typical(12.0, 1.0, 1.0, 120);
    for f in 0..spec.frames {
        let path = dir.path().join(format!("f_{f:05}.png"));
        spec.render_frame(f, 77 + f as u64).save(path).unwrap();
    }
    let pattern = dir.path().join("f_%05d.png");
    for (name, codec) in LOSSY {
        let video = dir.path().join(name);
        encode(&pattern, 0, &codec, &video);
        let source = FrameSource::open(&video, 0).unwrap();
        let bg = source
            .median_background(DEFAULT_BACKGROUND_SAMPLES)
            .unwrap();
        let run = source
            .detect_objects(&bg.image, &ObjectOptions::default(), false, &|_| {})
            .unwrap();
        assert_eq!(run.hits.len(), spec.frames, "{name}");
        let n = run.hits.len() as f64;
        let rms = |f: &dyn Fn(&debristrack::detect::frames::ObjectPoint) -> f64| {
            (run.hits.iter().map(|h| f(h).powi(2)).sum::<f64>() / n).sqrt()
        };
        let err = rms(&|h| {
            let t = spec.truth(h.frame as usize);
            ((h.uv_px[0] - t[0]).powi(2) + (h.uv_px[1] - t[1]).powi(2)).sqrt()
        }) / std::f64::consts::SQRT_2;
        let sigma = rms(&|h| h.sigma_px);
        let noise = rms(&|h| h.noise_sigma_px);
        eprintln!("{name}: error {err:.4} px, sigma {sigma:.4} px, noise term {noise:.4} px");
        assert!(
            (0.5..=2.0).contains(&(err / sigma)),
            "{name}: error {err} px per axis, sigma {sigma} px"
        );
        assert!(err / noise > 3.0, "{name}: noise term {noise} px");
        assert!(run.track_sigma.is_some_and(|t| t.excess_px > 0.0), "{name}");
    }
}
