//! The faults of the crate's CSV reader ([`super::csv`]), each with its
//! place: file, 1-based line and, for a value, the 1-based field number.
//!
//! No thesis equation; callers with their own error types (aerodynamic
//! tables, Vz tables) map these into theirs.

use crate::value_text::show_value;
use std::path::PathBuf;
use thiserror::Error;

/// A fault in a CSV file, with its place.
#[derive(Debug, Error)]
pub enum CsvError {
    /// The file cannot be opened.
    #[error("{path}: cannot open")]
    Open {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// Reading failed (including text that is not UTF-8).
    #[error("{path}:{line}: cannot read")]
    Read {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// Cause.
        source: std::io::Error,
    },
    /// No header line at all.
    #[error("{path}: the file is empty (expected a header line `{expected}`)")]
    Empty {
        /// File.
        path: PathBuf,
        /// The header that was expected.
        expected: String,
    },
    /// A header without a required column, or with a column not allowed.
    #[error("{path}:{line}: bad header `{found}`: {why} (expected `{expected}`)")]
    Header {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// Header found.
        found: String,
        /// Header expected.
        expected: String,
        /// What is wrong.
        why: String,
    },
    /// A row with too many or too few fields.
    #[error("{path}:{line}: {found} fields, the header has {expected}")]
    FieldCount {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// Fields in the header.
        expected: usize,
        /// Fields in this row.
        found: usize,
    },
    /// A field that is not a number of the right kind.
    #[error("{path}:{line}:{column}: column `{name}`: cannot read {text:?} as {kind}")]
    Number {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Column name.
        name: String,
        /// Field text.
        text: String,
        /// [`KIND_NUMBER`] or [`KIND_FRAME`], or a caller's own check.
        kind: &'static str,
    },
    /// NaN or infinity.
    #[error("{path}:{line}:{column}: column `{name}`: {text:?} is not finite")]
    NotFinite {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Column name.
        name: String,
        /// Field text.
        text: String,
    },
    /// A finite number too large in magnitude for its column.
    #[error("{path}:{line}:{column}: column `{name}`: {} {unit} is out of range (at most {} {unit} in magnitude)", show_value(*value), show_value(*limit))]
    OutOfRange {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Column name.
        name: String,
        /// The value.
        value: f64,
        /// The largest magnitude allowed.
        limit: f64,
        /// The column's unit.
        unit: &'static str,
    },
    /// A negative value in a column that must not be negative.
    #[error("{path}:{line}:{column}: column `{name}`: {} must not be negative", show_value(*value))]
    Negative {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Column name.
        name: String,
        /// The value.
        value: f64,
    },
    /// The same frame twice.
    #[error("{path}:{line}: frame {frame} appears again (first at line {first_line})")]
    DuplicateFrame {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// Frame number.
        frame: i64,
        /// Line of its first appearance.
        first_line: usize,
    },
    /// Frames must increase down the file.
    #[error("{path}:{line}: frame {frame} comes after frame {previous}; pixel logs must be sorted by frame (e.g. `sort -t, -k1,1n`)")]
    FrameOrder {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// This frame.
        frame: i64,
        /// The frame before.
        previous: i64,
    },
    /// A file with a header but no data rows.
    #[error("{path}: no data rows after the header")]
    NoRows {
        /// File.
        path: PathBuf,
    },
    /// A `# pixel convention:` comment naming no known convention.
    #[error("{path}:1: pixel convention comment {text:?}: expected corner, opencv or matlab")]
    Convention {
        /// File.
        path: PathBuf,
        /// The name found.
        text: String,
    },
    /// A file that declares one pixel convention read as another.
    #[error("{path}:1: the file declares pixel convention {declared}, but --pixel-convention says {given}: leave the flag out to use the file's, or fix the comment")]
    ConventionMismatch {
        /// File.
        path: PathBuf,
        /// What its first line declares.
        declared: crate::io::pixel_convention::PixelConvention,
        /// What the caller asked for.
        given: crate::io::pixel_convention::PixelConvention,
    },
}

crate::error::input_fault_always!(CsvError);

/// What a malformed number field was expected to hold.
pub const KIND_NUMBER: &str = "a number";

/// What a malformed frame field was expected to hold.
pub const KIND_FRAME: &str = "an integer frame number";
