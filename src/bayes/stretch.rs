//! The affine-invariant ensemble sampler of Goodman & Weare (2010) with the
//! stretch move, in the parallel "red-blue" form of emcee (Foreman-Mackey et
//! al. 2013, §3 and Algorithm 3).
//!
//! Walker `k` of one half moves against a partner `j` drawn uniformly from
//! the other half's current positions: `z` is drawn from
//! `g(z) ∝ 1/sqrt(z)` on `[1/a, a]` (as `z = ((a - 1) u + 1)^2 / a`), the
//! proposal is `Y = X_j + z (X_k - X_j)`, and it is accepted with
//! probability `min(1, z^(d-1) p(Y) / p(X_k))` (Goodman & Weare Eq. 7).
//! Within a half the updates are independent, so each half is evaluated in
//! parallel with rayon, then the other half moves against the updated
//! first. The first `walkers / 2` walkers form one half, the rest the other.
//! Each walker draws from its own [`Rng`] stream, seeded by a fixed mix of
//! the caller's seed and the walker index, three uniforms per step, so the
//! chain is the same for any number of threads.
//!
//! `log_prob` returns the log posterior up to a constant, `-inf` outside the
//! prior support; such a proposal is always rejected, so the chain never
//! enters it. NaN and `+inf` are rejected too and counted in
//! [`Chain::invalid_proposals`] (a model fault the diagnostics report).
//! Proposals with an overflowing coordinate are rejected without a call.
//!
//! Why not the `emcee` crate: crates.io's newest `emcee` is 1.0.0-alpha.2
//! (packaged August 2017), pinned to rand 0.3, evaluates walkers serially
//! through an `Rc`-held state (no parallel evaluation, its closure need not
//! be `Sync`) and has no autocorrelation estimate; it does reject `-inf`.
//! Randomness here must come from the project's pinned [`Rng`], so the
//! ~100 lines below replace it.
//!
//! Choosing the start ensemble, the number of steps and the burn-in is the
//! caller's ([`crate::bayes::start`], [`crate::bayes::diagnostics`]).

use super::chain::Chain;
use super::jump::JumpProposal;
use super::start::check_start_ensemble;
use super::BayesError;
use crate::rng::Rng;
use rayon::prelude::*;

/// The stretch scale `a` of Goodman & Weare (2010) and emcee's default.
pub const DEFAULT_STRETCH: f64 = 2.0;

/// Sampler settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplerOptions {
    /// Walkers: even, at least twice the dimension, and equal to the number
    /// of start positions.
    pub walkers: usize,
    /// Steps to run and store (each moves every walker once).
    pub steps: usize,
    /// Stretch scale `a > 1` ([`DEFAULT_STRETCH`]).
    pub stretch: f64,
    /// Seed of every walker's random stream.
    pub seed: u64,
    /// A mode-jumping sweep ([`super::jump`]) after every this many stretch
    /// steps (0: none; needs a proposal in [`run_sampler`]).
    pub jump_every: usize,
}

impl SamplerOptions {
    /// `walkers` and `steps` with the default stretch scale.
    pub fn new(walkers: usize, steps: usize, seed: u64) -> Self {
        SamplerOptions {
            walkers,
            steps,
            stretch: DEFAULT_STRETCH,
            seed,
            jump_every: 0,
        }
    }
}

/// Runs the red-blue stretch-move sampler from `start` (one position per
/// walker) for `opts.steps` steps; see the module doc. Errors when the
/// options or the start ensemble are invalid, or a start walker's log
/// probability is not finite (naming the walker).
pub fn run_stretch<F>(
    log_prob: F,
    start: &[Vec<f64>],
    opts: &SamplerOptions,
) -> Result<Chain, BayesError>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    run_sampler(log_prob, start, opts, None)
}

/// [`run_stretch`], with a mode-jumping sweep of every walker from `jumps`
/// after every `opts.jump_every` steps (none when `jumps` is None or
/// `jump_every` is 0). A jump sweep is stored as a step of its own.
pub fn run_sampler<F>(
    log_prob: F,
    start: &[Vec<f64>],
    opts: &SamplerOptions,
    jumps: Option<&JumpProposal>,
) -> Result<Chain, BayesError>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    let dim = check_start_ensemble(start, opts.walkers)?;
    if opts.steps == 0 {
        return Err(BayesError::NoSteps);
    }
    if !(opts.stretch.is_finite() && opts.stretch > 1.0) {
        return Err(BayesError::BadStretch(opts.stretch));
    }
    let walkers = opts.walkers;
    let mut lp: Vec<f64> = start.par_iter().map(|x| log_prob(x)).collect();
    if let Some((walker, &value)) = lp.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(BayesError::StartOutsideSupport { walker, value });
    }
    let mut pos: Vec<f64> = start.concat();
    let mut rngs: Vec<Rng> = (0..walkers)
        .map(|w| Rng::seed_from(crate::rng::stream_seed(opts.seed, w as u64)))
        .collect();
    let half = walkers / 2;
    let mut chain = Chain {
        dim,
        walkers,
        steps: opts.steps,
        positions: Vec::with_capacity(opts.steps * walkers * dim),
        log_prob: Vec::with_capacity(opts.steps * walkers),
        accepted: 0,
        invalid_proposals: 0,
        jump_proposals: 0,
        jumps_accepted: 0,
    };
    let jumps = jumps.filter(|j| opts.jump_every > 0 && j.dim() == dim);
    let stretch = Stretch {
        a: opts.stretch,
        dim,
    };
    for step in 0..opts.steps {
        if let Some(q) = jumps.filter(|_| step % (opts.jump_every + 1) == opts.jump_every) {
            let (accepted, invalid) = pos
                .par_chunks_mut(dim)
                .zip(lp.par_iter_mut())
                .zip(rngs.par_iter_mut())
                .map(|((x, lpx), rng)| q.update_walker(&log_prob, x, lpx, rng))
                .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
            chain.jump_proposals += walkers;
            chain.jumps_accepted += accepted;
            chain.invalid_proposals += invalid;
            chain.positions.extend_from_slice(&pos);
            chain.log_prob.extend_from_slice(&lp);
            continue;
        }
        for moving in 0..2 {
            let (pos_a, pos_b) = pos.split_at_mut(half * dim);
            let (lp_a, lp_b) = lp.split_at_mut(half);
            let (rng_a, rng_b) = rngs.split_at_mut(half);
            let (active, lp_active, rng_active, partners) = if moving == 0 {
                (pos_a, lp_a, rng_a, &*pos_b)
            } else {
                (pos_b, lp_b, rng_b, &*pos_a)
            };
            let (accepted, invalid) = active
                .par_chunks_mut(dim)
                .zip(lp_active.par_iter_mut())
                .zip(rng_active.par_iter_mut())
                .map(|((x, lpx), rng)| stretch.update_walker(&log_prob, x, lpx, partners, rng))
                .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
            chain.accepted += accepted;
            chain.invalid_proposals += invalid;
        }
        chain.positions.extend_from_slice(&pos);
        chain.log_prob.extend_from_slice(&lp);
    }
    Ok(chain)
}

/// The stretch move's fixed parameters.
struct Stretch {
    /// Scale `a`.
    a: f64,
    /// Dimension `d`.
    dim: usize,
}

impl Stretch {
    /// One stretch move of walker `x` (log probability `lpx`) against a
    /// partner drawn from `partners`, in place. Returns (accepted, invalid)
    /// as 0/1 counts.
    fn update_walker<F>(
        &self,
        log_prob: &F,
        x: &mut [f64],
        lpx: &mut f64,
        partners: &[f64],
        rng: &mut Rng,
    ) -> (usize, usize)
    where
        F: Fn(&[f64]) -> f64,
    {
        let n_partners = partners.len() / self.dim;
        let z = ((self.a - 1.0) * rng.uniform() + 1.0).powi(2) / self.a;
        // uniform() < 1, so the index is below n_partners; min() guards rounding.
        let j = ((rng.uniform() * n_partners as f64) as usize).min(n_partners - 1);
        let u = rng.uniform();
        let partner = &partners[j * self.dim..(j + 1) * self.dim];
        let y: Vec<f64> = partner
            .iter()
            .zip(x.iter())
            .map(|(p, xk)| p + z * (xk - p))
            .collect();
        if !y.iter().all(|v| v.is_finite()) {
            return (0, 0);
        }
        let lpy = log_prob(&y);
        if lpy.is_nan() || lpy == f64::INFINITY {
            return (0, 1);
        }
        // lpy = -inf makes the right side -inf, never above ln(u) >= -inf.
        let log_ratio = (self.dim as f64 - 1.0) * z.ln() + lpy - *lpx;
        if u.ln() < log_ratio {
            x.copy_from_slice(&y);
            *lpx = lpy;
            (1, 0)
        } else {
            (0, 0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bayes::diagnostics::diagnose_chain;
    use crate::bayes::start::{start_ball, BallCentre};
    use nalgebra::DMatrix;

    /// `n` walkers in a small ball around `mean`.
    fn small_ball(
        mean: Vec<f64>,
        n: usize,
        seed: u64,
        inside: &dyn Fn(&[f64]) -> bool,
    ) -> Vec<Vec<f64>> {
        let dim = mean.len();
        let centre = BallCentre {
            mean,
            covariance: DMatrix::identity(dim, dim) * 0.01,
            count: n,
        };
        start_ball(&[centre], seed, inside).unwrap()
    }

    #[test]
    fn chain_does_not_depend_on_thread_count() {
        let log_p = |p: &[f64]| -0.5 * p.iter().map(|v| v * v).sum::<f64>();
        let start = small_ball(vec![0.0; 3], 8, 6, &|_| true);
        let opts = SamplerOptions::new(8, 200, 11);
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| run_stretch(log_p, &start, &opts).unwrap())
        };
        let one = run(1);
        assert_eq!(one, run(3));
        assert_eq!(one.position(0, 0).len(), 3);
        let other = run_stretch(log_p, &start, &SamplerOptions { seed: 12, ..opts }).unwrap();
        assert_ne!(one.positions, other.positions);
    }

    #[test]
    fn invalid_runs_are_errors() {
        let log_p = |p: &[f64]| -0.5 * p[0] * p[0] - 0.5 * p[1] * p[1];
        let start = small_ball(vec![0.0, 0.0], 6, 7, &|_| true);
        let opts = SamplerOptions::new(6, 10, 1);
        assert!(run_stretch(log_p, &start, &opts).is_ok());
        assert_eq!(
            run_stretch(log_p, &start[..3], &SamplerOptions::new(3, 10, 1)),
            Err(BayesError::BadWalkerCount { walkers: 3, dim: 2 })
        );
        assert_eq!(
            run_stretch(log_p, &start[..2], &SamplerOptions::new(2, 10, 1)),
            Err(BayesError::BadWalkerCount { walkers: 2, dim: 2 })
        );
        assert!(matches!(
            run_stretch(log_p, &start, &SamplerOptions::new(8, 10, 1)),
            Err(BayesError::WrongLength {
                what: "start ensemble",
                ..
            })
        ));
        assert_eq!(
            run_stretch(log_p, &start, &SamplerOptions { steps: 0, ..opts }),
            Err(BayesError::NoSteps)
        );
        assert_eq!(
            run_stretch(
                log_p,
                &start,
                &SamplerOptions {
                    stretch: 1.0,
                    ..opts
                }
            ),
            Err(BayesError::BadStretch(1.0))
        );
        let outside = |p: &[f64]| {
            if p[0] > 5.0 {
                f64::NEG_INFINITY
            } else {
                log_p(p)
            }
        };
        let mut start = start;
        start[3][0] = 10.0;
        assert_eq!(
            run_stretch(outside, &start, &opts),
            Err(BayesError::StartOutsideSupport {
                walker: 3,
                value: f64::NEG_INFINITY
            })
        );
    }

    #[test]
    fn nan_proposals_are_rejected_and_counted() {
        let log_p = |p: &[f64]| {
            if p[0] > 0.2 {
                f64::NAN
            } else {
                -0.5 * (p[0] * p[0] + p[1] * p[1])
            }
        };
        let start = small_ball(vec![0.0, 0.0], 8, 8, &|p| p[0] < 0.2);
        let chain = run_stretch(log_p, &start, &SamplerOptions::new(8, 300, 3)).unwrap();
        assert!(chain.invalid_proposals > 0);
        assert!(chain.log_prob.iter().all(|v| v.is_finite()));
        let d = diagnose_chain(&chain, 0, &[]);
        assert!(d.reasons.iter().any(|r| r.contains("NaN or +inf")));
    }
}
