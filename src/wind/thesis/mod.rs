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
//!
//! The parts are one file each: `tangential` (Eq. 3.1-3.3 and the
//! pressure), `radial` (Eq. 3.4, Table 3.1, the station slopes) and
//! `vertical` (the height tables behind Vz); this file joins them into
//! [`ThesisVortex`]. Left to callers: any Vz or pressure other than these
//! ([`super::WithVertical`], [`super::WithCubicPressure`]) and translation.

mod radial;
mod tangential;
mod vertical;

pub(crate) use radial::validate_stations;
pub use radial::{RadialStation, MAX_STATIONS, TABLE_3_1};
pub use tangential::{
    v_theta_shape, TangentialShape, FLAT_END_OVER_RC, FLAT_END_PRINTED_OVER_RC, MAX_DECAY_EXPONENT,
    MIN_DECAY_EXPONENT, OUTER_COEFFICIENT, OUTER_EXPONENT,
};
pub use vertical::{ERFC_NEGLIGIBLE_ARG, MIN_TABLE_CELLS, TABLE_CELLS, Z_OVER_RC_TABLE_CAP};

use super::{eval_axisymmetric, height_above_floor, ParamError, WindField, BELOW_FLOOR_NOTE};
use crate::interp::{
    eval_hermite_basis, eval_hermite_basis_slope, find_bracket, interpolate_hermite,
};
use crate::Vec3;
use radial::{build_node_slopes, NodeSlope};
use std::sync::Arc;
use vertical::{shared_tables, HeightTables};

/// The study's trajectory vortex (see the module docs for every choice).
#[derive(Debug, Clone)]
pub struct ThesisVortex {
    rc: f64,
    vmax: f64,
    rho: f64,
    stations: Vec<RadialStation>,
    xs: Vec<f64>,
    /// Vtheta's shape (Eq. 3.1-3.3, outer decay exponent).
    shape: TangentialShape,
    /// Multiplier of each station's Vr (1: Table 3.1 as printed).
    vr_scale: Vec<f64>,
    /// `vr_scale_j x_j v(x_j)`: multiplies station `j`'s height tables.
    weights: Vec<f64>,
    /// Slope of `m` at each station node.
    slopes: Vec<NodeSlope>,
    /// `x_K v(x_K)`: normalises the tail shape `x v(x) / (x_K v(x_K))`.
    tail_norm: f64,
    tables: Arc<HeightTables>,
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
        validate_scales(core_radius_m, v_theta_max_mps, air_density_kgpm3)?;
        if cells < MIN_TABLE_CELLS {
            return Err(ParamError::new(
                "table_cells",
                cells,
                format!("must be >= {MIN_TABLE_CELLS}"),
            ));
        }
        validate_stations(stations)?;
        let xs: Vec<f64> = stations.iter().map(|s| s.r_over_rc).collect();
        let mut v = ThesisVortex {
            rc: core_radius_m,
            vmax: v_theta_max_mps,
            rho: air_density_kgpm3,
            stations: stations.to_vec(),
            xs,
            shape: TangentialShape::EQ_3_3,
            vr_scale: vec![1.0; stations.len()],
            weights: Vec::new(),
            slopes: Vec::new(),
            tail_norm: 1.0,
            tables: shared_tables(stations, cells),
        };
        v.update_shape();
        Ok(v)
    }

    /// The same vortex with outer decay exponent `decay_exponent` (Eq. 3.3
    /// has 0.9) and each station's Vr multiplied by `vr_scale[j]` (sign
    /// included; Vz follows by continuity). `vr_scale` needs one value per
    /// station.
    pub fn with_tuning(
        mut self,
        decay_exponent: f64,
        vr_scale: &[f64],
    ) -> Result<Self, ParamError> {
        self.shape = TangentialShape::with_decay_exponent(decay_exponent).ok_or_else(|| {
            ParamError::new(
                "parameters.decay_exponent",
                decay_exponent,
                format!("must be in {MIN_DECAY_EXPONENT}..={MAX_DECAY_EXPONENT}"),
            )
        })?;
        if vr_scale.len() != self.stations.len() {
            return Err(ParamError::new(
                "parameters.vr_scale",
                format!("{} values", vr_scale.len()),
                format!(
                    "needs one value per radial station ({})",
                    self.stations.len()
                ),
            ));
        }
        if let Some(i) = vr_scale.iter().position(|s| !s.is_finite()) {
            return Err(ParamError::new(
                format!("parameters.vr_scale[{i}]"),
                vr_scale[i],
                "must be finite",
            ));
        }
        self.vr_scale = vr_scale.to_vec();
        self.update_shape();
        Ok(self)
    }

    /// Recompute what depends on the tangential shape and the Vr scales.
    fn update_shape(&mut self) {
        let xk = self.xs[self.xs.len() - 1];
        self.tail_norm = xk * self.shape.v(xk);
        self.slopes = build_node_slopes(&self.xs, self.tail_norm, &self.shape);
        self.weights = self
            .xs
            .iter()
            .zip(&self.vr_scale)
            .map(|(&x, &s)| s * x * self.shape.v(x))
            .collect();
    }

    /// The tangential shape in use.
    pub fn tangential_shape(&self) -> TangentialShape {
        self.shape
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
        let v = self.shape.v(x);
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
            self.tables
                .eval(zeta, last, last, &self.weights, &mut m, &mut g);
            let xv_slope = if x >= self.shape.flat_end() {
                self.shape.x_v_slope_outer(v)
            } else {
                self.shape.x_v_slope(x)
            };
            let vr = self.vmax * m[last] * v / self.tail_norm;
            let vz = -self.vmax * g[last] * xv_slope / (self.tail_norm * x);
            return (vr, vz);
        }
        if x < xs[0] {
            // Vr(x) = (x / x_1) Vr(x_1): m = M_1 (x / x_1)^2, Vz uniform.
            self.tables.eval(zeta, 0, 0, &self.weights, &mut m, &mut g);
            let inv = 1.0 / (xs[0] * xs[0]);
            return (self.vmax * m[0] * x * inv, -2.0 * self.vmax * g[0] * inv);
        }
        // xs[0] <= x < xs[last]: the station interval holding x.
        let (i, t) = find_bracket(xs, x);
        let (s0, s1) = (self.slopes[i], self.slopes[i + 1]);
        let (lo, hi) = (s0.lo.min(i), s1.hi.max(i + 1));
        self.tables
            .eval(zeta, lo, hi, &self.weights, &mut m, &mut g);
        let h = xs[i + 1] - xs[i];
        let (b, db) = (eval_hermite_basis(t), eval_hermite_basis_slope(t));
        let mm = interpolate_hermite(b, m[i], s0.of(&m), m[i + 1], s1.of(&m), h);
        let dg = interpolate_hermite(db, g[i], s0.of(&g), g[i + 1], s1.of(&g), h) / h;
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

/// `value` must be finite and >= 0.
pub(crate) fn nonnegative(key: &str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(key, value, "must be finite and >= 0"))
    }
}

/// The scales every vortex model takes, checked in this order: core radius
/// (m), peak tangential speed (m/s) and air density (kg/m^3), each finite,
/// > 0 and within its range of [`crate::wind::limits`].
pub(crate) fn validate_scales(
    core_radius_m: f64,
    v_theta_max_mps: f64,
    air_density_kgpm3: f64,
) -> Result<(), ParamError> {
    use crate::wind::limits::{
        check_within, MAX_AIR_DENSITY_KGPM3, MAX_VORTEX_EXTENT_M, MAX_WIND_SPEED_MPS,
        MIN_AIR_DENSITY_KGPM3, MIN_CORE_RADIUS_M,
    };
    positive("core_radius_m", core_radius_m)?;
    positive("v_theta_max_mps", v_theta_max_mps)?;
    positive("air_density_kgpm3", air_density_kgpm3)?;
    let rc = (MIN_CORE_RADIUS_M, MAX_VORTEX_EXTENT_M);
    check_within("core_radius_m", core_radius_m, rc, "m")?;
    let v = (0.0, MAX_WIND_SPEED_MPS);
    check_within("v_theta_max_mps", v_theta_max_mps, v, "m/s")?;
    let rho = (MIN_AIR_DENSITY_KGPM3, MAX_AIR_DENSITY_KGPM3);
    check_within("air_density_kgpm3", air_density_kgpm3, rho, "kg/m^3")
}

impl WindField for ThesisVortex {
    impl_steady_radial_flags!();
    fn velocity(&self, p: Vec3, _t: f64) -> Vec3 {
        eval_axisymmetric(p, |r, z| self.cylindrical(r, z))
    }

    fn pressure(&self, p: Vec3, _t: f64) -> f64 {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        -self.rho * self.vmax * self.vmax * self.shape.pressure_deficit(r / self.rc)
    }

    fn pressure_gradient(&self, p: Vec3, _t: f64) -> Vec3 {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        if r == 0.0 || !r.is_finite() {
            return Vec3::zeros();
        }
        let vt = self.vmax * self.shape.v(r / self.rc);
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
            if self.shape == TangentialShape::EQ_3_3 {
                format!(
                    "Vtheta: Eq. 3.1-3.3, linear to rc, flat to {FLAT_END_OVER_RC:.6} rc (printed 1.224; \
                     where 1.2 (r/rc)^-0.9 = 1, so Vtheta is continuous), 1.2 (r/rc)^-0.9 Vmax beyond; constant with height"
                )
            } else {
                let b = self.shape.decay_exponent();
                format!(
                    "Vtheta: Eq. 3.1-3.3 with outer decay exponent {b} (printed 0.9): linear to rc, flat to {:.6} rc \
                     (where 1.2 (r/rc)^-{b} = 1), 1.2 (r/rc)^-{b} Vmax beyond; constant with height",
                    self.shape.flat_end()
                )
            },
            format!(
                "Vr: Eq. 3.4, Vr = C1 (z/rc)^n erfc(C2 z/rc) Vtheta(r) at r/rc = [{}], C1 = [{}], C2 = [{}], n = [{}]",
                list(|s| s.r_over_rc),
                list(|s| s.c1),
                list(|s| s.c2),
                list(|s| s.n)
            ) + &if self.vr_scale.iter().all(|&k| k == 1.0) {
                String::new()
            } else {
                format!(
                    ", each station's Vr times [{}] (parameters.vr_scale)",
                    self.vr_scale
                        .iter()
                        .map(|k| format!("{k}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            },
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
                -self.rho * self.vmax * self.vmax * self.shape.pressure_deficit(0.0)
            ),
            BELOW_FLOOR_NOTE.to_string(),
        ]
    }
}

#[cfg(test)]
mod tests;
