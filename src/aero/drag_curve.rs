//! Sphere drag coefficient as a function of Reynolds number: the standard
//! drag curve of a smooth sphere (study Figure 2.13-2.14, Eq. 2.14 for Re).
//!
//! The study interpolated points digitised from a plot that its text does not
//! include; [`StandardDragCurve`] is a published correlation for the same
//! curve, and [`TableDragCurve`] takes a user's own digitised or measured
//! points.

use super::error::{self, AeroError, TableFault};
use crate::interp::{find_bracket, interpolate_linear};
use std::path::Path;

/// A sphere drag coefficient `C_D(Re)`.
pub trait DragCurve: Send + Sync + std::fmt::Debug {
    /// `C_D` at Reynolds number `re` (`re > 0`; see each type for what it
    /// does outside its range).
    fn cd(&self, re: f64) -> f64;
    /// One line saying what this curve is (for run reports).
    fn describe(&self) -> String;
}

/// Largest Reynolds number at which the Clift-Gauvin correlation is used;
/// above it `C_D` is held at its value here (the drag crisis near
/// `Re = 3e5` is not modelled).
pub const CLIFT_GAUVIN_RE_MAX: f64 = 2.0e5;

/// Smallest Reynolds number evaluated; smaller ones are raised to it, which
/// keeps `24/Re` finite. Below `Re ~ 0.1` the correlation is already within
/// 3 % of Stokes' law `24/Re`, its own low-Re limit, so no blending is needed.
pub const CLIFT_GAUVIN_RE_MIN: f64 = 1.0e-12;

/// The standard drag curve of a smooth, non-spinning sphere in steady flow,
/// by the correlation of Clift & Gauvin (1970, Proc. Chemeca '70, 1, 14-28),
/// as given by Clift, Grace & Weber (1978, *Bubbles, Drops, and Particles*,
/// Academic Press):
///
/// ```text
/// C_D = 24/Re (1 + 0.15 Re^0.687) + 0.42 / (1 + 4.25e4 Re^-1.16)
/// ```
///
/// The first term is the Schiller-Naumann form, the second carries the curve
/// to Newton's plateau. It is fitted for `Re` up to about `2e5` (just before
/// the drag crisis), where it stays within about 6 % of the standard curve
/// (values: 27.6 at Re = 1, 1.09 at 100, 0.47 at 1000, 0.40-0.42 over the
/// study's `2e3 < Re < 1.1e4`, 0.49 at 1e5).
///
/// Outside the range: `Re` above [`CLIFT_GAUVIN_RE_MAX`] is clamped to it
/// (`C_D` about 0.49, no drag crisis); `Re` below [`CLIFT_GAUVIN_RE_MIN`] is
/// raised to it; NaN gives NaN.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StandardDragCurve;

impl DragCurve for StandardDragCurve {
    fn cd(&self, re: f64) -> f64 {
        if re.is_nan() {
            return f64::NAN;
        }
        let re = re.clamp(CLIFT_GAUVIN_RE_MIN, CLIFT_GAUVIN_RE_MAX);
        24.0 / re * (1.0 + 0.15 * re.powf(0.687)) + 0.42 / (1.0 + 4.25e4 * re.powf(-1.16))
    }

    fn describe(&self) -> String {
        format!(
            "standard drag curve, Clift & Gauvin (1970) correlation, Re clamped to [{CLIFT_GAUVIN_RE_MIN:e}, {CLIFT_GAUVIN_RE_MAX:e}]"
        )
    }
}

/// The header of a drag table file.
pub const DRAG_TABLE_HEADER: [&str; 2] = ["reynolds", "cd"];

/// Fewest rows a drag table may have.
pub const DRAG_TABLE_MIN_ROWS: usize = 2;
/// Largest Reynolds number of a drag table row (1e8: beyond any flow a
/// laboratory simulator can make; a sphere's drag crisis is near 3e5).
pub const MAX_TABLE_REYNOLDS: f64 = 1e8;
/// Largest drag coefficient of a drag table row (1e4: Stokes drag 24/Re
/// reaches it only at Re = 0.0024, far slower than any debris flight).
pub const MAX_TABLE_CD: f64 = 1e4;

/// A user's drag curve: points `(Re, C_D)` interpolated linearly in
/// `log10(Re)` (linear in `C_D`). Below the first point and above the last
/// one `C_D` is held at the end value (clamped, no extrapolation); `Re <= 0`
/// takes the first value, NaN gives NaN.
///
/// File format (CSV, `#` comment lines allowed):
///
/// ```text
/// reynolds,cd
/// 1000,0.47
/// 10000,0.41
/// ```
///
/// Reynolds numbers must be positive and strictly increasing, `C_D` positive,
/// and there must be at least [`DRAG_TABLE_MIN_ROWS`] rows.
#[derive(Debug, Clone, PartialEq)]
pub struct TableDragCurve {
    log_re: Vec<f64>,
    cd: Vec<f64>,
    source: String,
}

impl TableDragCurve {
    /// The table's points `(Re, C_D)`.
    pub fn points(&self) -> Vec<(f64, f64)> {
        self.log_re
            .iter()
            .zip(&self.cd)
            .map(|(l, c)| (10f64.powf(*l), *c))
            .collect()
    }
}

impl DragCurve for TableDragCurve {
    fn cd(&self, re: f64) -> f64 {
        if re.is_nan() {
            return f64::NAN;
        }
        // `Re <= 0` gives log10 = -inf or NaN, which both take the first value.
        let (i, t) = find_bracket(&self.log_re, re.log10());
        match (self.cd.get(i), self.cd.get(i + 1)) {
            (Some(&a), Some(&b)) => interpolate_linear(a, b, t),
            (Some(&a), None) => a,
            _ => f64::NAN,
        }
    }

    fn describe(&self) -> String {
        format!(
            "drag table {} ({} points, linear in log10 Re, clamped at the ends)",
            self.source,
            self.cd.len()
        )
    }
}

/// Reads a drag table file (see [`TableDragCurve`] for the format).
pub fn read_drag_table(path: &Path) -> Result<TableDragCurve, AeroError> {
    let text = error::read_to_string(path)?;
    parse_drag_table(path, &text)
}

/// Parses drag table text; `path_for_errors` names it in messages and in
/// [`DragCurve::describe`].
pub fn parse_drag_table(path_for_errors: &Path, text: &str) -> Result<TableDragCurve, AeroError> {
    let path = path_for_errors;
    let parsed = error::parse_table(path, text, &DRAG_TABLE_HEADER)?;
    if parsed.rows.len() < DRAG_TABLE_MIN_ROWS {
        let (line, col, t) = parsed
            .rows
            .last()
            .map_or((parsed.end_line, 1, ""), |r| (r.line, 1, &r.fields[0].text));
        return Err(error::fault(
            path,
            line,
            col,
            t,
            TableFault::TooFewRows {
                min: DRAG_TABLE_MIN_ROWS,
                found: parsed.rows.len(),
            },
        ));
    }
    let mut log_re = Vec::with_capacity(parsed.rows.len());
    let mut cd = Vec::with_capacity(parsed.rows.len());
    let mut prev: Option<(usize, f64)> = None;
    for row in &parsed.rows {
        let (re, c) = (&row.fields[0], &row.fields[1]);
        for (f, name) in [(re, DRAG_TABLE_HEADER[0]), (c, DRAG_TABLE_HEADER[1])] {
            if f.value <= 0.0 {
                return Err(error::fault(
                    path,
                    row.line,
                    f.column,
                    &f.text,
                    TableFault::NotPositive { column_name: name },
                ));
            }
        }
        for (f, name, max) in [
            (re, DRAG_TABLE_HEADER[0], MAX_TABLE_REYNOLDS),
            (c, DRAG_TABLE_HEADER[1], MAX_TABLE_CD),
        ] {
            if f.value > max {
                let fault = TableFault::OutOfRange {
                    column_name: name,
                    min: 0.0,
                    max,
                };
                return Err(error::fault(path, row.line, f.column, &f.text, fault));
            }
        }
        if let Some((pl, pv)) = prev {
            if re.value <= pv {
                return Err(error::fault(
                    path,
                    row.line,
                    re.column,
                    &re.text,
                    TableFault::NotIncreasing {
                        column_name: "reynolds",
                        previous_line: pl,
                        previous: pv,
                    },
                ));
            }
        }
        prev = Some((row.line, re.value));
        log_re.push(re.value.log10());
        cd.push(c.value);
    }
    Ok(TableDragCurve {
        log_re,
        cd,
        source: path.display().to_string(),
    })
}
