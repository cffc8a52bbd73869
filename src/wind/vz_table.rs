//! A measured (or otherwise given) vertical-velocity table `Vz(r, z)` and the
//! wrapper that puts it, or zero, in place of a model's own Vz.
//!
//! File format (CSV, UTF-8): a header line `r_m,z_m,vz_mps`, then one row per
//! grid point, `r` (m, >= 0) and `z` (m) of the point and `Vz` there (m/s,
//! positive up). Blank lines and lines starting with `#` are skipped. The
//! points must form a full rectangular grid listed **sorted by `r_m`, then
//! `z_m`**: every `r_m` block lists the same strictly increasing heights as
//! the first block, and `r_m` increases from block to block. At least two
//! radii and two heights are needed. A missing point (hole), an extra or
//! off-grid height, rows out of order, a wrong field count or a value that is
//! not a finite number are errors naming the file, the line and, for a bad
//! value, the column (field number). The text is read with the crate's one
//! CSV reader ([`crate::io::csv`]): quoted fields, CRLF line ends and a UTF-8
//! byte-order mark are accepted.
//!
//! Lookup is bilinear in `(r, z)`. Outside the grid the table is **clamped**:
//! a point beyond the last radius or height (or inside the first) takes the
//! value on the nearest edge. So a table that ends at a finite radius keeps
//! its edge values beyond; give a last radius with `Vz = 0` if the updraft
//! should die out.

use super::error::WindError;
use super::{height_above_floor, WindField};
use crate::interp::{find_bracket, interpolate_bilinear};
use crate::io::csv::{CsvError, CsvReader, Finite};
use crate::value_text::show_value;
use crate::wind::limits::{MAX_VORTEX_EXTENT_M, MAX_WIND_SPEED_MPS};
use crate::Vec3;
use serde::Deserialize;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The header a table must start with.
pub const VZ_TABLE_HEADER: [&str; 3] = ["r_m", "z_m", "vz_mps"];

/// A rectangular `Vz(r, z)` grid with bilinear, edge-clamped lookup.
#[derive(Debug, Clone, PartialEq)]
pub struct VzTable {
    path: PathBuf,
    radii: Vec<f64>,
    heights: Vec<f64>,
    /// `values[i * heights.len() + j]` is Vz at `(radii[i], heights[j])`.
    values: Vec<f64>,
}

impl VzTable {
    /// Read and check a table file.
    pub fn read(path: &Path) -> Result<VzTable, WindError> {
        let text = crate::io::bounded::read_text(path).map_err(|source| WindError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        VzTable::parse(path, &text)
    }

    /// Parse and check table text (named `path` in errors).
    pub fn parse(path: &Path, text: &str) -> Result<VzTable, WindError> {
        let err = |line: usize, column: usize, message: String| WindError::Table {
            path: path.to_path_buf(),
            line,
            column,
            message,
        };
        let mut rows = CsvReader::start(path, text.as_bytes()).map_err(|e| read_fault(path, e))?;
        if !rows.has_header() {
            return Err(err(
                0,
                0,
                format!(
                    "empty table: expected the header {}",
                    VZ_TABLE_HEADER.join(",")
                ),
            ));
        }
        check_header(path, &rows)?;
        let mut radii: Vec<f64> = Vec::new();
        let mut heights: Vec<f64> = Vec::new();
        let mut values: Vec<f64> = Vec::new();
        // Index of the next height expected in the current block (blocks after the first).
        let mut next_j = 0usize;
        let mut first_block_done = false;
        let mut last_line = 0usize;
        while rows.next_record().map_err(|e| read_fault(path, e))? {
            let line_no = rows.line();
            let VzIn { r_m, z_m, vz_mps } = read_row(path, &rows)?;
            let [r, z, vz] = [r_m.0, z_m.0, vz_mps.0];
            if r < 0.0 {
                return Err(err(line_no, 1, format!("r_m = {r} is negative")));
            }
            let (extent, speed) = (MAX_VORTEX_EXTENT_M, MAX_WIND_SPEED_MPS);
            for (column, name, v, lo, hi, unit) in [
                (1, "r_m", r, 0.0, extent, "m"),
                (2, "z_m", z, -extent, extent, "m"),
                (3, "vz_mps", vz, -speed, speed, "m/s"),
            ] {
                if !(lo..=hi).contains(&v) {
                    return Err(err(
                        line_no,
                        column,
                        format!(
                            "{name} = {} is out of range: must be in [{}, {}] {unit}",
                            show_value(v),
                            show_value(lo),
                            show_value(hi)
                        ),
                    ));
                }
            }
            last_line = line_no;
            match radii.last().copied() {
                None => {
                    radii.push(r);
                    heights.push(z);
                    values.push(vz);
                }
                Some(cur) if r == cur => {
                    if !first_block_done {
                        if heights.last().is_some_and(|&h| z <= h) {
                            return Err(err(
                                line_no,
                                2,
                                format!("z_m = {z} does not increase within the r_m = {cur} block (rows must be sorted by r_m, then z_m)"),
                            ));
                        }
                        heights.push(z);
                    } else {
                        match heights.get(next_j) {
                            None => {
                                return Err(err(
                                    line_no,
                                    2,
                                    format!("z_m = {z} is beyond the heights of the first r_m block (grid not rectangular)"),
                                ))
                            }
                            Some(&want) if z == want => {}
                            Some(&want) if z > want && heights.contains(&z) => {
                                return Err(err(line_no, 2, format!("hole in the grid: no row for r_m = {cur}, z_m = {want}")))
                            }
                            Some(&want) => {
                                return Err(err(
                                    line_no,
                                    2,
                                    format!(
                                        "z_m = {z} where z_m = {want} was expected: not a height of the first r_m block or out of order \
                                         (rows must be sorted by r_m, then z_m on one rectangular grid)"
                                    ),
                                ))
                            }
                        }
                    }
                    next_j += 1;
                    values.push(vz);
                }
                Some(cur) if r > cur => {
                    if !first_block_done {
                        first_block_done = true;
                    } else if next_j < heights.len() {
                        return Err(err(
                            line_no,
                            1,
                            format!(
                                "hole in the grid: the r_m = {cur} block ends before z_m = {}",
                                heights[next_j]
                            ),
                        ));
                    }
                    if heights.first().is_some_and(|&h0| z != h0) {
                        let h0 = heights[0];
                        return Err(err(
                            line_no,
                            2,
                            format!("the r_m = {r} block starts at z_m = {z}, not at the first height z_m = {h0} (hole or off-grid height)"),
                        ));
                    }
                    radii.push(r);
                    values.push(vz);
                    next_j = 1;
                }
                Some(cur) => {
                    return Err(err(
                        line_no,
                        1,
                        format!(
                            "r_m = {r} after r_m = {cur}: rows must be sorted by r_m, then z_m"
                        ),
                    ))
                }
            }
        }
        if first_block_done && next_j < heights.len() {
            let cur = radii.last().copied().unwrap_or(0.0);
            return Err(err(
                last_line,
                0,
                format!(
                    "hole in the grid: the last block (r_m = {cur}) ends before z_m = {}",
                    heights[next_j]
                ),
            ));
        }
        if radii.len() < 2 || heights.len() < 2 {
            return Err(err(
                0,
                0,
                format!(
                    "need at least 2 radii and 2 heights, found {} and {}",
                    radii.len(),
                    heights.len()
                ),
            ));
        }
        Ok(VzTable {
            path: path.to_path_buf(),
            radii,
            heights,
            values,
        })
    }

    /// The file the table came from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Grid radii, m, increasing.
    pub fn radii(&self) -> &[f64] {
        &self.radii
    }

    /// Grid heights, m, increasing.
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// Bilinear `Vz` (m/s) at radius `r` and height `z`, clamped to the grid.
    pub fn vz(&self, r: f64, z: f64) -> f64 {
        let (i, tr) = find_bracket(&self.radii, r);
        let (j, tz) = find_bracket(&self.heights, z);
        let nz = self.heights.len();
        let at = |a: usize, b: usize| self.values.get(a * nz + b).copied().unwrap_or(0.0);
        let corners = [[at(i, j), at(i, j + 1)], [at(i + 1, j), at(i + 1, j + 1)]];
        interpolate_bilinear(corners, tr, tz)
    }
}

/// One table row as read.
#[derive(Deserialize)]
struct VzIn {
    r_m: Finite,
    z_m: Finite,
    vz_mps: Finite,
}

/// A fault of the CSV reader itself (unreadable text) as a table fault.
fn read_fault(path: &Path, e: CsvError) -> WindError {
    WindError::Table {
        path: path.to_path_buf(),
        line: 0,
        column: 0,
        message: e.to_string(),
    }
}

/// The header must be exactly [`VZ_TABLE_HEADER`].
fn check_header<R: Read>(path: &Path, rows: &CsvReader<R>) -> Result<(), WindError> {
    let names = rows.names();
    let expected = VZ_TABLE_HEADER.join(",");
    let err = |column: usize, message: String| WindError::Table {
        path: path.to_path_buf(),
        line: rows.header_line(),
        column,
        message,
    };
    if names.len() != VZ_TABLE_HEADER.len() {
        return Err(err(0, format!("expected the header {expected}")));
    }
    if let Some(k) = names.iter().zip(VZ_TABLE_HEADER).position(|(f, h)| *f != h) {
        let found = &names[k];
        return Err(err(
            k + 1,
            format!("expected the header {expected}, found column `{found}`"),
        ));
    }
    Ok(())
}

/// The current record as a row: three fields, each a finite number.
fn read_row<R: Read>(path: &Path, rows: &CsvReader<R>) -> Result<VzIn, WindError> {
    let err = |column: usize, message: String| WindError::Table {
        path: path.to_path_buf(),
        line: rows.line(),
        column,
        message,
    };
    if rows.len() != VZ_TABLE_HEADER.len() {
        return Err(err(
            0,
            format!("expected 3 fields (r_m,z_m,vz_mps), found {}", rows.len()),
        ));
    }
    rows.deserialize().map_err(|e| {
        let (column, what) = match e {
            CsvError::Number { column, .. } => (column, "a number"),
            CsvError::NotFinite { column, .. } => (column, "a finite number"),
            other => return read_fault(path, other),
        };
        let k = column.saturating_sub(1);
        let (name, f) = (VZ_TABLE_HEADER.get(k).unwrap_or(&""), rows.field(k));
        err(column, format!("{name}: `{f}` is not {what}"))
    })
}

/// What replaces a model's own vertical velocity.
#[derive(Debug, Clone, PartialEq)]
pub enum VerticalOverride {
    /// `Vz = 0` everywhere.
    Zero,
    /// `Vz` from a table.
    Table(VzTable),
}

/// A wind field with its vertical component replaced (horizontal wind and
/// pressure untouched). Note that the result no longer satisfies continuity
/// unless the table happens to.
#[derive(Debug)]
pub struct WithVertical<W> {
    inner: W,
    vertical: VerticalOverride,
}

impl<W: WindField> WithVertical<W> {
    /// `inner` with Vz taken from `vertical`.
    pub fn new(inner: W, vertical: VerticalOverride) -> Self {
        WithVertical { inner, vertical }
    }
}

impl<W: WindField> WindField for WithVertical<W> {
    forward_wind_field!(inner: is_axisymmetric_steady, pressure_is_radial);
    fn velocity(&self, p: Vec3, t: f64) -> Vec3 {
        let mut v = self.inner.velocity(p, t);
        v[2] = match &self.vertical {
            VerticalOverride::Zero => 0.0,
            VerticalOverride::Table(table) => {
                table.vz((p[0] * p[0] + p[1] * p[1]).sqrt(), height_above_floor(p[2]))
            }
        };
        v
    }
    forward_wind_field!(inner: pressure, pressure_gradient, core_radius_m, centre_m);
    fn describe(&self) -> Vec<String> {
        let mut lines: Vec<String> = self
            .inner
            .describe()
            .into_iter()
            .filter(|l| !l.starts_with("Vz:"))
            .collect();
        lines.push(match &self.vertical {
            VerticalOverride::Zero => "Vz: zero everywhere (replaces the model's own Vz)".to_string(),
            VerticalOverride::Table(t) => format!(
                "Vz: table {} ({} radii {}..{} m x {} heights {}..{} m, bilinear, clamped to the edges outside; replaces the model's own Vz)",
                t.path.display(),
                t.radii.len(),
                t.radii[0],
                t.radii[t.radii.len() - 1],
                t.heights.len(),
                t.heights[0],
                t.heights[t.heights.len() - 1]
            ),
        });
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const GOOD: &str = "# a test grid\nr_m,z_m,vz_mps\n0.0,0.0,0.0\n0.0,1.0,2.0\n\n1.0,0.0,0.0\n1.0,1.0,4.0\n2.0,0.0,0.0\n2.0,1.0,0.0\n";

    fn parse(text: &str) -> Result<VzTable, WindError> {
        VzTable::parse(Path::new("vz.csv"), text)
    }

    fn line_of(e: WindError) -> (usize, usize, String) {
        let s = e.to_string();
        match e {
            WindError::Table { line, column, .. } => (line, column, s),
            other => panic!("not a table error: {other}"),
        }
    }

    #[test]
    fn bilinear_and_clamped() {
        let t = parse(GOOD).unwrap();
        assert_relative_eq!(t.vz(0.5, 0.5), 1.5);
        assert_relative_eq!(t.vz(1.0, 1.0), 4.0);
        assert_relative_eq!(t.vz(1.5, 0.25), 0.5);
        assert_relative_eq!(t.vz(1.0, 7.0), 4.0);
        assert_relative_eq!(t.vz(9.0, 0.5), 0.0);
        assert_relative_eq!(t.vz(0.5, -1.0), 0.0);
        assert_eq!(t.vz(f64::NAN, f64::NAN), 0.0);
    }

    #[test]
    fn hole_names_file_and_line() {
        let (line, _, s) = line_of(
            parse("r_m,z_m,vz_mps\n0,0,0\n0,1,1\n0,2,1\n1,0,0\n1,2,1\n2,0,0\n2,1,0\n2,2,0\n")
                .unwrap_err(),
        );
        assert_eq!(line, 6, "{s}");
        assert!(s.starts_with("vz.csv:6:") && s.contains("hole"), "{s}");
        // A block cut short before the next starts.
        let (line, _, s) =
            line_of(parse("r_m,z_m,vz_mps\n0,0,0\n0,1,1\n1,0,0\n2,0,0\n2,1,0\n").unwrap_err());
        assert_eq!(line, 5, "{s}");
        assert!(s.contains("hole"), "{s}");
        // The last block cut short.
        let (line, _, s) = line_of(parse("r_m,z_m,vz_mps\n0,0,0\n0,1,1\n1,0,0\n").unwrap_err());
        assert_eq!(line, 4, "{s}");
        assert!(s.contains("hole"), "{s}");
    }

    #[test]
    fn non_monotonic_and_non_rectangular_are_rejected() {
        let (line, col, s) = line_of(parse("r_m,z_m,vz_mps\n0,0,0\n0,2,1\n0,1,1\n").unwrap_err());
        assert_eq!((line, col), (4, 2), "{s}");
        let (line, col, s) =
            line_of(parse("r_m,z_m,vz_mps\n1,0,0\n1,1,1\n0,0,0\n0,1,1\n").unwrap_err());
        assert_eq!((line, col), (4, 1), "{s}");
        assert!(s.contains("sorted"), "{s}");
        let (line, _, s) =
            line_of(parse("r_m,z_m,vz_mps\n0,0,0\n0,1,1\n1,0,0\n1,1,1\n1,2,1\n").unwrap_err());
        assert_eq!(line, 6, "{s}");
        let (line, _, s) =
            line_of(parse("r_m,z_m,vz_mps\n0,0,0\n0,1,1\n1,0,0\n1,0.5,1\n").unwrap_err());
        assert_eq!(line, 5, "{s}");
    }

    #[test]
    fn bad_values_and_headers_are_rejected() {
        let (line, col, s) = line_of(parse("r_m,z_m,vz_mps\n0,0,0\n0,1,NaN\n").unwrap_err());
        assert_eq!((line, col), (3, 3), "{s}");
        assert!(s.contains("finite"), "{s}");
        let (line, col, _) = line_of(parse("r_m,z_m,vz_mps\n0,abc,0\n").unwrap_err());
        assert_eq!((line, col), (2, 2));
        let (line, col, _) = line_of(parse("r_m,z_m,vz_mps\n-1,0,0\n").unwrap_err());
        assert_eq!((line, col), (2, 1));
        let (line, _, _) = line_of(parse("r_m,z_m,vz_mps\n0,0\n").unwrap_err());
        assert_eq!(line, 2);
        let (line, col, _) = line_of(parse("r,z,vz\n0,0,0\n").unwrap_err());
        assert_eq!((line, col), (1, 1));
        assert!(parse("").is_err());
        assert!(parse("r_m,z_m,vz_mps\n0,0,0\n0,1,0\n").is_err());
    }

    #[test]
    fn reads_from_disk() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("vz.csv");
        std::fs::write(&p, GOOD).unwrap();
        assert_eq!(VzTable::read(&p).unwrap().radii(), &[0.0, 1.0, 2.0]);
        assert!(matches!(
            VzTable::read(&dir.path().join("none.csv")),
            Err(WindError::Read { .. })
        ));
    }
}
