//! Height tables of the study's vortex for Vz from mass continuity (section
//! 3.1; the study gives no Vz formula, docs/design.md §6).
//!
//! Continuity `(1/r) d(r Vr)/dr + dVz/dz = 0` with `Vz = 0` on the floor
//! gives `Vz = -Vmax (1/x) dm/dx` with each station profile of Eq. 3.4
//! replaced by its height integral. Per station `j` this module tabulates
//! `f_j(zeta)` and `F_j = int_0^zeta f_j` on a grid uniform
//! in `u = sqrt(zeta)` (fine near the floor, where `zeta^n` with small `n` is
//! steep), each with its exact `u`-derivative, integrating cell by cell with
//! 5-point Gauss-Legendre; they are read back by cubic Hermite
//! interpolation ([`crate::interp`]) and held at their last values above
//! the table, where `erfc` is negligible. The station weights
//! (`x_j v(x_j)` times any Vr scale) multiply the values read back, so the
//! tables depend on `C1`, `C2`, `n` and the cell count only: [`shared_tables`]
//! keeps the last few built and hands them out again, which makes a vortex
//! with another `rc`, `Vmax`, decay exponent or Vr scale cheap to build (a
//! fit builds thousands).
//!
//! Left to callers: combining the stations in `r` ([`super::radial`]) and
//! scaling by `Vmax`.

use super::radial::{RadialStation, MAX_STATIONS};
use crate::interp::{eval_hermite_basis, interpolate_hermite};
use crate::wind::special::erfc;
use std::sync::{Arc, Mutex};

/// How many distinct height tables [`shared_tables`] keeps.
pub const SHARED_TABLES_KEPT: usize = 8;

/// Identity of a table: the bits of every station's `C1`, `C2`, `n`, and
/// the cell count.
type TableKey = (Vec<[u64; 3]>, usize);

/// The tables built most recently, newest last.
static SHARED: Mutex<Vec<(TableKey, Arc<HeightTables>)>> = Mutex::new(Vec::new());

/// The height tables of `stations` with `cells` cells: a kept copy when one
/// was built for the same `C1`, `C2`, `n`, else a new one (kept too).
pub(super) fn shared_tables(stations: &[RadialStation], cells: usize) -> Arc<HeightTables> {
    let key: TableKey = (
        stations
            .iter()
            .map(|s| [s.c1.to_bits(), s.c2.to_bits(), s.n.to_bits()])
            .collect(),
        cells,
    );
    // A poisoned lock only means another thread panicked mid-push; the
    // list is still a valid cache.
    let mut kept = SHARED.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(i) = kept.iter().position(|(k, _)| *k == key) {
        let hit = kept.remove(i);
        let tables = Arc::clone(&hit.1);
        kept.push(hit);
        return tables;
    }
    drop(kept);
    let tables = Arc::new(HeightTables::build(stations, cells));
    let mut kept = SHARED.lock().unwrap_or_else(|p| p.into_inner());
    if kept.len() >= SHARED_TABLES_KEPT {
        kept.remove(0);
    }
    kept.push((key, Arc::clone(&tables)));
    tables
}

/// Cells of the height table (uniform in `sqrt(z/rc)`).
pub const TABLE_CELLS: usize = 2048;
/// Fewest cells [`super::ThesisVortex::with_table_cells`] accepts.
pub const MIN_TABLE_CELLS: usize = 4;
/// `erfc` argument beyond which a profile counts as zero (`erfc(6) = 2e-17`):
/// the table reaches `z/rc = ERFC_NEGLIGIBLE_ARG / min C2`.
pub const ERFC_NEGLIGIBLE_ARG: f64 = 6.0;
/// Highest `z/rc` the table reaches whatever `C2` is.
pub const Z_OVER_RC_TABLE_CAP: f64 = 1000.0;
/// Exponents `n` below this have an unbounded slope `zeta^(n-1)` at the
/// floor; the table's first cell then uses the secant slope at `zeta = 0`.
const STEEP_FLOOR_EXPONENT: f64 = 0.5;

/// Nodes and weights of 5-point Gauss-Legendre quadrature on [-1, 1].
const GAUSS_LEGENDRE_5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// Height tables of every station: `f_j` and its integral
/// `F_j = int_0^zeta f_j`, each with its `u`-derivative, on `u = sqrt(zeta)`.
#[derive(Clone)]
pub(super) struct HeightTables {
    stations: usize,
    /// Cells of the table.
    pub(super) cells: usize,
    du: f64,
    inv_du: f64,
    /// Node-major: `nodes[k * stations + j] = [M, du dM/du, G, du dG/du]`
    /// (derivatives pre-scaled by the cell width).
    nodes: Vec<[f64; 4]>,
}

impl std::fmt::Debug for HeightTables {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HeightTables")
            .field("stations", &self.stations)
            .field("cells", &self.cells)
            .field("zeta_max", &self.zeta_max())
            .finish_non_exhaustive()
    }
}

impl HeightTables {
    /// The tables of `stations` with `cells` cells.
    pub(super) fn build(stations: &[RadialStation], cells: usize) -> Self {
        let min_c2 = stations.iter().map(|s| s.c2).fold(f64::INFINITY, f64::min);
        let zeta_max = (ERFC_NEGLIGIBLE_ARG / min_c2).min(Z_OVER_RC_TABLE_CAP);
        let u_max = zeta_max.sqrt();
        let du = u_max / cells as f64;
        let k_count = stations.len();
        let mut nodes = vec![[0.0; 4]; (cells + 1) * k_count];
        for (j, st) in stations.iter().enumerate() {
            let m_at = |u: f64| st.profile(u * u);
            let dm_du = |u: f64| {
                let zeta = u * u;
                let e = erfc(st.c2 * zeta);
                let g = std::f64::consts::FRAC_2_SQRT_PI * (-(st.c2 * zeta).powi(2)).exp();
                // d/du [zeta^n erfc(c2 zeta)] with zeta = u^2.
                let first = if u > 0.0 {
                    2.0 * st.n * u.powf(2.0 * st.n - 1.0) * e
                } else if st.n == 0.0 || st.n > STEEP_FLOOR_EXPONENT {
                    0.0
                } else if st.n == STEEP_FLOOR_EXPONENT {
                    1.0
                } else {
                    // Unbounded slope at the floor: the first cell's secant.
                    du.powf(2.0 * st.n) * erfc(st.c2 * du * du) / du
                };
                let second = -2.0 * u * zeta.powf(st.n) * st.c2 * g;
                st.c1 * (first + second)
            };
            let mut g_acc = 0.0;
            for k in 0..=cells {
                let u = k as f64 * du;
                if k > 0 {
                    let (a, b) = ((k - 1) as f64 * du, u);
                    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
                    g_acc += GAUSS_LEGENDRE_5
                        .iter()
                        .map(|&(xi, wi)| {
                            let uu = mid + half * xi;
                            wi * 2.0 * uu * m_at(uu)
                        })
                        .sum::<f64>()
                        * half;
                }
                let m = m_at(u);
                nodes[k * k_count + j] = [m, du * dm_du(u), g_acc, du * 2.0 * u * m];
            }
        }
        HeightTables {
            stations: k_count,
            cells,
            du,
            inv_du: 1.0 / du,
            nodes,
        }
    }

    /// Highest tabulated `zeta`.
    pub(super) fn zeta_max(&self) -> f64 {
        let u = self.du * self.cells as f64;
        u * u
    }

    /// `weights[j] f_j(zeta)` into `m[j]` and `weights[j] F_j(zeta)` into
    /// `g[j]` for stations `lo..=hi`.
    pub(super) fn eval(
        &self,
        zeta: f64,
        lo: usize,
        hi: usize,
        weights: &[f64],
        m: &mut [f64; MAX_STATIONS],
        g: &mut [f64; MAX_STATIONS],
    ) {
        let (k, t) = self.u_position(zeta);
        let h = eval_hermite_basis(t);
        let base0 = k * self.stations;
        let base1 = base0 + self.stations;
        for j in lo..=hi.min(self.stations - 1) {
            let (Some(a), Some(b)) = (self.nodes.get(base0 + j), self.nodes.get(base1 + j)) else {
                return;
            };
            // Slopes are pre-scaled by the cell width.
            let w = weights.get(j).copied().unwrap_or(0.0);
            m[j] = w * interpolate_hermite(h, a[0], a[1], b[0], b[1], 1.0);
            g[j] = w * interpolate_hermite(h, a[2], a[3], b[2], b[3], 1.0);
        }
    }

    /// Cell index and position in it of `zeta` (clamped to the table).
    fn u_position(&self, zeta: f64) -> (usize, f64) {
        let pos = zeta.max(0.0).sqrt() * self.inv_du;
        // `as` saturates (NaN -> 0), so the index is always in range.
        let k = (pos as usize).min(self.cells - 1);
        let t = (pos - k as f64).clamp(0.0, 1.0);
        (k, t)
    }
}
