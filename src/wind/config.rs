//! Vortex description files (`calibration/vortex-*.toml`) and building a
//! [`WindField`] from them.
//!
//! ```toml
//! model = "thesis"            # thesis | rankine | burgers-rott | baker-sterling
//! core_radius_m = 0.40        # rc, m (required)
//! v_theta_max_mps = 9.7       # peak tangential speed, m/s (required)
//! swirl_ratio = 0.65          # optional, informational
//! air_density_kgpm3 = 1.2     # optional, default 1.2
//!
//! [radial]                    # model = "thesis" only; default Table 3.1
//! r_over_rc = [1, 2, 3, 4]
//! c1 = [18.84, -2.35, -2.40, -0.40]
//! c2 = [2.28, 3.74, 3.16, 0.17]
//! n  = [3.21, 1.00, 0.69, 0.02]
//!
//! [vertical]                  # optional
//! source = "continuity"       # continuity (default) | table | zero
//! table = "vz.csv"            # source = "table" only; relative to the TOML's folder
//!
//! [pressure]                  # optional
//! model = "cubic"             # cubic | cyclostrophic (default)
//! cubic = [29.3, -157.29, 281.658, -176.81]   # a3, a2, a1, a0; default Eq. 3.18
//! cubic_clamp_m = 1.789       # optional override of the clamp radius
//!
//! [rankine]                   # model = "rankine" only, optional
//! inflow_per_s = 0.0          # alpha, default 0
//!
//! [burgers_rott]              # model = "burgers-rott": required
//! inflow_per_s = 2.0          # a: Vr = -a r, Vz = 2 a z
//!
//! [baker_sterling]            # model = "baker-sterling": required
//! height_m = 0.15             # zm, height of peak inflow
//! swirl = 1.5                 # the model's S = V/|U| at (rm, zm)
//!
//! [translation]               # optional
//! velocity_mps = [0.0, 0.0]   # centre velocity over the floor
//! start_m = [0.0, 0.0]        # centre at t = 0, default the origin
//! ```
//!
//! `vertical.source = "continuity"` means each model's own Vz: derived from
//! continuity for the thesis vortex, analytic (and divergence-free) for the
//! others. `table` and `zero` replace it. `pressure.model = "cubic"` replaces
//! the model's cyclostrophic pressure with a clamped cubic
//! ([`CubicPressure`]) for any model.
//!
//! Unknown keys, missing required keys, wrong types and out-of-range values
//! are errors naming the file, line and column (for range errors, the line of
//! the key; a section that belongs to another model is an error too). After
//! [`VortexConfig::parse`], a relative `vertical.table` has been resolved
//! against the TOML's folder.

use super::baker_sterling::BakerSterlingVortex;
use super::burgers_rott::BurgersRottVortex;
use super::cubic::{CubicPressure, WithCubicPressure, EQ_3_18};
use super::error::{line_col, ParamError, WindError};
use super::rankine::RankineVortex;
use super::thesis::{validate_stations, RadialStation, ThesisVortex, TABLE_3_1};
use super::translating::{Translating, Translation};
use super::vz_table::{VerticalOverride, VzTable, WithVertical};
use super::{WindField, DEFAULT_AIR_DENSITY_KGPM3};
use crate::Vec3;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Name used in errors for a configuration that came from no file.
const BUILT_IN_NAME: &str = "<built-in vortex>";

/// Which vortex model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// The study's vortex, Eq. 3.1-3.4 ([`ThesisVortex`]).
    Thesis,
    /// Rankine vortex ([`RankineVortex`]).
    Rankine,
    /// Burgers-Rott vortex ([`BurgersRottVortex`]).
    BurgersRott,
    /// Baker & Sterling (2017) vortex ([`BakerSterlingVortex`]).
    BakerSterling,
}

impl ModelKind {
    /// The spelling used in vortex files.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Thesis => "thesis",
            ModelKind::Rankine => "rankine",
            ModelKind::BurgersRott => "burgers-rott",
            ModelKind::BakerSterling => "baker-sterling",
        }
    }
}

/// `[radial]`: the stations of Eq. 3.4 (equal-length arrays).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RadialConfig {
    /// Station radii over rc, increasing.
    pub r_over_rc: Vec<f64>,
    /// `C1` per station.
    pub c1: Vec<f64>,
    /// `C2` per station (> 0).
    pub c2: Vec<f64>,
    /// `n` per station (>= 0).
    pub n: Vec<f64>,
}

impl RadialConfig {
    /// Table 3.1 (Vane 5).
    pub fn table_3_1() -> Self {
        RadialConfig {
            r_over_rc: TABLE_3_1.iter().map(|s| s.r_over_rc).collect(),
            c1: TABLE_3_1.iter().map(|s| s.c1).collect(),
            c2: TABLE_3_1.iter().map(|s| s.c2).collect(),
            n: TABLE_3_1.iter().map(|s| s.n).collect(),
        }
    }

    /// The stations, if the arrays have equal lengths (else the key of the
    /// first array that differs from `r_over_rc` and its length).
    fn stations(&self) -> Result<Vec<RadialStation>, (&'static str, usize)> {
        let k = self.r_over_rc.len();
        for (key, len) in [
            ("c1", self.c1.len()),
            ("c2", self.c2.len()),
            ("n", self.n.len()),
        ] {
            if len != k {
                return Err((key, len));
            }
        }
        Ok((0..k)
            .map(|i| RadialStation {
                r_over_rc: self.r_over_rc[i],
                c1: self.c1[i],
                c2: self.c2[i],
                n: self.n[i],
            })
            .collect())
    }
}

/// Where Vz comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VerticalSource {
    /// The model's own Vz (from continuity for the thesis vortex).
    #[default]
    Continuity,
    /// A `r_m,z_m,vz_mps` table ([`VzTable`]).
    Table,
    /// Zero.
    Zero,
}

/// `[vertical]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerticalConfig {
    /// Where Vz comes from.
    #[serde(default)]
    pub source: VerticalSource,
    /// The table for `source = "table"` (resolved against the TOML's folder).
    #[serde(default)]
    pub table: Option<PathBuf>,
}

/// Which pressure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PressureModel {
    /// A clamped radial cubic (Eq. 3.18 by default).
    Cubic,
    /// `dP/dr = rho Vtheta^2 / r`, `P -> 0` far away.
    #[default]
    Cyclostrophic,
}

/// `[pressure]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressureConfig {
    /// Which pressure.
    #[serde(default)]
    pub model: PressureModel,
    /// Cubic coefficients `[a3, a2, a1, a0]` (Pa, r in m); default Eq. 3.18.
    #[serde(default)]
    pub cubic: Option<[f64; 4]>,
    /// Clamp radius override, m.
    #[serde(default)]
    pub cubic_clamp_m: Option<f64>,
}

/// `[rankine]`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RankineConfig {
    /// Inflow parameter alpha, 1/s (default 0).
    #[serde(default)]
    pub inflow_per_s: f64,
}

/// `[burgers_rott]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BurgersRottConfig {
    /// Strain rate `a`, 1/s: `Vr = -a r`, `Vz = 2 a z`.
    pub inflow_per_s: f64,
}

/// `[baker_sterling]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BakerSterlingConfig {
    /// `zm`, height of the peak inflow, m.
    pub height_m: f64,
    /// The model's swirl ratio `S` (tangential over radial speed at `(rm, zm)`).
    pub swirl: f64,
}

/// `[translation]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TranslationConfig {
    /// Centre velocity over the floor `(vx, vy)`, m/s.
    pub velocity_mps: [f64; 2],
    /// Centre at `t = 0`, m.
    #[serde(default)]
    pub start_m: [f64; 2],
}

/// Where a configuration came from, for error locations.
#[derive(Debug, Clone, PartialEq, Default)]
struct Origin {
    /// The file (None: built in code).
    path: Option<PathBuf>,
    /// Its text, to find the line of a key.
    text: Option<String>,
    /// Top-level keys or tables changed by setters after parsing.
    overridden: Vec<&'static str>,
    /// What a configuration built in code is (None: from a file).
    built_in: Option<&'static str>,
}

/// A vortex description (module docs for the file format).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VortexConfig {
    /// Which model.
    pub model: ModelKind,
    /// Core radius rc, m.
    pub core_radius_m: f64,
    /// Peak tangential speed, m/s (for Baker-Sterling: at `(rm, zm)`).
    pub v_theta_max_mps: f64,
    /// Simulator swirl ratio, informational.
    #[serde(default)]
    pub swirl_ratio: Option<f64>,
    /// Air density for cyclostrophic pressure, kg/m^3.
    #[serde(default = "default_air_density")]
    pub air_density_kgpm3: f64,
    /// Eq. 3.4 stations (thesis model; None: Table 3.1).
    #[serde(default)]
    pub radial: Option<RadialConfig>,
    /// Vertical velocity source.
    #[serde(default)]
    pub vertical: VerticalConfig,
    /// Pressure model.
    #[serde(default)]
    pub pressure: PressureConfig,
    /// Rankine parameters.
    #[serde(default)]
    pub rankine: Option<RankineConfig>,
    /// Burgers-Rott parameters.
    #[serde(default)]
    pub burgers_rott: Option<BurgersRottConfig>,
    /// Baker-Sterling parameters.
    #[serde(default)]
    pub baker_sterling: Option<BakerSterlingConfig>,
    /// Optional translation of the vortex centre.
    #[serde(default)]
    pub translation: Option<TranslationConfig>,
    #[serde(skip)]
    origin: Origin,
}

fn default_air_density() -> f64 {
    DEFAULT_AIR_DENSITY_KGPM3
}

impl VortexConfig {
    /// A configuration of `model` with defaults for everything optional
    /// (Table 3.1, continuity Vz, cyclostrophic pressure, no translation).
    /// Burgers-Rott and Baker-Sterling still need their sections set.
    pub fn new(model: ModelKind, core_radius_m: f64, v_theta_max_mps: f64) -> Self {
        VortexConfig {
            model,
            core_radius_m,
            v_theta_max_mps,
            swirl_ratio: None,
            air_density_kgpm3: DEFAULT_AIR_DENSITY_KGPM3,
            radial: None,
            vertical: VerticalConfig::default(),
            pressure: PressureConfig::default(),
            rankine: None,
            burgers_rott: None,
            baker_sterling: None,
            translation: None,
            origin: Origin {
                built_in: Some("built in code"),
                ..Origin::default()
            },
        }
    }

    /// The built-in default: the same vortex as `calibration/vortex-vane5.toml`
    /// (rc 0.40 m, Vmax 9.7 m/s, swirl 0.65, Table 3.1, continuity Vz,
    /// Eq. 3.18 pressure).
    pub fn thesis_vane5() -> Self {
        let mut c = VortexConfig::new(ModelKind::Thesis, 0.40, 9.7);
        c.swirl_ratio = Some(0.65);
        c.radial = Some(RadialConfig::table_3_1());
        c.pressure = PressureConfig {
            model: PressureModel::Cubic,
            cubic: Some(EQ_3_18),
            cubic_clamp_m: None,
        };
        c.origin.built_in =
            Some("built-in Vane-5 default (the calibration/vortex-vane5.toml vortex)");
        c
    }

    /// Read a vortex file; a relative `vertical.table` is resolved against
    /// the file's folder.
    pub fn read(path: &Path) -> Result<VortexConfig, WindError> {
        let text = std::fs::read_to_string(path).map_err(|source| WindError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        VortexConfig::parse(path, &text)
    }

    /// Parse and validate vortex TOML `text`; `path_for_errors` names it in
    /// errors and its folder anchors a relative `vertical.table`.
    pub fn parse(path_for_errors: &Path, text: &str) -> Result<VortexConfig, WindError> {
        let mut c: VortexConfig = toml::from_str(text).map_err(|e| {
            let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((0, 0));
            WindError::Parse {
                path: path_for_errors.to_path_buf(),
                line,
                column,
                message: e.message().trim().to_string(),
            }
        })?;
        c.origin = Origin {
            path: Some(path_for_errors.to_path_buf()),
            text: Some(text.to_string()),
            overridden: Vec::new(),
            built_in: None,
        };
        if let Some(t) = c.vertical.table.take() {
            let base = path_for_errors.parent().unwrap_or(Path::new(""));
            c.vertical.table = Some(if t.is_relative() { base.join(t) } else { t });
        }
        c.validate()?;
        Ok(c)
    }

    /// The file this configuration was read from, if any.
    pub fn source_path(&self) -> Option<&Path> {
        self.origin.path.as_deref()
    }

    /// Set the peak tangential speed (used by `hang` per table row).
    pub fn set_v_theta_max(&mut self, v_theta_max_mps: f64) {
        self.v_theta_max_mps = v_theta_max_mps;
        self.mark("v_theta_max_mps");
    }

    /// Set the core radius.
    pub fn set_core_radius(&mut self, core_radius_m: f64) {
        self.core_radius_m = core_radius_m;
        self.mark("core_radius_m");
    }

    /// Set the air density.
    pub fn set_air_density(&mut self, air_density_kgpm3: f64) {
        self.air_density_kgpm3 = air_density_kgpm3;
        self.mark("air_density_kgpm3");
    }

    /// Use the model's own Vz (continuity-derived for the thesis vortex).
    pub fn set_vertical_continuity(&mut self) {
        self.vertical = VerticalConfig::default();
        self.mark("vertical");
    }

    /// Use `Vz = 0`.
    pub fn set_vertical_zero(&mut self) {
        self.vertical = VerticalConfig {
            source: VerticalSource::Zero,
            table: None,
        };
        self.mark("vertical");
    }

    /// Take Vz from a table file (path used as given).
    pub fn set_vertical_table(&mut self, table: PathBuf) {
        self.vertical = VerticalConfig {
            source: VerticalSource::Table,
            table: Some(table),
        };
        self.mark("vertical");
    }

    /// Choose the pressure model. Switching to cyclostrophic drops any cubic
    /// coefficients; switching to cubic keeps them (default Eq. 3.18).
    pub fn set_pressure(&mut self, model: PressureModel) {
        self.pressure.model = model;
        if model == PressureModel::Cyclostrophic {
            self.pressure.cubic = None;
            self.pressure.cubic_clamp_m = None;
        }
        self.mark("pressure");
    }

    /// Set (or remove, with `None`) the translation of the vortex centre.
    pub fn set_translation(&mut self, translation: Option<TranslationConfig>) {
        self.translation = translation;
        self.mark("translation");
    }

    fn mark(&mut self, key: &'static str) {
        if !self.origin.overridden.contains(&key) {
            self.origin.overridden.push(key);
        }
    }

    /// Name of the source for errors.
    fn path_for_errors(&self) -> PathBuf {
        self.origin
            .path
            .clone()
            .unwrap_or_else(|| PathBuf::from(BUILT_IN_NAME))
    }

    /// A range error for `key` (dotted, with optional `[i]`), located at the
    /// key's line in the source text when it came from there.
    fn invalid(&self, e: ParamError) -> WindError {
        let top = e.key.split(['.', '[']).next().unwrap_or("");
        let set_by_caller = self.origin.overridden.contains(&top);
        let (line, column) = match (&self.origin.text, set_by_caller) {
            (Some(text), false) => key_location(text, &e.key),
            _ => (0, 0),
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
        positive("core_radius_m", self.core_radius_m)?;
        positive("v_theta_max_mps", self.v_theta_max_mps)?;
        positive("air_density_kgpm3", self.air_density_kgpm3)?;
        if let Some(s) = self.swirl_ratio {
            if !(s.is_finite() && s >= 0.0) {
                return Err(ParamError::new("swirl_ratio", s, "must be finite and >= 0"));
            }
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
        Ok(())
    }

    fn thesis_stations(&self) -> Result<Vec<RadialStation>, ParamError> {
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

    fn cubic(&self) -> Result<CubicPressure, ParamError> {
        CubicPressure::new(
            self.pressure.cubic.unwrap_or(EQ_3_18),
            self.pressure.cubic_clamp_m,
        )
    }

    /// Validate and build the wind field: the model, then any Vz override,
    /// cubic pressure and translation. Reads the Vz table if one is named.
    pub fn build(&self) -> Result<Box<dyn WindField>, WindError> {
        self.validate()?;
        let rho = self.air_density_kgpm3;
        let (rc, vmax) = (self.core_radius_m, self.v_theta_max_mps);
        let inv = |e: ParamError| self.invalid(e);
        let mut field: Box<dyn WindField> = match self.model {
            ModelKind::Thesis => Box::new(
                ThesisVortex::new(rc, vmax, &self.thesis_stations().map_err(inv)?, rho)
                    .map_err(inv)?,
            ),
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
        if self.pressure.model == PressureModel::Cubic {
            field = Box::new(WithCubicPressure::new(field, self.cubic().map_err(inv)?));
        }
        if let Some(t) = &self.translation {
            field = Box::new(Translating::new(
                field,
                Translation::new(t.start_m, t.velocity_mps).map_err(inv)?,
            ));
        }
        let mut header = vec![match &self.origin.path {
            Some(p) => format!("vortex file: {}", p.display()),
            None => format!(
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
        Ok(Box::new(Labelled {
            inner: field,
            header,
        }))
    }
}

/// `value` must be finite and > 0.
fn positive(key: &str, value: f64) -> Result<(), ParamError> {
    super::thesis::positive(key, value)
}

/// `value` must be finite and >= 0.
fn nonnegative(key: &str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(key, value, "must be finite and >= 0"))
    }
}

/// Line and column of `key` (`name`, `table.name` or `table.name[i]`) in
/// TOML `text`: the line assigning `name` inside `[table]`, else the
/// `[table]` header (for a bare `name`, a `[name]` header), else (0, 0).
fn key_location(text: &str, key: &str) -> (usize, usize) {
    let key = key.split('[').next().unwrap_or(key);
    let (table, name) = match key.split_once('.') {
        Some((t, n)) => (Some(t), n),
        None => (None, key),
    };
    let mut current: Option<String> = None;
    let mut header_at = None;
    let mut offset = 0usize;
    for line in text.split_inclusive('\n') {
        let start = offset;
        offset += line.len();
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        if let Some(rest) = trimmed.strip_prefix('[') {
            let name_end = rest.find(']').unwrap_or(rest.len());
            let section = rest[..name_end].trim().trim_matches('[').trim().to_string();
            // A key without a table may name a table itself (`radial`).
            if header_at.is_none() && section == table.unwrap_or(name) {
                header_at = Some(start + indent);
            }
            current = Some(section);
            continue;
        }
        if current.as_deref() != table {
            continue;
        }
        if let Some(rest) = trimmed.strip_prefix(name) {
            if rest.trim_start().starts_with('=') {
                return line_col(text, start + indent);
            }
        }
    }
    header_at.map_or((0, 0), |at| line_col(text, at))
}

/// Adds header lines (source file, caller changes, swirl ratio) to a field's
/// description; everything else passes through.
#[derive(Debug)]
struct Labelled {
    inner: Box<dyn WindField>,
    header: Vec<String>,
}

impl WindField for Labelled {
    fn velocity(&self, p: Vec3, t: f64) -> Vec3 {
        self.inner.velocity(p, t)
    }
    fn pressure(&self, p: Vec3, t: f64) -> f64 {
        self.inner.pressure(p, t)
    }
    fn pressure_gradient(&self, p: Vec3, t: f64) -> Vec3 {
        self.inner.pressure_gradient(p, t)
    }
    fn core_radius_m(&self) -> f64 {
        self.inner.core_radius_m()
    }
    fn centre_m(&self, t: f64) -> Vec3 {
        self.inner.centre_m(t)
    }
    fn describe(&self) -> Vec<String> {
        let mut lines = self.header.clone();
        lines.extend(self.inner.describe());
        lines
    }
    fn is_axisymmetric_steady(&self) -> bool {
        self.inner.is_axisymmetric_steady()
    }
    fn pressure_is_radial(&self) -> bool {
        self.inner.pressure_is_radial()
    }
}

#[cfg(test)]
#[path = "config_tests.rs"]
mod tests;
