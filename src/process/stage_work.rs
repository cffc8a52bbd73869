//! The work of each stage of [`super::pipeline`]: per camera, the grid
//! (dots found from the anchor), the sync light's switch-off to a fraction
//! of a frame and the object's pixel log; then the track and the
//! comparison with the simulator (every flight setting its default, as
//! `compare --case FILE`). Each writes its output file and returns its
//! summary line; the errors they share are [`ProcessError`].
//!
//! No thesis equation: each stage calls its own module.

use super::stages::StageDone;
use super::{sync_mask, ExperimentError, HashError, Located, SyncMode, SyncReading};
use crate::compare::job::{build_comparison, CompareJobError};
use crate::compare::{format, CompareRun, MeasuredFinals};
use crate::detect::dots::{detect_grid, DetectGridError, GridDetectOptions};
use crate::detect::forms::{parse_anchor, parse_region, ImageReadError};
use crate::detect::frames::{
    find_switch_off, fractional_switch_off, write_brightness_trace, FrameSource, FramesError,
    ObjectOptions, Roi, TraceWriteError, DEFAULT_BACKGROUND_SAMPLES,
};
use crate::flight::settings::{FlightSettings, ObjectSettings};
use crate::gridmap::grid_csv::GridDotsError;
use crate::gridmap::{write_grid_dots, GridDot};
use crate::io::{CalibrationSource, Output, OutputError};
use crate::pixel_log::{write_pixel_log, PixelObs};
use crate::report::ReportError;
use crate::track::job::{TrackJob, TrackJobError, TrackSettings};
use crate::track::MAX_SYNC_SIGMA_FRAMES;
use std::path::{Path, PathBuf};

/// A genlocked rig's reading farther than this from a whole frame is
/// flagged in the summary, frames.
pub const GENLOCK_WARN_FRAMES: f64 = 0.1;

/// Why an experiment could not be processed.
#[derive(Debug, thiserror::Error)]
pub enum ProcessError {
    /// A form of the experiment file, or a value it places, refused at its
    /// place in the file.
    #[error("{0}")]
    Invalid(String),
    /// The experiment file or its frames.
    #[error(transparent)]
    Experiment(#[from] ExperimentError),
    /// A file to hash for a stage key.
    #[error(transparent)]
    Hash(#[from] HashError),
    /// The rig file.
    #[error(transparent)]
    Rig(Box<crate::rig::RigFileError>),
    /// The case file.
    #[error(transparent)]
    Case(Box<crate::object::case_toml::CaseError>),
    /// A grid picture.
    #[error(transparent)]
    Image(#[from] ImageReadError),
    /// The dots of a grid picture.
    #[error("{}", path.display())]
    Grid {
        /// The picture.
        path: PathBuf,
        /// Why.
        source: DetectGridError,
    },
    /// A grid-dot file.
    #[error(transparent)]
    GridDots(#[from] GridDotsError),
    /// Frames.
    #[error(transparent)]
    Frames(#[from] FramesError),
    /// A brightness trace.
    #[error(transparent)]
    Trace(#[from] TraceWriteError),
    /// An output, or a path refused.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A write.
    #[error(transparent)]
    Write(#[from] std::io::Error),
    /// The track.
    #[error(transparent)]
    Track(Box<TrackJobError>),
    /// The comparison.
    #[error(transparent)]
    Compare(Box<CompareJobError>),
    /// The report.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// The stage manifest lost a stage's result.
    #[error("the stage manifest holds no sync frame for camera {camera}")]
    NoSyncFrame {
        /// The camera, 1 or 2.
        camera: usize,
    },
}

impl From<crate::rig::RigFileError> for ProcessError {
    fn from(e: crate::rig::RigFileError) -> Self {
        ProcessError::Rig(Box::new(e))
    }
}

impl From<crate::object::case_toml::CaseError> for ProcessError {
    fn from(e: crate::object::case_toml::CaseError) -> Self {
        ProcessError::Case(Box::new(e))
    }
}

impl From<TrackJobError> for ProcessError {
    fn from(e: TrackJobError) -> Self {
        ProcessError::Track(Box::new(e))
    }
}

impl From<CompareJobError> for ProcessError {
    fn from(e: CompareJobError) -> Self {
        ProcessError::Compare(Box::new(e))
    }
}

impl crate::error::InputFault for ProcessError {
    fn is_input_fault(&self) -> bool {
        use crate::error::InputFault as F;
        match self {
            ProcessError::Invalid(_) | ProcessError::Image(_) | ProcessError::Grid { .. } => true,
            ProcessError::GridDots(_) | ProcessError::Rig(_) | ProcessError::Case(_) => true,
            ProcessError::Experiment(e) => e.is_input_fault(),
            ProcessError::Hash(e) => F::is_input_fault(e),
            ProcessError::Frames(e) => e.is_input_fault(),
            ProcessError::Trace(e) => e.is_input_fault(),
            ProcessError::Output(e) => e.is_input_fault(),
            ProcessError::Write(_) | ProcessError::NoSyncFrame { .. } => false,
            ProcessError::Track(e) => e.is_input_fault(),
            ProcessError::Compare(e) => e.is_input_fault(),
            ProcessError::Report(e) => e.is_input_fault(),
        }
    }
}

/// A region of the experiment file, its fault located.
pub fn region_at(r: &Located) -> Result<Roi, ProcessError> {
    parse_region(&r.text).map_err(|e| ProcessError::Invalid(format!("{}: {e}", r.at)))
}

/// Grid dots found in `image` from `anchor`, written to `out`; the
/// summary carries any warning about where `rig` puts them
/// ([`crate::track::rig_check::check_grid_placement`]).
pub fn run_grid(
    image: &Path,
    anchor: &Located,
    rig: &crate::rig::Rig,
    out: &Path,
) -> Result<StageDone, ProcessError> {
    let a = parse_anchor(&anchor.text)
        .map_err(|e| ProcessError::Invalid(format!("{}: {e}", anchor.at)))?;
    let img = crate::detect::forms::read_gray(image)?;
    let det = detect_grid(
        &img,
        &GridDetectOptions {
            anchor_px: a.px,
            anchor_grid_m: a.grid_m,
            ..GridDetectOptions::default()
        },
    )
    .map_err(|source| ProcessError::Grid {
        path: image.to_path_buf(),
        source,
    })?;
    let dots: Vec<GridDot> = det.dots.iter().copied().map(GridDot::from).collect();
    crate::gridmap::grid_csv::check_grid_dots(&dots).map_err(|e| {
        ProcessError::Invalid(format!(
            "{}: the anchor places the dots where a grid-dot file cannot hold them: {e}",
            anchor.at
        ))
    })?;
    let mut o = Output::create(Some(out))?;
    write_grid_dots(&mut o, &dots)?;
    o.finish()?;
    let mut line = format!(
        "{} dots placed, {} not placed",
        det.dots.len(),
        det.rejected.len()
    );
    for w in crate::track::rig_check::check_grid_placement(rig, &dots) {
        line.push_str(&format!("; warning: {w}"));
    }
    Ok((None, line))
}

/// The sync light's switch-off, to a fraction of a frame from the partly
/// lit frame (exposure `exposure`, share of a frame); its brightness trace
/// written to `out`.
pub fn run_sync(
    frames: &FrameSource,
    roi: Roi,
    exposure: f64,
    out: &Path,
) -> Result<StageDone, ProcessError> {
    let trace = frames.brightness_trace(roi)?;
    let sync = find_switch_off(&trace)?;
    let f = fractional_switch_off(&trace, &sync, exposure, roi.area())?;
    write_brightness_trace(out, &trace)?;
    let how = if f.between_exposures {
        format!(
            "between exposures: anywhere to {:.2}",
            f.frame + 1.0 - exposure
        )
    } else {
        format!("frame {} lit {:.2}", f.partial_frame, f.lit_share)
    };
    Ok((
        Some(SyncReading {
            frame: f.frame,
            sigma_frames: f.sigma_frames,
        }),
        format!(
            "light off at frame {:.3} ± {:.3} ({how}, exposure {exposure} of a frame; on {:.1}, off {:.1})",
            f.frame, f.sigma_frames, sync.on_level, sync.off_level
        ),
    ))
}

/// The object's pixel log, written to `out`; the sync light (grown by the
/// mask margin) is left out of the search.
pub fn run_object(
    frames: &FrameSource,
    sync_roi: Roi,
    object_roi: Option<Roi>,
    out: &Path,
) -> Result<StageDone, ProcessError> {
    let background = frames.median_background(DEFAULT_BACKGROUND_SAMPLES)?;
    let mut opts = ObjectOptions {
        roi: object_roi,
        ..ObjectOptions::default()
    };
    opts.exclude.push(sync_mask(sync_roi));
    let run = frames.detect_objects(&background.image, &opts, false, &|_| {})?;
    let obs: Vec<PixelObs> = run.hits.iter().copied().map(PixelObs::from).collect();
    let mut o = Output::create(Some(out))?;
    write_pixel_log(&mut o, &obs)?;
    o.finish()?;
    let ambiguous = run
        .skipped
        .iter()
        .filter(|(_, why)| why.starts_with("ambiguous"))
        .count();
    Ok((
        None,
        format!(
            "{} of {} frames with the object, {} without, {} of them ambiguous, {} unreadable",
            run.hits.len(),
            frames.len(),
            run.skipped.len(),
            ambiguous,
            run.bad_files.len()
        ),
    ))
}

/// Inputs of the track stage.
pub struct TrackInputs<'a> {
    /// Rig file.
    pub rig: &'a CalibrationSource,
    /// Grid CSVs.
    pub grids: [PathBuf; 2],
    /// Pixel logs.
    pub logs: [PathBuf; 2],
    /// Sync readings, fractional, with their uncertainties.
    pub syncs: [SyncReading; 2],
    /// Frame stride.
    pub stride: u32,
    /// How the syncs are taken.
    pub sync_mode: SyncMode,
    /// Refuse a rig the grids disagree with.
    pub strict_rig: bool,
}

/// The words of the track stage's summary about the syncs.
fn describe_syncs(
    t: &TrackInputs,
    syncs: [f64; 2],
    offset_sigma: f64,
    refined: Option<&crate::track::refine_sync::RefinedSync>,
) -> String {
    let readings = t.syncs.map(|s| s.frame);
    match (t.sync_mode, refined) {
        (_, Some(r)) => format!(
            "sync frames {:.3} and {}",
            readings[0],
            r.describe().replace("\n  ", "; ")
        ),
        (SyncMode::Genlocked, _) => {
            let mut text = format!(
                "genlocked: sync frames {} and {}, exact",
                syncs[0], syncs[1]
            );
            for (k, r) in readings.iter().enumerate() {
                if (r - r.round()).abs() > GENLOCK_WARN_FRAMES {
                    text.push_str(&format!(
                        "; warning: camera {}'s light reads {r:.3}, {:.3} frame from a whole frame: is the rig genlocked?",
                        k + 1,
                        (r - r.round()).abs()
                    ));
                }
            }
            text
        }
        _ => format!(
            "sync frames {:.3} and {:.3}, offset ± {offset_sigma:.3} frame in the sigmas",
            readings[0], readings[1]
        ),
    }
}

/// The 3D track, written to `out` (midpoint triangulation, hybrid mapping:
/// the defaults of `track`), and the rig's health after it written to
/// `health` (its warnings first, each on a line of its own starting
/// `warning: `).
pub fn run_track(t: &TrackInputs, out: &Path, health: &Path) -> Result<StageDone, ProcessError> {
    let readings = t.syncs.map(|s| s.frame);
    // The two readings' uncertainties combine into the offset's; a
    // refinement replaces it with its own; a genlocked rig has none.
    let offset_sigma = t.syncs[0].sigma_frames.hypot(t.syncs[1].sigma_frames);
    let (syncs, sync_sigma) = match t.sync_mode {
        SyncMode::Light => (readings, Some(offset_sigma.min(MAX_SYNC_SIGMA_FRAMES))),
        SyncMode::Refine => (readings, None),
        SyncMode::Genlocked => (readings.map(f64::round), None),
    };
    let settings = TrackSettings {
        stride: t.stride,
        refine_sync: t.sync_mode == SyncMode::Refine,
        sync_sigma_frames: sync_sigma,
        rig: t.rig.clone(),
        strict_rig: t.strict_rig,
        ..TrackSettings::new(t.grids.clone(), t.logs.clone(), syncs, out)
    };
    let mut job = TrackJob::load(&settings)?;
    let s = job.run()?;
    let mut text = String::new();
    for w in job.lens_warnings().into_iter().chain(job.rig_warnings()) {
        text.push_str(&format!("warning: {w}\n"));
    }
    text.push_str(
        &job.assess_health(&s)
            .map_err(TrackJobError::from)?
            .describe(),
    );
    text.push('\n');
    let mut o = Output::create(Some(health))?;
    o.writer().write_all(text.as_bytes())?;
    o.finish()?;
    let words = describe_syncs(t, syncs, offset_sigma, s.refined_sync.as_ref());
    Ok((
        None,
        format!(
            "{} rows, mean ray miss {:.2} mm ({words}; pairing {})",
            s.rows,
            s.miss_mean_mm,
            s.pairing_counts()
        ),
    ))
}

/// The track flown by the simulator from the case (every other flight
/// setting its default) and compared.
pub fn compare_track(case: &Path, track: &Path) -> Result<CompareRun, ProcessError> {
    let settings = FlightSettings {
        object: ObjectSettings::from_case(case),
        ..FlightSettings::default()
    };
    Ok(build_comparison(
        "experiment",
        track,
        &settings,
        MeasuredFinals::default(),
        &crate::sim::no_progress,
    )?)
}

/// The comparison written as Markdown and CSV.
pub fn write_comparison(
    run: &CompareRun,
    md: &Path,
    csv: &Path,
) -> Result<StageDone, ProcessError> {
    for (path, text) in [(md, format::markdown(run)), (csv, format::csv(run))] {
        let mut o = Output::create(Some(path))?;
        o.writer().write_all(text.as_bytes())?;
        o.finish()?;
    }
    let c = &run.comparison;
    Ok((
        None,
        format!(
            "mean |% diff| {:.1} %, final time {:.3} s simulated vs {:.3} s {}",
            c.mean_abs_percent,
            c.final_time.numerical,
            c.final_time.experimental,
            if c.final_time.measured {
                "measured"
            } else {
                "at the last frame"
            }
        ),
    ))
}
