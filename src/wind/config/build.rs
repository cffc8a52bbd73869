//! Building the wind field a vortex configuration describes: the model,
//! then the wrappers for a replaced Vz, a cubic pressure (Eq. 3.18 by
//! default) and translation, and the header lines naming where it came from.
//!
//! The models and their equations are in the sibling modules of
//! [`crate::wind`]. Left to callers: using the field.

use super::schema::{ModelKind, PressureModel, VerticalSource, VortexConfig};
use crate::wind::baker_sterling::BakerSterlingVortex;
use crate::wind::burgers_rott::BurgersRottVortex;
use crate::wind::cubic::WithCubicPressure;
use crate::wind::error::{ParamError, WindError};
use crate::wind::limits::{check_field_speeds, MAX_FIELD_SPEED_MPS};
use crate::wind::params::UpdraftMode;
use crate::wind::rankine::RankineVortex;
use crate::wind::thesis::ThesisVortex;
use crate::wind::translating::{Translating, Translation};
use crate::wind::updraft::Tuned;
use crate::wind::vz_table::{VerticalOverride, VzTable, WithVertical};
use crate::wind::WindField;
use crate::Vec3;

impl VortexConfig {
    /// Validate and build the wind field: the model, then any Vz override,
    /// cubic pressure and translation. Reads the Vz table if one is named.
    pub fn build(&self) -> Result<Box<dyn WindField>, WindError> {
        self.validate()?;
        let rho = self.air_density_kgpm3;
        let (rc, vmax) = (self.core_radius_m, self.v_theta_max_mps);
        let inv = |e: ParamError| self.invalid(e);
        let mut field: Box<dyn WindField> = match self.model {
            ModelKind::Thesis => {
                let stations = self.thesis_stations().map_err(inv)?;
                let scale = self
                    .parameters
                    .vr_scale
                    .clone()
                    .unwrap_or_else(|| vec![1.0; stations.len()]);
                Box::new(
                    ThesisVortex::new(rc, vmax, &stations, rho)
                        .and_then(|v| v.with_tuning(self.parameters.decay_exponent, &scale))
                        .map_err(inv)?,
                )
            }
            ModelKind::Rankine => {
                let alpha = self.rankine.as_ref().map_or(0.0, |r| r.inflow_per_s);
                Box::new(RankineVortex::new(rc, vmax, alpha, rho).map_err(inv)?)
            }
            ModelKind::BurgersRott => {
                let a = self.burgers_rott.as_ref().map_or(0.0, |b| b.inflow_per_s);
                Box::new(BurgersRottVortex::new(rc, vmax, a, rho).map_err(inv)?)
            }
            ModelKind::BakerSterling => {
                let (zm, s) = self
                    .baker_sterling
                    .as_ref()
                    .map_or((0.0, 0.0), |b| (b.height_m, b.swirl));
                Box::new(BakerSterlingVortex::new(rc, vmax, zm, s, rho).map_err(inv)?)
            }
        };
        match (self.vertical.source, &self.vertical.table) {
            (VerticalSource::Zero, _) => {
                field = Box::new(WithVertical::new(field, VerticalOverride::Zero))
            }
            (VerticalSource::Table, Some(path)) => {
                let table = VzTable::read(path)?;
                field = Box::new(WithVertical::new(field, VerticalOverride::Table(table)));
            }
            _ => {}
        }
        let p = &self.parameters;
        let updraft = self.updraft();
        if p.floor_layer_m > 0.0 || updraft.is_some() || p.updraft_mode == UpdraftMode::Replace {
            field = Box::new(Tuned::new(field, p.floor_layer_m, updraft, p.updraft_mode));
        }
        if self.pressure.model == PressureModel::Cubic {
            field = Box::new(WithCubicPressure::new(field, self.cubic().map_err(inv)?));
        }
        if let Some(t) = &self.translation {
            field = Box::new(Translating::new(
                field,
                Translation::new(t.start_m, t.velocity_mps).map_err(inv)?,
            ));
        }
        if let Some((r_m, z_m, speed_mps)) = check_field_speeds(field.as_ref(), rc) {
            return Err(WindError::Implausible {
                path: self.path_for_errors(),
                r_m,
                z_m,
                speed_mps,
                max_mps: MAX_FIELD_SPEED_MPS,
            });
        }
        let mut header = vec![match (&self.origin.path, self.origin.builtin_file) {
            (_, Some(f)) => format!("vortex file: {}", f.label()),
            (Some(p), None) => format!("vortex file: {}", p.display()),
            (None, None) => format!(
                "vortex: {}",
                self.origin.built_in.unwrap_or("built in code")
            ),
        }];
        if !self.origin.overridden.is_empty() {
            header.push(format!(
                "changed by the caller: {}",
                self.origin.overridden.join(", ")
            ));
        }
        if let Some(s) = self.swirl_ratio {
            header.push(format!("swirl ratio (informational): {s}"));
        }
        if p.cd_scale != 1.0 {
            header.push(format!(
                "aerodynamic coefficients times {} (parameters.cd_scale; applied by the force model)",
                p.cd_scale
            ));
        }
        if let Some(w) = self.flux_warning() {
            header.push(format!("warning: {w}"));
        }
        if let Some(prov) = &self.provenance {
            for (k, v) in prov {
                header.push(format!("provenance {k}: {}", show_provenance(k, v)));
            }
        }
        Ok(Box::new(Labelled {
            inner: field,
            header,
        }))
    }
}

/// Adds header lines (source file, caller changes, swirl ratio) to a field's
/// description; everything else passes through.
#[derive(Debug)]
struct Labelled {
    inner: Box<dyn WindField>,
    header: Vec<String>,
}

impl WindField for Labelled {
    forward_wind_field!(inner: velocity, pressure, pressure_gradient, core_radius_m, centre_m);
    forward_wind_field!(inner: is_axisymmetric_steady, pressure_is_radial);
    fn describe(&self) -> Vec<String> {
        let mut lines = self.header.clone();
        lines.extend(self.inner.describe());
        lines
    }
}

/// Provenance lists written by `fit` as long reports (the basins, the
/// sampler's diagnostics, the priors): a run header shows their first and
/// last lines and says where the rest is; every other key is shown whole.
pub const CONDENSED_PROVENANCE: [&str; 3] = ["basins", "sampler", "priors"];

/// One provenance value for a run header (see [`CONDENSED_PROVENANCE`]).
fn show_provenance(key: &str, v: &toml::Value) -> String {
    let text = |i: &toml::Value| {
        i.as_str()
            .map_or_else(|| i.to_string(), |s| s.trim().to_string())
    };
    match v.as_array() {
        Some(items) if items.len() > 2 && CONDENSED_PROVENANCE.contains(&key) => format!(
            "{}; ...; {} ({} lines in the vortex file's [provenance])",
            text(&items[0]),
            text(&items[items.len() - 1]),
            items.len()
        ),
        _ => v.to_string(),
    }
}
