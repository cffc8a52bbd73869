//! Neighbour searches over dot centres: k nearest neighbours (x-sorted
//! sweep) and a uniform bucket grid for radius queries, plus 2-D vector
//! helpers.

/// A 2-D point or vector, px.
pub(crate) type V2 = [f64; 2];

/// a - b
#[inline]
pub(crate) fn sub(a: V2, b: V2) -> V2 {
    [a[0] - b[0], a[1] - b[1]]
}
/// a + b
#[inline]
pub(crate) fn add(a: V2, b: V2) -> V2 {
    [a[0] + b[0], a[1] + b[1]]
}
/// a * s
#[inline]
pub(crate) fn scale(a: V2, s: f64) -> V2 {
    [a[0] * s, a[1] * s]
}
/// Euclidean length
#[inline]
pub(crate) fn norm(a: V2) -> f64 {
    a[0].hypot(a[1])
}

/// Bucket-grid size limit, cells per point.
const CELLS_PER_POINT: f64 = 4.0;
/// Bucket-grid size limit, cells per side.
const MAX_CELLS_PER_SIDE: usize = 4096;

/// Up to `k` nearest neighbours of every point (x-sorted sweep).
pub(crate) fn knn(pts: &[V2], k: usize) -> Vec<Vec<(usize, f64)>> {
    let mut order: Vec<usize> = (0..pts.len()).collect();
    order.sort_by(|&a, &b| pts[a][0].total_cmp(&pts[b][0]));
    let mut out = vec![Vec::new(); pts.len()];
    for (pos, &i) in order.iter().enumerate() {
        let mut best: Vec<(usize, f64)> = Vec::with_capacity(k + 1);
        let consider = |j: usize, best: &mut Vec<(usize, f64)>| {
            let d = norm(sub(pts[i], pts[j]));
            if best.len() < k || d < best[best.len() - 1].1 {
                let at = best.partition_point(|e| e.1 <= d);
                best.insert(at, (j, d));
                best.truncate(k);
            }
        };
        let limit = |best: &Vec<(usize, f64)>| {
            if best.len() < k {
                f64::INFINITY
            } else {
                best[best.len() - 1].1
            }
        };
        for &j in order[pos + 1..].iter() {
            if pts[j][0] - pts[i][0] > limit(&best) {
                break;
            }
            consider(j, &mut best);
        }
        for &j in order[..pos].iter().rev() {
            if pts[i][0] - pts[j][0] > limit(&best) {
                break;
            }
            consider(j, &mut best);
        }
        out[i] = best;
    }
    out
}

/// Uniform bucket grid for radius queries.
pub(crate) struct Buckets {
    cell: f64,
    x0: f64,
    y0: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<usize>>,
}

impl Buckets {
    pub(crate) fn new(pts: &[V2], cell: f64) -> Self {
        let x0 = pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
        let y0 = pts.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        let x1 = pts.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
        let y1 = pts.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
        // at most ~CELLS_PER_POINT cells per point, whatever `cell` asks
        let min_cell = ((x1 - x0) * (y1 - y0) / (CELLS_PER_POINT * pts.len().max(1) as f64)).sqrt();
        let cell = if cell.is_finite() && cell > 0.0 {
            cell
        } else {
            1.0
        };
        let cell = cell.max(min_cell).max(f64::MIN_POSITIVE);
        let nx = (((x1 - x0) / cell) as usize + 1).min(MAX_CELLS_PER_SIDE);
        let ny = (((y1 - y0) / cell) as usize + 1).min(MAX_CELLS_PER_SIDE);
        let cell = cell.max((x1 - x0) / nx as f64).max((y1 - y0) / ny as f64);
        let mut b = Self {
            cell,
            x0,
            y0,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        };
        for (i, p) in pts.iter().enumerate() {
            let (cx, cy) = b.cell_of(*p);
            b.cells[cy * nx + cx].push(i);
        }
        b
    }
    fn cell_of(&self, p: V2) -> (usize, usize) {
        let cx = ((p[0] - self.x0) / self.cell)
            .floor()
            .clamp(0.0, (self.nx - 1) as f64) as usize;
        let cy = ((p[1] - self.y0) / self.cell)
            .floor()
            .clamp(0.0, (self.ny - 1) as f64) as usize;
        (cx, cy)
    }
    /// Points within `r` of `p`, nearest first.
    pub(crate) fn within(&self, pts: &[V2], p: V2, r: f64) -> Vec<(usize, f64)> {
        let mut out = Vec::new();
        if !(p[0].is_finite() && p[1].is_finite()) {
            return out;
        }
        let (ax, ay) = self.cell_of([p[0] - r, p[1] - r]);
        let (bx, by) = self.cell_of([p[0] + r, p[1] + r]);
        for cy in ay..=by {
            for cx in ax..=bx {
                for &i in &self.cells[cy * self.nx + cx] {
                    let d = norm(sub(pts[i], p));
                    if d <= r {
                        out.push((i, d));
                    }
                }
            }
        }
        out.sort_by(|a, b| a.1.total_cmp(&b.1));
        out
    }
}
