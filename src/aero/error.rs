//! The errors of the aerodynamics module: table faults with their place, and
//! value faults; and the reading of its numeric tables (drag curve, cylinder
//! coefficients) with the crate's one CSV reader, [`crate::io::csv`], whose
//! faults are placed here at the character column of the offending text.
//!
//! No thesis equation; what the values must satisfy (positive, increasing,
//! a full grid) is checked by the tables' own parsers.

use crate::io::csv::{line_past_end, CsvError, CsvReader, Finite};
use crate::value_text::show_value;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A fault in the aerodynamics module's input.
#[derive(Debug, Error)]
pub enum AeroError {
    /// A table file cannot be read.
    #[error("{}: cannot read", path.display())]
    Io {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// A fault at one place of a table (drag curve or cylinder coefficients).
    #[error("{}:{line}:{column}: {fault} (found `{text}`)", path.display())]
    Table {
        /// File (as given by the caller; used for messages only).
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based character column where the offending text starts.
        column: usize,
        /// The offending text (a field, a line, or empty at end of file).
        text: String,
        /// What is wrong.
        fault: TableFault,
    },
    /// A size, density or similar value that must be positive and finite.
    #[error("{name} must be positive and finite, got {}", show_value(*value))]
    NonPositive {
        /// Name of the quantity, with its unit.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A sphere quadrature with too few or too many points.
    #[error(
        "sphere quadrature needs {min_theta}..={max} polar and {min_phi}..={max} azimuth \
         points, got {n_theta} x {n_phi}"
    )]
    Quadrature {
        /// Polar (Gauss-Legendre) points asked for.
        n_theta: usize,
        /// Azimuth points asked for.
        n_phi: usize,
        /// Smallest polar count allowed.
        min_theta: usize,
        /// Smallest azimuth count allowed.
        min_phi: usize,
        /// Largest count allowed on either axis.
        max: usize,
    },
}

crate::error::input_fault_always!(AeroError);

/// What is wrong at one place of a table; carried by [`AeroError::Table`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TableFault {
    /// The file has no header line (only blank and comment lines).
    #[error("no header line; expected `{expected}`")]
    MissingHeader {
        /// The header expected.
        expected: String,
    },
    /// The header line is not the expected one.
    #[error("bad header; expected `{expected}`")]
    BadHeader {
        /// The header expected.
        expected: String,
    },
    /// A data line with the wrong number of fields.
    #[error("expected {expected} comma-separated fields, found {found}")]
    FieldCount {
        /// Fields in the header.
        expected: usize,
        /// Fields on this line.
        found: usize,
    },
    /// A field that is not a number.
    #[error("`{column_name}` is not a number")]
    Malformed {
        /// Column name.
        column_name: &'static str,
    },
    /// A field that is NaN or infinite.
    #[error("`{column_name}` is not finite")]
    NonFinite {
        /// Column name.
        column_name: &'static str,
    },
    /// A field that must be strictly positive.
    #[error("`{column_name}` must be > 0")]
    NotPositive {
        /// Column name.
        column_name: &'static str,
    },
    /// A value outside its physical range.
    #[error("`{column_name}` must lie in [{min}, {max}]")]
    OutOfRange {
        /// Column name.
        column_name: &'static str,
        /// Smallest accepted.
        min: f64,
        /// Largest accepted.
        max: f64,
    },
    /// A key column that must increase strictly from row to row.
    #[error(
        "`{column_name}` must increase strictly down the file \
         (line {previous_line} has {previous})"
    )]
    NotIncreasing {
        /// Column name.
        column_name: &'static str,
        /// Line of the previous row.
        previous_line: usize,
        /// Its value.
        previous: f64,
    },
    /// Fewer data rows than the table needs.
    #[error("need at least {min} data rows, found {found}")]
    TooFewRows {
        /// Rows needed.
        min: usize,
        /// Rows found.
        found: usize,
    },
    /// An angle outside the range a table may cover.
    #[error("`{column_name}` must lie in [{min_deg}, {max_deg}] degrees")]
    AngleOutOfRange {
        /// Column name.
        column_name: &'static str,
        /// Smallest angle allowed, degrees.
        min_deg: f64,
        /// Largest angle allowed, degrees.
        max_deg: f64,
    },
    /// A (pitch, yaw) pair given twice.
    #[error("this pitch/yaw pair is already given on line {first_line}")]
    Duplicate {
        /// Line of the first occurrence.
        first_line: usize,
    },
    /// A (pitch, yaw) pair of the grid with no row.
    #[error(
        "no row for pitch_deg {pitch_deg}, yaw_deg {yaw_deg}: every pitch x yaw pair \
         of the grid is needed (this line starts that pitch)"
    )]
    Hole {
        /// Pitch of the missing pair, degrees.
        pitch_deg: f64,
        /// Yaw of the missing pair, degrees.
        yaw_deg: f64,
    },
    /// A grid axis that does not run over the whole first quadrant.
    #[error(
        "the {axis} grid must have at least two values and run from {min_deg} to \
         {max_deg} degrees (symmetry extends it to all angles)"
    )]
    GridSpan {
        /// `pitch_deg` or `yaw_deg`.
        axis: &'static str,
        /// First grid value needed, degrees.
        min_deg: f64,
        /// Last grid value needed, degrees.
        max_deg: f64,
    },
}

/// `Ok(value)` when `value` is positive and finite, otherwise
/// [`AeroError::NonPositive`] naming `name`. Check sizes, densities and
/// viscosities once with this when a run is set up; the per-step force
/// functions do not check them.
pub fn check_positive(name: &'static str, value: f64) -> Result<f64, AeroError> {
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(AeroError::NonPositive { name, value })
    }
}

/// One field of a table row.
#[derive(Debug, Clone)]
pub(crate) struct Field {
    /// The field's text, trimmed.
    pub text: String,
    /// 1-based character column where the trimmed text starts.
    pub column: usize,
    /// Its value.
    pub value: f64,
}

/// One data row of a table.
#[derive(Debug, Clone)]
pub(crate) struct Row {
    /// 1-based line number.
    pub line: usize,
    /// The fields, as many as the header's columns.
    pub fields: Vec<Field>,
}

/// A table whose rows have passed the generic checks.
#[derive(Debug, Clone)]
pub(crate) struct Parsed {
    /// Data rows in file order.
    pub rows: Vec<Row>,
    /// The line just past the end of the file (for faults "at end of file").
    pub end_line: usize,
}

/// Builds an [`AeroError::Table`].
pub(crate) fn fault(
    path: &Path,
    line: usize,
    column: usize,
    text: &str,
    f: TableFault,
) -> AeroError {
    AeroError::Table {
        path: path.to_path_buf(),
        line,
        column,
        text: text.to_string(),
        fault: f,
    }
}

/// Reads the header and the data rows of `text` with the crate's CSV reader,
/// checking that the header is exactly `header` (in order), the field count
/// of every row, and that every field is a finite number. Faults are placed
/// at the character column of the offending text. `path` is used in
/// messages only.
pub(crate) fn parse_table(
    path: &Path,
    text: &str,
    header: &[&'static str],
) -> Result<Parsed, AeroError> {
    let expected = header.join(",");
    let end_line = line_past_end(text);
    let read_fault = |e: CsvError| AeroError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    };
    let mut r = CsvReader::start(path, text.as_bytes()).map_err(read_fault)?;
    if !r.has_header() {
        let f = TableFault::MissingHeader { expected };
        return Err(fault(path, end_line, 1, "", f));
    }
    let names = r.names();
    if names.len() != header.len() || names.iter().zip(header).any(|(n, h)| n != h) {
        // Point at the first field that differs (or the first extra).
        let at = (0..names.len()).find(|&i| header.get(i).is_none_or(|h| names[i] != *h));
        let (text, col) = at.map_or((String::new(), 1), |i| (names[i].clone(), r.char_column(i)));
        let text = if text.is_empty() {
            r.record_text()
        } else {
            text
        };
        let f = TableFault::BadHeader { expected };
        return Err(fault(path, r.header_line(), col, &text, f));
    }
    let mut rows = Vec::new();
    while r.next_record().map_err(read_fault)? {
        if r.len() != header.len() {
            let f = TableFault::FieldCount {
                expected: header.len(),
                found: r.len(),
            };
            return Err(fault(path, r.line(), 1, &r.record_text(), f));
        }
        let values: Vec<Finite> = r.deserialize().map_err(|e| {
            let (column, malformed) = match e {
                CsvError::Number { column, .. } => (column, true),
                CsvError::NotFinite { column, .. } => (column, false),
                other => return read_fault(other),
            };
            let i = column.saturating_sub(1);
            let column_name = header.get(i).copied().unwrap_or("");
            let f = if malformed {
                TableFault::Malformed { column_name }
            } else {
                TableFault::NonFinite { column_name }
            };
            fault(path, r.line(), r.char_column(i), r.field(i), f)
        })?;
        let fields = values
            .iter()
            .enumerate()
            .map(|(i, v)| Field {
                text: r.field(i).to_string(),
                column: r.char_column(i),
                value: v.0,
            })
            .collect();
        rows.push(Row {
            line: r.line(),
            fields,
        });
    }
    Ok(Parsed { rows, end_line })
}

/// Reads a whole file to a string, mapping failures to [`AeroError::Io`].
pub(crate) fn read_to_string(path: &Path) -> Result<String, AeroError> {
    crate::io::bounded::read_text(path).map_err(|source| AeroError::Io {
        path: path.to_path_buf(),
        source,
    })
}
#[cfg(test)]
mod tests {
    use super::*;

    const H: &[&str] = &["a", "b"];

    fn p() -> &'static Path {
        Path::new("t.csv")
    }

    #[test]
    fn reads_rows_skipping_comments_and_blanks() {
        let t = "\u{feff}# c\n\n a , b\r\n1, 2.5\n  # more\n-3,4e1\n";
        let got = parse_table(p(), t, H).unwrap();
        assert_eq!(got.rows.len(), 2);
        assert_eq!(got.rows[0].line, 4);
        assert_eq!(got.rows[0].fields[1].value, 2.5);
        assert_eq!(got.rows[0].fields[1].column, 4);
        assert_eq!(got.rows[1].fields[1].value, 40.0);
    }

    #[test]
    fn places_faults() {
        let e = parse_table(p(), "a,b\n1,x\n", H).unwrap_err().to_string();
        assert!(e.starts_with("t.csv:2:3:"), "{e}");
        assert!(
            e.contains("`b` is not a number") && e.contains("`x`"),
            "{e}"
        );
        let e = parse_table(p(), "a,b\n1,NaN\n", H).unwrap_err().to_string();
        assert!(e.contains("not finite"), "{e}");
        let e = parse_table(p(), "a,b\n1,2,3\n", H).unwrap_err().to_string();
        assert!(e.starts_with("t.csv:2:1:") && e.contains("found 3"), "{e}");
        let e = parse_table(p(), "# only\n", H).unwrap_err().to_string();
        assert!(e.contains("no header"), "{e}");
        let e = parse_table(p(), "a,c\n", H).unwrap_err().to_string();
        assert!(e.starts_with("t.csv:1:3:") && e.contains("`c`"), "{e}");
        let e = parse_table(p(), "a,b,c\n", H).unwrap_err().to_string();
        assert!(e.starts_with("t.csv:1:5:"), "{e}");
        let e = parse_table(p(), "a\n", H).unwrap_err().to_string();
        assert!(e.contains("bad header"), "{e}");
    }
}
