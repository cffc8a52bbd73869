//! Start ensembles for the stretch-move sampler: walkers drawn from Gaussian
//! balls around given modes, and the checks every start ensemble must pass.
//!
//! [`start_ball`] draws `count` walkers from `N(mean, covariance)` for each
//! centre, `x = mean + L z` with `L` the Cholesky factor of the covariance
//! (nalgebra) and `z` standard normal from [`crate::rng::Rng`]; when the
//! covariance is not positive definite (a Laplace covariance of a nearly flat
//! direction, say) only its diagonal is used. A draw the caller's `accept`
//! test refuses (outside the prior box) is redrawn, at most
//! [`MAX_BALL_TRIES`] times per walker. Walkers are dealt alternately into
//! the two halves of the ensemble, so with an even count per centre each
//! half of the red-blue split holds the same share of every mode (a half
//! whose partners all sit in another mode proposes mostly into the valley
//! between them).
//!
//! [`check_start_ensemble`] is what [`crate::bayes::run_stretch`] runs first:
//! an even number of walkers, at least twice the dimension, finite
//! coordinates, and walkers that span the space. The stretch move keeps every
//! walker in the affine hull of the start ensemble (Goodman & Weare 2010), so
//! a degenerate start never samples the full posterior; the test is emcee's
//! (Foreman-Mackey et al. 2013, v3 `walkers_independent`): centre the
//! walkers, scale each column to unit length, and require a condition number
//! of at most [`START_CONDITION_MAX`]. Choosing the centres and covariances
//! (basin minima, Laplace covariances) is the caller's.

use super::BayesError;
use crate::rng::Rng;
use nalgebra::{DMatrix, DVector};

/// Draws tried for one walker before [`start_ball`] gives up on a centre
/// whose ball lies (nearly) outside the caller's support.
pub const MAX_BALL_TRIES: usize = 1000;

/// Largest condition number of the centred, column-normalised start matrix
/// (emcee's limit): above it the walkers are taken as linearly dependent.
pub const START_CONDITION_MAX: f64 = 1e8;

/// Iteration cap of the singular value decomposition in the degeneracy test.
const SVD_MAX_ITERATIONS: usize = 10_000;

/// One Gaussian ball of start walkers.
#[derive(Debug, Clone, PartialEq)]
pub struct BallCentre {
    /// Centre of the ball (a mode).
    pub mean: Vec<f64>,
    /// Covariance of the ball (e.g. a Laplace covariance, perhaps scaled).
    pub covariance: DMatrix<f64>,
    /// Walkers to draw around it.
    pub count: usize,
}

/// Walkers drawn around every centre (see the module doc), dealt
/// alternately into the two halves of the returned ensemble. `accept` is the
/// caller's support test; a refused draw is redrawn up to
/// [`MAX_BALL_TRIES`] times. Deterministic in `seed`.
pub fn start_ball(
    centres: &[BallCentre],
    seed: u64,
    accept: &dyn Fn(&[f64]) -> bool,
) -> Result<Vec<Vec<f64>>, BayesError> {
    let dim = centres.first().map_or(0, |c| c.mean.len());
    if dim == 0 {
        return Err(BayesError::NoDimensions);
    }
    let mut rng = Rng::seed_from(seed);
    let mut drawn = Vec::new();
    for (ci, centre) in centres.iter().enumerate() {
        let factor = factor_covariance(ci, centre, dim)?;
        for _ in 0..centre.count {
            drawn.push(draw_accepted(ci, centre, &factor, &mut rng, accept)?);
        }
    }
    Ok(deal_into_halves(drawn))
}

/// The matrix `L` with `L L^T` the centre's covariance, or the square root
/// of its diagonal when the Cholesky factorisation fails.
fn factor_covariance(
    ci: usize,
    centre: &BallCentre,
    dim: usize,
) -> Result<DMatrix<f64>, BayesError> {
    if centre.mean.len() != dim {
        return Err(BayesError::WrongLength {
            what: "centre",
            index: ci,
            len: centre.mean.len(),
            expected: dim,
        });
    }
    if let Some((entry, &value)) = centre.mean.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(BayesError::NonFinite {
            what: "centre",
            index: ci,
            entry,
            value,
        });
    }
    let cov = &centre.covariance;
    if cov.nrows() != dim || cov.ncols() != dim {
        return Err(BayesError::WrongLength {
            what: "covariance of centre",
            index: ci,
            len: cov.nrows().max(cov.ncols()),
            expected: dim,
        });
    }
    if let Some((entry, &value)) = cov.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(BayesError::NonFinite {
            what: "covariance of centre",
            index: ci,
            entry,
            value,
        });
    }
    if let Some(chol) = cov.clone().cholesky() {
        return Ok(chol.l());
    }
    let mut diag = DMatrix::zeros(dim, dim);
    for k in 0..dim {
        let var = cov[(k, k)];
        if var.is_nan() || var <= 0.0 {
            return Err(BayesError::BadVariance {
                centre: ci,
                entry: k,
                value: var,
            });
        }
        diag[(k, k)] = var.sqrt();
    }
    Ok(diag)
}

/// One draw around `centre` that `accept` takes.
fn draw_accepted(
    ci: usize,
    centre: &BallCentre,
    factor: &DMatrix<f64>,
    rng: &mut Rng,
    accept: &dyn Fn(&[f64]) -> bool,
) -> Result<Vec<f64>, BayesError> {
    let dim = centre.mean.len();
    for _ in 0..MAX_BALL_TRIES {
        let z = DVector::from_fn(dim, |_, _| rng.normal());
        let offset = factor * z;
        let x: Vec<f64> = centre
            .mean
            .iter()
            .zip(offset.iter())
            .map(|(m, o)| m + o)
            .collect();
        if x.iter().all(|v| v.is_finite()) && accept(&x) {
            return Ok(x);
        }
    }
    Err(BayesError::BallRejected {
        centre: ci,
        tries: MAX_BALL_TRIES,
    })
}

/// Element `2m` to position `m`, element `2m + 1` to position `h + m`
/// (`h` = half the length rounded up), so consecutive draws land in
/// different halves.
fn deal_into_halves(drawn: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let (mut first, mut second) = (Vec::new(), Vec::new());
    for (i, x) in drawn.into_iter().enumerate() {
        if i % 2 == 0 {
            first.push(x);
        } else {
            second.push(x);
        }
    }
    first.extend(second);
    first
}

/// The dimension of a valid start ensemble of `walkers` walkers, or why it
/// is not one (see the module doc).
pub fn check_start_ensemble(start: &[Vec<f64>], walkers: usize) -> Result<usize, BayesError> {
    let dim = start.first().map_or(0, Vec::len);
    if dim == 0 {
        return Err(BayesError::NoDimensions);
    }
    if start.len() != walkers {
        return Err(BayesError::WrongLength {
            what: "start ensemble",
            index: 0,
            len: start.len(),
            expected: walkers,
        });
    }
    if !walkers.is_multiple_of(2) || walkers < 2 * dim {
        return Err(BayesError::BadWalkerCount { walkers, dim });
    }
    for (w, x) in start.iter().enumerate() {
        if x.len() != dim {
            return Err(BayesError::WrongLength {
                what: "walker",
                index: w,
                len: x.len(),
                expected: dim,
            });
        }
        if let Some((entry, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(BayesError::NonFinite {
                what: "walker",
                index: w,
                entry,
                value,
            });
        }
    }
    let condition = compute_start_condition(start, dim);
    if condition.is_nan() || condition > START_CONDITION_MAX {
        return Err(BayesError::DegenerateEnsemble {
            condition,
            limit: START_CONDITION_MAX,
        });
    }
    Ok(dim)
}

/// Condition number of the centred walker matrix with unit-length columns
/// (infinite when a column is constant or the SVD fails).
fn compute_start_condition(start: &[Vec<f64>], dim: usize) -> f64 {
    let n = start.len();
    let mut m = DMatrix::from_fn(n, dim, |w, k| start[w][k]);
    for k in 0..dim {
        let mean = m.column(k).mean();
        m.column_mut(k).add_scalar_mut(-mean);
        let norm = m.column(k).norm();
        if norm == 0.0 || !norm.is_finite() {
            return f64::INFINITY;
        }
        m.column_mut(k).unscale_mut(norm);
    }
    match m.try_svd(false, false, f64::EPSILON, SVD_MAX_ITERATIONS) {
        Some(svd) => svd.singular_values.max() / svd.singular_values.min(),
        None => f64::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn centre(mean: Vec<f64>, cov: DMatrix<f64>, count: usize) -> BallCentre {
        BallCentre {
            mean,
            covariance: cov,
            count,
        }
    }

    #[test]
    fn ball_moments_follow_the_covariance() {
        let cov = DMatrix::from_row_slice(2, 2, &[4.0, 1.2, 1.2, 1.0]);
        let c = centre(vec![1.0, -1.0], cov, 20_000);
        let draws = start_ball(&[c], 3, &|_| true).unwrap();
        assert_eq!(draws.len(), 20_000);
        let n = draws.len() as f64;
        let mx = draws.iter().map(|x| x[0]).sum::<f64>() / n;
        let my = draws.iter().map(|x| x[1]).sum::<f64>() / n;
        let cxy = draws.iter().map(|x| (x[0] - mx) * (x[1] - my)).sum::<f64>() / n;
        let vx = draws.iter().map(|x| (x[0] - mx).powi(2)).sum::<f64>() / n;
        // Standard errors: 2/sqrt(n) = 0.014 for the mean, ~4*sqrt(2/n) = 0.04 for vx.
        assert!((mx - 1.0).abs() < 0.06, "{mx}");
        assert!((my + 1.0).abs() < 0.03, "{my}");
        assert!((vx - 4.0).abs() < 0.16, "{vx}");
        assert!((cxy - 1.2).abs() < 0.1, "{cxy}");
    }

    #[test]
    fn rejected_draws_are_redrawn_and_halves_are_dealt() {
        let cov = DMatrix::identity(2, 2);
        let centres = [
            centre(vec![-5.0, 0.0], cov.clone(), 4),
            centre(vec![5.0, 0.0], cov, 4),
        ];
        let inside = |x: &[f64]| x[1] > 0.0;
        let a = start_ball(&centres, 11, &inside).unwrap();
        assert!(a.iter().all(|x| x[1] > 0.0));
        // Each half holds two walkers of each centre.
        for half in a.chunks(4) {
            assert_eq!(half.iter().filter(|x| x[0] < 0.0).count(), 2);
        }
        assert_eq!(a, start_ball(&centres, 11, &inside).unwrap());
        assert_ne!(a, start_ball(&centres, 12, &inside).unwrap());
    }

    #[test]
    fn singular_covariance_falls_back_to_its_diagonal() {
        let cov = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let draws = start_ball(&[centre(vec![0.0, 0.0], cov, 8)], 1, &|_| true).unwrap();
        assert_eq!(draws.len(), 8);
        let bad = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let err = start_ball(&[centre(vec![0.0, 0.0], bad, 8)], 1, &|_| true).unwrap_err();
        assert_eq!(
            err,
            BayesError::BadVariance {
                centre: 0,
                entry: 1,
                value: -1.0
            }
        );
    }

    #[test]
    fn impossible_support_is_an_error() {
        let c = centre(vec![0.0], DMatrix::identity(1, 1), 2);
        let err = start_ball(&[c], 1, &|x| x[0] > 100.0).unwrap_err();
        assert_eq!(
            err,
            BayesError::BallRejected {
                centre: 0,
                tries: MAX_BALL_TRIES
            }
        );
    }

    #[test]
    fn start_checks_name_the_fault() {
        let good: Vec<Vec<f64>> = (0..4).map(|i| vec![i as f64, (i * i) as f64]).collect();
        assert_eq!(check_start_ensemble(&good, 4), Ok(2));
        assert!(matches!(
            check_start_ensemble(&good[..3], 3),
            Err(BayesError::BadWalkerCount { walkers: 3, dim: 2 })
        ));
        let mut nan = good.clone();
        nan[2][1] = f64::NAN;
        assert!(matches!(
            check_start_ensemble(&nan, 4),
            Err(BayesError::NonFinite {
                index: 2,
                entry: 1,
                ..
            })
        ));
        // All walkers on the line y = 2x: the stretch move could never leave it.
        let line: Vec<Vec<f64>> = (0..4).map(|i| vec![i as f64, 2.0 * i as f64]).collect();
        assert!(matches!(
            check_start_ensemble(&line, 4),
            Err(BayesError::DegenerateEnsemble { .. })
        ));
        let cond = compute_start_condition(&good, 2);
        assert!(cond > 1.0 && cond < 100.0, "{cond}");
    }
}
