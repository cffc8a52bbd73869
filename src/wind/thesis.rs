//! The study's vortex (section 3.1): tangential velocity by Eq. 3.1-3.3,
//! radial velocity by Eq. 3.4 with the Table 3.1 constants, vertical velocity
//! from mass continuity, cyclostrophic pressure.
//!
//! Write `x = r/rc`, `zeta = z/rc`, `v(x) = Vtheta/Vmax` and, for station `j`
//! of the radial table (`x_j`, `C1`, `C2`, `n`),
//! `f_j(zeta) = C1 zeta^n erfc(C2 zeta)` (Eq. 3.4 divided by `Vmax(r)`).
//!
//! * **Vtheta** (Eq. 3.1-3.3): `v = x` for `x < 1`, `v = 1` up to
//!   [`FLAT_END_OVER_RC`], `v = 1.2 x^-0.9` beyond; constant with height.
//!   The study prints the end of the flat part as 1.224; there
//!   `1.2 * 1.224^-0.9 = 1.00041`, so taken literally Vtheta would jump by
//!   0.04 %. The flat part here ends where the power law equals 1,
//!   `x = 1.2^(1/0.9) = 1.224557`, which rounds to the printed value and
//!   makes Vtheta continuous.
//! * **Vr** (Eq. 3.4): at each station, `Vr = f_j(zeta) Vtheta(r_j)` (to the
//!   height table's interpolation error, ~1e-10 Vmax; "Vmax(r)" read as the
//!   tangential speed at the station). The
//!   study gives nothing between, inside or beyond the stations, so this
//!   module interpolates the radial mass flux `m(x, zeta) = x Vr / Vmax`:
//!   - between stations: cubic Hermite in `x` with Catmull-Rom slopes
//!     `(m_{j+1} - m_{j-1}) / (x_{j+1} - x_{j-1})` at the inner stations, so
//!     `m` is C1 in `r`;
//!   - inside the first station: `Vr(r, z) = (r / r_1) Vr(r_1, z)`, i.e.
//!     `m = m_1 (x / x_1)^2`: zero on the axis, and the slope of `m` at `x_1`
//!     (`2 m_1 / x_1`) is the one the Hermite piece beyond uses, so `m` stays
//!     C1 there. (This makes the core's Vz uniform across the core: the
//!     outflow at `rc` of Table 3.1 is fed by a downdraft of
//!     `-2 Vmax F_1(zeta)`, about `-0.23 Vmax` aloft.)
//!   - beyond the last station: Eq. 3.4 with the last station's constants
//!     and `Vmax(r) = Vtheta(r)`, i.e. `Vr = f_K(zeta) Vtheta(r)`, which
//!     decays like `r^-0.9`; the slope at `x_K` is matched. (With a single
//!     station only the value is matched there, and Vz jumps at it.)
//! * **Vz** from continuity, `(1/r) d(r Vr)/dr + dVz/dz = 0`, `Vz = 0` on the
//!   floor. Because the interpolation is linear in the station profiles,
//!   `Vz = -Vmax (1/x) dm/dx` with each `f_j` replaced by its height
//!   integral `F_j(zeta) = int_0^zeta f_j`; and because `m` is C1 in `r`, Vz
//!   is continuous. `f_j` and `F_j` are tabulated at build time on a uniform
//!   grid in `u = sqrt(zeta)` (fine near the floor where `zeta^n` with
//!   `n = 0.02` is steep) with their exact `u`-derivatives, and read back by
//!   cubic Hermite interpolation; `F_j` is integrated cell by cell with
//!   5-point Gauss-Legendre. Above the table (`erfc` negligible) both are
//!   held at their last values.
//! * **Pressure**: cyclostrophic, `dP/dr = rho Vtheta^2 / r`, `P -> 0` far
//!   away, in closed form per Vtheta segment; constant with height.
//!
//! Below the floor (`z < 0`) the field is that at `z = 0`.

use super::special::erfc;
use super::{from_cylindrical, height_above_floor, ParamError, WindField};
use crate::Vec3;

/// The end of the flat part of Vtheta as printed (Eq. 3.2), `r/rc`.
pub const FLAT_END_PRINTED_OVER_RC: f64 = 1.224;
/// Coefficient of the outer power law, Eq. 3.3.
pub const OUTER_COEFFICIENT: f64 = 1.2;
/// Exponent of the outer power law, Eq. 3.3.
pub const OUTER_EXPONENT: f64 = -0.9;
/// End of the flat part used here, `r/rc`: where `1.2 x^-0.9 = 1`, i.e.
/// `1.2^(1/0.9)` (the printed 1.224 rounded it).
pub const FLAT_END_OVER_RC: f64 = 1.224_557_442_812_217_7;
/// Most radial stations a profile table may have.
pub const MAX_STATIONS: usize = 16;
/// Cells of the height table (uniform in `sqrt(z/rc)`).
pub const TABLE_CELLS: usize = 2048;
/// Fewest cells [`ThesisVortex::with_table_cells`] accepts.
pub const MIN_TABLE_CELLS: usize = 4;
/// `erfc` argument beyond which a profile counts as zero (`erfc(6) = 2e-17`):
/// the table reaches `z/rc = ERFC_NEGLIGIBLE_ARG / min C2`.
pub const ERFC_NEGLIGIBLE_ARG: f64 = 6.0;
/// Highest `z/rc` the table reaches whatever `C2` is.
pub const Z_OVER_RC_TABLE_CAP: f64 = 1000.0;
/// Exponents `n` below this have an unbounded slope `zeta^(n-1)` at the
/// floor; the table's first cell then uses the secant slope at `zeta = 0`.
const STEEP_FLOOR_EXPONENT: f64 = 0.5;

/// Table 3.1 (Vane 5): the radial-velocity constants at `r/rc = 1, 2, 3, 4`.
pub const TABLE_3_1: [RadialStation; 4] = [
    RadialStation {
        r_over_rc: 1.0,
        c1: 18.84,
        c2: 2.28,
        n: 3.21,
    },
    RadialStation {
        r_over_rc: 2.0,
        c1: -2.35,
        c2: 3.74,
        n: 1.00,
    },
    RadialStation {
        r_over_rc: 3.0,
        c1: -2.40,
        c2: 3.16,
        n: 0.69,
    },
    RadialStation {
        r_over_rc: 4.0,
        c1: -0.40,
        c2: 0.17,
        n: 0.02,
    },
];

/// Nodes and weights of 5-point Gauss-Legendre quadrature on [-1, 1].
const GAUSS_LEGENDRE_5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// One radial station of Eq. 3.4: at `r = r_over_rc * rc`,
/// `Vr = c1 (z/rc)^n erfc(c2 z/rc) Vtheta(r)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialStation {
    /// Station radius over the core radius.
    pub r_over_rc: f64,
    /// `C1` (sign gives the direction: positive is outward).
    pub c1: f64,
    /// `C2`, > 0.
    pub c2: f64,
    /// `n`, >= 0.
    pub n: f64,
}

impl RadialStation {
    /// `Vr / Vmax(r)` at `zeta = z/rc` (0 for `zeta <= 0` unless `n = 0`).
    pub fn profile(&self, zeta: f64) -> f64 {
        let zeta = zeta.max(0.0);
        self.c1 * zeta.powf(self.n) * erfc(self.c2 * zeta)
    }
}

/// `Vtheta / Vmax` at `x = r/rc` (Eq. 3.1-3.3 with the flat part ending at
/// [`FLAT_END_OVER_RC`]).
pub fn v_theta_shape(x: f64) -> f64 {
    let x = x.abs();
    if x < 1.0 {
        x
    } else if x < FLAT_END_OVER_RC {
        1.0
    } else {
        OUTER_COEFFICIENT * x.powf(OUTER_EXPONENT)
    }
}

/// `d(x v(x))/dx` (right derivative at the kinks).
fn x_v_slope(x: f64) -> f64 {
    if x < 1.0 {
        2.0 * x
    } else if x < FLAT_END_OVER_RC {
        1.0
    } else {
        OUTER_COEFFICIENT * (1.0 + OUTER_EXPONENT) * x.powf(OUTER_EXPONENT)
    }
}

/// `int_x^inf v(x')^2 / x' dx'`: the cyclostrophic pressure deficit over
/// `rho Vmax^2` at `x = r/rc`.
fn pressure_deficit_shape(x: f64) -> f64 {
    let x = x.abs();
    let two_e = 2.0 * OUTER_EXPONENT;
    let a2 = OUTER_COEFFICIENT * OUTER_COEFFICIENT;
    let outer = |x: f64| a2 * x.powf(two_e) / -two_e;
    if x >= FLAT_END_OVER_RC {
        outer(x)
    } else if x >= 1.0 {
        (FLAT_END_OVER_RC / x).ln() + outer(FLAT_END_OVER_RC)
    } else {
        0.5 * (1.0 - x * x) + FLAT_END_OVER_RC.ln() + outer(FLAT_END_OVER_RC)
    }
}

/// Cubic Hermite basis `(h00, h10, h01, h11)` at `t` in [0, 1].
fn hermite(t: f64) -> [f64; 4] {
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
fn hermite_slope(t: f64) -> [f64; 4] {
    let t2 = t * t;
    [
        6.0 * t2 - 6.0 * t,
        3.0 * t2 - 4.0 * t + 1.0,
        -6.0 * t2 + 6.0 * t,
        3.0 * t2 - 2.0 * t,
    ]
}

/// Height tables of every station: `M_j = x_j v(x_j) f_j` and its integral
/// `G_j = int_0^zeta M_j`, each with its `u`-derivative, on `u = sqrt(zeta)`.
#[derive(Clone)]
struct HeightTables {
    stations: usize,
    cells: usize,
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
    fn build(stations: &[RadialStation], cells: usize) -> Self {
        let min_c2 = stations.iter().map(|s| s.c2).fold(f64::INFINITY, f64::min);
        let zeta_max = (ERFC_NEGLIGIBLE_ARG / min_c2).min(Z_OVER_RC_TABLE_CAP);
        let u_max = zeta_max.sqrt();
        let du = u_max / cells as f64;
        let k_count = stations.len();
        let mut nodes = vec![[0.0; 4]; (cells + 1) * k_count];
        for (j, st) in stations.iter().enumerate() {
            let w = st.r_over_rc * v_theta_shape(st.r_over_rc);
            let m_at = |u: f64| w * st.profile(u * u);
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
                w * st.c1 * (first + second)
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
    fn zeta_max(&self) -> f64 {
        let u = self.du * self.cells as f64;
        u * u
    }

    /// `M_j(zeta)` into `m[j]` and `G_j(zeta)` into `g[j]` for stations
    /// `lo..=hi`.
    fn eval(
        &self,
        zeta: f64,
        lo: usize,
        hi: usize,
        m: &mut [f64; MAX_STATIONS],
        g: &mut [f64; MAX_STATIONS],
    ) {
        let (k, t) = self.u_position(zeta);
        let h = hermite(t);
        let base0 = k * self.stations;
        let base1 = base0 + self.stations;
        for j in lo..=hi.min(self.stations - 1) {
            let (Some(a), Some(b)) = (self.nodes.get(base0 + j), self.nodes.get(base1 + j)) else {
                return;
            };
            m[j] = h[0] * a[0] + h[1] * a[1] + h[2] * b[0] + h[3] * b[1];
            g[j] = h[0] * a[2] + h[1] * a[3] + h[2] * b[2] + h[3] * b[3];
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

/// The slope `dm/dx` at a station node as a combination of two station
/// values: `w_lo * vals[lo] + w_hi * vals[hi]`.
#[derive(Debug, Clone, Copy)]
struct NodeSlope {
    lo: usize,
    w_lo: f64,
    hi: usize,
    w_hi: f64,
}

impl NodeSlope {
    fn of(&self, vals: &[f64; MAX_STATIONS]) -> f64 {
        self.w_lo * vals[self.lo] + self.w_hi * vals[self.hi]
    }
}

/// The study's trajectory vortex (see the module docs for every choice).
#[derive(Debug, Clone)]
pub struct ThesisVortex {
    rc: f64,
    vmax: f64,
    rho: f64,
    stations: Vec<RadialStation>,
    xs: Vec<f64>,
    /// Slope of `m` at each station node.
    slopes: Vec<NodeSlope>,
    /// `x_K v(x_K)`: normalises the tail shape `x v(x) / (x_K v(x_K))`.
    tail_norm: f64,
    tables: HeightTables,
}

impl ThesisVortex {
    /// A vortex with core radius `rc` (m), peak tangential speed `vmax`
    /// (m/s), radial stations (e.g. [`TABLE_3_1`]) and air density `rho`
    /// (kg/m^3, for the pressure), with [`TABLE_CELLS`] height cells.
    pub fn new(
        core_radius_m: f64,
        v_theta_max_mps: f64,
        stations: &[RadialStation],
        air_density_kgpm3: f64,
    ) -> Result<Self, ParamError> {
        Self::with_table_cells(
            core_radius_m,
            v_theta_max_mps,
            stations,
            air_density_kgpm3,
            TABLE_CELLS,
        )
    }

    /// As [`ThesisVortex::new`] with `cells` height-table cells (at least
    /// [`MIN_TABLE_CELLS`]); the continuity residual of Vz falls as they grow.
    pub fn with_table_cells(
        core_radius_m: f64,
        v_theta_max_mps: f64,
        stations: &[RadialStation],
        air_density_kgpm3: f64,
        cells: usize,
    ) -> Result<Self, ParamError> {
        positive("core_radius_m", core_radius_m)?;
        positive("v_theta_max_mps", v_theta_max_mps)?;
        positive("air_density_kgpm3", air_density_kgpm3)?;
        if cells < MIN_TABLE_CELLS {
            return Err(ParamError::new(
                "table_cells",
                cells,
                format!("must be >= {MIN_TABLE_CELLS}"),
            ));
        }
        validate_stations(stations)?;
        let xs: Vec<f64> = stations.iter().map(|s| s.r_over_rc).collect();
        let last = xs.len() - 1;
        let xk = xs[last];
        let tail_norm = xk * v_theta_shape(xk);
        let slopes = (0..=last)
            .map(|j| {
                if j == last {
                    // Matches the tail m = M_K x v(x) / (x_K v(x_K)).
                    NodeSlope {
                        lo: last,
                        w_lo: x_v_slope(xk) / tail_norm,
                        hi: last,
                        w_hi: 0.0,
                    }
                } else if j == 0 {
                    // Matches the core m = M_1 (x / x_1)^2.
                    NodeSlope {
                        lo: 0,
                        w_lo: 2.0 / xs[0],
                        hi: 0,
                        w_hi: 0.0,
                    }
                } else {
                    // Catmull-Rom.
                    let w = 1.0 / (xs[j + 1] - xs[j - 1]);
                    NodeSlope {
                        lo: j - 1,
                        w_lo: -w,
                        hi: j + 1,
                        w_hi: w,
                    }
                }
            })
            .collect();
        Ok(ThesisVortex {
            rc: core_radius_m,
            vmax: v_theta_max_mps,
            rho: air_density_kgpm3,
            stations: stations.to_vec(),
            slopes,
            tail_norm,
            xs,
            tables: HeightTables::build(stations, cells),
        })
    }

    /// The radial stations in use.
    pub fn stations(&self) -> &[RadialStation] {
        &self.stations
    }

    /// Peak tangential speed, m/s.
    pub fn v_theta_max_mps(&self) -> f64 {
        self.vmax
    }

    /// `(Vr, Vtheta, Vz)` in m/s at radius `r` (m) and height `z` (m).
    pub fn cylindrical(&self, r: f64, z: f64) -> Vec3 {
        let x = r.abs() / self.rc;
        let zeta = height_above_floor(z) / self.rc;
        let v = v_theta_shape(x);
        let (vr, vz) = self.radial_vertical(x, zeta, v);
        Vec3::new(vr, self.vmax * v, vz)
    }

    /// `(Vr, Vz)` at `x = r/rc`, `zeta = z/rc >= 0`, given `v = v(x)`.
    fn radial_vertical(&self, x: f64, zeta: f64, v: f64) -> (f64, f64) {
        let mut m = [0.0; MAX_STATIONS];
        let mut g = [0.0; MAX_STATIONS];
        let xs = &self.xs;
        let last = xs.len() - 1;
        if x >= xs[last] {
            // Eq. 3.4 with the last station's constants, Vmax(r) = Vtheta(r).
            self.tables.eval(zeta, last, last, &mut m, &mut g);
            let xv_slope = if x >= FLAT_END_OVER_RC {
                (1.0 + OUTER_EXPONENT) * v
            } else {
                x_v_slope(x)
            };
            let vr = self.vmax * m[last] * v / self.tail_norm;
            let vz = -self.vmax * g[last] * xv_slope / (self.tail_norm * x);
            return (vr, vz);
        }
        if x < xs[0] {
            // Vr(x) = (x / x_1) Vr(x_1): m = M_1 (x / x_1)^2, Vz uniform.
            self.tables.eval(zeta, 0, 0, &mut m, &mut g);
            let inv = 1.0 / (xs[0] * xs[0]);
            return (self.vmax * m[0] * x * inv, -2.0 * self.vmax * g[0] * inv);
        }
        let mut i = 0;
        while i + 1 < last && x >= xs[i + 1] {
            i += 1;
        }
        let (s0, s1) = (self.slopes[i], self.slopes[i + 1]);
        self.tables
            .eval(zeta, s0.lo.min(i), s1.hi.max(i + 1), &mut m, &mut g);
        let h = xs[i + 1] - xs[i];
        let t = (x - xs[i]) / h;
        let b = hermite(t);
        let db = hermite_slope(t);
        let mm = b[0] * m[i] + b[1] * h * s0.of(&m) + b[2] * m[i + 1] + b[3] * h * s1.of(&m);
        let dg =
            (db[0] * g[i] + db[1] * h * s0.of(&g) + db[2] * g[i + 1] + db[3] * h * s1.of(&g)) / h;
        (self.vmax * mm / x, -self.vmax * dg / x)
    }
}

/// `value` must be finite and > 0.
pub(crate) fn positive(key: &str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(key, value, "must be finite and > 0"))
    }
}

/// Station checks: count, increasing positive radii, finite constants,
/// `C2 > 0`, `n >= 0`.
pub(crate) fn validate_stations(stations: &[RadialStation]) -> Result<(), ParamError> {
    if stations.is_empty() || stations.len() > MAX_STATIONS {
        return Err(ParamError::new(
            "radial.r_over_rc",
            format!("{} stations", stations.len()),
            format!("need 1 to {MAX_STATIONS} stations"),
        ));
    }
    let mut prev = 0.0;
    for (i, s) in stations.iter().enumerate() {
        if !(s.r_over_rc.is_finite() && s.r_over_rc > prev) {
            return Err(ParamError::new(
                format!("radial.r_over_rc[{i}]"),
                s.r_over_rc,
                "must be finite, > 0 and increasing",
            ));
        }
        prev = s.r_over_rc;
        if !s.c1.is_finite() {
            return Err(ParamError::new(
                format!("radial.c1[{i}]"),
                s.c1,
                "must be finite",
            ));
        }
        if !(s.c2.is_finite() && s.c2 > 0.0) {
            return Err(ParamError::new(
                format!("radial.c2[{i}]"),
                s.c2,
                "must be finite and > 0",
            ));
        }
        if !(s.n.is_finite() && s.n >= 0.0) {
            return Err(ParamError::new(
                format!("radial.n[{i}]"),
                s.n,
                "must be finite and >= 0",
            ));
        }
    }
    Ok(())
}

impl WindField for ThesisVortex {
    fn velocity(&self, p: Vec3, _t: f64) -> Vec3 {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        let [vr, vt, vz]: [f64; 3] = self.cylindrical(r, p[2]).into();
        from_cylindrical(p, vr, vt, vz)
    }

    fn pressure(&self, p: Vec3, _t: f64) -> f64 {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        -self.rho * self.vmax * self.vmax * pressure_deficit_shape(r / self.rc)
    }

    fn pressure_gradient(&self, p: Vec3, _t: f64) -> Vec3 {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        if r == 0.0 || !r.is_finite() {
            return Vec3::zeros();
        }
        let vt = self.vmax * v_theta_shape(r / self.rc);
        let dpdr = self.rho * vt * vt / r;
        Vec3::new(dpdr * p[0] / r, dpdr * p[1] / r, 0.0)
    }

    fn core_radius_m(&self) -> f64 {
        self.rc
    }

    fn describe(&self) -> Vec<String> {
        let list = |f: fn(&RadialStation) -> f64| {
            self.stations
                .iter()
                .map(|s| format!("{}", f(s)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        vec![
            format!(
                "wind model: thesis vortex (Crawford 2012 section 3.1), rc = {} m, Vtheta_max = {} m/s",
                self.rc, self.vmax
            ),
            format!(
                "Vtheta: Eq. 3.1-3.3, linear to rc, flat to {FLAT_END_OVER_RC:.6} rc (printed 1.224; \
                 where 1.2 (r/rc)^-0.9 = 1, so Vtheta is continuous), 1.2 (r/rc)^-0.9 Vmax beyond; constant with height"
            ),
            format!(
                "Vr: Eq. 3.4, Vr = C1 (z/rc)^n erfc(C2 z/rc) Vtheta(r) at r/rc = [{}], C1 = [{}], C2 = [{}], n = [{}]",
                list(|s| s.r_over_rc),
                list(|s| s.c1),
                list(|s| s.c2),
                list(|s| s.n)
            ),
            "Vr between stations: C1 cubic Hermite in r of r*Vr (Catmull-Rom slopes); inside the first station \
             Vr = (r/r1) Vr(r1, z) (zero on the axis); past the last station its constants with Vmax(r) = Vtheta(r)"
                .to_string(),
            format!(
                "Vz: from mass continuity of Vr, Vz = 0 on the floor (height table: {} cells uniform in sqrt(z/rc), \
                 z/rc <= {:.1}, held constant above)",
                self.tables.cells,
                self.tables.zeta_max()
            ),
            format!(
                "pressure: cyclostrophic dP/dr = rho Vtheta^2 / r, rho = {} kg/m^3, P -> 0 far away, P(0) = {:.2} Pa; \
                 constant with height",
                self.rho,
                -self.rho * self.vmax * self.vmax * pressure_deficit_shape(0.0)
            ),
            "below the floor (z < 0) the field is evaluated at z = 0".to_string(),
        ]
    }
    fn is_axisymmetric_steady(&self) -> bool {
        true
    }
    fn pressure_is_radial(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::testutil::{cyclostrophic_residual, divergence, Lcg};
    use crate::wind::to_cylindrical;
    use approx::assert_relative_eq;

    fn vane5() -> ThesisVortex {
        ThesisVortex::new(0.40, 9.7, &TABLE_3_1, 1.2).unwrap()
    }

    #[test]
    fn flat_end_is_where_the_power_law_meets_one() {
        assert_relative_eq!(
            FLAT_END_OVER_RC,
            1.2f64.powf(1.0 / 0.9),
            max_relative = 1e-15
        );
        assert_relative_eq!(1.2 * FLAT_END_OVER_RC.powf(-0.9), 1.0, max_relative = 1e-15);
        // The printed 1.224 would leave a 0.04 % step.
        assert_relative_eq!(
            1.2 * FLAT_END_PRINTED_OVER_RC.powf(-0.9),
            1.000_41,
            epsilon = 1e-5
        );
    }

    #[test]
    fn tangential_follows_eq_3_1_to_3_3() {
        let w = vane5();
        let vt = |r: f64| w.cylindrical(r, 0.2)[1];
        assert_relative_eq!(vt(0.0), 0.0);
        assert_relative_eq!(vt(0.2), 0.5 * 9.7, max_relative = 1e-14);
        assert_relative_eq!(vt(0.4), 9.7, max_relative = 1e-14);
        assert_relative_eq!(vt(0.45), 9.7, max_relative = 1e-14);
        assert_relative_eq!(vt(0.8), 1.2 * 2f64.powf(-0.9) * 9.7, max_relative = 1e-14);
        assert_relative_eq!(vt(2.0), 1.2 * 5f64.powf(-0.9) * 9.7, max_relative = 1e-14);
        // Same at every height.
        assert_relative_eq!(w.cylindrical(0.8, 1.5)[1], vt(0.8));
    }

    #[test]
    fn radial_matches_eq_3_4_at_the_stations() {
        let w = vane5();
        for st in TABLE_3_1 {
            let r = st.r_over_rc * 0.4;
            for z in [0.01, 0.05, 0.1, 0.2, 0.4, 0.8, 1.5] {
                let want = st.profile(z / 0.4) * 9.7 * v_theta_shape(st.r_over_rc);
                let got = w.cylindrical(r, z)[0];
                assert!(
                    (got - want).abs() < 2e-10 * 9.7,
                    "r/rc {} z {z}: {got} vs {want}",
                    st.r_over_rc
                );
            }
        }
        // Past the last station: Eq. 3.4 with its constants and Vmax(r) = Vtheta(r).
        let st = TABLE_3_1[3];
        let want = st.profile(0.3 / 0.4) * 9.7 * v_theta_shape(6.0);
        assert!((w.cylindrical(2.4, 0.3)[0] - want).abs() < 1e-9 * 9.7);
    }

    #[test]
    fn radial_and_vertical_are_continuous_and_vanish_on_the_axis() {
        let w = vane5();
        let eps = 1e-9;
        for z in [0.02, 0.1, 0.3, 1.0] {
            assert_eq!(w.cylindrical(0.0, z)[0], 0.0);
            assert!(w.cylindrical(1e-7, z)[0].abs() < 1e-5);
            for xb in [1.0, FLAT_END_OVER_RC, 2.0, 3.0, 4.0] {
                let r = xb * 0.4;
                let a = w.cylindrical(r - eps, z);
                let b = w.cylindrical(r + eps, z);
                for c in 0..3 {
                    assert!(
                        (a[c] - b[c]).abs() < 1e-6,
                        "component {c} jumps at r/rc = {xb}, z = {z}: {a:?} {b:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn vertical_is_zero_on_the_floor_and_below() {
        let w = vane5();
        for r in [0.0, 0.1, 0.4, 0.9, 1.7, 3.0] {
            assert_eq!(w.cylindrical(r, 0.0)[2], 0.0);
            assert_eq!(w.cylindrical(r, -0.5), w.cylindrical(r, 0.0));
        }
    }

    /// Largest continuity residual over random points, in units of Vmax/rc.
    fn worst_residual(w: &ThesisVortex, seed: u64) -> f64 {
        let mut rng = Lcg(seed);
        let mut worst = 0.0f64;
        for _ in 0..400 {
            let r = 0.005 + 2.5 * rng.next();
            let phi = std::f64::consts::TAU * rng.next();
            let z = 0.005 + 1.5 * rng.next();
            let x = r / 0.4;
            if [1.0, FLAT_END_OVER_RC].iter().any(|k| (x - k).abs() < 1e-3) {
                continue; // Vtheta kinks: the Cartesian stencil straddles them.
            }
            let d = divergence(w, Vec3::new(r * phi.cos(), r * phi.sin(), z));
            worst = worst.max(d.abs() / (9.7 / 0.4));
        }
        worst
    }

    #[test]
    fn continuity_holds_and_improves_with_the_table() {
        let coarse = ThesisVortex::with_table_cells(0.40, 9.7, &TABLE_3_1, 1.2, 32).unwrap();
        let fine = vane5();
        let (ec, ef) = (worst_residual(&coarse, 7), worst_residual(&fine, 7));
        assert!(ef < 1e-5, "fine residual {ef}");
        assert!(ef < ec / 100.0, "coarse {ec} fine {ef}");
    }

    #[test]
    fn cyclostrophic_pressure_balances_the_swirl() {
        let w = vane5();
        for r in [0.05, 0.3, 0.45, 0.7, 1.2, 2.5] {
            let res = cyclostrophic_residual(&w, 1.2, r, 0.3, 0.7);
            assert!(res.abs() < 1e-5 * 1.2 * 9.7 * 9.7 / 0.4, "r {r}: {res}");
        }
        assert!(w.pressure(Vec3::new(50.0, 0.0, 0.0), 0.0).abs() < 0.1);
        let p0 = -1.2 * 9.7 * 9.7 * (0.5 + FLAT_END_OVER_RC.ln() + 1.0 / 1.8);
        assert_relative_eq!(
            w.pressure(Vec3::new(0.0, 0.0, 0.7), 0.0),
            p0,
            max_relative = 1e-12
        );
    }

    #[test]
    fn analytic_gradient_matches_the_difference_default() {
        let w = vane5();
        for p in [[0.1, 0.2, 0.3], [0.5, -0.1, 0.0], [-1.0, 1.3, 2.0]] {
            let a = w.pressure_gradient(p.into(), 0.0);
            let n = crate::wind::central_gradient(
                |q| w.pressure(q, 0.0),
                p.into(),
                crate::wind::PRESSURE_GRADIENT_STEP_M,
            );
            for c in 0..3 {
                assert!(
                    (a[c] - n[c]).abs() < 1e-5 * (1.0 + a[c].abs()),
                    "{p:?}: {a:?} vs {n:?}"
                );
            }
        }
    }

    #[test]
    fn height_integral_of_a_linear_profile_is_exact() {
        // n = 1: int_0^inf zeta erfc(c zeta) d zeta = 1 / (4 c^2).
        let st = [RadialStation {
            r_over_rc: 2.0,
            c1: 1.0,
            c2: 3.74,
            n: 1.0,
        }];
        let w = ThesisVortex::new(1.0, 1.0, &st, 1.2).unwrap();
        let top = w.tables.zeta_max();
        let (mut m, mut g) = ([0.0; MAX_STATIONS], [0.0; MAX_STATIONS]);
        w.tables.eval(top, 0, 0, &mut m, &mut g);
        let wgt = 2.0 * v_theta_shape(2.0);
        assert_relative_eq!(g[0], wgt / (4.0 * 3.74 * 3.74), max_relative = 1e-12);
    }

    #[test]
    fn vz_is_sensible_for_vane_5() {
        // Outflow at rc near the floor feeds a downdraft in the core; the
        // inflow at 2-4 rc rises.
        let w = vane5();
        let at = |r: f64, z: f64| {
            to_cylindrical(Vec3::new(r, 0.0, z), w.velocity(Vec3::new(r, 0.0, z), 0.0))
        };
        assert!(at(0.4, 0.2)[0] > 0.0);
        assert!(at(0.8, 0.05)[0] < 0.0);
        // Inside the core Vr = (r/rc) Vr(rc), so the downdraft is uniform there.
        assert_relative_eq!(
            at(0.1, 0.3)[0],
            0.25 * at(0.4, 0.3)[0],
            max_relative = 1e-12
        );
        assert_relative_eq!(at(0.0, 0.6)[2], at(0.3, 0.6)[2], max_relative = 1e-12);
        assert!(at(0.0, 0.6)[2] < 0.0);
        for r in [0.0, 0.2, 0.4, 0.8, 1.2, 1.6, 2.4] {
            for z in [0.1, 0.5, 1.5] {
                let v = at(r, z);
                assert!(
                    v.iter().all(|c| c.is_finite() && c.abs() < 3.0 * 9.7),
                    "{r} {z}: {v:?}"
                );
            }
        }
    }

    #[test]
    fn bad_parameters_are_rejected() {
        assert!(ThesisVortex::new(0.0, 9.7, &TABLE_3_1, 1.2).is_err());
        assert!(ThesisVortex::new(0.4, f64::NAN, &TABLE_3_1, 1.2).is_err());
        let mut st = TABLE_3_1;
        st[2].r_over_rc = 1.5;
        let e = ThesisVortex::new(0.4, 9.7, &st, 1.2).unwrap_err();
        assert_eq!(e.key, "radial.r_over_rc[2]");
        let mut st = TABLE_3_1;
        st[1].c2 = 0.0;
        assert_eq!(
            ThesisVortex::new(0.4, 9.7, &st, 1.2).unwrap_err().key,
            "radial.c2[1]"
        );
        assert!(ThesisVortex::new(0.4, 9.7, &[], 1.2).is_err());
    }

    #[test]
    fn non_finite_points_do_not_panic() {
        let w = vane5();
        for p in [
            [f64::NAN, 0.0, 0.1],
            [0.1, 0.1, f64::INFINITY],
            [f64::INFINITY, 0.0, 0.0],
        ] {
            let _ = w.velocity(p.into(), 0.0);
            let _ = w.pressure(p.into(), 0.0);
            let _ = w.pressure_gradient(p.into(), 0.0);
        }
    }

    #[test]
    fn other_station_sets_work() {
        let one = [RadialStation {
            r_over_rc: 1.5,
            c1: -1.0,
            c2: 1.0,
            n: 0.5,
        }];
        let two = [
            RadialStation {
                r_over_rc: 0.5,
                c1: 2.0,
                c2: 2.0,
                n: 0.0,
            },
            RadialStation {
                r_over_rc: 3.0,
                c1: -1.0,
                c2: 0.5,
                n: 0.3,
            },
        ];
        for st in [&one[..], &two[..]] {
            let w = ThesisVortex::with_table_cells(0.3, 5.0, st, 1.2, 64).unwrap();
            for x in [0.0, 0.2, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0] {
                for z in [0.0, 0.01, 0.3, 2.0, 100.0] {
                    let c = w.cylindrical(x * 0.3, z);
                    assert!(c.iter().all(|v| v.is_finite()), "{x} {z}: {c:?}");
                }
                let a = w.cylindrical(x * 0.3 - 1e-9, 0.2)[0];
                let b = w.cylindrical(x * 0.3 + 1e-9, 0.2)[0];
                assert!((a - b).abs() < 1e-6);
            }
            assert_eq!(w.cylindrical(0.0, 0.2)[0], 0.0);
        }
        // The Debug form stays short (no table dump).
        assert!(format!("{:?}", vane5()).len() < 2000);
    }

    #[test]
    #[ignore = "timing by hand: cargo test --release -- --ignored --nocapture"]
    fn time_velocity() {
        let w = vane5();
        let n = 2_000_000;
        let mut acc = 0.0;
        let t0 = std::time::Instant::now();
        for i in 0..n {
            let f = i as f64 / n as f64;
            let p = [0.3 + 1.5 * f, 0.2 - 0.4 * f, 0.05 + 0.9 * f];
            acc += w.velocity(std::hint::black_box(p.into()), 0.0)[2];
        }
        let dt = t0.elapsed().as_secs_f64();
        println!(
            "thesis velocity(): {:.1} ns/call (checksum {acc})",
            dt / n as f64 * 1e9
        );
    }
}
