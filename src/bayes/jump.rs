//! A mode-jumping move for the ensemble sampler: a Metropolis-Hastings
//! independence proposal drawn from a mixture of Gaussians placed on the
//! modes (e.g. the basins' Laplace approximations, widened).
//!
//! The stretch move ([`super::stretch`]) explores one mode well but crosses
//! between well separated modes only as fast as walkers happen to straddle
//! them, so an ensemble started across several basins keeps the start's
//! shares and its split-R-hat never settles. An independence proposal
//! `q(y)` that covers every mode lets a walker jump to any of them: `y ~ q`
//! is accepted with probability `min(1, p(y) q(x) / (p(x) q(y)))`
//! (Hastings 1970; Tierney 1994 §2.3.3), which leaves `p` invariant
//! whatever `q` is, so a poor mixture costs acceptance, never correctness.
//! Composed with stretch sweeps (between whole sweeps, so the stretch
//! move's complementary ensemble is fixed while it runs), the chain mixes
//! across modes and the diagnostics mean what they say.
//!
//! Components are widened by [`JUMP_WIDEN`] (a heavier cover than the
//! Laplace Gaussian, whose tails are too light for curved modes), and every
//! component keeps at least [`MIN_COMPONENT_WEIGHT`] of the mixture so
//! that a mode the Laplace masses underrate is still proposed.
//!
//! Left to callers: choosing the components ([`crate::fit::sample`]).

use super::BayesError;
use crate::rng::Rng;
use nalgebra::{Cholesky, DMatrix, DVector};

/// Standard deviations of each component are the given ones times this.
pub const JUMP_WIDEN: f64 = 1.3;
/// Least share of the mixture per component (before renormalising).
pub const MIN_COMPONENT_WEIGHT: f64 = 0.02;

/// One Gaussian of the mixture.
#[derive(Debug, Clone, PartialEq)]
struct Component {
    /// Log of its (normalised) weight.
    log_weight: f64,
    /// Mean.
    mean: DVector<f64>,
    /// Lower Cholesky factor of the widened covariance.
    chol: DMatrix<f64>,
    /// -(d/2) ln 2 pi - ln det L: the log normalising constant.
    log_norm: f64,
}

/// A mixture of Gaussians used as an independence proposal (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct JumpProposal {
    components: Vec<Component>,
    dim: usize,
}

impl JumpProposal {
    /// A mixture of `(weight, mean, covariance)` components; the
    /// covariances are widened by [`JUMP_WIDEN`] and the weights floored at
    /// [`MIN_COMPONENT_WEIGHT`], then normalised. Errors on no component,
    /// mismatched sizes, a non-finite or negative weight or mean, or a
    /// covariance that is not positive definite.
    pub fn new(parts: &[Part]) -> Result<Self, BayesError> {
        let dim = parts.first().map_or(0, |p| p.1.len());
        if dim == 0 {
            return Err(BayesError::NoDimensions);
        }
        let total: f64 = parts.iter().map(|p| p.0.max(0.0)).sum();
        let mut components = Vec::with_capacity(parts.len());
        for (index, (weight, mean, cov)) in parts.iter().enumerate() {
            if mean.len() != dim {
                return Err(BayesError::WrongLength {
                    what: "component mean",
                    index,
                    len: mean.len(),
                    expected: dim,
                });
            }
            if cov.nrows() != dim || cov.ncols() != dim {
                return Err(BayesError::WrongLength {
                    what: "component covariance",
                    index,
                    len: cov.nrows(),
                    expected: dim,
                });
            }
            if !(weight.is_finite() && *weight >= 0.0) {
                return Err(BayesError::NotPositive {
                    what: "component weight",
                    index,
                    value: *weight,
                });
            }
            if let Some((entry, &value)) = mean.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(BayesError::NonFinite {
                    what: "component mean",
                    index,
                    entry,
                    value,
                });
            }
            let widened = cov * (JUMP_WIDEN * JUMP_WIDEN);
            let chol = Cholesky::new(widened)
                .ok_or(BayesError::NotPositiveDefinite {
                    min_diagonal: cov.diagonal().min(),
                })?
                .l();
            let log_det_l: f64 = chol.diagonal().iter().map(|v| v.ln()).sum();
            let share = if total > 0.0 { weight / total } else { 1.0 };
            components.push(Component {
                log_weight: share.max(MIN_COMPONENT_WEIGHT),
                mean: DVector::from_column_slice(mean),
                chol,
                log_norm: -0.5 * dim as f64 * (2.0 * std::f64::consts::PI).ln() - log_det_l,
            });
        }
        let sum: f64 = components.iter().map(|c| c.log_weight).sum();
        for c in &mut components {
            c.log_weight = (c.log_weight / sum).ln();
        }
        Ok(JumpProposal { components, dim })
    }

    /// Dimension of the proposal.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// A draw from the mixture.
    pub fn draw(&self, rng: &mut Rng) -> Vec<f64> {
        let u = rng.uniform();
        let mut acc = 0.0;
        let mut pick = self.components.len() - 1;
        for (i, c) in self.components.iter().enumerate() {
            acc += c.log_weight.exp();
            if u < acc {
                pick = i;
                break;
            }
        }
        let c = &self.components[pick];
        let z = DVector::from_fn(self.dim, |_, _| rng.normal());
        (&c.mean + &c.chol * z).iter().copied().collect()
    }

    /// Log density of the mixture at `x`.
    pub fn log_density(&self, x: &[f64]) -> f64 {
        let x = DVector::from_column_slice(x);
        let terms: Vec<f64> = self
            .components
            .iter()
            .map(|c| {
                let d = &x - &c.mean;
                let z = c
                    .chol
                    .solve_lower_triangular(&d)
                    .map_or(f64::INFINITY, |z| z.norm_squared());
                c.log_weight + c.log_norm - 0.5 * z
            })
            .collect();
        log_sum_exp(&terms)
    }

    /// One independence move of walker `x` (log probability `lpx`) in
    /// place: (accepted, invalid) as 0/1 counts (module doc).
    pub fn update_walker<F>(
        &self,
        log_prob: &F,
        x: &mut [f64],
        lpx: &mut f64,
        rng: &mut Rng,
    ) -> (usize, usize)
    where
        F: Fn(&[f64]) -> f64,
    {
        let y = self.draw(rng);
        let u = rng.uniform();
        if !y.iter().all(|v| v.is_finite()) {
            return (0, 0);
        }
        let lpy = log_prob(&y);
        if lpy.is_nan() || lpy == f64::INFINITY {
            return (0, 1);
        }
        let log_ratio = lpy - *lpx + self.log_density(x) - self.log_density(&y);
        if u.ln() < log_ratio {
            x.copy_from_slice(&y);
            *lpx = lpy;
            (1, 0)
        } else {
            (0, 0)
        }
    }
}

/// Fewest draws per mixture component fitted by [`mixture_from_draws`],
/// per dimension.
pub const MIN_DRAWS_PER_DIM: usize = 4;

/// A `(weight, mean, covariance)` component.
pub type Part = (f64, Vec<f64>, DMatrix<f64>);

/// Per centre, the component fitted to `draws` (e.g. a burn-in's): each
/// draw goes to the nearest of `centres` (distance in units of each
/// coordinate's spread over all draws); a centre holding at least
/// [`MIN_DRAWS_PER_DIM`] draws per dimension gets its draws' share, mean
/// and covariance, the others None (the caller keeps its own component
/// there: a mode the mixture does not cover traps an independence move's
/// walker).
pub fn mixture_from_draws(draws: &[Vec<f64>], centres: &[Vec<f64>]) -> Vec<Option<Part>> {
    let Some(dim) = draws.first().map(Vec::len) else {
        return vec![None; centres.len()];
    };
    let n = draws.len() as f64;
    let spread: Vec<f64> = (0..dim)
        .map(|k| {
            let m = draws.iter().map(|d| d[k]).sum::<f64>() / n;
            let v = draws.iter().map(|d| (d[k] - m).powi(2)).sum::<f64>() / n;
            if v > 0.0 {
                v.sqrt()
            } else {
                1.0
            }
        })
        .collect();
    let nearest = |d: &[f64]| {
        centres
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let dist: f64 = (0..dim).map(|k| ((d[k] - c[k]) / spread[k]).powi(2)).sum();
                (i, dist)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(0, |(i, _)| i)
    };
    let mut members: Vec<Vec<&Vec<f64>>> = vec![Vec::new(); centres.len()];
    for d in draws.iter().filter(|d| d.len() == dim) {
        members[nearest(d)].push(d);
    }
    members
        .iter()
        .map(|m| {
            if m.len() < MIN_DRAWS_PER_DIM * dim {
                return None;
            }
            let k = m.len() as f64;
            let mean = DVector::from_fn(dim, |i, _| m.iter().map(|d| d[i]).sum::<f64>() / k);
            let mut cov = DMatrix::zeros(dim, dim);
            for d in m {
                let e = DVector::from_column_slice(d) - &mean;
                cov += &e * e.transpose();
            }
            cov /= k - 1.0;
            // A component whose draws sit on a line has no density: drop it.
            Cholesky::new(cov.clone())?;
            Some((k / n, mean.iter().copied().collect(), cov))
        })
        .collect()
}

/// ln(sum(exp(v))) without overflow (-inf for no finite term).
fn log_sum_exp(v: &[f64]) -> f64 {
    let m = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !m.is_finite() {
        return m;
    }
    m + v.iter().map(|t| (t - m).exp()).sum::<f64>().ln()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn density_of_one_component_is_the_widened_gaussian() {
        let q =
            JumpProposal::new(&[(1.0, vec![1.0, -2.0], DMatrix::identity(2, 2) * 4.0)]).unwrap();
        let s2 = 4.0 * JUMP_WIDEN * JUMP_WIDEN;
        let expected = -(2.0 * std::f64::consts::PI * s2).ln() - 0.5 * (1.0 + 4.0) / s2;
        assert_relative_eq!(q.log_density(&[2.0, 0.0]), expected, epsilon = 1e-12);
    }

    #[test]
    fn draws_follow_the_weights_and_floor() {
        let c = DMatrix::identity(1, 1) * 0.01;
        let q =
            JumpProposal::new(&[(0.999, vec![0.0], c.clone()), (0.001, vec![10.0], c)]).unwrap();
        let mut rng = Rng::seed_from(3);
        let far = (0..20_000).filter(|_| q.draw(&mut rng)[0] > 5.0).count() as f64 / 20_000.0;
        // The small component is floored to 0.05 before renormalising.
        let expected = MIN_COMPONENT_WEIGHT / (0.999 + MIN_COMPONENT_WEIGHT);
        assert!((far - expected).abs() < 0.01, "{far} vs {expected}");
    }

    #[test]
    fn mixture_from_draws_splits_by_nearest_centre() {
        let mut rng = Rng::seed_from(5);
        let mut draws = Vec::new();
        for i in 0..400 {
            let (m, s) = if i % 4 == 0 { (5.0, 0.5) } else { (-5.0, 1.0) };
            draws.push(vec![m + s * rng.normal(), s * rng.normal()]);
        }
        let parts = mixture_from_draws(&draws, &[vec![-4.0, 0.0], vec![4.0, 0.0], vec![0.0, 50.0]]);
        assert!(
            parts[2].is_none(),
            "the empty third centre has no component"
        );
        let parts: Vec<Part> = parts.into_iter().flatten().collect();
        assert_relative_eq!(parts[0].0, 0.75, epsilon = 1e-12);
        assert!((parts[0].1[0] + 5.0).abs() < 0.3 && (parts[1].1[0] - 5.0).abs() < 0.2);
        assert!((parts[0].2[(0, 0)] - 1.0).abs() < 0.3 && (parts[1].2[(0, 0)] - 0.25).abs() < 0.1);
        assert_eq!(mixture_from_draws(&[], &[vec![0.0]]), vec![None]);
    }

    #[test]
    fn bad_components_are_errors() {
        let c = DMatrix::identity(2, 2);
        assert_eq!(JumpProposal::new(&[]), Err(BayesError::NoDimensions));
        assert!(matches!(
            JumpProposal::new(&[
                (1.0, vec![0.0, 0.0], c.clone()),
                (1.0, vec![0.0], c.clone())
            ]),
            Err(BayesError::WrongLength { index: 1, .. })
        ));
        assert!(matches!(
            JumpProposal::new(&[(1.0, vec![0.0, 0.0], -c.clone())]),
            Err(BayesError::NotPositiveDefinite { .. })
        ));
        assert!(matches!(
            JumpProposal::new(&[(f64::NAN, vec![0.0, 0.0], c.clone())]),
            Err(BayesError::NotPositive { index: 0, .. })
        ));
        assert!(matches!(
            JumpProposal::new(&[(1.0, vec![f64::NAN, 0.0], c)]),
            Err(BayesError::NonFinite {
                index: 0,
                entry: 0,
                ..
            })
        ));
    }
}
