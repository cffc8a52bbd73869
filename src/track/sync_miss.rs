//! The mean squared ray miss the sync refinement minimises
//! ([`super::refine_sync`], docs/design.md §13), over fixed rows of both
//! cameras' smoothed logs ([`super::smooth_track`]), and the linear
//! propagation of the pixel noise to its minimiser.
//!
//! **Miss.** Row `i` is camera-1 frame `f_i`: camera 1's smoothed pixel
//! there, camera 2's smoothed log interpolated at `f_i - sync1 + s`
//! ([`super::interpolate::interpolate_obs`]), mapped and triangulated as a
//! track row; `f(s) = mean_i miss_i(s)^2`.
//!
//! **Propagation.** At the minimum `s*`, `f'(s*) = 0`; a raw pixel `p_j`
//! moves it by `ds*/dp_j = -(d f'/d p_j) / f''(s*)` (implicit function).
//! `f'` is a central difference of step [`SLOPE_STEP_FRAMES`] and its
//! change with `p_j` a central difference of [`NUDGE_PX`] through the
//! smoothing weights ([`super::smooth_track::find_smoothing_weights`]), over the
//! rows the pixel reaches. With independent noise `sigma_c` per axis on
//! camera `c`'s pixels, `var(s*) = sum_j sigma_c(j)^2 (ds*/dp_j)^2`: the
//! correlation the smoothing puts between rows is in it, which the
//! curvature formula `sigma_n^2 / sum a_i^2` of raw rows is not. It leaves
//! out the smoothing's bias (the module docs of `smooth_track`).
//!
//! No thesis equation. Choosing the rows, the search and the noise is the
//! caller's.

use super::interpolate::interpolate_obs;
use super::pairing::Pair;
use super::smooth_track::{find_smoothing_weights, smooth_log};
use super::{reconstruct, TrackConfig, TrackError};
use crate::gridmap::GridMapper;
use crate::pixel_log::PixelObs;
use crate::rig::Rig;
use std::path::PathBuf;

/// Step of the central difference for the miss's slope in the sync,
/// frames.
pub const SLOPE_STEP_FRAMES: f64 = 0.02;
/// Nudge of a raw pixel for the propagation, px (the miss is smooth in
/// the pixels: any small step gives the same slope).
pub const NUDGE_PX: f64 = 0.01;
/// Pixel step of the second differences of [`Miss::compute_information_bound`],
/// px.
pub const BOUND_STEP_PX: f64 = 0.1;
/// Frames around an interpolated instant whose pixels the interpolant
/// may use (its nodes are `floor(g) - 1 ..= floor(g) + 2`), plus a spare.
const INTERP_REACH_FRAMES: f64 = 3.0;

/// The miss function of the module.
pub(super) struct Miss<'a> {
    rig: &'a Rig,
    grids: [&'a GridMapper; 2],
    paths: [&'a PathBuf; 2],
    /// The caller's config without the sigmas (no covariance is needed).
    cfg: TrackConfig,
    raw: [&'a [PixelObs]; 2],
    smooth: [Vec<PixelObs>; 2],
    /// Camera-1 frames of the rows.
    rows: Vec<i64>,
}

impl<'a> Miss<'a> {
    /// Both logs smoothed, no rows yet.
    pub(super) fn new(
        rig: &'a Rig,
        grids: [&'a GridMapper; 2],
        paths: [&'a PathBuf; 2],
        cfg: &TrackConfig,
        raw: [&'a [PixelObs]; 2],
    ) -> Self {
        Miss {
            rig,
            grids,
            paths,
            cfg: TrackConfig {
                pixel_sigma_px: None,
                sync_sigma_frames: None,
                ..*cfg
            },
            raw,
            smooth: raw.map(smooth_log),
            rows: Vec::new(),
        }
    }

    /// Camera-2 fractional frame of camera-1 frame `frame` at `sync2`.
    fn instant(&self, frame: i64, sync2: f64) -> f64 {
        frame as f64 - self.cfg.sync1 + sync2
    }

    /// Take as rows the smoothed camera-1 frames that pair at every sync
    /// of `syncs`; returns how many.
    pub(super) fn select_rows(&mut self, syncs: &[f64]) -> usize {
        let rows: Vec<i64> = self.smooth[0]
            .iter()
            .filter(|o| {
                syncs
                    .iter()
                    .all(|s| interpolate_obs(&self.smooth[1], self.instant(o.frame, *s)).is_some())
            })
            .map(|o| o.frame)
            .collect();
        self.rows = rows;
        self.rows.len()
    }

    /// The rows' camera-1 frames, to put back with
    /// [`Miss::restore_rows`].
    pub(super) fn snapshot_rows(&self) -> Vec<i64> {
        self.rows.clone()
    }

    /// Put back rows taken by [`Miss::snapshot_rows`].
    pub(super) fn restore_rows(&mut self, rows: Vec<i64>) {
        self.rows = rows;
    }

    /// Squared miss, mm^2, of the row at camera-1 frame `frame` of `logs`
    /// at `sync2`; `None` when it cannot be paired there.
    fn square_miss(
        &self,
        logs: [&[PixelObs]; 2],
        frame: i64,
        sync2: f64,
    ) -> Result<Option<f64>, TrackError> {
        self.square_miss_moved(logs, frame, sync2, [[0.0; 2]; 2])
    }

    /// [`Miss::square_miss`] with the row's two pixels moved by `moves` px.
    fn square_miss_moved(
        &self,
        logs: [&[PixelObs]; 2],
        frame: i64,
        sync2: f64,
        moves: [[f64; 2]; 2],
    ) -> Result<Option<f64>, TrackError> {
        let Ok(i) = logs[0].binary_search_by_key(&frame, |o| o.frame) else {
            return Ok(None);
        };
        let Some(found) = interpolate_obs(logs[1], self.instant(frame, sync2)) else {
            return Ok(None);
        };
        let moved = |o: PixelObs, by: [f64; 2]| PixelObs {
            u_px: o.u_px + by[0],
            v_px: o.v_px + by[1],
            ..o
        };
        let pair = Pair {
            key: frame,
            obs1: moved(logs[0][i], moves[0]),
            obs2: moved(found.obs, moves[1]),
            kind: found.kind,
            velocity2_px_per_frame: None,
        };
        let (_, st) = reconstruct(self.rig, self.grids, &self.cfg, &pair, false, self.paths)?;
        Ok(Some(st.miss_mm * st.miss_mm))
    }

    /// The information bound on the sync, frames, over the rows: with
    /// `miss_i` linear in the sync (slope `a_i`) and in each row's two
    /// pixels (gradients `g1_i`, `g2_i`), each pixel with independent
    /// noise `pixel_sigma` per axis, no unbiased estimator from these rows
    /// does better than `1 / sqrt(sum a_i^2 / (s1^2 |g1_i|^2 + s2^2
    /// |g2_i|^2))`. Each square is half a second difference of `miss^2`
    /// (exact for a miss linear in the step). NaN when a row does not pair.
    pub(super) fn compute_information_bound(
        &self,
        sync2: f64,
        pixel_sigma: [f64; 2],
    ) -> Result<f64, TrackError> {
        let logs = [&self.smooth[0][..], &self.smooth[1][..]];
        let h = SLOPE_STEP_FRAMES;
        let mut info = 0.0;
        for &frame in &self.rows {
            let at = |s: f64, moves| -> Result<f64, TrackError> {
                Ok(self
                    .square_miss_moved(logs, frame, s, moves)?
                    .unwrap_or(f64::NAN))
            };
            let centre = at(sync2, [[0.0; 2]; 2])?;
            let a2 = (at(sync2 + h, [[0.0; 2]; 2])? - 2.0 * centre + at(sync2 - h, [[0.0; 2]; 2])?)
                / (2.0 * h * h);
            let mut var = 0.0;
            for (c, sigma) in pixel_sigma.iter().enumerate() {
                for axis in 0..2 {
                    let mut up = [[0.0; 2]; 2];
                    up[c][axis] = BOUND_STEP_PX;
                    let mut down = [[0.0; 2]; 2];
                    down[c][axis] = -BOUND_STEP_PX;
                    let g2 = (at(sync2, up)? - 2.0 * centre + at(sync2, down)?)
                        / (2.0 * BOUND_STEP_PX * BOUND_STEP_PX);
                    var += sigma * sigma * g2;
                }
            }
            info += a2 / var;
        }
        Ok(1.0 / info.sqrt())
    }

    /// `f(sync2)`, mm^2; infinite when a row cannot be paired there (not
    /// inside the syncs the rows were selected for).
    pub(super) fn at(&self, sync2: f64) -> Result<f64, TrackError> {
        let logs = [&self.smooth[0][..], &self.smooth[1][..]];
        let mut sum = 0.0;
        for &frame in &self.rows {
            match self.square_miss(logs, frame, sync2)? {
                Some(m2) => sum += m2,
                None => return Ok(f64::INFINITY),
            }
        }
        Ok(sum / self.rows.len().max(1) as f64)
    }

    /// `sum over rows of d(miss^2)/ds` at `sync2` on `logs` (NaN when a
    /// row cannot be paired).
    fn sum_slopes(
        &self,
        logs: [&[PixelObs]; 2],
        rows: &[i64],
        sync2: f64,
    ) -> Result<f64, TrackError> {
        let h = SLOPE_STEP_FRAMES;
        let mut sum = 0.0;
        for &frame in rows {
            match (
                self.square_miss(logs, frame, sync2 + h)?,
                self.square_miss(logs, frame, sync2 - h)?,
            ) {
                (Some(up), Some(down)) => sum += (up - down) / (2.0 * h),
                _ => return Ok(f64::NAN),
            }
        }
        Ok(sum)
    }

    /// Standard uncertainty, frames, of the minimum `sync2` of curvature
    /// `curvature` (mm^2 per frame^2) from per-axis pixel noise
    /// `pixel_sigma` px of each camera (module docs); NaN when a row cannot
    /// be paired near `sync2`.
    pub(super) fn propagate_sigma(
        &self,
        sync2: f64,
        curvature: f64,
        pixel_sigma: [f64; 2],
    ) -> Result<f64, TrackError> {
        let n = self.rows.len().max(1) as f64;
        let mut var = 0.0;
        for (c, sigma) in pixel_sigma.iter().enumerate() {
            for j in 0..self.raw[c].len() {
                let weights = find_smoothing_weights(self.raw[c], j);
                let (Some(lo), Some(hi)) = (weights.first(), weights.last()) else {
                    continue;
                };
                let (lo, hi) = (lo.0 as f64, hi.0 as f64);
                let reached: Vec<i64> = self
                    .rows
                    .iter()
                    .copied()
                    .filter(|&f| {
                        let (at, reach) = if c == 0 {
                            (f as f64, 0.0)
                        } else {
                            (self.instant(f, sync2), INTERP_REACH_FRAMES)
                        };
                        at >= lo - reach && at <= hi + reach
                    })
                    .collect();
                if reached.is_empty() {
                    continue;
                }
                for axis in 0..2 {
                    let mut slopes = [0.0; 2];
                    for (slope, sign) in slopes.iter_mut().zip([1.0, -1.0]) {
                        let nudged = nudge(&self.smooth[c], &weights, axis, sign * NUDGE_PX);
                        let logs = if c == 0 {
                            [&nudged[..], &self.smooth[1][..]]
                        } else {
                            [&self.smooth[0][..], &nudged[..]]
                        };
                        *slope = self.sum_slopes(logs, &reached, sync2)?;
                    }
                    let ds = -(slopes[0] - slopes[1]) / (2.0 * NUDGE_PX * n * curvature);
                    var += (sigma * ds).powi(2);
                }
            }
        }
        Ok(var.sqrt())
    }
}

/// `smooth` with the pixels of `weights`' frames moved by `w by_px` along
/// `axis` (0: u, 1: v).
fn nudge(smooth: &[PixelObs], weights: &[(i64, f64)], axis: usize, by_px: f64) -> Vec<PixelObs> {
    let mut out = smooth.to_vec();
    for (frame, w) in weights {
        if let Ok(i) = out.binary_search_by_key(frame, |o| o.frame) {
            if axis == 0 {
                out[i].u_px += w * by_px;
            } else {
                out[i].v_px += w * by_px;
            }
        }
    }
    out
}
