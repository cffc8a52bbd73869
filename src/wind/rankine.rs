//! Rankine vortex: solid-body rotation inside the core, potential vortex
//! outside, with an optional inflow that keeps the field divergence-free.
//!
//! With `x = r/rc`:
//!
//! * `Vtheta = Vmax x` for `x <= 1`, `Vmax / x` beyond.
//! * Inflow parameter `alpha >= 0` (1/s):
//!   - inside the core `Vr = -alpha r / 2`, `Vz = alpha z` (axisymmetric
//!     strain: `(1/r) d(r Vr)/dr = -alpha`, `dVz/dz = +alpha`);
//!   - outside `Vr = -alpha rc^2 / (2 r)`, `Vz = 0` (a line sink:
//!     `r Vr` is constant, so the divergence is zero).
//!
//!   `Vr` is continuous at `rc`; `Vz` jumps there from `alpha z` to 0, a
//!   tangential discontinuity that carries no mass: the flow entering the
//!   core through its side at height `z` leaves upward through its top. It is
//!   a simple test fixture, not a model of a real corner flow (the updraft
//!   grows without bound with height).
//! * Pressure: cyclostrophic `dP/dr = rho Vtheta^2 / r`, `P -> 0` far away:
//!   `P = -rho Vmax^2 (1 - x^2/2)` inside, `-rho Vmax^2 / (2 x^2)` outside;
//!   constant with height (the inflow's own dynamic pressure is left out).
//!
//! Below the floor (`z < 0`) the field is that at `z = 0`.

use super::thesis::{nonnegative, validate_scales};
use super::{eval_axisymmetric, height_above_floor, ParamError, WindField, BELOW_FLOOR_NOTE};
use crate::Vec3;

/// Rankine vortex with optional divergence-free inflow (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct RankineVortex {
    rc: f64,
    vmax: f64,
    alpha: f64,
    rho: f64,
}

impl RankineVortex {
    /// Core radius `rc` (m), peak tangential speed `vmax` (m/s) at `rc`,
    /// inflow parameter `alpha` (1/s, >= 0; 0 for none) and air density (kg/m^3).
    pub fn new(
        core_radius_m: f64,
        v_theta_max_mps: f64,
        inflow_per_s: f64,
        air_density_kgpm3: f64,
    ) -> Result<Self, ParamError> {
        validate_scales(core_radius_m, v_theta_max_mps, air_density_kgpm3)?;
        nonnegative("rankine.inflow_per_s", inflow_per_s)?;
        Ok(RankineVortex {
            rc: core_radius_m,
            vmax: v_theta_max_mps,
            alpha: inflow_per_s,
            rho: air_density_kgpm3,
        })
    }

    /// `(Vr, Vtheta, Vz)` in m/s at radius `r` (m) and height `z` (m).
    pub fn cylindrical(&self, r: f64, z: f64) -> Vec3 {
        let r = r.abs();
        let z = height_above_floor(z);
        if r <= self.rc {
            Vec3::new(
                -0.5 * self.alpha * r,
                self.vmax * r / self.rc,
                self.alpha * z,
            )
        } else {
            Vec3::new(
                -0.5 * self.alpha * self.rc * self.rc / r,
                self.vmax * self.rc / r,
                0.0,
            )
        }
    }
}

impl WindField for RankineVortex {
    impl_steady_radial_flags!();
    fn velocity(&self, p: Vec3, _t: f64) -> Vec3 {
        eval_axisymmetric(p, |r, z| self.cylindrical(r, z))
    }

    fn pressure(&self, p: Vec3, _t: f64) -> f64 {
        let x2 = (p[0] * p[0] + p[1] * p[1]) / (self.rc * self.rc);
        let q = self.rho * self.vmax * self.vmax;
        if x2 <= 1.0 {
            -q * (1.0 - 0.5 * x2)
        } else {
            -q / (2.0 * x2)
        }
    }

    fn pressure_gradient(&self, p: Vec3, _t: f64) -> Vec3 {
        // grad P = (dP/dr / r) (x, y, 0); dP/dr / r = rho Vtheta^2 / r^2.
        let r2 = p[0] * p[0] + p[1] * p[1];
        let rc2 = self.rc * self.rc;
        let q = self.rho * self.vmax * self.vmax;
        let k = if r2 <= rc2 {
            q / rc2
        } else {
            q * rc2 / (r2 * r2)
        };
        if k.is_finite() {
            Vec3::new(k * p[0], k * p[1], 0.0)
        } else {
            Vec3::zeros()
        }
    }

    fn core_radius_m(&self) -> f64 {
        self.rc
    }

    fn describe(&self) -> Vec<String> {
        vec![
            format!("wind model: Rankine vortex, rc = {} m, Vtheta_max = {} m/s", self.rc, self.vmax),
            "Vtheta: solid body Vmax r/rc inside rc, potential Vmax rc/r outside".to_string(),
            format!(
                "Vr, Vz: inflow alpha = {} 1/s; inside rc Vr = -alpha r/2, Vz = alpha z; outside Vr = -alpha rc^2/(2r), Vz = 0 (divergence-free)",
                self.alpha
            ),
            format!(
                "pressure: cyclostrophic, rho = {} kg/m^3, P -> 0 far away, P(0) = {:.2} Pa; constant with height",
                self.rho,
                -self.rho * self.vmax * self.vmax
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

    fn vortex() -> RankineVortex {
        RankineVortex::new(0.4, 9.7, 3.0, 1.2).unwrap()
    }

    #[test]
    fn profile_and_continuity_of_vr() {
        let w = vortex();
        assert_relative_eq!(w.cylindrical(0.4, 0.3)[1], 9.7);
        assert_relative_eq!(w.cylindrical(0.8, 0.3)[1], 4.85);
        let a = w.cylindrical(0.4 - 1e-12, 0.5)[0];
        let b = w.cylindrical(0.4 + 1e-12, 0.5)[0];
        assert_relative_eq!(a, b, max_relative = 1e-9);
        assert_eq!(w.cylindrical(0.0, 0.5)[0], 0.0);
    }

    #[test]
    fn divergence_is_zero() {
        let s = Sampling::around_core(3);
        // The core edge is a kink: the stencil straddles it.
        assert_divergence_free(&vortex(), &s, &|r| (r - 0.4).abs() < 1e-3, 1e-6);
    }

    #[test]
    fn pressure_is_cyclostrophic() {
        let w = vortex();
        let radii = [0.05, 0.3, 0.5, 1.0, 3.0];
        assert_cyclostrophic(&w, 1.2, &radii, &[0.2], 1.1, 1e-5 * 1.2 * 9.7 * 9.7 / 0.4);
        assert_relative_eq!(w.pressure(Vec3::zeros(), 0.0), -1.2 * 9.7 * 9.7);
        assert_gradient_matches_difference(&w, &[[0.1, 0.2, 0.3], [0.5, -0.4, 0.0]], 1e-5);
    }

    #[test]
    fn bad_parameters_are_rejected() {
        assert!(RankineVortex::new(-0.4, 9.7, 0.0, 1.2).is_err());
        assert_eq!(
            RankineVortex::new(0.4, 9.7, -1.0, 1.2).unwrap_err().key,
            "rankine.inflow_per_s"
        );
    }
}
