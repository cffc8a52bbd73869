//! Grid-dot CSV, one file per camera: `d_m,h_m,u_px,v_px` (NOTES §3).

use super::csv::{CsvError, CsvReader};
use super::output::Output;
use crate::gridmap::GridDot;
use std::io::BufRead;
use std::path::Path;

/// The grid-dot header.
pub const GRID_COLUMNS: [&str; 4] = ["d_m", "h_m", "u_px", "v_px"];

/// Read a grid-dot file.
pub fn read_grid_dots(path: &Path) -> Result<Vec<GridDot>, CsvError> {
    let r = CsvReader::open(path, &GRID_COLUMNS, false)?;
    collect_grid_dots(r)
}

/// Read grid dots from any reader (named `path` in errors).
pub fn parse_grid_dots(path: &Path, reader: impl BufRead) -> Result<Vec<GridDot>, CsvError> {
    collect_grid_dots(CsvReader::from_reader(path, reader, &GRID_COLUMNS, false)?)
}

fn collect_grid_dots<R: BufRead>(mut r: CsvReader<R>) -> Result<Vec<GridDot>, CsvError> {
    let idx: Vec<usize> = GRID_COLUMNS
        .iter()
        .map(|c| r.column(c).unwrap_or(0))
        .collect();
    let mut dots = Vec::new();
    while let Some(row) = r.next_row()? {
        dots.push(GridDot {
            d_m: row.f64(idx[0])?,
            h_m: row.f64(idx[1])?,
            u_px: row.f64(idx[2])?,
            v_px: row.f64(idx[3])?,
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
    let w = out.writer();
    writeln!(w, "{}", GRID_COLUMNS.join(","))?;
    for d in dots {
        writeln!(w, "{:.6},{:.6},{:.4},{:.4}", d.d_m, d.h_m, d.u_px, d.v_px)?;
    }
    Ok(())
}
