//! `debristrack bench video`: a folder of frames encoded to video by
//! `ffmpeg` (H.264 lossless and MJPEG at its best quality), and the object
//! log of each video set against the folder's: the frame numbers must be
//! identical, and the largest centroid difference is printed (issue
//! acceptance: within 0.05 px for H.264).

use super::exit::{Context, Result};
use debristrack::detect::forms::parse_region;
use debristrack::detect::frames::{
    FrameSource, ObjectOptions, ObjectRun, Roi, DEFAULT_BACKGROUND_SAMPLES, FFMPEG_PACKAGE,
};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Options of `bench video`.
#[derive(Debug, clap::Args)]
pub struct VideoBenchArgs {
    /// Folder of frames to encode.
    #[arg(long, value_name = "DIR", default_value = "samples/rendered/frames1")]
    pub frames: PathBuf,
    /// Leave X,Y,W,H out of the search (default: the sample's sync light
    /// with its margin).
    #[arg(long, value_name = "X,Y,W,H", value_parser = parse_region, default_value = "4,4,20,20")]
    pub exclude: Roi,
}

/// The encodings measured: name, file extension, ffmpeg codec arguments.
const ENCODINGS: [(&str, &str, &[&str]); 2] = [
    (
        "H.264 lossless",
        "mp4",
        &["-c:v", "libx264", "-qp", "0", "-pix_fmt", "gray"],
    ),
    (
        "MJPEG best",
        "avi",
        &["-c:v", "mjpeg", "-q:v", "1", "-pix_fmt", "yuvj420p"],
    ),
];

/// The object log of `source`.
fn detect(source: &FrameSource, exclude: Roi) -> Result<ObjectRun> {
    let bg = source.median_background(DEFAULT_BACKGROUND_SAMPLES)?;
    let mut opts = ObjectOptions::default();
    opts.exclude.push(exclude);
    Ok(source.detect_objects(&bg.image, &opts, false, &|_| {})?)
}

/// Encode the frames of `source` (decoded here, piped as raw gray) into
/// `out` with `codec`.
fn encode(source: &FrameSource, codec: &[&str], out: &Path) -> Result<()> {
    let first = source
        .files()
        .first()
        .ok_or_else(|| super::exit::Failure::system("no frames to encode"))?;
    let img = debristrack::detect::frames::decode_frame(&first.path)?;
    let size = format!("{}x{}", img.width(), img.height());
    let mut child = Command::new("ffmpeg")
        .args(["-v", "error", "-y", "-f", "rawvideo", "-pix_fmt", "gray"])
        .args(["-s", &size, "-r", "30", "-i", "-"])
        .args(codec)
        .arg(out)
        .stdin(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot run ffmpeg (Debian package `{FFMPEG_PACKAGE}`)"))?;
    let mut stdin = child
        .stdin
        .take()
        .ok_or_else(|| super::exit::Failure::system("ffmpeg's input"))?;
    let fed = source.for_frames(
        &source.files().iter().map(|f| f.frame).collect::<Vec<_>>(),
        |_, img| -> Result<()> { Ok(stdin.write_all(img.as_raw())?) },
    );
    drop(stdin);
    let o = child.wait_with_output()?;
    fed?;
    if !o.status.success() {
        return Err(super::exit::Failure::system(format!(
            "ffmpeg: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        )));
    }
    Ok(())
}

/// Largest |du|, |dv| between two runs, or None when their frames differ.
fn largest_gap(a: &ObjectRun, b: &ObjectRun) -> Option<f64> {
    let frames = |r: &ObjectRun| r.hits.iter().map(|h| h.frame).collect::<Vec<_>>();
    (frames(a) == frames(b)).then(|| {
        a.hits
            .iter()
            .zip(&b.hits)
            .map(|(p, q)| {
                let ([pu, pv], [qu, qv]) = (p.uv_px, q.uv_px);
                (pu - qu).abs().max((pv - qv).abs())
            })
            .fold(0.0, f64::max)
    })
}

/// Run `bench video`.
pub fn run(a: &VideoBenchArgs) -> Result<()> {
    let folder = FrameSource::open(&a.frames, 0)?;
    let first = folder.files().first().map_or(0, |f| f.frame);
    let want = detect(&folder, a.exclude)?;
    outln!(
        "bench video {}: {} frames, {} with the object (frames numbered from {first})",
        a.frames.display(),
        folder.len(),
        want.hits.len()
    )?;
    let tmp = tempfile::tempdir()?;
    for (name, ext, codec) in ENCODINGS {
        let path = tmp.path().join(format!("video.{ext}"));
        encode(&folder, codec, &path)?;
        let video = FrameSource::open(&path, first)?;
        let got = detect(&video, a.exclude)?;
        let line = match largest_gap(&want, &got) {
            Some(gap) => {
                format!("identical frame numbers, largest centroid difference {gap:.4} px")
            }
            None => "FRAME NUMBERS DIFFER".to_string(),
        };
        outln!("  {name} ({} {}): {line}", ext, codec.join(" "))?;
    }
    Ok(())
}
