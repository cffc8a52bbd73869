//! Pixel logs of two cameras to one 3D track in the vortex frame (study
//! section 2.1.1-2.1.2, docs/design.md §3).
//!
//! Frames are paired by the sync frames: camera-1 frame `f` pairs with
//! camera-2 frame `f - sync1 + sync2`. Time zero is the first paired frame;
//! with a stride `K` only every `K`-th frame from there is kept (the study
//! used every 5th). Each kept pair is mapped to grid coordinates
//! ([`crate::gridmap`]), triangulated ([`crate::triangulate`]), moved to the
//! vortex frame ([`crate::rig::Rig::rig_to_vortex`]) and given a velocity by
//! central differences ([`velocity`]).
//!
//! With a fractional sync (not genlocked cameras, §13) camera 2's pixel is
//! interpolated at camera 1's instants ([`interpolate`]); [`refine_sync`]
//! estimates camera 2's fractional sync from the ray miss of both logs
//! smoothed ([`smooth_track`]).
//!
//! Both logs are streamed: memory does not grow with the number of frames.
//! [`miss_check`] sets a finished track's ray miss against its grids'
//! residuals; [`rig_check`] sets each camera's resected centre against the
//! rig file, and [`health`] gathers both, and more, into the rig-health
//! block. Rows go to a caller's sink; writing files is left to callers.

pub mod health;
pub mod interpolate;
pub mod job;
pub mod miss_check;
pub mod pairing;
pub mod refine_sync;
pub mod rig_check;
pub mod smooth_track;
mod sync_miss;
pub mod track_csv;
pub mod velocity;

pub use track_csv::{
    read_track_points, write_track_header, write_track_row, PairKind, PointSigma, StereoCols,
    TrackPoint, TrackRow,
};

use crate::gridmap::{GridError, GridMapper, MapMode};
use crate::io::CsvError;
use crate::pixel_log::PixelLogReader;

use crate::rig::Rig;
use crate::triangulate::uncertainty::{
    grid_covariance_m2, point_covariance_m2, sync_covariance_px2,
};
use crate::triangulate::{triangulate, GridHit, Method, TriangulateError};
use crate::value_text::show_value;
use nalgebra::Matrix2;
use pairing::{Pair, PairSource};
use refine_sync::RefinedSync;
use std::io::BufRead;
use std::path::PathBuf;
use thiserror::Error;
use velocity::VelocityWindow;

/// How to build a track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackConfig {
    /// Camera-1 frame where the sync light goes off (fractional allowed).
    pub sync1: f64,
    /// Camera-2 frame where the sync light goes off (fractional allowed).
    pub sync2: f64,
    /// Keep every `stride`-th paired frame (1 = all).
    pub stride: u32,
    /// Triangulation method.
    pub method: Method,
    /// Pixel-to-grid map.
    pub map_mode: MapMode,
    /// Pixel uncertainty of both cameras, px per axis; None: each log's
    /// `sigma_px` column where present, else no uncertainty columns.
    pub pixel_sigma_px: Option<f64>,
    /// Standard uncertainty of camera 2's sync relative to camera 1's,
    /// frames (e.g. a refined sync's); None or 0: the syncs are taken as
    /// exact. It adds `sigma^2 v v^T` to camera 2's pixel covariance, `v`
    /// its image velocity ([`crate::triangulate::uncertainty::sync_covariance_px2`]).
    pub sync_sigma_frames: Option<f64>,
}

/// Counts and figures of a finished track.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrackSummary {
    /// Rows written.
    pub rows: usize,
    /// Frames seen by both cameras (before the stride).
    pub paired: usize,
    /// Camera-1 frames with no camera-2 partner.
    pub only_camera1: usize,
    /// Camera-2 frames with no camera-1 partner.
    pub only_camera2: usize,
    /// Paired frames left out by the stride.
    pub skipped_by_stride: usize,
    /// Rows whose previous frame at the stride is missing.
    pub gaps: usize,
    /// Rows with a pixel outside its camera's grid cells.
    pub outside_grid: usize,
    /// Mean ray miss distance, mm.
    pub miss_mean_mm: f64,
    /// Largest ray miss distance, mm.
    pub miss_max_mm: f64,
    /// Largest |z1 - z2| of the closed form, mm (thesis method only).
    pub z_spread_max_mm: Option<f64>,
    /// Rows by how they were paired, in [`crate::track::PairKind::ALL`] order.
    pub rows_by_pairing: [usize; 3],
    /// Camera 2's sync as refined from the ray miss (set by the caller that
    /// refined it), with its uncertainty.
    pub refined_sync: Option<RefinedSync>,
}

/// Largest |sync frame| accepted (frame numbers are whole `i64`s; this
/// keeps `f - sync1 + sync2` exact in `f64`).
pub const MAX_SYNC_FRAME: f64 = 1e12;

/// Largest sync uncertainty accepted, frames (the refinement's search
/// half-width: beyond it the pairing itself is in doubt).
pub const MAX_SYNC_SIGMA_FRAMES: f64 = 1.0;

/// Why a track could not be built.
#[derive(Debug, Error)]
pub enum TrackError {
    /// A pixel log is malformed.
    #[error(transparent)]
    Log(#[from] CsvError),
    /// A pixel could not be mapped to the grid.
    #[error("{path}:{line}: camera {camera}, frame {frame}")]
    Map {
        /// The log file.
        path: PathBuf,
        /// 1-based line in it.
        line: usize,
        /// 1 or 2.
        camera: u8,
        /// The camera's frame number.
        frame: i64,
        /// Cause.
        source: GridError,
    },
    /// Two rays gave no point.
    #[error("camera-1 frame {frame1} ({path1} line {line1}) with camera-2 frame {frame2} ({path2} line {line2})")]
    Triangulate {
        /// Camera-1 frame.
        frame1: i64,
        /// Camera-2 frame.
        frame2: i64,
        /// Camera-1 log.
        path1: PathBuf,
        /// Camera-2 log.
        path2: PathBuf,
        /// Line in the camera-1 log.
        line1: usize,
        /// Line in the camera-2 log.
        line2: usize,
        /// Cause.
        source: TriangulateError,
    },
    /// The logs share no frame after syncing.
    #[error("no frame is seen by both cameras with sync1 = {}, sync2 = {} ({frames1} camera-1 and {frames2} camera-2 detections): check the sync frames", show_value(*sync1), show_value(*sync2))]
    NoPairs {
        /// Sync frame of camera 1.
        sync1: f64,
        /// Sync frame of camera 2.
        sync2: f64,
        /// Camera-1 detections.
        frames1: usize,
        /// Camera-2 detections.
        frames2: usize,
    },
    /// A stride of zero.
    #[error("stride must be at least 1, got {0}")]
    Stride(u32),
    /// A sync frame that is not finite or too large.
    #[error("{which} = {} is out of range: must be finite, |sync| <= {}", show_value(*value), show_value(MAX_SYNC_FRAME))]
    Sync {
        /// `sync1` or `sync2`.
        which: &'static str,
        /// The value.
        value: f64,
    },
    /// A sync uncertainty that is not a number of frames in range.
    #[error("sync-sigma {} is out of range: must be a number of frames from 0 to {}", show_value(*.0), show_value(MAX_SYNC_SIGMA_FRAMES))]
    SyncSigma(f64),
    /// Camera-1 frames further apart than a frame number holds.
    #[error("camera-1 frames {first} and {frame} are further apart than a frame number holds ({}): renumber the logs", i64::MAX)]
    FrameSpan {
        /// The first paired frame.
        first: i64,
        /// The frame that is too far from it.
        frame: i64,
    },
    /// The sink failed (e.g. the output could not be written).
    #[error("writing the track")]
    Write(#[from] std::io::Error),
}

impl crate::error::InputFault for TrackError {
    /// Every track fault is the input's, except a failed write.
    fn is_input_fault(&self) -> bool {
        !matches!(self, crate::track::TrackError::Write(_))
    }
}

/// Build a track from two streamed pixel logs, passing each row to `sink`.
pub fn build_track<R1: BufRead, R2: BufRead>(
    rig: &Rig,
    grids: [&GridMapper; 2],
    log1: PixelLogReader<R1>,
    log2: PixelLogReader<R2>,
    cfg: &TrackConfig,
    sink: &mut dyn FnMut(&TrackRow) -> std::io::Result<()>,
) -> Result<TrackSummary, TrackError> {
    if cfg.stride == 0 {
        return Err(TrackError::Stride(0));
    }
    check_syncs(cfg)?;
    let (path1, path2) = (log1.path().to_path_buf(), log2.path().to_path_buf());
    let want_velocity = cfg.sync_sigma_frames.is_some_and(|s| s > 0.0);
    let mut pairing = PairSource::new(log1, log2, cfg.sync1, cfg.sync2, want_velocity);
    let mut window = VelocityWindow::default();
    let mut s = TrackSummary::default();
    let mut miss_sum_mm = 0.0;
    let mut first_key: Option<i64> = None;
    let mut last_kept: Option<i64> = None;
    while let Some(pair) = pairing.next_pair()? {
        s.paired += 1;
        let k0 = *first_key.get_or_insert(pair.key);
        let offset = pair.key.checked_sub(k0).ok_or(TrackError::FrameSpan {
            first: k0,
            frame: pair.key,
        })?;
        if offset % i64::from(cfg.stride) != 0 {
            s.skipped_by_stride += 1;
            continue;
        }
        // Frames increase, so the step from the last kept one fits when the
        // offset from the first does.
        let gap_before =
            last_kept.is_some_and(|k| pair.key.saturating_sub(k) > i64::from(cfg.stride));
        last_kept = Some(pair.key);
        let (point, stereo) = reconstruct(rig, grids, cfg, &pair, gap_before, [&path1, &path2])?;
        s.gaps += usize::from(gap_before);
        s.outside_grid += usize::from(stereo.outside_grid);
        s.rows_by_pairing[pair.kind as usize] += 1;
        miss_sum_mm += stereo.miss_mm;
        s.miss_max_mm = s.miss_max_mm.max(stereo.miss_mm);
        if let Some(z) = stereo.z_spread_mm {
            s.z_spread_max_mm = Some(s.z_spread_max_mm.unwrap_or(0.0).max(z.abs()));
        }
        let time_s = offset as f64 / rig.frame_rate_hz;
        if let Some(row) = window.push(time_s, Some(pair.obs1.frame), point.into(), Some(stereo)) {
            sink(&row)?;
            s.rows += 1;
        }
    }
    if let Some(row) = window.finish() {
        sink(&row)?;
        s.rows += 1;
    }
    let counts = pairing.counts();
    s.only_camera1 = counts.only1;
    s.only_camera2 = counts.only2;
    if s.paired == 0 {
        return Err(TrackError::NoPairs {
            sync1: cfg.sync1,
            sync2: cfg.sync2,
            frames1: counts.seen1,
            frames2: counts.seen2,
        });
    }
    let kept = s.paired - s.skipped_by_stride;
    s.miss_mean_mm = miss_sum_mm / kept as f64;
    Ok(s)
}

/// Check that both syncs are finite and within [`MAX_SYNC_FRAME`], and
/// the sync uncertainty within `0..=`[`MAX_SYNC_SIGMA_FRAMES`].
pub fn check_syncs(cfg: &TrackConfig) -> Result<(), TrackError> {
    for (which, value) in [("sync1", cfg.sync1), ("sync2", cfg.sync2)] {
        if !(value.is_finite() && value.abs() <= MAX_SYNC_FRAME) {
            return Err(TrackError::Sync { which, value });
        }
    }
    match cfg.sync_sigma_frames {
        Some(s) if !(0.0..=MAX_SYNC_SIGMA_FRAMES).contains(&s) => Err(TrackError::SyncSigma(s)),
        _ => Ok(()),
    }
}

/// A sync frame as summaries show it: whole frames as integers, fractional
/// ones to 0.0001 frame.
pub fn show_sync(v: f64) -> String {
    if v.fract() == 0.0 {
        show_value(v).to_string()
    } else {
        format!("{v:.4}")
    }
}

/// One pair mapped, triangulated and moved to the vortex frame.
pub(crate) fn reconstruct(
    rig: &Rig,
    grids: [&GridMapper; 2],
    cfg: &TrackConfig,
    pair: &Pair,
    gap_before: bool,
    paths: [&PathBuf; 2],
) -> Result<([f64; 3], StereoCols), TrackError> {
    // Each pixel is mapped once; with a pixel sigma for both cameras the
    // map's Jacobian comes with it.
    let sigmas = [&pair.obs1, &pair.obs2].map(|o| cfg.pixel_sigma_px.or(o.sigma_px));
    let with_jacobian = sigmas.iter().all(Option::is_some);
    let map = |camera: u8, grid: &GridMapper, o: &crate::pixel_log::PixelObs| {
        let mapped = if with_jacobian {
            grid.map_with_jacobian(cfg.map_mode, o.u_px, o.v_px)
                .map(|(p, j)| (p, Some(j)))
        } else {
            grid.map(cfg.map_mode, o.u_px, o.v_px).map(|p| (p, None))
        };
        mapped.map_err(|source| TrackError::Map {
            path: paths[usize::from(camera - 1)].clone(),
            line: o.line,
            camera,
            frame: o.frame,
            source,
        })
    };
    let (p1, j1) = map(1, grids[0], &pair.obs1)?;
    let (p2, j2) = map(2, grids[1], &pair.obs2)?;
    let hits = [p1, p2].map(|p| GridHit {
        d_m: p.d_m,
        h_m: p.h_m,
    });
    let tri_err = |source| TrackError::Triangulate {
        frame1: pair.obs1.frame,
        frame2: pair.obs2.frame,
        path1: paths[0].clone(),
        path2: paths[1].clone(),
        line1: pair.obs1.line,
        line2: pair.obs2.line,
        source,
    };
    let t = triangulate(rig, cfg.method, hits[0], hits[1]).map_err(tri_err)?;
    let point = rig.rig_to_vortex(t.point_rig_m);
    let sigma = match (sigmas, j1, j2) {
        ([Some(s1), Some(s2)], Some(j1), Some(j2)) => {
            let cov = |grid: &GridMapper, p: &crate::gridmap::GridPoint, j, px| {
                grid_covariance_m2(&j, &px, grid.model_variance_m2(cfg.map_mode, p))
            };
            let px1 = Matrix2::identity() * (s1 * s1);
            // An uncertain sync moves camera 2's pixel along its velocity.
            let px2 = Matrix2::identity() * (s2 * s2)
                + match (cfg.sync_sigma_frames, pair.velocity2_px_per_frame) {
                    (Some(s), Some(v)) => sync_covariance_px2(s, v),
                    _ => Matrix2::zeros(),
                };
            let g = [cov(grids[0], &p1, j1, px1), cov(grids[1], &p2, j2, px2)];
            let c = point_covariance_m2(rig, cfg.method, hits, g).map_err(tri_err)?;
            Some(PointSigma::of(&c, point))
        }
        _ => None,
    };
    Ok((
        point.into(),
        StereoCols {
            sigma,
            miss_mm: t.miss_m * 1e3,
            z_spread_mm: t.z_spread_m.map(|z| z * 1e3),
            outside_grid: p1.outside_grid || p2.outside_grid,
            outside_cells: p1.outside_cells.max(p2.outside_cells),
            gap_before,
            pairing: pair.kind,
        },
    ))
}

impl TrackSummary {
    /// The short human summary printed on stderr by `track`.
    pub fn describe(&self, stride: u32) -> String {
        let mut s = format!(
            "track: {} rows written ({} frames paired, stride {}",
            self.rows, self.paired, stride
        );
        if self.skipped_by_stride > 0 {
            s.push_str(&format!(
                ", {} skipped by the stride",
                self.skipped_by_stride
            ));
        }
        s.push_str(")\n");
        s.push_str(&format!(
            "  dropped: {} camera-1 frames with no camera-2 partner, {} camera-2 frames with no camera-1 partner\n",
            self.only_camera1, self.only_camera2
        ));
        s.push_str(&format!(
            "  gaps: {} rows follow a missing frame; outside_grid: {} rows outside the grid cells\n",
            self.gaps, self.outside_grid
        ));
        s.push_str(&format!(
            "  ray miss: mean {:.3} mm, max {:.3} mm",
            self.miss_mean_mm, self.miss_max_mm
        ));
        if let Some(z) = self.z_spread_max_mm {
            s.push_str(&format!("; closed-form |z1 - z2| max {z:.3} mm"));
        }
        s.push_str(&self.describe_pairing());
        if self.rows == 1 {
            s.push_str("\n  warning: a single row has no velocity; it is written as 0");
        }
        s
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_sync;
