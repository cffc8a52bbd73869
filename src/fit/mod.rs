//! Learning the unmeasured parts of a vortex from experiments: bounded
//! least squares of named vortex parameters ([`crate::wind::params`]) to
//! measured flights and hanging tables, with standard errors, correlations,
//! identifiability warnings and leave-one-out cross-validation
//! (docs/design.md §14). The study fitted nothing; its Eq. 3.1-3.4 are the
//! starting model.
//!
//! * [`data`] reads the experiments (a batch file) and hanging tables into
//!   [`problem::Item`]s.
//! * [`problem`] holds the items, free parameters and weights; [`predict`]
//!   predicts every observation for a parameter vector.
//! * [`solve`] runs Levenberg-Marquardt from many quasi-random starts over
//!   the priors (in parallel) and computes the uncertainty; [`explore`]
//!   groups the converged starts into basins with their Laplace evidence
//!   ([`density`] is the posterior density they and the sampler use).
//! * [`launch`] predicts launches without data per basin; [`sample`] draws
//!   the posterior with an ensemble sampler started from the basins.
//! * [`cross`] does leave-one-out: each held-out item is predicted by a fit
//!   made without it.
//! * [`table`] gathers the residual table; [`write`](mod@write) renders Markdown, CSV
//!   and JSON; [`vortex_out`] writes the fitted vortex file with its
//!   provenance.
//!
//! Left to callers: which parameters to free (a recommendation is in
//! [`recommended_free`]) and where to write.

use crate::value_text::show_value;
pub mod basin_text;
pub mod cross;
pub mod data;
pub mod density;
pub mod explore;
pub mod launch;
pub mod predict;
pub mod problem;
pub mod run;
pub mod sample;
pub mod solve;
pub mod synthetic;
pub mod table;
pub mod truth_check;
pub mod vortex_out;
pub mod weights;
pub mod write;

pub use problem::{FreeParam, Item, Problem, Weights};
pub use run::{run_fit, FitGroup, FitReport, FitRequest};
pub use solve::{fit, FitOptions, FitResult};

use std::path::PathBuf;
use thiserror::Error;

/// The free set `fit` uses for flights when `--free` is not given
/// (docs/design.md §14): the radial flow at the core radius (its sign turns
/// the core's continuity downdraft into an updraft), an annular updraft
/// (speed and radius), the drag multiplier, and the depth of a near-floor
/// layer of Vtheta. Chosen on the study's Tests 1 and 2 among the sets
/// tried: the one whose in-sample fit keeps both spheres aloft within 15 %
/// of their measured final times, with the lowest leave-one-test-out error
/// among those that do. The same four without the floor layer have a lower
/// leave-one-out error (14.4 % against 15.9 % mean) but land Test 1 15.3 %
/// late in-sample. Both choices were made on the only two flights there
/// are, so their leave-one-out figures are not free of that selection.
pub const RECOMMENDED_FLIGHT_FREE: [&str; 5] = [
    "vr_scale_1",
    "updraft_mps",
    "updraft_radius_m",
    "cd_scale",
    "floor_layer_m",
];
/// The free set for hanging tables: the core radius (not printed for the
/// low-swirl vortices) and an annular updraft's speed and radius (the light
/// objects need an upward or outward force the printed profiles lack).
/// Chosen by leave-one-row-out on Tables 3.2 and 3.3 fitted jointly per
/// swirl ratio, among the sets tried (docs/design.md §14).
pub const RECOMMENDED_HANG_FREE: [&str; 3] = ["rc", "updraft_mps", "updraft_radius_m"];

/// The recommended free set for the data given.
pub fn recommended_free(has_flights: bool) -> &'static [&'static str] {
    if has_flights {
        &RECOMMENDED_FLIGHT_FREE
    } else {
        &RECOMMENDED_HANG_FREE
    }
}

/// Why a fit cannot be made.
#[derive(Debug, Error)]
pub enum FitError {
    /// A parameter name the vortex model does not have.
    #[error("free parameter {name:?} {reason}")]
    Param {
        /// As given.
        name: String,
        /// Why.
        reason: String,
    },
    /// Bounds that leave no room.
    #[error("bounds of {name}: min {min} must be below max {max}")]
    Bounds {
        /// Parameter.
        name: String,
        /// Lower.
        min: f64,
        /// Upper.
        max: f64,
    },
    /// A malformed `--bound`.
    #[error("--bound {text:?}: expected NAME=MIN:MAX with finite numbers, e.g. rc=0.2:0.6")]
    BoundSyntax {
        /// As given.
        text: String,
    },
    /// An experiment with fewer points than free parameters.
    #[error("{path}: {points} points, fewer than the {free} free parameters")]
    TooFewPoints {
        /// File.
        path: PathBuf,
        /// Points.
        points: usize,
        /// Free parameters.
        free: usize,
    },
    /// Not more observations than free parameters overall.
    #[error("{observations} observations cannot determine {free} free parameters; free fewer or add data")]
    TooFewObservations {
        /// Observations.
        observations: usize,
        /// Free parameters.
        free: usize,
    },
    /// No free parameter.
    #[error("no free parameters")]
    NoFreeParameters,
    /// An experiment without a case.
    #[error("{path}: experiment {name:?} has no case file (object and start); add `case = ...` to its batch entry")]
    NoCase {
        /// Batch file.
        path: PathBuf,
        /// Experiment.
        name: String,
    },
    /// A hanging row without a measured radius.
    #[error("{path}:{line}: no measured_r_mm, so the row has nothing to fit")]
    NoMeasured {
        /// Table.
        path: PathBuf,
        /// Line.
        line: usize,
    },
    /// A requested swirl ratio with no row.
    #[error("{path}: no row has swirl ratio {} (rows have {have})", show_value(*swirl))]
    NoRowsForSwirl {
        /// Table.
        path: PathBuf,
        /// Swirl asked for.
        swirl: f64,
        /// Swirls present.
        have: String,
    },
    /// A predicted row whose swirl ratio no fitted group has.
    #[error("{path}:{line}: swirl ratio {} has no fitted group (fitted: {fitted}); fit a table with rows at this swirl ratio or drop --per-swirl", show_value(*swirl))]
    NoGroupForSwirl {
        /// Table.
        path: PathBuf,
        /// Line.
        line: usize,
        /// Swirl.
        swirl: f64,
        /// Groups fitted.
        fitted: String,
    },
    /// `vmax` freed for hanging rows, which set it per row.
    #[error(
        "vmax is set by each hanging row (its v_theta_max_mps); it cannot be free in a hanging fit"
    )]
    VmaxInHang,
    /// Nothing to fit.
    #[error("no data: give --batch FILE.toml (flights) and/or --hang TABLE.csv")]
    NoData,
    /// Reading data failed.
    #[error(transparent)]
    Batch(#[from] crate::io::batch::BatchError),
    /// A case file.
    #[error(transparent)]
    Case(#[from] crate::object::case_toml::CaseError),
    /// An experiment file.
    #[error(transparent)]
    Compare(#[from] crate::compare::CompareError),
    /// A hanging table.
    #[error(transparent)]
    Csv(#[from] crate::io::CsvError),
    /// Hanging rows' vortex files or objects.
    #[error(transparent)]
    HangRows(#[from] crate::equilibrium::rows::HangRowsError),
    /// The vortex.
    #[error(transparent)]
    Wind(#[from] crate::wind::WindError),
    /// A launches file without launches.
    #[error("{path}: no [[launch]] entries; a launches file needs at least one")]
    NoLaunches {
        /// File.
        path: PathBuf,
    },
    /// Launch predictions asked of a fit without flights.
    #[error("--predict-launch needs flights to fit (--batch): hanging tables give no vortex to fly launches in")]
    LaunchWithoutFlights,
    /// The sampler could not run.
    #[error("posterior sampler: {why}")]
    Sampler {
        /// Why.
        why: String,
    },
    /// A prediction's flight.
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    /// The fitted vortex file could not be written back as it was meant.
    #[error("{path}: the fitted file does not read back as written ({why})")]
    Rewrite {
        /// File.
        path: PathBuf,
        /// What differs.
        why: String,
    },
}

#[cfg(test)]
mod tests;

impl crate::error::InputFault for FitError {
    fn is_input_fault(&self) -> bool {
        match self {
            FitError::Compare(e) => crate::error::InputFault::is_input_fault(e),
            FitError::HangRows(e) => e.is_usage(),
            FitError::Rewrite { .. } | FitError::Sampler { .. } => false,
            FitError::Sim(e) => crate::error::InputFault::is_input_fault(e),
            _ => true,
        }
    }
}
