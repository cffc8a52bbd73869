//! A uniform, steady wind with zero pressure: the simplest [`WindField`], for
//! tests with closed-form answers (free fall in still air, an object carried
//! off by a constant wind).
//!
//! It is not a vortex: there is no axis and no core, so
//! [`WindField::core_radius_m`] returns a nominal 1 m (only so that callers
//! that scale radii by it, such as turbulence classification, get a finite
//! number), and the field does not claim to be axisymmetric. The pressure is
//! zero everywhere, which trivially depends on the distance from the axis
//! only, so pressure forces may be tabulated against it.

use super::WindField;
use crate::Vec3;

/// Nominal core radius reported by [`UniformWind`], m (it has no core).
pub const UNIFORM_NOMINAL_CORE_RADIUS_M: f64 = 1.0;

/// The same wind velocity everywhere and at all times, with zero (gauge)
/// pressure.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct UniformWind {
    /// Wind velocity, Cartesian vortex frame, m/s.
    pub velocity_mps: Vec3,
}

/// Still air: a [`UniformWind`] of zero velocity.
pub fn still_air() -> UniformWind {
    UniformWind {
        velocity_mps: Vec3::zeros(),
    }
}

impl WindField for UniformWind {
    fn velocity(&self, _p: Vec3, _t: f64) -> Vec3 {
        self.velocity_mps
    }

    fn pressure(&self, _p: Vec3, _t: f64) -> f64 {
        0.0
    }

    fn pressure_gradient(&self, _p: Vec3, _t: f64) -> Vec3 {
        Vec3::zeros()
    }

    /// Nominal: [`UNIFORM_NOMINAL_CORE_RADIUS_M`] (a uniform wind has no core).
    fn core_radius_m(&self) -> f64 {
        UNIFORM_NOMINAL_CORE_RADIUS_M
    }

    fn describe(&self) -> Vec<String> {
        let v = self.velocity_mps;
        vec![
            format!(
                "wind model: uniform wind, velocity ({}, {}, {}) m/s everywhere, steady",
                v[0], v[1], v[2]
            ),
            "pressure: zero everywhere (no pressure force)".to_string(),
            format!(
                "core radius: nominal {UNIFORM_NOMINAL_CORE_RADIUS_M} m (a uniform wind has no core)"
            ),
        ]
    }

    fn is_axisymmetric_steady(&self) -> bool {
        false
    }

    fn pressure_is_radial(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_everywhere_with_zero_pressure() {
        let w = UniformWind {
            velocity_mps: Vec3::new(3.0, -1.0, 0.5),
        };
        for p in [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, -2.0, 3.0),
            Vec3::new(0.1, 0.2, -0.3),
        ] {
            for t in [0.0, 1.5] {
                assert_eq!(w.velocity(p, t), Vec3::new(3.0, -1.0, 0.5));
                assert_eq!(w.pressure(p, t), 0.0);
                assert_eq!(w.pressure_gradient(p, t), Vec3::zeros());
            }
        }
        assert_eq!(
            still_air().velocity(Vec3::new(1.0, 2.0, 3.0), 0.0),
            Vec3::zeros()
        );
        assert_eq!(still_air(), UniformWind::default());
        assert_eq!(w.core_radius_m(), 1.0);
        assert!(!w.is_axisymmetric_steady());
        assert!(w.pressure_is_radial());
        let d = w.describe();
        assert!(d[0].contains("(3, -1, 0.5) m/s"), "{d:?}");
        assert!(d.iter().any(|l| l.contains("nominal")), "{d:?}");
    }
}
