//! The catalogue of a vortex's named parameters: each name `fit --free`
//! takes, the value it stands for ([`ParamSlot`]), its unit, meaning and
//! physical bounds, and the look-up of a name on a [`VortexConfig`]
//! (docs/design.md §14). No thesis equation; the names, defaults and
//! bounds are tabled in [`super::params`].
//!
//! The bounds come from the simulator: its fan duct is 1.83 m across, so no
//! core or annulus lies beyond 0.9 m; Table 2.1's peak speeds are 6.9-9.7
//! m/s; its flow rate `Q` (7.6 m^3/s for Vane 5) spread over the duct is a
//! mean updraft of about 3 m/s, but a narrow annulus carries that flux far
//! faster, so the speed's range is a generous cap ([`MAX_UPDRAFT_MPS`]) and
//! the physical limit is the flux itself (at most `flow_rate_m3ps`, a
//! constraint of [`super::priors`]). Vr scales beyond 3 would make the radial flow faster than the
//! swirl. Left to callers: reading and setting the values
//! ([`VortexConfig::param`], [`VortexConfig::set_param`]) and choosing which
//! to free ([`crate::fit`]).

use super::config::VortexConfig;
use super::error::ParamError;
use super::thesis::TABLE_3_1;
use super::ModelKind;

/// Largest updraft speed of the physical range, m/s: twice the largest
/// peak swirl of Table 2.1 (9.7 m/s). A cap, not a measurement; the flux
/// limit of [`super::priors`] is what bounds a real updraft.
pub const MAX_UPDRAFT_MPS: f64 = 20.0;

/// Which value a parameter is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamSlot {
    /// `core_radius_m`.
    CoreRadius,
    /// `v_theta_max_mps`.
    VThetaMax,
    /// `parameters.decay_exponent`.
    DecayExponent,
    /// `parameters.floor_layer_m`.
    FloorLayer,
    /// `parameters.vr_scale[j]` (0-based station).
    VrScale(usize),
    /// `parameters.updraft_mps`.
    UpdraftSpeed,
    /// `parameters.updraft_radius_m`.
    UpdraftRadius,
    /// `parameters.updraft_width_m`.
    UpdraftWidth,
    /// `parameters.updraft_depth_m`.
    UpdraftDepth,
    /// `parameters.updraft_peak_m`.
    UpdraftPeak,
    /// `parameters.cd_scale`.
    CdScale,
}

/// One named parameter: its meaning, unit and physical bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    /// The name `fit --free` takes.
    pub name: String,
    /// Which value.
    pub slot: ParamSlot,
    /// Unit, for tables.
    pub unit: &'static str,
    /// What it means, one line.
    pub meaning: &'static str,
    /// Lowest physical value.
    pub min: f64,
    /// Highest physical value.
    pub max: f64,
}

/// Every name with its slot, unit, meaning and bounds; `vr_scale_J` for
/// stations `J = 1..=stations`.
pub fn param_specs(stations: usize) -> Vec<ParamSpec> {
    let mut v = vec![
        spec(
            "rc",
            ParamSlot::CoreRadius,
            "m",
            "core radius (radius of peak Vtheta)",
            0.10,
            0.90,
        ),
        spec(
            "vmax",
            ParamSlot::VThetaMax,
            "m/s",
            "peak tangential speed",
            1.0,
            15.0,
        ),
        spec(
            "decay_exponent",
            ParamSlot::DecayExponent,
            "",
            "outer decay exponent b of Eq. 3.3 (Vtheta ~ r^-b beyond the core)",
            0.3,
            1.5,
        ),
        spec(
            "floor_layer_m",
            ParamSlot::FloorLayer,
            "m",
            "depth of the near-floor layer of Vtheta, 1 - exp(-z/d)",
            0.0,
            0.30,
        ),
    ];
    for j in 0..stations {
        v.push(ParamSpec {
            name: format!("vr_scale_{}", j + 1),
            slot: ParamSlot::VrScale(j),
            unit: "",
            meaning: "multiplier of this radial station's Vr (Eq. 3.4), sign included",
            min: -3.0,
            max: 3.0,
        });
    }
    v.extend([
        spec(
            "updraft_mps",
            ParamSlot::UpdraftSpeed,
            "m/s",
            "peak speed of the annular updraft",
            -MAX_UPDRAFT_MPS,
            MAX_UPDRAFT_MPS,
        ),
        spec(
            "updraft_radius_m",
            ParamSlot::UpdraftRadius,
            "m",
            "radius of the updraft annulus' peak",
            0.0,
            0.90,
        ),
        spec(
            "updraft_width_m",
            ParamSlot::UpdraftWidth,
            "m",
            "Gaussian half-width of the annulus",
            0.05,
            0.90,
        ),
        spec(
            "updraft_depth_m",
            ParamSlot::UpdraftDepth,
            "m",
            "near-floor depth over which the updraft rises from zero",
            0.01,
            0.50,
        ),
        spec(
            "updraft_peak_m",
            ParamSlot::UpdraftPeak,
            "m",
            "height of the updraft's peak",
            0.05,
            1.50,
        ),
        spec(
            "cd_scale",
            ParamSlot::CdScale,
            "",
            "multiplier of the sphere's Cd and the cylinder's coefficients",
            0.5,
            2.0,
        ),
    ]);
    v
}

fn spec(
    name: &str,
    slot: ParamSlot,
    unit: &'static str,
    meaning: &'static str,
    min: f64,
    max: f64,
) -> ParamSpec {
    ParamSpec {
        name: name.to_string(),
        slot,
        unit,
        meaning,
        min,
        max,
    }
}

/// Other spellings accepted for a name (the file's keys).
pub fn canonical_name(name: &str) -> &str {
    match name {
        "core_radius_m" => "rc",
        "v_theta_max_mps" => "vmax",
        other => other,
    }
}

impl VortexConfig {
    /// How many radial stations the thesis model has (0 for other models).
    pub fn station_count(&self) -> usize {
        match self.model {
            ModelKind::Thesis => self
                .radial
                .as_ref()
                .map_or(TABLE_3_1.len(), |r| r.r_over_rc.len()),
            _ => 0,
        }
    }

    /// The parameters this configuration's model has.
    pub fn param_specs(&self) -> Vec<ParamSpec> {
        let mut v = param_specs(self.station_count());
        if self.model != ModelKind::Thesis {
            v.retain(|s| s.slot != ParamSlot::DecayExponent);
        }
        v
    }

    /// The spec named `name` (either spelling), or why there is none.
    pub fn param_spec(&self, name: &str) -> Result<ParamSpec, ParamError> {
        let want = canonical_name(name);
        if let Some(s) = self.param_specs().into_iter().find(|s| s.name == want) {
            return Ok(s);
        }
        let known = param_specs(self.station_count().max(TABLE_3_1.len()));
        let station = want
            .strip_prefix("vr_scale_")
            .is_some_and(|n| n.parse::<usize>().is_ok());
        let reason = if station || known.iter().any(|s| s.name == want) {
            format!(
                "is not a parameter of this vortex (model = \"{}\", {} radial stations)",
                self.model.name(),
                self.station_count()
            )
        } else {
            format!(
                "is not a parameter name; known: {}",
                self.param_specs()
                    .iter()
                    .map(|s| s.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        Err(ParamError::new("parameter", name, reason))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_and_foreign_names_are_refused() {
        let c = VortexConfig::thesis_vane5();
        let e = c.param_spec("vr_scale_9").map(|_| ()).unwrap_err();
        assert!(
            e.reason.contains("not a parameter of this vortex"),
            "{}",
            e.reason
        );
        let e = c.param_spec("nonsense").map(|_| ()).unwrap_err();
        assert!(e.reason.contains("known: rc, vmax"), "{}", e.reason);
        let r = VortexConfig::new(ModelKind::Rankine, 0.4, 9.7);
        assert!(r.param_spec("decay_exponent").is_err());
        assert!(r.param_spec("updraft_mps").is_ok());
    }
}
