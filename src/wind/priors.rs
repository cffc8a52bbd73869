//! The prior of every named vortex parameter, and the physical constraints
//! a fitted or sampled wind must keep: a vortex file's `[priors]` table
//! (docs/design.md §15).
//!
//! ```toml
//! [priors]
//! flux_limit = true    # default: the updraft's flux through any height <= parameters.flow_rate_m3ps
//! continuity = true    # default: the wind stays divergence-free
//! updraft_mps = { uniform = [-20, 20], source = "why this range" }
//! cd_scale = { normal = [1.0, 0.3], source = "why this mean and sd" }
//! ```
//!
//! * **Entries.** One per parameter name of [`super::param_specs`]
//!   (`rc`, `vmax`, `vr_scale_1`, `updraft_mps`, ...): `uniform = [lo, hi]`
//!   or `normal = [mean, sd]`, and a `source` saying where it comes from.
//!   A normal prior is truncated to the parameter's physical range. A
//!   uniform prior, and the mean of a normal one, must lie inside that
//!   range; anything else is an error at the entry's line and column.
//! * **Defaults.** A parameter without an entry has the uniform prior over
//!   its whole physical range ([`super::param_specs`] gives the reasoning
//!   for each range). The ranges are caps on what the simulator can make,
//!   not measurements: cores and annuli inside the 1.83 m fan duct, peak
//!   swirl 1-15 m/s around Table 2.1's 6.9-9.7 m/s, updraft speeds within
//!   ±20 m/s (twice the largest peak swirl of Table 2.1; what really limits
//!   an updraft is its flux, below). The study's simulator is the ISU
//!   tornado simulator of Haan, Sarkar & Gallus (2008), whose duct and flow
//!   rate the study's Table 2.1 and section 2.1.1 quote; nothing else from
//!   that or later papers is used here.
//! * **Constraints**, on by default (the physics of a closed simulator,
//!   not a fit to data):
//!   - `flux_limit`: the annular updraft's volume flux through its peak
//!     height, the largest through any height, is at most the simulator's
//!     flow rate `Q` (`parameters.flow_rate_m3ps`, Table 2.1: 7.6 m^3/s for
//!     Vane 5). Without a flow rate in the file the limit cannot be
//!     checked, and fitting says so.
//!   - `continuity`: the field is divergence-free: Vz from continuity
//!     (`vertical.source = "continuity"`) and the updraft added with its
//!     radial feed (`updraft_mode = "add"`).
//!
//! Left to callers: which parameters are free and how the log density is
//! used (the fit's multistart, Laplace evidence and sampler, [`crate::fit`]).

use super::config::{VerticalSource, VortexConfig};
use super::error::ParamError;
use super::params::{ParamSlot, ParamSpec, UpdraftMode};
use std::f64::consts::PI;

/// Source of a prior that the file does not give.
pub const DEFAULT_PRIOR_SOURCE: &str =
    "default: uniform over the parameter's physical range (debristrack::wind::param_specs)";

/// The shape of one parameter's prior.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PriorShape {
    /// Uniform on `[lo, hi]`.
    Uniform {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// Normal, truncated to the physical range.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sd: f64,
    },
}

/// One parameter's prior.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamPrior {
    /// The parameter (name, slot, physical range).
    pub spec: ParamSpec,
    /// Its shape.
    pub shape: PriorShape,
    /// Where it comes from.
    pub source: String,
}

impl ParamPrior {
    /// The range the prior puts mass on: a uniform's ends, or a normal's
    /// physical range.
    pub fn support(&self) -> (f64, f64) {
        match self.shape {
            PriorShape::Uniform { lo, hi } => (lo, hi),
            PriorShape::Normal { .. } => (self.spec.min, self.spec.max),
        }
    }

    /// Log density at `x` (normalised, a normal over its truncation);
    /// `-inf` outside the support.
    pub fn log_density(&self, x: f64) -> f64 {
        let (lo, hi) = self.support();
        self.log_density_within(x, lo, hi)
    }

    /// Log density at `x` of the prior restricted to `[lo, hi]` (e.g. the
    /// support narrowed by `--bound`), normalised there: a uniform is
    /// `1 / (hi - lo)`, a normal is truncated to it; `-inf` outside.
    pub fn log_density_within(&self, x: f64, lo: f64, hi: f64) -> f64 {
        if !(x.is_finite() && x >= lo && x <= hi) {
            return f64::NEG_INFINITY;
        }
        match self.shape {
            PriorShape::Uniform { .. } => -(hi - lo).ln(),
            PriorShape::Normal { mean, sd } => {
                let z = (x - mean) / sd;
                let cdf = |v: f64| 0.5 * (1.0 + libm::erf((v - mean) / (sd * 2f64.sqrt())));
                let mass = (cdf(hi) - cdf(lo)).max(f64::MIN_POSITIVE);
                -0.5 * z * z - (sd * (2.0 * PI).sqrt()).ln() - mass.ln()
            }
        }
    }

    /// The point at quantile-like position `u` in `[0, 1]` of the support
    /// (quasi-random starts: linear in the support for both shapes; a
    /// normal's starts cover mean ± 3 sd inside the physical range).
    pub fn spread(&self, u: f64) -> f64 {
        let (lo, hi) = self.support();
        self.spread_within(u, lo, hi)
    }

    /// [`Self::spread`] inside `[lo, hi]`: the whole interval for a
    /// uniform, a normal's mean ± 3 sd clipped to it.
    pub fn spread_within(&self, u: f64, lo: f64, hi: f64) -> f64 {
        let (lo, hi) = match self.shape {
            PriorShape::Uniform { .. } => (lo, hi),
            PriorShape::Normal { mean, sd } => {
                ((mean - 3.0 * sd).max(lo), (mean + 3.0 * sd).min(hi))
            }
        };
        lo + (hi - lo) * u.clamp(0.0, 1.0)
    }

    /// One line for reports: `updraft_mps ~ uniform(-20, 20) [source]`.
    pub fn describe(&self) -> String {
        let shape = match self.shape {
            PriorShape::Uniform { lo, hi } => format!("uniform({lo}, {hi})"),
            PriorShape::Normal { mean, sd } => format!(
                "normal({mean}, {sd}) truncated to {}..{}",
                self.spec.min, self.spec.max
            ),
        };
        format!("{} ~ {shape} ({})", self.spec.name, self.source)
    }
}

/// Every parameter's prior and the constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct Priors {
    /// One per parameter of the vortex's model, in catalogue order.
    pub params: Vec<ParamPrior>,
    /// Keep the updraft's flux within the flow rate.
    pub flux_limit: bool,
    /// Keep the field divergence-free.
    pub continuity: bool,
}

impl Priors {
    /// The prior of parameter `name` (catalogue spelling).
    pub fn get(&self, name: &str) -> Option<&ParamPrior> {
        let name = super::params::canonical_name(name);
        self.params.iter().find(|p| p.spec.name == name)
    }

    /// The prior of the parameter in `slot`.
    pub fn for_slot(&self, slot: ParamSlot) -> Option<&ParamPrior> {
        self.params.iter().find(|p| p.spec.slot == slot)
    }

    /// The constraints as lines for reports.
    pub fn describe_constraints(&self) -> Vec<String> {
        let on = |b: bool| if b { "on" } else { "off" };
        vec![
            format!(
                "constraint flux_limit {}: the updraft's flux through any height <= parameters.flow_rate_m3ps",
                on(self.flux_limit)
            ),
            format!(
                "constraint continuity {}: the wind stays divergence-free (Vz from continuity, updraft added with its feed)",
                on(self.continuity)
            ),
        ]
    }

    /// Why `vortex` breaks a constraint that is on, or `None` when it keeps
    /// them all.
    pub fn violation(&self, vortex: &VortexConfig) -> Option<String> {
        if self.continuity {
            if let Some(why) = continuity_break(vortex) {
                return Some(why);
            }
        }
        if self.flux_limit {
            if let (Some(q), Some(u)) = (vortex.parameters.flow_rate_m3ps, vortex.updraft()) {
                let flux = u.peak_flux_m3ps();
                if flux.abs() > q {
                    return Some(format!(
                        "the updraft carries {flux:.2} m^3/s through its peak height, more than the flow rate Q = {q} m^3/s"
                    ));
                }
            }
        }
        None
    }
}

/// Why `vortex`'s field is not divergence-free whatever its parameters.
pub fn continuity_break(vortex: &VortexConfig) -> Option<String> {
    if vortex.vertical.source != VerticalSource::Continuity {
        return Some(
            "vertical.source is not \"continuity\", so the field is not divergence-free (set priors.continuity = false to allow it)".into(),
        );
    }
    if vortex.parameters.updraft_mode == UpdraftMode::Replace
        && vortex.parameters.updraft_mps != 0.0
    {
        return Some(
            "parameters.updraft_mode = \"replace\" drops the updraft's radial feed, so the field is not divergence-free (set priors.continuity = false to allow it)".into(),
        );
    }
    None
}

impl VortexConfig {
    /// The priors: the file's `[priors]` entries, defaults for the rest
    /// (module docs). Errors name the entry's key (`priors.NAME.uniform`).
    pub fn priors(&self) -> Result<Priors, ParamError> {
        let mut params: Vec<ParamPrior> = self
            .param_specs()
            .into_iter()
            .map(|spec| ParamPrior {
                shape: PriorShape::Uniform {
                    lo: spec.min,
                    hi: spec.max,
                },
                spec,
                source: DEFAULT_PRIOR_SOURCE.into(),
            })
            .collect();
        let mut out = Priors {
            params: Vec::new(),
            flux_limit: true,
            continuity: true,
        };
        if let Some(table) = &self.priors {
            for (key, value) in table {
                match key.as_str() {
                    "flux_limit" | "continuity" => {
                        let b = value.as_bool().ok_or_else(|| {
                            ParamError::new(
                                format!("priors.{key}"),
                                value.to_string(),
                                "must be true or false",
                            )
                        })?;
                        if key == "flux_limit" {
                            out.flux_limit = b;
                        } else {
                            out.continuity = b;
                        }
                    }
                    name => {
                        let spec = self.param_spec(name).map_err(|e| {
                            ParamError::new(format!("priors.{key}"), key.clone(), e.reason)
                        })?;
                        let prior = read_entry(key, value, spec.clone())?;
                        if let Some(p) = params.iter_mut().find(|p| p.spec.slot == spec.slot) {
                            *p = prior;
                        }
                    }
                }
            }
        }
        out.params = params;
        Ok(out)
    }
}

/// One `[priors]` entry for `spec`.
fn read_entry(key: &str, value: &toml::Value, spec: ParamSpec) -> Result<ParamPrior, ParamError> {
    let at = |what: &str| format!("priors.{key}{what}");
    let table = value.as_table().ok_or_else(|| {
        ParamError::new(
            at(""),
            value.to_string(),
            "must be a table: { uniform = [lo, hi], source = \"...\" } or { normal = [mean, sd], source = \"...\" }",
        )
    })?;
    for k in table.keys() {
        if !matches!(k.as_str(), "uniform" | "normal" | "source") {
            return Err(ParamError::new(
                at(&format!(".{k}")),
                k.clone(),
                "unknown key; a prior has uniform or normal, and source",
            ));
        }
    }
    let source = match table.get("source") {
        Some(toml::Value::String(s)) if !s.trim().is_empty() => s.clone(),
        Some(v) => {
            return Err(ParamError::new(
                at(".source"),
                v.to_string(),
                "must be a non-empty string saying where the prior comes from",
            ))
        }
        None => {
            return Err(ParamError::new(
                at(""),
                "no source",
                "every prior needs a source = \"...\" saying where it comes from",
            ))
        }
    };
    let pair = |k: &str| -> Result<Option<[f64; 2]>, ParamError> {
        let Some(v) = table.get(k) else {
            return Ok(None);
        };
        let nums: Option<Vec<f64>> = v.as_array().map(|a| {
            a.iter()
                .filter_map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))
                .collect()
        });
        match nums {
            Some(n) if n.len() == 2 && v.as_array().map(Vec::len) == Some(2) => {
                Ok(Some([n[0], n[1]]))
            }
            _ => Err(ParamError::new(
                at(&format!(".{k}")),
                v.to_string(),
                "must be an array of two numbers",
            )),
        }
    };
    let (lo_phys, hi_phys) = (spec.min, spec.max);
    let range = format!("{lo_phys}..{hi_phys}");
    let shape = match (pair("uniform")?, pair("normal")?) {
        (Some(_), Some(_)) => {
            return Err(ParamError::new(
                at(""),
                "uniform and normal",
                "give one of uniform or normal, not both",
            ))
        }
        (None, None) => {
            return Err(ParamError::new(
                at(""),
                "no shape",
                "give uniform = [lo, hi] or normal = [mean, sd]",
            ))
        }
        (Some([lo, hi]), None) => {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(ParamError::new(
                    at(".uniform"),
                    format!("[{lo}, {hi}]"),
                    "needs finite lo < hi",
                ));
            }
            if lo < lo_phys || hi > hi_phys {
                return Err(ParamError::new(
                    at(".uniform"),
                    format!("[{lo}, {hi}]"),
                    format!(
                        "lies outside {}'s physical range {range} ({})",
                        spec.name, spec.meaning
                    ),
                ));
            }
            PriorShape::Uniform { lo, hi }
        }
        (None, Some([mean, sd])) => {
            if !(mean.is_finite() && sd.is_finite() && sd > 0.0) {
                return Err(ParamError::new(
                    at(".normal"),
                    format!("[{mean}, {sd}]"),
                    "needs a finite mean and sd > 0",
                ));
            }
            if mean < lo_phys || mean > hi_phys {
                return Err(ParamError::new(
                    at(".normal"),
                    format!("[{mean}, {sd}]"),
                    format!(
                        "has its mean outside {}'s physical range {range} ({})",
                        spec.name, spec.meaning
                    ),
                ));
            }
            PriorShape::Normal { mean, sd }
        }
    };
    Ok(ParamPrior {
        spec,
        shape,
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn with_priors(text: &str) -> Result<VortexConfig, crate::wind::WindError> {
        let base = include_str!("../../calibration/vortex-vane5.toml");
        VortexConfig::parse(
            std::path::Path::new("v.toml"),
            &format!("{base}\n[priors]\n{text}\n"),
        )
    }

    #[test]
    fn defaults_cover_the_physical_range() {
        let c = VortexConfig::thesis_vane5();
        let p = c.priors().unwrap();
        assert!(p.flux_limit && p.continuity);
        for q in &p.params {
            assert_eq!(q.support(), (q.spec.min, q.spec.max), "{}", q.spec.name);
            assert_eq!(q.source, DEFAULT_PRIOR_SOURCE);
        }
        let w = p.get("updraft_mps").unwrap();
        assert_relative_eq!(w.log_density(0.0), -(w.spec.max - w.spec.min).ln());
        assert_eq!(w.log_density(w.spec.max + 1.0), f64::NEG_INFINITY);
    }

    #[test]
    fn entries_are_read_and_checked() {
        let c = with_priors(
            "flux_limit = false\ncd_scale = { normal = [1.0, 0.2], source = \"drag of smooth spheres\" }\nupdraft_mps = { uniform = [-3, 3], source = \"test\" }",
        )
        .unwrap();
        let p = c.priors().unwrap();
        assert!(!p.flux_limit);
        let cd = p.get("cd_scale").unwrap();
        assert!(matches!(cd.shape, PriorShape::Normal { .. }));
        // a truncated normal integrates to one over its support
        let (lo, hi) = cd.support();
        let n = 20_000;
        let h = (hi - lo) / n as f64;
        let mass: f64 = (0..n)
            .map(|i| cd.log_density(lo + (i as f64 + 0.5) * h).exp() * h)
            .sum();
        assert_relative_eq!(mass, 1.0, epsilon = 1e-4);
        assert_eq!(p.get("updraft_mps").unwrap().support(), (-3.0, 3.0));
    }

    #[test]
    fn a_prior_outside_the_physical_range_is_refused_at_its_line() {
        let e = with_priors("updraft_mps = { uniform = [-100, 3], source = \"x\" }")
            .unwrap_err()
            .to_string();
        assert!(e.contains("physical range"), "{e}");
        assert!(e.starts_with("v.toml:"), "{e}");
        assert!(!e.starts_with("v.toml:0"), "{e}");
        for bad in [
            "nonsense = { uniform = [0, 1], source = \"x\" }",
            "cd_scale = { uniform = [1, 1.5] }",
            "cd_scale = { normal = [1, 0], source = \"x\" }",
            "cd_scale = { uniform = [1, 1.5], normal = [1, 0.1], source = \"x\" }",
            "flux_limit = 3",
        ] {
            assert!(with_priors(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn constraints_catch_flux_and_continuity() {
        let mut c = VortexConfig::thesis_vane5();
        let p = c.priors().unwrap();
        assert_eq!(p.violation(&c), None);
        c.parameters.updraft_mps = -5.55;
        c.parameters.updraft_radius_m = 0.67;
        assert!(p.violation(&c).unwrap().contains("flow rate"));
        c.parameters.updraft_mps = 1.0;
        c.parameters.updraft_mode = UpdraftMode::Replace;
        assert!(p.violation(&c).unwrap().contains("divergence-free"));
    }
}
