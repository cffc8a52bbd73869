//! The study's constant-acceleration step (Eq. 3.5-3.6): the acceleration at
//! the start of a step is held over the step, so
//! `v1 = v0 + a0 dt` and `x1 = x0 + v0 dt + a0 dt²/2`. Rotation follows the
//! same rule: `ω1 = ω0 + α0 dt`, and the attitude turns by the body rotation
//! vector `ω0 dt + α0 dt²/2` (exact for a fixed spin axis). First order.

use super::{renormalise, Dense, FixedClock, Stepper};
use crate::sim::state::{quaternion_of, store_quaternion, OMEGA, POS, VEL, Y};
use crate::sim::{dynamics::derivative, Dynamics, SimError};
use crate::Vec3;
use nalgebra::UnitQuaternion;

/// The constant-acceleration rule over `tau` seconds from `(y0, f0)`.
#[inline]
pub(crate) fn thesis_partial_step(y0: &Y, f0: &Y, tau: f64, rotates: bool) -> Y {
    let mut y = *y0;
    let half_tau2 = 0.5 * tau * tau;
    for i in 0..3 {
        let (v, a) = (y0[VEL + i], f0[VEL + i]);
        y[POS + i] = y0[POS + i] + v * tau + a * half_tau2;
        y[VEL + i] = v + a * tau;
    }
    if rotates {
        let mut phi = Vec3::zeros();
        for (i, p) in phi.iter_mut().enumerate() {
            let (w, al) = (y0[OMEGA + i], f0[OMEGA + i]);
            *p = w * tau + al * half_tau2;
            y[OMEGA + i] = w + al * tau;
        }
        // exp(phi / 2): nalgebra's rotation-vector exponential is smooth
        // through phi = 0 (no 0/0 at small angles).
        let q = quaternion_of(y0) * UnitQuaternion::from_scaled_axis(phi).into_inner();
        store_quaternion(&mut y, &q);
        renormalise(&mut y);
    }
    y
}

/// Fixed-step driver of [`thesis_partial_step`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct ThesisStep {
    clock: FixedClock,
    rotates: bool,
}

impl ThesisStep {
    pub fn new(t0: f64, dt: f64, rotates: bool) -> Self {
        ThesisStep {
            clock: FixedClock::new(t0, dt),
            rotates,
        }
    }
}

impl Stepper for ThesisStep {
    fn dense(&self) -> Dense {
        Dense::Thesis {
            rotates: self.rotates,
        }
    }

    #[inline]
    fn advance<D: Dynamics + ?Sized>(
        &mut self,
        d: &D,
        t: f64,
        y: &Y,
        f: &Y,
        t_end: f64,
    ) -> Result<(f64, Y, Y), SimError> {
        let t1 = self.clock.next(t_end);
        let y1 = thesis_partial_step(y, f, t1 - t, self.rotates);
        let f1 = derivative(d, t1, &y1)?;
        Ok((t1, y1, f1))
    }
}
