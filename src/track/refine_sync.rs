//! Camera 2's fractional sync frame estimated from the data (`track
//! --refine-sync`, docs/design.md §13).
//!
//! When camera 2's pixel is taken at the wrong instant, its ray misses camera
//! 1's by the object's motion across the epipolar plane. The refined sync is
//! the `sync2` that minimises `f(s) = mean_i miss_i(s)^2` over the track,
//! both cameras' logs smoothed by local fits ([`super::smooth_track`]) and
//! camera 2's interpolated at camera 1's instants (`track::sync_miss`):
//!
//! 1. the rows of the search are the camera-1 frames that can be paired at
//!    every `s` in `sync2 ± SEARCH_HALF_WIDTH_FRAMES` (so `f` is continuous
//!    in `s`); `f` on a grid of [`COARSE_STEP_FRAMES`];
//! 2. the rows of the estimate are those that pair over
//!    [`FINE_HALF_WIDTH_FRAMES`] around the best grid point (near the ends
//!    of the logs more rows than the whole search keeps), and a
//!    golden-section search around it down to [`REFINE_TOLERANCE_FRAMES`]
//!    gives `s*`;
//! 3. its uncertainty is the pixel noise propagated linearly through the
//!    smoothing and the minimum (`track::sync_miss`), with `f''(s*)` by a
//!    central difference of step [`CURVATURE_STEP_FRAMES`]. The noise per
//!    axis is the track's own pixel sigma ([`PixelSigmaSource`]):
//!    `--pixel-sigma` when given, else the RMS of the log's `sigma_px`
//!    column, else the camera's leave-one-out scatter about local quartics
//!    ([`crate::pixel_log::estimate_pixel_noise`]).
//!    Raw rows would give `sigma_n / sqrt(sum a_i^2)` from the curvature
//!    (`miss_i = a_i (s - s_true) + n_i`), but smoothing shrinks the
//!    residuals and correlates them, so that formula would understate it.
//!
//! It refuses a track with fewer than [`MIN_REFINE_ROWS`] rows, one whose
//! camera-2 pixel moves less than [`MIN_IMAGE_SPEED_PX_PER_FRAME`] (median),
//! one whose minimum sits at the edge of the search, and one whose
//! uncertainty exceeds [`MAX_SYNC_SIGMA_FRAMES`] (motion along the epipolar
//! lines leaves the miss blind to the offset; also when no pixel noise can
//! be estimated). No thesis equation: the study's cameras were paired by
//! whole frames. The logs are held in memory (bounded by the reader's input
//! bounds); building the track with the result is the caller's.

use super::sync_miss::Miss;
use super::{check_syncs, TrackConfig, TrackError, TrackSummary};
use crate::gridmap::GridMapper;
use crate::io::CsvError;
use crate::pixel_log::{estimate_pixel_noise, stated_sigma_rms, PixelLogReader, PixelObs};
use crate::rig::Rig;
use crate::stats::median;
use crate::track::PairKind;
use std::io::BufRead;
use std::path::PathBuf;
use thiserror::Error;

/// Half-width of the search around the given `sync2`, frames.
pub const SEARCH_HALF_WIDTH_FRAMES: f64 = 1.0;
/// Step of the coarse grid of the search, frames.
pub const COARSE_STEP_FRAMES: f64 = 0.05;
/// Half-width of the syncs over which the rows of the estimate must pair,
/// around the best grid point, frames (the golden-section bracket and the
/// curvature's steps stay inside it).
pub const FINE_HALF_WIDTH_FRAMES: f64 = 2.0 * COARSE_STEP_FRAMES;
/// Steps over which those rows are checked, per half-width.
const FINE_CHECK_STEPS: usize = 10;
/// Width of the final golden-section bracket, frames.
pub const REFINE_TOLERANCE_FRAMES: f64 = 0.001;
/// Step of the central difference for the curvature, frames.
pub const CURVATURE_STEP_FRAMES: f64 = 0.02;
/// Fewest rows the miss is taken over.
pub const MIN_REFINE_ROWS: usize = 6;
/// Slowest median camera-2 image speed, px per frame, at which the offset
/// is sought (below it a fraction of a frame moves the pixel by less than
/// the detector's noise).
pub const MIN_IMAGE_SPEED_PX_PER_FRAME: f64 = 1.0;
/// Largest accepted uncertainty of the refined sync, frames.
pub const MAX_SYNC_SIGMA_FRAMES: f64 = 0.05;

/// A refined camera-2 sync.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefinedSync {
    /// The `sync2` the search started from, frames.
    pub start_sync2: f64,
    /// The refined `sync2`, frames.
    pub sync2: f64,
    /// Its standard uncertainty, frames (propagated pixel noise, see the
    /// module).
    pub sigma_frames: f64,
    /// The per-axis pixel noise of each camera propagated, px.
    pub pixel_sigma_px: [f64; 2],
    /// Where each camera's noise came from.
    pub pixel_sigma_source: [PixelSigmaSource; 2],
    /// RMS ray miss of the smoothed logs at the start, mm, over the rows
    /// of the search.
    pub miss_before_mm: f64,
    /// The same at the refined sync, mm.
    pub miss_after_mm: f64,
    /// Rows of the search.
    pub search_rows: usize,
    /// Rows of the estimate.
    pub rows: usize,
    /// The information bound on the sync from those rows and that pixel
    /// noise, frames (no unbiased estimator from them does better).
    pub bound_frames: f64,
}

/// Where the refinement's pixel noise for a camera came from: the first
/// of these that the run has, as the track's own 3D sigmas take it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PixelSigmaSource {
    /// `--pixel-sigma`.
    Given,
    /// The RMS of the log's `sigma_px` column.
    LogColumn,
    /// The log's leave-one-out scatter about local quartics.
    Scatter,
}

impl PixelSigmaSource {
    /// Its words in the refinement's line.
    pub fn describe(self) -> &'static str {
        match self {
            PixelSigmaSource::Given => "--pixel-sigma",
            PixelSigmaSource::LogColumn => "the sigma_px column",
            PixelSigmaSource::Scatter => "scatter about local quartics",
        }
    }
}

/// The pixel noise of camera log `obs` for the refinement, px, and its
/// source; NaN when the log neither states one nor has the frames to
/// estimate it.
fn find_pixel_sigma(obs: &[PixelObs], given: Option<f64>) -> (f64, PixelSigmaSource) {
    if let Some(s) = given {
        return (s, PixelSigmaSource::Given);
    }
    if let Some(s) = stated_sigma_rms(obs) {
        return (s, PixelSigmaSource::LogColumn);
    }
    (
        estimate_pixel_noise(obs).unwrap_or(f64::NAN),
        PixelSigmaSource::Scatter,
    )
}

/// Why the sync could not be refined.
#[derive(Debug, Error)]
pub enum RefineSyncError {
    /// Building a pair failed.
    #[error(transparent)]
    Track(#[from] TrackError),
    /// Too few rows.
    #[error("cannot refine sync2: only {rows} camera-1 frames can be paired over sync2 {start:.3} ± {SEARCH_HALF_WIDTH_FRAMES} (need {MIN_REFINE_ROWS}): the track is too short")]
    TooShort {
        /// Rows found.
        rows: usize,
        /// Start sync2.
        start: f64,
    },
    /// The object barely moves in camera 2's image.
    #[error("cannot refine sync2: camera 2's pixel moves {speed:.3} px per frame (median; need {MIN_IMAGE_SPEED_PX_PER_FRAME}): the track is too slow for a fraction of a frame to matter")]
    TooSlow {
        /// Median image speed, px per frame.
        speed: f64,
    },
    /// The best offset is at the edge of the search.
    #[error("cannot refine sync2: the smallest ray miss ({miss_mm:.3} mm RMS) is at sync2 {at:.3}, the edge of the search {start:.3} ± {SEARCH_HALF_WIDTH_FRAMES}: check the whole-frame syncs")]
    AtEdge {
        /// Where.
        at: f64,
        /// Start sync2.
        start: f64,
        /// RMS miss there, mm.
        miss_mm: f64,
    },
    /// The miss hardly depends on the offset.
    #[error("cannot refine sync2: the ray miss hardly changes with it (uncertainty {sigma:.4} frames at {at:.3} over {rows} rows; at most {MAX_SYNC_SIGMA_FRAMES}): the motion runs along the epipolar lines or is too slow")]
    Flat {
        /// Best sync2.
        at: f64,
        /// Its uncertainty (infinite for a curve that does not bend up).
        sigma: f64,
        /// Rows.
        rows: usize,
    },
}

impl crate::error::InputFault for RefineSyncError {
    /// Every refusal is the input's; a failed pair is judged as in `track`.
    fn is_input_fault(&self) -> bool {
        match self {
            crate::track::refine_sync::RefineSyncError::Track(e) => e.is_input_fault(),
            _ => true,
        }
    }
}

/// Read a whole pixel log into memory.
pub fn collect_obs<R: BufRead>(mut log: PixelLogReader<R>) -> Result<Vec<PixelObs>, CsvError> {
    let mut obs = Vec::new();
    while let Some(o) = log.next_obs()? {
        obs.push(o);
    }
    Ok(obs)
}

/// Median distance, px, between consecutive frames of a log.
fn median_image_speed(obs: &[PixelObs]) -> Option<f64> {
    let mut steps: Vec<f64> = obs
        .windows(2)
        .filter(|w| w[0].frame.checked_add(1) == Some(w[1].frame))
        .map(|w| (w[1].u_px - w[0].u_px).hypot(w[1].v_px - w[0].v_px))
        .collect();
    median(&mut steps)
}

/// Refine camera 2's sync of `cfg` from in-memory logs (see the module).
pub fn refine_sync2(
    rig: &Rig,
    grids: [&GridMapper; 2],
    logs: [&[PixelObs]; 2],
    paths: [&PathBuf; 2],
    cfg: &TrackConfig,
) -> Result<RefinedSync, RefineSyncError> {
    check_syncs(cfg)?;
    let start = cfg.sync2;
    let steps = (2.0 * SEARCH_HALF_WIDTH_FRAMES / COARSE_STEP_FRAMES).round() as i64;
    let grid: Vec<f64> = (0..=steps)
        .map(|j| start - SEARCH_HALF_WIDTH_FRAMES + j as f64 * COARSE_STEP_FRAMES)
        .collect();
    let mut miss = Miss::new(rig, grids, paths, cfg, logs);
    let search_rows = miss.select_rows(&grid);
    if search_rows < MIN_REFINE_ROWS {
        return Err(RefineSyncError::TooShort {
            rows: search_rows,
            start,
        });
    }
    let speed = median_image_speed(logs[1]).unwrap_or(0.0);
    if speed < MIN_IMAGE_SPEED_PX_PER_FRAME {
        return Err(RefineSyncError::TooSlow { speed });
    }
    let mut best = (0usize, f64::INFINITY);
    let mut values = Vec::with_capacity(grid.len());
    for (j, s) in grid.iter().enumerate() {
        let f = miss.at(*s)?;
        values.push(f);
        if f < best.1 {
            best = (j, f);
        }
    }
    if best.0 == 0 || best.0 == grid.len() - 1 {
        return Err(RefineSyncError::AtEdge {
            at: grid[best.0],
            start,
            miss_mm: best.1.sqrt(),
        });
    }
    let miss_before = values[grid.len() / 2];
    let (lo, hi) = (grid[best.0 - 1], grid[best.0 + 1]);
    let fine: Vec<f64> = (0..=2 * FINE_CHECK_STEPS)
        .map(|j| {
            grid[best.0] - FINE_HALF_WIDTH_FRAMES
                + j as f64 * FINE_HALF_WIDTH_FRAMES / FINE_CHECK_STEPS as f64
        })
        .collect();
    let search = miss.snapshot_rows();
    let n = miss.select_rows(&fine);
    let s_best = golden_section(&miss, lo, hi)?;
    let f_best = miss.at(s_best)?;
    let h = CURVATURE_STEP_FRAMES;
    let curvature = (miss.at(s_best + h)? - 2.0 * f_best + miss.at(s_best - h)?) / (h * h);
    let found = [0, 1].map(|c| find_pixel_sigma(logs[c], cfg.pixel_sigma_px));
    let pixel_sigma = found.map(|f| f.0);
    let sigma = if curvature > 0.0 {
        miss.propagate_sigma(s_best, curvature, pixel_sigma)?
    } else {
        f64::INFINITY
    };
    // NaN (a flat curve with no miss, no noise estimate) is refused as well.
    if sigma.is_nan() || sigma > MAX_SYNC_SIGMA_FRAMES {
        return Err(RefineSyncError::Flat {
            at: s_best,
            sigma,
            rows: n,
        });
    }
    let bound_frames = miss.compute_information_bound(s_best, pixel_sigma)?;
    miss.restore_rows(search);
    Ok(RefinedSync {
        start_sync2: start,
        sync2: s_best,
        sigma_frames: sigma,
        pixel_sigma_px: pixel_sigma,
        pixel_sigma_source: found.map(|f| f.1),
        miss_before_mm: miss_before.sqrt(),
        miss_after_mm: miss.at(s_best)?.sqrt(),
        search_rows,
        rows: n,
        bound_frames,
    })
}

/// Golden-section minimum of the miss in `[lo, hi]`, to
/// [`REFINE_TOLERANCE_FRAMES`].
fn golden_section(miss: &Miss, mut lo: f64, mut hi: f64) -> Result<f64, TrackError> {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (hi - r * (hi - lo), lo + r * (hi - lo));
    let (mut fa, mut fb) = (miss.at(a)?, miss.at(b)?);
    while hi - lo > REFINE_TOLERANCE_FRAMES / 2.0 {
        if fa < fb {
            hi = b;
            (b, fb) = (a, fa);
            a = hi - r * (hi - lo);
            fa = miss.at(a)?;
        } else {
            lo = a;
            (a, fa) = (b, fb);
            b = lo + r * (hi - lo);
            fb = miss.at(b)?;
        }
    }
    Ok(0.5 * (lo + hi))
}

impl RefinedSync {
    /// The line `track --refine-sync` prints, then the miss before and after.
    pub fn describe(&self) -> String {
        format!(
            "refined sync2 {:.3} ± {:.4}\n  ray miss RMS {:.3} mm at sync2 {} -> {:.3} mm at {:.3} (smoothed logs, {} rows, search ± {} frame); estimate over {} rows, sigma from pixel noise {} (the smoothing's bias is not in it: docs/design.md §13)",
            self.sync2,
            self.sigma_frames,
            self.miss_before_mm,
            super::show_sync(self.start_sync2),
            self.miss_after_mm,
            self.sync2,
            self.search_rows,
            SEARCH_HALF_WIDTH_FRAMES,
            self.rows,
            self.describe_pixel_sigma()
        )
    }

    /// `0.200, 0.200 px (--pixel-sigma)`, or each camera's source apart
    /// when they differ.
    fn describe_pixel_sigma(&self) -> String {
        let [s1, s2] = self.pixel_sigma_px;
        let [k1, k2] = self.pixel_sigma_source;
        if k1 == k2 {
            format!("{s1:.3}, {s2:.3} px ({})", k1.describe())
        } else {
            format!(
                "{s1:.3} px ({}), {s2:.3} px ({})",
                k1.describe(),
                k2.describe()
            )
        }
    }
}

impl TrackSummary {
    /// How the rows were paired, for [`TrackSummary::describe`] (empty when
    /// every row was an exact whole-frame pair).
    pub(super) fn describe_pairing(&self) -> String {
        if self.rows_by_pairing[1..].iter().all(|n| *n == 0) {
            return String::new();
        }
        format!(
            "\n  pairing: camera 2 interpolated at camera-1 instants: {} (camera-1 frames without 3 consecutive camera-2 frames around their instant are dropped)",
            self.pairing_counts()
        )
    }

    /// Rows by how they were paired: `N exact, N cubic, N quadratic`.
    pub fn pairing_counts(&self) -> String {
        let kinds: Vec<String> = PairKind::ALL
            .iter()
            .zip(self.rows_by_pairing)
            .map(|(k, n)| format!("{n} {}", k.name()))
            .collect();
        kinds.join(", ")
    }
}
