//! Range checks of a vortex file's `[parameters]` table
//! ([`crate::wind::params`]): each value finite and in its model's range,
//! the thesis-only parameters refused for other models, the updraft's
//! shape within what its formulas accept.
//!
//! Left to callers: the fit's tighter physical bounds
//! ([`crate::wind::ParamSpec`]).

use super::schema::{ModelKind, VortexConfig};
use crate::wind::error::ParamError;
use crate::wind::params::DEFAULT_DECAY_EXPONENT;

impl VortexConfig {
    /// Range checks of `[parameters]` (part of [`VortexConfig::validate`]).
    pub(super) fn check_parameters(&self) -> Result<(), ParamError> {
        let p = &self.parameters;
        let finite_in = |key: &str, v: f64, lo: f64, hi: f64| -> Result<(), ParamError> {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(ParamError::new(
                    format!("parameters.{key}"),
                    v,
                    format!("must be finite and in {lo}..={hi}"),
                ))
            }
        };
        if self.model == ModelKind::Thesis {
            finite_in(
                "decay_exponent",
                p.decay_exponent,
                crate::wind::thesis::MIN_DECAY_EXPONENT,
                crate::wind::thesis::MAX_DECAY_EXPONENT,
            )?;
            if let Some(v) = &p.vr_scale {
                if v.len() != self.station_count() {
                    return Err(ParamError::new(
                        "parameters.vr_scale",
                        format!("{} values", v.len()),
                        format!(
                            "needs one value per radial station ({})",
                            self.station_count()
                        ),
                    ));
                }
                if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                    return Err(ParamError::new(
                        format!("parameters.vr_scale[{i}]"),
                        v[i],
                        "must be finite",
                    ));
                }
            }
        } else {
            if p.decay_exponent != DEFAULT_DECAY_EXPONENT {
                return Err(ParamError::new(
                    "parameters.decay_exponent",
                    p.decay_exponent,
                    format!(
                        "applies to model = \"thesis\" only, not \"{}\"",
                        self.model.name()
                    ),
                ));
            }
            if p.vr_scale.is_some() {
                return Err(ParamError::new(
                    "parameters.vr_scale",
                    "[...]",
                    format!(
                        "applies to model = \"thesis\" only, not \"{}\"",
                        self.model.name()
                    ),
                ));
            }
        }
        finite_in("floor_layer_m", p.floor_layer_m, 0.0, f64::MAX)?;
        finite_in("updraft_mps", p.updraft_mps, f64::MIN, f64::MAX)?;
        finite_in("updraft_radius_m", p.updraft_radius_m, 0.0, f64::MAX)?;
        for (key, v) in [
            ("updraft_width_m", p.updraft_width_m),
            ("updraft_depth_m", p.updraft_depth_m),
            ("updraft_peak_m", p.updraft_peak_m),
            ("cd_scale", p.cd_scale),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ParamError::new(
                    format!("parameters.{key}"),
                    v,
                    "must be finite and > 0",
                ));
            }
        }
        if p.updraft_peak_m / p.updraft_depth_m > crate::wind::updraft::MAX_PEAK_OVER_DEPTH {
            return Err(ParamError::new(
                "parameters.updraft_peak_m",
                p.updraft_peak_m,
                format!(
                    "must be at most {} times updraft_depth_m ({})",
                    crate::wind::updraft::MAX_PEAK_OVER_DEPTH,
                    p.updraft_depth_m
                ),
            ));
        }
        if let Some(q) = p.flow_rate_m3ps {
            if !(q.is_finite() && q > 0.0) {
                return Err(ParamError::new(
                    "parameters.flow_rate_m3ps",
                    q,
                    "must be finite and > 0",
                ));
            }
        }
        Ok(())
    }
}
