//! Accuracy figures of a grid map: leave-one-out residuals of local
//! homographies and the global homography's residuals on all dots.
//!
//! The leave-one-out figure removes one dot, fits a least-squares homography
//! (pixel -> grid) to its surviving lattice neighbours (the ring of up to 8
//! dots at index distance 1) and predicts the removed dot. This is an honest,
//! out-of-sample figure, but the neighbourhood is twice the cell size: for
//! smooth distortion the interpolation error scales like spacing^2, so it
//! overstates the error of the full-density cell map (roughly 4x), and it does
//! not include the cell map's residual correction at all.

use super::homography::Homography;
use super::lattice::Lattice;
use super::GridError;

/// Fewest lattice neighbours (of 8) a dot needs to take part in the
/// leave-one-out figure; they must also include 4 with no 3 collinear.
pub const MIN_LOO_NEIGHBOURS: usize = 4;

/// Metres to millimetres.
const MM_PER_M: f64 = 1000.0;

/// The ring of lattice neighbours at index distance 1.
const RING: [(i64, i64); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
];

/// RMS and max of a set of residuals, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Residuals {
    /// Residuals taken.
    pub count: usize,
    /// RMS, mm (0 when `count` is 0).
    pub rms_mm: f64,
    /// Max, mm (0 when `count` is 0).
    pub max_mm: f64,
}

impl Residuals {
    fn of(res_m: &[f64]) -> Self {
        if res_m.is_empty() {
            return Residuals {
                count: 0,
                rms_mm: 0.0,
                max_mm: 0.0,
            };
        }
        let ss: f64 = res_m.iter().map(|r| r * r).sum();
        Residuals {
            count: res_m.len(),
            rms_mm: (ss / res_m.len() as f64).sqrt() * MM_PER_M,
            max_mm: res_m.iter().fold(0.0_f64, |m, r| m.max(*r)) * MM_PER_M,
        }
    }
}

/// True when some 4 of the integer offsets have no 3 collinear, so a
/// homography through them is determined.
fn has_general_four(off: &[(i64, i64)]) -> bool {
    let col = |a: (i64, i64), b: (i64, i64), c: (i64, i64)| {
        (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0) == 0
    };
    let n = off.len();
    for a in 0..n {
        for b in a + 1..n {
            for c in b + 1..n {
                for d in c + 1..n {
                    let (p, q, r, s) = (off[a], off[b], off[c], off[d]);
                    if !col(p, q, r) && !col(p, q, s) && !col(p, r, s) && !col(q, r, s) {
                        return true;
                    }
                }
            }
        }
    }
    false
}

/// Leave-one-out residuals over every dot with at least
/// [`MIN_LOO_NEIGHBOURS`] usable neighbours. Dots whose neighbour fit is
/// degenerate are left out.
pub(crate) fn leave_one_out(lattice: &Lattice, pixels: &[[f64; 2]]) -> Residuals {
    let mut res = Vec::new();
    let mut src = Vec::with_capacity(8);
    let mut dst = Vec::with_capacity(8);
    let mut off = Vec::with_capacity(8);
    for (k, &(i, j)) in lattice.index.iter().enumerate() {
        let (i, j) = (i as i64, j as i64);
        src.clear();
        dst.clear();
        off.clear();
        for &(di, dj) in &RING {
            if let Some(p) = lattice.dot_at(i + di, j + dj).and_then(|n| pixels.get(n)) {
                src.push(*p);
                dst.push(lattice.coords(i + di, j + dj));
                off.push((di, dj));
            }
        }
        if src.len() < MIN_LOO_NEIGHBOURS || !has_general_four(&off) {
            continue;
        }
        let Ok(h) = Homography::fit_dlt(&src, &dst) else {
            continue;
        };
        let Some(p) = pixels.get(k) else { continue };
        let Some(q) = h.apply(*p) else { continue };
        let t = lattice.coords(i, j);
        res.push((q[0] - t[0]).hypot(q[1] - t[1]));
    }
    Residuals::of(&res)
}

/// Residuals of `global` on every dot. `Degenerate` if it sends a dot to
/// infinity or folds the grid (its orientation changes between dots, i.e.
/// its horizon line runs through the dots).
pub(crate) fn global_residuals(
    global: &Homography,
    lattice: &Lattice,
    pixels: &[[f64; 2]],
) -> Result<Residuals, GridError> {
    let mut res = Vec::with_capacity(pixels.len());
    let mut sign = None;
    for (p, t) in pixels.iter().zip(lattice.dot_coords()) {
        let q = global.apply(*p).ok_or(GridError::Degenerate {
            what: "the global homography sends a dot to infinity",
        })?;
        let o = global.orientation_at(*p);
        if o.is_none() || (sign.is_some() && sign != o) {
            return Err(GridError::Degenerate {
                what: "the global homography folds the grid (its horizon crosses the dots)",
            });
        }
        sign = o;
        res.push((q[0] - t[0]).hypot(q[1] - t[1]));
    }
    Ok(Residuals::of(&res))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn general_four() {
        assert!(has_general_four(&[(-1, -1), (1, -1), (1, 1), (-1, 1)]));
        assert!(!has_general_four(&[(-1, -1), (0, -1), (1, -1), (-1, 0)]));
        assert!(has_general_four(&[
            (-1, -1),
            (0, -1),
            (1, -1),
            (-1, 0),
            (1, 1)
        ]));
        assert!(!has_general_four(&[(-1, -1), (0, -1), (1, -1)]));
    }

    #[test]
    fn residual_stats() {
        let r = Residuals::of(&[0.003, 0.004]);
        assert_eq!(r.count, 2);
        assert!((r.max_mm - 4.0).abs() < 1e-12);
        assert!((r.rms_mm - (12.5f64).sqrt()).abs() < 1e-12);
        assert_eq!(Residuals::of(&[]).count, 0);
    }
}
