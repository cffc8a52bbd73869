//! Numerical checks shared by the wind models' tests (test builds only):
//! mass continuity (`div V = 0`, by central differences), cyclostrophic
//! balance (`dP/dr = rho Vtheta^2 / r`, study section 3.1) and an analytic
//! pressure gradient against the central difference of the pressure.
//!
//! Every check takes any [`WindField`] and the caller's tolerances; what a
//! model should meet (and where it may be skipped, e.g. at a kink of
//! Vtheta) is left to that model's tests.

use super::{central_gradient, to_cylindrical, WindField, PRESSURE_GRADIENT_STEP_M};
use crate::rng::Rng;
use crate::Vec3;

/// Step of the finite-difference divergence and cyclostrophic checks, m.
pub const FD_STEP_M: f64 = 1e-5;

/// Central-difference divergence of the velocity of `w` at `p` (at `t = 0`).
pub fn divergence(w: &dyn WindField, p: Vec3) -> f64 {
    let mut d = 0.0;
    for axis in 0..3 {
        let mut a = p;
        let mut b = p;
        a[axis] += FD_STEP_M;
        b[axis] -= FD_STEP_M;
        d += (w.velocity(a, 0.0)[axis] - w.velocity(b, 0.0)[axis]) / (2.0 * FD_STEP_M);
    }
    d
}

/// `dP/dr - rho Vtheta^2 / r` at radius `r`, height `z` along azimuth `phi`.
pub fn cyclostrophic_residual(w: &dyn WindField, rho: f64, r: f64, z: f64, phi: f64) -> f64 {
    let at = |rr: f64| Vec3::new(rr * phi.cos(), rr * phi.sin(), z);
    let dpdr = (w.pressure(at(r + FD_STEP_M), 0.0) - w.pressure(at(r - FD_STEP_M), 0.0))
        / (2.0 * FD_STEP_M);
    let vt = to_cylindrical(at(r), w.velocity(at(r), 0.0))[1];
    dpdr - rho * vt * vt / r
}

/// Random points for [`worst_divergence`]: `count` points with radius
/// `r_min_m + r_span_m u`, any azimuth, height `z_min_m + z_span_m u`.
#[derive(Debug, Clone, Copy)]
pub struct Sampling {
    /// Seed of the [`Rng`].
    pub seed: u64,
    /// Points drawn.
    pub count: usize,
    /// Smallest radius, m.
    pub r_min_m: f64,
    /// Radius range, m.
    pub r_span_m: f64,
    /// Lowest height, m.
    pub z_min_m: f64,
    /// Height range, m.
    pub z_span_m: f64,
}

/// Points drawn by [`Sampling::around_core`].
pub const CORE_SAMPLE_COUNT: usize = 300;
/// Smallest radius and height of [`Sampling::around_core`], m.
pub const CORE_SAMPLE_MIN_M: f64 = 0.01;
/// Radius range of [`Sampling::around_core`], m.
pub const CORE_SAMPLE_R_SPAN_M: f64 = 2.0;
/// Height range of [`Sampling::around_core`], m.
pub const CORE_SAMPLE_Z_SPAN_M: f64 = 1.5;

impl Sampling {
    /// The analytic models' divergence sample: [`CORE_SAMPLE_COUNT`] points
    /// out to 2 m from the axis and up to 1.5 m, from `seed`.
    pub fn around_core(seed: u64) -> Self {
        Sampling {
            seed,
            count: CORE_SAMPLE_COUNT,
            r_min_m: CORE_SAMPLE_MIN_M,
            r_span_m: CORE_SAMPLE_R_SPAN_M,
            z_min_m: CORE_SAMPLE_MIN_M,
            z_span_m: CORE_SAMPLE_Z_SPAN_M,
        }
    }
}

/// Largest `|div V|` (1/s) of `w` over the points of `s`, leaving out those
/// whose radius `skip_radius` rejects (e.g. next to a kink of the profile).
pub fn worst_divergence(w: &dyn WindField, s: &Sampling, skip_radius: &dyn Fn(f64) -> bool) -> f64 {
    let mut rng = Rng::seed_from(s.seed);
    let mut worst = 0.0f64;
    for _ in 0..s.count {
        let r = s.r_min_m + s.r_span_m * rng.uniform();
        let phi = std::f64::consts::TAU * rng.uniform();
        let z = s.z_min_m + s.z_span_m * rng.uniform();
        if skip_radius(r) {
            continue;
        }
        worst = worst.max(divergence(w, Vec3::new(r * phi.cos(), r * phi.sin(), z)).abs());
    }
    worst
}

/// Panics unless `|div V| < tol` (1/s) at every point of `s` not skipped.
pub fn assert_divergence_free(
    w: &dyn WindField,
    s: &Sampling,
    skip_radius: &dyn Fn(f64) -> bool,
    tol: f64,
) {
    let worst = worst_divergence(w, s, skip_radius);
    assert!(worst < tol, "worst divergence {worst} 1/s, tolerance {tol}");
}

/// Panics unless `|dP/dr - rho Vtheta^2 / r| < tol` (Pa/m) at every radius
/// and height given, along azimuth `phi`.
pub fn assert_cyclostrophic(
    w: &dyn WindField,
    rho: f64,
    radii_m: &[f64],
    heights_m: &[f64],
    phi: f64,
    tol: f64,
) {
    for &z in heights_m {
        for &r in radii_m {
            let res = cyclostrophic_residual(w, rho, r, z, phi);
            assert!(res.abs() < tol, "r {r} z {z}: residual {res} Pa/m");
        }
    }
}

/// Panics unless each component of [`WindField::pressure_gradient`] at the
/// points is within `rel_tol (1 + |analytic|)` of the central difference of
/// the pressure (step [`PRESSURE_GRADIENT_STEP_M`]).
pub fn assert_gradient_matches_difference(w: &dyn WindField, points: &[[f64; 3]], rel_tol: f64) {
    for &p in points {
        let p = Vec3::from(p);
        let a = w.pressure_gradient(p, 0.0);
        let n = central_gradient(|q| w.pressure(q, 0.0), p, PRESSURE_GRADIENT_STEP_M);
        for c in 0..3 {
            assert!(
                (a[c] - n[c]).abs() < rel_tol * (1.0 + a[c].abs()),
                "{p:?}: analytic {a:?} vs difference {n:?}"
            );
        }
    }
}
