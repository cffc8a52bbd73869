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

/// `Vtheta / Vmax` at `x = r/rc` (Eq. 3.1-3.3 with the flat part ending at
/// [`FLAT_END_OVER_RC`]).
pub fn v_theta_shape(x: f64) -> f64 {
    let x = x.abs();
    if x < 1.0 {
        x
    } else if x < FLAT_END_OVER_RC {
        1.0
    } else {
        OUTER_COEFFICIENT * x.powf(OUTER_EXPONENT)
    }
}

/// `d(x v(x))/dx` (right derivative at the kinks).
pub(super) fn x_v_slope(x: f64) -> f64 {
    if x < 1.0 {
        2.0 * x
    } else if x < FLAT_END_OVER_RC {
        1.0
    } else {
        OUTER_COEFFICIENT * (1.0 + OUTER_EXPONENT) * x.powf(OUTER_EXPONENT)
    }
}

/// `int_x^inf v(x')^2 / x' dx'`: the cyclostrophic pressure deficit over
/// `rho Vmax^2` at `x = r/rc`.
pub(super) fn pressure_deficit_shape(x: f64) -> f64 {
    let x = x.abs();
    let two_e = 2.0 * OUTER_EXPONENT;
    let a2 = OUTER_COEFFICIENT * OUTER_COEFFICIENT;
    let outer = |x: f64| a2 * x.powf(two_e) / -two_e;
    if x >= FLAT_END_OVER_RC {
        outer(x)
    } else if x >= 1.0 {
        (FLAT_END_OVER_RC / x).ln() + outer(FLAT_END_OVER_RC)
    } else {
        0.5 * (1.0 - x * x) + FLAT_END_OVER_RC.ln() + outer(FLAT_END_OVER_RC)
    }
}
