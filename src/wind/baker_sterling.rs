//! The Baker & Sterling (2017) tornado vortex, in the form with shape
//! exponents `alpha = beta = 1`, `gamma = 2`.
//!
//! With `rb = r / rm`, `zb = z / zm`, `delta = zm / rm`, `L = ln(1 + zb^2)`:
//!
//! * `U = -4 rb zb / ((1 + rb^2)(1 + zb^2)) Um` (radial; peak inflow `-Um`
//!   at `rb = zb = 1`);
//! * `V = K rb L / (1 + rb^2) Um` with `K = 2 S / ln 2` (tangential; so
//!   `V = S Um` at `rb = zb = 1`, and at every height V peaks at `r = rm`);
//! * `W = 4 delta L / (1 + rb^2)^2 Um` (vertical).
//!
//! `U` and `W` satisfy continuity exactly: `(1/r) d(r U)/dr` and `dW/dz` are
//! both `8 zb / ((1 + rb^2)^2 (1 + zb^2))` times `Um / rm` with opposite signs
//! (a test checks the divergence numerically). Note that `W` carries `L`, not
//! `zb^2 / (1 + zb^2)`: only the logarithm is divergence-free with this `U`.
//!
//! Parameters: `rm` is the vortex file's `core_radius_m`, the tangential
//! speed at `(rm, zm)` is its `v_theta_max_mps`, and `[baker_sterling]` gives
//! `zm` (`height_m`) and the model's swirl ratio `S` (`swirl`, the ratio of
//! tangential to radial speed at `(rm, zm)`; not the simulator's swirl ratio).
//! Then `Um = Vmax / S`. `V` keeps growing slowly (like `ln z`) above `zm`:
//! the model describes the lower part of a tornado.
//!
//! Pressure: cyclostrophic in `r` at each height, `dP/dr = rho V^2 / r`,
//! `P -> 0` far away: `P = -rho (K Um)^2 L^2 / (2 (1 + rb^2))`. Baker &
//! Sterling also derive terms from the radial and vertical motion, which
//! are left out here.
//!
//! **Provenance.** These formulas were taken from two independent public
//! implementations of the model (which agree with each other, including
//! `K`) and checked here for continuity; the paper itself (C. J. Baker and
//! M. Sterling, "Modelling wind fields and debris flight in tornadoes",
//! J. Wind Eng. Ind. Aerodyn. 168 (2017) 312-321) was not available to this
//! module's author. Check the forms and `K` against the paper before
//! relying on this model quantitatively.
//!
//! Below the floor (`z < 0`) the field is that at `z = 0`, where it vanishes.

use super::thesis::positive;
use super::{eval_axisymmetric, height_above_floor, ParamError, WindField, BELOW_FLOOR_NOTE};
use crate::Vec3;

/// Baker & Sterling (2017) vortex (`alpha = beta = 1`, `gamma = 2`).
#[derive(Debug, Clone, PartialEq)]
pub struct BakerSterlingVortex {
    rm: f64,
    zm: f64,
    vmax: f64,
    swirl: f64,
    rho: f64,
    /// Peak radial inflow `Um = Vmax / S`, m/s.
    um: f64,
    /// `K Um = 2 Vmax / ln 2`, m/s.
    k_um: f64,
}

impl BakerSterlingVortex {
    /// Radius `rm` (m) and height `zm` (m) of peak inflow, tangential speed
    /// `vmax` (m/s) at `(rm, zm)`, the model's swirl ratio `S` and air density.
    pub fn new(
        core_radius_m: f64,
        v_theta_max_mps: f64,
        height_m: f64,
        swirl: f64,
        air_density_kgpm3: f64,
    ) -> Result<Self, ParamError> {
        positive("core_radius_m", core_radius_m)?;
        positive("v_theta_max_mps", v_theta_max_mps)?;
        positive("baker_sterling.height_m", height_m)?;
        positive("baker_sterling.swirl", swirl)?;
        positive("air_density_kgpm3", air_density_kgpm3)?;
        Ok(BakerSterlingVortex {
            rm: core_radius_m,
            zm: height_m,
            vmax: v_theta_max_mps,
            swirl,
            rho: air_density_kgpm3,
            um: v_theta_max_mps / swirl,
            k_um: 2.0 * v_theta_max_mps / std::f64::consts::LN_2,
        })
    }

    /// Peak radial inflow speed `Um`, m/s.
    pub fn peak_inflow_mps(&self) -> f64 {
        self.um
    }

    /// `(Vr, Vtheta, Vz)` in m/s at radius `r` (m) and height `z` (m).
    pub fn cylindrical(&self, r: f64, z: f64) -> Vec3 {
        let rb = r.abs() / self.rm;
        let zb = height_above_floor(z) / self.zm;
        let (r1, z1) = (1.0 + rb * rb, 1.0 + zb * zb);
        let l = (zb * zb).ln_1p();
        let delta = self.zm / self.rm;
        Vec3::new(
            -4.0 * rb * zb / (r1 * z1) * self.um,
            self.k_um * rb * l / r1,
            4.0 * delta * l / (r1 * r1) * self.um,
        )
    }
}

impl WindField for BakerSterlingVortex {
    fn velocity(&self, p: Vec3, _t: f64) -> Vec3 {
        eval_axisymmetric(p, |r, z| self.cylindrical(r, z))
    }

    fn pressure(&self, p: Vec3, _t: f64) -> f64 {
        let rb2 = (p[0] * p[0] + p[1] * p[1]) / (self.rm * self.rm);
        let zb = height_above_floor(p[2]) / self.zm;
        let l = (zb * zb).ln_1p();
        -self.rho * self.k_um * self.k_um * l * l / (2.0 * (1.0 + rb2))
    }

    fn pressure_gradient(&self, p: Vec3, _t: f64) -> Vec3 {
        let rb2 = (p[0] * p[0] + p[1] * p[1]) / (self.rm * self.rm);
        let zb = height_above_floor(p[2]) / self.zm;
        let l = (zb * zb).ln_1p();
        let r1 = 1.0 + rb2;
        let q = self.rho * self.k_um * self.k_um;
        // dP/dr / r = rho V^2 / r^2 = q l^2 / (rm^2 (1 + rb^2)^2).
        let k = q * l * l / (self.rm * self.rm * r1 * r1);
        let dpdz = -q / (2.0 * r1) * 2.0 * l * (2.0 * zb / (1.0 + zb * zb)) / self.zm;
        let g = [k * p[0], k * p[1], dpdz];
        if g.iter().all(|c| c.is_finite()) {
            g.into()
        } else {
            Vec3::zeros()
        }
    }

    fn core_radius_m(&self) -> f64 {
        self.rm
    }

    fn describe(&self) -> Vec<String> {
        vec![
            format!(
                "wind model: Baker & Sterling (2017) vortex (alpha = beta = 1, gamma = 2), rm = {} m, zm = {} m, S = {}",
                self.rm, self.zm, self.swirl
            ),
            format!(
                "U = -4 rb zb/((1+rb^2)(1+zb^2)) Um, V = K rb ln(1+zb^2)/(1+rb^2) Um, W = 4 (zm/rm) ln(1+zb^2)/(1+rb^2)^2 Um; \
                 Um = {:.4} m/s, K = 2 S/ln 2, V(rm, zm) = {} m/s",
                self.um, self.vmax
            ),
            format!(
                "pressure: cyclostrophic in r at each height, rho = {} kg/m^3, P -> 0 far away (radial/vertical-motion terms left out)",
                self.rho
            ),
            "formulas from public implementations, continuity verified; check against the paper".to_string(),
            BELOW_FLOOR_NOTE.to_string(),
        ]
    }
    fn is_axisymmetric_steady(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::checks::*;
    use approx::assert_relative_eq;

    fn vortex() -> BakerSterlingVortex {
        BakerSterlingVortex::new(0.4, 9.7, 0.15, 1.5, 1.2).unwrap()
    }

    #[test]
    fn reference_point_values() {
        let w = vortex();
        let c = w.cylindrical(0.4, 0.15);
        assert_relative_eq!(c[0], -9.7 / 1.5, max_relative = 1e-14);
        assert_relative_eq!(c[1], 9.7, max_relative = 1e-14);
        // V peaks at rm at every height.
        for z in [0.05, 0.15, 0.6] {
            let v = w.cylindrical(0.4, z)[1];
            assert!(w.cylindrical(0.39, z)[1] < v && w.cylindrical(0.41, z)[1] < v);
        }
        assert_eq!(w.cylindrical(0.3, 0.0), Vec3::new(0.0, 0.0, 0.0));
    }

    #[test]
    fn divergence_is_zero() {
        let s = Sampling::around_core(11);
        assert_divergence_free(&vortex(), &s, &|_| false, 1e-5);
    }

    #[test]
    fn pressure_is_cyclostrophic_and_gradient_analytic() {
        let w = vortex();
        let (radii, heights) = ([0.05, 0.4, 1.0, 3.0], [0.05, 0.15, 0.8]);
        assert_cyclostrophic(&w, 1.2, &radii, &heights, 0.4, 1e-4);
        let points = [[0.1, 0.2, 0.3], [0.5, -0.4, 0.05], [1.5, 0.1, 1.0]];
        assert_gradient_matches_difference(&w, &points, 1e-5);
    }

    #[test]
    fn bad_parameters_are_rejected() {
        assert_eq!(
            BakerSterlingVortex::new(0.4, 9.7, 0.0, 1.0, 1.2)
                .unwrap_err()
                .key,
            "baker_sterling.height_m"
        );
        assert_eq!(
            BakerSterlingVortex::new(0.4, 9.7, 0.1, -1.0, 1.2)
                .unwrap_err()
                .key,
            "baker_sterling.swirl"
        );
    }
}
