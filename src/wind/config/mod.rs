//! Vortex description files (`calibration/vortex-*.toml`) and building a
//! [`WindField`](crate::wind::WindField) from them.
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
//! ([`CubicPressure`](crate::wind::CubicPressure)) for any model.
//!
//! Unknown keys, missing required keys, wrong types and out-of-range values
//! are errors naming the file, line and column (a section that belongs to
//! another model is an error too). A range error points at the **key** that
//! holds the bad value (for a whole table, its `[table]` header or key; for a
//! default, the table it belongs in), found from the spans the TOML parser
//! records, so `[radial]` tables, dotted keys (`radial.n = ...`) and inline
//! tables (`radial = { n = ... }`) all locate alike. After
//! [`VortexConfig::parse`], a relative `vertical.table` has been resolved
//! against the TOML's folder.
//!
//! The parts: `schema` (the serde structs), `validate` (ranges, messages,
//! locations) and `build` (the wind field). Left to callers: choosing the
//! file, and any override of its values (the setters here record them).

mod build;
mod schema;
mod validate;
mod validate_params;

pub use schema::{
    BakerSterlingConfig, BurgersRottConfig, ModelKind, PressureConfig, PressureModel, RadialConfig,
    RankineConfig, TranslationConfig, VerticalConfig, VerticalSource, VortexConfig,
};

use super::error::WindError;
use crate::io::builtin::{BuiltinFile, CalibrationSource};
use crate::io::toml_error::parse_toml;
use schema::Origin;
use std::path::{Path, PathBuf};

/// Name used in errors for a configuration that came from no file.
const BUILT_IN_NAME: &str = "<built-in vortex>";

impl VortexConfig {
    /// Read a vortex file; a relative `vertical.table` is resolved against
    /// the file's folder.
    pub fn read(path: &Path) -> Result<VortexConfig, WindError> {
        let text = crate::io::bounded::read_text(path).map_err(|source| WindError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        VortexConfig::parse(path, &text)
    }

    /// Read a vortex from a file or from the binary's shipped files. A
    /// built-in vortex that names a relative `vertical.table` is an error:
    /// it has no folder to resolve it against (export it with
    /// `calibration export` and give the table beside it).
    pub fn read_source(source: &CalibrationSource) -> Result<VortexConfig, WindError> {
        match source {
            CalibrationSource::File(p) => VortexConfig::read(p),
            CalibrationSource::Builtin(f) => VortexConfig::parse_builtin(f),
        }
    }

    /// Parse a shipped vortex file (see [`VortexConfig::read_source`]).
    pub fn parse_builtin(file: &'static BuiltinFile) -> Result<VortexConfig, WindError> {
        let path = CalibrationSource::Builtin(file).path_for_errors();
        let mut c: VortexConfig = parse_toml(file.text).map_err(|f| WindError::Parse {
            path: path.clone(),
            line: f.line,
            column: f.column,
            message: f.message,
        })?;
        let locations = validate::locate_keys(file.text);
        if let Some(t) = c.vertical.table.as_ref().filter(|t| t.is_relative()) {
            let (line, column) = locations.get("vertical.table").copied().unwrap_or((0, 0));
            return Err(WindError::Invalid {
                path,
                line,
                column,
                key: "vertical.table".into(),
                value: t.display().to_string(),
                reason: "a built-in vortex has no folder to find a relative table in; write it out with `debristrack calibration export DIR` and pass --vortex DIR/...".into(),
            });
        }
        c.origin = Origin {
            path: Some(path),
            locations,
            overridden: Vec::new(),
            built_in: None,
            builtin_file: Some(file),
        };
        c.validate()?;
        Ok(c)
    }

    /// Parse and validate vortex TOML `text`; `path_for_errors` names it in
    /// errors and its folder anchors a relative `vertical.table`.
    pub fn parse(path_for_errors: &Path, text: &str) -> Result<VortexConfig, WindError> {
        let mut c: VortexConfig = parse_toml(text).map_err(|f| WindError::Parse {
            path: path_for_errors.to_path_buf(),
            line: f.line,
            column: f.column,
            message: f.message,
        })?;
        c.origin = Origin {
            path: Some(path_for_errors.to_path_buf()),
            locations: validate::locate_keys(text),
            overridden: Vec::new(),
            built_in: None,
            builtin_file: None,
        };
        if let Some(t) = c.vertical.table.take() {
            let base = path_for_errors.parent().unwrap_or(Path::new(""));
            c.vertical.table = Some(if t.is_relative() { base.join(t) } else { t });
        }
        c.validate()?;
        Ok(c)
    }

    /// The file this configuration was read from, if any (none for a
    /// built-in one: see [`VortexConfig::source`]).
    pub fn source_path(&self) -> Option<&Path> {
        match self.origin.builtin_file {
            Some(_) => None,
            None => self.origin.path.as_deref(),
        }
    }

    /// The file or shipped file this configuration was read from, if any.
    pub fn source(&self) -> Option<CalibrationSource> {
        match (self.origin.builtin_file, &self.origin.path) {
            (Some(f), _) => Some(CalibrationSource::Builtin(f)),
            (None, Some(p)) => Some(CalibrationSource::File(p.clone())),
            (None, None) => None,
        }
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
}

#[cfg(test)]
mod tests;
