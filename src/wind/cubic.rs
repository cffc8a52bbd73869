//! The study's measured static-pressure fit for the Vane-5 vortex, Eq. 3.18:
//! `P(r) = 29.3 r^3 - 157.29 r^2 + 281.658 r - 176.81` (Pa, `r` in m),
//! constant with height, with its domain clamped.
//!
//! A fitted cubic only means something over the radii it was fitted to.
//! This one has no local maximum: its slope `P'(r)` dips to a minimum of
//! about 0.20 Pa/m at the inflection `r_i = 157.29 / (3 * 29.3) = 1.7894 m`
//! and then grows again, so past `r_i` the curve bends upward without
//! bound. `P` is therefore evaluated at `min(r, r_clamp)`, constant beyond:
//!
//! * for a general cubic, `r_clamp` is its first local maximum at `r > 0` if
//!   it has one;
//! * otherwise (the Eq. 3.18 case) its inflection point, if at `r > 0` with
//!   `a3 > 0` (where the slope is least);
//! * or the radius given as `pressure.cubic_clamp_m`, which overrides both.
//!
//! `P` must not decrease between the axis and `r_clamp`. The far-field value
//! `P(r_clamp)` (-8.57 Pa for Eq. 3.18) is not zero: the fit is relative to
//! some reference pressure, and a constant offset exerts no net force.
//! The gradient is analytic, zero beyond `r_clamp` and, by symmetry, on the axis.

use super::{ParamError, WindField};
use crate::Vec3;

/// Eq. 3.18 coefficients `[a3, a2, a1, a0]` (Pa/m^3, Pa/m^2, Pa/m, Pa).
pub const EQ_3_18: [f64; 4] = [29.3, -157.29, 281.658, -176.81];
/// Slope (Pa/m) by which `P` may dip below flat on `[0, r_clamp]` before a
/// cubic is rejected as decreasing (absorbs rounding at a local maximum).
const DECREASE_TOLERANCE_PA_PER_M: f64 = 1e-9;

/// How `r_clamp` was chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClampRule {
    /// The cubic's first local maximum at `r > 0`.
    LocalMaximum,
    /// Its inflection point (it has no local maximum).
    Inflection,
    /// Given by the user.
    Given,
}

/// A radial pressure cubic with a clamped domain (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct CubicPressure {
    coeffs: [f64; 4],
    r_clamp: f64,
    rule: ClampRule,
}

impl CubicPressure {
    /// Eq. 3.18 with its computed clamp.
    pub fn eq_3_18() -> Self {
        // The Eq. 3.18 coefficients pass validation: inflection at 1.7894 m.
        let [a3, a2, _, _] = EQ_3_18;
        CubicPressure {
            coeffs: EQ_3_18,
            r_clamp: -a2 / (3.0 * a3),
            rule: ClampRule::Inflection,
        }
    }

    /// A cubic `[a3, a2, a1, a0]` (Pa, `r` in m), with `clamp_m` overriding
    /// the computed clamp radius.
    pub fn new(coeffs: [f64; 4], clamp_m: Option<f64>) -> Result<Self, ParamError> {
        let key = "pressure.cubic";
        let text = format!("{coeffs:?}");
        if coeffs.iter().any(|c| !c.is_finite()) {
            return Err(ParamError::new(key, text, "coefficients must be finite"));
        }
        let [a3, a2, a1, _] = coeffs;
        let (r_clamp, rule) = match clamp_m {
            Some(r) if r.is_finite() && r > 0.0 => (r, ClampRule::Given),
            Some(r) => return Err(ParamError::new("pressure.cubic_clamp_m", r, "must be finite and > 0")),
            None => match first_local_max(a3, a2, a1) {
                Some(r) => (r, ClampRule::LocalMaximum),
                None if a3 > 0.0 && -a2 / (3.0 * a3) > 0.0 => (-a2 / (3.0 * a3), ClampRule::Inflection),
                None => {
                    return Err(ParamError::new(
                        key,
                        text,
                        "no local maximum or inflection at r > 0 to clamp at; set pressure.cubic_clamp_m",
                    ))
                }
            },
        };
        // Least slope on [0, r_clamp]: at an end or at the vertex of P'.
        let slope = |r: f64| 3.0 * a3 * r * r + 2.0 * a2 * r + a1;
        let mut least = slope(0.0).min(slope(r_clamp));
        if a3 != 0.0 {
            let v = -a2 / (3.0 * a3);
            if v > 0.0 && v < r_clamp {
                least = least.min(slope(v));
            }
        }
        if least < -DECREASE_TOLERANCE_PA_PER_M {
            return Err(ParamError::new(
                key,
                text,
                format!("pressure decreases somewhere between the axis and r_clamp = {r_clamp} m (least slope {least} Pa/m)"),
            ));
        }
        Ok(CubicPressure {
            coeffs,
            r_clamp,
            rule,
        })
    }

    /// Coefficients `[a3, a2, a1, a0]`.
    pub fn coefficients(&self) -> [f64; 4] {
        self.coeffs
    }

    /// The clamp radius, m.
    pub fn clamp_radius_m(&self) -> f64 {
        self.r_clamp
    }

    /// How the clamp radius was chosen.
    pub fn clamp_rule(&self) -> ClampRule {
        self.rule
    }

    /// `P` at radius `r` (m), Pa.
    pub fn at_radius(&self, r: f64) -> f64 {
        let r = r.abs().min(self.r_clamp);
        let [a3, a2, a1, a0] = self.coeffs;
        ((a3 * r + a2) * r + a1) * r + a0
    }

    /// `dP/dr` at radius `r` (m), Pa/m (0 at and beyond the clamp).
    pub fn slope_at_radius(&self, r: f64) -> f64 {
        let r = r.abs();
        if r >= self.r_clamp {
            return 0.0;
        }
        let [a3, a2, a1, _] = self.coeffs;
        (3.0 * a3 * r + 2.0 * a2) * r + a1
    }

    /// Pressure at point `p` in the vortex frame.
    pub fn at(&self, p: Vec3) -> f64 {
        self.at_radius((p[0] * p[0] + p[1] * p[1]).sqrt())
    }

    /// Gradient at point `p` in the vortex frame.
    pub fn gradient(&self, p: Vec3) -> Vec3 {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        if !(r > 0.0 && r.is_finite()) {
            return Vec3::zeros();
        }
        let k = self.slope_at_radius(r) / r;
        Vec3::new(k * p[0], k * p[1], 0.0)
    }

    /// One line describing the cubic, its clamp and far-field value.
    pub fn describe(&self) -> String {
        let [a3, a2, a1, a0] = self.coeffs;
        let why = match self.rule {
            ClampRule::LocalMaximum => "its first local maximum",
            ClampRule::Inflection => {
                "its inflection: the cubic has no local maximum and bends upward beyond"
            }
            ClampRule::Given => "given",
        };
        let eq = if self.coeffs == EQ_3_18 {
            " (Eq. 3.18, Vane 5)"
        } else {
            ""
        };
        let term = |c: f64, power: &str| {
            let sign = if c < 0.0 { " - " } else { " + " };
            format!("{sign}{}{power}", c.abs())
        };
        let poly = format!(
            "{a3} r^3{}{}{}",
            term(a2, " r^2"),
            term(a1, " r"),
            term(a0, "")
        );
        format!(
            "pressure: cubic P(r) = {poly} Pa{eq}, r clamped to [0, {:.4} m] ({why}), \
             far-field value {:.3} Pa (gauge offset, no force); constant with height",
            self.r_clamp,
            self.at_radius(self.r_clamp)
        )
    }
}

/// First `r > 0` where `P' = 3 a3 r^2 + 2 a2 r + a1` changes from positive
/// to negative.
fn first_local_max(a3: f64, a2: f64, a1: f64) -> Option<f64> {
    let candidates: Vec<f64> = if a3 == 0.0 {
        if a2 < 0.0 {
            vec![-a1 / (2.0 * a2)]
        } else {
            vec![]
        }
    } else {
        let disc = 4.0 * a2 * a2 - 12.0 * a3 * a1;
        if disc <= 0.0 {
            vec![]
        } else {
            let s = disc.sqrt();
            vec![(-2.0 * a2 - s) / (6.0 * a3), (-2.0 * a2 + s) / (6.0 * a3)]
        }
    };
    candidates
        .into_iter()
        .filter(|&r| r > 0.0 && r.is_finite() && 6.0 * a3 * r + 2.0 * a2 < 0.0)
        .fold(None, |best: Option<f64>, r| {
            Some(best.map_or(r, |b| b.min(r)))
        })
}

/// A wind field whose pressure is replaced by a [`CubicPressure`] (velocity
/// untouched). Built by [`super::VortexConfig::build`] for `pressure.model = "cubic"`.
#[derive(Debug)]
pub struct WithCubicPressure<W> {
    inner: W,
    cubic: CubicPressure,
}

impl<W: WindField> WithCubicPressure<W> {
    /// `inner` with its pressure replaced by `cubic`.
    pub fn new(inner: W, cubic: CubicPressure) -> Self {
        WithCubicPressure { inner, cubic }
    }
}

impl<W: WindField> WindField for WithCubicPressure<W> {
    forward_wind_field!(inner: velocity, core_radius_m, centre_m, is_axisymmetric_steady);
    fn pressure(&self, p: Vec3, _t: f64) -> f64 {
        self.cubic.at(p)
    }
    fn pressure_gradient(&self, p: Vec3, _t: f64) -> Vec3 {
        self.cubic.gradient(p)
    }
    fn describe(&self) -> Vec<String> {
        let mut lines: Vec<String> = self
            .inner
            .describe()
            .into_iter()
            .filter(|l| !l.starts_with("pressure:"))
            .collect();
        lines.push(self.cubic.describe());
        lines
    }
    fn pressure_is_radial(&self) -> bool {
        // The cubic is a function of the distance from the axis only.
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::checks::assert_gradient_matches_difference;
    use crate::wind::uniform::still_air;
    use approx::assert_relative_eq;

    #[test]
    fn eq_3_18_value_and_clamp() {
        let c = CubicPressure::new(EQ_3_18, None).unwrap();
        assert_eq!(c, CubicPressure::eq_3_18());
        assert_eq!(c.clamp_rule(), ClampRule::Inflection);
        assert_relative_eq!(c.clamp_radius_m(), 157.29 / 87.9, max_relative = 1e-15);
        // Eq. 3.18 at r = 0.5 m: 29.3/8 - 157.29/4 + 281.658/2 - 176.81.
        assert_relative_eq!(
            c.at_radius(0.5),
            3.6625 - 39.3225 + 140.829 - 176.81,
            max_relative = 1e-14
        );
        assert_relative_eq!(c.at_radius(0.5), -71.641, max_relative = 1e-12);
        assert_relative_eq!(c.at_radius(0.0), -176.81);
        assert_relative_eq!(c.at_radius(2.5), c.at_radius(c.clamp_radius_m()));
    }

    #[test]
    fn eq_3_18_is_monotone_on_0_to_3_m() {
        let c = CubicPressure::eq_3_18();
        let mut prev = c.at_radius(0.0);
        for i in 1..=3000 {
            let p = c.at_radius(i as f64 * 1e-3);
            assert!(p >= prev, "decreases at r = {} mm", i);
            prev = p;
        }
    }

    #[test]
    fn clamp_rules_for_other_cubics() {
        // P' = 3 (r - 1)(r - 2): local maximum at r = 1.
        let c = CubicPressure::new([1.0, -4.5, 6.0, -10.0], None).unwrap();
        assert_eq!(c.clamp_rule(), ClampRule::LocalMaximum);
        assert_relative_eq!(c.clamp_radius_m(), 1.0, max_relative = 1e-12);
        let g = CubicPressure::new(EQ_3_18, Some(1.0)).unwrap();
        assert_eq!(g.clamp_rule(), ClampRule::Given);
        assert!(CubicPressure::new([0.0, 0.0, -1.0, 0.0], Some(1.0)).is_err());
        assert!(CubicPressure::new([0.0, 1.0, 1.0, 0.0], None).is_err());
        assert!(CubicPressure::new([f64::NAN, 1.0, 1.0, 0.0], None).is_err());
        assert!(CubicPressure::new(EQ_3_18, Some(-1.0)).is_err());
    }

    #[test]
    fn gradient_is_analytic() {
        let c = CubicPressure::eq_3_18();
        let w = WithCubicPressure::new(still_air(), c.clone());
        let points = [[0.3, 0.4, 0.1], [-1.0, 0.2, 1.0], [2.0, 1.0, 0.0]];
        assert_gradient_matches_difference(&w, &points, 1e-5);
        assert_eq!(c.gradient(Vec3::new(0.0, 0.0, 1.0)), Vec3::zeros());
    }
}
