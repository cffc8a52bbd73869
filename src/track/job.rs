//! A whole track run from files: the rig, both cameras' grid-dot files and
//! pixel logs, checked and loaded once into a [`TrackJob`], optionally with
//! camera 2's sync refined from the data, then built and written as a track
//! CSV. This is what `track`, `process`, `demo` and the benches run; the
//! command line only turns its flags into [`TrackSettings`].
//!
//! The reconstruction is [`super::build_track`] (study Eq. 2.1-2.10 with
//! `Method::Thesis`, the ray midpoint otherwise). Left to callers: printing
//! the summaries and warnings this module words, and what an error after
//! streamed rows means for standard output.

use super::refine_sync::{collect_obs, refine_sync2, RefineSyncError, RefinedSync};
use super::rig_check::{check_rig, ResectionCheck};
use super::{
    build_track, check_syncs, show_sync, write_track_header, write_track_row, TrackConfig,
    TrackError, TrackSummary,
};
use crate::gridmap::grid_csv::GridDotsError;
use crate::gridmap::{read_grid_dots, GridError, GridMapper, MapMode, UNTRUSTED_LENS_RATIO};
use crate::io::pixel_convention::PixelConvention;
use crate::io::{CalibrationSource, CsvError, Output, OutputError, PathPlan};
use crate::pixel_log::{PixelLogReader, PixelObs};
use crate::rig::{read_rig_source, Rig, RigFileError};
use crate::triangulate::Method;
use std::path::{Path, PathBuf};

/// The rig used when none is given: the study's.
pub const DEFAULT_RIG: &str = "built-in:rig";

/// What a track run reads and how it reconstructs.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackSettings {
    /// Rig file (default [`DEFAULT_RIG`]).
    pub rig: CalibrationSource,
    /// Each camera's grid-dot file.
    pub grids: [PathBuf; 2],
    /// Each camera's pixel log.
    pub logs: [PathBuf; 2],
    /// Each camera's sync frame (fractional allowed).
    pub sync: [f64; 2],
    /// Refine camera 2's sync from the ray miss before building the track.
    pub refine_sync: bool,
    /// Standard uncertainty of the sync offset, frames (None: the refined
    /// one's with `refine_sync`, else the syncs are exact).
    pub sync_sigma_frames: Option<f64>,
    /// Keep every `stride`-th paired frame.
    pub stride: u32,
    /// Triangulation method.
    pub method: Method,
    /// Pixel-to-grid map.
    pub map_mode: MapMode,
    /// Pixel uncertainty of both cameras, px (None: each log's column).
    pub pixel_sigma_px: Option<f64>,
    /// The pixel logs' convention (None: each log's own).
    pub log_convention: Option<PixelConvention>,
    /// Output CSV (None: standard output).
    pub output: Option<PathBuf>,
    /// Refuse to run when a camera's grid puts it elsewhere than the rig
    /// file does ([`super::rig_check`]); otherwise that is a warning.
    pub strict_rig: bool,
}

impl TrackSettings {
    /// A run of these files with every default: the study's rig, stride 1,
    /// midpoint, hybrid map, no pixel sigma, no refinement, written to
    /// `output`.
    pub fn new(grids: [PathBuf; 2], logs: [PathBuf; 2], sync: [f64; 2], output: &Path) -> Self {
        TrackSettings {
            rig: crate::io::builtin::builtin(DEFAULT_RIG),
            grids,
            logs,
            sync,
            refine_sync: false,
            sync_sigma_frames: None,
            stride: 1,
            method: Method::Midpoint,
            map_mode: MapMode::Hybrid,
            pixel_sigma_px: None,
            log_convention: None,
            output: Some(output.to_path_buf()),
            strict_rig: false,
        }
    }

    /// [`TrackSettings::new`] on a scene folder as `synth` writes it
    /// (`rig.toml`, `grid1.csv`, `grid2.csv`, `log1.csv`, `log2.csv`).
    pub fn scene(dir: &Path, sync: [f64; 2], output: &Path) -> Self {
        let f = |name: &str| dir.join(name);
        TrackSettings {
            rig: CalibrationSource::File(f("rig.toml")),
            ..TrackSettings::new(
                [f("grid1.csv"), f("grid2.csv")],
                [f("log1.csv"), f("log2.csv")],
                sync,
                output,
            )
        }
    }
}

/// Why a track run could not be set up or made.
#[derive(Debug, thiserror::Error)]
pub enum TrackJobError {
    /// A setting out of range, or settings that do not go together (said
    /// in the command line's words).
    #[error("{0}")]
    Invalid(String),
    /// The rig file.
    #[error(transparent)]
    Rig(Box<RigFileError>),
    /// A grid-dot file.
    #[error(transparent)]
    GridDots(#[from] GridDotsError),
    /// A grid whose map cannot be built.
    #[error("{}: grid dots", path.display())]
    Grid {
        /// The grid-dot file.
        path: PathBuf,
        /// Why.
        source: GridError,
    },
    /// A pixel log.
    #[error(transparent)]
    Log(Box<CsvError>),
    /// An input or output path, or the output itself.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Writing the track.
    #[error(transparent)]
    Write(#[from] std::io::Error),
    /// The reconstruction.
    #[error(transparent)]
    Track(Box<TrackError>),
    /// The sync refinement.
    #[error(transparent)]
    Refine(Box<RefineSyncError>),
    /// `--strict-rig`, and a camera's grid disagrees with the rig file.
    #[error("{} (refused by --strict-rig)", .0.join("; "))]
    StrictRig(Vec<String>),
}

impl From<RigFileError> for TrackJobError {
    fn from(e: RigFileError) -> Self {
        TrackJobError::Rig(Box::new(e))
    }
}

impl From<CsvError> for TrackJobError {
    fn from(e: CsvError) -> Self {
        TrackJobError::Log(Box::new(e))
    }
}

impl From<TrackError> for TrackJobError {
    fn from(e: TrackError) -> Self {
        TrackJobError::Track(Box::new(e))
    }
}

impl From<RefineSyncError> for TrackJobError {
    fn from(e: RefineSyncError) -> Self {
        TrackJobError::Refine(Box::new(e))
    }
}

impl crate::error::InputFault for TrackJobError {
    fn is_input_fault(&self) -> bool {
        match self {
            TrackJobError::Output(e) => e.is_input_fault(),
            TrackJobError::Write(_) => false,
            TrackJobError::Track(e) => e.is_input_fault(),
            TrackJobError::Refine(e) => e.is_input_fault(),
            _ => true,
        }
    }
}

fn invalid(msg: impl Into<String>) -> TrackJobError {
    TrackJobError::Invalid(msg.into())
}

/// A checked track run, its calibration loaded.
#[derive(Debug)]
pub struct TrackJob {
    /// The rig.
    pub rig: Rig,
    /// Camera maps.
    pub grids: [GridMapper; 2],
    /// Pixel logs.
    pub logs: [PathBuf; 2],
    /// The pixel logs' convention (None: each log's own).
    pub log_convention: Option<PixelConvention>,
    /// Track settings.
    pub config: TrackConfig,
    /// Grid files (named in warnings).
    pub grid_paths: [PathBuf; 2],
    /// Output file, or stdout.
    pub output: Option<PathBuf>,
    /// Refine sync2 from the ray miss before building the track.
    pub refine_sync: bool,
    /// Each camera's resection against the rig file.
    pub resections: [ResectionCheck; 2],
    /// Both pixel logs in memory, once the refinement or the health block
    /// has read them ([`TrackJob::read_logs`]); the track itself streams.
    held_logs: std::cell::OnceCell<[Vec<PixelObs>; 2]>,
}

/// Load and check a camera's grid file, and fit the lens model of camera
/// `camera` (1 or 2) of `rig`.
pub fn load_grid(path: &Path, rig: &Rig, camera: u8) -> Result<GridMapper, TrackJobError> {
    let dots = read_grid_dots(path)?;
    let centre = if camera == 1 {
        rig.camera1_rig_m
    } else {
        rig.camera2_rig_m
    };
    GridMapper::build_for_camera(&dots, centre, rig.grid_distance_m).map_err(|source| {
        TrackJobError::Grid {
            path: path.to_path_buf(),
            source,
        }
    })
}

/// Warnings about a camera's lens model for a run in `mode`: none fitted,
/// or one whose residual at the dots is far above the local map's.
pub fn lens_warnings(grid: &GridMapper, path: &Path, mode: MapMode) -> Option<String> {
    if !matches!(mode, MapMode::Hybrid | MapMode::Lens) {
        return None;
    }
    match grid.lens() {
        Err(e) => Some(format!(
            "{}: {e}; pixels outside the grid cells use the global homography",
            path.display()
        )),
        Ok(l) if !grid.lens_trusted() => Some(format!(
            "{}: the lens model is not trusted: its residual at the dots, {:.3} mm RMS, is more than {} times the local map's leave-one-out {:.3} mm; rows outside the grid are less accurate than inside",
            path.display(),
            l.dot_rms_mm,
            UNTRUSTED_LENS_RATIO,
            grid.report().loo_rms_mm
        )),
        Ok(_) => None,
    }
}

impl TrackJob {
    /// Check the settings, the paths (no output is an input) and load the
    /// calibration.
    pub fn load(s: &TrackSettings) -> Result<TrackJob, TrackJobError> {
        if s.stride == 0 {
            return Err(invalid("--stride must be at least 1"));
        }
        if let Some(p) = s.pixel_sigma_px {
            if !(p.is_finite() && p > 0.0) {
                return Err(invalid(format!(
                    "--pixel-sigma {p}: must be a finite number of pixels greater than zero"
                )));
            }
        }
        let rig = read_rig_source(&s.rig)?;
        if s.method == Method::Thesis && !rig.is_canonical() {
            return Err(invalid(format!(
                "{}: --method thesis needs the canonical rig (camera 1 at the origin, camera 2 at (d, 0, 0)); use --method midpoint",
                s.rig
            )));
        }
        let config = TrackConfig {
            sync1: s.sync[0],
            sync2: s.sync[1],
            stride: s.stride,
            method: s.method,
            map_mode: s.map_mode,
            pixel_sigma_px: s.pixel_sigma_px,
            sync_sigma_frames: s.sync_sigma_frames,
        };
        check_syncs(&config).map_err(|e| invalid(format!("--{e}")))?;
        let mut plan = PathPlan::new();
        plan.read_source(&s.rig);
        for input in s.grids.iter().chain(&s.logs) {
            plan.read(input);
        }
        plan.write(s.output.as_ref()).check()?;
        let grids = [
            load_grid(&s.grids[0], &rig, 1)?,
            load_grid(&s.grids[1], &rig, 2)?,
        ];
        if s.map_mode == MapMode::Lens {
            for (g, path) in grids.iter().zip(&s.grids) {
                if let Err(e) = g.lens() {
                    return Err(invalid(format!("{}: --mapping lens: {e}", path.display())));
                }
            }
        }
        let resections = check_rig(&rig, [&grids[0], &grids[1]]);
        let disagree: Vec<String> = resections.iter().filter_map(|c| c.warning()).collect();
        if s.strict_rig && !disagree.is_empty() {
            return Err(TrackJobError::StrictRig(disagree));
        }
        Ok(TrackJob {
            resections,
            rig,
            grids,
            logs: s.logs.clone(),
            log_convention: s.log_convention,
            config,
            grid_paths: s.grids.clone(),
            output: s.output.clone(),
            refine_sync: s.refine_sync,
            held_logs: std::cell::OnceCell::new(),
        })
    }

    /// Camera `k + 1`'s pixel log, read in its convention.
    fn open_log(&self, k: usize) -> Result<PixelLogReader<impl std::io::BufRead>, CsvError> {
        PixelLogReader::open(&self.logs[k])?.with_convention(self.log_convention)
    }

    /// Both pixel logs in memory, read on the first call (in the logs'
    /// convention) and held for the next.
    ///
    /// # Errors
    /// A pixel log that cannot be read.
    pub fn read_logs(&self) -> Result<&[Vec<PixelObs>; 2], CsvError> {
        if let Some(logs) = self.held_logs.get() {
            return Ok(logs);
        }
        let logs = [
            collect_obs(self.open_log(0)?)?,
            collect_obs(self.open_log(1)?)?,
        ];
        Ok(self.held_logs.get_or_init(|| logs))
    }

    /// Camera 2's sync refined from both logs ([`TrackJob::read_logs`]).
    pub fn refine(&self) -> Result<RefinedSync, TrackJobError> {
        let logs = self.read_logs()?;
        Ok(refine_sync2(
            &self.rig,
            [&self.grids[0], &self.grids[1]],
            [&logs[0], &logs[1]],
            [&self.logs[0], &self.logs[1]],
            &self.config,
        )?)
    }

    /// Refine camera 2's sync and set it in the config, with its
    /// uncertainty unless one was given.
    pub fn apply_refined_sync(&mut self) -> Result<RefinedSync, TrackJobError> {
        let r = self.refine()?;
        self.config.sync2 = r.sync2;
        if self.config.sync_sigma_frames.is_none() {
            self.config.sync_sigma_frames = Some(r.sigma_frames);
        }
        Ok(r)
    }

    /// Build the track and write it; returns the summary.
    pub fn execute(&self) -> Result<TrackSummary, TrackJobError> {
        let (log1, log2) = (self.open_log(0)?, self.open_log(1)?);
        let mut out = Output::create(self.output.as_deref())?;
        write_track_header(out.writer(), true)?;
        let summary = build_track(
            &self.rig,
            [&self.grids[0], &self.grids[1]],
            log1,
            log2,
            &self.config,
            &mut |row| write_track_row(out.writer(), row),
        )?;
        out.finish()?;
        Ok(summary)
    }

    /// Refine the sync when the settings ask for it, then build and write
    /// the track; the summary carries the refinement.
    pub fn run(&mut self) -> Result<TrackSummary, TrackJobError> {
        let refined = if self.refine_sync {
            Some(self.apply_refined_sync()?)
        } else {
            None
        };
        let summary = self.execute()?;
        Ok(TrackSummary {
            refined_sync: refined,
            ..summary
        })
    }

    /// The resection warnings of both cameras (the rig file against the
    /// grids, [`super::rig_check`]).
    pub fn rig_warnings(&self) -> Vec<String> {
        self.resections.iter().filter_map(|c| c.warning()).collect()
    }

    /// The lens warnings of both cameras for this run's map.
    pub fn lens_warnings(&self) -> Vec<String> {
        self.grids
            .iter()
            .zip(&self.grid_paths)
            .filter_map(|(g, path)| lens_warnings(g, path, self.config.map_mode))
            .collect()
    }

    /// The models, defaults and uncertainty model of the run.
    pub fn describe(&self) -> String {
        let pixel = match self.config.pixel_sigma_px {
            Some(s) => format!("{s} px (--pixel-sigma)"),
            None => "each log's sigma_px column where present".into(),
        };
        let sync = match self.config.sync_sigma_frames {
            Some(s) if s > 0.0 => format!("{s:.4} frame along camera 2's image motion"),
            _ => "none (syncs taken as exact)".into(),
        };
        format!(
            "{}\n  uncertainty: pixel sigma {pixel}; sync2 sigma {sync}; first-order propagation through the maps and the triangulation",
            self.describe_models()
        )
    }

    /// The models and settings of the run, one line.
    fn describe_models(&self) -> String {
        format!(
            "track: method {}, mapping {}, stride {}, sync1 {}, sync2 {}, {} Hz",
            self.config.method.name(),
            match self.config.map_mode {
                MapMode::Hybrid => "hybrid (per grid cell, lens model outside)",
                MapMode::Local => "local (per grid cell, global homography outside)",
                MapMode::Global => "global homography",
                MapMode::Lens => "lens model",
            },
            self.config.stride,
            show_sync(self.config.sync1),
            show_sync(self.config.sync2),
            self.rig.frame_rate_hz
        )
    }
}
