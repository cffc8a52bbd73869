//! A vortex whose centre moves over the floor at constant velocity.
//!
//! The centre is `c(t) = (x0 + vx t, y0 + vy t, 0)`. The wrapped field is the
//! wind relative to the moving vortex; the ground-relative wind at `p` is
//! that field at `p - c(t)` plus the translation velocity `(vx, vy, 0)`, and
//! the pressure is the wrapped pressure at `p - c(t)`. The simulator's
//! tornado was stationary (study section 3.1), so the default is no
//! translation.

use super::{ParamError, WindField};
use crate::Vec3;

/// Constant-velocity motion of a vortex centre over the floor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Translation {
    start_m: [f64; 2],
    velocity_mps: [f64; 2],
}

impl Translation {
    /// Centre at `start_m` (x, y in m) at `t = 0`, moving at `velocity_mps` (m/s).
    pub fn new(start_m: [f64; 2], velocity_mps: [f64; 2]) -> Result<Self, ParamError> {
        if start_m.iter().any(|v| !v.is_finite()) {
            return Err(ParamError::new(
                "translation.start_m",
                format!("{start_m:?}"),
                "must be finite",
            ));
        }
        if velocity_mps.iter().any(|v| !v.is_finite()) {
            return Err(ParamError::new(
                "translation.velocity_mps",
                format!("{velocity_mps:?}"),
                "must be finite",
            ));
        }
        use crate::wind::limits::{check_within, MAX_VORTEX_EXTENT_M, MAX_WIND_SPEED_MPS};
        for (i, &x) in start_m.iter().enumerate() {
            let at = (-MAX_VORTEX_EXTENT_M, MAX_VORTEX_EXTENT_M);
            check_within(&format!("translation.start_m[{i}]"), x, at, "m")?;
        }
        for (i, &v) in velocity_mps.iter().enumerate() {
            let speed = (-MAX_WIND_SPEED_MPS, MAX_WIND_SPEED_MPS);
            check_within(&format!("translation.velocity_mps[{i}]"), v, speed, "m/s")?;
        }
        Ok(Translation {
            start_m,
            velocity_mps,
        })
    }

    /// Centre position at time `t`, m (on the floor).
    pub fn centre(&self, t: f64) -> Vec3 {
        Vec3::new(
            self.start_m[0] + self.velocity_mps[0] * t,
            self.start_m[1] + self.velocity_mps[1] * t,
            0.0,
        )
    }

    /// Translation velocity `(vx, vy, 0)`, m/s.
    pub fn velocity(&self) -> Vec3 {
        Vec3::new(self.velocity_mps[0], self.velocity_mps[1], 0.0)
    }
}

/// A wind field carried along by a [`Translation`].
#[derive(Debug)]
pub struct Translating<W> {
    inner: W,
    motion: Translation,
}

impl<W: WindField> Translating<W> {
    /// `inner` (the vortex-relative field) moved by `motion`.
    pub fn new(inner: W, motion: Translation) -> Self {
        Translating { inner, motion }
    }

    /// The motion.
    pub fn motion(&self) -> Translation {
        self.motion
    }
}

impl<W: WindField> WindField for Translating<W> {
    fn velocity(&self, p: Vec3, t: f64) -> Vec3 {
        self.inner.velocity(p - self.motion.centre(t), t) + self.motion.velocity()
    }
    fn pressure(&self, p: Vec3, t: f64) -> f64 {
        self.inner.pressure(p - self.motion.centre(t), t)
    }
    fn pressure_gradient(&self, p: Vec3, t: f64) -> Vec3 {
        self.inner.pressure_gradient(p - self.motion.centre(t), t)
    }
    fn core_radius_m(&self) -> f64 {
        self.inner.core_radius_m()
    }
    fn centre_m(&self, t: f64) -> Vec3 {
        self.inner.centre_m(t) + self.motion.centre(t)
    }
    fn describe(&self) -> Vec<String> {
        let mut lines = self.inner.describe();
        lines.push(format!(
            "translation: centre at ({}, {}) m at t = 0, moving at ({}, {}) m/s; wind = vortex-relative wind at p - c(t) + translation velocity",
            self.motion.start_m[0], self.motion.start_m[1], self.motion.velocity_mps[0], self.motion.velocity_mps[1]
        ));
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::RankineVortex;
    use approx::assert_relative_eq;

    #[test]
    fn velocity_is_the_shifted_field_plus_the_motion() {
        let base = RankineVortex::new(0.4, 9.7, 2.0, 1.2).unwrap();
        let motion = Translation::new([0.5, -0.2], [1.5, 0.5]).unwrap();
        let moving = Translating::new(base.clone(), motion);
        for (p, t) in [
            (Vec3::new(0.3, 0.1, 0.2), 0.0),
            (Vec3::new(1.0, 1.0, 0.5), 2.0),
            (Vec3::new(-0.7, 0.4, 0.1), -1.3),
        ] {
            let c = Vec3::new(0.5 + 1.5 * t, -0.2 + 0.5 * t, 0.0);
            let want = base.velocity(p - c, t) + Vec3::new(1.5, 0.5, 0.0);
            let got = moving.velocity(p, t);
            for k in 0..3 {
                assert_relative_eq!(got[k], want[k], epsilon = 1e-12);
            }
            assert_relative_eq!(
                moving.pressure(p, t),
                base.pressure(p - c, t),
                epsilon = 1e-12
            );
            let g = moving.pressure_gradient(p, t);
            let gb = base.pressure_gradient(p - c, t);
            for k in 0..3 {
                assert_relative_eq!(g[k], gb[k], epsilon = 1e-12);
            }
            assert_eq!(moving.centre_m(t), c);
        }
        assert!(Translation::new([0.0, f64::NAN], [0.0, 0.0]).is_err());
        assert!(moving
            .describe()
            .last()
            .is_some_and(|l| l.starts_with("translation:")));
    }
}
