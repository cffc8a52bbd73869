//! Turbulent velocity perturbations (docs/design.md §11): Ornstein-Uhlenbeck
//! processes, seeded, stronger inside the vortex core.
//!
//! **Intensity** is the standard deviation of each velocity component as a
//! fraction of a reference speed that the caller passes with every query:
//! the local mean wind speed gives the usual turbulence intensity, a
//! constant such as `Vmax` gives a perturbation that does not vanish where
//! the mean wind does. The three components are independent and isotropic,
//! in vortex-frame axes.
//!
//! **Plugging into deterministic integrators.** [`TurbulentWind`] draws, once
//! per run, two unit-variance three-component OU paths (one with the inside
//! time scale, one with the outside one) on a fixed grid of ticks,
//! `tick = min(T_inside, T_outside) / TICKS_PER_TIME_SCALE`, over the run's
//! whole duration, and interpolates them linearly in time. A force model
//! then queries `perturbation_mps(t, r / rc, speed)`, which is a continuous,
//! deterministic function of `t` and position, so every integrator
//! (including the adaptive one and its rejected steps) sees one well-defined
//! wind. Linear interpolation between ticks lowers the variance slightly
//! between ticks (by a factor `(2 + ρ) / 3 ≈ 0.97` on average over a tick,
//! `ρ = exp(-1/TICKS_PER_TIME_SCALE)`); setting the adaptive `dt_max` to
//! [`TurbulentWind::tick_s`] keeps its steps from straddling many kinks.
//!
//! **Inside and outside.** The caller passes `r / rc`. Across
//! `1 ± CORE_BLEND_WIDTH / 2` the two paths are blended with weights
//! `cos(πs/2)`, `sin(πs/2)` (`s` a smoothstep of `r / rc`), whose squares sum
//! to one, so the blended path keeps unit variance, and the intensity blends
//! with `s` from inside to outside. Well inside rc the perturbation is the
//! inside process alone, well outside the outside process alone.

use super::ensemble::member_seed;
use super::SimError;
use crate::rng::Rng;
use crate::Vec3;

/// Turbulence ticks per (shorter) integral time scale.
pub const TICKS_PER_TIME_SCALE: f64 = 10.0;
/// Most ticks a [`TurbulentWind`] path may hold (memory guard).
pub const MAX_TURBULENCE_TICKS: usize = 10_000_000;
/// Width of the inside/outside blend around `r / rc = 1`, in units of `r / rc`.
pub const CORE_BLEND_WIDTH: f64 = 0.2;
/// Largest intensity accepted by [`TurbulenceSpec::validate`] (fraction).
pub const MAX_INTENSITY: f64 = 10.0;
/// Shortest integral time scale accepted by [`TurbulenceSpec::validate`], s
/// (0.1 ms: a hundred times shorter than the study's core rc / Vmax of
/// 0.04 s, and still only 1e7 ticks over a 100 s flight).
pub const MIN_TIME_SCALE_S: f64 = 1e-4;
/// Longest integral time scale accepted by [`TurbulenceSpec::validate`], s
/// (100 s: far longer than any laboratory flight, i.e. frozen turbulence).
pub const MAX_TIME_SCALE_S: f64 = 100.0;
/// Seed streams of the two paths of a [`TurbulentWind`].
const INSIDE_STREAM: usize = 0;
const OUTSIDE_STREAM: usize = 1;

/// Turbulence parameters inside and outside the core radius rc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurbulenceSpec {
    /// Component standard deviation inside rc, as a fraction of the
    /// reference speed (e.g. 0.2 = 20 %).
    pub intensity_inside: f64,
    /// Component standard deviation outside rc, fraction of the reference speed.
    pub intensity_outside: f64,
    /// Integral (correlation) time scale inside rc, s.
    pub time_scale_inside_s: f64,
    /// Integral time scale outside rc, s.
    pub time_scale_outside_s: f64,
}

impl TurbulenceSpec {
    /// Check the values; `Err(Config)` names the first bad one.
    pub fn validate(&self) -> Result<(), SimError> {
        for (what, v) in [
            (
                "turbulence intensity_inside (0 <= I <= 10)",
                self.intensity_inside,
            ),
            (
                "turbulence intensity_outside (0 <= I <= 10)",
                self.intensity_outside,
            ),
        ] {
            if !(v.is_finite() && (0.0..=MAX_INTENSITY).contains(&v)) {
                return Err(SimError::Config { what, value: v });
            }
        }
        for (what, v) in [
            (
                "turbulence time_scale_inside_s (1e-4 <= T <= 100 s)",
                self.time_scale_inside_s,
            ),
            (
                "turbulence time_scale_outside_s (1e-4 <= T <= 100 s)",
                self.time_scale_outside_s,
            ),
        ] {
            if !(MIN_TIME_SCALE_S..=MAX_TIME_SCALE_S).contains(&v) {
                return Err(SimError::Config { what, value: v });
            }
        }
        Ok(())
    }

    /// Blend parameter `s` in `[0, 1]`: 0 inside, 1 outside, a smoothstep
    /// across `1 ± CORE_BLEND_WIDTH / 2`.
    pub fn outside_fraction(r_over_rc: f64) -> f64 {
        let x = ((r_over_rc - (1.0 - 0.5 * CORE_BLEND_WIDTH)) / CORE_BLEND_WIDTH).clamp(0.0, 1.0);
        if x.is_nan() {
            return 1.0;
        }
        x * x * (3.0 - 2.0 * x)
    }

    /// Intensity at `r / rc` (blended across the core edge).
    pub fn intensity(&self, r_over_rc: f64) -> f64 {
        let s = Self::outside_fraction(r_over_rc);
        (1.0 - s) * self.intensity_inside + s * self.intensity_outside
    }
}

/// Three independent Ornstein-Uhlenbeck processes with standard deviation
/// `sigma` and time scale `T`, advanced by the exact discretisation
/// `u(t+dt) = u e^{-dt/T} + sigma sqrt(1 - e^{-2dt/T}) ξ`, started from the
/// stationary distribution.
#[derive(Debug, Clone)]
pub struct TurbulenceProcess {
    sigma: f64,
    time_scale_s: f64,
    u: Vec3,
    rng: Rng,
}

impl TurbulenceProcess {
    /// A process with component standard deviation `sigma` (any unit) and
    /// time scale `time_scale_s`, its stream fixed by `seed`.
    pub fn new(sigma: f64, time_scale_s: f64, seed: u64) -> Result<Self, SimError> {
        if !(sigma.is_finite() && sigma >= 0.0) {
            return Err(SimError::Config {
                what: "OU sigma (finite, >= 0)",
                value: sigma,
            });
        }
        if !(time_scale_s.is_finite() && time_scale_s > 0.0) {
            return Err(SimError::Config {
                what: "OU time scale (finite, > 0)",
                value: time_scale_s,
            });
        }
        let mut rng = Rng::seed_from(seed);
        let u = Vec3::new(
            sigma * rng.normal(),
            sigma * rng.normal(),
            sigma * rng.normal(),
        );
        Ok(TurbulenceProcess {
            sigma,
            time_scale_s,
            u,
            rng,
        })
    }

    /// Current value.
    pub fn value(&self) -> Vec3 {
        self.u
    }

    /// Component standard deviation.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Time scale, s.
    pub fn time_scale_s(&self) -> f64 {
        self.time_scale_s
    }

    /// Advance by `dt_s` (exact in distribution for any step) and return the
    /// new value; a step that is not positive and finite changes nothing.
    pub fn advance(&mut self, dt_s: f64) -> Vec3 {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return self.u;
        }
        let decay = (-dt_s / self.time_scale_s).exp();
        let kick = self.sigma * (1.0 - decay * decay).max(0.0).sqrt();
        for u in &mut self.u {
            *u = *u * decay + kick * self.rng.normal();
        }
        self.u
    }
}

/// A precomputed turbulence path for one run, queried by a force model.
#[derive(Debug, Clone)]
pub struct TurbulentWind {
    spec: TurbulenceSpec,
    t0: f64,
    tick_s: f64,
    inside: Vec<Vec3>,
    outside: Vec<Vec3>,
}

impl TurbulentWind {
    /// Draw the paths over `[t0, t0 + duration_s]` from `seed`.
    pub fn new(
        spec: &TurbulenceSpec,
        t0: f64,
        duration_s: f64,
        seed: u64,
    ) -> Result<Self, SimError> {
        spec.validate()?;
        if !t0.is_finite() {
            return Err(SimError::Config {
                what: "turbulence start time (finite)",
                value: t0,
            });
        }
        if !(duration_s.is_finite() && duration_s > 0.0) {
            return Err(SimError::Config {
                what: "turbulence duration (finite, > 0)",
                value: duration_s,
            });
        }
        let tick_s = spec.time_scale_inside_s.min(spec.time_scale_outside_s) / TICKS_PER_TIME_SCALE;
        let ticks_f = (duration_s / tick_s).ceil() + 2.0;
        if ticks_f > MAX_TURBULENCE_TICKS as f64 {
            return Err(SimError::Config {
                what: "turbulence ticks over the duration (<= 1e7; time scale too short?)",
                value: ticks_f,
            });
        }
        let ticks = ticks_f as usize;
        let path = |time_scale: f64, stream: usize| -> Result<Vec<Vec3>, SimError> {
            let mut p = TurbulenceProcess::new(1.0, time_scale, member_seed(seed, stream))?;
            let mut v = Vec::with_capacity(ticks);
            v.push(p.value());
            for _ in 1..ticks {
                v.push(p.advance(tick_s));
            }
            Ok(v)
        };
        Ok(TurbulentWind {
            spec: *spec,
            t0,
            tick_s,
            inside: path(spec.time_scale_inside_s, INSIDE_STREAM)?,
            outside: path(spec.time_scale_outside_s, OUTSIDE_STREAM)?,
        })
    }

    /// The parameters.
    pub fn spec(&self) -> &TurbulenceSpec {
        &self.spec
    }

    /// Tick spacing of the paths, s.
    pub fn tick_s(&self) -> f64 {
        self.tick_s
    }

    /// Number of ticks per path.
    pub fn ticks(&self) -> usize {
        self.inside.len()
    }

    fn lerp(path: &[Vec3], x: f64) -> Vec3 {
        let last = path.len().saturating_sub(1);
        if path.is_empty() {
            return Vec3::zeros();
        }
        if x.is_nan() || x <= 0.0 {
            return path[0];
        }
        let i = x.floor();
        if i >= last as f64 {
            return path[last];
        }
        let (i, f) = (i as usize, x - i);
        let (a, b) = (path[i], path[i + 1]);
        Vec3::new(
            a[0] + f * (b[0] - a[0]),
            a[1] + f * (b[1] - a[1]),
            a[2] + f * (b[2] - a[2]),
        )
    }

    /// The unit-variance inside path at `t` (held constant beyond its ends).
    pub fn unit_inside(&self, t: f64) -> Vec3 {
        Self::lerp(&self.inside, (t - self.t0) / self.tick_s)
    }

    /// The unit-variance outside path at `t`.
    pub fn unit_outside(&self, t: f64) -> Vec3 {
        Self::lerp(&self.outside, (t - self.t0) / self.tick_s)
    }

    /// The unit-variance blended perturbation at `t` and `r / rc`.
    pub fn unit(&self, t: f64, r_over_rc: f64) -> Vec3 {
        let s = TurbulenceSpec::outside_fraction(r_over_rc);
        let (sin, cos) = (0.5 * std::f64::consts::PI * s).sin_cos();
        let x = (t - self.t0) / self.tick_s;
        let (a, b) = (Self::lerp(&self.inside, x), Self::lerp(&self.outside, x));
        Vec3::new(
            cos * a[0] + sin * b[0],
            cos * a[1] + sin * b[1],
            cos * a[2] + sin * b[2],
        )
    }

    /// Velocity perturbation to add to the mean wind at time `t` and radius
    /// ratio `r / rc`, m/s: `intensity(r/rc) * reference_speed_mps * unit`.
    pub fn perturbation_mps(&self, t: f64, r_over_rc: f64, reference_speed_mps: f64) -> Vec3 {
        let k = self.spec.intensity(r_over_rc) * reference_speed_mps;
        let u = self.unit(t, r_over_rc);
        Vec3::new(k * u[0], k * u[1], k * u[2])
    }
}
