//! The header of an experiment file, checked against the two layouts
//! `compare` reads: a track (the track format's columns,
//! [`crate::track::track_csv`]) or a bare radial series. Unknown columns, a
//! partial track (`x_m`, `y_m` without `z_m`) and both radial columns at
//! once are refused at the header's line and column, so no column is ever
//! silently ignored. No thesis equation.

use super::CompareError;
use crate::track::track_csv::is_track_column;
use std::path::Path;

/// The position columns of a track.
pub const POSITION_COLUMNS: [&str; 3] = ["x_m", "y_m", "z_m"];
/// The radial columns of a series (one of them).
pub const RADIAL_COLUMNS: [&str; 2] = ["radial_location_m", "experimental_radial_location_m"];
/// The study's own columns, allowed in either layout.
pub const THESIS_COLUMNS: [&str; 2] = [
    "thesis_numerical_radial_location_m",
    "thesis_percent_difference",
];
/// The other columns of a series.
pub const SERIES_COLUMNS: [&str; 4] = [
    "time_s",
    "frame",
    "sigma_radial_location_mm",
    "sigma_radial_location_m",
];

/// Which layout a header is, and the radial column of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// A track: `time_s,x_m,y_m,z_m`, and any other track column.
    Track,
    /// A bare series with its radial column.
    Series(&'static str),
}

/// The layout of the header `names` (line `line` of `path`), every column
/// checked to belong to it.
pub fn check_experiment_columns(
    path: &Path,
    line: usize,
    names: &[String],
) -> Result<Layout, CompareError> {
    let has = |c: &str| names.iter().any(|n| n == c);
    let column = |name: &str, why: String| CompareError::Column {
        path: path.to_path_buf(),
        line,
        column: names.iter().position(|n| n == name).map_or(0, |i| i + 1),
        name: name.to_string(),
        why,
    };
    let positions: Vec<&str> = POSITION_COLUMNS.into_iter().filter(|c| has(c)).collect();
    let layout = match (positions.len(), RADIAL_COLUMNS.map(has)) {
        (3, _) => Layout::Track,
        (0, [true, true]) => {
            return Err(column(
                RADIAL_COLUMNS[1],
                format!("a series has one radial column, and `{}` is there too", RADIAL_COLUMNS[0]),
            ))
        }
        (0, [true, false]) => Layout::Series(RADIAL_COLUMNS[0]),
        (0, [false, true]) => Layout::Series(RADIAL_COLUMNS[1]),
        (0, _) => {
            return Err(CompareError::Shape {
                path: path.to_path_buf(),
                why: "neither a track (x_m, y_m, z_m) nor a series (radial_location_m or experimental_radial_location_m)".into(),
            })
        }
        _ => {
            let missing: Vec<&str> = POSITION_COLUMNS.into_iter().filter(|c| !has(c)).collect();
            return Err(column(
                positions[0],
                format!(
                    "a track needs x_m, y_m and z_m; {} missing",
                    missing.join(", ")
                ),
            ));
        }
    };
    for name in names {
        let known = THESIS_COLUMNS.contains(&name.as_str())
            || match layout {
                Layout::Track => is_track_column(name),
                Layout::Series(radial) => name == radial || SERIES_COLUMNS.contains(&name.as_str()),
            };
        if !known {
            let kind = match layout {
                Layout::Track => "a track",
                Layout::Series(_) => "a radial series",
            };
            return Err(column(
                name,
                format!("not a column of {kind} (see the README's file formats)"),
            ));
        }
    }
    Ok(layout)
}
