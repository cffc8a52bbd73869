//! The posterior density of a fit's free parameters: the likelihood of the
//! data times the priors of the vortex file ([`crate::wind::priors`]), the
//! quantity the basins' Laplace evidence and the sampler use
//! (docs/design.md §15, Kennedy & O'Hagan 2001 without the emulator: the
//! simulator is flown directly).
//!
//! * **Likelihood.** Residuals `r = (predicted - measured) / sigma` are
//!   taken as independent normal with a common scale `s` on top of the
//!   sigmas. [`Noise::Scaled`] (the default) does not trust the sigmas'
//!   size: `s` gets Jeffreys' prior `1/s` and is integrated out,
//!   `log L = ln Γ(m/2) - ln 2 - (m/2) ln(π SSR)`, so a model that cannot
//!   reach the data (model discrepancy) widens the posterior instead of
//!   pinning it. [`Noise::Fixed`] takes the sigmas as exact:
//!   `log L = -SSR/2 - (m/2) ln 2π`. Both leave out `-Σ ln sigma_i`, the
//!   same for every parameter vector.
//! * **Curvature** (Gauss-Newton): `H = J^T J / s^2 + diag(1/sd^2)` with
//!   `s^2 = SSR/m` (scaled) or 1 (fixed), the Hessian of `-log posterior`
//!   at a minimum where `J^T r = 0` and the residuals' own curvature is
//!   neglected.
//!
//! The residuals of a trajectory are correlated in time, which this
//! likelihood ignores; the scaled noise is the remedy this tool takes, and
//! `bench predict` checks on known truth whether the bands it gives cover
//! (README, "Accuracy and speed"). Left to callers: finding minima
//! ([`super::solve`]), sampling ([`super::sample`]).

use super::problem::Problem;
use super::solve::{cost_of, jacobian};
use nalgebra::DMatrix;

/// How the residuals' scale enters the likelihood (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Noise {
    /// A common scale on the sigmas, integrated out (Jeffreys prior).
    #[default]
    Scaled,
    /// The sigmas as given.
    Fixed,
}

impl Noise {
    /// How reports name it.
    pub fn describe(self) -> &'static str {
        match self {
            Noise::Scaled => "residuals normal with the sigmas times a common unknown scale (Jeffreys prior, integrated out)",
            Noise::Fixed => "residuals normal with the sigmas as given",
        }
    }
}

/// The posterior of `problem`'s free parameters given items `subset`.
#[derive(Debug, Clone, Copy)]
pub struct Density<'a> {
    /// The problem.
    pub problem: &'a Problem,
    /// The items it is conditioned on.
    pub subset: &'a [usize],
    /// The likelihood's noise model.
    pub noise: Noise,
}

impl Density<'_> {
    /// Observations.
    pub fn observations(&self) -> usize {
        self.problem.count_obs(self.subset)
    }

    /// Log likelihood of a sum of squared residuals (module docs).
    pub fn log_likelihood(&self, ssr: f64) -> f64 {
        let m = self.observations() as f64;
        if !(ssr.is_finite() && ssr >= 0.0) {
            return f64::NEG_INFINITY;
        }
        match self.noise {
            Noise::Fixed => -0.5 * ssr - 0.5 * m * (2.0 * std::f64::consts::PI).ln(),
            Noise::Scaled => {
                libm::lgamma(0.5 * m)
                    - std::f64::consts::LN_2
                    - 0.5 * m * (std::f64::consts::PI * ssr.max(f64::MIN_POSITIVE)).ln()
            }
        }
    }

    /// Log posterior at `p` (up to the evidence): `-inf` outside the
    /// bounds or where a constraint is broken, without flying.
    pub fn log_posterior(&self, p: &[f64]) -> f64 {
        let lp = self.problem.log_prior(self.subset, p);
        if lp == f64::NEG_INFINITY {
            return lp;
        }
        let ssr = cost_of(&self.problem.residuals(self.subset, p));
        lp + self.log_likelihood(ssr)
    }

    /// The Gauss-Newton Hessian of `-log posterior` at `p` (module docs),
    /// and the sum of squared residuals there.
    pub fn neg_hessian(&self, p: &[f64]) -> (DMatrix<f64>, f64) {
        let r = self.problem.residuals(self.subset, p);
        let ssr = cost_of(&r);
        let j = jacobian(self.problem, self.subset, p, &r);
        let m = r.len().max(1) as f64;
        let s2 = match self.noise {
            Noise::Fixed => 1.0,
            Noise::Scaled => (ssr / m).max(f64::MIN_POSITIVE),
        };
        let mut h = (j.transpose() * &j) / s2;
        for (k, f) in self.problem.free.iter().enumerate() {
            h[(k, k)] += f.prior_curvature();
        }
        (h, ssr)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_scaled_likelihood_is_the_fixed_one_integrated_over_the_scale() {
        // Integrate (2 pi s^2)^(-m/2) exp(-SSR / 2 s^2) / s over s numerically.
        let problem =
            crate::fit::synthetic::synthetic_problem(&[(0.305, 0.2795)], &["cd_scale"]).unwrap();
        let subset = [0usize];
        let d = Density {
            problem: &problem,
            subset: &subset,
            noise: Noise::Scaled,
        };
        let m = d.observations() as f64;
        let ssr = 0.7 * m;
        let (lo, hi, n) = (-6.0f64, 4.0f64, 40_000);
        let h = (hi - lo) / n as f64;
        let integral: f64 = (0..n)
            .map(|i| {
                let ln_s = lo + (i as f64 + 0.5) * h;
                let s2 = (2.0 * ln_s).exp();
                // ds / s = d ln s
                (-0.5 * m * (2.0 * std::f64::consts::PI * s2).ln() - ssr / (2.0 * s2)).exp() * h
            })
            .sum();
        assert_relative_eq!(d.log_likelihood(ssr), integral.ln(), epsilon = 1e-6);
    }
}
