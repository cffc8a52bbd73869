//! Interpolation shared by the wind, aerodynamic and simulation tables: the
//! cubic Hermite basis (value and slope), the bracket lookup on a sorted
//! axis, and linear and bilinear interpolation.
//!
//! * **Cubic Hermite.** On a cell of width `h` with end values `p0`, `p1` and
//!   end slopes `d0`, `d1`, the cubic at `t in [0, 1]` is
//!   `h00 p0 + h10 h d0 + h01 p1 + h11 h d1` with the basis
//!   `h00 = 2t^3 - 3t^2 + 1`, `h10 = t^3 - 2t^2 + t`, `h01 = -2t^3 + 3t^2`,
//!   `h11 = t^3 - t^2` ([`eval_hermite_basis`], [`interpolate_hermite`]).
//!   It is exact on cubics. Its derivative in `t` uses
//!   [`eval_hermite_basis_slope`] (divide by `h` for the slope in `x`). Used for
//!   the study's radial stations and height tables (Eq. 3.4, section 3.1),
//!   dense output of the integrators and the simulated path of a comparison.
//! * **Bracket.** [`find_bracket`] maps `x` to the cell `i` of a sorted axis
//!   with `axis[i] <= x <= axis[i + 1]` and the fraction `t` in it, clamped to
//!   the axis ends; NaN lands on the first node.
//! * **Linear and bilinear.** [`interpolate_linear`] is `a + t (b - a)`;
//!   [`interpolate_bilinear`] does it along the second axis, then the first.
//!
//! Left to callers: checking that axes are sorted and long enough (at least
//! two nodes), what to do outside a table other than clamping, and any
//! transform of the axis (e.g. `log10 Re`, `sqrt z`).

/// Cubic Hermite basis `[h00, h10, h01, h11]` at `t` in [0, 1].
#[inline]
pub fn eval_hermite_basis(t: f64) -> [f64; 4] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        2.0 * t3 - 3.0 * t2 + 1.0,
        t3 - 2.0 * t2 + t,
        -2.0 * t3 + 3.0 * t2,
        t3 - t2,
    ]
}

/// Derivatives of the cubic Hermite basis with respect to `t`.
#[inline]
pub fn eval_hermite_basis_slope(t: f64) -> [f64; 4] {
    let t2 = t * t;
    [
        6.0 * t2 - 6.0 * t,
        3.0 * t2 - 4.0 * t + 1.0,
        -6.0 * t2 + 6.0 * t,
        3.0 * t2 - 2.0 * t,
    ]
}

/// `w[0] p0 + w[1] h d0 + w[2] p1 + w[3] h d1`: the Hermite cubic through
/// `(p0, d0)` and `(p1, d1)` on a cell of width `h`, with the basis `w` from
/// [`eval_hermite_basis`] (its value) or [`eval_hermite_basis_slope`] (`h`
/// times its slope). Pass `h = 1` for slopes already scaled by the width.
#[inline]
pub fn interpolate_hermite(w: [f64; 4], p0: f64, d0: f64, p1: f64, d1: f64, h: f64) -> f64 {
    w[0] * p0 + w[1] * h * d0 + w[2] * p1 + w[3] * h * d1
}

/// Cell `i` (`axis[i] <= x <= axis[i + 1]`) and the fraction `t` of `x` in
/// it, clamped to the axis: `(0, 0)` at or below the first node (and for NaN
/// or an axis of fewer than two nodes), `(n - 2, 1)` at or beyond the last.
/// `axis` must increase.
#[inline]
pub fn find_bracket(axis: &[f64], x: f64) -> (usize, f64) {
    let n = axis.len();
    if n < 2 || x.is_nan() || x <= axis[0] {
        return (0, 0.0);
    }
    if x >= axis[n - 1] {
        return (n - 2, 1.0);
    }
    let i = axis
        .partition_point(|&a| a <= x)
        .saturating_sub(1)
        .min(n - 2);
    (i, (x - axis[i]) / (axis[i + 1] - axis[i]))
}

/// `a + t (b - a)`.
#[inline]
pub fn interpolate_linear(a: f64, b: f64, t: f64) -> f64 {
    a + t * (b - a)
}

/// Bilinear interpolation of the corners `v[i][j]` (first axis `i`, second
/// `j`) at fractions `t0` along the first axis and `t1` along the second:
/// linear along the second axis on both edges, then along the first.
#[inline]
pub fn interpolate_bilinear(v: [[f64; 2]; 2], t0: f64, t1: f64) -> f64 {
    let a = interpolate_linear(v[0][0], v[0][1], t1);
    let b = interpolate_linear(v[1][0], v[1][1], t1);
    interpolate_linear(a, b, t0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn hermite_is_exact_on_cubics() {
        // p(x) = 2 x^3 - x^2 + 3 x - 5 on [0.5, 2.0].
        let p = |x: f64| ((2.0 * x - 1.0) * x + 3.0) * x - 5.0;
        let dp = |x: f64| (6.0 * x - 2.0) * x + 3.0;
        let (x0, x1) = (0.5, 2.0);
        let h = x1 - x0;
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            let x = x0 + t * h;
            let v = interpolate_hermite(eval_hermite_basis(t), p(x0), dp(x0), p(x1), dp(x1), h);
            assert_relative_eq!(v, p(x), epsilon = 1e-12);
            let s =
                interpolate_hermite(eval_hermite_basis_slope(t), p(x0), dp(x0), p(x1), dp(x1), h)
                    / h;
            assert_relative_eq!(s, dp(x), epsilon = 1e-12);
        }
        assert_eq!(eval_hermite_basis(0.0), [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(eval_hermite_basis(1.0), [0.0, 0.0, 1.0, 0.0]);
    }

    #[test]
    fn bracket_edge_cases() {
        let axis = [0.0, 1.0, 3.0];
        assert_eq!(find_bracket(&axis, -1.0), (0, 0.0));
        assert_eq!(find_bracket(&axis, 0.0), (0, 0.0));
        assert_eq!(find_bracket(&axis, f64::NAN), (0, 0.0));
        assert_eq!(find_bracket(&axis, 1.0), (1, 0.0));
        assert_eq!(find_bracket(&axis, 3.0), (1, 1.0));
        assert_eq!(find_bracket(&axis, f64::INFINITY), (1, 1.0));
        let (i, t) = find_bracket(&axis, 2.5);
        assert_eq!(i, 1);
        assert_relative_eq!(t, 0.75);
        let (i, t) = find_bracket(&axis, 0.25);
        assert_eq!(i, 0);
        assert_relative_eq!(t, 0.25);
        assert_eq!(find_bracket(&[1.0], 5.0), (0, 0.0));
        assert_eq!(find_bracket(&[], 5.0), (0, 0.0));
    }

    #[test]
    fn bilinear_reproduces_a_plane() {
        // f(x, y) = 1 + 2 x - 3 y on [1, 2] x [0, 4].
        let f = |x: f64, y: f64| 1.0 + 2.0 * x - 3.0 * y;
        let (xs, ys) = ([1.0, 2.0], [0.0, 4.0]);
        let v = [
            [f(xs[0], ys[0]), f(xs[0], ys[1])],
            [f(xs[1], ys[0]), f(xs[1], ys[1])],
        ];
        for (x, y) in [(1.0, 0.0), (1.5, 2.0), (1.25, 3.5), (2.0, 4.0)] {
            let (_, t0) = find_bracket(&xs, x);
            let (_, t1) = find_bracket(&ys, y);
            assert_relative_eq!(interpolate_bilinear(v, t0, t1), f(x, y), epsilon = 1e-12);
        }
        assert_relative_eq!(interpolate_linear(2.0, 6.0, 0.25), 3.0);
    }
}
