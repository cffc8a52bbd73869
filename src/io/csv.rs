//! The crate's one CSV reader, on the `csv` crate (rust-csv), for every file
//! of docs/design.md §3 and every numeric table (drag curves, cylinder coefficients,
//! Vz tables, hanging tables, experiment series).
//!
//! Lines starting with `#` (after blanks) and blank lines are comments.
//! Quoted fields, CRLF line ends and a UTF-8 byte-order mark are accepted;
//! fields and header names are trimmed. Rows are serde `Deserialize` structs
//! read by header name from one reused record, so memory stays flat however
//! long the file; a file is read through [`super::bounded::BoundedRead`], so
//! an endless or binary file stops at a named limit. Every fault names the file, the true 1-based line and, for
//! a bad value, the 1-based field number ("column") and the text.
//!
//! It implements no thesis equation. What the header must hold is checked
//! here ([`CsvReader::check_columns`]) or by callers with their own messages;
//! what the values mean is left to callers.

use serde::de::{DeserializeOwned, Error as _};
use serde::{Deserialize, Deserializer};
use std::fs::File;
use std::io::{BufReader, Chain, Read};
use std::path::{Path, PathBuf};

use super::bounded::BoundedRead;
use super::first_line::FirstLine;

pub use super::csv_error::{CsvError, KIND_FRAME, KIND_NUMBER};

/// Message of a [`Finite`] field that parsed to NaN or infinity.
const NOT_FINITE: &str = "not finite";

/// The text appended to every input so that its last line is terminated too.
const FINAL_NEWLINE: &[u8] = b"\n";

/// A finite `f64` field: parsed by rust-csv (so a malformed field keeps its
/// field number), NaN and infinities refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Finite(pub f64);

impl<'de> Deserialize<'de> for Finite {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = f64::deserialize(d)?;
        if v.is_finite() {
            Ok(Finite(v))
        } else {
            Err(D::Error::custom(NOT_FINITE))
        }
    }
}

/// The 1-based line a record starts on.
///
/// `Position::line()` of a record is where the parser began to look for it,
/// so it is too small for the first record after blank or comment lines
/// (BurntSushi/rust-csv#208). The reader's position just after the record is
/// exact: with `\n` as the only terminator and input that always ends in
/// `\n`, it is one past the record's last line, and the record spans one
/// line more than the newlines inside its quoted fields.
pub fn record_start_line(after: &csv::Position, record: &csv::ByteRecord) -> usize {
    let to_usize = |l: u64| usize::try_from(l).unwrap_or(usize::MAX);
    let after = to_usize(after.line());
    // Fast path: the record is the one line where the parser began.
    if let Some(start) = record.position().map(|p| to_usize(p.line())) {
        if after == start + 1 {
            return start;
        }
    }
    let inner = record.as_slice().iter().filter(|&&b| b == b'\n').count();
    after.saturating_sub(1 + inner).max(1)
}

/// The line just past the end of `text`, as an editor counts lines (for
/// faults "at end of file").
pub fn line_past_end(text: &str) -> usize {
    text.lines().count() + 1
}

type Source<R> = csv::Reader<Chain<FirstLine<R>, &'static [u8]>>;

/// A streaming CSV reader over any byte source (named `path` in errors).
pub struct CsvReader<R> {
    path: PathBuf,
    inner: Source<R>,
    /// Trimmed header names (for deserialising by name).
    header: csv::StringRecord,
    /// The header line as written, trimmed (for messages).
    header_text: String,
    names: Vec<String>,
    /// Header columns that rows are read from (the rest are ignored).
    used: Vec<bool>,
    header_line: usize,
    raw: csv::StringRecord,
    /// The current record with its fields trimmed, when any needs it.
    trimmed: csv::StringRecord,
    /// Whether `trimmed` (rather than `raw`) holds the current fields.
    use_trimmed: bool,
    line: usize,
}

impl CsvReader<BufReader<BoundedRead<File>>> {
    /// Open `path` and check its header; see [`CsvReader::from_reader`].
    pub fn open(path: &Path, required: &[&str], allow_extra: bool) -> Result<Self, CsvError> {
        let mut r = Self::open_unchecked(path)?;
        r.check_columns(required, &[], allow_extra)?;
        Ok(r)
    }

    /// Open `path` and read up to its header, which is not checked.
    pub fn open_unchecked(path: &Path) -> Result<Self, CsvError> {
        let file = File::open(path).map_err(|source| CsvError::Open {
            path: path.to_path_buf(),
            source,
        })?;
        CsvReader::start(path, BufReader::new(BoundedRead::new(file)))
    }
}

impl<R: Read> CsvReader<R> {
    /// Read the header from `reader` (named `path` in errors). Every column of
    /// `required` must be present; other columns are an error unless
    /// `allow_extra`.
    pub fn from_reader(
        path: &Path,
        reader: R,
        required: &[&str],
        allow_extra: bool,
    ) -> Result<Self, CsvError> {
        let mut r = Self::start(path, reader)?;
        r.check_columns(required, &[], allow_extra)?;
        Ok(r)
    }

    /// Read up to and including the header line (the first line that is not
    /// blank or a comment), without checking it; see [`Self::has_header`].
    pub fn start(path: &Path, reader: R) -> Result<Self, CsvError> {
        let inner = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .comment(Some(b'#'))
            .terminator(csv::Terminator::Any(b'\n'))
            .from_reader(FirstLine::new(reader).chain(FINAL_NEWLINE));
        let mut r = CsvReader {
            path: path.to_path_buf(),
            inner,
            header: csv::StringRecord::new(),
            header_text: String::new(),
            names: Vec::new(),
            used: Vec::new(),
            header_line: 0,
            raw: csv::StringRecord::new(),
            trimmed: csv::StringRecord::new(),
            use_trimmed: false,
            line: 0,
        };
        if r.next_record()? {
            r.header_line = r.line;
            r.header = r.fields().clone();
            r.header_text = r.record_text();
            r.names = (0..r.len()).map(|i| r.field(i).to_string()).collect();
            r.used = vec![true; r.names.len()];
        }
        Ok(r)
    }

    /// The file's first line, comment or not (read in the same pass as the
    /// rows: see [`super::first_line`]).
    pub fn first_line(&self) -> String {
        self.inner.get_ref().get_ref().0.first_line()
    }

    /// Whether the file has a header line at all.
    pub fn has_header(&self) -> bool {
        self.header_line > 0
    }

    /// The header's 1-based line (0 when there is none).
    pub fn header_line(&self) -> usize {
        self.header_line
    }

    /// The header's column names, trimmed.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Check the header: every column of `required` present, none twice, and
    /// no column outside `required` and `optional` unless `allow_extra`.
    /// Rows are then read from the `required` and `optional` columns only.
    pub fn check_columns(
        &mut self,
        required: &[&str],
        optional: &[&str],
        allow_extra: bool,
    ) -> Result<(), CsvError> {
        let expected = required.join(",");
        if !self.has_header() {
            return Err(CsvError::Empty {
                path: self.path.clone(),
                expected,
            });
        }
        let found = self.header_text.clone();
        let header_err = |why: String| CsvError::Header {
            path: self.path.clone(),
            line: self.header_line,
            found: found.clone(),
            expected: expected.clone(),
            why,
        };
        let names = &self.names;
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(header_err(format!("column `{n}` appears twice")));
            }
        }
        if let Some(missing) = required.iter().find(|c| !names.iter().any(|n| n == *c)) {
            return Err(header_err(format!("column `{missing}` is missing")));
        }
        let known = |n: &str| required.contains(&n) || optional.contains(&n);
        if !allow_extra {
            if let Some(extra) = names.iter().find(|n| !known(n)) {
                return Err(header_err(format!("column `{extra}` is not expected")));
            }
        }
        self.used = names.iter().map(|n| known(n)).collect();
        Ok(())
    }

    /// The file name used in errors.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Index of a header column.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Advance to the next record that is not blank or a comment; false at
    /// the end. The record is checked to be UTF-8.
    pub fn next_record(&mut self) -> Result<bool, CsvError> {
        loop {
            let read = self.inner.read_record(&mut self.raw);
            let after = self.inner.position();
            let more = read.map_err(|e| {
                let line = match e.kind() {
                    // The record was read but is not text: its line is known.
                    csv::ErrorKind::Utf8 { .. } => (after.line() as usize).saturating_sub(1),
                    _ => self.line + 1,
                };
                let source = match e.into_kind() {
                    csv::ErrorKind::Io(e) => e,
                    _ => std::io::Error::new(
                        std::io::ErrorKind::InvalidData,
                        "stream did not contain valid UTF-8",
                    ),
                };
                CsvError::Read {
                    path: self.path.clone(),
                    line: line.max(1),
                    source,
                }
            })?;
            if !more {
                return Ok(false);
            }
            self.line = record_start_line(after, self.raw.as_byte_record());
            let first = self.raw.get(0).unwrap_or("").trim_start();
            let blank = self.raw.len() <= 1 && first.is_empty();
            if blank || first.starts_with('#') {
                continue;
            }
            // A field needs trimming only if it starts or ends with blank
            // (or non-ASCII, which may be Unicode blank) text.
            let odd = |c: &u8| c.is_ascii_whitespace() || !c.is_ascii();
            let padded = |f: &str| {
                let b = f.as_bytes();
                (b.first().is_some_and(odd) || b.last().is_some_and(odd))
                    && f.trim().len() != f.len()
            };
            self.use_trimmed = self.raw.iter().any(padded);
            if self.use_trimmed {
                self.trimmed.clear();
                for f in self.raw.iter() {
                    self.trimmed.push_field(f.trim());
                }
            }
            return Ok(true);
        }
    }

    /// The current record's fields, trimmed.
    fn fields(&self) -> &csv::StringRecord {
        if self.use_trimmed {
            &self.trimmed
        } else {
            &self.raw
        }
    }

    /// The current record's 1-based line.
    pub fn line(&self) -> usize {
        self.line
    }

    /// Fields in the current record.
    pub fn len(&self) -> usize {
        self.fields().len()
    }

    /// Whether the current record has no fields.
    pub fn is_empty(&self) -> bool {
        self.fields().is_empty()
    }

    /// Field `i` of the current record, trimmed ("" past the end).
    pub fn field(&self, i: usize) -> &str {
        self.fields().get(i).unwrap_or("")
    }

    /// The 1-based character column where field `i`'s trimmed text starts
    /// on its line (exact for unquoted fields).
    pub fn char_column(&self, i: usize) -> usize {
        let before: usize = self.raw.iter().take(i).map(|f| f.chars().count() + 1).sum();
        let own = self.raw.get(i).unwrap_or("");
        before + own.chars().count() - own.trim_start().chars().count() + 1
    }

    /// The current record as a line of text, trimmed.
    pub fn record_text(&self) -> String {
        let fields: Vec<&str> = self.raw.iter().collect();
        fields.join(",").trim().to_string()
    }

    /// The current record must have as many fields as the header.
    pub fn check_field_count(&self) -> Result<(), CsvError> {
        if self.len() == self.names.len() {
            return Ok(());
        }
        Err(CsvError::FieldCount {
            path: self.path.clone(),
            line: self.line,
            expected: self.names.len(),
            found: self.len(),
        })
    }

    /// The current record as a row struct, its fields matched to columns by
    /// header name (the header must have been checked).
    pub fn deserialize<T: DeserializeOwned>(&self) -> Result<T, CsvError> {
        self.fields()
            .deserialize(Some(&self.header))
            .map_err(|e| self.value_error(&e))
    }

    /// The next row (field count checked), or `None` at the end.
    pub fn next_row<T: DeserializeOwned>(&mut self) -> Result<Option<T>, CsvError> {
        if !self.next_record()? {
            return Ok(None);
        }
        self.check_field_count()?;
        self.deserialize().map(Some)
    }

    /// Field `i` as a finite `f64` (for columns chosen at run time).
    pub fn f64(&self, i: usize) -> Result<f64, CsvError> {
        let text = self.field(i);
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(self.not_finite(i)),
            Err(_) => Err(self.number_error(i, KIND_NUMBER)),
        }
    }

    /// `value`, read from column `name` of the current record, if its
    /// magnitude is at most `limit` (in `unit`); else [`CsvError::OutOfRange`].
    pub fn check_magnitude(
        &self,
        name: &str,
        value: f64,
        limit: f64,
        unit: &'static str,
    ) -> Result<f64, CsvError> {
        if value.abs() <= limit {
            return Ok(value);
        }
        Err(CsvError::OutOfRange {
            path: self.path.clone(),
            line: self.line,
            column: self.column(name).map_or(0, |i| i + 1),
            name: name.to_string(),
            value,
            limit,
            unit,
        })
    }

    /// `value`, read from column `name` of the current record, if it is not
    /// negative; else [`CsvError::Negative`].
    pub fn check_non_negative(&self, name: &str, value: f64) -> Result<f64, CsvError> {
        if value >= 0.0 {
            return Ok(value);
        }
        Err(CsvError::Negative {
            path: self.path.clone(),
            line: self.line,
            column: self.column(name).map_or(0, |i| i + 1),
            name: name.to_string(),
            value,
        })
    }

    /// Field `i` as a finite `f64`, or `None` when the field is empty.
    pub fn opt_f64(&self, i: usize) -> Result<Option<f64>, CsvError> {
        if self.field(i).is_empty() {
            Ok(None)
        } else {
            self.f64(i).map(Some)
        }
    }

    fn number_error(&self, i: usize, kind: &'static str) -> CsvError {
        CsvError::Number {
            path: self.path.clone(),
            line: self.line,
            column: i + 1,
            name: self.names.get(i).cloned().unwrap_or_default(),
            text: self.field(i).to_string(),
            kind,
        }
    }

    fn not_finite(&self, i: usize) -> CsvError {
        CsvError::NotFinite {
            path: self.path.clone(),
            line: self.line,
            column: i + 1,
            name: self.names.get(i).cloned().unwrap_or_default(),
            text: self.field(i).to_string(),
        }
    }

    /// A deserialisation fault as a [`CsvError`] at its field.
    fn value_error(&self, e: &csv::Error) -> CsvError {
        use csv::DeserializeErrorKind as K;
        let csv::ErrorKind::Deserialize { err, .. } = e.kind() else {
            return self.number_error(0, KIND_NUMBER);
        };
        let at = err.field().and_then(|f| usize::try_from(f).ok());
        match (err.kind(), at) {
            (K::ParseInt(_), Some(i)) => self.number_error(i, KIND_FRAME),
            (K::Message(m), _) if m == NOT_FINITE => {
                // The first column read whose text is not finite (earlier
                // ones parsed as finite numbers, or the error came earlier).
                let i = (0..self.len())
                    .find(|&i| {
                        self.used.get(i).copied().unwrap_or(false)
                            && self.field(i).parse::<f64>().is_ok_and(|v| !v.is_finite())
                    })
                    .unwrap_or(0);
                self.not_finite(i)
            }
            (_, Some(i)) => self.number_error(i, KIND_NUMBER),
            (_, None) => self.number_error(0, KIND_NUMBER),
        }
    }
}
