//! The force of the vortex's static pressure on a body (study Eq. 3.17-3.21):
//! `F = -∮ P n dA`.
//!
//! For a sphere the surface integral is done by quadrature
//! ([`crate::aero::sphere_pressure_force`]). When the field's pressure
//! depends on the distance from a fixed axis only (every built-in vortex
//! that does not translate), the quadrature is done once at build time on a
//! fine grid of centre radii and the force is looked up during flight: the
//! same integral, not a gradient approximation. Other bodies (cylinders) use
//! `-Volume grad P` at the centre, which is exact for linear fields.

use crate::aero::cylinder::cylinder_volume;
use crate::aero::{sphere_pressure_force, SphereQuadrature};
use crate::object::{ObjectKind, ObjectSpec};
use crate::wind::WindField;
use crate::Vec3;

/// Radial step of the tabulated sphere force, m.
pub const TABLE_STEP_M: f64 = 1e-3;
/// Largest radius tabulated, m (beyond, the last value is kept: the pressure
/// of the built-in vortices is flat or clamped there).
pub const TABLE_MAX_R_M: f64 = 6.0;

/// How the pressure force is computed.
#[derive(Debug, Clone)]
pub enum PressureForce {
    /// No pressure force.
    Off,
    /// Surface quadrature at every evaluation.
    Quadrature {
        /// Sphere radius, m.
        radius_m: f64,
        /// The rule.
        quad: SphereQuadrature,
    },
    /// Quadrature tabulated against the centre's distance from the axis
    /// (radial component only; the axial one vanishes by symmetry).
    Radial {
        /// Outward radial force at `k * TABLE_STEP_M`, N.
        force_n: Vec<f64>,
    },
    /// `-V grad P` at the centre.
    Gradient {
        /// Body volume, m^3.
        volume_m3: f64,
    },
}

impl PressureForce {
    /// The sphere's pressure force for `wind`, tabulated when its pressure is
    /// radial and steady.
    pub fn for_sphere(wind: &dyn WindField, radius_m: f64, quad: SphereQuadrature) -> Self {
        if !wind.pressure_is_radial() {
            return PressureForce::Quadrature { radius_m, quad };
        }
        let n = (TABLE_MAX_R_M / TABLE_STEP_M).ceil() as usize + 1;
        let force_n = (0..n)
            .map(|k| {
                let c = Vec3::new(k as f64 * TABLE_STEP_M, 0.0, 1.0);
                sphere_pressure_force(c, radius_m, &|p| wind.pressure(p, 0.0), &quad)[0]
            })
            .collect();
        PressureForce::Radial { force_n }
    }

    /// The pressure force of `object` in `wind` (`Off` when `on` is false):
    /// the tabulated quadrature for a sphere, `-V grad P` for a cylinder.
    pub fn for_object(object: &ObjectSpec, wind: &dyn WindField, on: bool) -> Self {
        match (on, object.kind) {
            (false, _) => PressureForce::Off,
            (true, ObjectKind::Sphere) => {
                Self::for_sphere(wind, object.diameter_m / 2.0, SphereQuadrature::default())
            }
            (true, ObjectKind::Cylinder) => PressureForce::Gradient {
                volume_m3: cylinder_volume(object.diameter_m, object.length_m.unwrap_or(0.0)),
            },
        }
    }

    /// Force on the body centred at `p` at time `t`, N.
    #[inline]
    pub fn force(&self, wind: &dyn WindField, p: Vec3, t: f64) -> Vec3 {
        match self {
            PressureForce::Off => Vec3::zeros(),
            PressureForce::Quadrature { radius_m, quad } => {
                sphere_pressure_force(p, *radius_m, &|q| wind.pressure(q, t), quad)
            }
            PressureForce::Radial { force_n } => {
                let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
                let x = r / TABLE_STEP_M;
                // x >= 0, so truncation is floor (no libm call).
                let i = x as usize;
                let f = match (force_n.get(i), force_n.get(i + 1)) {
                    (Some(a), Some(b)) => a + (b - a) * (x - i as f64),
                    _ => force_n.last().copied().unwrap_or(0.0),
                };
                if r > 0.0 {
                    Vec3::new(f * p[0] / r, f * p[1] / r, 0.0)
                } else {
                    Vec3::zeros()
                }
            }
            PressureForce::Gradient { volume_m3 } => wind.pressure_gradient(p, t) * -volume_m3,
        }
    }

    /// A one-line description for run headers.
    pub fn describe(&self) -> String {
        match self {
            PressureForce::Off => "pressure force: off".into(),
            PressureForce::Quadrature { quad, .. } => format!(
                "pressure force: surface quadrature of P over the sphere ({} points) at every step",
                quad.len()
            ),
            PressureForce::Radial { .. } => format!(
                "pressure force: surface quadrature of P over the sphere, tabulated every {} mm of radius (axisymmetric, steady pressure)",
                TABLE_STEP_M * 1e3
            ),
            PressureForce::Gradient { .. } => {
                "pressure force: -volume x grad P at the centre".into()
            }
        }
    }
}
