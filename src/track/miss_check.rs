//! The plausibility check of a finished track: its mean ray miss against the
//! residuals of the grids that mapped it.
//!
//! Two rays that see one object meet to within about the grids' own error.
//! A mean miss far above it means they do not see one object: the grid
//! files (or pixel logs) of the two cameras swapped, the wrong sync frames,
//! or a rig that does not match the grids. Such a track is still written
//! (the geometry may be meant), but the caller warns.

use super::TrackSummary;

/// A mean ray miss above this many times the grid residual (the larger of
/// the two cameras' local leave-one-out RMS, mm) is suspect. On the bundled
/// samples the ratio is about 5; swapped grids give about 1000, sync frames
/// off by one about 70.
pub const MISS_WARN_RATIO: f64 = 20.0;

/// A mean ray miss at or below this, mm, is never suspect (a synthetic grid
/// with no residual would otherwise warn at any miss).
pub const MISS_WARN_FLOOR_MM: f64 = 5.0;

/// A track's mean ray miss set against its grids' residual.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MissCheck {
    /// Mean ray miss of the track, mm.
    pub miss_mean_mm: f64,
    /// The grids' residual, mm: the larger camera's local leave-one-out RMS.
    pub grid_residual_mm: f64,
    /// The mean miss above which the track is suspect, mm:
    /// `max(MISS_WARN_RATIO x residual, MISS_WARN_FLOOR_MM)`.
    pub limit_mm: f64,
}

/// Check `summary`'s mean ray miss against the grids' residuals
/// (`grid_residuals_mm`: each camera's local leave-one-out RMS, mm).
pub fn check_ray_miss(summary: &TrackSummary, grid_residuals_mm: [f64; 2]) -> MissCheck {
    let grid_residual_mm = grid_residuals_mm[0].max(grid_residuals_mm[1]);
    MissCheck {
        miss_mean_mm: summary.miss_mean_mm,
        grid_residual_mm,
        limit_mm: (MISS_WARN_RATIO * grid_residual_mm).max(MISS_WARN_FLOOR_MM),
    }
}

impl MissCheck {
    /// Whether the mean miss is far above the grid residual.
    pub fn is_suspect(&self) -> bool {
        self.miss_mean_mm.is_finite() && self.miss_mean_mm > self.limit_mm
    }

    /// The warning for a suspect track, or None.
    pub fn warning(&self) -> Option<String> {
        self.is_suspect().then(|| {
            format!(
                "warning: the mean ray miss {:.3} mm is far above the grid residual {:.3} mm (limit {:.3} mm): the two rays do not see one object. Check that --grid1/--log1 are camera 1's and --grid2/--log2 camera 2's (not swapped), the sync frames, and the rig",
                self.miss_mean_mm, self.grid_residual_mm, self.limit_mm
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_miss_far_above_the_residual_is_suspect() {
        let s = |m: f64| TrackSummary {
            miss_mean_mm: m,
            ..TrackSummary::default()
        };
        let ok = check_ray_miss(&s(0.7), [0.148, 0.151]);
        assert!(!ok.is_suspect() && ok.warning().is_none());
        assert_eq!(ok.limit_mm, MISS_WARN_FLOOR_MM);
        let bad = check_ray_miss(&s(148.0), [0.148, 0.151]);
        assert!(bad.is_suspect());
        assert!(bad.warning().unwrap().contains("148.000 mm"));
        let coarse = check_ray_miss(&s(8.0), [1.0, 0.5]);
        assert!((coarse.limit_mm - 20.0).abs() < 1e-12 && !coarse.is_suspect());
        assert!(!check_ray_miss(&s(f64::NAN), [0.1, 0.1]).is_suspect());
    }
}
