//! Lattice inference: recover the square lattice behind the dots' grid
//! coordinates (spacing, origin, integer index of every dot) and index the
//! dots densely by lattice position.

use super::{GridDot, GridError};
use crate::solve_least_squares;
use nalgebra::DMatrix;

/// Two sorted grid coordinates closer than this (m) are the same lattice
/// line when the spacing is inferred.
pub const CLUSTER_TOL_M: f64 = 1e-6;

/// A dot further than this fraction of the spacing from its lattice point is
/// rejected with `NotALattice`.
pub const LATTICE_TOL_FRACTION: f64 = 0.01;

/// Largest number of lattice points (columns x rows of the index bounding
/// box) the dense dot and cell tables may have.
pub const MAX_LATTICE_POINTS: usize = 1 << 20;

/// Smallest singular value of the refinement's design matrix, relative to
/// its largest, for the least-squares refinement to be used.
pub const REFINE_RANK_REL: f64 = 1e-7;

/// The square lattice of one grid: `d = d0 + i s`, `h = h0 + j s`.
#[derive(Debug, Clone)]
pub(crate) struct Lattice {
    /// Grid `d` of lattice column 0, m.
    pub d0: f64,
    /// Grid `h` of lattice row 0, m.
    pub h0: f64,
    /// Spacing, m.
    pub s: f64,
    /// Lattice columns (index `i` in `0..cols`).
    pub cols: usize,
    /// Lattice rows (index `j` in `0..rows`).
    pub rows: usize,
    /// Dot index at each lattice point, row-major (`j * cols + i`).
    nodes: Vec<Option<u32>>,
    /// Lattice index `(i, j)` of each dot, in input order.
    pub index: Vec<(usize, usize)>,
}

/// Smallest positive gap between distinct values (clustered at
/// [`CLUSTER_TOL_M`]); `None` when all values are one cluster.
fn smallest_gap(mut values: Vec<f64>) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    let mut rep = *values.first()?;
    let mut gap: Option<f64> = None;
    for &v in &values {
        if v - rep > CLUSTER_TOL_M {
            let g = v - rep;
            gap = Some(gap.map_or(g, |m| m.min(g)));
            rep = v;
        }
    }
    gap
}

impl Lattice {
    /// Infer the lattice of `dots`. Errors: `TooFewDots`, `NonFinite`,
    /// `DuplicateDot`, `NotALattice`, `LatticeTooLarge`.
    pub fn infer(dots: &[GridDot]) -> Result<Self, GridError> {
        if dots.len() < 4 {
            return Err(GridError::TooFewDots { count: dots.len() });
        }
        if dots.len() > u32::MAX as usize {
            return Err(GridError::LatticeTooLarge {
                columns: dots.len(),
                rows: 1,
            });
        }
        if let Some(index) = dots.iter().position(|g| {
            !(g.d_m.is_finite() && g.h_m.is_finite() && g.u_px.is_finite() && g.v_px.is_finite())
        }) {
            return Err(GridError::NonFinite { index });
        }
        let gd = smallest_gap(dots.iter().map(|g| g.d_m).collect());
        let gh = smallest_gap(dots.iter().map(|g| g.h_m).collect());
        let s = match (gd, gh) {
            (Some(a), Some(b)) => a.min(b),
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => {
                // Every dot sits at one grid point.
                let g = dots.get(1).copied().unwrap_or(GridDot {
                    d_m: 0.0,
                    h_m: 0.0,
                    u_px: 0.0,
                    v_px: 0.0,
                });
                return Err(GridError::DuplicateDot {
                    d_m: g.d_m,
                    h_m: g.h_m,
                });
            }
        };
        let d_min = dots.iter().fold(f64::INFINITY, |m, g| m.min(g.d_m));
        let h_min = dots.iter().fold(f64::INFINITY, |m, g| m.min(g.h_m));
        let limit = MAX_LATTICE_POINTS as f64;
        let mut index = Vec::with_capacity(dots.len());
        let (mut cols, mut rows) = (1usize, 1usize);
        for g in dots {
            let fi = (g.d_m - d_min) / s;
            let fj = (g.h_m - h_min) / s;
            let (ri, rj) = (fi.round(), fj.round());
            let off = (g.d_m - (d_min + ri * s)).hypot(g.h_m - (h_min + rj * s));
            if off.is_nan() || off > LATTICE_TOL_FRACTION * s {
                return Err(GridError::NotALattice {
                    d_m: g.d_m,
                    h_m: g.h_m,
                    spacing_m: s,
                });
            }
            if !(ri < limit && rj < limit) {
                return Err(GridError::LatticeTooLarge {
                    columns: if ri < limit {
                        ri as usize + 1
                    } else {
                        usize::MAX
                    },
                    rows: if rj < limit {
                        rj as usize + 1
                    } else {
                        usize::MAX
                    },
                });
            }
            let (i, j) = (ri as usize, rj as usize);
            cols = cols.max(i + 1);
            rows = rows.max(j + 1);
            index.push((i, j));
        }
        match cols.checked_mul(rows) {
            Some(n) if n <= MAX_LATTICE_POINTS => {}
            _ => {
                return Err(GridError::LatticeTooLarge {
                    columns: cols,
                    rows,
                })
            }
        }
        let mut nodes = vec![None; cols * rows];
        for (k, (g, &(i, j))) in dots.iter().zip(&index).enumerate() {
            match nodes.get_mut(j * cols + i) {
                Some(slot @ None) => *slot = Some(k as u32),
                _ => {
                    return Err(GridError::DuplicateDot {
                        d_m: g.d_m,
                        h_m: g.h_m,
                    })
                }
            }
        }
        let (d0, h0, s) = refine(dots, &index, d_min, h_min, s);
        Ok(Lattice {
            d0,
            h0,
            s,
            cols,
            rows,
            nodes,
            index,
        })
    }

    /// The dot at lattice point `(i, j)`, if any (signed so callers can
    /// probe outside the bounding box).
    #[inline]
    pub fn dot_at(&self, i: i64, j: i64) -> Option<usize> {
        if i < 0 || j < 0 || i >= self.cols as i64 || j >= self.rows as i64 {
            return None;
        }
        let k = (j as usize) * self.cols + i as usize;
        self.nodes.get(k).copied().flatten().map(|v| v as usize)
    }

    /// Grid coordinates `(d, h)` of lattice point `(i, j)`.
    #[inline]
    pub fn coords(&self, i: i64, j: i64) -> [f64; 2] {
        [self.d0 + i as f64 * self.s, self.h0 + j as f64 * self.s]
    }

    /// Snapped lattice coordinates of every dot, in input order.
    pub fn dot_coords(&self) -> Vec<[f64; 2]> {
        self.index
            .iter()
            .map(|&(i, j)| self.coords(i as i64, j as i64))
            .collect()
    }
}

/// Least-squares refinement of `(d0, h0, s)` over all dots (`d = d0 + i s`,
/// `h = h0 + j s`), so the spacing is not just one rounded gap. Keeps the
/// gap estimate if the refinement is singular or strays by more than the
/// lattice tolerance.
fn refine(
    dots: &[GridDot],
    index: &[(usize, usize)],
    d_min: f64,
    h_min: f64,
    s: f64,
) -> (f64, f64, f64) {
    // Rows (1, 0, i) -> d - d_min and (0, 1, j) -> h - h_min over (d0, h0, s).
    let rows = 2 * dots.len();
    let mut a = DMatrix::<f64>::zeros(rows, 3);
    let mut b = DMatrix::<f64>::zeros(rows, 1);
    for (k, (g, &(i, j))) in dots.iter().zip(index).enumerate() {
        a[(2 * k, 0)] = 1.0;
        a[(2 * k, 2)] = i as f64;
        b[2 * k] = g.d_m - d_min;
        a[(2 * k + 1, 1)] = 1.0;
        a[(2 * k + 1, 2)] = j as f64;
        b[2 * k + 1] = g.h_m - h_min;
    }
    match solve_least_squares(a, &b, REFINE_RANK_REL) {
        Some(x) if (x[2] - s).abs() <= LATTICE_TOL_FRACTION * s && x[2] > 0.0 => {
            (d_min + x[0], h_min + x[1], x[2])
        }
        _ => (d_min, h_min, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn dot(d: f64, h: f64) -> GridDot {
        GridDot {
            d_m: d,
            h_m: h,
            u_px: d * 100.0,
            v_px: -h * 100.0,
        }
    }

    #[test]
    fn infers_spacing_and_indices() {
        let dots: Vec<GridDot> = (0..12)
            .map(|k| dot(0.3 + (k % 4) as f64 * 0.127, -0.2 + (k / 4) as f64 * 0.127))
            .collect();
        let l = Lattice::infer(&dots).unwrap();
        assert_relative_eq!(l.s, 0.127, epsilon = 1e-12);
        assert_eq!((l.cols, l.rows), (4, 3));
        assert_eq!(l.index[5], (1, 1));
        assert_eq!(l.dot_at(1, 1), Some(5));
        assert_eq!(l.dot_at(-1, 1), None);
        assert_eq!(l.dot_at(4, 0), None);
        assert_relative_eq!(l.coords(3, 2)[0], 0.3 + 3.0 * 0.127, epsilon = 1e-12);
    }

    #[test]
    fn spacing_is_the_smaller_axis_gap() {
        let dots = vec![
            dot(0.0, 0.0),
            dot(0.254, 0.0),
            dot(0.0, 0.127),
            dot(0.254, 0.127),
        ];
        let l = Lattice::infer(&dots).unwrap();
        assert_relative_eq!(l.s, 0.127, epsilon = 1e-12);
        assert_eq!(l.cols, 3);
    }

    #[test]
    fn rejects_off_lattice_duplicate_and_huge() {
        let mut dots = vec![dot(0.0, 0.0), dot(0.1, 0.0), dot(0.0, 0.1), dot(0.1, 0.1)];
        dots.push(dot(0.05, 0.1));
        // The gap 0.05 -> 0.073 sets the spacing; 0.1 is then off the lattice.
        dots.push(dot(0.073, 0.0));
        assert!(matches!(
            Lattice::infer(&dots),
            Err(GridError::NotALattice { .. })
        ));
        let dup = vec![
            dot(0.0, 0.0),
            dot(0.1, 0.0),
            dot(0.0, 0.1),
            dot(0.1, 0.1),
            dot(0.1 + 1e-7, 0.1),
        ];
        assert!(matches!(
            Lattice::infer(&dup),
            Err(GridError::DuplicateDot { .. })
        ));
        let huge = vec![
            dot(0.0, 0.0),
            dot(0.001, 0.0),
            dot(0.0, 0.001),
            dot(1e4, 1e4),
        ];
        assert!(matches!(
            Lattice::infer(&huge),
            Err(GridError::LatticeTooLarge { .. })
        ));
    }
}
