//! Range checks of a vortex configuration and the errors they give: each
//! value's range and message, the sections that belong to one model only,
//! and where in the file the key at fault is.
//!
//! The ranges are those of the models (Eq. 3.1-3.4 and Table 3.1 for the
//! thesis vortex, Eq. 3.18 for the cubic pressure); the models' constructors
//! check them again. Key locations come from the TOML parser's spans
//! ([`toml::Spanned`] keys and values of a `toml::de::DeTable`), so every
//! spelling of a table gives the position of the key itself.
//!
//! Left to callers: reading the file and building the field.

use super::schema::{ModelKind, PressureModel, VerticalSource, VortexConfig};
use crate::io::toml_error::line_col;
use crate::wind::cubic::{CubicPressure, EQ_3_18};
use crate::wind::error::{ParamError, WindError};
use crate::wind::thesis::{
    nonnegative, positive, validate_scales, validate_stations, RadialStation, TABLE_3_1,
};
use crate::wind::translating::Translation;
use std::collections::BTreeMap;
use toml::de::{DeTable, DeValue};

impl VortexConfig {
    /// A range error for `key` (dotted, with optional `[i]`), located at the
    /// key in the source text when it came from there.
    pub(super) fn invalid(&self, e: ParamError) -> WindError {
        let top = e.key.split(['.', '[']).next().unwrap_or("");
        let set_by_caller = self.origin.overridden.contains(&top);
        let (line, column) = if set_by_caller {
            (0, 0)
        } else {
            self.locate(&e.key)
        };
        let reason = if set_by_caller {
            format!(
                "{} (value set by the caller, not read from the file)",
                e.reason
            )
        } else {
            e.reason
        };
        WindError::Invalid {
            path: self.path_for_errors(),
            line,
            column,
            key: e.key,
            value: e.value,
            reason,
        }
    }

    /// Check every value; [`VortexConfig::parse`] and [`VortexConfig::build`] call it.
    pub fn validate(&self) -> Result<(), WindError> {
        self.check().map_err(|e| self.invalid(e))
    }

    fn check(&self) -> Result<(), ParamError> {
        validate_scales(
            self.core_radius_m,
            self.v_theta_max_mps,
            self.air_density_kgpm3,
        )?;
        if let Some(s) = self.swirl_ratio {
            nonnegative("swirl_ratio", s)?;
        }
        let model = self.model;
        let only_for = |present: bool, key: &str, owner: ModelKind| -> Result<(), ParamError> {
            if present && model != owner {
                Err(ParamError::new(
                    key,
                    format!("[{key}]"),
                    format!(
                        "applies to model = \"{}\" only, not \"{}\"",
                        owner.name(),
                        model.name()
                    ),
                ))
            } else {
                Ok(())
            }
        };
        only_for(self.radial.is_some(), "radial", ModelKind::Thesis)?;
        only_for(self.rankine.is_some(), "rankine", ModelKind::Rankine)?;
        only_for(
            self.burgers_rott.is_some(),
            "burgers_rott",
            ModelKind::BurgersRott,
        )?;
        only_for(
            self.baker_sterling.is_some(),
            "baker_sterling",
            ModelKind::BakerSterling,
        )?;
        match model {
            ModelKind::Thesis => {
                validate_stations(&self.thesis_stations()?)?;
            }
            ModelKind::Rankine => {
                if let Some(r) = &self.rankine {
                    nonnegative("rankine.inflow_per_s", r.inflow_per_s)?;
                }
            }
            ModelKind::BurgersRott => match &self.burgers_rott {
                Some(b) => nonnegative("burgers_rott.inflow_per_s", b.inflow_per_s)?,
                None => {
                    return Err(ParamError::new(
                        "model",
                        "\"burgers-rott\"",
                        "needs a [burgers_rott] table with inflow_per_s",
                    ))
                }
            },
            ModelKind::BakerSterling => match &self.baker_sterling {
                Some(b) => {
                    positive("baker_sterling.height_m", b.height_m)?;
                    positive("baker_sterling.swirl", b.swirl)?;
                }
                None => {
                    return Err(ParamError::new(
                        "model",
                        "\"baker-sterling\"",
                        "needs a [baker_sterling] table with height_m and swirl",
                    ))
                }
            },
        }
        match (self.vertical.source, &self.vertical.table) {
            (VerticalSource::Table, None) => {
                return Err(ParamError::new(
                    "vertical.source",
                    "\"table\"",
                    "needs vertical.table, the r_m,z_m,vz_mps file",
                ))
            }
            (VerticalSource::Continuity | VerticalSource::Zero, Some(t)) => {
                return Err(ParamError::new(
                    "vertical.table",
                    format!("{:?}", t.display().to_string()),
                    "is set but vertical.source is not \"table\"",
                ))
            }
            _ => {}
        }
        match self.pressure.model {
            PressureModel::Cubic => {
                self.cubic()?;
            }
            PressureModel::Cyclostrophic => {
                if self.pressure.cubic.is_some() || self.pressure.cubic_clamp_m.is_some() {
                    return Err(ParamError::new(
                        "pressure.model",
                        "\"cyclostrophic\"",
                        "pressure.cubic / cubic_clamp_m are set but the model is not \"cubic\"",
                    ));
                }
            }
        }
        if let Some(t) = &self.translation {
            Translation::new(t.start_m, t.velocity_mps)?;
        }
        self.check_parameters()?;
        self.priors()?;
        self.posterior()?;
        Ok(())
    }

    pub(super) fn thesis_stations(&self) -> Result<Vec<RadialStation>, ParamError> {
        match &self.radial {
            None => Ok(TABLE_3_1.to_vec()),
            Some(r) => r.stations().map_err(|(key, len)| {
                ParamError::new(
                    format!("radial.{key}"),
                    format!("{len} values"),
                    format!(
                        "must have as many values as radial.r_over_rc ({})",
                        r.r_over_rc.len()
                    ),
                )
            }),
        }
    }

    pub(super) fn cubic(&self) -> Result<CubicPressure, ParamError> {
        CubicPressure::new(
            self.pressure.cubic.unwrap_or(EQ_3_18),
            self.pressure.cubic_clamp_m,
        )
    }

    /// Line and column of `key` (`name`, `table.name` or `table.name[i]`) in
    /// the file: the key itself, else (for a default) the nearest enclosing
    /// table that was written, else (0, 0).
    fn locate(&self, key: &str) -> (usize, usize) {
        // A posterior's draws are located row by row; every other array
        // value at its key.
        if key.starts_with("posterior.draws[") {
            if let Some(&at) = self.origin.locations.get(key) {
                return at;
            }
        }
        let mut key = key.split('[').next().unwrap_or(key);
        loop {
            if let Some(&at) = self.origin.locations.get(key) {
                return at;
            }
            match key.rsplit_once('.') {
                Some((table, _)) => key = table,
                None => return (0, 0),
            }
        }
    }
}

/// Line and column of every key of TOML `text`, dotted with its tables
/// (`radial.n`): where its entry starts, i.e. the key, or the `[` of a
/// `[table]` header. Empty if the text does not parse.
pub(super) fn locate_keys(text: &str) -> BTreeMap<String, (usize, usize)> {
    let mut out = BTreeMap::new();
    if let Ok(root) = DeTable::parse(text) {
        collect_keys(root.get_ref(), "", text, &mut out);
    }
    out
}

/// [`locate_keys`] for `table`, whose keys are prefixed with `prefix`.
fn collect_keys(
    table: &DeTable<'_>,
    prefix: &str,
    text: &str,
    out: &mut BTreeMap<String, (usize, usize)>,
) {
    for (key, value) in table.iter() {
        let name = if prefix.is_empty() {
            key.get_ref().to_string()
        } else {
            format!("{prefix}.{}", key.get_ref())
        };
        let start = key.span().start.min(value.span().start);
        out.entry(name.clone())
            .or_insert_with(|| line_col(text, start));
        match value.get_ref() {
            DeValue::Table(inner) => collect_keys(inner, &name, text, out),
            DeValue::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    out.entry(format!("{name}[{i}]"))
                        .or_insert_with(|| line_col(text, item.span().start));
                    if let DeValue::Table(inner) = item.get_ref() {
                        collect_keys(inner, &format!("{name}[{i}]"), text, out);
                    }
                }
            }
            _ => {}
        }
    }
}
