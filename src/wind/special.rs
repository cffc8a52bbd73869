//! Special functions the wind models need: the error function pair
//! [`erf`]/[`erfc`] (the radial-velocity profiles of Eq. 3.4) and the
//! exponential integral [`e1`] (the Burgers-Rott cyclostrophic pressure).
//!
//! * `erf` and `erfc` are the `libm` crate's (a port of the FreeBSD/musl
//!   routines, accurate to about one unit in the last place, `erfc` also in
//!   relative terms far into its tail). They are re-exported here so the wind
//!   models have one place to take them from.
//! * `E1` is written out, because no permissively licensed crate the project
//!   uses provides it: its power series for `x <= E1_SERIES_LIMIT` and its
//!   continued fraction (modified Lentz) above, to about 1e-15 relative (the
//!   tests check 1e-13 against reference values). [`e1_minus_e1_double`]
//!   gives `E1(s) - E1(2 s)` without the cancellation of the two logarithms
//!   at small `s`.
//!
//! These run only while a field is built (tables, constants), never per
//! [`super::WindField::velocity`] call, so `E1` favours accuracy and
//! simplicity over speed. Callers choose the arguments (the scaling of `z`
//! or `r` by the core radius) and handle the physical meaning of NaN.

pub use libm::{erf, erfc};

/// Below or at this `x` the exponential integral uses its power series.
pub const E1_SERIES_LIMIT: f64 = 1.0;
/// Relative size of the last term (or continued-fraction update) at which the
/// series and continued fractions stop.
const SERIES_TOLERANCE: f64 = 1e-17;
/// Iteration cap of every series and continued fraction here (never reached
/// for finite arguments; it only bounds the work for pathological input).
const MAX_ITERATIONS: usize = 2000;
/// Tiny number that keeps the modified Lentz recursion away from 0/0.
const LENTZ_TINY: f64 = 1e-300;
/// Euler-Mascheroni constant.
const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// The exponential integral `E1(x) = int_x^inf exp(-t)/t dt` for `x > 0`
/// (`+inf` at 0, NaN for negative or NaN `x`).
pub fn e1(x: f64) -> f64 {
    if x.is_nan() || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 {
        return f64::INFINITY;
    }
    if x <= E1_SERIES_LIMIT {
        -EULER_GAMMA - x.ln() + e1_series_tail(x)
    } else {
        e1_fraction(x)
    }
}

/// `sum_{k>=1} (-1)^(k+1) x^k / (k k!)`, the non-logarithmic part of `E1`.
fn e1_series_tail(x: f64) -> f64 {
    let mut power = 1.0; // (-1)^(k+1) x^k / k!
    let mut sum = 0.0;
    for k in 1..MAX_ITERATIONS {
        power *= if k == 1 { x } else { -x / k as f64 };
        let term = power / k as f64;
        sum += term;
        if term.abs() <= sum.abs() * SERIES_TOLERANCE {
            break;
        }
    }
    sum
}

/// `E1(x)` for `x > E1_SERIES_LIMIT`: `exp(-x) / (x + 1 - 1/(x + 3 - 4/(x + 5 - ...)))`.
fn e1_fraction(x: f64) -> f64 {
    if x.is_infinite() {
        return 0.0;
    }
    let mut b = x + 1.0;
    let mut c = 1.0 / LENTZ_TINY;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..MAX_ITERATIONS {
        let an = -((i * i) as f64);
        b += 2.0;
        d = 1.0 / (an * d + b);
        c = b + an / c;
        let delta = c * d;
        h *= delta;
        if (delta - 1.0).abs() < SERIES_TOLERANCE {
            break;
        }
    }
    h * (-x).exp()
}

/// `E1(s) - E1(2 s)` for `s > 0`, without the cancellation of the two
/// logarithms at small `s` (it tends to `ln 2` as `s -> 0`).
pub fn e1_minus_e1_double(s: f64) -> f64 {
    if s.is_nan() || s < 0.0 {
        return f64::NAN;
    }
    if 2.0 * s <= 2.0 * E1_SERIES_LIMIT {
        // ln 2 + sum_k (-1)^k (2^k - 1) s^k / (k k!)
        let mut sk_over_fact = 1.0; // s^k / k!
        let mut two_k = 1.0;
        let mut sum = 0.0;
        for k in 1..MAX_ITERATIONS {
            sk_over_fact *= s / k as f64;
            two_k *= 2.0;
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let term = sign * (two_k - 1.0) * sk_over_fact / k as f64;
            sum += term;
            if term.abs() <= SERIES_TOLERANCE * (std::f64::consts::LN_2 + sum.abs()) {
                break;
            }
        }
        std::f64::consts::LN_2 + sum
    } else {
        e1(s) - e1(2.0 * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn erf_matches_reference_values() {
        let cases = [
            (0.1, 0.1124629160182849),
            (0.5, 0.5204998778130465),
            (1.0, 0.8427007929497149),
            (2.0, 0.9953222650189527),
            (3.0, 0.9999779095030014),
        ];
        for (x, want) in cases {
            assert_relative_eq!(erf(x), want, max_relative = 1e-14);
            assert_relative_eq!(erf(-x), -want, max_relative = 1e-14);
        }
        assert_eq!(erf(0.0), 0.0);
        assert_eq!(erf(f64::INFINITY), 1.0);
        assert!(erf(f64::NAN).is_nan());
    }

    #[test]
    fn erfc_is_accurate_in_the_tail() {
        let cases = [
            (0.5, 0.4795001221869535),
            (1.0, 0.15729920705028513),
            (1.999, 0.004698443348629488),
            (1.5, 0.033894853524689274),
            (2.0, 0.004677734981047265),
            (3.0, 2.2090496998585438e-05),
            (5.0, 1.5374597944280351e-12),
            (10.0, 2.088487583762545e-45),
        ];
        for (x, want) in cases {
            assert_relative_eq!(erfc(x), want, max_relative = 1e-13);
        }
        assert_relative_eq!(erfc(-1.0), 2.0 - 0.15729920705028513, max_relative = 1e-15);
        assert_eq!(erfc(40.0), 0.0);
    }

    #[test]
    fn erf_and_erfc_are_complementary_and_smooth() {
        for x in [-2.5, -0.84375, -0.3, 0.0, 0.3, 0.84375, 1.25, 2.857, 6.0] {
            assert_relative_eq!(erf(x) + erfc(x), 1.0, max_relative = 1e-15);
        }
        // No step where the library switches between its approximations.
        for x in [0.84375, 1.25, 1.0 / 0.35, 6.0] {
            assert_relative_eq!(erfc(x - 1e-12), erfc(x), max_relative = 1e-10);
        }
    }

    #[test]
    fn e1_matches_reference_values() {
        let cases = [
            (0.01, 4.037_929_576_538_114),
            (0.5, 0.559_773_594_776_160_8),
            (1.0, 0.219_383_934_395_520_3),
            (2.0, 0.048_900_510_708_061_12),
            (5.0, 0.001_148_295_591_275_325_7),
            (20.0, 9.835_525_290_649_882e-11),
        ];
        for (x, want) in cases {
            assert_relative_eq!(e1(x), want, max_relative = 1e-13);
        }
        assert!(e1(-1.0).is_nan());
    }

    #[test]
    fn e1_difference_is_stable_and_continuous() {
        assert_relative_eq!(
            e1_minus_e1_double(1e-12),
            std::f64::consts::LN_2,
            max_relative = 1e-11
        );
        for s in [0.3, 0.999_999, 1.0, 1.000_001, 3.0] {
            assert_relative_eq!(
                e1_minus_e1_double(s),
                e1(s) - e1(2.0 * s),
                max_relative = 1e-12
            );
        }
    }
}
