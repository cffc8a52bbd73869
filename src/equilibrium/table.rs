//! Rows of a hanging-object table, shaped like the study's Tables 3.2
//! (spheres) and 3.3 (cylinders): `diameter_mm,[length_mm,]mass_g,
//! swirl_ratio,v_theta_max_mps,h_mm,string_length_mm[,measured_r_mm]
//! [,thesis_calculated_r_mm][,thesis_percent_difference]`.
//!
//! `h` is the vertical drop from the suspension point; the measured radius,
//! when absent, is `sqrt(l^2 - h^2)` (docs/design.md §9).

use crate::io::csv::{CsvError, CsvReader, Finite};
use crate::value_text::show_value;
use crate::wind::limits::MAX_WIND_SPEED_MPS;
use serde::Deserialize;
use std::io::Read;
use std::path::Path;

/// Columns every row needs.
pub const REQUIRED: [&str; 6] = [
    "diameter_mm",
    "mass_g",
    "swirl_ratio",
    "v_theta_max_mps",
    "h_mm",
    "string_length_mm",
];

/// Columns a row may have besides [`REQUIRED`] (other columns are ignored).
pub const OPTIONAL: [&str; 3] = ["length_mm", "measured_r_mm", "thesis_calculated_r_mm"];

/// One row as read (mm and g, as in the file).
#[derive(Deserialize)]
struct HangIn {
    diameter_mm: Finite,
    mass_g: Finite,
    swirl_ratio: Finite,
    v_theta_max_mps: Finite,
    h_mm: Finite,
    string_length_mm: Finite,
    #[serde(default)]
    length_mm: Option<Finite>,
    #[serde(default)]
    measured_r_mm: Option<Finite>,
    #[serde(default)]
    thesis_calculated_r_mm: Option<Finite>,
}

/// One hanging-object case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HangRow {
    /// 1-based line in the file.
    pub line: usize,
    /// Diameter, m.
    pub diameter_m: f64,
    /// Length, m (cylinders).
    pub length_m: Option<f64>,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Swirl ratio of the vortex.
    pub swirl_ratio: f64,
    /// Maximum tangential speed, m/s.
    pub v_theta_max_mps: f64,
    /// Vertical drop from the suspension point, m.
    pub drop_m: f64,
    /// String length, m.
    pub string_length_m: f64,
    /// Measured radius, m (given, or from `sqrt(l^2 - h^2)`).
    pub measured_r_m: f64,
    /// The study's calculated radius, m, when the file has it.
    pub thesis_r_m: Option<f64>,
}

/// Read a hanging-object table.
pub fn read_hang_table(path: &Path) -> Result<Vec<HangRow>, CsvError> {
    parse(CsvReader::open_unchecked(path)?)
}

/// Read a hanging-object table from any reader (named `path` in errors).
pub fn parse_hang_table(path: &Path, reader: impl Read) -> Result<Vec<HangRow>, CsvError> {
    parse(CsvReader::start(path, reader)?)
}

fn positive(path: &Path, line: usize, column: usize, name: &str, v: f64) -> Result<f64, CsvError> {
    if v > 0.0 {
        Ok(v)
    } else {
        Err(CsvError::Number {
            path: path.to_path_buf(),
            line,
            column,
            name: name.to_string(),
            text: show_value(v).to_string(),
            kind: "a positive number",
        })
    }
}

/// A row's Vmax, refused above [`MAX_WIND_SPEED_MPS`] (the vortex's own
/// bound) here, where the row's file and line are known.
fn at_most_wind_speed(path: &Path, line: usize, column: usize, v: f64) -> Result<f64, CsvError> {
    if v <= MAX_WIND_SPEED_MPS {
        return Ok(v);
    }
    Err(CsvError::Number {
        path: path.to_path_buf(),
        line,
        column,
        name: "v_theta_max_mps".into(),
        text: show_value(v).to_string(),
        kind: "a speed of at most 300 m/s",
    })
}

fn parse<R: Read>(mut r: CsvReader<R>) -> Result<Vec<HangRow>, CsvError> {
    r.check_columns(&REQUIRED, &OPTIONAL, true)?;
    let col = |name: &str| r.column(name).unwrap_or(0) + 1;
    let idx: Vec<usize> = REQUIRED.iter().map(|c| col(c)).collect();
    let (length_col, measured_col) = (col("length_mm"), col("measured_r_mm"));
    let path = r.path().to_path_buf();
    let mut rows = Vec::new();
    while let Some(h) = r.next_row::<HangIn>()? {
        let line = r.line();
        let get = |i: usize, v: Finite| positive(&path, line, idx[i], REQUIRED[i], v.0);
        let drop_m = get(4, h.h_mm)? / 1e3;
        let string_length_m = get(5, h.string_length_mm)? / 1e3;
        if drop_m >= string_length_m {
            return Err(CsvError::Number {
                path: path.clone(),
                line,
                column: idx[4],
                name: "h_mm".into(),
                text: format!(
                    "{} (string {} mm)",
                    show_value(drop_m * 1e3),
                    show_value(string_length_m * 1e3)
                ),
                kind: "a drop shorter than the string",
            });
        }
        let measured_r_m = match h.measured_r_mm {
            Some(v) => positive(&path, line, measured_col, "measured_r_mm", v.0)? / 1e3,
            None => (string_length_m.powi(2) - drop_m.powi(2)).sqrt(),
        };
        rows.push(HangRow {
            line,
            diameter_m: get(0, h.diameter_mm)? / 1e3,
            length_m: h
                .length_mm
                .map(|v| positive(&path, line, length_col, "length_mm", v.0))
                .transpose()?
                .map(|v| v / 1e3),
            mass_kg: get(1, h.mass_g)? / 1e3,
            swirl_ratio: get(2, h.swirl_ratio)?,
            v_theta_max_mps: at_most_wind_speed(&path, line, idx[3], get(3, h.v_theta_max_mps)?)?,
            drop_m,
            string_length_m,
            measured_r_m,
            thesis_r_m: h.thesis_calculated_r_mm.map(|v| v.0 / 1e3),
        });
    }
    if rows.is_empty() {
        return Err(CsvError::NoRows { path });
    }
    Ok(rows)
}
