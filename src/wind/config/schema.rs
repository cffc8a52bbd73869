//! The vortex file's schema: the serde structs of every table and key
//! (module docs of [`super`] for the format), with their defaults.
//!
//! Implements no equations; the models are in the sibling modules of
//! [`crate::wind`]. Left to callers: range checks ([`super::validate`]) and
//! building the field ([`super::build`]).

use crate::io::toml_error::{exact_four_opt, exact_two};
use crate::wind::cubic::EQ_3_18;
use crate::wind::params::ParametersConfig;
use crate::wind::thesis::{RadialStation, TABLE_3_1};
use crate::wind::DEFAULT_AIR_DENSITY_KGPM3;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Which vortex model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// The study's vortex, Eq. 3.1-3.4 ([`ThesisVortex`](crate::wind::ThesisVortex)).
    Thesis,
    /// Rankine vortex ([`RankineVortex`](crate::wind::RankineVortex)).
    Rankine,
    /// Burgers-Rott vortex ([`BurgersRottVortex`](crate::wind::BurgersRottVortex)).
    BurgersRott,
    /// Baker & Sterling (2017) vortex ([`BakerSterlingVortex`](crate::wind::BakerSterlingVortex)).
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
    pub(super) fn stations(&self) -> Result<Vec<RadialStation>, (&'static str, usize)> {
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
    /// A `r_m,z_m,vz_mps` table ([`VzTable`](crate::wind::VzTable)).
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
    #[serde(default, deserialize_with = "exact_four_opt")]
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
    #[serde(deserialize_with = "exact_two")]
    pub velocity_mps: [f64; 2],
    /// Centre at `t = 0`, m.
    #[serde(default, deserialize_with = "exact_two")]
    pub start_m: [f64; 2],
}

/// Where a configuration came from, for error locations.
#[derive(Debug, Clone, PartialEq, Default)]
pub(super) struct Origin {
    /// The file (None: built in code).
    pub(super) path: Option<PathBuf>,
    /// Line and column of every key in the file, dotted with its tables
    /// (`radial.n`), whatever the spelling ([`super::validate`]).
    pub(super) locations: BTreeMap<String, (usize, usize)>,
    /// Top-level keys or tables changed by setters after parsing.
    pub(super) overridden: Vec<&'static str>,
    /// What a configuration built in code is (None: from a file).
    pub(super) built_in: Option<&'static str>,
    /// The shipped file it was parsed from (None: a file on disk or code).
    pub(super) builtin_file: Option<&'static crate::io::builtin::BuiltinFile>,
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
    /// The unmeasured parts of the wind ([`crate::wind::params`]).
    #[serde(default)]
    pub parameters: ParametersConfig,
    /// `[priors]`, as written ([`VortexConfig::priors`] reads it).
    #[serde(default)]
    pub priors: Option<toml::Table>,
    /// `[posterior]`, as written ([`VortexConfig::posterior`] reads it).
    #[serde(default)]
    pub posterior: Option<toml::Table>,
    /// Where a fitted file came from (data, objective, free parameters,
    /// tool version); informational, shown in run headers.
    #[serde(default)]
    pub provenance: Option<BTreeMap<String, toml::Value>>,
    #[serde(skip)]
    pub(super) origin: Origin,
}

/// The simulator's flow rate at the Vane-5 setting, m^3/s (Table 2.1).
pub const VANE5_FLOW_RATE_M3PS: f64 = 7.6;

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
            parameters: ParametersConfig::default(),
            priors: None,
            posterior: None,
            provenance: None,
            origin: Origin {
                built_in: Some("built in code"),
                ..Origin::default()
            },
        }
    }

    /// The built-in default: the same vortex as `calibration/vortex-vane5.toml`
    /// (rc 0.40 m, Vmax 9.7 m/s, swirl 0.65, Table 3.1, continuity Vz,
    /// Eq. 3.18 pressure, flow rate Q = 7.6 m^3/s).
    pub fn thesis_vane5() -> Self {
        let mut c = VortexConfig::new(ModelKind::Thesis, 0.40, 9.7);
        c.swirl_ratio = Some(0.65);
        c.radial = Some(RadialConfig::table_3_1());
        c.pressure = PressureConfig {
            model: PressureModel::Cubic,
            cubic: Some(EQ_3_18),
            cubic_clamp_m: None,
        };
        c.parameters.flow_rate_m3ps = Some(VANE5_FLOW_RATE_M3PS);
        c.origin.built_in =
            Some("built-in Vane-5 default (the calibration/vortex-vane5.toml vortex)");
        c
    }
}
