//! Grid-dot CSV, one file per camera: `d_m,h_m,u_px,v_px` (docs/design.md §3).
//! Coordinates beyond [`MAX_PIXEL_COORD_PX`] and [`MAX_GRID_COORD_M`] are
//! refused with their file, line and column. A file in a pixel convention
//! other than `corner` says so on its first line
//! ([`crate::io::pixel_convention::CONVENTION_COMMENT_PREFIX`]); reading converts
//! it to `corner`, so every map works in one convention.

use super::GridDot;
use crate::io::csv::{CsvError, CsvReader, Finite};
use crate::io::csv_write::{write_rows, Fixed};
use crate::io::output::Output;
use crate::io::pixel_convention::{convention_comment, declared_convention, PixelConvention};
use crate::value_text::show_value;
use serde::{Deserialize, Serialize};
use std::io::Read;
use std::path::Path;

/// The grid-dot header.
pub const GRID_COLUMNS: [&str; 4] = ["d_m", "h_m", "u_px", "v_px"];

/// Largest magnitude of a pixel coordinate in a grid-dot file or pixel log,
/// px: far beyond any camera sensor (the largest are some 2e4 px across), so
/// only a typo or a corrupt file reaches it, and it keeps the grid maps'
/// arithmetic finite.
pub const MAX_PIXEL_COORD_PX: f64 = 1e6;

/// Largest magnitude of a grid coordinate (`d_m`, `h_m`), m: a kilometre,
/// far beyond any laboratory grid.
pub const MAX_GRID_COORD_M: f64 = 1e3;

/// Each column of the grid-dot format with its largest magnitude and unit:
/// the one range check of its reader and its writers.
pub const GRID_LIMITS: [(&str, f64, &str); 4] = [
    ("d_m", MAX_GRID_COORD_M, "m"),
    ("h_m", MAX_GRID_COORD_M, "m"),
    ("u_px", MAX_PIXEL_COORD_PX, "px"),
    ("v_px", MAX_PIXEL_COORD_PX, "px"),
];

/// Grid dots a grid-dot file cannot hold: what its reader would refuse.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridDotsError {
    /// No dots (the reader refuses a header-only file).
    #[error("no grid dots: a grid-dot file needs at least one")]
    Empty,
    /// A coordinate beyond [`GRID_LIMITS`].
    #[error("grid dot {index} has {column} = {} {unit}, beyond the grid-dot file's limit of ±{limit} {unit}", show_value(*value))]
    Range {
        /// 1-based index of the dot.
        index: usize,
        /// The column.
        column: &'static str,
        /// The value.
        value: f64,
        /// The limit.
        limit: f64,
        /// Its unit.
        unit: &'static str,
    },
}

crate::error::input_fault_always!(GridDotsError);

/// A dot's values in [`GRID_LIMITS`] order.
fn dot_values(d: &GridDot) -> [f64; 4] {
    [d.d_m, d.h_m, d.u_px, d.v_px]
}

/// Check `dots` as the grid-dot reader will (at least one, every value
/// within [`GRID_LIMITS`]): producers call it before writing, and the
/// writer refuses what fails it.
pub fn check_grid_dots(dots: &[GridDot]) -> Result<(), GridDotsError> {
    if dots.is_empty() {
        return Err(GridDotsError::Empty);
    }
    for (k, d) in dots.iter().enumerate() {
        for ((column, limit, unit), value) in GRID_LIMITS.into_iter().zip(dot_values(d)) {
            if !(-limit..=limit).contains(&value) {
                return Err(GridDotsError::Range {
                    index: k + 1,
                    column,
                    value,
                    limit,
                    unit,
                });
            }
        }
    }
    Ok(())
}

/// One grid-dot row as read.
#[derive(Deserialize)]
struct DotIn {
    d_m: Finite,
    h_m: Finite,
    u_px: Finite,
    v_px: Finite,
}

/// One grid-dot row as written.
#[derive(Serialize)]
struct DotOut {
    d_m: Fixed<6>,
    h_m: Fixed<6>,
    u_px: Fixed<4>,
    v_px: Fixed<4>,
}

/// Read a grid-dot file, in `corner` whatever convention it declares.
pub fn read_grid_dots(path: &Path) -> Result<Vec<GridDot>, CsvError> {
    let r = CsvReader::open(path, &GRID_COLUMNS, false)?;
    let convention = declared_in(&r)?.unwrap_or(PixelConvention::Corner);
    let mut dots = collect_grid_dots(r)?;
    for d in &mut dots {
        [d.u_px, d.v_px] = convention.to_corner([d.u_px, d.v_px]);
    }
    Ok(dots)
}

/// The pixel convention the first line of `r`'s file declares, if any
/// (read in the same pass as the rows).
pub fn declared_in<R: std::io::Read>(
    r: &CsvReader<R>,
) -> Result<Option<PixelConvention>, CsvError> {
    match declared_convention(&r.first_line()) {
        None => Ok(None),
        Some(Ok(c)) => Ok(Some(c)),
        Some(Err(text)) => Err(CsvError::Convention {
            path: r.path().to_path_buf(),
            text,
        }),
    }
}

/// Read grid dots from any reader (named `path` in errors).
pub fn parse_grid_dots(path: &Path, reader: impl Read) -> Result<Vec<GridDot>, CsvError> {
    collect_grid_dots(CsvReader::from_reader(path, reader, &GRID_COLUMNS, false)?)
}

fn collect_grid_dots<R: Read>(mut r: CsvReader<R>) -> Result<Vec<GridDot>, CsvError> {
    let mut dots = Vec::new();
    while let Some(d) = r.next_row::<DotIn>()? {
        let dot = GridDot {
            d_m: d.d_m.0,
            h_m: d.h_m.0,
            u_px: d.u_px.0,
            v_px: d.v_px.0,
        };
        for ((column, limit, unit), value) in GRID_LIMITS.into_iter().zip(dot_values(&dot)) {
            r.check_magnitude(column, value, limit, unit)?;
        }
        dots.push(dot);
    }
    if dots.is_empty() {
        return Err(CsvError::NoRows {
            path: r.path().to_path_buf(),
        });
    }
    Ok(dots)
}

/// Write grid dots (held in `corner`) with the contract header.
pub fn write_grid_dots(out: &mut Output, dots: &[GridDot]) -> std::io::Result<()> {
    write_grid_dots_in(out, dots, PixelConvention::Corner)
}

/// Write grid dots (held in `corner`) in `convention`, which the file's
/// first line then declares.
pub fn write_grid_dots_in(
    out: &mut Output,
    dots: &[GridDot],
    convention: PixelConvention,
) -> std::io::Result<()> {
    check_grid_dots(dots).map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e))?;
    out.writer()
        .write_all(convention_comment(convention).as_bytes())?;
    let rows = dots.iter().map(|d| {
        let [u, v] = convention.from_corner([d.u_px, d.v_px]);
        DotOut {
            d_m: Fixed(d.d_m),
            h_m: Fixed(d.h_m),
            u_px: Fixed(u),
            v_px: Fixed(v),
        }
    });
    write_rows(out.writer(), &GRID_COLUMNS, rows)
}
