//! Tangential velocity of the study's vortex, Eq. 3.1-3.3, and the
//! cyclostrophic pressure it implies.
//!
//! With `x = r/rc` and `v(x) = Vtheta/Vmax`: `v = x` for `x < 1`, `v = 1` up
//! to [`FLAT_END_OVER_RC`], `v = 1.2 x^-0.9` beyond (Eq. 3.3); constant with
//! height. The flat part ends where the power law equals 1 (the printed
//! 1.224, [`FLAT_END_PRINTED_OVER_RC`], would leave a 0.04 % step). The
//! pressure deficit `int_x^inf v^2 / x' dx'` is in closed form per segment.
//!
//! Left to callers: scaling by `Vmax`, `rc` and `rho`, and the direction of
//! the swirl (counter-clockwise positive).

/// The end of the flat part of Vtheta as printed (Eq. 3.2), `r/rc`.
pub const FLAT_END_PRINTED_OVER_RC: f64 = 1.224;
/// Coefficient of the outer power law, Eq. 3.3.
pub const OUTER_COEFFICIENT: f64 = 1.2;
/// Exponent of the outer power law, Eq. 3.3.
pub const OUTER_EXPONENT: f64 = -0.9;
/// End of the flat part used here, `r/rc`: where `1.2 x^-0.9 = 1`, i.e.
/// `1.2^(1/0.9)` (the printed 1.224 rounded it).
pub const FLAT_END_OVER_RC: f64 = 1.224_557_442_812_217_7;

/// Smallest outer decay exponent a tangential shape accepts (a flatter
/// outer profile than `x^-0.1` is no longer a decaying vortex).
pub const MIN_DECAY_EXPONENT: f64 = 0.1;
/// Largest outer decay exponent (steeper than `x^-3` is not a vortex's
/// outer flow).
pub const MAX_DECAY_EXPONENT: f64 = 3.0;

/// The shape `v(x) = Vtheta / Vmax` of Eq. 3.1-3.3 with a free outer decay
/// exponent `b`: `v = x` inside the core, 1 up to the flat end
/// `x_f = 1.2^(1/b)`, `1.2 x^-b` beyond. The study's fit is `b = 0.9`
/// ([`TangentialShape::EQ_3_3`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentialShape {
    /// The exponent of the power law, `-b` (negative).
    exponent: f64,
    /// End of the flat part, `1.2^(1/b)`.
    flat_end: f64,
}

impl TangentialShape {
    /// Eq. 3.3 as printed: `b = 0.9`.
    pub const EQ_3_3: TangentialShape = TangentialShape {
        exponent: OUTER_EXPONENT,
        flat_end: FLAT_END_OVER_RC,
    };

    /// The shape with outer decay exponent `b` (`v = 1.2 x^-b` beyond the
    /// flat part), `None` outside [`MIN_DECAY_EXPONENT`]..=[`MAX_DECAY_EXPONENT`].
    pub fn with_decay_exponent(b: f64) -> Option<Self> {
        if !(MIN_DECAY_EXPONENT..=MAX_DECAY_EXPONENT).contains(&b) {
            return None;
        }
        if -b == OUTER_EXPONENT {
            return Some(Self::EQ_3_3);
        }
        Some(TangentialShape {
            exponent: -b,
            flat_end: OUTER_COEFFICIENT.powf(1.0 / b),
        })
    }

    /// The outer decay exponent `b`.
    pub fn decay_exponent(&self) -> f64 {
        -self.exponent
    }

    /// End of the flat part, `r/rc`.
    pub fn flat_end(&self) -> f64 {
        self.flat_end
    }

    /// `Vtheta / Vmax` at `x = r/rc`.
    pub fn v(&self, x: f64) -> f64 {
        let x = x.abs();
        if x < 1.0 {
            x
        } else if x < self.flat_end {
            1.0
        } else {
            OUTER_COEFFICIENT * x.powf(self.exponent)
        }
    }

    /// `d(x v(x))/dx` (right derivative at the kinks).
    pub(super) fn x_v_slope(&self, x: f64) -> f64 {
        if x < 1.0 {
            2.0 * x
        } else if x < self.flat_end {
            1.0
        } else {
            OUTER_COEFFICIENT * (1.0 + self.exponent) * x.powf(self.exponent)
        }
    }

    /// `d(x v(x))/dx` beyond the flat end, from `v = v(x)` (no power).
    pub(super) fn x_v_slope_outer(&self, v: f64) -> f64 {
        (1.0 + self.exponent) * v
    }

    /// `int_x^inf v(x')^2 / x' dx'`: the cyclostrophic pressure deficit over
    /// `rho Vmax^2` at `x = r/rc`.
    pub(super) fn pressure_deficit(&self, x: f64) -> f64 {
        let x = x.abs();
        let two_e = 2.0 * self.exponent;
        let a2 = OUTER_COEFFICIENT * OUTER_COEFFICIENT;
        let outer = |x: f64| a2 * x.powf(two_e) / -two_e;
        let xf = self.flat_end;
        if x >= xf {
            outer(x)
        } else if x >= 1.0 {
            (xf / x).ln() + outer(xf)
        } else {
            0.5 * (1.0 - x * x) + xf.ln() + outer(xf)
        }
    }
}

/// `Vtheta / Vmax` at `x = r/rc` (Eq. 3.1-3.3 with the flat part ending at
/// [`FLAT_END_OVER_RC`]).
pub fn v_theta_shape(x: f64) -> f64 {
    TangentialShape::EQ_3_3.v(x)
}
