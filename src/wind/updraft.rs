//! The parametric parts of a vortex that any model can take
//! ([`super::params`]): a near-floor layer of Vtheta and an annular updraft
//! with the radial flow that feeds it (docs/design.md §14).
//!
//! * **Floor layer** of depth `d`: `Vtheta(r, z) -> Vtheta(r, z) (1 - exp(-z/d))`.
//!   Vtheta does not enter continuity of an axisymmetric flow, and the
//!   pressure stays the one impressed from above (as in a boundary layer).
//! * **Updraft** of peak speed `A`, annulus radius `rp`, half-width `w`,
//!   near-floor depth `d` and peak height `h`:
//!   `dVz = A a(r) g(z)`, with `a(r) = exp(-((r - rp)/w)^2)` and
//!   `g(z) = N (1 - exp(-z/d)) exp(-z/L)`, `L = d (exp(h/d) - 1)` so that
//!   `g` peaks at `z = h`, `N` so that `g(h) = 1`. Mass continuity then
//!   fixes the radial flow that feeds it:
//!   `dVr = -A g'(z) I(r) / r`, `I(r) = int_0^r s a(s) ds` (closed form in
//!   `erf`), inflow below the peak and outflow above; the sum
//!   `(1/r) d(r dVr)/dr + d(dVz)/dz` is zero. Its volume flux through the
//!   height of the peak is `2 pi A I(inf)`.
//!
//! In `add` mode both are added to the model's Vr and Vz, so a
//! continuity-consistent model stays so. In `replace` mode the model's Vz
//! is dropped and the updraft (with its radial feed) is used instead; the
//! model's own Vr then no longer satisfies continuity, which the run header
//! says. Left to callers: choosing the parameters.

use super::params::UpdraftMode;
use super::special::erf;
use super::{from_cylindrical, height_above_floor, to_cylindrical, WindField};
use crate::Vec3;
use std::f64::consts::PI;

/// Largest `h / d` an updraft accepts (`exp(h/d)` must stay finite).
pub const MAX_PEAK_OVER_DEPTH: f64 = 500.0;
/// Below this radius (m) the feed `I(r)/r` uses its small-`r` limit.
const AXIS_RADIUS_M: f64 = 1e-9;

/// The annular updraft (module docs for the formulas).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Updraft {
    /// Peak speed `A`, m/s.
    pub speed_mps: f64,
    /// Annulus radius `rp`, m.
    pub radius_m: f64,
    /// Half-width `w`, m.
    pub width_m: f64,
    /// Near-floor depth `d`, m.
    pub depth_m: f64,
    /// Peak height `h`, m.
    pub peak_m: f64,
    /// Decay length above the peak `L`, m.
    decay_m: f64,
    /// `N`.
    norm: f64,
}

impl Updraft {
    /// The updraft with these parameters (each finite, width, depth and
    /// peak > 0, `peak / depth <=` [`MAX_PEAK_OVER_DEPTH`]; the caller checks).
    pub fn new(speed_mps: f64, radius_m: f64, width_m: f64, depth_m: f64, peak_m: f64) -> Self {
        let decay_m = depth_m * (peak_m / depth_m).exp_m1();
        let at_peak = -(-peak_m / depth_m).exp_m1() * (-peak_m / decay_m).exp();
        Updraft {
            speed_mps,
            radius_m,
            width_m,
            depth_m,
            peak_m,
            decay_m,
            norm: 1.0 / at_peak,
        }
    }

    /// `a(r)`.
    fn annulus(&self, r: f64) -> f64 {
        let u = (r - self.radius_m) / self.width_m;
        (-u * u).exp()
    }

    /// `I(r) = int_0^r s a(s) ds`.
    fn annulus_moment(&self, r: f64) -> f64 {
        let (rp, w) = (self.radius_m, self.width_m);
        let (u0, u1) = (-rp / w, (r - rp) / w);
        w * rp * (PI.sqrt() / 2.0) * (erf(u1) - erf(u0))
            + 0.5 * w * w * ((-u0 * u0).exp() - (-u1 * u1).exp())
    }

    /// `(g(z), g'(z))` at `z >= 0`.
    fn profile(&self, z: f64) -> (f64, f64) {
        let e = (-z / self.depth_m).exp();
        let decay = (-z / self.decay_m).exp();
        let g = self.norm * (1.0 - e) * decay;
        let dg = self.norm * decay * (e / self.depth_m - (1.0 - e) / self.decay_m);
        (g, dg)
    }

    /// `(dVr, dVz)` at radius `r`, height `z` (the floor's value below it).
    pub fn radial_vertical(&self, r: f64, z: f64) -> (f64, f64) {
        let (g, dg) = self.profile(height_above_floor(z));
        let a = self.annulus(r);
        let feed = if r > AXIS_RADIUS_M {
            self.annulus_moment(r) / r
        } else {
            0.5 * self.annulus(0.0) * r
        };
        (-self.speed_mps * dg * feed, self.speed_mps * a * g)
    }

    /// Upward volume flux through the height of the peak, m^3/s.
    pub fn peak_flux_m3ps(&self) -> f64 {
        2.0 * PI * self.speed_mps * self.annulus_moment(f64::INFINITY)
    }
}

/// A model with a floor layer and/or an updraft (module docs).
#[derive(Debug)]
pub struct Tuned {
    inner: Box<dyn WindField>,
    /// Floor-layer depth of Vtheta, m (0: none).
    floor_layer_m: f64,
    updraft: Option<Updraft>,
    mode: UpdraftMode,
}

impl Tuned {
    /// `inner` with a floor layer of depth `floor_layer_m` (0: none) and an
    /// optional updraft combined by `mode`.
    pub fn new(
        inner: Box<dyn WindField>,
        floor_layer_m: f64,
        updraft: Option<Updraft>,
        mode: UpdraftMode,
    ) -> Self {
        Tuned {
            inner,
            floor_layer_m,
            updraft,
            mode,
        }
    }
}

impl WindField for Tuned {
    forward_wind_field!(inner: pressure, pressure_gradient, core_radius_m, centre_m);
    forward_wind_field!(inner: is_axisymmetric_steady, pressure_is_radial);

    fn velocity(&self, p: Vec3, t: f64) -> Vec3 {
        let c = to_cylindrical(p, self.inner.velocity(p, t));
        let (mut vr, mut vt, mut vz) = (c[0], c[1], c[2]);
        let z = height_above_floor(p[2]);
        if self.floor_layer_m > 0.0 {
            vt *= -(-z / self.floor_layer_m).exp_m1();
        }
        if self.mode == UpdraftMode::Replace {
            vz = 0.0;
        }
        if let Some(u) = &self.updraft {
            let r = p[0].hypot(p[1]);
            let (dvr, dvz) = u.radial_vertical(r, z);
            vr += dvr;
            vz += dvz;
        }
        from_cylindrical(p, vr, vt, vz)
    }

    fn describe(&self) -> Vec<String> {
        let mut lines = self.inner.describe();
        if self.floor_layer_m > 0.0 {
            lines.push(format!(
                "Vtheta floor layer: times 1 - exp(-z / {} m) (parameters.floor_layer_m)",
                self.floor_layer_m
            ));
        }
        if let Some(u) = &self.updraft {
            lines.push(format!(
                "updraft ({}): {} m/s peak on an annulus at r = {} m, half-width {} m, rising over {} m from the floor to its peak at z = {} m; \
                 fed by the radial flow continuity gives it; peak flux {:.2} m^3/s",
                match self.mode {
                    UpdraftMode::Add => "added to the model's Vz",
                    UpdraftMode::Replace => "replaces the model's Vz; the model's Vr then breaks continuity",
                },
                u.speed_mps,
                u.radius_m,
                u.width_m,
                u.depth_m,
                u.peak_m,
                u.peak_flux_m3ps()
            ));
        } else if self.mode == UpdraftMode::Replace {
            lines.push("Vz: zero (updraft_mode = \"replace\" with no updraft)".into());
        }
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn updraft() -> Updraft {
        Updraft::new(3.0, 0.35, 0.15, 0.04, 0.25)
    }

    #[test]
    fn profile_peaks_at_its_height_with_value_one() {
        let u = updraft();
        let (g, dg) = u.profile(0.25);
        assert_relative_eq!(g, 1.0, epsilon = 1e-12);
        assert!(dg.abs() < 1e-9, "{dg}");
        assert_eq!(u.profile(0.0).0, 0.0);
        assert!(u.profile(0.2).0 < 1.0 && u.profile(0.4).0 < 1.0);
    }

    #[test]
    fn moment_matches_quadrature() {
        let u = updraft();
        let n = 20000;
        let r = 0.8;
        let h = r / n as f64;
        let q: f64 = (0..n)
            .map(|k| {
                let s = (k as f64 + 0.5) * h;
                s * u.annulus(s) * h
            })
            .sum();
        assert_relative_eq!(u.annulus_moment(r), q, max_relative = 1e-7);
    }

    #[test]
    fn updraft_satisfies_continuity() {
        let u = updraft();
        let h = 1e-5;
        for &(r, z) in &[(0.1, 0.05), (0.35, 0.25), (0.6, 0.5), (0.02, 0.01)] {
            let rvr = |r: f64| r * u.radial_vertical(r, z).0;
            let div_r = (rvr(r + h) - rvr(r - h)) / (2.0 * h) / r;
            let dz = (u.radial_vertical(r, z + h).1 - u.radial_vertical(r, z - h).1) / (2.0 * h);
            assert!((div_r + dz).abs() < 1e-6, "r {r} z {z}: {div_r} + {dz}");
        }
    }

    #[test]
    fn flux_is_the_integral_of_vz_at_the_peak() {
        let u = updraft();
        let n = 40000;
        let h = 2.0 / n as f64;
        let q: f64 = (0..n)
            .map(|k| {
                let r = (k as f64 + 0.5) * h;
                2.0 * PI * r * u.radial_vertical(r, u.peak_m).1 * h
            })
            .sum();
        assert_relative_eq!(u.peak_flux_m3ps(), q, max_relative = 1e-6);
    }
}
