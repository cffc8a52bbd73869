//! The interface between the generic integrators and a force model.

use super::state::{quaternion_rate, store_quaternion, State, OMEGA, POS, VEL, Y};
use super::SimError;
use crate::Vec3;

/// Accelerations of a rigid body at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Accel {
    /// Linear acceleration of the centre of mass in the (inertial) vortex
    /// frame, m/s².
    pub linear: Vec3,
    /// Angular acceleration in body axes, rad/s² (ignored when
    /// [`Dynamics::rotates`] is false).
    pub angular_body: Vec3,
}

impl Accel {
    /// A pure linear acceleration (no angular part).
    pub fn linear(a: Vec3) -> Self {
        Accel {
            linear: a,
            angular_body: Vec3::zeros(),
        }
    }
}

/// A force model: what the integrators need to know about an object.
///
/// Implementations must be deterministic functions of `(t, s)` (turbulence
/// enters as a precomputed path, see [`crate::sim::turbulence::TurbulentWind`]),
/// and should be cheap: they are called 4 (rk4) to 6 (adaptive) times a step.
pub trait Dynamics: Sync {
    /// Linear acceleration (world, m/s²) and angular acceleration (body,
    /// rad/s²) at time `t` and state `s`.
    fn accelerations(&self, t: f64, s: &State) -> Accel;
    /// Height of the object's lowest point above the floor, m (sphere:
    /// z - R; cylinder: lowest end/rim point). Return `f64::INFINITY` for a
    /// model with no floor.
    fn ground_clearance(&self, s: &State) -> f64;
    /// Whether rotation is integrated (false: attitude and omega held fixed).
    fn rotates(&self) -> bool;
}

/// `dy/dt` at `(t, y)`; errors when the force model returns a non-finite
/// acceleration.
#[inline(always)]
pub(crate) fn derivative<D: Dynamics + ?Sized>(d: &D, t: f64, y: &Y) -> Result<Y, SimError> {
    let rotates = d.rotates();
    let s = if rotates {
        State::from_y_unit(y)
    } else {
        State::from_y(y)
    };
    let a = d.accelerations(t, &s);
    let mut f = [0.0; 13];
    f[POS..POS + 3].copy_from_slice(&y[VEL..VEL + 3]);
    f[VEL..VEL + 3].copy_from_slice(a.linear.as_slice());
    let mut ok = a.linear.iter().all(|v| v.is_finite());
    if rotates {
        store_quaternion(&mut f, &quaternion_rate(&s.attitude, s.omega_body_radps));
        f[OMEGA..OMEGA + 3].copy_from_slice(a.angular_body.as_slice());
        ok &= a.angular_body.iter().all(|v| v.is_finite());
    }
    if ok {
        Ok(f)
    } else {
        Err(non_finite(t, &s, &a))
    }
}

#[cold]
#[inline(never)]
fn non_finite(t: f64, s: &State, a: &Accel) -> SimError {
    s.diverged(
        t,
        format!(
            "non-finite acceleration {:?} m/s², angular {:?} rad/s²",
            a.linear, a.angular_body
        ),
    )
}
