//! The file contracts of NOTES §3: grid-dot CSVs, pixel logs, track CSVs and
//! the rig TOML, plus atomic output.
//!
//! Readers stream line by line and report the file, the 1-based line and
//! column, and the offending text for every fault; they never panic on input.
//! Lines starting with `#` and blank lines are comments. Writers go through
//! [`output::Output`], which writes to a temporary file beside the target and
//! renames it into place only when the whole output is written.
//!
//! What the columns mean is documented in [`crate`]'s Conventions; what the
//! numbers are checked against (lattices, geometry) is left to the stages.

pub mod case_toml;
pub mod csv;
pub mod grid_csv;
pub mod output;
pub mod pixel_log;
pub mod rig_file;
pub mod toml_error;
pub mod track_csv;

pub use csv::{CsvError, CsvReader};
pub use grid_csv::{read_grid_dots, write_grid_dots};
pub use output::{ensure_not_input, Output, OutputError};
pub use pixel_log::{write_pixel_log, PixelLogReader, PixelObs};
pub use rig_file::{read_rig, RigFileError};
pub use track_csv::{
    read_track_points, write_track_header, write_track_row, StereoCols, TrackPoint, TrackRow,
};
