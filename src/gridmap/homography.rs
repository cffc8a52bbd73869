//! Plane-to-plane projective maps (homographies).
//!
//! Two fits are offered: [`Homography::from_four`], exact through four point
//! pairs (one per grid cell; `h33 = 1`, the 8x8 linear system solved by LU),
//! and [`Homography::fit_dlt`], the least-squares normalised direct linear
//! transform (Hartley normalisation on both sides; `h` is the right singular
//! vector of the smallest singular value of the `2n x 9` DLT matrix itself,
//! never of its normal equations, so the condition number is not squared;
//! exactly four pairs take the four-point solve). Both work in normalised
//! coordinates and compose the normalisations back, so the stored matrix maps
//! raw source coordinates to raw destination coordinates. The linear algebra
//! is nalgebra's.

use super::GridError;
use crate::{Mat3, SVD_MAX_ITERATIONS};
use nalgebra::{DMatrix, SMatrix, SVector};

/// Relative size of the homogeneous coordinate `w` (against the sum of the
/// magnitudes of its terms) at or below which a point is treated as mapped to
/// infinity.
pub const W_REL_EPS: f64 = 1e-12;

/// Smallest normalised ratio `4 det / trace^2` of the second-moment matrix of a
/// Hartley-normalised point set (about `4 * lambda_min / lambda_max`); below
/// it the points are treated as collinear.
pub const COLLINEAR_MOMENT_RATIO: f64 = 1e-10;

/// Smallest `|det|` of a homography in normalised coordinates relative to the
/// cube of its largest entry; below it the map is treated as singular.
pub const SINGULAR_DET_REL: f64 = 1e-12;

/// Smallest triangle area, in Hartley-normalised coordinates (where a square
/// of four points has triangle areas of 2), for any three of the four points
/// of [`Homography::from_four`].
pub const FOUR_POINT_MIN_AREA: f64 = 1e-9;

/// Smallest LU pivot of the four-point system, relative to its largest
/// entry; at or below it the system is treated as singular.
pub const FOUR_POINT_PIVOT_REL: f64 = 1e-14;

/// Smallest ratio of the second-smallest to the largest singular value of the
/// DLT matrix; at or below it the fit is not unique (rank below 8).
pub const DLT_RANK_REL: f64 = 1e-10;

/// A projective map of the plane: `[x', y', w]^T = M [x, y, 1]^T`, result
/// `(x'/w, y'/w)`. `M` is row-major and scaled so its largest entry is 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Homography {
    m: Mat3,
}

/// Hartley normalisation of one point set: translate the centroid to the
/// origin and scale the mean distance from it to `sqrt(2)`.
#[derive(Debug, Clone, Copy)]
struct Normalisation {
    cx: f64,
    cy: f64,
    scale: f64,
}

impl Normalisation {
    fn of(points: &[[f64; 2]], side: &'static str) -> Result<Self, GridError> {
        let n = points.len() as f64;
        let (sx, sy) = points
            .iter()
            .fold((0.0, 0.0), |(a, b), p| (a + p[0], b + p[1]));
        let (cx, cy) = (sx / n, sy / n);
        let mean = points
            .iter()
            .map(|p| (p[0] - cx).hypot(p[1] - cy))
            .sum::<f64>()
            / n;
        let scale = std::f64::consts::SQRT_2 / mean;
        if !(mean > 0.0 && scale.is_finite() && cx.is_finite() && cy.is_finite()) {
            return Err(GridError::Degenerate { what: side });
        }
        Ok(Normalisation { cx, cy, scale })
    }

    #[inline]
    fn fwd(&self, p: [f64; 2]) -> [f64; 2] {
        [(p[0] - self.cx) * self.scale, (p[1] - self.cy) * self.scale]
    }

    fn matrix(&self) -> Mat3 {
        let s = self.scale;
        Mat3::new(s, 0.0, -s * self.cx, 0.0, s, -s * self.cy, 0.0, 0.0, 1.0)
    }

    fn inverse_matrix(&self) -> Mat3 {
        let r = 1.0 / self.scale;
        Mat3::new(r, 0.0, self.cx, 0.0, r, self.cy, 0.0, 0.0, 1.0)
    }
}

/// The two DLT rows of the pair `(x, y) -> (xd, yd)` (normalised), over the
/// nine entries of `H` row-major: `h1·p - xd h3·p = 0`, `h2·p - yd h3·p = 0`.
fn dlt_rows([x, y]: [f64; 2], [xd, yd]: [f64; 2]) -> [[f64; 9]; 2] {
    [
        [x, y, 1.0, 0.0, 0.0, 0.0, -xd * x, -xd * y, -xd],
        [0.0, 0.0, 0.0, x, y, 1.0, -yd * x, -yd * y, -yd],
    ]
}

/// `H` (normalised, `h33 = 1`) exactly through four normalised pairs: the 8x8
/// system of their DLT rows solved by LU. `None` when a pivot is at or below
/// [`FOUR_POINT_PIVOT_REL`] of the largest entry.
fn solve_four(s: &[[f64; 2]], d: &[[f64; 2]]) -> Option<Mat3> {
    let mut a = SMatrix::<f64, 8, 8>::zeros();
    let mut b = SVector::<f64, 8>::zeros();
    for (k, (p, q)) in s.iter().zip(d).take(4).enumerate() {
        for (r, row) in dlt_rows(*p, *q).iter().enumerate() {
            for c in 0..8 {
                a[(2 * k + r, c)] = row[c];
            }
            // Move the h33 = 1 column to the right-hand side.
            b[2 * k + r] = -row[8];
        }
    }
    let amax = a.amax();
    let lu = a.lu();
    let tiny = lu.u().diagonal().amin() <= FOUR_POINT_PIVOT_REL * amax;
    if tiny || !amax.is_finite() {
        return None;
    }
    let h = lu.solve(&b).filter(|h| h.iter().all(|v| v.is_finite()))?;
    Some(Mat3::new(
        h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], 1.0,
    ))
}

fn check_finite(points: &[[f64; 2]]) -> Result<(), GridError> {
    match points
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        Some(index) => Err(GridError::NonFinite { index }),
        None => Ok(()),
    }
}

/// Reject a (normalised, centred) point set whose second moments show it is
/// collinear.
fn check_spread(
    points: &[[f64; 2]],
    norm: &Normalisation,
    what: &'static str,
) -> Result<(), GridError> {
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for p in points {
        let q = norm.fwd(*p);
        sxx += q[0] * q[0];
        syy += q[1] * q[1];
        sxy += q[0] * q[1];
    }
    let tr = sxx + syy;
    let ratio = 4.0 * (sxx * syy - sxy * sxy) / (tr * tr);
    if ratio >= COLLINEAR_MOMENT_RATIO {
        Ok(())
    } else {
        Err(GridError::Degenerate { what })
    }
}

impl Homography {
    /// The identity map.
    pub fn identity() -> Self {
        Homography {
            m: Mat3::identity(),
        }
    }

    /// A homography from its row-major 3x3 matrix (any nonzero scale).
    /// Returns `None` for a non-finite or singular matrix.
    pub fn from_matrix(m: [f64; 9]) -> Option<Self> {
        Self::from_mat3(Mat3::from_row_slice(&m))
    }

    /// [`Homography::from_matrix`] for an nalgebra matrix.
    fn from_mat3(m: Mat3) -> Option<Self> {
        let big = m.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        if !(big > 0.0 && big.is_finite()) {
            return None;
        }
        let m = m.map(|v| v / big);
        (m.determinant().abs() > SINGULAR_DET_REL).then_some(Homography { m })
    }

    /// The row-major 3x3 matrix, scaled so its largest entry is 1 in magnitude.
    pub fn matrix(&self) -> [f64; 9] {
        std::array::from_fn(|k| self.m[(k / 3, k % 3)])
    }

    /// Compose the normalised solution back into raw coordinates:
    /// `M = N_dst^-1 * Hn * N_src`.
    fn compose(hn: Mat3, src: &Normalisation, dst: &Normalisation) -> Result<Self, GridError> {
        let big = hn.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        if !(big.is_finite() && hn.determinant().abs() > SINGULAR_DET_REL * big * big * big) {
            return Err(GridError::Degenerate {
                what: "the fitted homography is singular",
            });
        }
        let m = dst.inverse_matrix() * (hn * src.matrix());
        Homography::from_mat3(m).ok_or(GridError::Degenerate {
            what: "the fitted homography is singular or overflows",
        })
    }

    /// Least-squares homography mapping `src[k]` to `dst[k]` (normalised DLT,
    /// smallest right singular vector; exact through exactly 4 pairs). Needs
    /// at least 4 pairs, neither side collinear.
    ///
    /// Errors: `TooFewDots` (fewer than 4 pairs), `NonFinite` (index of the
    /// first bad pair), `Degenerate` (length mismatch, coincident or collinear
    /// points, singular solution).
    pub fn fit_dlt(src: &[[f64; 2]], dst: &[[f64; 2]]) -> Result<Self, GridError> {
        if src.len() != dst.len() {
            return Err(GridError::Degenerate {
                what: "source and destination point lists differ in length",
            });
        }
        if src.len() < 4 {
            return Err(GridError::TooFewDots { count: src.len() });
        }
        check_finite(src)?;
        check_finite(dst)?;
        let ns = Normalisation::of(src, "all source points coincide or overflow")?;
        let nd = Normalisation::of(dst, "all destination points coincide or overflow")?;
        check_spread(src, &ns, "the source points are collinear")?;
        check_spread(dst, &nd, "the destination points are collinear")?;
        let s: Vec<[f64; 2]> = src.iter().map(|p| ns.fwd(*p)).collect();
        let d: Vec<[f64; 2]> = dst.iter().map(|p| nd.fwd(*p)).collect();
        let hn = if s.len() == 4 {
            solve_four(&s, &d).ok_or(GridError::Degenerate {
                what: "the four-point homography system is singular",
            })?
        } else {
            fit_dlt_svd(&s, &d)?
        };
        Self::compose(hn, &ns, &nd)
    }

    /// The homography mapping the four points `src` exactly onto `dst`. No
    /// three points of either side may be collinear.
    ///
    /// Errors: `NonFinite` (index of the first bad pair), `Degenerate`.
    pub fn from_four(src: &[[f64; 2]; 4], dst: &[[f64; 2]; 4]) -> Result<Self, GridError> {
        check_finite(src)?;
        check_finite(dst)?;
        let ns = Normalisation::of(src, "all source points coincide or overflow")?;
        let nd = Normalisation::of(dst, "all destination points coincide or overflow")?;
        let s = src.map(|p| ns.fwd(p));
        let d = dst.map(|p| nd.fwd(p));
        if !no_three_collinear(&s) {
            return Err(GridError::Degenerate {
                what: "three of the four source points are collinear",
            });
        }
        if !no_three_collinear(&d) {
            return Err(GridError::Degenerate {
                what: "three of the four destination points are collinear",
            });
        }
        let hn = solve_four(&s, &d).ok_or(GridError::Degenerate {
            what: "the four-point homography system is singular",
        })?;
        Self::compose(hn, &ns, &nd)
    }

    /// Map one point. `None` when it goes to infinity (`|w|` at or below
    /// [`W_REL_EPS`] of its terms) or the result is not finite.
    #[inline]
    pub fn apply(&self, p: [f64; 2]) -> Option<[f64; 2]> {
        let m = &self.m;
        let wx = m[(2, 0)] * p[0];
        let wy = m[(2, 1)] * p[1];
        let w = wx + wy + m[(2, 2)];
        if w.is_nan() || w.abs() <= W_REL_EPS * (wx.abs() + wy.abs() + m[(2, 2)].abs()) {
            return None;
        }
        let x = (m[(0, 0)] * p[0] + m[(0, 1)] * p[1] + m[(0, 2)]) / w;
        let y = (m[(1, 0)] * p[0] + m[(1, 1)] * p[1] + m[(1, 2)]) / w;
        (x.is_finite() && y.is_finite()).then_some([x, y])
    }

    /// Sign of the Jacobian determinant of the map at `p` (`det M / w^3`):
    /// `+1` where the map preserves orientation, `-1` where it flips it,
    /// `None` at infinity or for non-finite input.
    pub fn orientation_at(&self, p: [f64; 2]) -> Option<f64> {
        let m = &self.m;
        let w = m[(2, 0)] * p[0] + m[(2, 1)] * p[1] + m[(2, 2)];
        let j = m.determinant() * w;
        (j.is_finite() && j != 0.0 && p[0].is_finite() && p[1].is_finite()).then(|| j.signum())
    }
}

/// `H` (normalised) from `n >= 5` normalised pairs: the right singular vector
/// of the smallest singular value of the `2n x 9` DLT matrix, signed so that
/// `h33 >= 0`. `Degenerate` when the second-smallest singular value is at or
/// below [`DLT_RANK_REL`] of the largest (no unique fit).
fn fit_dlt_svd(s: &[[f64; 2]], d: &[[f64; 2]]) -> Result<Mat3, GridError> {
    let singular = || GridError::Degenerate {
        what: "the homography DLT system is rank-deficient",
    };
    let mut a = DMatrix::<f64>::zeros(2 * s.len(), 9);
    for (k, (p, q)) in s.iter().zip(d).enumerate() {
        for (r, row) in dlt_rows(*p, *q).iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                a[(2 * k + r, c)] = *v;
            }
        }
    }
    let svd = a
        .try_svd(false, true, f64::EPSILON, SVD_MAX_ITERATIONS)
        .ok_or_else(singular)?;
    let v_t = svd.v_t.as_ref().ok_or_else(singular)?;
    let sv = &svd.singular_values;
    // `try_svd` sorts the singular values in descending order.
    let unique = sv.len() == 9 && sv[7] > DLT_RANK_REL * sv[0];
    if !unique {
        return Err(singular());
    }
    let h = v_t.row(8);
    let sign = if h[8] < 0.0 { -1.0 } else { 1.0 };
    Ok(Mat3::from_fn(|r, c| sign * h[3 * r + c]))
}

/// True when no three of the four points are collinear (triangle areas above
/// [`FOUR_POINT_MIN_AREA`]).
fn no_three_collinear(p: &[[f64; 2]; 4]) -> bool {
    const TRIPLES: [[usize; 3]; 4] = [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]];
    TRIPLES.iter().all(|&[a, b, c]| {
        let area = 0.5
            * ((p[b][0] - p[a][0]) * (p[c][1] - p[a][1])
                - (p[b][1] - p[a][1]) * (p[c][0] - p[a][0]));
        area.abs() > FOUR_POINT_MIN_AREA
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn sample() -> Homography {
        Homography::from_matrix([1.2e-3, 2e-5, -0.9, -3e-5, -1.1e-3, 0.7, 2e-6, -5e-6, 1.0])
            .unwrap()
    }

    #[test]
    fn from_four_is_exact() {
        let h = sample();
        let src = [[100.0, 80.0], [900.0, 120.0], [850.0, 700.0], [60.0, 650.0]];
        let dst = src.map(|p| h.apply(p).unwrap());
        let f = Homography::from_four(&src, &dst).unwrap();
        for p in src.iter().chain(&[[400.0, 300.0], [1200.0, -40.0]]) {
            let a = h.apply(*p).unwrap();
            let b = f.apply(*p).unwrap();
            assert_abs_diff_eq!(a[0], b[0], epsilon = 1e-12);
            assert_abs_diff_eq!(a[1], b[1], epsilon = 1e-12);
        }
    }

    #[test]
    fn dlt_recovers_an_exact_map() {
        let h = sample();
        let src: Vec<[f64; 2]> = (0..30)
            .map(|k| [(k * 37 % 19) as f64 * 50.0, (k * 11 % 13) as f64 * 40.0])
            .collect();
        let dst: Vec<[f64; 2]> = src.iter().map(|p| h.apply(*p).unwrap()).collect();
        let f = Homography::fit_dlt(&src, &dst).unwrap();
        for (p, q) in src.iter().zip(&dst) {
            let r = f.apply(*p).unwrap();
            assert_abs_diff_eq!(r[0], q[0], epsilon = 1e-12);
            assert_abs_diff_eq!(r[1], q[1], epsilon = 1e-12);
        }
        assert_eq!(
            h.orientation_at([10.0, 10.0]),
            f.orientation_at([10.0, 10.0])
        );
    }

    #[test]
    fn degenerate_inputs_are_rejected() {
        let line: Vec<[f64; 2]> = (0..6).map(|k| [k as f64, 2.0 * k as f64]).collect();
        let sq = vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.5, 0.3],
            [0.2, 0.9],
        ];
        assert!(matches!(
            Homography::fit_dlt(&line, &sq),
            Err(GridError::Degenerate { .. })
        ));
        assert!(matches!(
            Homography::fit_dlt(&sq, &line),
            Err(GridError::Degenerate { .. })
        ));
        assert_eq!(
            Homography::fit_dlt(&sq[..3], &sq[..3]),
            Err(GridError::TooFewDots { count: 3 })
        );
        let mut bad = sq.clone();
        bad[2][1] = f64::NAN;
        assert_eq!(
            Homography::fit_dlt(&bad, &sq),
            Err(GridError::NonFinite { index: 2 })
        );
        let three = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0]];
        let ok = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!(matches!(
            Homography::from_four(&three, &ok),
            Err(GridError::Degenerate { .. })
        ));
        assert!(Homography::from_matrix([0.0; 9]).is_none());
    }

    #[test]
    fn points_on_the_horizon_go_to_infinity() {
        let h = Homography::from_matrix([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -2.0]).unwrap();
        assert!(h.apply([2.0, 5.0]).is_none());
        assert!(h.apply([f64::NAN, 5.0]).is_none());
        assert!(h.apply([3.0, 5.0]).is_some());
        assert!(h.orientation_at([2.0, 5.0]).is_none());
    }
}
