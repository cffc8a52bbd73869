//! The rigid-body state integrated by [`crate::sim::simulate`] and its flat
//! 13-component form used inside the integrators.
//!
//! The attitude is nalgebra's `UnitQuaternion` (Hamilton convention, body to
//! world: `v_world = q * v_body`). nalgebra stores a quaternion's coordinates
//! as `[i, j, k, w]`; the flat state stores them as `[w, x, y, z]`, and
//! `State::to_y` and `State::from_y` are the only places that convert.

use super::SimError;
use crate::Vec3;
use nalgebra::{Quaternion, UnitQuaternion};
use std::fmt;

/// Speed above which a run is declared diverged, m/s. Debris in a laboratory
/// vortex moves at about the wind speed (~10 m/s); 1 km/s is far beyond
/// anything physical and catches blow-ups early.
pub const MAX_SPEED_MPS: f64 = 1.0e3;

/// Body angular speed above which a run is declared diverged, rad/s.
pub const MAX_ANGULAR_SPEED_RADPS: f64 = 1.0e5;

/// Number of scalar components of the integrated state
/// (position 3, velocity 3, quaternion 4, angular velocity 3).
pub(crate) const N: usize = 13;

/// The flat state vector.
pub(crate) type Y = [f64; N];

/// Offsets of the parts inside [`Y`].
pub(crate) const POS: usize = 0;
pub(crate) const VEL: usize = 3;
pub(crate) const QUAT: usize = 6;
pub(crate) const OMEGA: usize = 10;

/// Position, velocity and attitude of a debris object in the inertial
/// vortex frame (docs/design.md §2, §7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Centre of mass in the vortex frame, m.
    pub position_m: Vec3,
    /// Velocity of the centre of mass in the vortex frame, m/s.
    pub velocity_mps: Vec3,
    /// Unit quaternion rotating body vectors into the vortex frame; stays the
    /// identity for objects that do not rotate.
    pub attitude: UnitQuaternion<f64>,
    /// Angular velocity in body axes, rad/s.
    pub omega_body_radps: Vec3,
}

impl State {
    /// At rest at `position_m`, identity attitude, no spin (the study's
    /// release condition, docs/design.md §8).
    pub fn at_rest(position_m: Vec3) -> Self {
        State {
            position_m,
            velocity_mps: Vec3::zeros(),
            attitude: UnitQuaternion::identity(),
            omega_body_radps: Vec3::zeros(),
        }
    }

    /// Speed, m/s.
    pub fn speed_mps(&self) -> f64 {
        self.velocity_mps.norm()
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.position_m.iter().all(|v| v.is_finite())
            && self.velocity_mps.iter().all(|v| v.is_finite())
            && self.attitude.coords.iter().all(|v| v.is_finite())
            && self.omega_body_radps.iter().all(|v| v.is_finite())
    }

    pub(crate) fn to_y(self) -> Y {
        let p = self.position_m;
        let v = self.velocity_mps;
        let q = self.attitude;
        let w = self.omega_body_radps;
        // nalgebra's `[i, j, k, w]` into the state's `[w, x, y, z]`.
        [
            p[0], p[1], p[2], v[0], v[1], v[2], q.w, q.i, q.j, q.k, w[0], w[1], w[2],
        ]
    }

    /// The state of `y`, its quaternion as stored (the integrators keep it
    /// unit at step ends; see [`State::from_y_unit`] for stage states).
    #[inline(always)]
    pub(crate) fn from_y(y: &Y) -> Self {
        State {
            position_m: Vec3::new(y[POS], y[POS + 1], y[POS + 2]),
            velocity_mps: Vec3::new(y[VEL], y[VEL + 1], y[VEL + 2]),
            attitude: UnitQuaternion::new_unchecked(quaternion_of(y)),
            omega_body_radps: Vec3::new(y[OMEGA], y[OMEGA + 1], y[OMEGA + 2]),
        }
    }

    /// The state of `y` with its quaternion normalised, so that force models
    /// always see a proper rotation (intermediate Runge-Kutta stages and
    /// interpolated states drift off the unit sphere slightly).
    #[inline(always)]
    pub(crate) fn from_y_unit(y: &Y) -> Self {
        let mut s = Self::from_y(y);
        // Divide even a zero or non-finite quaternion: divergence stays NaN.
        let q = s.attitude.into_inner();
        s.attitude = UnitQuaternion::new_unchecked(q * (1.0 / q.norm()));
        s
    }

    /// `Err(Diverged)` when the state is non-finite or spins or moves faster
    /// than [`MAX_SPEED_MPS`] / [`MAX_ANGULAR_SPEED_RADPS`].
    #[inline]
    pub(crate) fn check(&self, t_s: f64) -> Result<(), SimError> {
        let v2 = self.velocity_mps.dot(&self.velocity_mps);
        let w2 = self.omega_body_radps.dot(&self.omega_body_radps);
        if self.is_finite()
            && v2 <= MAX_SPEED_MPS * MAX_SPEED_MPS
            && w2 <= MAX_ANGULAR_SPEED_RADPS * MAX_ANGULAR_SPEED_RADPS
        {
            return Ok(());
        }
        Err(self.check_failed(t_s))
    }

    #[cold]
    #[inline(never)]
    fn check_failed(&self, t_s: f64) -> SimError {
        let what = if !self.is_finite() {
            "non-finite state".to_string()
        } else if self.speed_mps() > MAX_SPEED_MPS {
            format!(
                "speed {:.6e} m/s above the limit {MAX_SPEED_MPS:e} m/s",
                self.speed_mps()
            )
        } else if self.omega_body_radps.norm() > MAX_ANGULAR_SPEED_RADPS {
            format!(
                "angular speed {:.6e} rad/s above the limit {MAX_ANGULAR_SPEED_RADPS:e} rad/s",
                self.omega_body_radps.norm()
            )
        } else {
            "state check failed".to_string()
        };
        self.diverged(t_s, what)
    }

    /// A [`SimError::Diverged`] for this state.
    #[cold]
    pub(crate) fn diverged(&self, t_s: f64, what: String) -> SimError {
        SimError::Diverged {
            t_s,
            state: self.to_string(),
            what,
        }
    }
}

/// The quaternion stored at [`QUAT`] in `y` as `[w, x, y, z]` (not
/// normalised), in nalgebra's form.
#[inline(always)]
pub(crate) fn quaternion_of(y: &Y) -> Quaternion<f64> {
    Quaternion::new(y[QUAT], y[QUAT + 1], y[QUAT + 2], y[QUAT + 3])
}

/// Time derivative `q' = ½ q ⊗ (0, ω_body)` of the attitude `q` for body
/// angular velocity `omega_body_radps`.
#[inline(always)]
pub(crate) fn quaternion_rate(q: &UnitQuaternion<f64>, omega_body_radps: Vec3) -> Quaternion<f64> {
    q.quaternion() * Quaternion::from_imag(omega_body_radps) * 0.5
}

/// Store `q` at [`QUAT`] in `y` as `[w, x, y, z]`.
#[inline(always)]
pub(crate) fn store_quaternion(y: &mut Y, q: &Quaternion<f64>) {
    y[QUAT..QUAT + 4].copy_from_slice(&[q.w, q.i, q.j, q.k]);
}

impl Default for State {
    fn default() -> Self {
        State::at_rest(Vec3::zeros())
    }
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = self.position_m;
        let v = self.velocity_mps;
        let q = self.attitude;
        let w = self.omega_body_radps;
        write!(
            f,
            "x = [{:.6}, {:.6}, {:.6}] m, v = [{:.6}, {:.6}, {:.6}] m/s, \
             q = [{:.6}, {:.6}, {:.6}, {:.6}], omega = [{:.6}, {:.6}, {:.6}] rad/s",
            p[0], p[1], p[2], v[0], v[1], v[2], q.w, q.i, q.j, q.k, w[0], w[1], w[2]
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use nalgebra::{Unit, Vector3};
    use proptest::prelude::*;

    fn axis_angle(axis: Vec3, angle: f64) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), angle)
    }

    #[test]
    fn axis_angle_quarter_turn_about_z() {
        let q = axis_angle(Vec3::new(0.0, 0.0, 2.0), std::f64::consts::FRAC_PI_2);
        let v = q * Vec3::x();
        assert_abs_diff_eq!(v[0], 0.0, epsilon = 1e-15);
        assert_abs_diff_eq!(v[1], 1.0, epsilon = 1e-15);
        assert_abs_diff_eq!(v[2], 0.0, epsilon = 1e-15);
        let back = q.inverse_transform_vector(&v);
        assert_abs_diff_eq!(back[0], 1.0, epsilon = 1e-15);
    }

    #[test]
    fn rotation_vector_matches_axis_angle_and_small_angles() {
        // The thesis step turns by the rotation vector (its exponential).
        let phi = Vec3::new(0.3, -0.4, 1.2);
        let q1 = UnitQuaternion::from_scaled_axis(phi);
        let q2 = axis_angle(phi, phi.norm());
        assert!(q1.angle_to(&q2) < 1e-12);
        let tiny = UnitQuaternion::from_scaled_axis(Vec3::new(1e-10, 0.0, 0.0));
        assert_abs_diff_eq!(tiny.i, 0.5e-10, epsilon = 1e-24);
        assert_abs_diff_eq!(tiny.quaternion().norm(), 1.0, epsilon = 1e-15);
        assert_eq!(
            UnitQuaternion::from_scaled_axis(Vec3::zeros()),
            UnitQuaternion::identity()
        );
        // The old series' neighbourhood: no 0/0, smooth through zero.
        let small = UnitQuaternion::from_scaled_axis(Vec3::new(0.0, 1e-9, 0.0));
        assert!(small.coords.iter().all(|c| c.is_finite()));
        assert_abs_diff_eq!(small.j, 0.5e-9, epsilon = 1e-24);
    }

    #[test]
    fn product_composes_rotations() {
        let a = axis_angle(Vec3::x(), 0.7);
        let b = axis_angle(Vec3::new(0.0, 1.0, 1.0), -1.1);
        let v = Vec3::new(0.2, -1.0, 0.5);
        let lhs = (a * b) * v;
        let rhs = a * (b * v);
        for i in 0..3 {
            assert_abs_diff_eq!(lhs[i], rhs[i], epsilon = 1e-14);
        }
    }

    #[test]
    fn derivative_matches_finite_difference_of_body_spin() {
        let q = axis_angle(Vec3::new(1.0, 2.0, -0.5), 0.9);
        let w = Vec3::new(0.4, -1.3, 2.0);
        let h = 1e-6;
        let qp = q * UnitQuaternion::from_scaled_axis(w * h);
        let qm = q * UnitQuaternion::from_scaled_axis(w * -h);
        let d = quaternion_rate(&q, w);
        for k in 0..4 {
            assert_abs_diff_eq!(
                d.coords[k],
                (qp.coords[k] - qm.coords[k]) / (2.0 * h),
                epsilon = 1e-8
            );
        }
    }

    #[test]
    fn normalisation_does_not_hide_nan() {
        let mut y = State::default().to_y();
        y[QUAT] = f64::NAN;
        assert!(!State::from_y_unit(&y).is_finite());
        y[QUAT] = 0.0;
        assert!(!State::from_y_unit(&y).is_finite());
        y[QUAT] = 2.0;
        assert_eq!(State::from_y_unit(&y).attitude, UnitQuaternion::identity());
    }

    proptest! {
        #[test]
        fn matrices_are_orthogonal_and_match_rotation(
            w in -1.0f64..1.0, x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0,
            v in proptest::array::uniform3(-5.0f64..5.0),
        ) {
            let raw = Quaternion::new(w, x, y, z);
            prop_assume!(raw.norm() > 1e-3);
            let q = UnitQuaternion::new_normalize(raw);
            let m = q.to_rotation_matrix().into_inner();
            let e = (m.transpose() * m - nalgebra::Matrix3::identity()).amax();
            prop_assert!(e < 1e-12);
            prop_assert!((m * m.transpose() - nalgebra::Matrix3::identity()).amax() < 1e-12);
            prop_assert!((m.determinant() - 1.0).abs() < 1e-12);
            let v = Vector3::from(v);
            prop_assert!((m * v - q * v).amax() < 1e-12);
        }
    }

    #[test]
    fn flat_round_trip_and_checks() {
        let s = State {
            position_m: Vec3::new(1.0, 2.0, 3.0),
            velocity_mps: Vec3::new(4.0, 5.0, 6.0),
            attitude: UnitQuaternion::from_axis_angle(&Vec3::z_axis(), 0.5),
            omega_body_radps: Vec3::new(7.0, 8.0, 9.0),
        };
        let y = s.to_y();
        // The flat state holds [w, x, y, z]: cos(0.25) first, sin(0.25) last.
        assert_eq!(y[QUAT], 0.25_f64.cos());
        assert_eq!(y[QUAT + 3], 0.25_f64.sin());
        let back = State::from_y(&y);
        assert!((back.attitude.angle_to(&s.attitude)).abs() < 1e-15);
        assert_eq!(back.attitude, s.attitude);
        assert_eq!(back.position_m, s.position_m);
        assert_eq!(back.omega_body_radps, s.omega_body_radps);
        assert!(s.check(0.0).is_ok());
        let mut fast = s;
        fast.velocity_mps[0] = 2.0 * MAX_SPEED_MPS;
        let e = fast.check(0.25).unwrap_err();
        assert!(e.to_string().contains("t = 0.25 s"), "{e}");
        let mut nan = s;
        nan.position_m[2] = f64::NAN;
        assert!(matches!(nan.check(0.0), Err(SimError::Diverged { .. })));
    }
}
