//! `debristrack bench video`: a folder of frames encoded to video by
//! `ffmpeg` (H.264 lossless and MJPEG at its best quality), and the object
//! log of each video set against the folder's: the frame numbers must be
//! identical, and the largest centroid difference is printed (issue
//! acceptance: within 0.05 px for H.264). Then the honesty of `sigma_px`
//! on compressed video ([`print_sigma_ratios`], issue 22): independent disk
//! renders with known truth, as PNG and encoded to MJPEG and H.264 at
//! several qualities, detected as `detect-object` does (track scatter
//! included), and per encoding the RMS 2D error over `√2 ×` the RMS
//! `sigma_px` (goal 0.6-1.7).

use super::exit::{Context, Result};
use debristrack::detect::forms::parse_region;
use debristrack::detect::frames::{
    FrameSource, ObjectOptions, ObjectRun, Roi, DEFAULT_BACKGROUND_SAMPLES, FFMPEG_PACKAGE,
};
use debristrack::synth::render::disk::DiskSpec;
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

/// The encodings of the sigma check: name, extension, ffmpeg codec
/// arguments (`None`: the PNG frames themselves).
const SIGMA_ENCODINGS: [(&str, &str, Option<&[&str]>); 7] = [
    ("PNG", "", None),
    (
        "MJPEG q2",
        "avi",
        Some(&["-c:v", "mjpeg", "-q:v", "2", "-pix_fmt", "yuvj420p"]),
    ),
    (
        "MJPEG q5",
        "avi",
        Some(&["-c:v", "mjpeg", "-q:v", "5", "-pix_fmt", "yuvj420p"]),
    ),
    (
        "MJPEG q10",
        "avi",
        Some(&["-c:v", "mjpeg", "-q:v", "10", "-pix_fmt", "yuvj420p"]),
    ),
    (
        "H.264 crf 18",
        "mp4",
        Some(&["-c:v", "libx264", "-crf", "18", "-pix_fmt", "yuv420p"]),
    ),
    (
        "H.264 crf 23",
        "mp4",
        Some(&["-c:v", "libx264", "-crf", "23", "-pix_fmt", "yuv420p"]),
    ),
    (
        "H.264 crf 28",
        "mp4",
        Some(&["-c:v", "libx264", "-crf", "28", "-pix_fmt", "yuv420p"]),
    ),
];
/// Object diameters of the sigma check's renders, px.
const SIGMA_SIZES_PX: [f64; 2] = [8.0, 20.0];
/// Frames of the sigma check's renders (one period of the path: a few px
/// a frame, smooth over the local fit's window).
const SIGMA_FRAMES: usize = 120;
/// Optical blur and noise of the sigma check's renders, px and gray levels.
const SIGMA_BLUR_PX: f64 = 1.0;
/// Pixel noise of the sigma check's renders, gray levels.
const SIGMA_NOISE_GRAY: f64 = 1.0;
/// Goal of the ratio RMS 2D error / (√2 RMS sigma_px).
const SIGMA_RATIO_GOAL: [f64; 2] = [0.6, 1.7];

/// RMS 2D error against the truth, RMS sigma_px and RMS noise term of a
/// run of `spec`'s frames.
fn score_run(run: &ObjectRun, spec: &DiskSpec) -> [f64; 3] {
    let n = run.hits.len().max(1) as f64;
    let mut acc = [0.0; 3];
    for h in &run.hits {
        let t = spec.truth(usize::try_from(h.frame).unwrap_or(0));
        let (du, dv) = (h.uv_px[0] - t[0], h.uv_px[1] - t[1]);
        acc[0] += du * du + dv * dv;
        acc[1] += h.sigma_px * h.sigma_px;
        acc[2] += h.noise_sigma_px * h.noise_sigma_px;
    }
    acc.map(|v| (v / n).sqrt())
}

/// The sigma check (module docs): one line per size and encoding.
fn print_sigma_ratios(tmp: &Path) -> Result<()> {
    outln!(
        "  sigma_px on compressed video: disk renders ({SIGMA_FRAMES} frames, blur {SIGMA_BLUR_PX} px, noise {SIGMA_NOISE_GRAY}, gamma 2.2, shaded, motion blur); ratio = RMS 2D error / (sqrt 2 x RMS sigma_px), goal {}-{}",
        SIGMA_RATIO_GOAL[0], SIGMA_RATIO_GOAL[1]
    )?;
    outln!("    size  encoding      found  rms_2d_err_px  rms_sigma_px  ratio  noise_term_px  ratio_noise_only")?;
    for d in SIGMA_SIZES_PX {
        let spec = DiskSpec::typical(d, SIGMA_BLUR_PX, SIGMA_NOISE_GRAY, SIGMA_FRAMES);
        let dir = tmp.join(format!("disk{d:.0}"));
        std::fs::create_dir_all(&dir)?;
        for f in 0..spec.frames {
            spec.render_frame(f, spec.seed ^ (f as u64) << 20)
                .save(dir.join(format!("frame_{f:05}.png")))
                .map_err(|e| super::exit::Failure::system(format!("writing a frame: {e}")))?;
        }
        let folder = FrameSource::open(&dir, 0)?;
        for (name, ext, codec) in SIGMA_ENCODINGS {
            let source = match codec {
                None => folder.clone(),
                Some(codec) => {
                    let path = tmp.join(format!("disk{d:.0}.{ext}"));
                    encode(&folder, codec, &path)?;
                    FrameSource::open(&path, 0)?
                }
            };
            let bg = source.median_background(DEFAULT_BACKGROUND_SAMPLES)?;
            let run =
                source.detect_objects(&bg.image, &ObjectOptions::default(), false, &|_| {})?;
            let [err, sigma, noise] = score_run(&run, &spec);
            let ratio = err / (std::f64::consts::SQRT_2 * sigma);
            let mark = if (SIGMA_RATIO_GOAL[0]..=SIGMA_RATIO_GOAL[1]).contains(&ratio) {
                "ok"
            } else {
                "OUTSIDE GOAL"
            };
            outln!(
                "    {d:>4.0}  {name:<12} {:>3}/{:<3} {err:>13.4} {sigma:>13.4} {ratio:>6.2} {noise:>14.4} {:>17.1}  {mark}",
                run.hits.len(),
                spec.frames,
                err / (std::f64::consts::SQRT_2 * noise)
            )?;
        }
    }
    Ok(())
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
    print_sigma_ratios(tmp.path())
}
