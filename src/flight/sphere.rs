//! A non-spinning sphere (study section 3.2.2): drag with Cd(Re)
//! (Eq. 3.10, 2.14), the pressure force (Eq. 3.17-3.21, in 3D), buoyancy
//! (Eq. 3.15) and gravity, in the inertial vortex frame.

use super::pressure::PressureForce;
use super::{Air, Flow};
use crate::aero::{sphere_drag, sphere_volume, DragCurve};
use crate::sim::{Accel, Dynamics, State};
use crate::Vec3;

/// A sphere flying through a flow.
#[derive(Debug)]
pub struct SphereDynamics<'a> {
    /// The flow.
    pub flow: Flow<'a>,
    /// The drag curve.
    pub drag: &'a dyn DragCurve,
    /// The pressure force model.
    pub pressure: &'a PressureForce,
    /// Air and gravity.
    pub air: Air,
    /// Diameter, m.
    pub diameter_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
}

impl SphereDynamics<'_> {
    /// Volume, m^3.
    pub fn volume_m3(&self) -> f64 {
        sphere_volume(self.diameter_m)
    }

    /// Net force (without inertia) on the sphere at `p` moving at `v`, N.
    #[inline]
    pub fn force(&self, t: f64, p: Vec3, v: Vec3) -> Vec3 {
        let u = self.flow.velocity(p, t) - v;
        let d = sphere_drag(
            u,
            self.diameter_m,
            self.air.rho_kgpm3,
            self.air.nu_m2ps,
            self.drag,
        );
        let fp = self.pressure.force(self.flow.wind, p, t);
        let up = (self.air.rho_kgpm3 * self.volume_m3() - self.mass_kg) * self.air.g_mps2;
        Vec3::new(d[0] + fp[0], d[1] + fp[1], d[2] + fp[2] + up)
    }
}

impl Dynamics for SphereDynamics<'_> {
    #[inline]
    fn accelerations(&self, t: f64, s: &State) -> Accel {
        let f = self.force(t, s.position_m, s.velocity_mps);
        let k = 1.0 / self.mass_kg;
        Accel::linear(Vec3::new(f[0] * k, f[1] * k, f[2] * k))
    }

    #[inline]
    fn ground_clearance(&self, s: &State) -> f64 {
        s.position_m[2] - 0.5 * self.diameter_m
    }

    fn rotates(&self) -> bool {
        false
    }
}
