//! Decode vs decode+detect timing (`debristrack bench detect`): the
//! measurement loop, here in the command because it measures and proves
//! nothing the library needs; and the centroid's accuracy against the
//! truth of independent disk renders per object size
//! ([`print_centroid_sizes`]).

use std::time::Instant;

use image::GrayImage;

use debristrack::detect::frames::{
    decode_frame, detect_object, FrameFile, FramesError, ObjectOptions,
};
use debristrack::synth::centroid_check::check_centroid_on_disks;
use debristrack::synth::render::disk::DiskSpec;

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

/// Object diameters, px, at which `bench detect` checks the centroid.
const CENTROID_SIZES_PX: [f64; 6] = [8.0, 12.0, 20.0, 30.0, 45.0, 60.0];
/// Optical blur of the size check's renders, px.
const CENTROID_BLUR_PX: f64 = 1.0;
/// Pixel noise of the size check's renders, gray levels.
const CENTROID_NOISE_GRAY: f64 = 1.0;
/// Frames per size.
const CENTROID_FRAMES: usize = 40;
/// Diameter of the bundled sample's object, px (`samples/rendered`: a
/// 25.4 mm sphere at scale 0.5, about 40 px of area).
const BUNDLED_DIAMETER_PX: f64 = 7.2;
/// Goal of the centroid's RMS error per axis, px (issue 22).
const CENTROID_GOAL_PX: f64 = 0.03;

/// One line of the size check: coverage weights and plain differences.
fn print_disk_line(name: &str, spec: &DiskSpec) -> super::exit::Result<()> {
    let got = check_centroid_on_disks(spec, &ObjectOptions::default())?;
    let plain = ObjectOptions {
        fill_core: false,
        ..ObjectOptions::default()
    };
    let p = check_centroid_on_disks(spec, &plain)?;
    outln!(
        "    {name:<31} {:>3}/{:<3} {:>12.4} {:>14.4} {:>13.4}  {}",
        got.found,
        got.frames,
        got.rms_error_px,
        p.rms_error_px,
        got.rms_sigma_px,
        if got.rms_error_px <= CENTROID_GOAL_PX {
            "ok"
        } else {
            "ABOVE GOAL"
        }
    )?;
    Ok(())
}

/// The centroid's RMS error against the truth of independent disk renders
/// ([`debristrack::synth::render::disk`]: supersampled, front-lit shaded
/// sphere, gamma 2.2, half-frame motion blur, texture) per object size, and
/// on renders of the bundled sample's kind.
pub fn print_centroid_sizes() -> super::exit::Result<()> {
    outln!(
        "  centroid against independent disk renders ({CENTROID_FRAMES} frames each; goal <= {CENTROID_GOAL_PX} px RMS per axis):"
    )?;
    outln!("    render                          found   rms_err_px  plain_err_px  rms_sigma_px")?;
    for d in CENTROID_SIZES_PX {
        let spec = DiskSpec::typical(d, CENTROID_BLUR_PX, CENTROID_NOISE_GRAY, CENTROID_FRAMES);
        print_disk_line(
            &format!("{d:.0} px, blur {CENTROID_BLUR_PX}, noise {CENTROID_NOISE_GRAY}"),
            &spec,
        )?;
    }
    // Harder: more blur, a whole-frame smear, more noise.
    let hard = DiskSpec {
        exposure: 1.0,
        ..DiskSpec::typical(20.0, 1.5, 2.0, CENTROID_FRAMES)
    };
    print_disk_line("20 px, blur 1.5, smear, noise 2", &hard)?;
    // The bundled kind (samples/rendered/render.toml): sharp, flat, linear,
    // noise-free, texture 3, the object 20 on 215.
    let bundled = DiskSpec {
        background: 215.0,
        object_level: 20.0,
        shading_gray: 0.0,
        gamma: 1.0,
        exposure: 0.0,
        ..DiskSpec::typical(BUNDLED_DIAMETER_PX, 0.0, 0.0, CENTROID_FRAMES)
    };
    print_disk_line("bundled kind (7 px, sharp)", &bundled)?;
    let blurred = DiskSpec {
        blur_sigma_px: 0.8,
        exposure: 1.0,
        ..bundled
    };
    print_disk_line("bundled kind, blur + motion", &blurred)
}
