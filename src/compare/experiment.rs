//! Reading a measured trajectory: a track from `debristrack track`
//! (`time_s,x_m,y_m,z_m,...`) or a bare series of radial locations
//! (`time_s,radial_location_m` or `time_s,experimental_radial_location_m`,
//! as the study's tables hold), optionally with the study's own numerical
//! column `thesis_numerical_radial_location_m`.
//!
//! Optional standard uncertainties (the first-order propagation `track`
//! writes with `--pixel-sigma`) ride along: `sigma_radial_location_mm` (or
//! `sigma_radial_location_m`) on either kind of file, and
//! `sigma_x_mm,sigma_y_mm,sigma_z_mm` on tracks. They are held in metres; a
//! row with an empty sigma cell gets NaN there, and a file whose sigma cells
//! are all empty (no pixel sigma was known) has none (`None`). A negative
//! sigma is refused at its line and column. What the sigmas mean for the
//! comparison is the caller's ([`super::table`]).

use super::columns::{check_experiment_columns, Layout, POSITION_COLUMNS};
use super::CompareError;
use crate::io::{CsvError, CsvReader};
use crate::track::track_csv::check_track_value;
use crate::Vec3;
use std::path::{Path, PathBuf};

/// Fewest experimental points a comparison accepts.
pub const MIN_POINTS: usize = 2;
/// Smallest experimental radial location, m (0.5 mm: the centre of the
/// smallest object, [`crate::object::MIN_SIZE_M`], resting on the floor; a
/// percent difference needs a value above 0).
pub const MIN_RADIAL_LOCATION_M: f64 = 0.5 * crate::object::MIN_SIZE_M;
/// Largest experimental radial location, m (100 m, as the largest start).
pub const MAX_RADIAL_LOCATION_M: f64 = crate::object::MAX_START_M;
/// Largest magnitude of an experiment's time, s: the longest simulated
/// flight ([`crate::sim::config::MAX_T_MAX_S`]), far beyond a laboratory trial.
pub const MAX_TIME_S: f64 = crate::sim::config::MAX_T_MAX_S;
/// Largest measured final velocity (`--final-velocity`), m/s: the
/// simulator's own speed limit ([`crate::sim::MAX_SPEED_MPS`]).
pub const MAX_FINAL_VELOCITY_MPS: f64 = crate::sim::MAX_SPEED_MPS;
/// Columns of the radial location's standard uncertainty with their scale
/// to metres, in order of preference.
pub const SIGMA_RADIAL_COLUMNS: [(&str, f64); 2] = [
    ("sigma_radial_location_mm", 1e-3),
    ("sigma_radial_location_m", 1.0),
];
/// Columns of a track's per-axis standard uncertainties, mm.
pub const SIGMA_XYZ_COLUMNS: [&str; 3] = ["sigma_x_mm", "sigma_y_mm", "sigma_z_mm"];

/// A measured trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// The file it came from.
    pub source: PathBuf,
    /// Times, s, strictly increasing.
    pub times_s: Vec<f64>,
    /// Radial locations (distance from the vortex origin), m.
    pub radial_m: Vec<f64>,
    /// Full positions, vortex frame, m (tracks only).
    pub positions_m: Option<Vec<Vec3>>,
    /// The study's numerical radial locations, m, when the file has them.
    pub thesis_m: Option<Vec<f64>>,
    /// Standard uncertainty of each radial location, m (NaN on a row that
    /// left it empty; `None` when the file has no such values).
    pub sigma_radial_m: Option<Vec<f64>>,
    /// Standard uncertainties of each position along x, y, z, m (tracks
    /// only; NaN where empty; `None` when the file has no such values).
    pub sigma_xyz_m: Option<Vec<Vec3>>,
}

impl Experiment {
    /// Experimental final velocity: distance between the last two points
    /// times the frame rate implied by their times (docs/design.md §8).
    pub fn final_velocity_mps(&self) -> Option<f64> {
        let n = self.times_s.len();
        if n < 2 {
            return None;
        }
        let dt = self.times_s[n - 1] - self.times_s[n - 2];
        let d = match &self.positions_m {
            Some(p) => (p[n - 1] - p[n - 2]).norm(),
            // A bare series only has the change of radial location.
            None => (self.radial_m[n - 1] - self.radial_m[n - 2]).abs(),
        };
        Some(d / dt)
    }

    /// The start position: the first tracked point, or `None` for a series.
    pub fn start_position_m(&self) -> Option<Vec3> {
        self.positions_m.as_ref().and_then(|p| p.first().copied())
    }

    /// The standard uncertainty of radial location `k`, m, when known.
    pub fn sigma_radial_at(&self, k: usize) -> Option<f64> {
        self.sigma_radial_m
            .as_ref()
            .and_then(|v| v.get(k).copied())
            .filter(|s| s.is_finite())
    }
}

/// Field `i` of the current row as a standard uncertainty in metres (`scale`
/// converts the column's unit): NaN when empty, an error when negative.
fn read_sigma<R: std::io::Read>(
    row: &CsvReader<R>,
    i: usize,
    scale: f64,
) -> Result<f64, CompareError> {
    match row.opt_f64(i)? {
        None => Ok(f64::NAN),
        Some(v) => {
            let name = row.names().get(i).cloned().unwrap_or_default();
            Ok(row.check_non_negative(&name, v)? * scale)
        }
    }
}

/// `v`, or `None` when it holds no finite value.
fn keep_known<T>(v: Vec<T>, known: impl Fn(&T) -> bool) -> Option<Vec<T>> {
    v.iter().any(known).then_some(v)
}

/// Read an experiment file (track or bare series).
pub fn read_experiment(path: &Path) -> Result<Experiment, CompareError> {
    parse_experiment(path, &read_experiment_bytes(path)?)
}

/// The bytes of `path`, read once through [`crate::io::bounded`] (so a pipe
/// works and an endless source stops at the limit); parse them with
/// [`parse_experiment`], hash them for [`super::fit_role`].
pub fn read_experiment_bytes(path: &Path) -> Result<Vec<u8>, CompareError> {
    use std::io::Read;
    let mut reader = crate::io::bounded::open(path).map_err(|source| CsvError::Open {
        path: path.to_path_buf(),
        source,
    })?;
    let mut bytes = Vec::new();
    reader
        .read_to_end(&mut bytes)
        .map_err(|source| CsvError::Read {
            path: path.to_path_buf(),
            line: bytes.iter().filter(|b| **b == b'\n').count() + 1,
            source,
        })?;
    Ok(bytes)
}

/// An experiment from the bytes of the file `path` (named in errors).
pub fn parse_experiment(path: &Path, bytes: &[u8]) -> Result<Experiment, CompareError> {
    let probe = CsvReader::from_reader(path, bytes, &["time_s"], true)?;
    let layout = check_experiment_columns(path, probe.header_line(), probe.names())?;
    let has = |c: &str| probe.column(c).is_some();
    let track = layout == Layout::Track;
    let thesis_col = has("thesis_numerical_radial_location_m");
    let sigma_radial_col = SIGMA_RADIAL_COLUMNS.into_iter().find(|(c, _)| has(c));
    let sigma_xyz_cols = track && SIGMA_XYZ_COLUMNS.iter().all(|c| has(c));
    drop(probe);
    let mut required: Vec<&str> = vec!["time_s"];
    match layout {
        Layout::Track => required.extend(POSITION_COLUMNS),
        Layout::Series(c) => required.push(c),
    }
    let mut r = CsvReader::from_reader(path, bytes, &required, true)?;
    let idx: Vec<usize> = required.iter().map(|c| r.column(c).unwrap_or(0)).collect();
    let ti = r.column("thesis_numerical_radial_location_m");
    let valued: Vec<(usize, &str)> = ["outside_grid", "pairing"]
        .into_iter()
        .filter_map(|c| r.column(c).map(|i| (i, c)))
        .collect();
    let sri = sigma_radial_col.and_then(|(c, scale)| r.column(c).map(|i| (i, scale)));
    let sxi: Option<Vec<usize>> = sigma_xyz_cols.then(|| {
        SIGMA_XYZ_COLUMNS
            .iter()
            .filter_map(|c| r.column(c))
            .collect()
    });
    let mut sigma_radial = Vec::new();
    let mut sigma_xyz = Vec::new();
    let mut e = Experiment {
        source: path.to_path_buf(),
        times_s: Vec::new(),
        radial_m: Vec::new(),
        positions_m: track.then(Vec::new),
        thesis_m: thesis_col.then(Vec::new),
        sigma_radial_m: None,
        sigma_xyz_m: None,
    };
    let mut last: Option<(f64, usize)> = None;
    // Columns are chosen at run time, so fields are read by index.
    while r.next_record()? {
        r.check_field_count()?;
        let row = &r;
        let row_line = row.line();
        let t = row.f64(idx[0])?;
        if t.abs() > MAX_TIME_S {
            return Err(CompareError::Range {
                path: path.to_path_buf(),
                line: row_line,
                unit: "s",
                what: "time_s",
                value: t,
                min: -MAX_TIME_S,
                max: MAX_TIME_S,
            });
        }
        for &(i, name) in &valued {
            check_track_value(name, row.field(i)).map_err(|expected| CompareError::Value {
                path: path.to_path_buf(),
                line: row_line,
                column: i + 1,
                name: name.to_string(),
                text: row.field(i).to_string(),
                expected,
            })?;
        }
        if let Some((prev, line)) = last {
            if t <= prev {
                return Err(CompareError::Times {
                    path: path.to_path_buf(),
                    line: row_line,
                    time_s: t,
                    previous_s: prev,
                    previous_line: line,
                });
            }
        }
        last = Some((t, row_line));
        e.times_s.push(t);
        let (radial, what) = if let Some(p) = e.positions_m.as_mut() {
            let q = Vec3::new(row.f64(idx[1])?, row.f64(idx[2])?, row.f64(idx[3])?);
            p.push(q);
            (q.norm(), "radial location |(x_m, y_m, z_m)|")
        } else {
            (row.f64(idx[1])?, required[1])
        };
        if !(MIN_RADIAL_LOCATION_M..=MAX_RADIAL_LOCATION_M).contains(&radial) {
            return Err(CompareError::Range {
                path: path.to_path_buf(),
                line: row_line,
                unit: "m",
                what,
                value: radial,
                min: MIN_RADIAL_LOCATION_M,
                max: MAX_RADIAL_LOCATION_M,
            });
        }
        e.radial_m.push(radial);
        if let (Some(v), Some(i)) = (e.thesis_m.as_mut(), ti) {
            v.push(row.opt_f64(i)?.unwrap_or(f64::NAN));
        }
        if let Some((i, scale)) = sri {
            sigma_radial.push(read_sigma(row, i, scale)?);
        }
        if let Some(c) = &sxi {
            let mut s = Vec3::zeros();
            for (k, &i) in c.iter().enumerate() {
                s[k] = read_sigma(row, i, 1e-3)?;
            }
            sigma_xyz.push(s);
        }
    }
    e.sigma_radial_m = keep_known(sigma_radial, |s| s.is_finite());
    e.sigma_xyz_m = keep_known(sigma_xyz, |s| s.iter().any(|v| v.is_finite()));
    if e.times_s.len() < MIN_POINTS {
        return Err(CompareError::TooFew {
            path: path.to_path_buf(),
            points: e.times_s.len(),
        });
    }
    Ok(e)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn read(text: &str) -> Result<Experiment, CompareError> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("e.csv");
        std::fs::write(&path, text).unwrap();
        read_experiment(&path)
    }

    const TRACK: &str =
        "time_s,x_m,y_m,z_m,sigma_x_mm,sigma_y_mm,sigma_z_mm,sigma_radial_location_mm\n";

    #[test]
    fn sigma_columns_are_read_in_metres_with_nan_for_empty_cells() {
        let e = read(&format!(
            "{TRACK}0,0.3,0.4,0.2,0.5,1.5,0.4,0.6\n0.1,0.3,0.4,0.1,,,,\n"
        ))
        .unwrap();
        let r = e.sigma_radial_m.as_ref().unwrap();
        assert_relative_eq!(r[0], 0.6e-3, epsilon = 1e-15);
        assert!(r[1].is_nan());
        assert_eq!(e.sigma_radial_at(0), Some(r[0]));
        assert_eq!(e.sigma_radial_at(1), None);
        let xyz = e.sigma_xyz_m.as_ref().unwrap();
        assert_relative_eq!(xyz[0], Vec3::new(0.5e-3, 1.5e-3, 0.4e-3), epsilon = 1e-15);
        assert!(xyz[1].iter().all(|v| v.is_nan()));
        // A bare series may carry the radial sigma in metres.
        let s =
            read("time_s,radial_location_m,sigma_radial_location_m\n0,0.4,0.002\n1,0.5,0.003\n")
                .unwrap();
        assert_eq!(s.sigma_radial_m, Some(vec![0.002, 0.003]));
        assert_eq!(s.sigma_xyz_m, None);
    }

    #[test]
    fn all_empty_or_absent_sigmas_are_none() {
        let e = read(&format!("{TRACK}0,0.3,0.4,0.2,,,,\n0.1,0.3,0.4,0.1,,,,\n")).unwrap();
        assert_eq!((e.sigma_radial_m, e.sigma_xyz_m), (None, None));
        let e = read("time_s,x_m,y_m,z_m\n0,0.3,0.4,0.2\n0.1,0.3,0.4,0.1\n").unwrap();
        assert_eq!(e.sigma_radial_at(0), None);
        assert_eq!((e.sigma_radial_m, e.sigma_xyz_m), (None, None));
    }

    #[test]
    fn a_negative_or_unreadable_sigma_names_its_line_and_column() {
        let e = read(&format!(
            "{TRACK}0,0.3,0.4,0.2,0.5,1.5,0.4,0.6\n0.1,0.3,0.4,0.1,0.5,-1.5,0.4,0.6\n"
        ))
        .unwrap_err()
        .to_string();
        assert!(e.contains("e.csv:3:6") && e.contains("sigma_y_mm"), "{e}");
        assert!(e.contains("negative"), "{e}");
        let e = read("time_s,radial_location_m,sigma_radial_location_mm\n0,0.4,1\n1,0.5,inf\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("e.csv:3:3") && e.contains("not finite"), "{e}");
    }
}
