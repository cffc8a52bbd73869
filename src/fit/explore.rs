//! The distinct minima a many-start fit found ("basins"), each with its
//! cost, in-sample error, parameters ± standard error, and a Laplace
//! estimate of its log evidence including the prior (docs/design.md §15).
//!
//! * **Basins.** The converged starts of [`super::solve::fit`] (finite
//!   cost) are clustered by [`crate::bayes::cluster_minima`] in
//!   coordinates scaled by each bound range, within
//!   [`BASIN_RADIUS_OF_RANGE`]: a start joins the basin of the nearest
//!   better point if it is that close, else founds its own.
//! * **Evidence** (Laplace): `ln Z ≈ ln p(d | θ*) + ln p(θ*) + n/2 ln 2π -
//!   1/2 ln det H`, `H` the Gauss-Newton Hessian of `-ln posterior`
//!   ([`super::density`]) at the basin's best point, so a basin gains for
//!   fitting well and loses for being narrow. Its share of the posterior
//!   mass is `Z_b / Σ Z`. A basin on a bound or a constraint, or whose `H`
//!   is not positive definite, has no evidence (its Gaussian is cut off),
//!   and says so.
//! * **Standard errors** from `H^-1`, the Laplace covariance.
//!
//! Two basins within [`COMPARABLE_LOG_EVIDENCE`] of each other cannot be
//! told apart by the data. Left to callers: predicting with the basins
//! ([`super::launch`]) and sampling ([`super::sample`]).

use super::density::{Density, Noise};
use super::problem::Problem;
use super::solve::FitResult;
use super::table::mean_abs_percent_of;
use nalgebra::DMatrix;

/// Starts closer than this (Euclidean, in coordinates scaled by each
/// parameter's bound range) to a better basin's best point join it.
pub const BASIN_RADIUS_OF_RANGE: f64 = 0.05;
/// Basins whose log evidence differs by less than this (ln 20: odds under
/// 20 to 1) are comparable: the data do not choose between them.
pub const COMPARABLE_LOG_EVIDENCE: f64 = 3.0;
/// Points probed between two minima for a barrier.
pub const BARRIER_PROBES: usize = 3;
/// A rise of the cost above the higher end by more than this share is a
/// barrier between two minima.
pub const BARRIER_COST_SHARE: f64 = 0.02;
/// Minima farther apart than this (scaled) are not probed for a barrier.
pub const BARRIER_REACH: f64 = 0.5;
/// A parameter this close to a bound (share of its range) puts its basin
/// on the bound (no Laplace evidence).
const ON_BOUND_OF_RANGE: f64 = 1e-3;

/// One distinct minimum.
#[derive(Debug, Clone, PartialEq)]
pub struct Basin {
    /// Its best point.
    pub params: Vec<f64>,
    /// Sum of squared weighted residuals there.
    pub cost: f64,
    /// Starts that ended in it.
    pub starts: usize,
    /// In-sample mean |% diff| of the radial location over the fitted
    /// flights (None without flights).
    pub in_sample_pct: Option<f64>,
    /// Log posterior (unnormalised) at the best point.
    pub log_posterior: f64,
    /// Laplace log evidence (None: on a bound or constraint, or no
    /// positive-definite curvature).
    pub log_evidence: Option<f64>,
    /// Share of the posterior mass, from the evidences (None when this
    /// basin has no evidence).
    pub mass: Option<f64>,
    /// Laplace covariance `H^-1`.
    pub covariance: Option<DMatrix<f64>>,
    /// Standard errors (square roots of its diagonal).
    pub std_errors: Vec<Option<f64>>,
    /// Why the Laplace figures are missing or doubtful.
    pub notes: Vec<String>,
}

/// Group `result`'s starts into basins and give each its Laplace figures,
/// best (lowest cost) first.
pub fn find_basins(
    problem: &Problem,
    subset: &[usize],
    result: &FitResult,
    noise: Noise,
) -> Vec<Basin> {
    let ok: Vec<&super::solve::StartReport> = result
        .starts
        .iter()
        .filter(|s| s.cost.is_finite())
        .collect();
    let points: Vec<Vec<f64>> = ok.iter().map(|s| s.to.clone()).collect();
    let costs: Vec<f64> = ok.iter().map(|s| s.cost).collect();
    let scale: Vec<f64> = problem.free.iter().map(|f| f.max - f.min).collect();
    let clusters = crate::bayes::cluster_minima(&points, &costs, &scale, BASIN_RADIUS_OF_RANGE)
        .map(|c| c.basins)
        .unwrap_or_default();
    let density = Density {
        problem,
        subset,
        noise,
    };
    let merged = merge_without_barrier(problem, subset, &points, &costs, &scale, clusters);
    let mut basins: Vec<Basin> = {
        use rayon::prelude::*;
        merged
            .par_iter()
            .map(|(best, count)| laplace_basin(&density, &points[*best], *count))
            .collect()
    };
    let best_z = basins
        .iter()
        .filter_map(|b| b.log_evidence)
        .fold(f64::NEG_INFINITY, f64::max);
    let total: f64 = basins
        .iter()
        .filter_map(|b| b.log_evidence)
        .map(|z| (z - best_z).exp())
        .sum();
    for b in &mut basins {
        b.mass = b.log_evidence.map(|z| (z - best_z).exp() / total);
    }
    basins
}

/// Merge clusters whose best points are joined by a path without a
/// barrier: along the segment between them (at [`BARRIER_PROBES`] points)
/// the cost never exceeds the higher of the two by more than
/// [`BARRIER_COST_SHARE`]. A valley the solver stopped in at several
/// places is one basin. Only pairs closer than [`BARRIER_REACH`] (scaled)
/// are probed. Returns (best point index, starts) per basin, best first.
fn merge_without_barrier(
    problem: &Problem,
    subset: &[usize],
    points: &[Vec<f64>],
    costs: &[f64],
    scale: &[f64],
    clusters: Vec<crate::bayes::Basin>,
) -> Vec<(usize, usize)> {
    use rayon::prelude::*;
    let mut kept: Vec<(usize, usize)> = Vec::new();
    for c in clusters {
        let joins = |&(k, _): &(usize, usize)| -> bool {
            let (a, b) = (&points[k], &points[c.best]);
            let d: f64 = a
                .iter()
                .zip(b)
                .zip(scale)
                .map(|((x, y), s)| ((x - y) / s).powi(2))
                .sum::<f64>()
                .sqrt();
            if d > BARRIER_REACH {
                return false;
            }
            let top = costs[k].max(costs[c.best]) * (1.0 + BARRIER_COST_SHARE);
            (1..=BARRIER_PROBES).into_par_iter().all(|j| {
                let t = j as f64 / (BARRIER_PROBES + 1) as f64;
                let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
                super::solve::cost_of(&problem.residuals(subset, &q)) <= top
            })
        };
        match kept.iter().position(joins) {
            Some(i) => kept[i].1 += c.members.len(),
            None => kept.push((c.best, c.members.len())),
        }
    }
    kept
}

/// The Laplace figures of the basin whose best point is `p`.
fn laplace_basin(density: &Density, p: &[f64], starts: usize) -> Basin {
    let problem = density.problem;
    let (h, cost) = density.neg_hessian(p);
    let log_posterior = density.log_posterior(p);
    let mut notes = Vec::new();
    for (f, &x) in problem.free.iter().zip(p) {
        let e = ON_BOUND_OF_RANGE * (f.max - f.min);
        if x <= f.min + e || x >= f.max - e {
            notes.push(format!(
                "{} is on its bound ({}..{}): the Laplace approximation is cut off there",
                f.spec.name, f.min, f.max
            ));
        }
    }
    if problem.flux_excess(density.subset, p) > 0.0
        || problem.violation(density.subset, p).is_some()
    {
        notes.push("the updraft's flux is at or over the flow rate: the constraint cuts this basin's Gaussian".into());
    }
    let covariance = crate::bayes::laplace_covariance(&h).ok();
    let log_evidence = if notes.is_empty() && log_posterior.is_finite() {
        match crate::bayes::laplace_log_evidence(log_posterior, &h) {
            Ok(z) => Some(z),
            Err(e) => {
                notes.push(format!("no Laplace evidence: {e}"));
                None
            }
        }
    } else {
        None
    };
    let std_errors = (0..p.len())
        .map(|k| {
            covariance
                .as_ref()
                .map(|c| c[(k, k)])
                .filter(|v| v.is_finite() && *v > 0.0)
                .map(f64::sqrt)
        })
        .collect();
    Basin {
        params: p.to_vec(),
        cost,
        starts,
        in_sample_pct: mean_abs_percent_of(problem, density.subset, p),
        log_posterior,
        log_evidence,
        mass: None,
        covariance,
        std_errors,
        notes,
    }
}

/// Indices of basins whose evidence is within [`COMPARABLE_LOG_EVIDENCE`]
/// of the best evidence (all basins with evidence when none has one).
pub fn comparable(basins: &[Basin]) -> Vec<usize> {
    let best = basins
        .iter()
        .filter_map(|b| b.log_evidence)
        .fold(f64::NEG_INFINITY, f64::max);
    (0..basins.len())
        .filter(|&i| {
            basins[i]
                .log_evidence
                .is_some_and(|z| best - z <= COMPARABLE_LOG_EVIDENCE)
        })
        .collect()
}
