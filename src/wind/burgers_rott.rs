//! Burgers-Rott vortex: the steady viscous vortex in axisymmetric strain.
//!
//! * `Vr = -a r`, `Vz = 2 a z` (divergence-free for any `a`), `a >= 0` in 1/s;
//! * `Vtheta = Gamma / (2 pi r) (1 - exp(-r^2 / delta^2))`, with
//!   `delta^2 = 2 nu_t / a` in the viscous solution.
//!
//! The vortex is given here by the core radius `rc` (radius of peak
//! Vtheta), the peak `Vmax` and `a`: the peak sits at
//! `rc = X delta` with `X = 1.120906...` the root of `exp(X^2) = 1 + 2 X^2`,
//! and `Vmax = Gamma / (2 pi delta) (1 - exp(-X^2)) / X`, so
//! `delta = rc / X`, `Gamma = 2 pi rc Vmax / (1 - exp(-X^2))`; the eddy
//! viscosity this implies, `nu_t = a delta^2 / 2`, is reported by
//! [`WindField::describe`].
//!
//! Pressure: cyclostrophic, `dP/dr = rho Vtheta^2 / r`, `P -> 0` far away, in
//! closed form with `s = r^2/delta^2` and `k = Gamma / (2 pi)`:
//! `P = -rho k^2 / (2 delta^2) [(1 - e^-s)^2 / s + 2 E1(s) - 2 E1(2 s)]`
//! (so `P(0) = -rho (k/delta)^2 ln 2`). It is constant with height: the
//! strain's own pressure `-rho a^2 (r^2 + 4 z^2) / 2`, which grows without
//! bound, is left out.
//!
//! Below the floor (`z < 0`) the field is that at `z = 0`.

use super::special::e1_minus_e1_double;
use super::thesis::{nonnegative, validate_scales};
use super::{eval_axisymmetric, height_above_floor, ParamError, WindField, BELOW_FLOOR_NOTE};
use crate::Vec3;

/// `rc / delta`: the root `X` of `exp(X^2) = 1 + 2 X^2`.
pub const CORE_OVER_DELTA: f64 = 1.120_906_422_778_534;

/// Burgers-Rott vortex parameterised by `rc`, `Vmax` and the strain `a`.
#[derive(Debug, Clone, PartialEq)]
pub struct BurgersRottVortex {
    rc: f64,
    vmax: f64,
    a: f64,
    rho: f64,
    delta: f64,
    /// `Gamma / (2 pi)`, m^2/s.
    kappa: f64,
}

impl BurgersRottVortex {
    /// Core radius `rc` (m), peak tangential speed `vmax` (m/s), strain
    /// (inflow) rate `a` (1/s, >= 0) and air density (kg/m^3).
    pub fn new(
        core_radius_m: f64,
        v_theta_max_mps: f64,
        inflow_per_s: f64,
        air_density_kgpm3: f64,
    ) -> Result<Self, ParamError> {
        validate_scales(core_radius_m, v_theta_max_mps, air_density_kgpm3)?;
        nonnegative("burgers_rott.inflow_per_s", inflow_per_s)?;
        let x2 = CORE_OVER_DELTA * CORE_OVER_DELTA;
        Ok(BurgersRottVortex {
            rc: core_radius_m,
            vmax: v_theta_max_mps,
            a: inflow_per_s,
            rho: air_density_kgpm3,
            delta: core_radius_m / CORE_OVER_DELTA,
            kappa: core_radius_m * v_theta_max_mps / -(-x2).exp_m1(),
        })
    }

    /// Circulation `Gamma`, m^2/s.
    pub fn circulation_m2ps(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.kappa
    }

    /// Gaussian radius `delta = rc / X`, m.
    pub fn delta_m(&self) -> f64 {
        self.delta
    }

    /// `Vtheta` at radius `r`.
    fn v_theta(&self, r: f64) -> f64 {
        if r == 0.0 {
            return 0.0;
        }
        let s = (r / self.delta).powi(2);
        self.kappa * -(-s).exp_m1() / r
    }

    /// `(Vr, Vtheta, Vz)` in m/s at radius `r` (m) and height `z` (m).
    pub fn cylindrical(&self, r: f64, z: f64) -> Vec3 {
        let r = r.abs();
        Vec3::new(
            -self.a * r,
            self.v_theta(r),
            2.0 * self.a * height_above_floor(z),
        )
    }
}

impl WindField for BurgersRottVortex {
    impl_steady_radial_flags!();
    fn velocity(&self, p: Vec3, _t: f64) -> Vec3 {
        eval_axisymmetric(p, |r, z| self.cylindrical(r, z))
    }

    fn pressure(&self, p: Vec3, _t: f64) -> f64 {
        let s = (p[0] * p[0] + p[1] * p[1]) / (self.delta * self.delta);
        let swirl = if s > 0.0 {
            let e = -(-s).exp_m1();
            e * e / s
        } else {
            0.0
        };
        let h = swirl + 2.0 * e1_minus_e1_double(s);
        let v = if h.is_finite() { h } else { 0.0 };
        -self.rho * self.kappa * self.kappa / (2.0 * self.delta * self.delta) * v
    }

    fn pressure_gradient(&self, p: Vec3, _t: f64) -> Vec3 {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        if r == 0.0 || !r.is_finite() {
            return Vec3::zeros();
        }
        let vt = self.v_theta(r);
        let k = self.rho * vt * vt / (r * r);
        Vec3::new(k * p[0], k * p[1], 0.0)
    }

    fn core_radius_m(&self) -> f64 {
        self.rc
    }

    fn describe(&self) -> Vec<String> {
        vec![
            format!("wind model: Burgers-Rott vortex, rc = {} m, Vtheta_max = {} m/s", self.rc, self.vmax),
            format!(
                "Vtheta = Gamma/(2 pi r) (1 - exp(-r^2/delta^2)), delta = rc/{CORE_OVER_DELTA:.6} = {:.5} m, Gamma = {:.5} m^2/s",
                self.delta,
                self.circulation_m2ps()
            ),
            format!(
                "Vr = -a r, Vz = 2 a z, a = {} 1/s (implied eddy viscosity a delta^2/2 = {:.3e} m^2/s)",
                self.a,
                0.5 * self.a * self.delta * self.delta
            ),
            format!(
                "pressure: cyclostrophic (swirl part only), rho = {} kg/m^3, P -> 0 far away, P(0) = {:.2} Pa; constant with height",
                self.rho,
                self.pressure(Vec3::zeros(), 0.0)
            ),
            BELOW_FLOOR_NOTE.to_string(),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::checks::*;
    use approx::assert_relative_eq;

    fn vortex() -> BurgersRottVortex {
        BurgersRottVortex::new(0.4, 9.7, 2.5, 1.2).unwrap()
    }

    #[test]
    fn peak_is_vmax_at_rc() {
        let x2 = CORE_OVER_DELTA * CORE_OVER_DELTA;
        assert_relative_eq!(x2.exp(), 1.0 + 2.0 * x2, max_relative = 1e-14);
        let w = vortex();
        assert_relative_eq!(w.cylindrical(0.4, 0.1)[1], 9.7, max_relative = 1e-13);
        assert!(w.cylindrical(0.399, 0.1)[1] < 9.7);
        assert!(w.cylindrical(0.401, 0.1)[1] < 9.7);
        assert_eq!(w.cylindrical(0.0, 0.1)[1], 0.0);
    }

    #[test]
    fn divergence_is_zero() {
        let s = Sampling::around_core(5);
        assert_divergence_free(&vortex(), &s, &|_| false, 1e-6);
    }

    #[test]
    fn pressure_is_cyclostrophic_and_matches_the_limits() {
        let w = vortex();
        let radii = [1e-3, 0.1, 0.4, 0.45, 0.9, 2.0, 5.0];
        assert_cyclostrophic(&w, 1.2, &radii, &[0.3], 0.2, 1e-5 * 1.2 * 9.7 * 9.7 / 0.4);
        let k_over_delta = w.kappa / w.delta;
        assert_relative_eq!(
            w.pressure(Vec3::zeros(), 0.0),
            -1.2 * k_over_delta * k_over_delta * std::f64::consts::LN_2,
            max_relative = 1e-12
        );
        // Far away: potential vortex, -rho k^2 / (2 r^2).
        let r = 20.0;
        assert_relative_eq!(
            w.pressure(Vec3::new(r, 0.0, 0.0), 0.0),
            -1.2 * w.kappa * w.kappa / (2.0 * r * r),
            max_relative = 1e-9
        );
        let points = [[0.1, 0.2, 0.3], [0.5, -0.4, 0.0], [1.5, 0.1, 0.0]];
        assert_gradient_matches_difference(&w, &points, 1e-5);
    }

    #[test]
    fn bad_parameters_are_rejected() {
        assert!(BurgersRottVortex::new(0.4, 0.0, 1.0, 1.2).is_err());
        assert_eq!(
            BurgersRottVortex::new(0.4, 9.7, f64::NAN, 1.2)
                .unwrap_err()
                .key,
            "burgers_rott.inflow_per_s"
        );
    }
}
