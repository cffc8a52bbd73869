//! `debristrack detect-object` and `debristrack detect-sync`: the object and
//! the sync light found in a camera's frames.

use super::exit::usage;
use super::exit::Result;
use debristrack::detect::forms::parse_region;
use debristrack::detect::frames::{
    find_switch_off, fractional_switch_off, load_background, plan_frames, write_brightness_trace,
    write_hit_overlays, FrameSource, ObjectOptions, Roi, DEFAULT_BACKGROUND_SAMPLES,
};
use debristrack::io::{Output, OutputDir, OutputKind, PathPlan};
use debristrack::pixel_log::{write_pixel_log, PixelObs};
use std::path::PathBuf;

/// Fewest frames of a median background below which the object, present in
/// each of them, is not removed from it (a warning is printed).
const MIN_MEDIAN_FRAMES: usize = 3;

/// Find the debris object in a camera's frames and write its pixel log.
///
/// Frames are a folder of PNG or JPEG files whose names carry the frame
/// number (frame_00123.png, 00123.jpg; the last run of digits counts, at
/// most i64::MAX), in any order, or a video file (.mp4, .avi, .mov, .mkv,
/// .m4v, .webm) decoded by ffmpeg (Debian package ffmpeg), whose frames are
/// numbered from --first-frame. The background is --background (e.g. an empty
/// frame) or the per-pixel median of up to 15 frames spread over the
/// sequence (all of them when there are fewer; the summary on stderr states
/// the count). The object is
/// the one blob that differs from the background; its centre is the
/// coverage-weighted centroid: each pixel weighs its coverage
/// (f - b')/(o - b') against its own background, linear in the pixel, so
/// blur and motion blur do not move it. Frames with no object or
/// with two candidates leave no row and are listed on stderr with the
/// reason; an unreadable frame is reported and skipped unless --strict.
/// Keep the sync light out of the search with --exclude (or --roi).
/// Output: the pixel log frame,u_px,v_px,sigma_px. sigma_px is each
/// centroid's standard uncertainty per axis, in two parts. The noise term:
/// the noise of frame - background (1.4826 x its MAD over the search
/// region, at least 1/sqrt(12) gray level for 8-bit rounding) propagated
/// through the centroid weights, one value for u and v
/// (sqrt((var_u + var_v)/2)). The track term, estimated from the data as
/// DLTdv-style tools do: each frame's centroid is predicted from its
/// neighbours within 4 frames by a local quartic fitted without it, the
/// per-axis scatter s of those predictions is their RMS with glitch frames
/// (beyond 4 robust sigmas) left out,
/// and excess^2 = max(0, s^2 - mean(noise^2)) is added to every frame's
/// noise term in quadrature; it covers what a real video adds
/// (compression, blur, the silhouette's pixel edge). A run of fewer than 5
/// predictable frames (a single frame has no track) keeps the noise term
/// alone; a bias constant over the track (a partly hidden object) is not
/// covered. The summary on stderr gives both parts. track uses sigma_px
/// as the pixel sigma when --pixel-sigma is not given.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  debristrack detect-object --frames samples/rendered/frames1 -o log1.csv\n  debristrack detect-object --frames camera1.mp4 --first-frame 12 --exclude 0,0,30,30 -o log1.csv"
)]
pub struct ObjectArgs {
    /// Folder of frames, or a video file.
    #[arg(long, value_name = "DIR|VIDEO")]
    pub frames: PathBuf,
    #[command(flatten)]
    pub first: FirstFrameArg,
    /// Background image (default: per-pixel median of the frames).
    #[arg(long, value_name = "IMG")]
    pub background: Option<PathBuf>,
    /// Search only inside X,Y,W,H (pixels).
    #[arg(long, value_name = "X,Y,W,H", value_parser = parse_region)]
    pub roi: Option<Roi>,
    /// Leave X,Y,W,H out of the search (e.g. the sync light); repeatable.
    #[arg(long, value_name = "X,Y,W,H", value_parser = parse_region)]
    pub exclude: Vec<Roi>,
    /// Smallest object area, px.
    #[arg(long, value_name = "A")]
    pub min_area: Option<usize>,
    /// Largest object area, px.
    #[arg(long, value_name = "A")]
    pub max_area: Option<usize>,
    /// Fail on the first unreadable frame instead of skipping it.
    #[arg(long)]
    pub strict: bool,
    /// Draw no progress bar on stderr (one is drawn only when stderr is a
    /// terminal).
    #[arg(short, long)]
    pub quiet: bool,
    /// Write a check picture per detected frame (a cross on the centroid).
    #[arg(long, value_name = "DIR")]
    pub overlays: Option<PathBuf>,
    /// Output pixel log (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "LOG.csv")]
    pub output: Option<PathBuf>,
    /// The output log's convention.
    #[command(flatten)]
    pub pixels: super::pixel_args::PixelConventionArgs,
}

/// Find the frame where the sync light in a region switches off.
///
/// The light's brightness is the mean gray level inside the region in every
/// frame; the on and off levels are the medians of the bright and dark
/// clusters, and the switch-off is the first frame below their midpoint that
/// stays below it. The instant is then read to a fraction of a frame from the
/// partial brightness of the frame the light switched off in, assuming frame
/// f exposes over [f, f + exposure) (exposure the share of the frame
/// interval, --exposure, default the whole frame) and the light switches off
/// instantly: s = F + exposure x (B - off) / (on - off). Prints that
/// fractional frame (e.g. 17.40) on stdout, the whole-frame switch-off and
/// the levels on stderr; --trace writes the brightness per frame as CSV
/// frame,brightness.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  debristrack detect-sync --frames samples/rendered/frames1 --roi 8,8,24,24\n  debristrack detect-sync --frames camera1.avi --first-frame 12 --roi 8,8,12,12"
)]
pub struct SyncArgs {
    /// Folder of frames, or a video file.
    #[arg(long, value_name = "DIR|VIDEO")]
    pub frames: PathBuf,
    #[command(flatten)]
    pub first: FirstFrameArg,
    /// The light's region X,Y,W,H (pixels).
    #[arg(long, value_name = "X,Y,W,H", value_parser = parse_region)]
    pub roi: Roi,
    /// Also write the brightness trace (CSV frame,brightness).
    #[arg(long, value_name = "OUT.csv")]
    pub trace: Option<PathBuf>,
    /// Exposure as a share of the frame interval, in (0, 1]; default 1 (the
    /// shutter open the whole frame). Both cameras must share it.
    #[arg(long, value_name = "FRACTION_OF_FRAME", default_value_t = 1.0)]
    pub exposure: f64,
}

/// The frame number of a video's first frame.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct FirstFrameArg {
    /// Frame number of a video's first decoded frame; the i-th frame
    /// (0-based) is N + i. Only for a video (a folder's frames are numbered
    /// by their file names). Default 0.
    #[arg(long, value_name = "N")]
    pub first_frame: Option<i64>,
}

impl FirstFrameArg {
    /// Open `path` as frames, refusing --first-frame for a folder.
    pub fn open(&self, path: &std::path::Path) -> Result<FrameSource> {
        let source = FrameSource::open(path, self.first_frame.unwrap_or(0))?;
        if self.first_frame.is_some() && !source.is_video() {
            return Err(usage(format!(
                "--first-frame is for a video; the frames of folder {} are numbered by their file names",
                path.display()
            )));
        }
        Ok(source)
    }
}

/// Run `detect-object`.
pub fn run_object(a: ObjectArgs) -> Result<()> {
    let frames = a.first.open(&a.frames)?;
    let mut plan = PathPlan::new();
    plan_frames(&mut plan, &frames)
        .read_opt(a.background.as_ref())
        .write(a.output.as_ref());
    if let Some(d) = &a.overlays {
        plan.write_dir(d);
    }
    plan.check()?;
    let (background, background_text) = match &a.background {
        Some(p) => (load_background(p)?, p.display().to_string()),
        None => {
            let m = frames.median_background(DEFAULT_BACKGROUND_SAMPLES)?;
            if m.frames_used < MIN_MEDIAN_FRAMES {
                errln!(
                    "detect-object: warning: the background is the median of only {} frame(s) (fewer than {MIN_MEDIAN_FRAMES}), so it holds the object itself; give --background (e.g. an empty frame)",
                    m.frames_used
                );
            }
            let text = format!(
                "median of {} frame{}",
                m.frames_used,
                if m.frames_used == 1 { "" } else { "s" }
            );
            (m.image, text)
        }
    };
    let mut opts = ObjectOptions {
        roi: a.roi,
        ..ObjectOptions::default()
    };
    opts.exclude.extend(a.exclude.iter().copied());
    if let Some(m) = a.min_area {
        opts.min_area = m;
    }
    if let Some(m) = a.max_area {
        opts.max_area = m;
    }
    if opts.min_area > opts.max_area {
        return Err(usage("--min-area is larger than --max-area"));
    }
    let bar = if a.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        super::progress::frame_bar(frames.len(), "detect-object")
    };
    let run = frames.detect_objects(&background, &opts, a.strict, &|n| {
        bar.set_position(n as u64)
    })?;
    bar.finish_and_clear();
    let c = a.pixels.pixel_convention;
    let obs: Vec<PixelObs> = run
        .hits
        .iter()
        .map(|&p| {
            // The convention shifts u and v; sigma_px, a length, stays.
            let [u_px, v_px] = c.from_corner(p.uv_px);
            PixelObs {
                u_px,
                v_px,
                ..PixelObs::from(p)
            }
        })
        .collect();
    // Overlays first, the log last, and the overlay folder kept only when
    // both are written: a failure leaves neither.
    let overlays = match &a.overlays {
        Some(dir) => {
            let o = OutputDir::open(dir, OutputKind::Overlays)?;
            write_hit_overlays(o.path(), &frames, &run.hits)?;
            Some(o)
        }
        None => None,
    };
    let mut out = Output::create(a.output.as_deref())?;
    out.writer()
        .write_all(super::pixel_args::convention_comment(c).as_bytes())?;
    write_pixel_log(&mut out, &obs)?;
    out.finish()?;
    if let Some(o) = overlays {
        o.commit()?;
    }
    errln!(
        "detect-object: {} frames, {} with the object, {} skipped, {} unreadable; background {}",
        frames.len(),
        run.hits.len(),
        run.skipped.len(),
        run.bad_files.len(),
        background_text
    );
    match run.track_sigma {
        Some(t) => errln!(
            "  sigma_px: image-noise term {:.4} px RMS; track scatter {:.4} px about local quartics over {} frames, excess {:.4} px added in quadrature",
            t.noise_rms_px,
            t.scatter_px,
            t.frames,
            t.excess_px
        ),
        None => errln!("  sigma_px: image-noise term alone (too few frames for the track scatter)"),
    }
    for (frame, why) in &run.skipped {
        errln!("  frame {frame}: {why}");
    }
    for (path, why) in &run.bad_files {
        errln!("  {}: unreadable, skipped: {why}", path.display());
    }
    Ok(())
}

/// Run `detect-sync`.
pub fn run_sync(a: SyncArgs) -> Result<()> {
    if !(a.exposure > 0.0 && a.exposure <= 1.0) {
        return Err(usage(format!(
            "--exposure {} is out of range: it is the exposure's share of a frame, in (0, 1]",
            a.exposure
        )));
    }
    let frames = a.first.open(&a.frames)?;
    plan_frames(&mut PathPlan::new(), &frames)
        .write(a.trace.as_ref())
        .check()?;
    let trace = frames.brightness_trace(a.roi)?;
    let sync = find_switch_off(&trace)?;
    let fraction = fractional_switch_off(&trace, &sync, a.exposure, a.roi.area())?;
    if let Some(t) = &a.trace {
        write_brightness_trace(t, &trace)?;
    }
    outln!("{:.2}", fraction.frame)?;
    errln!(
        "detect-sync: light off at frame {:.3} ± {:.3}: frame {} lit for {:.3} of its exposure (exposure {} of a frame assumed, --exposure); first frame off {} (on level {:.1}, off level {:.1}, threshold {:.1}, brightness noise {:.2} gray; {} frames)",
        fraction.frame,
        fraction.sigma_frames,
        fraction.partial_frame,
        fraction.lit_share,
        fraction.exposure,
        sync.frame,
        sync.on_level,
        sync.off_level,
        sync.threshold,
        fraction.noise_gray,
        trace.len()
    );
    if fraction.between_exposures {
        errln!(
            "detect-sync: no frame is partly lit: the light switched off between two exposures, anywhere from {:.2} to {:.2}; {:.2} is the earliest",
            fraction.frame,
            fraction.frame + 1.0 - fraction.exposure,
            fraction.frame
        );
    }
    Ok(())
}
