//! The net force of a static pressure field on a sphere, `F = -∮ P n dA`,
//! by surface quadrature (study Eq. 3.14, 3.17-3.21).
//!
//! The study integrated only the radial part, with the distance of each
//! surface patch measured along the radial line (its Eq. 3.19). Here the
//! pressure is sampled at the true 3D position of each quadrature point, so
//! any field `P(x, y, z)` works (the study's `P(r)`, a cyclostrophic profile,
//! or one varying with height) and all three components come out. By the
//! divergence theorem `F = -∫ ∇P dV`; for a field whose gradient is linear
//! (pressure at most quadratic) that is exactly `-Volume ∇P(centre)`.

use super::error::AeroError;
use crate::Vec3;
use std::f64::consts::PI;

/// Default polar (Gauss-Legendre in `cos` of the polar angle) points.
pub const DEFAULT_N_THETA: usize = 6;

/// Default azimuth points (uniform).
pub const DEFAULT_N_PHI: usize = 8;

/// Fewest polar points (with [`MIN_N_PHI`], exact for linear pressure).
pub const MIN_N_THETA: usize = 2;

/// Fewest azimuth points (3 integrate `cos² phi` exactly).
pub const MIN_N_PHI: usize = 3;

/// Most points allowed on either axis.
pub const MAX_QUAD_POINTS_PER_AXIS: usize = 512;

/// Newton iterations allowed per Gauss-Legendre node (converges in ~5).
const GL_MAX_ITER: usize = 100;

/// Newton step below which a Gauss-Legendre node is converged.
const GL_TOL: f64 = 1e-15;

/// A product quadrature on the unit sphere: Gauss-Legendre in `z = cos(polar
/// angle)` times a uniform rule in azimuth, with unit normals and weights
/// (`weight * normal`) precomputed.
///
/// With `n_theta` polar and `n_phi` azimuth points it integrates exactly
/// every polynomial in `(x, y, z)` of total degree at most
/// `min(2 n_theta - 1, n_phi - 1)` (terms of odd degree in `(x, y)` vanish in
/// azimuth; the others are polynomials in `z`). The force integrand is the
/// pressure times a normal component, so pressure fields of total degree up to
/// `min(2 n_theta - 2, n_phi - 2)` give the exact force: linear fields from
/// the smallest rule (2 x 3) on, degree 6 with the default 6 x 8 = 48
/// points, which leaves rounding-level error for the study's cubic `P(r)`
/// over a debris-sized sphere.
#[derive(Debug, Clone, PartialEq)]
pub struct SphereQuadrature {
    normals: Vec<Vec3>,
    weighted_normals: Vec<Vec3>,
    n_theta: usize,
    n_phi: usize,
}

impl Default for SphereQuadrature {
    fn default() -> Self {
        Self::build(DEFAULT_N_THETA, DEFAULT_N_PHI)
    }
}

impl SphereQuadrature {
    /// A rule with `n_theta` Gauss-Legendre polar points and `n_phi` azimuth
    /// points; errors outside [`MIN_N_THETA`]/[`MIN_N_PHI`] ..=
    /// [`MAX_QUAD_POINTS_PER_AXIS`].
    pub fn new(n_theta: usize, n_phi: usize) -> Result<Self, AeroError> {
        let ok = (MIN_N_THETA..=MAX_QUAD_POINTS_PER_AXIS).contains(&n_theta)
            && (MIN_N_PHI..=MAX_QUAD_POINTS_PER_AXIS).contains(&n_phi);
        if !ok {
            return Err(AeroError::Quadrature {
                n_theta,
                n_phi,
                min_theta: MIN_N_THETA,
                min_phi: MIN_N_PHI,
                max: MAX_QUAD_POINTS_PER_AXIS,
            });
        }
        Ok(Self::build(n_theta, n_phi))
    }

    fn build(n_theta: usize, n_phi: usize) -> Self {
        let mut normals = Vec::with_capacity(n_theta * n_phi);
        let mut weighted_normals = Vec::with_capacity(n_theta * n_phi);
        let dphi = 2.0 * PI / n_phi as f64;
        for (z, wz) in gauss_legendre(n_theta) {
            let s = (1.0 - z * z).max(0.0).sqrt();
            for j in 0..n_phi {
                let (sp, cp) = ((j as f64 + 0.5) * dphi).sin_cos();
                let n = Vec3::new(s * cp, s * sp, z);
                let w = wz * dphi;
                normals.push(n);
                weighted_normals.push(n * w);
            }
        }
        SphereQuadrature {
            normals,
            weighted_normals,
            n_theta,
            n_phi,
        }
    }

    /// Number of pressure evaluations per call.
    pub fn len(&self) -> usize {
        self.normals.len()
    }

    /// Always false (a rule has at least `MIN_N_THETA * MIN_N_PHI` points).
    pub fn is_empty(&self) -> bool {
        self.normals.is_empty()
    }

    /// `(n_theta, n_phi)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.n_theta, self.n_phi)
    }

    /// `∮ f(n) dA` over the unit sphere for a vector integrand `f(n) * n`
    /// with scalar `f`: the building block of the pressure force, exposed
    /// for tests and other surface integrals.
    pub fn integrate_times_normal(&self, f: &dyn Fn(Vec3) -> f64) -> Vec3 {
        let mut acc = Vec3::zeros();
        for (n, wn) in self.normals.iter().zip(&self.weighted_normals) {
            acc += wn * f(*n);
        }
        acc
    }
}

/// Net pressure force on a sphere of radius `radius_m` centred at `centre`,
/// N: `-∮ P n dA`, with `pressure(point)` in Pa at world points. Calls
/// `pressure` [`SphereQuadrature::len`] times. A constant pressure gives zero
/// (to rounding); a linear one gives exactly `-Volume ∇P`.
pub fn sphere_pressure_force(
    centre: Vec3,
    radius_m: f64,
    pressure: &dyn Fn(Vec3) -> f64,
    quad: &SphereQuadrature,
) -> Vec3 {
    let mut acc = Vec3::zeros();
    for (n, wn) in quad.normals.iter().zip(&quad.weighted_normals) {
        acc += wn * pressure(centre + n * radius_m);
    }
    acc * (-radius_m * radius_m)
}

/// Gauss-Legendre nodes and weights on [-1, 1] (`n >= 1`), by Newton's
/// method on the Legendre recurrence.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    let nf = n as f64;
    for i in 0..n {
        // Tricomi's initial guess.
        let mut x = (PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..GL_MAX_ITER {
            let (p, d) = legendre_and_derivative(n, x);
            dp = d;
            let dx = p / d;
            x -= dx;
            if dx.abs() < GL_TOL {
                let (_, d) = legendre_and_derivative(n, x);
                dp = d;
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// `(P_n(x), P_n'(x))`.
fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let nf = n as f64;
    (p1, nf * (x * p1 - p0) / (x * x - 1.0))
}
