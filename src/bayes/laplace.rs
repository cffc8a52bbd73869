//! Laplace approximation at a posterior mode: the log evidence and the
//! Gaussian covariance.
//!
//! With `H` the Hessian of the negative log posterior at the mode `m`
//! (the caller's, by finite differences or from a Gauss-Newton `J^T W J`),
//! `ln Z ≈ ln p(m) + (d/2) ln(2 pi) - (1/2) ln det H` (MacKay 2003, Eq.
//! 27.10; Kass & Raftery 1995, Eq. 4), and the posterior covariance is
//! `H^-1`. Both come from nalgebra's Cholesky factorisation, `ln det H =
//! 2 sum ln L_ii`; a Hessian that is not symmetric (relative to
//! [`SYMMETRY_TOL`]) or not positive definite is an error, since the point
//! is then no strict mode. `ln p(m)` must be the *normalised* log posterior
//! density up to the evidence, i.e. log likelihood plus log prior with
//! every constant kept, for evidences of two models to be comparable; that
//! bookkeeping, and comparing basins by their evidence, are the caller's.

use super::BayesError;
use nalgebra::{Cholesky, DMatrix, Dyn};

/// Largest `|H_ij - H_ji|` relative to `max(|H_ij|, |H_ji|, 1e-300)` taken
/// as symmetric (finite-difference Hessians agree to a few digits; the
/// lower triangle is the one used).
pub const SYMMETRY_TOL: f64 = 1e-6;

/// Laplace log evidence `ln p(m) + (d/2) ln(2 pi) - (1/2) ln det H`.
pub fn laplace_log_evidence(
    log_post_at_mode: f64,
    neg_hessian: &DMatrix<f64>,
) -> Result<f64, BayesError> {
    if !log_post_at_mode.is_finite() {
        return Err(BayesError::NonFinite {
            what: "log posterior at the mode",
            index: 0,
            entry: 0,
            value: log_post_at_mode,
        });
    }
    let chol = factor_hessian(neg_hessian)?;
    let d = neg_hessian.nrows() as f64;
    let ln_det: f64 = 2.0
        * chol
            .l_dirty()
            .diagonal()
            .iter()
            .map(|v| v.ln())
            .sum::<f64>();
    Ok(log_post_at_mode + 0.5 * d * (2.0 * std::f64::consts::PI).ln() - 0.5 * ln_det)
}

/// The Laplace covariance `H^-1`.
pub fn laplace_covariance(neg_hessian: &DMatrix<f64>) -> Result<DMatrix<f64>, BayesError> {
    Ok(factor_hessian(neg_hessian)?.inverse())
}

/// Cholesky factor of a square, finite, symmetric, positive definite `H`.
fn factor_hessian(h: &DMatrix<f64>) -> Result<Cholesky<f64, Dyn>, BayesError> {
    let (rows, cols) = h.shape();
    if rows != cols {
        return Err(BayesError::NotSquare { rows, cols });
    }
    if rows == 0 {
        return Err(BayesError::NoDimensions);
    }
    for i in 0..rows {
        for j in 0..cols {
            let (value, mirror) = (h[(i, j)], h[(j, i)]);
            if !value.is_finite() {
                return Err(BayesError::NonFinite {
                    what: "Hessian row",
                    index: i,
                    entry: j,
                    value,
                });
            }
            let scale = value.abs().max(mirror.abs()).max(1e-300);
            if (value - mirror).abs() > SYMMETRY_TOL * scale {
                return Err(BayesError::NotSymmetric {
                    row: i,
                    col: j,
                    value,
                    mirror,
                });
            }
        }
    }
    h.clone()
        .cholesky()
        .ok_or_else(|| BayesError::NotPositiveDefinite {
            min_diagonal: h.diagonal().min(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// `ln ∫ exp(-x^T A x / 2) dx dy` by the trapezoid rule on a
    /// fine grid (exponentially accurate for a Gaussian), independent of
    /// any determinant.
    fn integrate_gaussian_2d(a: &DMatrix<f64>) -> f64 {
        let (h, half) = (0.02, 12.0);
        let n = (2.0 * half / h) as i64;
        let mut sum = 0.0;
        for i in 0..=n {
            for j in 0..=n {
                let x = -half + i as f64 * h;
                let y = -half + j as f64 * h;
                let q = a[(0, 0)] * x * x + 2.0 * a[(0, 1)] * x * y + a[(1, 1)] * y * y;
                sum += (-0.5 * q).exp();
            }
        }
        (sum * h * h).ln()
    }

    #[test]
    fn evidence_of_a_gaussian_is_exact() {
        let a = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0]);
        let ln_peak = -3.7; // ln p at the mode, any constant
        let got = laplace_log_evidence(ln_peak, &a).unwrap();
        let closed = ln_peak + (2.0 * std::f64::consts::PI).ln() - 0.5 * 1.75f64.ln();
        assert_relative_eq!(got, closed, epsilon = 1e-12);
        let quadrature = ln_peak + integrate_gaussian_2d(&a);
        assert_relative_eq!(got, quadrature, epsilon = 1e-10);
        // 1D: N(0, s^2) normalised has peak -ln(s sqrt(2 pi)), evidence 1.
        let s = 0.3;
        let peak = -(s * (2.0 * std::f64::consts::PI).sqrt()).ln();
        let h = DMatrix::from_element(1, 1, 1.0 / (s * s));
        assert_relative_eq!(
            laplace_log_evidence(peak, &h).unwrap(),
            0.0,
            epsilon = 1e-12
        );
    }

    #[test]
    fn covariance_is_the_inverse_hessian() {
        let a = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0]);
        let c = laplace_covariance(&a).unwrap();
        let want = DMatrix::from_row_slice(2, 2, &[1.0, -0.5, -0.5, 2.0]) / 1.75;
        assert_relative_eq!(c, want, epsilon = 1e-12);
    }

    #[test]
    fn bad_hessians_are_errors() {
        let saddle = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -2.0]);
        assert_eq!(
            laplace_log_evidence(0.0, &saddle),
            Err(BayesError::NotPositiveDefinite { min_diagonal: -2.0 })
        );
        let skew = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.2, 1.0]);
        assert!(matches!(
            laplace_covariance(&skew),
            Err(BayesError::NotSymmetric { row: 0, col: 1, .. })
        ));
        let wide = DMatrix::zeros(2, 3);
        assert_eq!(
            laplace_covariance(&wide),
            Err(BayesError::NotSquare { rows: 2, cols: 3 })
        );
        let nan = DMatrix::from_row_slice(1, 1, &[f64::NAN]);
        assert!(matches!(
            laplace_covariance(&nan),
            Err(BayesError::NonFinite { .. })
        ));
        let eye = DMatrix::identity(1, 1);
        assert!(matches!(
            laplace_log_evidence(f64::NEG_INFINITY, &eye),
            Err(BayesError::NonFinite { .. })
        ));
    }
}
