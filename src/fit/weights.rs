//! The sigmas that weight a fit's observations, with their defaults.
//!
//! Left to callers: the residuals ([`super::problem`]).

/// The sigmas that weight each kind of observation (its residual is divided
/// by them). Only their ratios matter for the estimate; the standard errors
/// are scaled by the residuals' own spread.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// A tracked coordinate or radial location, m.
    pub position_m: f64,
    /// A landing time, s.
    pub final_time_s: f64,
    /// A landing speed, m/s.
    pub final_velocity_mps: f64,
    /// A hanging radius, m.
    pub hang_radius_m: f64,
}

/// Default sigma of a position, m (a few mm of stereo error, docs/design.md §5).
pub const DEFAULT_SIGMA_POSITION_M: f64 = 0.010;
/// Default sigma of a landing time, s (a third of a 30 Hz frame).
pub const DEFAULT_SIGMA_FINAL_TIME_S: f64 = 0.010;
/// Default sigma of a landing speed, m/s.
pub const DEFAULT_SIGMA_FINAL_VELOCITY_MPS: f64 = 0.25;
/// Default sigma of a hanging radius, m (the study read r from h and l by hand).
pub const DEFAULT_SIGMA_HANG_RADIUS_M: f64 = 0.010;

impl Default for Weights {
    fn default() -> Self {
        Weights {
            position_m: DEFAULT_SIGMA_POSITION_M,
            final_time_s: DEFAULT_SIGMA_FINAL_TIME_S,
            final_velocity_mps: DEFAULT_SIGMA_FINAL_VELOCITY_MPS,
            hang_radius_m: DEFAULT_SIGMA_HANG_RADIUS_M,
        }
    }
}
