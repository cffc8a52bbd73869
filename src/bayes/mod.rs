//! Bayesian calibration numerics for the vortex fit: many-start exploration,
//! basins of converged minima, a Laplace evidence and an affine-invariant
//! ensemble MCMC sampler with its convergence diagnostics.
//!
//! Pure numerics: no file, terminal or command-line code, and nothing about
//! vortices. The model, its log posterior, the prior box and what is done
//! with a verdict are the callers' ([`crate::fit`]). The pieces, one job each:
//!
//! | job | module |
//! |---|---|
//! | quasi-random multistart points in `[0, 1)^d` (Owen-scrambled Sobol) | [`quasi`] |
//! | greedy clustering of converged minima into basins | [`basins`] |
//! | Laplace evidence and covariance at a mode | [`laplace`] |
//! | walkers drawn around modes, the start-ensemble checks | [`start`] |
//! | the stretch-move ensemble sampler (Goodman & Weare 2010, emcee) | [`stretch`] |
//! | a mode-jumping independence move from a mixture over the modes | [`jump`] |
//! | the stored chain | [`chain`] |
//! | autocorrelation time (Sokal window), split-R-hat, ESS, verdict | [`diagnostics`] |
//!
//! Randomness comes only from [`crate::rng::Rng`]; every stream is derived
//! from the caller's seed by a fixed mix, so results do not depend on the
//! number of rayon threads. Errors are [`BayesError`], carrying the value at
//! fault; nothing here panics on a caller's data.

pub mod basins;
pub mod chain;
pub mod diagnostics;
pub mod jump;
pub mod laplace;
pub mod quasi;
pub mod start;
pub mod stretch;
#[cfg(test)]
mod tests;

pub use basins::{cluster_minima, Basin, Clustering, DEFAULT_BASIN_RADIUS};
pub use chain::Chain;
pub use diagnostics::{
    compute_split_rhat, diagnose_chain, estimate_autocorr_time, AutocorrTime, Diagnostics,
};
pub use jump::JumpProposal;
pub use laplace::{laplace_covariance, laplace_log_evidence};
pub use quasi::quasi_random_points;
pub use start::{start_ball, BallCentre};
pub use stretch::{run_sampler, run_stretch, SamplerOptions};

use thiserror::Error;

/// Why a Bayesian computation cannot proceed. Each variant names the
/// offending value so the caller can say what to fix.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BayesError {
    /// The problem has no parameters.
    #[error("the parameter space has no dimensions")]
    NoDimensions,
    /// The ensemble is too small or odd (the split halves must be equal and
    /// each must span the space).
    #[error("{walkers} walkers for {dim} parameters: need an even number of at least {}", 2 * dim)]
    BadWalkerCount {
        /// Walkers asked for.
        walkers: usize,
        /// Parameters.
        dim: usize,
    },
    /// The sampler was asked for zero steps.
    #[error("the sampler needs at least one step")]
    NoSteps,
    /// The stretch scale `a` is not a finite number above 1.
    #[error("stretch scale a = {0} must be finite and above 1")]
    BadStretch(f64),
    /// A vector has the wrong length.
    #[error("{what} {index} has {len} values, expected {expected}")]
    WrongLength {
        /// What the vector is ("walker", "point", "centre", ...).
        what: &'static str,
        /// Its index.
        index: usize,
        /// Its length.
        len: usize,
        /// The length needed.
        expected: usize,
    },
    /// A coordinate or matrix entry is NaN or infinite.
    #[error("{what} {index}, entry {entry}, is {value} (not finite)")]
    NonFinite {
        /// What holds it ("walker", "centre", "matrix row", ...).
        what: &'static str,
        /// Its index.
        index: usize,
        /// Entry within it.
        entry: usize,
        /// The value.
        value: f64,
    },
    /// A start walker's log probability is not finite.
    #[error("start walker {walker} has log probability {value}: every start must lie inside the prior support")]
    StartOutsideSupport {
        /// The walker.
        walker: usize,
        /// Its log probability.
        value: f64,
    },
    /// The start walkers lie (nearly) in a lower-dimensional subspace, which
    /// the stretch move can never leave.
    #[error("start ensemble is degenerate (condition number {condition:e}, limit {limit:e}): the walkers do not span every parameter")]
    DegenerateEnsemble {
        /// Condition number of the centred, scaled walker matrix.
        condition: f64,
        /// The limit [`start::START_CONDITION_MAX`].
        limit: f64,
    },
    /// A covariance of a start ball has a negative, zero or non-finite
    /// diagonal entry, so not even a diagonal fallback exists.
    #[error(
        "centre {centre}: covariance diagonal entry {entry} is {value}, not a positive variance"
    )]
    BadVariance {
        /// The centre.
        centre: usize,
        /// The diagonal entry.
        entry: usize,
        /// Its value.
        value: f64,
    },
    /// Draws around a centre kept falling outside the caller's support.
    #[error("centre {centre}: {tries} consecutive draws were all rejected by the support test")]
    BallRejected {
        /// The centre.
        centre: usize,
        /// Draws tried for one walker.
        tries: usize,
    },
    /// More quasi-random points than the sequence holds.
    #[error("{n} quasi-random points asked for, at most {max} exist")]
    TooManyPoints {
        /// Points asked for.
        n: usize,
        /// The limit.
        max: usize,
    },
    /// More quasi-random dimensions than the sequence holds.
    #[error("{dim} quasi-random dimensions asked for, at most {max} exist")]
    TooManyDimensions {
        /// Dimensions asked for.
        dim: usize,
        /// The limit.
        max: usize,
    },
    /// A matrix is not square.
    #[error("matrix is {rows}x{cols}, not square")]
    NotSquare {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A matrix that must be symmetric is not.
    #[error("matrix entries ({row}, {col}) = {value} and ({col}, {row}) = {mirror} differ: not symmetric")]
    NotSymmetric {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// The entry.
        value: f64,
        /// Its mirror.
        mirror: f64,
    },
    /// A Hessian is not positive definite (the point is no strict maximum
    /// of the posterior); `min_diagonal` is its smallest diagonal entry.
    #[error("the Hessian of the negative log posterior is not positive definite (smallest diagonal entry {min_diagonal}): not a strict mode")]
    NotPositiveDefinite {
        /// The smallest diagonal entry.
        min_diagonal: f64,
    },
    /// The basin-clustering inputs disagree in length.
    #[error("{points} points but {costs} costs")]
    CostCount {
        /// Points given.
        points: usize,
        /// Costs given.
        costs: usize,
    },
    /// A scale or radius is not a positive finite number.
    #[error("{what} {index} is {value}, must be positive and finite")]
    NotPositive {
        /// What it is ("scale", "radius").
        what: &'static str,
        /// Its index (0 for a scalar).
        index: usize,
        /// The value.
        value: f64,
    },
}
