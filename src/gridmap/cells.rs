//! Grid cells and point location.
//!
//! A cell is the quadrilateral of the four dots `(i, j)`, `(i+1, j)`,
//! `(i+1, j+1)`, `(i, j+1)`. Its homography maps the pixel quadrilateral
//! exactly onto the grid square `[d_i, d_i + s] x [h_j, h_j + s]`; because a
//! homography maps straight edges to straight edges, a pixel lies in the cell's
//! quadrilateral exactly when the cell's homography sends it into that square.
//! Neighbouring cells share their edges, so the cells tile the dotted area
//! without gaps or overlaps. Cells sit in a dense table over the lattice's
//! bounding box; a pixel is located by guessing its cell with the global
//! homography and walking to a neighbour while the cell's own map says the
//! pixel lies outside it.

use super::correction::Correction;
use super::homography::Homography;
use super::lattice::Lattice;

/// Tolerance, as a fraction of the spacing, of the test that a mapped point
/// lies in its cell's square (absorbs rounding on shared edges).
pub const INSIDE_TOL: f64 = 1e-9;

/// Steps the point-location walk takes from the global guess before it
/// searches the guess's 3 x 3 neighbourhood and then gives up.
pub const MAX_WALK_STEPS: usize = 4;

/// Smallest `|sin|` of a cell's corner angles in pixels; flatter or reflex
/// corners make the cell non-convex (skipped).
pub const MIN_CORNER_SINE: f64 = 1e-2;

/// One usable cell.
#[derive(Debug, Clone)]
pub(crate) struct Cell {
    /// Pixel -> grid map exact at the four corners.
    pub hom: Homography,
    /// Grid `(d, h)` of the cell's lower-left corner, m.
    pub origin: [f64; 2],
    /// Residual correction (zero for the plain map).
    pub corr: Correction,
}

/// A located pixel: its cell and the cell's plain-map local coordinates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Hit<'a> {
    /// The containing cell.
    pub cell: &'a Cell,
    /// Local coordinates `(a, b)` in `[0, 1]^2` (up to [`INSIDE_TOL`]).
    pub ab: [f64; 2],
}

/// All cells of one grid.
#[derive(Debug, Clone)]
pub(crate) struct CellGrid {
    d0: f64,
    h0: f64,
    s: f64,
    /// Cell columns (lattice columns - 1).
    cols: usize,
    /// Cell rows (lattice rows - 1).
    rows: usize,
    /// Index into `cells` per slot, row-major (`j * cols + i`).
    slots: Vec<Option<u32>>,
    cells: Vec<Cell>,
    /// Cells with 4 corners rejected as non-convex, folded or degenerate.
    pub skipped: usize,
}

/// Orientation of a pixel quadrilateral if it is strictly convex (every
/// corner turns the same way with `|sin| > MIN_CORNER_SINE`), else `None`.
fn convex_orientation(q: &[[f64; 2]; 4]) -> Option<f64> {
    let mut sign = 0.0;
    for k in 0..4 {
        let (a, b, c) = (q[k], q[(k + 1) % 4], q[(k + 2) % 4]);
        let e1 = [b[0] - a[0], b[1] - a[1]];
        let e2 = [c[0] - b[0], c[1] - b[1]];
        let sine = (e1[0] * e2[1] - e1[1] * e2[0]) / (e1[0].hypot(e1[1]) * e2[0].hypot(e2[1]));
        if sine.is_nan() || sine.abs() <= MIN_CORNER_SINE {
            return None;
        }
        if sign != 0.0 && sine.signum() != sign {
            return None;
        }
        sign = sine.signum();
    }
    Some(sign)
}

impl CellGrid {
    /// Build every cell whose four corner dots exist; `correct` enables the
    /// residual correction.
    pub fn build(
        lattice: &Lattice,
        pixels: &[[f64; 2]],
        global: &Homography,
        correct: bool,
    ) -> Self {
        let cols = lattice.cols.saturating_sub(1);
        let rows = lattice.rows.saturating_sub(1);
        let mut slots = vec![None; cols * rows];
        let mut cells = Vec::new();
        let mut skipped = 0;
        for j in 0..rows as i64 {
            for i in 0..cols as i64 {
                let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
                let mut px = [[0.0; 2]; 4];
                let mut complete = true;
                for (p, &(ci, cj)) in px.iter_mut().zip(&corners) {
                    match lattice.dot_at(ci, cj).and_then(|k| pixels.get(k)) {
                        Some(q) => *p = *q,
                        None => complete = false,
                    }
                }
                if !complete {
                    continue;
                }
                let grid = corners.map(|(ci, cj)| lattice.coords(ci, cj));
                match Self::make_cell(lattice, pixels, global, i, j, &px, &grid, correct) {
                    Some(cell) => {
                        if let Some(slot) = slots.get_mut(j as usize * cols + i as usize) {
                            *slot = Some(cells.len() as u32);
                            cells.push(cell);
                        }
                    }
                    None => skipped += 1,
                }
            }
        }
        CellGrid {
            d0: lattice.d0,
            h0: lattice.h0,
            s: lattice.s,
            cols,
            rows,
            slots,
            cells,
            skipped,
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn make_cell(
        lattice: &Lattice,
        pixels: &[[f64; 2]],
        global: &Homography,
        i: i64,
        j: i64,
        px: &[[f64; 2]; 4],
        grid: &[[f64; 2]; 4],
        correct: bool,
    ) -> Option<Cell> {
        let sign = convex_orientation(px)?;
        let centroid = [
            0.25 * (px[0][0] + px[1][0] + px[2][0] + px[3][0]),
            0.25 * (px[0][1] + px[1][1] + px[2][1] + px[3][1]),
        ];
        // The grid square runs counter-clockwise in (d, h); the pixel quad's
        // orientation times the global map's must reproduce that.
        if sign * global.orientation_at(centroid)? <= 0.0 {
            return None;
        }
        let hom = Homography::from_four(px, grid).ok()?;
        let corr = if correct {
            Correction::fit(lattice, pixels, i, j, &hom)
        } else {
            Correction::none()
        };
        Some(Cell {
            hom,
            origin: grid[0],
            corr,
        })
    }

    /// Number of usable cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Cells with a nonzero correction.
    #[cfg(test)]
    pub fn corrected(&self) -> usize {
        self.cells.iter().filter(|c| !c.corr.is_none()).count()
    }

    /// Brute force over all cells: does any contain `p`?
    #[cfg(test)]
    pub fn contains_brute(&self, p: [f64; 2]) -> bool {
        self.cells
            .iter()
            .any(|c| matches!(self.test(c, p), Some((_, true))))
    }

    #[inline]
    fn cell(&self, i: i64, j: i64) -> Option<&Cell> {
        if i < 0 || j < 0 || i >= self.cols as i64 || j >= self.rows as i64 {
            return None;
        }
        let k = (*self.slots.get(j as usize * self.cols + i as usize)?)?;
        self.cells.get(k as usize)
    }

    /// Local coordinates of `p` under `cell`'s map and whether they lie in
    /// the cell.
    #[inline]
    fn test(&self, cell: &Cell, p: [f64; 2]) -> Option<([f64; 2], bool)> {
        let q = cell.hom.apply(p)?;
        let a = (q[0] - cell.origin[0]) / self.s;
        let b = (q[1] - cell.origin[1]) / self.s;
        let inside = (-INSIDE_TOL..=1.0 + INSIDE_TOL).contains(&a)
            && (-INSIDE_TOL..=1.0 + INSIDE_TOL).contains(&b);
        Some(([a, b], inside))
    }

    /// Grid coordinates of pixel `p` under `cell`'s map and correction (also
    /// outside the cell, where the map is extended).
    #[inline]
    pub fn eval(&self, cell: &Cell, p: [f64; 2]) -> Option<[f64; 2]> {
        let q = cell.hom.apply(p)?;
        let ab = [
            (q[0] - cell.origin[0]) / self.s,
            (q[1] - cell.origin[1]) / self.s,
        ];
        Some(self.local_point(cell, ab))
    }

    /// Grid coordinates of local coordinates `ab` of `cell`, correction
    /// included.
    #[inline]
    pub fn local_point(&self, cell: &Cell, ab: [f64; 2]) -> [f64; 2] {
        let c = cell.corr.eval(ab[0], ab[1]);
        let o = cell.origin;
        [
            o[0] + (ab[0] + c[0]) * self.s,
            o[1] + (ab[1] + c[1]) * self.s,
        ]
    }

    /// The complete cell nearest to grid point `g`: its distance from `g` in
    /// cells (0 inside) and the nearest point of its square. A search over
    /// every cell, meant for points outside the cells.
    pub fn nearest(&self, g: [f64; 2]) -> Option<(f64, &Cell, [f64; 2])> {
        let mut best: Option<(f64, &Cell, [f64; 2])> = None;
        for cell in &self.cells {
            let o = cell.origin;
            let q = [
                g[0].clamp(o[0], o[0] + self.s),
                g[1].clamp(o[1], o[1] + self.s),
            ];
            let dist = (g[0] - q[0]).hypot(g[1] - q[1]) / self.s;
            if best.is_none_or(|b| dist < b.0) {
                best = Some((dist, cell, q));
            }
        }
        best
    }

    /// The cell containing pixel `p`, starting from its global-map grid
    /// coordinates `guess`. `None` when no cell contains it.
    #[inline]
    pub fn locate(&self, guess: [f64; 2], p: [f64; 2]) -> Option<Hit<'_>> {
        let fi = ((guess[0] - self.d0) / self.s).floor();
        let fj = ((guess[1] - self.h0) / self.s).floor();
        // Far outside the table (or NaN): no cell can be near.
        let (lo, hi_i, hi_j) = (-2.0, self.cols as f64 + 1.0, self.rows as f64 + 1.0);
        if !(fi >= lo && fi <= hi_i && fj >= lo && fj <= hi_j) {
            return None;
        }
        let (i0, j0) = (fi as i64, fj as i64);
        let (mut i, mut j) = (i0, j0);
        for _ in 0..=MAX_WALK_STEPS {
            let Some(cell) = self.cell(i, j) else { break };
            let Some((ab, inside)) = self.test(cell, p) else {
                break;
            };
            if inside {
                return Some(Hit { cell, ab });
            }
            i += step(ab[0]);
            j += step(ab[1]);
        }
        // The guess fell in an empty slot or the walk stalled: try the guess's
        // neighbourhood (covers a guess one cell off next to a hole or edge).
        for dj in -1..=1 {
            for di in -1..=1 {
                if let Some(cell) = self.cell(i0 + di, j0 + dj) {
                    if let Some((ab, true)) = self.test(cell, p) {
                        return Some(Hit { cell, ab });
                    }
                }
            }
        }
        None
    }
}

#[inline]
fn step(a: f64) -> i64 {
    if a < -INSIDE_TOL {
        -1
    } else if a > 1.0 + INSIDE_TOL {
        1
    } else {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn convexity_test() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(convex_orientation(&sq), Some(1.0));
        let cw = [[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]];
        assert_eq!(convex_orientation(&cw), Some(-1.0));
        let dart = [[0.0, 0.0], [1.0, 0.0], [0.3, 0.3], [0.0, 1.0]];
        assert_eq!(convex_orientation(&dart), None);
        let bow = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
        assert_eq!(convex_orientation(&bow), None);
        let flat = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0]];
        assert_eq!(convex_orientation(&flat), None);
        let dup = [[0.0, 0.0], [0.0, 0.0], [2.0, 0.0], [0.0, 1.0]];
        assert_eq!(convex_orientation(&dup), None);
    }
}
