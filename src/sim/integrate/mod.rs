//! Time integrators: the study's constant-acceleration step, classic RK4 and
//! an adaptive Dormand-Prince 5(4) pair, behind one [`Integrator`] choice.
//!
//! Every integrator produces, for each accepted step, the state and its time
//! derivative at both ends; the run loop uses these for dense output
//! (sampling, ground impact) without further force evaluations beyond those
//! the next step needs anyway.

mod adaptive;
mod rk4;
mod thesis;

pub(crate) use adaptive::DormandPrince;
pub use adaptive::{MAX_FACTOR, MIN_FACTOR, MIN_STEP_REL, MIN_STEP_S, SAFETY};
pub(crate) use rk4::Rk4;
pub(crate) use thesis::{thesis_partial_step, ThesisStep};

use super::state::Y;
use super::{Dynamics, SimError};
use crate::interp::{eval_hermite_basis, interpolate_hermite};

/// The study's time step (Eq. 3.5-3.6, taken from Thampi 2010), s.
pub const THESIS_DT_S: f64 = 0.0035;
/// Default RK4 step, s (the study's step, so runs are comparable step for step).
pub const DEFAULT_RK4_DT_S: f64 = 0.0035;
/// Default relative tolerance of the adaptive integrator.
pub const DEFAULT_RTOL: f64 = 1e-6;
/// Default absolute tolerance of the adaptive integrator (SI units of each
/// state component: m, m/s, 1, rad/s).
pub const DEFAULT_ATOL: f64 = 1e-9;
/// Default first trial step of the adaptive integrator, s.
pub const DEFAULT_DT_INITIAL_S: f64 = 1e-3;
/// Default largest adaptive step, s (keeps dense output fine next to 30 Hz
/// camera frames and below typical turbulence ticks).
pub const DEFAULT_DT_MAX_S: f64 = 0.01;
/// Largest step any integrator accepts in its configuration, s.
pub const MAX_DT_S: f64 = 1.0;
/// A fixed-step run whose next step would end within this fraction of a step
/// of the end time ends exactly at the end time instead (no sliver step).
pub(crate) const END_SNAP_FRACTION: f64 = 1e-6;

/// Which integrator a run uses, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// The study's constant-acceleration step (Eq. 3.5-3.6): first order.
    Thesis {
        /// Step, s.
        dt: f64,
    },
    /// Classic fourth-order Runge-Kutta at a fixed step.
    Rk4 {
        /// Step, s.
        dt: f64,
    },
    /// Dormand-Prince 5(4) with error control (the default).
    Adaptive {
        /// Relative tolerance per component.
        rtol: f64,
        /// Absolute tolerance per component (m, m/s, 1, rad/s).
        atol: f64,
        /// First trial step, s.
        dt_initial: f64,
        /// Largest step, s.
        dt_max: f64,
    },
}

impl Default for Integrator {
    fn default() -> Self {
        Self::adaptive()
    }
}

impl Integrator {
    /// Names accepted by [`Integrator::from_name`].
    pub const NAMES: [&'static str; 3] = ["thesis", "rk4", "adaptive"];

    /// The study's step with its `dt` = [`THESIS_DT_S`].
    pub fn thesis() -> Self {
        Integrator::Thesis { dt: THESIS_DT_S }
    }

    /// RK4 with [`DEFAULT_RK4_DT_S`].
    pub fn rk4() -> Self {
        Integrator::Rk4 {
            dt: DEFAULT_RK4_DT_S,
        }
    }

    /// Dormand-Prince 5(4) with the default tolerances and steps.
    pub fn adaptive() -> Self {
        Integrator::Adaptive {
            rtol: DEFAULT_RTOL,
            atol: DEFAULT_ATOL,
            dt_initial: DEFAULT_DT_INITIAL_S,
            dt_max: DEFAULT_DT_MAX_S,
        }
    }

    /// The integrator called `name` (one of [`Integrator::NAMES`]) with its
    /// default parameters.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "thesis" => Some(Self::thesis()),
            "rk4" => Some(Self::rk4()),
            "adaptive" => Some(Self::adaptive()),
            _ => None,
        }
    }

    /// Short name: `thesis`, `rk4` or `adaptive`.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Thesis { .. } => "thesis",
            Integrator::Rk4 { .. } => "rk4",
            Integrator::Adaptive { .. } => "adaptive",
        }
    }

    /// One line for reports, with the parameters.
    pub fn describe(&self) -> String {
        match *self {
            Integrator::Thesis { dt } => format!(
                "thesis: constant-acceleration step (study Eq. 3.5-3.6), first order, dt = {dt} s"
            ),
            Integrator::Rk4 { dt } => {
                format!("rk4: classic 4th-order Runge-Kutta, fixed dt = {dt} s")
            }
            Integrator::Adaptive {
                rtol,
                atol,
                dt_initial,
                dt_max,
            } => format!(
                "adaptive: Dormand-Prince 5(4) with error control, rtol = {rtol:e}, \
                 atol = {atol:e}, dt_initial = {dt_initial} s, dt_max = {dt_max} s"
            ),
        }
    }

    /// Check the parameters; `Err(Config)` names the first bad one.
    pub fn validate(&self) -> Result<(), SimError> {
        let step = |what: &'static str, dt: f64| {
            if dt.is_finite() && dt > 0.0 && dt <= MAX_DT_S {
                Ok(())
            } else {
                Err(SimError::Config { what, value: dt })
            }
        };
        match *self {
            Integrator::Thesis { dt } => step("thesis dt (0 < dt <= 1 s)", dt),
            Integrator::Rk4 { dt } => step("rk4 dt (0 < dt <= 1 s)", dt),
            Integrator::Adaptive {
                rtol,
                atol,
                dt_initial,
                dt_max,
            } => {
                if !(rtol.is_finite() && rtol > 0.0 && rtol <= 1.0) {
                    return Err(SimError::Config {
                        what: "adaptive rtol (0 < rtol <= 1)",
                        value: rtol,
                    });
                }
                if !(atol.is_finite() && atol > 0.0) {
                    return Err(SimError::Config {
                        what: "adaptive atol (finite, > 0)",
                        value: atol,
                    });
                }
                step("adaptive dt_max (0 < dt_max <= 1 s)", dt_max)?;
                step("adaptive dt_initial (0 < dt_initial <= 1 s)", dt_initial)?;
                if dt_initial > dt_max {
                    return Err(SimError::Config {
                        what: "adaptive dt_initial (<= dt_max)",
                        value: dt_initial,
                    });
                }
                Ok(())
            }
        }
    }
}

/// How a step's interior is reconstructed for samples and impact location.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Dense {
    /// Cubic Hermite on every component, with the derivatives at both ends.
    Hermite,
    /// The study's own rule applied over the partial step from the start.
    Thesis {
        /// Whether attitude and spin are integrated.
        rotates: bool,
    },
}

/// One accepted step: state and derivative at both ends.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step<'a> {
    pub t0: f64,
    pub y0: &'a Y,
    pub f0: &'a Y,
    pub t1: f64,
    pub y1: &'a Y,
    pub f1: &'a Y,
}

impl Step<'_> {
    /// The state at `t` in `[t0, t1]` by the dense rule `dense`. For
    /// [`Dense::Hermite`] each component is the cubic matching value and
    /// derivative at both ends (position with velocity, velocity with
    /// acceleration, quaternion with q', omega with angular acceleration):
    /// exact when a component is a cubic in time over the step, error O(h⁴)
    /// otherwise.
    pub fn at(&self, dense: Dense, t: f64) -> Y {
        match dense {
            Dense::Thesis { rotates } => {
                thesis_partial_step(self.y0, self.f0, t - self.t0, rotates)
            }
            Dense::Hermite => {
                let h = self.t1 - self.t0;
                let th = if h > 0.0 { (t - self.t0) / h } else { 1.0 };
                let w = eval_hermite_basis(th);
                std::array::from_fn(|i| {
                    interpolate_hermite(w, self.y0[i], self.f0[i], self.y1[i], self.f1[i], h)
                })
            }
        }
    }
}

/// What the run loop needs from an integrator.
pub(crate) trait Stepper {
    /// The dense-output rule matching this integrator.
    fn dense(&self) -> Dense;
    /// One accepted step from `(t, y)` with `f = dy/dt(t, y)`, ending no
    /// later than `t_end`: returns `(t1, y1, dy/dt(t1, y1))`, the quaternion
    /// of `y1` renormalised.
    fn advance<D: Dynamics + ?Sized>(
        &mut self,
        d: &D,
        t: f64,
        y: &Y,
        f: &Y,
        t_end: f64,
    ) -> Result<(f64, Y, Y), SimError>;
    /// Steps rejected so far by error control.
    fn rejected(&self) -> usize {
        0
    }
}

/// Fixed-step time keeping without drift: `t_n = t0 + n dt`, the last step
/// shortened to end exactly at `t_end`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FixedClock {
    t0: f64,
    dt: f64,
    n: u64,
}

impl FixedClock {
    pub fn new(t0: f64, dt: f64) -> Self {
        FixedClock { t0, dt, n: 0 }
    }

    /// End time of the next step (and advance the count).
    pub fn next(&mut self, t_end: f64) -> f64 {
        self.n += 1;
        let t1 = self.t0 + self.n as f64 * self.dt;
        if t1 >= t_end - END_SNAP_FRACTION * self.dt {
            t_end
        } else {
            t1
        }
    }
}

/// Renormalise the quaternion part of `y` in place.
#[inline]
pub(crate) fn renormalise(y: &mut Y) {
    use super::state::QUAT;
    let n = (y[QUAT] * y[QUAT]
        + y[QUAT + 1] * y[QUAT + 1]
        + y[QUAT + 2] * y[QUAT + 2]
        + y[QUAT + 3] * y[QUAT + 3])
        .sqrt();
    let inv = 1.0 / n;
    for v in &mut y[QUAT..QUAT + 4] {
        *v *= inv;
    }
}

/// Components a stepper integrates: all [`N`](super::state::N) for a rotating body, only
/// position and velocity otherwise (attitude and spin are then constant, so
/// the remaining components are copied unchanged).
pub(crate) const N_TRANSLATION: usize = 6;

/// `y + h * sum(c_j k_j)` over the given stages, for the first `L`
/// components (the rest copied from `y`).
#[inline(always)]
pub(crate) fn combine<const L: usize>(y: &Y, h: f64, terms: &[(f64, &Y)]) -> Y {
    let mut out = *y;
    for i in 0..L {
        let mut s = 0.0;
        for (c, k) in terms {
            s += c * k[i];
        }
        out[i] += h * s;
    }
    out
}
