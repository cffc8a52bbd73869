//! Simple force models with known solutions.

use crate::sim::{simulate, Accel, Dynamics, RunConfig, SimError, State};
use crate::Vec3;

pub const G: f64 = 9.81;

/// Gravity plus linear drag `a = -g ẑ - k v`; point mass, floor at z = 0
/// when `floor`.
pub struct LinearDrag {
    pub k: f64,
    pub floor: bool,
}

impl Dynamics for LinearDrag {
    fn accelerations(&self, _t: f64, s: &State) -> Accel {
        let v = s.velocity_mps;
        Accel::linear(Vec3::new(
            -self.k * v[0],
            -self.k * v[1],
            -G - self.k * v[2],
        ))
    }
    fn ground_clearance(&self, s: &State) -> f64 {
        if self.floor {
            s.position_m[2]
        } else {
            f64::INFINITY
        }
    }
    fn rotates(&self) -> bool {
        false
    }
}

/// Closed form of [`LinearDrag`] from rest at height `h`: (z, vz).
pub fn linear_drag_fall(k: f64, h: f64, t: f64) -> (f64, f64) {
    let e = (-k * t).exp();
    (h - G / k * t + G / (k * k) * (1.0 - e), -G / k * (1.0 - e))
}

/// Gravity plus quadratic drag `a = -g ẑ - k |v| v`, no floor.
pub struct QuadDrag {
    pub k: f64,
}

impl Dynamics for QuadDrag {
    fn accelerations(&self, _t: f64, s: &State) -> Accel {
        let v = s.velocity_mps;
        let c = -self.k * v.norm();
        Accel::linear(Vec3::new(c * v[0], c * v[1], -G + c * v[2]))
    }
    fn ground_clearance(&self, _s: &State) -> f64 {
        f64::INFINITY
    }
    fn rotates(&self) -> bool {
        false
    }
}

/// Isotropic harmonic oscillator `a = -ω² x` (a circular orbit from
/// `x = (1, 0, 0)`, `v = (0, ω, 0)`), no floor.
pub struct Oscillator {
    pub omega: f64,
}

impl Dynamics for Oscillator {
    fn accelerations(&self, _t: f64, s: &State) -> Accel {
        let w2 = self.omega * self.omega;
        let x = s.position_m;
        Accel::linear(Vec3::new(-w2 * x[0], -w2 * x[1], -w2 * x[2]))
    }
    fn ground_clearance(&self, _s: &State) -> f64 {
        f64::INFINITY
    }
    fn rotates(&self) -> bool {
        false
    }
}

/// Start of the circular orbit of [`Oscillator`].
pub fn orbit_start(omega: f64) -> State {
    State {
        velocity_mps: Vec3::new(0.0, omega, 0.0),
        ..State::at_rest(Vec3::new(1.0, 0.0, 0.0))
    }
}

/// A body spinning with constant body angular acceleration, no forces.
pub struct Spin {
    pub alpha_body: Vec3,
    pub rotates: bool,
}

impl Dynamics for Spin {
    fn accelerations(&self, _t: f64, _s: &State) -> Accel {
        Accel {
            linear: Vec3::zeros(),
            angular_body: self.alpha_body,
        }
    }
    fn ground_clearance(&self, _s: &State) -> f64 {
        f64::INFINITY
    }
    fn rotates(&self) -> bool {
        self.rotates
    }
}

/// Free fall that returns NaN accelerations after `t_nan`.
pub struct NanAfter {
    pub t_nan: f64,
}

impl Dynamics for NanAfter {
    fn accelerations(&self, t: f64, _s: &State) -> Accel {
        if t > self.t_nan {
            Accel::linear(Vec3::new(f64::NAN, 0.0, -G))
        } else {
            Accel::linear(Vec3::new(0.0, 0.0, -G))
        }
    }
    fn ground_clearance(&self, s: &State) -> f64 {
        s.position_m[2]
    }
    fn rotates(&self) -> bool {
        false
    }
}

/// A constant horizontal acceleration `a` switched on at `t_on`; no floor.
pub struct Kick {
    pub a: f64,
    pub t_on: f64,
}

impl Dynamics for Kick {
    fn accelerations(&self, t: f64, _s: &State) -> Accel {
        Accel::linear(Vec3::new(
            if t >= self.t_on { self.a } else { 0.0 },
            0.0,
            0.0,
        ))
    }
    fn ground_clearance(&self, _s: &State) -> f64 {
        f64::INFINITY
    }
    fn rotates(&self) -> bool {
        false
    }
}

/// A sphere-like model: quadratic drag toward a Rankine-vortex swirl plus
/// gravity, floor at z = radius. Roughly the cost of a real force model
/// without tables.
pub struct SwirlSphere {
    pub k: f64,
    pub radius_m: f64,
    pub rc_m: f64,
    pub vmax_mps: f64,
}

impl SwirlSphere {
    pub fn lab() -> Self {
        SwirlSphere {
            k: 0.12,
            radius_m: 0.0127,
            rc_m: 0.4,
            vmax_mps: 9.7,
        }
    }
    pub fn wind(&self, x: Vec3) -> Vec3 {
        let r = x[0].hypot(x[1]);
        if r == 0.0 {
            return Vec3::zeros();
        }
        let vt = if r < self.rc_m {
            self.vmax_mps * r / self.rc_m
        } else {
            self.vmax_mps * (self.rc_m / r).powf(0.9)
        };
        Vec3::new(-vt * x[1] / r, vt * x[0] / r, 0.0)
    }
}

impl Dynamics for SwirlSphere {
    fn accelerations(&self, _t: f64, s: &State) -> Accel {
        let w = self.wind(s.position_m);
        let v = s.velocity_mps;
        let u = Vec3::new(w[0] - v[0], w[1] - v[1], w[2] - v[2]);
        let c = self.k * u.norm();
        Accel::linear(Vec3::new(c * u[0], c * u[1], c * u[2] - G))
    }
    fn ground_clearance(&self, s: &State) -> f64 {
        s.position_m[2] - self.radius_m
    }
    fn rotates(&self) -> bool {
        false
    }
}

/// Fly one ensemble member from rest at `start` and push its samples as
/// `(t, [radial location, radius, height])`.
pub fn fly_member<D: Dynamics + ?Sized>(
    d: &D,
    start: Vec3,
    cfg: &RunConfig,
    push: &mut dyn FnMut(f64, [f64; 3]),
) -> Result<(), SimError> {
    simulate(d, State::at_rest(start), 0.0, cfg, &mut |s| {
        let x = s.state.position_m;
        push(s.t_s, [x.norm(), x[0].hypot(x[1]), x[2]]);
    })?;
    Ok(())
}
