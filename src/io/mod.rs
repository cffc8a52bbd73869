//! The file contracts of docs/design.md §3: grid-dot CSVs, pixel logs, track CSVs and
//! the rig TOML, plus atomic output.
//!
//! Every CSV is read by the one reader of [`csv`] (on the `csv` crate), which
//! streams, and reports the file, the 1-based line and column, and the
//! offending text for every fault; it never panics on input. Lines starting
//! with `#` and blank lines are comments. CSVs are written with `csv::Writer`
//! and serde rows ([`csv_write`]); writers go through [`output::Output`],
//! which writes to a temporary file beside the target and renames it into
//! place only when the whole output is written (special files and links are
//! handled there). Every command states what it reads and writes in a
//! [`paths::PathPlan`], checked before any work; output folders are
//! [`output_dir::OutputDir`]s, marked by a [`manifest`] that names the
//! command that wrote them; [`cleanup`] removes what a run created when a
//! signal stops it; [`fd_path`] tells paths that name open descriptors
//! (`/dev/stdout`), which are streams.
//!
//! What the columns mean is documented in [`crate`]'s Conventions; what the
//! numbers are checked against (lattices, geometry) is left to the stages.

pub mod batch;
pub mod bounded;
pub mod builtin;
pub mod cleanup;
pub mod csv;
pub mod csv_error;
#[cfg(test)]
mod csv_tests;
pub mod csv_write;
pub mod fd_path;
pub mod first_line;
pub mod manifest;
pub mod output;
pub mod output_dir;
pub mod paths;
pub mod pixel_convention;
pub mod toml_error;

pub use builtin::{parse_source, CalibrationSource};
pub use csv::{CsvError, CsvReader};
pub use output::{Output, OutputError};
pub use output_dir::{create_dirs, OutputDir, OutputKind};
pub use paths::PathPlan;
