//! Experiment against simulation (study section 4.1, Tables 4.1-4.6;
//! docs/design.md §8).
//!
//! The simulation starts at rest at the experiment's first point (or a given
//! start) and is interpolated at the experimental times, never snapped to
//! the nearest step. Each row holds the experimental radial location, the
//! numerical one and their % difference relative to the experiment, for
//! every experimental time: after a simulated landing the simulation is held
//! at its impact point and the row is marked; then come the final time (ground
//! impact, or the last observed frame) and the final velocity (experimental:
//! distance between the last two frames times the frame rate). With an
//! ensemble, each row also carries the 5-95 % band and the summary the share
//! of experimental points inside it. Reading files is [`experiment`];
//! flying is [`crate::flight`]; rendering is the caller's.

use crate::value_text::show_value;
pub mod columns;
pub mod experiment;
pub mod format;
pub mod job;
pub mod role;
pub mod run;
pub mod table;

use crate::io::CsvError;
use crate::sim::SimError;
use std::path::PathBuf;
use thiserror::Error;

pub use experiment::{parse_experiment, read_experiment, read_experiment_bytes, Experiment};
pub use role::{fit_role, FitRole, FITTED_DATA_KEY};
pub use run::{
    run_comparison, CompareRun, EnsembleRequest, PosteriorRequest, PredictiveBand, RunExtras,
    StartChoice,
};
pub use table::{
    compare, compare_bands, Bands, Comparison, ComparisonRow, FinalFigure, MeasuredFinals,
    SigmaAgreement, SimulatedPath, AGREEMENT_SIGMAS,
};

/// Why a comparison cannot be made.
#[derive(Debug, Error)]
pub enum CompareError {
    /// A malformed file.
    #[error(transparent)]
    Csv(#[from] CsvError),
    /// A header column that no experiment file has, or one that
    /// contradicts another (both radial columns).
    #[error("{path}:{line}:{column}: column `{name}`: {why}")]
    Column {
        /// File.
        path: PathBuf,
        /// 1-based line of the header.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The column name.
        name: String,
        /// What is wrong.
        why: String,
    },
    /// A value a track column cannot hold (`outside_grid`, `pairing`).
    #[error("{path}:{line}:{column}: column `{name}` = {text:?} is not one of {expected}")]
    Value {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The column name.
        name: String,
        /// The text found.
        text: String,
        /// The values accepted.
        expected: &'static str,
    },
    /// Neither a track nor a series.
    #[error("{path}: {why}")]
    Shape {
        /// File.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// Times that do not increase.
    #[error("{path}:{line}: time {} s does not come after {} s (line {previous_line}); times must increase", show_value(*time_s), show_value(*previous_s))]
    Times {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// This time.
        time_s: f64,
        /// The time before.
        previous_s: f64,
        /// Its line.
        previous_line: usize,
    },
    /// Fewer than two points.
    #[error(
        "{path}: {points} experimental point(s); a comparison needs at least {}",
        experiment::MIN_POINTS
    )]
    TooFew {
        /// File.
        path: PathBuf,
        /// Points read.
        points: usize,
    },
    /// A value outside its physical range.
    #[error("{path}:{line}: {what} = {} {unit} is out of range: must be in [{}, {}] {unit}", show_value(*value), show_value(*min), show_value(*max))]
    Range {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// Unit of the value and the range.
        unit: &'static str,
        /// Which value.
        what: &'static str,
        /// Its value.
        value: f64,
        /// Smallest accepted.
        min: f64,
        /// Largest accepted.
        max: f64,
    },
    /// A figure of the comparison that is not finite (checked before
    /// anything is written).
    #[error("the comparison's {what} is {value}, not a finite number")]
    NotFinite {
        /// Which figure (with the experimental value it is relative to).
        what: String,
        /// Its value.
        value: f64,
    },
    /// The object never leaves the floor.
    #[error("the simulated object never leaves the floor: it lands at once (t = {t_s} s); check the start height and the object")]
    NeverFlies {
        /// Impact time.
        t_s: f64,
    },
    /// The simulation failed.
    #[error(transparent)]
    Sim(#[from] SimError),
}

impl crate::error::InputFault for CompareError {
    /// Every compare fault is the input's, except a simulation that failed
    /// for a reason other than its configuration.
    fn is_input_fault(&self) -> bool {
        match self {
            crate::compare::CompareError::Sim(s) => s.is_input_fault(),
            _ => true,
        }
    }
}
