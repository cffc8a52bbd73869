//! Newton's law for the debris objects, written in the inertial vortex frame
//! in Cartesian coordinates (docs/design.md §7):
//!
//! `m a = drag(U) + pressure force + buoyancy + gravity`, `U = V_wind - v`.
//!
//! The study's polar Eq. 3.7-3.9 put the wind's `Vtheta` in the centripetal
//! term and drop `r` and the Coriolis term from Eq. 3.8; its Cartesian
//! Eq. 3.39-3.40 add a centripetal term that an inertial Cartesian frame does
//! not have. Here the centripetal and Coriolis accelerations come out of the
//! object's own motion, which the tests check (`r'' - r theta'^2 = a_r`).
//!
//! [`sphere::SphereDynamics`] and [`cylinder::CylinderDynamics`] implement
//! [`crate::sim::Dynamics`]; the wind comes from [`crate::wind`], the coefficients
//! from [`crate::aero`], turbulence from [`crate::sim::turbulence`]. Building them
//! from a case and running them is [`fly`] ([`Flight`]). The generic
//! machinery (state, integrators, run loop, ensembles) is [`crate::sim`].

pub mod cylinder;
pub mod fly;
pub mod predictive;
pub mod pressure;
pub mod settings;
pub mod sphere;

pub use fly::{Flight, FlightModel};

use crate::aero::{AIR_DENSITY_KGPM3, AIR_KINEMATIC_VISCOSITY_M2PS, GRAVITY_MPS2};
use crate::sim::turbulence::TurbulentWind;
use crate::wind::WindField;
use crate::Vec3;

/// Properties of the air and of gravity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    /// Density, kg/m^3.
    pub rho_kgpm3: f64,
    /// Kinematic viscosity, m^2/s.
    pub nu_m2ps: f64,
    /// Gravity, m/s^2.
    pub g_mps2: f64,
}

impl Default for Air {
    fn default() -> Self {
        Air {
            rho_kgpm3: AIR_DENSITY_KGPM3,
            nu_m2ps: AIR_KINEMATIC_VISCOSITY_M2PS,
            g_mps2: GRAVITY_MPS2,
        }
    }
}

/// The flow an object flies through: the mean wind and, optionally, a
/// turbulent perturbation.
#[derive(Debug, Clone, Copy)]
pub struct Flow<'a> {
    /// Mean wind and pressure.
    pub wind: &'a dyn WindField,
    /// Turbulent perturbation, scaled by the local mean wind speed.
    pub turbulence: Option<&'a TurbulentWind>,
}

impl Flow<'_> {
    /// Wind velocity at `p` and time `t`, m/s.
    #[inline]
    pub fn velocity(&self, p: Vec3, t: f64) -> Vec3 {
        let v = self.wind.velocity(p, t);
        match self.turbulence {
            None => v,
            Some(turb) => {
                let c = self.wind.centre_m(t);
                let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
                let r = (dx * dx + dy * dy).sqrt();
                let u = turb.perturbation_mps(t, r / self.wind.core_radius_m(), v.norm());
                Vec3::new(v[0] + u[0], v[1] + u[1], v[2] + u[2])
            }
        }
    }
}

#[cfg(test)]
mod tests;
