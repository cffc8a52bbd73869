//! The rig's health after a track run, in one block: what `track` and
//! `process` print last, each line marked `ok` or `check`.
//!
//! The lines, and when each says `check`:
//!
//! * **grid leave-one-out**, per camera: a dot predicted from its
//!   neighbours misses by more than [`GRID_LOO_CHECK_MM`] RMS (mis-found
//!   dots, or a spacing that is not the grid's);
//! * **resection**, per camera ([`super::rig_check`]): the grid puts the
//!   camera elsewhere than the rig file does;
//! * **ray miss** mean and max ([`super::miss_check`]): far above what the
//!   grids' residuals explain;
//! * **sync**: both sync frames and the offset's uncertainty; more than
//!   [`SYNC_SIGMA_CHECK_FRAMES`];
//! * **outside the grid**: the share of rows with a pixel outside its
//!   camera's grid cells, above [`OUTSIDE_SHARE_CHECK`] (those rows rest on
//!   the lens model);
//! * **pixel scatter**, per camera: the stated `sigma_px` (RMS of the log's
//!   column, or `--pixel-sigma`) against the observed scatter of the 2D
//!   track about local quartics over four frames either side
//!   ([`crate::pixel_log::estimate_pixel_noise`], the estimate
//!   `detect-object`'s sigma_px is built from); a ratio outside
//!   [`SCATTER_RATIO_OK`] (or nothing stated).
//!
//! No thesis equation. Left to callers: printing it, and acting on a
//! `check`.

use super::miss_check::{check_ray_miss, MISS_WARN_FLOOR_MM, MISS_WARN_RATIO};
use super::TrackSummary;
use crate::pixel_log::{estimate_pixel_noise, stated_sigma_rms, PixelObs};

/// RMS grid leave-one-out residual above which a grid is in doubt, mm.
pub const GRID_LOO_CHECK_MM: f64 = 1.0;
/// Sync-offset uncertainty above which the sync is in doubt, frames.
pub const SYNC_SIGMA_CHECK_FRAMES: f64 = 0.05;
/// Share of rows outside the grid cells above which the track rests
/// mostly on the lens model.
pub const OUTSIDE_SHARE_CHECK: f64 = 0.25;
/// Observed / stated pixel scatter accepted as agreeing.
pub const SCATTER_RATIO_OK: std::ops::RangeInclusive<f64> = 0.5..=2.0;

/// One line of the block.
#[derive(Debug, Clone, PartialEq)]
pub struct HealthLine {
    /// What is measured and its figure.
    pub text: String,
    /// `true`: ok; `false`: check.
    pub ok: bool,
}

/// The block.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RigHealth {
    /// Its lines, in the module's order.
    pub lines: Vec<HealthLine>,
}

impl RigHealth {
    /// The block as printed: a head line, then one indented line each.
    pub fn describe(&self) -> String {
        let checks = self.lines.iter().filter(|l| !l.ok).count();
        let mut s = format!(
            "rig health: {}",
            if checks == 0 {
                "every line ok".to_string()
            } else {
                format!("{checks} to check")
            }
        );
        for l in &self.lines {
            s.push_str(&format!(
                "\n  {}  {}",
                l.text,
                if l.ok { "ok" } else { "check" }
            ));
        }
        s
    }

    fn push(&mut self, text: String, ok: bool) {
        self.lines.push(HealthLine { text, ok });
    }
}

/// RMS of the stated pixel sigmas of a log (`given` overrides), px.
fn stated_sigma(obs: &[PixelObs], given: Option<f64>) -> Option<f64> {
    given.or_else(|| stated_sigma_rms(obs))
}

/// The pixel-scatter line of one camera.
fn scatter_line(camera: usize, obs: &[PixelObs], given: Option<f64>) -> HealthLine {
    let head = format!("camera {camera} pixel scatter");
    match (stated_sigma(obs, given), estimate_pixel_noise(obs)) {
        (Some(st), Some(ob)) => HealthLine {
            text: format!(
                "{head}: stated {st:.3} px, observed {ob:.3} px about a local fit (ratio {:.2})",
                ob / st
            ),
            ok: SCATTER_RATIO_OK.contains(&(ob / st)),
        },
        (None, Some(ob)) => HealthLine {
            text: format!("{head}: none stated, observed {ob:.3} px about a local fit"),
            ok: false,
        },
        (_, None) => HealthLine {
            text: format!("{head}: too few consecutive frames to observe"),
            ok: true,
        },
    }
}

impl super::job::TrackJob {
    /// The rig-health block of this job after its run gave `summary`
    /// (both pixel logs for the scatter, read once with the refinement:
    /// [`super::job::TrackJob::read_logs`]).
    ///
    /// # Errors
    /// A pixel log that cannot be read.
    pub fn assess_health(&self, summary: &TrackSummary) -> Result<RigHealth, crate::io::CsvError> {
        let mut h = RigHealth::default();
        for (k, g) in self.grids.iter().enumerate() {
            let loo = g.report().loo_rms_mm;
            h.push(
                format!("camera {} grid leave-one-out: {loo:.3} mm RMS", k + 1),
                loo <= GRID_LOO_CHECK_MM,
            );
        }
        for c in &self.resections {
            h.push(c.describe(), c.warning().is_none());
        }
        let check = check_ray_miss(
            summary,
            self.grids.each_ref().map(|g| g.report().loo_rms_mm),
        );
        h.push(
            format!(
                "ray miss: mean {:.3} mm, max {:.3} mm (mean limit {:.2} mm = max({MISS_WARN_RATIO} x grid residual {:.3} mm, {MISS_WARN_FLOOR_MM} mm))",
                summary.miss_mean_mm, summary.miss_max_mm, check.limit_mm, check.grid_residual_mm
            ),
            !check.is_suspect(),
        );
        let sigma = self.config.sync_sigma_frames.unwrap_or(0.0);
        h.push(
            format!(
                "sync: sync1 {}, sync2 {}, offset sigma {sigma:.4} frame",
                super::show_sync(self.config.sync1),
                super::show_sync(self.config.sync2)
            ),
            sigma <= SYNC_SIGMA_CHECK_FRAMES,
        );
        let share = summary.outside_grid as f64 / summary.rows.max(1) as f64;
        h.push(
            format!(
                "outside the grid: {} of {} rows ({:.0} %)",
                summary.outside_grid,
                summary.rows,
                100.0 * share
            ),
            share <= OUTSIDE_SHARE_CHECK,
        );
        let logs = self.read_logs()?;
        for (k, obs) in logs.iter().enumerate() {
            h.lines
                .push(scatter_line(k + 1, obs, self.config.pixel_sigma_px));
        }
        Ok(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log(noise: f64, sigma: Option<f64>) -> Vec<PixelObs> {
        let mut rng = crate::rng::Rng::seed_from(3);
        (0..60)
            .map(|f| {
                let t = f as f64;
                PixelObs {
                    frame: f,
                    u_px: 100.0 + 12.0 * t - 0.05 * t * t + noise * rng.normal(),
                    v_px: 400.0 - 3.0 * t + 0.2 * t * t + noise * rng.normal(),
                    line: f as usize + 2,
                    sigma_px: sigma,
                }
            })
            .collect()
    }

    #[test]
    fn a_stated_sigma_near_the_scatter_is_ok_and_one_far_below_is_checked() {
        let good = scatter_line(1, &log(0.2, Some(0.2)), None);
        assert!(good.ok, "{good:?}");
        let low = scatter_line(1, &log(0.2, Some(0.002)), None);
        assert!(!low.ok, "{low:?}");
        assert!(low.text.contains("stated 0.002 px"), "{low:?}");
        let given = scatter_line(2, &log(0.2, Some(0.002)), Some(0.25));
        assert!(given.ok, "{given:?}");
        let none = scatter_line(2, &log(0.2, None), None);
        assert!(!none.ok && none.text.contains("none stated"), "{none:?}");
    }

    #[test]
    fn the_block_counts_its_checks() {
        let mut h = RigHealth::default();
        h.push("a: 1".into(), true);
        h.push("b: 2".into(), false);
        assert_eq!(
            h.describe(),
            "rig health: 1 to check\n  a: 1  ok\n  b: 2  check"
        );
    }
}
