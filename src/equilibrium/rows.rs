//! Solving a list of hanging-object rows (the study's Tables 3.2 and 3.3;
//! Eq. 3.27 / 3.57 through [`super::solve_hang`]; docs/design.md §9).
//!
//! [`solve_rows`] takes a checked [`HangRowsConfig`]: the rows (from
//! [`super::table`] or one case built by the caller), a folder of vortex
//! files, the suspension height, the drag curve, the cylinder coefficients
//! and the pressure-force switch. Each row's vortex is the file in the folder
//! whose `swirl_ratio` is within [`SWIRL_MATCH_TOL`] of the row's, with
//! `Vmax` taken from the row. It returns every row's equilibrium radius and
//! the model lines that describe the run. Reading flags and files, checking
//! the output path and formatting the tables are left to callers.

use super::{solve_hang, HangSetup, SolveError, DEFAULT_SUSPENSION_HEIGHT_M};
use crate::aero::cylinder::CylinderCoefficients;
use crate::aero::drag_fast::FastDragCurve;
use crate::aero::DragCurve;
use crate::equilibrium::table::HangRow;
use crate::error::Location;
use crate::flight::Air;
use crate::io::builtin::builtin_vortex_set;
use crate::object::{ObjectError, ObjectKind, ObjectSpec, RotationMode};
use crate::value_text::show_value;
use crate::wind::{VortexConfig, WindError};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Largest difference between a row's swirl ratio and a vortex file's for
/// the file to be chosen.
pub const SWIRL_MATCH_TOL: f64 = 0.01;
/// Lowest suspension point accepted, m (1 cm above the floor).
pub const MIN_SUSPENSION_HEIGHT_M: f64 = 0.01;
/// Highest suspension point accepted, m (100 m: a laboratory simulator is a
/// few metres tall).
pub const MAX_SUSPENSION_HEIGHT_M: f64 = 100.0;

/// Everything a run of hanging-object rows needs, checked by the caller.
pub struct HangRowsConfig {
    /// The cases.
    pub rows: Vec<HangRow>,
    /// Folder of vortex files (`vortex-*.toml` with a `swirl_ratio`).
    pub vortex_dir: PathBuf,
    /// Height of the suspension point above the floor, m.
    pub suspension_height_m: f64,
    /// Sphere drag curve (tabulated once here).
    pub drag: FastDragCurve,
    /// Cylinder coefficients.
    pub coefficients: CylinderCoefficients,
    /// Include the pressure force.
    pub pressure_force: bool,
    /// The table the rows are from, to name in errors (None: a single case).
    pub table: Option<PathBuf>,
}

impl HangRowsConfig {
    /// A config for `rows` with the force models of `forces` (its drag
    /// curve tabulated once).
    pub fn with_forces(
        rows: Vec<HangRow>,
        vortex_dir: PathBuf,
        suspension_height_m: f64,
        forces: &crate::flight::settings::ForceSettings,
    ) -> Result<Self, crate::aero::AeroError> {
        Ok(HangRowsConfig::new(
            rows,
            vortex_dir,
            suspension_height_m,
            forces.drag_curve()?.as_ref(),
            forces.cylinder_table()?,
            !forces.no_pressure_force,
        ))
    }

    /// A config for `rows` with the drag curve tabulated from `drag`.
    pub fn new(
        rows: Vec<HangRow>,
        vortex_dir: PathBuf,
        suspension_height_m: f64,
        drag: &dyn DragCurve,
        coefficients: CylinderCoefficients,
        pressure_force: bool,
    ) -> Self {
        HangRowsConfig {
            rows,
            vortex_dir,
            suspension_height_m,
            drag: FastDragCurve::new(drag),
            coefficients,
            pressure_force,
            table: None,
        }
    }

    /// The same config, its rows from the table `path` (named in errors).
    pub fn with_table(mut self, path: Option<PathBuf>) -> Self {
        self.table = path;
        self
    }
}

/// Why a list of rows could not be solved.
#[derive(Debug, Error)]
pub enum HangRowsError {
    /// The vortex folder cannot be listed.
    #[error("cannot list vortex folder {}", dir.display())]
    ListVortexDir {
        /// The folder.
        dir: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// No vortex file matches a row's swirl ratio.
    #[error("no vortex file in {} has swirl ratio {} (within {SWIRL_MATCH_TOL}); found: {}", dir.display(), show_value(*swirl), if seen.is_empty() { "none".to_string() } else { seen.join(", ") })]
    NoVortexForSwirl {
        /// The folder.
        dir: PathBuf,
        /// The row's swirl ratio.
        swirl: f64,
        /// The files seen, with their swirl ratios.
        seen: Vec<String>,
    },
    /// A vortex file is bad.
    #[error(transparent)]
    Wind(WindError),
    /// A row's object is impossible.
    #[error("{}", row_place(table, *line))]
    Object {
        /// The table the row is from (None: a single case).
        table: Option<PathBuf>,
        /// The row's 1-based line in its table.
        line: usize,
        /// Why.
        source: ObjectError,
    },
    /// A suspension point outside its range.
    #[error("suspension height = {} m is out of range: must be in [{MIN_SUSPENSION_HEIGHT_M}, {MAX_SUSPENSION_HEIGHT_M}] m (--suspension-height)", show_value(*height_m))]
    SuspensionHeight {
        /// The height, m.
        height_m: f64,
    },
    /// A string too long for the suspension height: hanging straight down,
    /// the object would be (partly) below the floor.
    #[error("{}a string of {string_m} m with the object's lowest point {half_m} m below its centre reaches {} m below the floor from a suspension point {suspension_m} m up; the string plus half the object must be at most the suspension height (--suspension-height)", line_prefix(table, *line), show_value(((string_m + half_m - suspension_m) * 1e4).round() / 1e4))]
    StringTooLong {
        /// The table the row is from, when known.
        table: Option<PathBuf>,
        /// The row's line (0: a single case).
        line: usize,
        /// String length, m.
        string_m: f64,
        /// Half the object's extent along the string, m.
        half_m: f64,
        /// Suspension height, m.
        suspension_m: f64,
    },
    /// A row has no equilibrium.
    #[error("{}", row_place(table, *line))]
    Solve {
        /// The table the row is from (None: a single case).
        table: Option<PathBuf>,
        /// The row's 1-based line in its table.
        line: usize,
        /// Why.
        source: SolveError,
    },
}

impl crate::error::InputFault for HangRowsError {
    fn is_input_fault(&self) -> bool {
        self.is_usage()
    }
}

/// Where a row is: `file:line` of its table, or "the single case".
fn row_place(table: &Option<PathBuf>, line: usize) -> String {
    match table {
        Some(p) => Location::new(p, line, 0).to_string(),
        None => "the single case".to_string(),
    }
}

impl HangRowsError {
    /// Whether the fault is in the input (a usage error, exit code 2): all
    /// but a vortex folder that exists and still cannot be listed.
    pub fn is_usage(&self) -> bool {
        use std::io::ErrorKind::{NotADirectory, NotFound};
        match self {
            HangRowsError::ListVortexDir { source, .. } => {
                matches!(source.kind(), NotFound | NotADirectory)
            }
            _ => true,
        }
    }
}

/// One solved row.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    /// The input row.
    pub row: HangRow,
    /// The equilibrium radius, m.
    pub calculated_r_m: f64,
    /// The vortex file used.
    pub vortex: String,
}

impl Solved {
    /// `100 (calculated - measured) / measured`.
    pub fn percent(&self) -> f64 {
        100.0 * (self.calculated_r_m - self.row.measured_r_m) / self.row.measured_r_m
    }

    /// The study's own `% diff` of its printed r against the measured r.
    pub fn thesis_percent(&self) -> Option<f64> {
        let m = self.row.measured_r_m;
        self.row.thesis_r_m.map(|t| 100.0 * (t - m) / m)
    }

    /// The table's shown values: mass (g), swirl ratio, Vmax (m/s), drop h
    /// (mm), string length l (mm), measured and calculated r (mm).
    pub fn shown_values(&self) -> [f64; 7] {
        let w = &self.row;
        [
            w.mass_kg * 1e3,
            w.swirl_ratio,
            w.v_theta_max_mps,
            w.drop_m * 1e3,
            w.string_length_m * 1e3,
            w.measured_r_m * 1e3,
            self.calculated_r_m * 1e3,
        ]
    }
}

/// The solved rows and the model lines of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct HangRun {
    /// Every row, in order.
    pub solved: Vec<Solved>,
    /// What the run assumed (suspension, forces, vortex files).
    pub models: Vec<String>,
}

/// Every vortex file of `dir` (`vortex-*.toml`, sorted by name), read and
/// checked: a broken one is an error naming it, never skipped, since the
/// caller asked for this folder. A `dir` of `built-in:FOLDER` is the
/// binary's shipped set ([`builtin_vortex_set`]).
pub fn read_vortex_dir(dir: &Path) -> Result<Vec<VortexConfig>, HangRowsError> {
    if let Some(files) = builtin_vortex_set(dir) {
        return files
            .into_iter()
            .map(|f| VortexConfig::parse_builtin(f).map_err(HangRowsError::Wind))
            .collect();
    }
    let entries = std::fs::read_dir(dir).map_err(|source| HangRowsError::ListVortexDir {
        dir: dir.to_path_buf(),
        source,
    })?;
    let mut names: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("vortex-") && n.ends_with(".toml"))
        })
        .collect();
    names.sort();
    names
        .iter()
        .map(|p| VortexConfig::read(p).map_err(HangRowsError::Wind))
        .collect()
}

/// The first of `vortices` (read from `dir`) whose swirl ratio is within
/// [`SWIRL_MATCH_TOL`] of `swirl`.
pub fn pick_vortex(
    vortices: &[VortexConfig],
    dir: &Path,
    swirl: f64,
) -> Result<VortexConfig, HangRowsError> {
    let name = |v: &VortexConfig| v.source().map_or(String::new(), |s| s.to_string());
    if let Some(v) = vortices.iter().find(|v| {
        v.swirl_ratio
            .is_some_and(|s| (s - swirl).abs() <= SWIRL_MATCH_TOL)
    }) {
        return Ok(v.clone());
    }
    let seen = vortices
        .iter()
        .map(|v| match v.swirl_ratio {
            Some(s) => format!("{} ({})", name(v), show_value(s)),
            None => format!("{} (no swirl_ratio)", name(v)),
        })
        .collect();
    Err(HangRowsError::NoVortexForSwirl {
        dir: dir.to_path_buf(),
        swirl,
        seen,
    })
}

/// The vortex file in `dir` whose swirl ratio is within [`SWIRL_MATCH_TOL`]
/// of `swirl` (every vortex file of the folder is read and checked:
/// [`read_vortex_dir`]).
pub fn vortex_for_swirl(dir: &Path, swirl: f64) -> Result<VortexConfig, HangRowsError> {
    pick_vortex(&read_vortex_dir(dir)?, dir, swirl)
}

/// The object of a row: a cylinder when it has a length.
pub fn object_of(row: &HangRow) -> Result<ObjectSpec, ObjectError> {
    let kind = if row.length_m.is_some() {
        ObjectKind::Cylinder
    } else {
        ObjectKind::Sphere
    };
    ObjectSpec::new(
        kind,
        row.diameter_m,
        row.length_m,
        row.mass_kg,
        RotationMode::Fixed,
    )
}

/// `TABLE:N: ` for a row of a known table, `line N: ` for a row of an
/// unnamed one, nothing for a single case (line 0).
fn line_prefix(table: &Option<PathBuf>, line: usize) -> String {
    match (table, line) {
        (_, 0) => String::new(),
        (Some(p), _) => format!("{}: ", Location::new(p, line, 0)),
        (None, _) => format!("line {line}: "),
    }
}

/// The suspension height within [`MIN_SUSPENSION_HEIGHT_M`] to
/// [`MAX_SUSPENSION_HEIGHT_M`], and `row`'s object clear of the floor
/// everywhere on its arc: the string plus half the object's extent along it
/// (a sphere's radius, half a cylinder's length: its axis is along the
/// string) at most the suspension height.
pub fn check_hang_geometry(row: &HangRow, suspension_height_m: f64) -> Result<(), HangRowsError> {
    let h = suspension_height_m;
    if !(MIN_SUSPENSION_HEIGHT_M..=MAX_SUSPENSION_HEIGHT_M).contains(&h) {
        return Err(HangRowsError::SuspensionHeight { height_m: h });
    }
    let half_m = row.length_m.unwrap_or(row.diameter_m) / 2.0;
    if row.string_length_m + half_m > h {
        return Err(HangRowsError::StringTooLong {
            table: None,
            line: row.line,
            string_m: row.string_length_m,
            half_m,
            suspension_m: h,
        });
    }
    Ok(())
}

/// Solve every row of `cfg`.
pub fn solve_rows(cfg: &HangRowsConfig) -> Result<HangRun, HangRowsError> {
    for row in &cfg.rows {
        check_hang_geometry(row, cfg.suspension_height_m).map_err(|e| match e {
            HangRowsError::StringTooLong {
                table: None,
                line,
                string_m,
                half_m,
                suspension_m,
            } => HangRowsError::StringTooLong {
                table: cfg.table.clone(),
                line,
                string_m,
                half_m,
                suspension_m,
            },
            e => e,
        })?;
    }
    let setup = HangSetup {
        suspension_height_m: cfg.suspension_height_m,
        air: Air::default(),
        drag: &cfg.drag,
        coefficients: &cfg.coefficients,
        pressure_force: cfg.pressure_force,
    };
    let mut models = vec![
        format!("suspension point {:.3} m above the floor (an input: the study does not state it; default {DEFAULT_SUSPENSION_HEIGHT_M} m)", cfg.suspension_height_m),
        "relative wind (Vr, 0, Vz): the object moves with the wind tangentially; centrifugal m Vtheta^2 / r".into(),
        format!("sphere drag: {}", cfg.drag.describe()),
        format!("cylinder: axis along the string; coefficients {}", cfg.coefficients.describe()),
        if cfg.pressure_force { "pressure force: sphere surface quadrature; cylinder -V grad P".into() } else { "pressure force: off".into() },
        "buoyancy of the object's own volume, rho = 1.2 kg/m^3, g = 9.81 m/s^2".into(),
    ];
    let mut solved = Vec::with_capacity(cfg.rows.len());
    let mut described: Vec<String> = Vec::new();
    let vortices = read_vortex_dir(&cfg.vortex_dir)?;
    for row in &cfg.rows {
        let mut vortex = pick_vortex(&vortices, &cfg.vortex_dir, row.swirl_ratio)?;
        let path = vortex.source().map_or(String::new(), |s| s.to_string());
        vortex.set_v_theta_max(row.v_theta_max_mps);
        let wind = vortex.build().map_err(HangRowsError::Wind)?;
        if !described.contains(&path) {
            models.push(format!("swirl {}: {path}", row.swirl_ratio));
            models.extend(wind.describe().into_iter().map(|l| format!("  {l}")));
            described.push(path.clone());
        }
        let object = object_of(row).map_err(|source| HangRowsError::Object {
            table: cfg.table.clone(),
            line: row.line,
            source,
        })?;
        let k = vortex.cd_scale();
        let (drag, coefficients);
        let scaled = if k == 1.0 {
            None
        } else {
            drag = cfg.drag.clone().scaled(k);
            coefficients = cfg.coefficients.scaled(k);
            Some(HangSetup {
                drag: &drag,
                coefficients: &coefficients,
                ..setup
            })
        };
        let eq = solve_hang(
            &object,
            row.string_length_m,
            wind.as_ref(),
            scaled.as_ref().unwrap_or(&setup),
        )
        .map_err(|source| HangRowsError::Solve {
            table: cfg.table.clone(),
            line: row.line,
            source,
        })?;
        solved.push(Solved {
            row: *row,
            calculated_r_m: eq.r_m,
            vortex: path.clone(),
        });
    }
    Ok(HangRun { solved, models })
}
