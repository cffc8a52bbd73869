//! Special functions the wind models need: the error function pair
//! [`erf`]/[`erfc`] (the radial-velocity profiles of Eq. 3.4) and the
//! exponential integral [`e1`] (the Burgers-Rott cyclostrophic pressure).
//!
//! All are written out here and evaluated to about 1e-15 relative accuracy
//! (the tests check 1e-13 against reference values, and `erf`/`erfc`
//! against the `libm` crate's to 1e-14). They run only while a field is
//! built (tables, constants), never per [`super::WindField::velocity`] call,
//! so they favour accuracy and simplicity over speed:
//!
//! * `erf` for `|x| < ERF_SERIES_LIMIT` (0.5) by the all-positive series
//!   `erf x = 2/sqrt(pi) exp(-x^2) sum_k (2x^2)^k x / (1*3*...*(2k+1))`
//!   (no cancellation), and `erfc = 1 - erf` there (>= 0.48, so no loss);
//! * `erfc` for `|x| >= ERF_SERIES_LIMIT` by Laplace's continued fraction
//!   `erfc x = exp(-x^2)/sqrt(pi) / (x + (1/2)/(x + 1/(x + (3/2)/(x + ...))))`,
//!   evaluated with the modified Lentz method (some 700 terms at 0.5, 60 at
//!   2), accurate in relative terms far into the tail; `erf = 1 - erfc`;
//! * `E1(x)` by its power series for `x <= E1_SERIES_LIMIT` and by its
//!   continued fraction above. No permissively licensed crate the project
//!   uses provides `E1`.
//!
//! Why `erf`/`erfc` are not simply `libm::erf`/`libm::erfc`: the two agree
//! to about 7e-15 relative, but not bit for bit (in about half of all
//! arguments). The study's vortex builds its height tables from `erfc`, and
//! a last-digit change there moves the adaptive integrator's accept/reject
//! decisions, so simulated paths shift at the 1e-6 m level and the seeded
//! ensemble bands and the demo report change in their printed digits.
//! Swapping in `libm` is a one-line change (`pub use libm::{erf, erfc};`)
//! for the day those outputs are regenerated on purpose.
//!
//! Callers choose the arguments (the scaling of `z` or `r` by the core
//! radius) and handle the physical meaning of NaN.

/// Below this `|x|` the error function uses its power series; from it on the
/// complementary function uses the continued fraction.
pub const ERF_SERIES_LIMIT: f64 = 0.5;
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
/// `2 / sqrt(pi)`.
const TWO_OVER_SQRT_PI: f64 = std::f64::consts::FRAC_2_SQRT_PI;
/// `1 / sqrt(pi)`.
const ONE_OVER_SQRT_PI: f64 = std::f64::consts::FRAC_2_SQRT_PI * 0.5;
/// Euler-Mascheroni constant.
const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;
/// `erfc` of arguments above this is below the smallest normal `f64`.
const ERFC_UNDERFLOW: f64 = 27.0;

/// The error function `erf(x) = 2/sqrt(pi) * int_0^x exp(-t^2) dt`.
/// NaN in, NaN out.
pub fn erf(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let a = x.abs();
    let v = if a < ERF_SERIES_LIMIT {
        erf_series(a)
    } else {
        1.0 - erfc_fraction(a)
    };
    v.copysign(x)
}

/// The complementary error function `erfc(x) = 1 - erf(x)`, accurate in
/// relative terms also where it is tiny (large `x`). NaN in, NaN out.
pub fn erfc(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let a = x.abs();
    let upper = if a < ERF_SERIES_LIMIT {
        1.0 - erf_series(a)
    } else {
        erfc_fraction(a)
    };
    if x < 0.0 {
        2.0 - upper
    } else {
        upper
    }
}

/// `erf(a)` for `0 <= a < ERF_SERIES_LIMIT` by the all-positive series.
fn erf_series(a: f64) -> f64 {
    let two_a2 = 2.0 * a * a;
    let mut term = a;
    let mut sum = a;
    for k in 1..MAX_ITERATIONS {
        term *= two_a2 / (2 * k + 1) as f64;
        sum += term;
        if term <= sum * SERIES_TOLERANCE {
            break;
        }
    }
    TWO_OVER_SQRT_PI * (-a * a).exp() * sum
}

/// `erfc(a)` for `a >= ERF_SERIES_LIMIT` by Laplace's continued fraction
/// `1/(a + (1/2)/(a + (2/2)/(a + (3/2)/(a + ...))))`, modified Lentz.
fn erfc_fraction(a: f64) -> f64 {
    if a.is_infinite() || a > ERFC_UNDERFLOW {
        return 0.0;
    }
    // f = b0 + a1/(b1 + a2/(b2 + ...)) with b_k = a, a_k = k/2.
    let mut f = a;
    let mut c = a;
    let mut d = 0.0;
    for k in 1..MAX_ITERATIONS {
        let ak = k as f64 * 0.5;
        d = a + ak * d;
        if d.abs() < LENTZ_TINY {
            d = LENTZ_TINY;
        }
        c = a + ak / c;
        if c.abs() < LENTZ_TINY {
            c = LENTZ_TINY;
        }
        d = 1.0 / d;
        let delta = c * d;
        f *= delta;
        if (delta - 1.0).abs() < SERIES_TOLERANCE {
            break;
        }
    }
    ONE_OVER_SQRT_PI * (-a * a).exp() / f
}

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
    fn erf_and_erfc_agree_with_libm() {
        let mut x = -6.0;
        while x < 27.0 {
            assert_relative_eq!(erf(x), libm::erf(x), max_relative = 1e-14);
            assert_relative_eq!(erfc(x), libm::erfc(x), max_relative = 1e-14);
            x += 0.013_7;
        }
    }

    #[test]
    fn erf_is_smooth_across_the_method_switch() {
        let below = erfc(ERF_SERIES_LIMIT - 1e-12);
        let above = erfc(ERF_SERIES_LIMIT);
        assert_relative_eq!(below, above, max_relative = 1e-11);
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
