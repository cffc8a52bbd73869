//! The stages of `debristrack process`, each a call into its stage's
//! library (the same calls `detect-grid`, `detect-sync`, `detect-object`,
//! `track`, `compare` and `report` make), and the runner that skips a stage
//! whose key is unchanged (see `debristrack::process::manifest`).

use super::detect_args::{parse_anchor, parse_region};
use super::exit::usage;
use super::exit::{Context, Result};
use debristrack::compare::CompareRun;
use debristrack::detect::dots::{detect_grid, GridDetectOptions};
use debristrack::detect::frames::{
    find_switch_off, fractional_switch_off, FrameSource, ObjectOptions, Roi,
    DEFAULT_BACKGROUND_SAMPLES,
};
use debristrack::flight::settings::{FlightSettings, ObjectSettings};
use debristrack::gridmap::write_grid_dots;
use debristrack::gridmap::GridDot;
use debristrack::io::Output;
use debristrack::pixel_log::{write_pixel_log, PixelObs};
use debristrack::process::{
    sync_mask, Located, StageKey, StageManifest, StageRecord, SyncMode, SyncReading,
};
use debristrack::track::job::{TrackJob, TrackSettings};
use debristrack::track::MAX_SYNC_SIGMA_FRAMES;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What one stage did in this run.
#[derive(Debug, Clone)]
pub struct StageLine {
    /// Stage name.
    pub name: String,
    /// Wall time, s, when it ran (None: unchanged, skipped).
    pub seconds: Option<f64>,
    /// What it found.
    pub summary: String,
}

/// Runs stages into an output folder, skipping unchanged ones.
pub struct Stages {
    out: PathBuf,
    old: StageManifest,
    /// The manifest of this run.
    pub new: StageManifest,
    /// One line per stage, in order.
    pub lines: Vec<StageLine>,
}

/// What a stage's work returns: its small result and its summary line.
pub type StageDone = (Option<SyncReading>, String);

impl Stages {
    /// A runner writing into `out`, reading the last run's manifest there.
    pub fn new(out: &Path) -> Stages {
        Stages {
            out: out.to_path_buf(),
            old: StageManifest::read(out),
            new: StageManifest::default(),
            lines: Vec::new(),
        }
    }

    /// Path of output `name` in the folder.
    pub fn path(&self, name: &str) -> PathBuf {
        self.out.join(name)
    }

    /// Runs `work` unless stage `name` with `key` and `outputs` is unchanged;
    /// returns the stage's small result (recorded or new).
    pub fn run(
        &mut self,
        name: &str,
        key: &StageKey,
        outputs: &[&str],
        work: impl FnOnce(&Stages) -> Result<StageDone>,
    ) -> Result<Option<SyncReading>> {
        if let Some(r) = self.old.unchanged(&self.out, name, key).cloned() {
            self.lines.push(StageLine {
                name: name.into(),
                seconds: None,
                summary: r.summary.clone(),
            });
            let value = r.value;
            self.new.stages.insert(name.into(), r);
            return Ok(value);
        }
        let t0 = Instant::now();
        let (value, summary) = work(self)?;
        self.lines.push(StageLine {
            name: name.into(),
            seconds: Some(t0.elapsed().as_secs_f64()),
            summary: summary.clone(),
        });
        self.new.stages.insert(
            name.into(),
            StageRecord {
                key: key.hex(),
                outputs: outputs.iter().map(|s| s.to_string()).collect(),
                value,
                summary,
            },
        );
        Ok(value)
    }

    /// How many stages ran.
    pub fn ran(&self) -> usize {
        self.lines.iter().filter(|l| l.seconds.is_some()).count()
    }
}

/// A region of the experiment file, its fault located.
pub fn region_at(r: &Located) -> Result<Roi> {
    parse_region(&r.text).map_err(|e| usage(format!("{}: {e}", r.at)))
}

/// Grid dots found in `image` from `anchor`, written to `out`.
pub fn run_grid(image: &Path, anchor: &Located, out: &Path) -> Result<StageDone> {
    let a = parse_anchor(&anchor.text).map_err(|e| usage(format!("{}: {e}", anchor.at)))?;
    let img = super::detect_args::read_gray(image)?;
    let det = detect_grid(
        &img,
        &GridDetectOptions {
            anchor_px: a.px,
            anchor_grid_m: a.grid_m,
            ..GridDetectOptions::default()
        },
    )
    .with_context(|| image.display().to_string())?;
    let dots: Vec<GridDot> = det.dots.iter().copied().map(GridDot::from).collect();
    debristrack::gridmap::grid_csv::check_grid_dots(&dots).map_err(|e| {
        usage(format!(
            "{}: the anchor places the dots where a grid-dot file cannot hold them: {e}",
            anchor.at
        ))
    })?;
    let mut o = Output::create(Some(out))?;
    write_grid_dots(&mut o, &dots)?;
    o.finish()?;
    Ok((
        None,
        format!(
            "{} dots placed, {} not placed",
            det.dots.len(),
            det.rejected.len()
        ),
    ))
}

/// The sync light's switch-off, to a fraction of a frame from the partly
/// lit frame (exposure `exposure`, share of a frame, as `detect-sync
/// --exposure`); its brightness trace written to `out`.
pub fn run_sync(frames: &FrameSource, roi: Roi, exposure: f64, out: &Path) -> Result<StageDone> {
    let trace = frames.brightness_trace(roi)?;
    let sync = find_switch_off(&trace)?;
    let f = fractional_switch_off(&trace, &sync, exposure, roi.area())?;
    super::detect_object::write_trace(out, &trace)?;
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
) -> Result<StageDone> {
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
    pub rig: &'a debristrack::io::CalibrationSource,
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
}

/// A genlocked rig's reading farther than this from a whole frame is
/// flagged in the summary, frames.
pub const GENLOCK_WARN_FRAMES: f64 = 0.1;

/// The 3D track, written to `out` (midpoint triangulation, hybrid mapping:
/// the defaults of `track`).
pub fn run_track(t: &TrackInputs, out: &Path) -> Result<StageDone> {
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
        ..TrackSettings::new(t.grids.clone(), t.logs.clone(), syncs, out)
    };
    let mut run = TrackJob::load(&settings)?;
    let refined = if t.sync_mode == SyncMode::Refine {
        Some(run.apply_refined_sync()?)
    } else {
        None
    };
    let s = run.execute()?;
    let syncs = match (t.sync_mode, refined) {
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
    };
    Ok((
        None,
        format!(
            "{} rows, mean ray miss {:.2} mm ({syncs}; pairing {})",
            s.rows,
            s.miss_mean_mm,
            s.pairing_counts()
        ),
    ))
}

/// What the compare stage's key records of its settings: the case and
/// every model default (as `compare --case FILE` with no other flag).
pub const COMPARE_FLAGS_KEY: &str = "compare --case ";

/// The track flown by the simulator from the case (every other setting its
/// default) and compared.
pub fn build_comparison(case: &Path, track: &Path) -> Result<CompareRun> {
    let settings = FlightSettings {
        object: ObjectSettings::from_case(case),
        ..FlightSettings::default()
    };
    super::compare::build_run(
        "experiment",
        track,
        &settings,
        debristrack::compare::MeasuredFinals::default(),
    )
}

/// The comparison written as Markdown and CSV.
pub fn write_comparison(run: &CompareRun, md: &Path, csv: &Path) -> Result<StageDone> {
    use debristrack::compare::format;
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
