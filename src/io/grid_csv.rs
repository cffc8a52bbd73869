//! Grid-dot CSV, one file per camera: `d_m,h_m,u_px,v_px` (docs/design.md §3).

use super::csv::{CsvError, CsvReader, Finite};
use super::csv_write::{write_rows, Fixed};
use super::output::Output;
use crate::gridmap::GridDot;
use serde::{Deserialize, Serialize};
use std::io::Read;
use std::path::Path;

/// The grid-dot header.
pub const GRID_COLUMNS: [&str; 4] = ["d_m", "h_m", "u_px", "v_px"];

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

/// Read a grid-dot file.
pub fn read_grid_dots(path: &Path) -> Result<Vec<GridDot>, CsvError> {
    let r = CsvReader::open(path, &GRID_COLUMNS, false)?;
    collect_grid_dots(r)
}

/// Read grid dots from any reader (named `path` in errors).
pub fn parse_grid_dots(path: &Path, reader: impl Read) -> Result<Vec<GridDot>, CsvError> {
    collect_grid_dots(CsvReader::from_reader(path, reader, &GRID_COLUMNS, false)?)
}

fn collect_grid_dots<R: Read>(mut r: CsvReader<R>) -> Result<Vec<GridDot>, CsvError> {
    let mut dots = Vec::new();
    while let Some(d) = r.next_row::<DotIn>()? {
        dots.push(GridDot {
            d_m: d.d_m.0,
            h_m: d.h_m.0,
            u_px: d.u_px.0,
            v_px: d.v_px.0,
        });
    }
    if dots.is_empty() {
        return Err(CsvError::NoRows {
            path: r.path().to_path_buf(),
        });
    }
    Ok(dots)
}

/// Write grid dots with the contract header.
pub fn write_grid_dots(out: &mut Output, dots: &[GridDot]) -> std::io::Result<()> {
    let rows = dots.iter().map(|d| DotOut {
        d_m: Fixed(d.d_m),
        h_m: Fixed(d.h_m),
        u_px: Fixed(d.u_px),
        v_px: Fixed(d.v_px),
    });
    write_rows(out.writer(), &GRID_COLUMNS, rows)
}
