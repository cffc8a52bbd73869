//! Posterior sampling of a fit's free parameters: an affine-invariant
//! ensemble sampler ([`crate::bayes::run_stretch`], the stretch move of
//! Goodman & Weare 2010 as in emcee) on the density of [`super::density`],
//! started from the basins ([`super::explore`]), with its convergence
//! diagnostics (docs/design.md §15).
//!
//! * **Start.** The walkers are split among the basins in proportion to
//!   their Laplace mass (every basin with evidence gets at least two), each
//!   drawn from its basin's Laplace Gaussian shrunk by [`START_SHRINK`]
//!   and kept inside the prior's support; basins without evidence start
//!   walkers only when no basin has one.
//! * **Run.** [`SampleOptions::steps`] steps of [`SampleOptions::walkers`]
//!   walkers; the first [`BURN_SHARE`] are burn-in. The draws written are
//!   spread evenly over the kept steps.
//! * **Diagnostics** ([`crate::bayes::diagnose_chain`]): integrated
//!   autocorrelation time and effective sample size per parameter, split
//!   R-hat, acceptance; the chain is called converged only when they pass,
//!   and every output says when it is not.
//!
//! * **Jumps.** The stretch move mixes between well separated basins
//!   slowly, so every other step is a mode-jumping sweep
//!   ([`crate::bayes::jump`]): each walker proposes a point from a mixture
//!   of the basins' Laplace Gaussians (weights their Laplace masses,
//!   floored) and accepts it by independence Metropolis-Hastings, which
//!   keeps the posterior exact; the basins' shares in the draws are then
//!   the posterior's, not the Laplace masses'.
//!
//! Left to callers: writing the draws ([`super::vortex_out`]).

use super::density::{Density, Noise};
use super::explore::Basin;
use super::problem::Problem;
use super::FitError;
use crate::bayes::{
    diagnose_chain, jump::mixture_from_draws, run_sampler, start_ball, BallCentre, Diagnostics,
    JumpProposal, SamplerOptions,
};
use nalgebra::DMatrix;

/// Share of the steps dropped as burn-in.
pub const BURN_SHARE: f64 = 0.3;
/// Walkers start in their basin's Laplace Gaussian with its covariance
/// times this (a tight ball that the ensemble widens).
pub const START_SHRINK: f64 = 0.25;
/// Default walkers per free parameter (at least [`MIN_WALKERS`]).
pub const WALKERS_PER_PARAM: usize = 4;
/// Fewest walkers.
pub const MIN_WALKERS: usize = 16;
/// Default steps of the chain.
pub const DEFAULT_STEPS: usize = 1800;
/// Stretch steps between two mode-jumping sweeps ([`crate::bayes::jump`]).
pub const JUMP_EVERY: usize = 1;

/// How to sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleOptions {
    /// Draws to keep.
    pub draws: usize,
    /// Walkers (0: [`WALKERS_PER_PARAM`] per free parameter, at least
    /// [`MIN_WALKERS`], even).
    pub walkers: usize,
    /// Steps, burn-in included.
    pub steps: usize,
    /// Seed.
    pub seed: u64,
    /// Likelihood noise model.
    pub noise: Noise,
}

/// A finished posterior run.
#[derive(Debug, Clone)]
pub struct PosteriorRun {
    /// The draws kept, one value per free parameter each.
    pub draws: Vec<Vec<f64>>,
    /// The chain's diagnostics.
    pub diagnostics: Diagnostics,
    /// Walkers.
    pub walkers: usize,
    /// Steps run.
    pub steps: usize,
    /// Steps dropped as burn-in.
    pub burn: usize,
    /// Walkers started in each basin.
    pub started_in: Vec<usize>,
    /// Basins in the mode-jumping mixture.
    pub jump_basins: usize,
    /// Of those, refitted to the burn-in's draws.
    pub refitted_basins: usize,
    /// Acceptance of the mode-jumping sweeps (None: no basin had a
    /// covariance, so no jumps).
    pub jump_acceptance: Option<f64>,
}

impl PosteriorRun {
    /// One line: the sampler and its settings.
    pub fn describe(&self) -> String {
        format!(
            "affine-invariant ensemble sampler (stretch move, a = 2), {} walkers, {} steps, first {} burn-in, {} draws kept; walkers started from the basins {:?}; {}",
            self.walkers,
            self.steps,
            self.burn,
            self.draws.len(),
            self.started_in,
            match self.jump_acceptance {
                Some(a) => format!(
                    "every {} steps a mode-jumping sweep (independence Metropolis-Hastings) from a mixture over {} basins (the Laplace Gaussians in burn-in, then {} of them refitted to the burn-in's draws; widened x{}), {:.0} % of the kept chain's jumps accepted",
                    JUMP_EVERY + 1,
                    self.jump_basins,
                    self.refitted_basins,
                    crate::bayes::jump::JUMP_WIDEN,
                    100.0 * a
                ),
                None => "no mode-jumping sweeps (no basin has a covariance)".into(),
            }
        )
    }
}

/// Walkers for `n` free parameters (`asked`, or the default), even.
pub fn walker_count(n: usize, asked: usize) -> usize {
    let w = if asked > 0 {
        asked
    } else {
        (WALKERS_PER_PARAM * n).max(MIN_WALKERS)
    };
    w.max(2 * n + 2).div_ceil(2) * 2
}

/// Sample the posterior of `problem`'s free parameters given `subset`.
pub fn sample_posterior(
    problem: &Problem,
    subset: &[usize],
    basins: &[Basin],
    opts: &SampleOptions,
) -> Result<PosteriorRun, FitError> {
    let n = problem.free.len();
    let walkers = walker_count(n, opts.walkers);
    let density = Density {
        problem,
        subset,
        noise: opts.noise,
    };
    let counts = split_walkers(basins, walkers);
    let centres: Vec<BallCentre> = basins
        .iter()
        .zip(&counts)
        .filter(|(_, &c)| c > 0)
        .map(|(basin, &count)| BallCentre {
            mean: basin.params.clone(),
            covariance: basin.covariance.as_ref().map_or_else(
                || {
                    DMatrix::from_fn(n, n, |i, k| {
                        if i == k {
                            let f = &problem.free[i];
                            (1e-3 * (f.max - f.min)).powi(2)
                        } else {
                            0.0
                        }
                    })
                },
                |c| c * START_SHRINK,
            ),
            count,
        })
        .collect();
    let accept = |p: &[f64]| problem.log_prior(subset, p).is_finite();
    let start = start_ball(&centres, opts.seed, &accept)
        .map_err(|e| FitError::Sampler { why: e.to_string() })?;
    let parts: Vec<(f64, Vec<f64>, DMatrix<f64>)> = basins
        .iter()
        .filter_map(|b| {
            let c = b.covariance.as_ref()?;
            Some((b.mass.unwrap_or(0.0), b.params.clone(), c.clone()))
        })
        .collect();
    let jumps = if parts.is_empty() {
        None
    } else {
        Some(JumpProposal::new(&parts).map_err(|e| FitError::Sampler { why: e.to_string() })?)
    };
    let burn = ((opts.steps as f64) * BURN_SHARE).round() as usize;
    let sampler = |start: &[Vec<f64>], steps: usize, seed: u64, q: Option<&JumpProposal>| {
        run_sampler(
            |p: &[f64]| density.log_posterior(p),
            start,
            &SamplerOptions {
                walkers,
                steps,
                stretch: crate::bayes::stretch::DEFAULT_STRETCH,
                seed,
                jump_every: JUMP_EVERY,
            },
            q,
        )
        .map_err(|e| FitError::Sampler { why: e.to_string() })
    };
    // Burn-in with the Laplace mixture, then the kept chain with a mixture
    // fitted to the burn-in's second half (fixed from there on, so the kept
    // chain is a plain Markov chain).
    let (chain, jumps, refitted) = if burn > 0 && burn < opts.steps {
        let warm = sampler(&start, burn, opts.seed, jumps.as_ref())?;
        let centres: Vec<Vec<f64>> = parts.iter().map(|p| p.1.clone()).collect();
        let fitted = mixture_from_draws(&warm.flat_draws(burn / 2, 1), &centres);
        let refitted = fitted.iter().filter(|f| f.is_some()).count();
        // Fitted components where the burn-in went; the Laplace ones, at
        // their (floored) mass, where it did not.
        let merged: Vec<_> = fitted
            .into_iter()
            .zip(&parts)
            .map(|(f, p)| f.unwrap_or_else(|| (0.0, p.1.clone(), p.2.clone())))
            .collect();
        let q = if refitted == 0 {
            jumps
        } else {
            JumpProposal::new(&merged).ok().or(jumps)
        };
        let last: Vec<Vec<f64>> = (0..walkers)
            .map(|w| warm.position(burn - 1, w).to_vec())
            .collect();
        let chain = sampler(&last, opts.steps - burn, opts.seed ^ 0x5eed, q.as_ref())?;
        (chain, q, refitted)
    } else {
        let chain = sampler(&start, opts.steps, opts.seed, jumps.as_ref())?;
        (chain, jumps, 0)
    };
    let kept_from = if burn < opts.steps { 0 } else { burn };
    let names: Vec<&str> = problem.free.iter().map(|f| f.spec.name.as_str()).collect();
    let diagnostics = diagnose_chain(&chain, kept_from, &names);
    let kept = chain.flat_draws(kept_from, 1);
    let draws = if kept.is_empty() {
        Vec::new()
    } else {
        (0..opts.draws.min(kept.len()))
            .map(|i| kept[i * kept.len() / opts.draws.min(kept.len())].clone())
            .collect()
    };
    Ok(PosteriorRun {
        draws,
        diagnostics,
        walkers,
        steps: opts.steps,
        burn,
        started_in: counts,
        jump_basins: if jumps.is_some() { parts.len() } else { 0 },
        refitted_basins: refitted,
        jump_acceptance: chain.jump_acceptance(),
    })
}

/// Walkers per basin: in proportion to the Laplace masses, at least two in
/// each basin with evidence; all in the best basin when none has one.
fn split_walkers(basins: &[Basin], walkers: usize) -> Vec<usize> {
    let mut counts = vec![0usize; basins.len()];
    let masses: Vec<f64> = basins.iter().map(|b| b.mass.unwrap_or(0.0)).collect();
    let total: f64 = masses.iter().sum();
    if basins.is_empty() {
        return counts;
    }
    if total <= 0.0 {
        counts[0] = walkers;
        return counts;
    }
    for (c, &m) in counts.iter_mut().zip(&masses) {
        if m > 0.0 {
            *c = (((m / total) * walkers as f64 / 2.0).floor() as usize).max(1) * 2;
        }
    }
    // Trim or fill at the best basin so that the counts add up.
    let sum: usize = counts.iter().sum();
    let best = masses
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0, |(i, _)| i);
    if sum > walkers {
        let over = sum - walkers;
        counts[best] = counts[best].saturating_sub(over).max(2);
        let now: usize = counts.iter().sum();
        if now > walkers {
            // Too many basins for the walkers: keep the most massive ones.
            let mut order: Vec<usize> = (0..counts.len()).collect();
            order.sort_by(|&a, &b| masses[b].total_cmp(&masses[a]));
            let mut left = walkers;
            for &i in &order {
                counts[i] = counts[i].min(left);
                left -= counts[i];
            }
        }
    } else {
        counts[best] += walkers - sum;
    }
    counts
}
