//! The hanging-object stereo check (study section 2.1.2, Table 2.2).
//!
//! An object hung from the vortex centre circles at a fixed height and
//! radius that can be measured by hand. From its track this module takes the
//! mean height and fits a circle to the plan-view positions (an algebraic
//! Kasa fit refined by Gauss-Newton on the geometric distances), and sets
//! both beside the measured values with the percent difference relative to
//! the measurement. The fitted centre's offset from the vortex axis is
//! reported too: it shows a misplaced rig. Reading the track is the caller's.

use crate::solve_least_squares;
use crate::track::TrackPoint;
use crate::value_text::show_value;
use nalgebra::DMatrix;
use thiserror::Error;

/// Fewest track points a circle fit accepts.
pub const MIN_CIRCLE_POINTS: usize = 3;
/// Gauss-Newton iterations of the geometric refinement.
const REFINE_ITERATIONS: usize = 20;
/// Smallest singular value of a fit's design matrix, relative to its
/// largest; at or below it the points are collinear or coincide.
pub const CIRCLE_RANK_REL: f64 = 1e-7;
/// Smallest measured height or radius accepted, m (1 mm).
pub const MIN_MEASURED_M: f64 = 1e-3;
/// Largest measured height or radius accepted, m (100 m: a laboratory
/// simulator is a few metres across).
pub const MAX_MEASURED_M: f64 = 100.0;
/// Gauss-Newton stops once every step component is below this.
const REFINE_STEP_TOL: f64 = 1e-13;

/// A circle in the horizontal plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre x, m.
    pub cx_m: f64,
    /// Centre y, m.
    pub cy_m: f64,
    /// Radius, m.
    pub radius_m: f64,
    /// RMS of the points' distances from the circle, m.
    pub rms_m: f64,
}

/// Why the check cannot be made.
#[derive(Debug, Error, PartialEq)]
pub enum ValidateError {
    /// Too few points.
    #[error("{0} track points; a circle fit needs at least {MIN_CIRCLE_POINTS}")]
    TooFewPoints(usize),
    /// All points on a line or one spot.
    #[error("the track points are collinear or coincide; no circle fits them")]
    Degenerate,
    /// A measured value outside [`MIN_MEASURED_M`] to [`MAX_MEASURED_M`].
    #[error("measured {what} = {} m is out of range: must be in [{MIN_MEASURED_M}, {MAX_MEASURED_M}] m", show_value(*value))]
    Measured {
        /// Height or radius.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A result that is not finite (track coordinates far too large).
    #[error(
        "the stereo {what} is {value}, not a finite number; are the track's coordinates in metres?"
    )]
    NotFinite {
        /// Which result.
        what: &'static str,
        /// Its value.
        value: f64,
    },
}

crate::error::input_fault_always!(ValidateError);

/// Fit a circle to the `(x, y)` of `points`.
pub fn fit_circle(points: &[[f64; 2]]) -> Result<Circle, ValidateError> {
    let n = points.len();
    if n < MIN_CIRCLE_POINTS {
        return Err(ValidateError::TooFewPoints(n));
    }
    // Kasa: x^2 + y^2 = a x + b y + c, least squares (centred for conditioning).
    let mx = points.iter().map(|p| p[0]).sum::<f64>() / n as f64;
    let my = points.iter().map(|p| p[1]).sum::<f64>() / n as f64;
    let mut a = DMatrix::<f64>::zeros(n, 3);
    let mut b = DMatrix::<f64>::zeros(n, 1);
    for (k, p) in points.iter().enumerate() {
        let (x, y) = (p[0] - mx, p[1] - my);
        a[(k, 0)] = x;
        a[(k, 1)] = y;
        a[(k, 2)] = 1.0;
        b[k] = x * x + y * y;
    }
    let abc = solve_least_squares(a, &b, CIRCLE_RANK_REL).ok_or(ValidateError::Degenerate)?;
    let (mut cx, mut cy) = (abc[0] / 2.0, abc[1] / 2.0);
    let r2 = abc[2] + cx * cx + cy * cy;
    if r2.is_nan() || r2 <= 0.0 {
        return Err(ValidateError::Degenerate);
    }
    let mut r = r2.sqrt();
    // Gauss-Newton on d_i = |p_i - c| - r.
    for _ in 0..REFINE_ITERATIONS {
        // Jacobian rows and residuals; a point on the centre has no gradient.
        let mut jac = Vec::with_capacity(3 * n);
        let mut res = Vec::with_capacity(n);
        for p in points {
            let (dx, dy) = (p[0] - mx - cx, p[1] - my - cy);
            let dist = dx.hypot(dy);
            if dist == 0.0 {
                continue;
            }
            jac.extend([-dx / dist, -dy / dist, -1.0]);
            res.push(r - dist);
        }
        let jac = DMatrix::from_row_slice(res.len(), 3, &jac);
        let res = DMatrix::from_column_slice(res.len(), 1, &res);
        let Some(step) = solve_least_squares(jac, &res, CIRCLE_RANK_REL) else {
            break;
        };
        cx += step[0];
        cy += step[1];
        r += step[2];
        if step.iter().all(|s| s.abs() < REFINE_STEP_TOL) {
            break;
        }
    }
    let rms = (points
        .iter()
        .map(|p| ((p[0] - mx - cx).hypot(p[1] - my - cy) - r).powi(2))
        .sum::<f64>()
        / n as f64)
        .sqrt();
    if !(r.is_finite() && r > 0.0) {
        return Err(ValidateError::Degenerate);
    }
    Ok(Circle {
        cx_m: cx + mx,
        cy_m: cy + my,
        radius_m: r,
        rms_m: rms,
    })
}

/// One row of the Table 2.2-style result.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckRow {
    /// Quantity name (`height_off_ground_h`, `radius_r`).
    pub quantity: &'static str,
    /// Measured by hand, mm.
    pub measured_mm: f64,
    /// From stereo photogrammetry, mm.
    pub stereo_mm: f64,
    /// `100 (stereo - measured) / measured`.
    pub percent_difference: f64,
}

/// The whole check.
#[derive(Debug, Clone, PartialEq)]
pub struct StereoCheck {
    /// Height and radius rows.
    pub rows: [CheckRow; 2],
    /// The fitted circle.
    pub circle: Circle,
    /// Points used.
    pub points: usize,
    /// Standard deviation of the height, m.
    pub height_std_m: f64,
}

fn row(quantity: &'static str, measured_m: f64, stereo_m: f64) -> CheckRow {
    CheckRow {
        quantity,
        measured_mm: measured_m * 1e3,
        stereo_mm: stereo_m * 1e3,
        percent_difference: 100.0 * (stereo_m - measured_m) / measured_m,
    }
}

/// Compare a hanging-object track with the measured height and radius.
pub fn check_hanging(
    track: &[TrackPoint],
    measured_height_m: f64,
    measured_radius_m: f64,
) -> Result<StereoCheck, ValidateError> {
    for (what, value) in [("height", measured_height_m), ("radius", measured_radius_m)] {
        if !(MIN_MEASURED_M..=MAX_MEASURED_M).contains(&value) {
            return Err(ValidateError::Measured { what, value });
        }
    }
    let xy: Vec<[f64; 2]> = track
        .iter()
        .map(|p| [p.position_m[0], p.position_m[1]])
        .collect();
    let circle = fit_circle(&xy)?;
    let n = track.len() as f64;
    let mean_h = track.iter().map(|p| p.position_m[2]).sum::<f64>() / n;
    let var_h = track
        .iter()
        .map(|p| (p.position_m[2] - mean_h).powi(2))
        .sum::<f64>()
        / n;
    for (what, value) in [
        ("mean height", mean_h),
        ("height spread", var_h),
        ("circle centre x", circle.cx_m),
        ("circle centre y", circle.cy_m),
        ("circle fit RMS", circle.rms_m),
    ] {
        if !value.is_finite() {
            return Err(ValidateError::NotFinite { what, value });
        }
    }
    Ok(StereoCheck {
        rows: [
            row("height_off_ground_h", measured_height_m, mean_h),
            row("radius_r", measured_radius_m, circle.radius_m),
        ],
        circle,
        points: track.len(),
        height_std_m: var_h.sqrt(),
    })
}

impl StereoCheck {
    /// Render the check as Markdown.
    pub fn markdown(&self) -> String {
        let c = self;
        let mut s = String::from(
            "| quantity | measured (mm) | stereo photogrammetry (mm) | percent difference |\n|---|---|---|---|\n",
        );
        for r in &c.rows {
            s.push_str(&format!(
                "| {} | {:.1} | {:.1} | {:.2} |\n",
                r.quantity, r.measured_mm, r.stereo_mm, r.percent_difference
            ));
        }
        s.push_str(&format!(
            "\n{} track points; height std {:.1} mm; circle centre ({:.1}, {:.1}) mm from the vortex axis, fit RMS {:.2} mm.\n",
            c.points,
            c.height_std_m * 1e3,
            c.circle.cx_m * 1e3,
            c.circle.cy_m * 1e3,
            c.circle.rms_m * 1e3
        ));
        s
    }

    /// Render the check as CSV.
    pub fn csv(&self) -> String {
        let c = self;
        let mut s =
            String::from("quantity,measured_mm,stereo_photogrammetry_mm,percent_difference\n");
        for r in &c.rows {
            s.push_str(&format!(
                "{},{:.2},{:.2},{:.3}\n",
                r.quantity, r.measured_mm, r.stereo_mm, r.percent_difference
            ));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;
    use approx::assert_relative_eq;

    #[test]
    fn circle_fit_recovers_an_offset_arc() {
        let pts: Vec<[f64; 2]> = (0..40)
            .map(|i| {
                let t = 0.1 * f64::from(i);
                [0.02 + 0.371 * t.cos(), -0.01 + 0.371 * t.sin()]
            })
            .collect();
        let c = fit_circle(&pts).unwrap();
        assert_relative_eq!(c.radius_m, 0.371, epsilon = 1e-10);
        assert_relative_eq!(c.cx_m, 0.02, epsilon = 1e-10);
        assert_relative_eq!(c.cy_m, -0.01, epsilon = 1e-10);
        assert!(fit_circle(&pts[..2]).is_err());
        let line: Vec<[f64; 2]> = (0..5).map(|i| [f64::from(i), 2.0 * f64::from(i)]).collect();
        assert_eq!(fit_circle(&line), Err(ValidateError::Degenerate));
    }

    #[test]
    fn reproduces_table_2_2_percentages() {
        // The study's stereo values against its measured ones.
        let track: Vec<TrackPoint> = (0..36)
            .map(|i| {
                let t = f64::from(i) * std::f64::consts::PI / 18.0;
                TrackPoint {
                    time_s: f64::from(i),
                    position_m: Vec3::new(0.371 * t.cos(), 0.371 * t.sin(), 0.973),
                }
            })
            .collect();
        let c = check_hanging(&track, 0.965, 0.363).unwrap();
        assert_relative_eq!(c.rows[0].percent_difference, 0.83, epsilon = 0.005);
        assert_relative_eq!(c.rows[1].percent_difference, 2.20, epsilon = 0.005);
    }
}
