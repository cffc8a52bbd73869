//! The unmeasured parts of a vortex as named parameters: what each means,
//! its default (the behaviour before any fit), its physical bounds, and how
//! to read and set it on a [`VortexConfig`] (docs/design.md §14).
//!
//! The study measured Vz, the low-swirl profiles and the drag it flew with,
//! but printed only parts of them. Each part it did not print, or printed as
//! a fit, is a parameter here, set in the vortex file's `[parameters]` table
//! (or the top-level `core_radius_m` / `v_theta_max_mps`):
//!
//! | name | meaning | default | bounds |
//! |---|---|---|---|
//! | `rc` | core radius (radius of peak Vtheta), m | file | 0.10..0.90 |
//! | `vmax` | peak tangential speed, m/s | file | 1..15 |
//! | `decay_exponent` | `b` of Eq. 3.3, `Vtheta = 1.2 Vmax (r/rc)^-b` outside | 0.9 | 0.3..1.5 |
//! | `floor_layer_m` | depth of a near-floor layer where Vtheta falls to 0, `1 - exp(-z/d)` | 0 (none) | 0..0.30 |
//! | `vr_scale_J` | multiplier of Table 3.1 station J's Vr (sign included) | 1 | -3..3 |
//! | `updraft_mps` | peak speed of the annular updraft | 0 | -20..20 (and its flux <= Q, [`super::priors`]) |
//! | `updraft_radius_m` | radius of the annulus' peak | 0.40 | 0..0.90 |
//! | `updraft_width_m` | Gaussian half-width of the annulus | 0.20 | 0.05..0.90 |
//! | `updraft_depth_m` | near-floor depth over which it rises from 0 | 0.05 | 0.01..0.50 |
//! | `updraft_peak_m` | height of its peak | 0.30 | 0.05..1.50 |
//! | `cd_scale` | multiplier of the sphere Cd and every cylinder coefficient | 1 | 0.5..2 |
//!
//! The names, slots, units and bounds (and why the bounds are what they
//! are) live in [`super::param_specs`], re-exported here; this file holds
//! the `[parameters]` table, its defaults, and reading and setting each
//! value on a [`VortexConfig`]. No thesis equation. Left to callers:
//! choosing which parameters to free and fitting them ([`crate::fit`]).

use super::config::VortexConfig;
use serde::Deserialize;

pub use super::param_specs::{canonical_name, param_specs, ParamSlot, ParamSpec};

/// Default outer decay exponent (Eq. 3.3).
pub const DEFAULT_DECAY_EXPONENT: f64 = 0.9;
/// Default radius of the updraft annulus' peak, m (the Vane-5 core radius).
pub const DEFAULT_UPDRAFT_RADIUS_M: f64 = 0.40;
/// Default half-width of the annulus, m.
pub const DEFAULT_UPDRAFT_WIDTH_M: f64 = 0.20;
/// Default near-floor depth of the updraft, m.
pub const DEFAULT_UPDRAFT_DEPTH_M: f64 = 0.05;
/// Default height of the updraft's peak, m.
pub const DEFAULT_UPDRAFT_PEAK_M: f64 = 0.30;

/// How the parametric updraft combines with the model's own Vz.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UpdraftMode {
    /// Added to the model's Vz, with the radial flow that feeds it by
    /// continuity (the field stays divergence-free).
    #[default]
    Add,
    /// Replaces the model's Vz (its radial flow is kept, so continuity no
    /// longer holds: said in the run header).
    Replace,
}

/// `[parameters]`: the unmeasured parts of the wind (module docs).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParametersConfig {
    /// `b` of Eq. 3.3.
    #[serde(default = "default_decay")]
    pub decay_exponent: f64,
    /// Near-floor layer depth of Vtheta, m (0: none).
    #[serde(default)]
    pub floor_layer_m: f64,
    /// Vr multiplier per radial station (None: all 1).
    #[serde(default)]
    pub vr_scale: Option<Vec<f64>>,
    /// Add to or replace the model's Vz.
    #[serde(default)]
    pub updraft_mode: UpdraftMode,
    /// Peak updraft speed, m/s (0: none).
    #[serde(default)]
    pub updraft_mps: f64,
    /// Radius of the annulus' peak, m.
    #[serde(default = "default_updraft_radius")]
    pub updraft_radius_m: f64,
    /// Half-width of the annulus, m.
    #[serde(default = "default_updraft_width")]
    pub updraft_width_m: f64,
    /// Near-floor depth, m.
    #[serde(default = "default_updraft_depth")]
    pub updraft_depth_m: f64,
    /// Height of the peak, m.
    #[serde(default = "default_updraft_peak")]
    pub updraft_peak_m: f64,
    /// Multiplier of the aerodynamic coefficients.
    #[serde(default = "one")]
    pub cd_scale: f64,
    /// The simulator's flow rate `Q`, m^3/s (Table 2.1), for the flux check.
    #[serde(default)]
    pub flow_rate_m3ps: Option<f64>,
}

fn default_decay() -> f64 {
    DEFAULT_DECAY_EXPONENT
}
fn default_updraft_radius() -> f64 {
    DEFAULT_UPDRAFT_RADIUS_M
}
fn default_updraft_width() -> f64 {
    DEFAULT_UPDRAFT_WIDTH_M
}
fn default_updraft_depth() -> f64 {
    DEFAULT_UPDRAFT_DEPTH_M
}
fn default_updraft_peak() -> f64 {
    DEFAULT_UPDRAFT_PEAK_M
}
fn one() -> f64 {
    1.0
}

impl Default for ParametersConfig {
    fn default() -> Self {
        ParametersConfig {
            decay_exponent: DEFAULT_DECAY_EXPONENT,
            floor_layer_m: 0.0,
            vr_scale: None,
            updraft_mode: UpdraftMode::Add,
            updraft_mps: 0.0,
            updraft_radius_m: DEFAULT_UPDRAFT_RADIUS_M,
            updraft_width_m: DEFAULT_UPDRAFT_WIDTH_M,
            updraft_depth_m: DEFAULT_UPDRAFT_DEPTH_M,
            updraft_peak_m: DEFAULT_UPDRAFT_PEAK_M,
            cd_scale: 1.0,
            flow_rate_m3ps: None,
        }
    }
}

impl VortexConfig {
    /// The value in `slot`.
    pub fn param(&self, slot: ParamSlot) -> f64 {
        let p = &self.parameters;
        match slot {
            ParamSlot::CoreRadius => self.core_radius_m,
            ParamSlot::VThetaMax => self.v_theta_max_mps,
            ParamSlot::DecayExponent => p.decay_exponent,
            ParamSlot::FloorLayer => p.floor_layer_m,
            ParamSlot::VrScale(j) => p
                .vr_scale
                .as_ref()
                .and_then(|v| v.get(j).copied())
                .unwrap_or(1.0),
            ParamSlot::UpdraftSpeed => p.updraft_mps,
            ParamSlot::UpdraftRadius => p.updraft_radius_m,
            ParamSlot::UpdraftWidth => p.updraft_width_m,
            ParamSlot::UpdraftDepth => p.updraft_depth_m,
            ParamSlot::UpdraftPeak => p.updraft_peak_m,
            ParamSlot::CdScale => p.cd_scale,
        }
    }

    /// Set the value in `slot` (checked by [`VortexConfig::validate`] and
    /// [`VortexConfig::build`], not here).
    pub fn set_param(&mut self, slot: ParamSlot, value: f64) {
        let stations = self.station_count();
        let p = &mut self.parameters;
        match slot {
            ParamSlot::CoreRadius => self.core_radius_m = value,
            ParamSlot::VThetaMax => self.v_theta_max_mps = value,
            ParamSlot::DecayExponent => p.decay_exponent = value,
            ParamSlot::FloorLayer => p.floor_layer_m = value,
            ParamSlot::VrScale(j) => {
                let v = p.vr_scale.get_or_insert_with(|| vec![1.0; stations]);
                if let Some(x) = v.get_mut(j) {
                    *x = value;
                }
            }
            ParamSlot::UpdraftSpeed => p.updraft_mps = value,
            ParamSlot::UpdraftRadius => p.updraft_radius_m = value,
            ParamSlot::UpdraftWidth => p.updraft_width_m = value,
            ParamSlot::UpdraftDepth => p.updraft_depth_m = value,
            ParamSlot::UpdraftPeak => p.updraft_peak_m = value,
            ParamSlot::CdScale => p.cd_scale = value,
        }
    }

    /// The annular updraft the parameters describe (None when its speed is 0).
    pub fn updraft(&self) -> Option<super::updraft::Updraft> {
        let p = &self.parameters;
        (p.updraft_mps != 0.0).then(|| {
            super::updraft::Updraft::new(
                p.updraft_mps,
                p.updraft_radius_m,
                p.updraft_width_m,
                p.updraft_depth_m,
                p.updraft_peak_m,
            )
        })
    }

    /// A warning when the updraft's volume flux through its peak height
    /// exceeds the simulator's flow rate `parameters.flow_rate_m3ps` (Table
    /// 2.1's Q), which no part of the flow can carry in a closed simulator.
    pub fn flux_warning(&self) -> Option<String> {
        let q = self.parameters.flow_rate_m3ps?;
        let flux = self.updraft()?.peak_flux_m3ps();
        (flux.abs() > q).then(|| {
            format!(
                "the updraft carries {flux:.2} m^3/s through its peak height, more than the simulator's flow rate Q = {q} m^3/s (parameters.flow_rate_m3ps): physically implausible, the family may be compensating for something it lacks"
            )
        })
    }

    /// The multiplier of the aerodynamic coefficients (`parameters.cd_scale`).
    pub fn cd_scale(&self) -> f64 {
        self.parameters.cd_scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_reads_back_what_was_set() {
        let mut c = VortexConfig::thesis_vane5();
        for (k, s) in c.param_specs().into_iter().enumerate() {
            let v = 0.5 * (s.min + s.max) + 0.001 * k as f64;
            c.set_param(s.slot, v);
            assert_eq!(c.param(s.slot), v, "{}", s.name);
            assert!(s.min < s.max, "{}", s.name);
        }
        assert_eq!(
            c.param_spec("core_radius_m").map(|s| s.slot),
            Ok(ParamSlot::CoreRadius)
        );
    }

    #[test]
    fn an_updraft_beyond_the_flow_rate_is_flagged() {
        let mut c = VortexConfig::thesis_vane5();
        assert_eq!(c.flux_warning(), None);
        c.parameters.flow_rate_m3ps = None;
        c.parameters.updraft_mps = 6.0;
        c.parameters.updraft_radius_m = 0.6;
        c.parameters.updraft_width_m = 0.3;
        assert_eq!(c.flux_warning(), None, "no Q given");
        c.parameters.flow_rate_m3ps = Some(7.6);
        let flux = c.updraft().map(|u| u.peak_flux_m3ps()).unwrap_or(0.0);
        assert!(flux > 7.6, "{flux}");
        assert!(c.flux_warning().is_some_and(|w| w.contains("Q = 7.6")));
        c.parameters.flow_rate_m3ps = Some(100.0);
        assert_eq!(c.flux_warning(), None);
    }
}
