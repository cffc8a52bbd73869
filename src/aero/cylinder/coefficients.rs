//! The cylinder's force and moment coefficient table: reading, checking,
//! bilinear interpolation in (pitch, yaw) over the first quadrant, and the
//! symmetry extension to every wind direction (see the
//! [module docs](super) for the sign rules).

use super::model::CrossflowModel;
use crate::aero::error::{self, AeroError, TableFault};
use crate::interp::{find_bracket, interpolate_bilinear};
use crate::Vec3;
use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

/// Force and moment coefficients in body (principal) axes:
/// `F = cf q A_p`, `M = cm q A_p D` (Eq. 2.32-2.33, 3.34-3.35).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coeffs {
    /// `[C_Fx, C_Fy, C_Fz]`.
    pub cf: Vec3,
    /// `[C_Mx, C_My, C_Mz]`, about the cylinder centre.
    pub cm: Vec3,
}

/// The study's coefficients at pitch 0, yaw 0 (Eq. 2.34).
pub const EQ_2_34: Coeffs = Coeffs {
    cf: Vec3::new(0.04, 1.01, -0.21),
    cm: Vec3::new(-0.56, 0.08, 0.06),
};

/// The header of a cylinder coefficient file.
pub const CYLINDER_TABLE_HEADER: [&str; 8] = [
    "pitch_deg",
    "yaw_deg",
    "cfx",
    "cfy",
    "cfz",
    "cmx",
    "cmy",
    "cmz",
];

/// Smallest angle a table may hold, degrees.
pub const TABLE_ANGLE_MIN_DEG: f64 = 0.0;

/// Largest angle a table may hold, degrees (tables cover the first quadrant
/// of pitch and yaw, and symmetry gives the rest).
pub const TABLE_ANGLE_MAX_DEG: f64 = 90.0;

/// Fewest rows: a 2 x 2 grid.
pub const CYLINDER_TABLE_MIN_ROWS: usize = 4;
/// Largest magnitude of a force or moment coefficient in a table (100: a
/// bluff body's coefficients are of order 1).
pub const MAX_TABLE_COEFFICIENT: f64 = 100.0;

/// Wind components smaller than this (unit wind, body axes) count as lying
/// on a symmetry plane: the table's own value is used there, unflipped.
pub const SYMMETRY_PLANE_TOL: f64 = 1e-12;

/// The shipped model file's text (`calibration/cylinder-3to1-coefficients.csv`).
pub const BUILTIN_TABLE_TEXT: &str = crate::io::builtin::CYLINDER_COEFFICIENTS_TEXT;

/// The shipped file's name, used in messages.
pub const BUILTIN_TABLE_NAME: &str = "built-in: cylinder-3to1-coefficients";

/// A coefficient table on a rectangular pitch x yaw grid over
/// `[0, 90] x [0, 90]` degrees, interpolated bilinearly in (pitch, yaw) and
/// extended to all angles by the cylinder's symmetries.
#[derive(Debug, Clone, PartialEq)]
pub struct CylinderCoefficients {
    pitch_deg: Vec<f64>,
    yaw_deg: Vec<f64>,
    pitch_rad: Vec<f64>,
    yaw_rad: Vec<f64>,
    /// Row-major: `values[ip * yaw_rad.len() + iy]`, `[cf.., cm..]`.
    values: Vec<[f64; 6]>,
    source: String,
}

impl CylinderCoefficients {
    /// The shipped model for a 3:1 cylinder (a stated model anchored at
    /// Eq. 2.34, not measurements: see its file header).
    pub fn builtin() -> Self {
        let path = Path::new(BUILTIN_TABLE_NAME);
        parse_cylinder_table(path, BUILTIN_TABLE_TEXT).unwrap_or_else(|_| {
            // Unreachable while the shipped file parses (a test checks it);
            // the same model built in code keeps this infallible.
            Self::from_model(
                &CrossflowModel::CRAWFORD_3TO1,
                &[0.0, 30.0, 60.0, 90.0],
                EQ_2_34,
                BUILTIN_TABLE_NAME,
            )
        })
    }

    /// A table sampled from `model` on `grid_deg` (both axes), with every
    /// yaw-0 node set to `yaw0` (the broadside anchor). `grid_deg` must
    /// start at 0 and end at 90, increasing.
    pub(crate) fn from_model(
        model: &CrossflowModel,
        grid_deg: &[f64],
        yaw0: Coeffs,
        name: &str,
    ) -> Self {
        let rad: Vec<f64> = grid_deg.iter().map(|d| d.to_radians()).collect();
        let mut values = Vec::with_capacity(rad.len() * rad.len());
        for &p in &rad {
            for &y in &rad {
                let c = if y == 0.0 { yaw0 } else { model.coeffs(p, y) };
                values.push(pack(c));
            }
        }
        CylinderCoefficients {
            pitch_deg: grid_deg.to_vec(),
            yaw_deg: grid_deg.to_vec(),
            pitch_rad: rad.clone(),
            yaw_rad: rad,
            values,
            source: name.to_string(),
        }
    }

    /// The pitch grid, degrees.
    pub fn pitch_grid_deg(&self) -> &[f64] {
        &self.pitch_deg
    }

    /// The yaw grid, degrees.
    pub fn yaw_grid_deg(&self) -> &[f64] {
        &self.yaw_deg
    }

    /// The table's value at grid node `(ip, iy)`, if it exists.
    pub fn node(&self, ip: usize, iy: usize) -> Option<Coeffs> {
        if ip < self.pitch_rad.len() && iy < self.yaw_rad.len() {
            self.values
                .get(ip * self.yaw_rad.len() + iy)
                .map(|v| unpack(*v))
        } else {
            None
        }
    }

    /// The same table with every force and moment coefficient times `k` (a
    /// calibration multiplier, `parameters.cd_scale`); `k = 1` returns a copy.
    pub fn scaled(&self, k: f64) -> Self {
        let mut c = self.clone();
        if k != 1.0 {
            c.values
                .iter_mut()
                .for_each(|v| v.iter_mut().for_each(|x| *x *= k));
            c.source = format!("{} times {k} (cd_scale)", c.source);
        }
        c
    }

    /// One line saying where the table came from (for run reports).
    pub fn describe(&self) -> String {
        format!(
            "cylinder coefficients {} ({} pitch x {} yaw, bilinear, symmetric extension)",
            self.source,
            self.pitch_rad.len(),
            self.yaw_rad.len()
        )
    }

    /// Coefficients at wind-tunnel pitch `theta` and yaw `mu`, any angles
    /// (radians). Non-finite angles give NaN coefficients.
    ///
    /// At exactly yaw 0 (broadside) the folded input pitch picks the row, so
    /// a table's `(pitch, 0)` rows come back as given.
    pub fn lookup(&self, pitch_rad: f64, yaw_rad: f64) -> Coeffs {
        if !(pitch_rad.is_finite() && yaw_rad.is_finite()) {
            return nan_coeffs();
        }
        let (st, ct) = pitch_rad.sin_cos();
        let (sm, cm) = yaw_rad.sin_cos();
        let u = Vec3::new(-sm * ct, cm, -sm * st);
        let p = st.abs().atan2(ct.abs());
        let y = sm.abs().atan2(cm.abs());
        self.apply(p, y, octant_signs(u))
    }

    /// Coefficients for a relative wind given in body axes (any length).
    /// A zero or non-finite wind gives NaN coefficients.
    pub fn lookup_wind(&self, u_body: Vec3) -> Coeffs {
        let n = u_body.norm();
        if !(n > 0.0 && n.is_finite()) {
            return nan_coeffs();
        }
        let u = u_body / n;
        let p = u[2].abs().atan2(u[0].abs());
        let y = u[0].hypot(u[2]).atan2(u[1].abs());
        self.apply(p, y, octant_signs(u))
    }

    /// [`Self::lookup_wind`] for a unit wind `u` whose pitch and yaw (as
    /// [`super::pitch_yaw_of_wind_in_body`] gives them) are already known.
    pub(crate) fn lookup_unit(&self, u: Vec3, pitch_rad: f64, yaw_rad: f64) -> Coeffs {
        let y = yaw_rad.min(PI - yaw_rad).max(0.0);
        let a = pitch_rad.abs();
        let p = if a > FRAC_PI_2 { PI - a } else { a };
        self.apply(p, y, octant_signs(u))
    }

    /// Bilinear value at first-quadrant `(p, y)` with the octant's signs.
    fn apply(&self, p: f64, y: f64, s: [f64; 3]) -> Coeffs {
        let v = self.bilinear(p, y);
        let det = s[0] * s[1] * s[2];
        Coeffs {
            cf: Vec3::new(s[0] * v[0], s[1] * v[1], s[2] * v[2]),
            cm: Vec3::new(det * s[0] * v[3], det * s[1] * v[4], det * s[2] * v[5]),
        }
    }

    fn bilinear(&self, p: f64, y: f64) -> [f64; 6] {
        let (ip, tp) = find_bracket(&self.pitch_rad, p);
        let (iy, ty) = find_bracket(&self.yaw_rad, y);
        let ny = self.yaw_rad.len();
        let at = |i: usize, j: usize| {
            self.values
                .get(i * ny + j)
                .copied()
                .unwrap_or([f64::NAN; 6])
        };
        let (v00, v01, v10, v11) = (
            at(ip, iy),
            at(ip, iy + 1),
            at(ip + 1, iy),
            at(ip + 1, iy + 1),
        );
        std::array::from_fn(|k| interpolate_bilinear([[v00[k], v01[k]], [v10[k], v11[k]]], tp, ty))
    }
}

/// Signs taking the first-quadrant wind octant `(-x, +y, -z)` to `u`'s.
fn octant_signs(u: Vec3) -> [f64; 3] {
    [
        if u[0] > SYMMETRY_PLANE_TOL { -1.0 } else { 1.0 },
        if u[1] < -SYMMETRY_PLANE_TOL {
            -1.0
        } else {
            1.0
        },
        if u[2] > SYMMETRY_PLANE_TOL { -1.0 } else { 1.0 },
    ]
}

fn pack(c: Coeffs) -> [f64; 6] {
    [c.cf[0], c.cf[1], c.cf[2], c.cm[0], c.cm[1], c.cm[2]]
}

fn unpack(v: [f64; 6]) -> Coeffs {
    Coeffs {
        cf: Vec3::new(v[0], v[1], v[2]),
        cm: Vec3::new(v[3], v[4], v[5]),
    }
}

fn nan_coeffs() -> Coeffs {
    Coeffs {
        cf: Vec3::repeat(f64::NAN),
        cm: Vec3::repeat(f64::NAN),
    }
}

/// Reads a cylinder coefficient file (format: [`parse_cylinder_table`]).
pub fn read_cylinder_table(path: &Path) -> Result<CylinderCoefficients, AeroError> {
    let text = error::read_to_string(path)?;
    parse_cylinder_table(path, &text)
}

/// Parses cylinder coefficient text; `path_for_errors` names it in messages.
///
/// Format: CSV with `#` comment lines and the header
/// `pitch_deg,yaw_deg,cfx,cfy,cfz,cmx,cmy,cmz`; one row per (pitch, yaw)
/// pair of a full rectangular grid whose pitches and yaws each run from 0 to
/// 90 degrees (at least two values each); rows in any order. Faults, each
/// with line and column: bad header, wrong field count, a field that is not a
/// finite number, an angle outside `[0, 90]`, a pair given twice, a pair of
/// the grid with no row, a grid axis not spanning 0..90.
pub fn parse_cylinder_table(
    path_for_errors: &Path,
    text: &str,
) -> Result<CylinderCoefficients, AeroError> {
    let path = path_for_errors;
    let parsed = error::parse_table(path, text, &CYLINDER_TABLE_HEADER)?;
    if parsed.rows.len() < CYLINDER_TABLE_MIN_ROWS {
        let (line, t) = parsed
            .rows
            .last()
            .map_or((parsed.end_line, ""), |r| (r.line, &r.fields[0].text));
        let f = TableFault::TooFewRows {
            min: CYLINDER_TABLE_MIN_ROWS,
            found: parsed.rows.len(),
        };
        return Err(error::fault(path, line, 1, t, f));
    }
    // Range of both angles; duplicates.
    let mut seen: HashMap<(u64, u64), usize> = HashMap::new();
    for row in &parsed.rows {
        for (k, name) in CYLINDER_TABLE_HEADER.iter().enumerate().take(2) {
            let f = &row.fields[k];
            if !(TABLE_ANGLE_MIN_DEG..=TABLE_ANGLE_MAX_DEG).contains(&f.value) {
                let fault = TableFault::AngleOutOfRange {
                    column_name: name,
                    min_deg: TABLE_ANGLE_MIN_DEG,
                    max_deg: TABLE_ANGLE_MAX_DEG,
                };
                return Err(error::fault(path, row.line, f.column, &f.text, fault));
            }
        }
        for (k, name) in CYLINDER_TABLE_HEADER.iter().enumerate().skip(2) {
            let f = &row.fields[k];
            if f.value.abs() > MAX_TABLE_COEFFICIENT {
                let fault = TableFault::OutOfRange {
                    column_name: name,
                    min: -MAX_TABLE_COEFFICIENT,
                    max: MAX_TABLE_COEFFICIENT,
                };
                return Err(error::fault(path, row.line, f.column, &f.text, fault));
            }
        }
        let key = (key_bits(row.fields[0].value), key_bits(row.fields[1].value));
        if let Some(&first_line) = seen.get(&key) {
            let f = &row.fields[0];
            return Err(error::fault(
                path,
                row.line,
                f.column,
                &f.text,
                TableFault::Duplicate { first_line },
            ));
        }
        seen.insert(key, row.line);
    }
    let pitches = grid_axis(path, &parsed.rows, 0)?;
    let yaws = grid_axis(path, &parsed.rows, 1)?;
    // Holes: with no duplicates, a full grid has exactly np * ny rows.
    if parsed.rows.len() != pitches.len() * yaws.len() {
        for &p in &pitches {
            for &y in &yaws {
                if !seen.contains_key(&(key_bits(p), key_bits(y))) {
                    let first = parsed.rows.iter().find(|r| r.fields[0].value == p);
                    let (line, col, t) = first.map_or((parsed.end_line, 1, ""), |r| {
                        (r.line, r.fields[0].column, &r.fields[0].text)
                    });
                    let fault = TableFault::Hole {
                        pitch_deg: p,
                        yaw_deg: y,
                    };
                    return Err(error::fault(path, line, col, t, fault));
                }
            }
        }
    }
    let ny = yaws.len();
    let mut values = vec![[0.0; 6]; pitches.len() * ny];
    for row in &parsed.rows {
        let ip = pitches.partition_point(|&v| v < row.fields[0].value);
        let iy = yaws.partition_point(|&v| v < row.fields[1].value);
        if let Some(slot) = values.get_mut(ip * ny + iy) {
            for (k, v) in slot.iter_mut().enumerate() {
                *v = row.fields[k + 2].value;
            }
        }
    }
    Ok(CylinderCoefficients {
        pitch_rad: pitches.iter().map(|d| d.to_radians()).collect(),
        yaw_rad: yaws.iter().map(|d| d.to_radians()).collect(),
        pitch_deg: pitches,
        yaw_deg: yaws,
        values,
        source: path.display().to_string(),
    })
}

/// Bits of an angle with -0 folded into +0.
fn key_bits(v: f64) -> u64 {
    (v + 0.0).to_bits()
}

/// The sorted distinct values of column `k`, checked to span 0..90 with at
/// least two values.
fn grid_axis(path: &Path, rows: &[error::Row], k: usize) -> Result<Vec<f64>, AeroError> {
    let mut v: Vec<f64> = rows.iter().map(|r| r.fields[k].value + 0.0).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    let ok = v.len() >= 2
        && v.first() == Some(&TABLE_ANGLE_MIN_DEG)
        && v.last() == Some(&TABLE_ANGLE_MAX_DEG);
    if ok {
        return Ok(v);
    }
    // Point at the row holding the offending end of the axis.
    let wrong_end = if v.first() != Some(&TABLE_ANGLE_MIN_DEG) {
        v.first()
    } else {
        v.last()
    };
    let row = wrong_end
        .and_then(|w| rows.iter().find(|r| r.fields[k].value + 0.0 == *w))
        .or(rows.first());
    let (line, col, t) = row.map_or((1, 1, ""), |r| {
        (r.line, r.fields[k].column, &r.fields[k].text)
    });
    let fault = TableFault::GridSpan {
        axis: CYLINDER_TABLE_HEADER[k],
        min_deg: TABLE_ANGLE_MIN_DEG,
        max_deg: TABLE_ANGLE_MAX_DEG,
    };
    Err(error::fault(path, line, col, t, fault))
}
