//! Polynomial correction of a cell's four-corner homography.
//!
//! A cell's homography `H` is exact at its 4 corner dots, but between them it
//! leaves the lens distortion's curvature (an `O(s^2)` error). The
//! correction interpolates the residual `r = true - H(pixel)` of the
//! surrounding dots (up to the 4 x 4 stencil of lattice offsets
//! `{-1, 0, 1, 2}^2` around the cell): it is the tensor-product polynomial of
//! degree `< na` in the cell-local coordinate `a` and `< nb` in `b`
//! (`a = (d - d_i)/s`, `b = (h - h_j)/s` of the point mapped by `H`) through
//! the stencil dots' residuals. The corner residuals are zero, so the
//! corrected map stays exact at the corners. Near the grid's edges (or holes)
//! the stencil shrinks per axis to 3 or 2 nodes; with 2 x 2 nodes the
//! correction is zero (the plain cell map).

use super::homography::Homography;
use super::lattice::Lattice;
use crate::solve_least_squares;
use nalgebra::DMatrix;

/// Residual magnitude, as a fraction of the spacing, above which a stencil dot
/// is not trusted for the correction (a mis-detected dot or wild distortion);
/// the stencil then shrinks.
pub const CORRECTION_MAX_RESIDUAL_FRACTION: f64 = 0.25;

/// Smallest singular value of a stencil's interpolation matrix, relative to
/// its largest; at or below it the stencil is not used (it shrinks).
pub const CORRECTION_RANK_REL: f64 = 1e-14;

/// Node offsets (relative to the cell's lower-left lattice index) tried per
/// axis, best first.
const AXIS_STENCILS: [&[i64]; 4] = [&[-1, 0, 1, 2], &[-1, 0, 1], &[0, 1, 2], &[0, 1]];

/// A cell's residual polynomial, in units of the spacing, in the centred
/// local coordinates `t = a - 1/2`, `u = b - 1/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Correction {
    /// Number of powers of `t` (1..=4).
    na: usize,
    /// Number of powers of `u` (1..=4).
    nb: usize,
    /// `coef[m * 4 + n]` multiplies `t^m u^n`; `[d, h]` components.
    coef: [[f64; 2]; 16],
}

impl Correction {
    /// The zero correction.
    pub fn none() -> Self {
        Correction {
            na: 1,
            nb: 1,
            coef: [[0.0; 2]; 16],
        }
    }

    /// True for the zero correction.
    #[cfg(test)]
    pub fn is_none(&self) -> bool {
        self.coef.iter().all(|c| c[0] == 0.0 && c[1] == 0.0)
    }

    /// Correction `[dd, dh]` in units of the spacing at local `(a, b)`.
    #[inline]
    pub fn eval(&self, a: f64, b: f64) -> [f64; 2] {
        let t = a - 0.5;
        let u = b - 0.5;
        let tp = [1.0, t, t * t, t * t * t];
        let up = [1.0, u, u * u, u * u * u];
        let mut out = [0.0, 0.0];
        for (m, &tm) in tp.iter().enumerate().take(self.na) {
            let row = &self.coef[m * 4..m * 4 + 4];
            let mut sd = 0.0;
            let mut sh = 0.0;
            for (c, &un) in row.iter().zip(&up).take(self.nb) {
                sd += c[0] * un;
                sh += c[1] * un;
            }
            out[0] += tm * sd;
            out[1] += tm * sh;
        }
        out
    }

    /// Fit the correction of cell `(i, j)` with homography `hom`, using the
    /// largest stencil whose dots are all present and well behaved.
    pub fn fit(lattice: &Lattice, pixels: &[[f64; 2]], i: i64, j: i64, hom: &Homography) -> Self {
        // Try stencils from the largest down until one fits.
        let mut candidates: Vec<(usize, &[i64], &[i64])> = Vec::new();
        for sa in AXIS_STENCILS {
            for sb in AXIS_STENCILS {
                let n = sa.len() * sb.len();
                if n > 4 && present(lattice, i, j, sa, sb) {
                    candidates.push((n, sa, sb));
                }
            }
        }
        candidates.sort_by_key(|c| std::cmp::Reverse(c.0));
        for (_, sa, sb) in candidates {
            if let Some(c) = solve(lattice, pixels, i, j, hom, sa, sb) {
                return c;
            }
        }
        Correction::none()
    }
}

fn present(lattice: &Lattice, i: i64, j: i64, sa: &[i64], sb: &[i64]) -> bool {
    sb.iter().all(|&ob| {
        sa.iter()
            .all(|&oa| lattice.dot_at(i + oa, j + ob).is_some())
    })
}

fn solve(
    lattice: &Lattice,
    pixels: &[[f64; 2]],
    i: i64,
    j: i64,
    hom: &Homography,
    sa: &[i64],
    sb: &[i64],
) -> Option<Correction> {
    let (na, nb) = (sa.len(), sb.len());
    let n = na * nb;
    let s = lattice.s;
    let origin = lattice.coords(i, j);
    let mut a = DMatrix::<f64>::zeros(n, n);
    // Residuals: column 0 in d, column 1 in h.
    let mut r = DMatrix::<f64>::zeros(n, 2);
    let mut row = 0;
    for &ob in sb {
        for &oa in sa {
            let k = lattice.dot_at(i + oa, j + ob)?;
            let p = *pixels.get(k)?;
            let q = hom.apply(p)?;
            let truth = lattice.coords(i + oa, j + ob);
            let (ed, eh) = ((truth[0] - q[0]) / s, (truth[1] - q[1]) / s);
            let e = ed.hypot(eh);
            if e.is_nan() || e > CORRECTION_MAX_RESIDUAL_FRACTION {
                return None;
            }
            let t = (q[0] - origin[0]) / s - 0.5;
            let u = (q[1] - origin[1]) / s - 0.5;
            if row >= n {
                return None;
            }
            let mut col = 0;
            let mut tm = 1.0;
            for _ in 0..na {
                let mut un = 1.0;
                for _ in 0..nb {
                    a[(row, col)] = tm * un;
                    un *= u;
                    col += 1;
                }
                tm *= t;
            }
            r[(row, 0)] = ed;
            r[(row, 1)] = eh;
            row += 1;
        }
    }
    let x = solve_least_squares(a, &r, CORRECTION_RANK_REL)?;
    let mut coef = [[0.0; 2]; 16];
    for m in 0..na {
        for q in 0..nb {
            let c = coef.get_mut(m * 4 + q)?;
            *c = [x[(m * nb + q, 0)], x[(m * nb + q, 1)]];
        }
    }
    Some(Correction { na, nb, coef })
}
