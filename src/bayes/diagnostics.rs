//! Convergence diagnostics of an ensemble chain: integrated autocorrelation
//! time, effective sample size, split-R-hat, and a verdict with reasons.
//!
//! **Autocorrelation time** (emcee 3, Foreman-Mackey et al. 2013 and the
//! emcee "autocorrelation analysis" notes): for each walker the normalised
//! autocorrelation `rho_w(t) = sum_i c_i c_{i+t} / sum_i c_i^2` of its
//! centred series (the biased estimator, as emcee's FFT gives), averaged
//! over walkers; `tau(M) = 1 + 2 sum_{t=1..M} rho(t)`, taken at Sokal's
//! automatic window, the smallest `M` with `M >= c tau(M)`, `c` =
//! [`SOKAL_C`]. The sums are direct and stop at the window, and the window
//! is capped at [`WINDOW_CAP_FRACTION`] of the kept steps. The cap loses
//! nothing: a window that reaches it means `tau > steps / TAU_LENGTHS`, a
//! chain too short by the criterion below whatever the exact tau; such a
//! tau is flagged as a lower bound ([`AutocorrTime::capped`]). Measured at
//! the fit's size (64 walkers, 5,000 steps, 8 parameters; opt-level-3 test
//! build, 2 shared cores, `report_autocorr_cost` in `bayes/tests.rs`):
//! 0.25-0.3 s for tau 27 (window 136) and 0.5-0.6 s with every window at its cap
//! of 500, small beside the 320,000 model evaluations of such a chain, so
//! no FFT crate is needed.
//!
//! **Effective sample size** per parameter: `walkers x kept steps / tau`.
//!
//! **Split-R-hat** (Gelman & Rubin 1992, split form of Vehtari et al. 2021
//! without rank normalisation): each walker's kept series cut in two halves,
//! the `2 x walkers` halves taken as chains, `R = sqrt(var+ / W)` with
//! `var+ = (L-1)/L W + B/L`. Walkers of an ensemble are not independent
//! chains, but walkers stuck in different modes still show as `R >> 1`.
//!
//! **Verdict** ([`diagnose_chain`]): converged only when the kept steps are
//! at least [`TAU_LENGTHS`] times every parameter's tau, every split-R-hat is
//! at most [`RHAT_MAX`], the acceptance lies in
//! [`ACCEPTANCE_MIN`]..=[`ACCEPTANCE_MAX`] and no proposal returned NaN or
//! `+inf`; each failure is one sentence in [`Diagnostics::reasons`]. Choosing
//! the burn-in and what to do with a refusal are the caller's.

use super::chain::Chain;
use rayon::prelude::*;

/// Sokal's window constant `c`: the window is the smallest `M >= c tau(M)`
/// (emcee's default, 5).
pub const SOKAL_C: f64 = 5.0;

/// Kept steps needed per autocorrelation time (emcee's guidance, 50) for the
/// tau estimate itself to be trusted.
pub const TAU_LENGTHS: f64 = 50.0;

/// Largest window, as a fraction of the kept steps: `SOKAL_C / TAU_LENGTHS`,
/// where a window that is still open already proves `tau > steps /
/// TAU_LENGTHS`.
pub const WINDOW_CAP_FRACTION: f64 = SOKAL_C / TAU_LENGTHS;

/// Largest split-R-hat taken as mixed. With walkers as chains, a converged
/// chain of `n` kept steps gives `R ≈ 1 + tau / n`, 1.02 at [`TAU_LENGTHS`];
/// 1.05 leaves room for noise and still flags walkers in separate modes
/// (Vehtari et al. 2021 ask 1.01 of rank-normalised R over true chains).
pub const RHAT_MAX: f64 = 1.05;

/// Smallest sane acceptance fraction: below it walkers are stuck (emcee's
/// rule of thumb is 0.2-0.5; 8 curved dimensions may sit near 0.2).
pub const ACCEPTANCE_MIN: f64 = 0.1;

/// Largest sane acceptance fraction: above it the posterior is nearly flat
/// over the ensemble (an improper or unbounded direction).
pub const ACCEPTANCE_MAX: f64 = 0.9;

/// An integrated autocorrelation time estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutocorrTime {
    /// `tau` in steps (infinite when no walker's series varies).
    pub tau: f64,
    /// The window `M` used.
    pub window: usize,
    /// The window hit the cap: `tau` is a lower bound (see the module doc).
    pub capped: bool,
}

/// Integrated autocorrelation time of one parameter from one series per
/// walker (equal lengths; longer ones are cut to the shortest). Walkers
/// whose series is constant are left out.
pub fn estimate_autocorr_time(series: &[Vec<f64>]) -> AutocorrTime {
    let n = series.iter().map(Vec::len).min().unwrap_or(0);
    let centred: Vec<(Vec<f64>, f64)> = series
        .iter()
        .filter_map(|s| {
            let mean = s[..n].iter().sum::<f64>() / n as f64;
            let c: Vec<f64> = s[..n].iter().map(|v| v - mean).collect();
            let c0: f64 = c.iter().map(|v| v * v).sum();
            (c0 > 0.0 && c0.is_finite()).then_some((c, c0))
        })
        .collect();
    if centred.is_empty() || n < 2 {
        return AutocorrTime {
            tau: f64::INFINITY,
            window: 0,
            capped: true,
        };
    }
    let cap = ((n as f64 * WINDOW_CAP_FRACTION) as usize).clamp(1, n - 1);
    let walkers = centred.len() as f64;
    let mut tau = 1.0;
    for m in 1..=cap {
        let rho = centred
            .iter()
            .map(|(c, c0)| sum_products(&c[..n - m], &c[m..]) / c0)
            .sum::<f64>()
            / walkers;
        tau += 2.0 * rho;
        if m as f64 >= SOKAL_C * tau {
            return AutocorrTime {
                tau,
                window: m,
                capped: false,
            };
        }
    }
    AutocorrTime {
        tau,
        window: cap,
        capped: true,
    }
}

/// `sum a_i b_i` over the shorter length, in four interleaved partial sums
/// (which the compiler vectorises; a single running sum it may not reorder).
fn sum_products(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for i in 0..4 {
            acc[i] += x[i] * y[i];
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// Split-R-hat of one parameter from one series per walker (cut to the
/// shortest); NaN when fewer than 4 values per series are kept or no
/// series varies.
pub fn compute_split_rhat(series: &[Vec<f64>]) -> f64 {
    let n = series.iter().map(Vec::len).min().unwrap_or(0);
    let len = n / 2;
    if len < 2 {
        return f64::NAN;
    }
    let halves: Vec<&[f64]> = series
        .iter()
        .flat_map(|s| [&s[..len], &s[n - len..n]])
        .collect();
    let l = len as f64;
    let stats: Vec<(f64, f64)> = halves
        .iter()
        .map(|h| {
            let mean = h.iter().sum::<f64>() / l;
            let var = h.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (l - 1.0);
            (mean, var)
        })
        .collect();
    let m = stats.len() as f64;
    let within = stats.iter().map(|s| s.1).sum::<f64>() / m;
    let grand = stats.iter().map(|s| s.0).sum::<f64>() / m;
    let between = l * stats.iter().map(|s| (s.0 - grand).powi(2)).sum::<f64>() / (m - 1.0);
    if within.is_nan() || within <= 0.0 {
        return f64::NAN;
    }
    (((l - 1.0) / l * within + between / l) / within).sqrt()
}

/// Diagnostics of a chain after burn-in, and the verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostics {
    /// Integrated autocorrelation time per parameter, steps.
    pub tau: Vec<f64>,
    /// Whether each tau is only a lower bound (window at its cap).
    pub tau_capped: Vec<bool>,
    /// Effective sample size per parameter.
    pub ess: Vec<f64>,
    /// Split-R-hat per parameter.
    pub rhat: Vec<f64>,
    /// Acceptance fraction over the whole chain.
    pub acceptance: f64,
    /// Steps kept after burn-in.
    pub kept_steps: usize,
    /// True only when every criterion of the module doc holds.
    pub converged: bool,
    /// One sentence per failed criterion (empty when converged).
    pub reasons: Vec<String>,
}

/// Diagnoses `chain` after dropping the first `burn` steps. `names` names
/// the parameters in the reasons (missing names read "parameter k").
/// Parameters are estimated in parallel.
pub fn diagnose_chain(chain: &Chain, burn: usize, names: &[&str]) -> Diagnostics {
    let kept = chain.steps.saturating_sub(burn);
    let per_param: Vec<(AutocorrTime, f64)> = (0..chain.dim)
        .into_par_iter()
        .map(|k| {
            let series = chain.walker_series(k, burn);
            (estimate_autocorr_time(&series), compute_split_rhat(&series))
        })
        .collect();
    let name = |k: usize| {
        names
            .get(k)
            .map_or_else(|| format!("parameter {k}"), |s| s.to_string())
    };
    let mut reasons = Vec::new();
    if kept == 0 {
        reasons.push(format!(
            "a burn-in of {burn} steps leaves none of the chain's {} steps",
            chain.steps
        ));
    }
    for (k, (ac, rhat)) in per_param.iter().enumerate() {
        if kept > 0 && ac.tau.is_infinite() {
            reasons.push(format!(
                "{} never moves after burn-in (every walker constant)",
                name(k)
            ));
        } else if kept > 0 && (kept as f64) < TAU_LENGTHS * ac.tau {
            let (most, least) = if ac.capped {
                ("at most ", "at least ")
            } else {
                ("", "")
            };
            reasons.push(format!(
                "chain of {kept} steps is {most}{:.1} autocorrelation times of {} (tau {least}{:.1}); {TAU_LENGTHS} are needed",
                kept as f64 / ac.tau,
                name(k),
                ac.tau
            ));
        }
        if kept > 0 && (rhat.is_nan() || *rhat > RHAT_MAX) {
            reasons.push(format!(
                "split-R-hat of {} is {rhat:.3} (at most {RHAT_MAX} needed): walkers disagree, some may be stuck in another mode",
                name(k)
            ));
        }
    }
    let acceptance = chain.acceptance();
    if !(ACCEPTANCE_MIN..=ACCEPTANCE_MAX).contains(&acceptance) {
        reasons.push(format!(
            "acceptance {acceptance:.3} is outside {ACCEPTANCE_MIN}-{ACCEPTANCE_MAX}"
        ));
    }
    if chain.invalid_proposals > 0 {
        reasons.push(format!(
            "{} proposals had a NaN or +inf log probability",
            chain.invalid_proposals
        ));
    }
    let walkers_kept = (chain.walkers * kept) as f64;
    Diagnostics {
        tau: per_param.iter().map(|p| p.0.tau).collect(),
        tau_capped: per_param.iter().map(|p| p.0.capped).collect(),
        ess: per_param.iter().map(|p| walkers_kept / p.0.tau).collect(),
        rhat: per_param.iter().map(|p| p.1).collect(),
        acceptance,
        kept_steps: kept,
        converged: reasons.is_empty(),
        reasons,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    /// `walkers` stationary AR(1) series `x_t = phi x_{t-1} + sqrt(1 - phi^2) e_t`
    /// of length `n`, shifted by `offset(w)`.
    fn ar1_series(
        walkers: usize,
        n: usize,
        phi: f64,
        seed: u64,
        offset: impl Fn(usize) -> f64,
    ) -> Vec<Vec<f64>> {
        let mut rng = Rng::seed_from(seed);
        let s = (1.0 - phi * phi).sqrt();
        (0..walkers)
            .map(|w| {
                let mut x = rng.normal();
                (0..n)
                    .map(|_| {
                        x = phi * x + s * rng.normal();
                        x + offset(w)
                    })
                    .collect()
            })
            .collect()
    }

    /// A one-parameter chain holding the given walker series.
    fn chain_of(series: &[Vec<f64>], accepted_fraction: f64) -> Chain {
        let walkers = series.len();
        let steps = series[0].len();
        let positions = (0..steps)
            .flat_map(|s| series.iter().map(move |w| w[s]))
            .collect();
        Chain {
            dim: 1,
            walkers,
            steps,
            positions,
            log_prob: vec![0.0; steps * walkers],
            accepted: (accepted_fraction * (steps * walkers) as f64) as usize,
            invalid_proposals: 0,
            jump_proposals: 0,
            jumps_accepted: 0,
        }
    }

    #[test]
    fn ar1_tau_matches_theory() {
        for (phi, seed) in [(0.0, 4), (0.5, 1), (0.9, 2), (0.95, 3)] {
            let want = (1.0 + phi) / (1.0 - phi);
            let got = estimate_autocorr_time(&ar1_series(32, 10_000, phi, seed, |_| 0.0));
            assert!(!got.capped);
            assert!(got.window as f64 >= SOKAL_C * got.tau);
            let rel = (got.tau - want).abs() / want;
            assert!(rel < 0.15, "phi {phi}: tau {} vs {want}", got.tau);
        }
    }

    #[test]
    fn constant_and_short_series_have_no_tau() {
        let flat = vec![vec![2.0; 100]; 4];
        let got = estimate_autocorr_time(&flat);
        assert!(got.tau.is_infinite() && got.capped);
        assert!(estimate_autocorr_time(&[]).tau.is_infinite());
        assert!(compute_split_rhat(&flat).is_nan());
        assert!(compute_split_rhat(&[vec![1.0, 2.0, 3.0]]).is_nan());
    }

    #[test]
    fn window_cap_flags_a_lower_bound() {
        // tau 199 from 1,000 steps: the window (cap 100) cannot close.
        let got = estimate_autocorr_time(&ar1_series(8, 1_000, 0.99, 5, |_| 0.0));
        assert!(got.capped);
        assert_eq!(got.window, 100);
        assert!(got.tau > 100.0 / SOKAL_C);
    }

    #[test]
    fn rhat_is_one_when_mixed_and_large_when_stuck() {
        let mixed = ar1_series(32, 2_000, 0.5, 6, |_| 0.0);
        let r = compute_split_rhat(&mixed);
        assert!((r - 1.0).abs() < 0.01, "{r}");
        // Half the walkers around -3, half around +3, never crossing.
        let stuck = ar1_series(32, 2_000, 0.5, 7, |w| if w < 16 { -3.0 } else { 3.0 });
        let r = compute_split_rhat(&stuck);
        assert!(r > 2.0, "{r}");
        // A slow drift within every walker also shows (split halves differ).
        let drift: Vec<Vec<f64>> = (0..8)
            .map(|_| (0..400).map(|i| i as f64 / 100.0).collect())
            .collect();
        assert!(compute_split_rhat(&drift) > 1.1);
    }

    #[test]
    fn long_mixed_chain_is_converged() {
        let chain = chain_of(&ar1_series(32, 3_000, 0.8, 8, |_| 0.0), 0.4);
        let d = diagnose_chain(&chain, 500, &["x"]);
        assert!(d.converged, "{:?}", d.reasons);
        assert_eq!(d.kept_steps, 2_500);
        assert!((d.tau[0] - 9.0).abs() < 1.35, "{}", d.tau[0]);
        assert!((d.ess[0] - 32.0 * 2_500.0 / d.tau[0]).abs() < 1e-9);
    }

    #[test]
    fn short_chain_is_refused_with_a_reason() {
        // tau 39 and 400 steps: about 10 autocorrelation times, 50 needed.
        let chain = chain_of(&ar1_series(32, 400, 0.95, 9, |_| 0.0), 0.4);
        let d = diagnose_chain(&chain, 0, &["vr_scale_1"]);
        assert!(!d.converged);
        let tau_reason = |r: &&String| r.contains("autocorrelation times of vr_scale_1");
        let r = d.reasons.iter().find(tau_reason).expect("a tau reason");
        assert!(r.starts_with("chain of 400 steps is "), "{r}");
        assert!(r.ends_with("50 are needed"), "{r}");
    }

    #[test]
    fn stuck_walkers_bad_acceptance_and_empty_burn_are_reasons() {
        let stuck = ar1_series(16, 2_000, 0.3, 10, |w| if w % 2 == 0 { -4.0 } else { 4.0 });
        let d = diagnose_chain(&chain_of(&stuck, 0.02), 0, &[]);
        assert!(!d.converged);
        assert!(d.rhat[0] > 1.1);
        let rhat_reason = |r: &String| r.contains("split-R-hat of parameter 0");
        assert!(d.reasons.iter().any(rhat_reason));
        assert!(d.reasons.iter().any(|r| r.contains("acceptance 0.020")));
        let d = diagnose_chain(&chain_of(&stuck, 0.4), 2_000, &[]);
        assert!(!d.converged && d.kept_steps == 0);
        assert!(d.reasons[0].contains("leaves none"), "{:?}", d.reasons);
    }
}
