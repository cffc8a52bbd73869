//! Reading a measured trajectory: a track from `debristrack track`
//! (`time_s,x_m,y_m,z_m,...`) or a bare series of radial locations
//! (`time_s,radial_location_m` or `time_s,experimental_radial_location_m`,
//! as the study's tables hold), optionally with the study's own numerical
//! column `thesis_numerical_radial_location_m`.

use super::CompareError;
use crate::io::CsvReader;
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
}

/// Read an experiment file (track or bare series).
pub fn read_experiment(path: &Path) -> Result<Experiment, CompareError> {
    let probe = CsvReader::open(path, &["time_s"], true)?;
    let has = |c: &str| probe.column(c).is_some();
    let track = has("x_m") && has("y_m") && has("z_m");
    let radial_col = ["radial_location_m", "experimental_radial_location_m"]
        .into_iter()
        .find(|c| has(c));
    let thesis_col = has("thesis_numerical_radial_location_m");
    drop(probe);
    let mut required: Vec<&str> = vec!["time_s"];
    if track {
        required.extend(["x_m", "y_m", "z_m"]);
    } else if let Some(c) = radial_col {
        required.push(c);
    } else {
        return Err(CompareError::Shape {
            path: path.to_path_buf(),
            why: "neither a track (x_m, y_m, z_m) nor a series (radial_location_m or experimental_radial_location_m)".into(),
        });
    }
    let mut r = CsvReader::open(path, &required, true)?;
    let idx: Vec<usize> = required.iter().map(|c| r.column(c).unwrap_or(0)).collect();
    let ti = r.column("thesis_numerical_radial_location_m");
    let mut e = Experiment {
        source: path.to_path_buf(),
        times_s: Vec::new(),
        radial_m: Vec::new(),
        positions_m: track.then(Vec::new),
        thesis_m: thesis_col.then(Vec::new),
    };
    let mut last: Option<(f64, usize)> = None;
    // Columns are chosen at run time, so fields are read by index.
    while r.next_record()? {
        r.check_field_count()?;
        let row = &r;
        let row_line = row.line();
        let t = row.f64(idx[0])?;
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
    }
    if e.times_s.len() < MIN_POINTS {
        return Err(CompareError::TooFew {
            path: path.to_path_buf(),
            points: e.times_s.len(),
        });
    }
    Ok(e)
}
