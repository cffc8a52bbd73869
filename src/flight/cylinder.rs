//! A solid circular cylinder (study section 3.2.3): force and moment
//! coefficients by the relative wind's pitch and yaw (Eq. 3.30-3.38,
//! 3.44-3.47), buoyancy of its own volume, gravity, and the pressure force
//! `-V grad P` (the study left it out of its cylinder runs).
//!
//! Two attitude modes: `fixed` holds the axis along global `x`, as the study
//! flew it (moments ignored); `free` integrates rigid-body rotation from the
//! three moments with Euler's equations `I w' = M - w x (I w)` in body axes,
//! inertia of a solid cylinder (Eq. 3.48-3.49, plus the axial moment).

use super::pressure::PressureForce;
use super::{Air, Flow};
use crate::aero::cylinder::{
    cylinder_loads, cylinder_volume, solid_cylinder_inertia, CylinderCoefficients,
};
use crate::sim::{Accel, Dynamics, State};
use crate::Vec3;

/// A cylinder flying through a flow.
#[derive(Debug)]
pub struct CylinderDynamics<'a> {
    /// The flow.
    pub flow: Flow<'a>,
    /// Force and moment coefficients.
    pub coefficients: &'a CylinderCoefficients,
    /// Pressure force model (normally [`PressureForce::Gradient`]).
    pub pressure: &'a PressureForce,
    /// Air and gravity.
    pub air: Air,
    /// Diameter, m.
    pub diameter_m: f64,
    /// Length, m.
    pub length_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Integrate rotation (free) or hold the attitude (fixed).
    pub free: bool,
}

impl CylinderDynamics<'_> {
    /// Principal moments of inertia (axial, transverse, transverse), kg m^2.
    pub fn inertia(&self) -> [f64; 3] {
        solid_cylinder_inertia(self.mass_kg, self.diameter_m, self.length_m)
    }
}

impl Dynamics for CylinderDynamics<'_> {
    fn accelerations(&self, t: f64, s: &State) -> Accel {
        let p = s.position_m;
        let attitude = s.attitude.to_rotation_matrix().into_inner();
        let u = self.flow.velocity(p, t) - s.velocity_mps;
        let loads = cylinder_loads(
            &attitude,
            u,
            self.diameter_m,
            self.length_m,
            self.air.rho_kgpm3,
            self.coefficients,
        );
        let fp = self.pressure.force(self.flow.wind, p, t);
        let volume = cylinder_volume(self.diameter_m, self.length_m);
        let up = (self.air.rho_kgpm3 * volume - self.mass_kg) * self.air.g_mps2;
        let k = 1.0 / self.mass_kg;
        let f = loads.force_world;
        let linear = Vec3::new(
            (f[0] + fp[0]) * k,
            (f[1] + fp[1]) * k,
            (f[2] + fp[2] + up) * k,
        );
        if !self.free {
            return Accel::linear(linear);
        }
        let i = self.inertia();
        let w = s.omega_body_radps;
        let iw = Vec3::new(i[0] * w[0], i[1] * w[1], i[2] * w[2]);
        let gyro = w.cross(&iw);
        let m = loads.moment_body;
        Accel {
            linear,
            angular_body: Vec3::new(
                (m[0] - gyro[0]) / i[0],
                (m[1] - gyro[1]) / i[1],
                (m[2] - gyro[2]) / i[2],
            ),
        }
    }

    fn ground_clearance(&self, s: &State) -> f64 {
        // Lowest point: half the axis' vertical extent plus the rim's.
        let a = s.attitude * Vec3::x();
        let az = a[2].abs().min(1.0);
        s.position_m[2] - 0.5 * self.length_m * az - 0.5 * self.diameter_m * (1.0 - az * az).sqrt()
    }

    fn rotates(&self) -> bool {
        self.free
    }
}
