//! A tabulated copy of a steady axisymmetric wind field, for speed.
//!
//! The study's vortex costs about 100 ns per velocity (erf and powers at
//! every call); a trajectory needs hundreds of calls, an ensemble millions.
//! [`TabulatedWind`] samples `(Vr, Vtheta, Vz)` once on a regular `(r, z)`
//! grid and interpolates bilinearly. Outside the grid it asks the exact
//! field; pressure always comes from the exact field. The grid has a node on
//! `r = rc`, where the study's `Vtheta` has its corner; at the other corner
//! (`1.2246 rc`) the bilinear error is below `slope jump x dr / 4`, about
//! 0.1 % of `Vmax` with the default spacing. Within two cells of the floor,
//! where the study's `Vr` profiles rise almost discontinuously, the exact
//! field is used. A test bounds the error.

use super::WindField;
use crate::Vec3;

/// Grid cells per core radius along `r`.
pub const CELLS_PER_RC_R: f64 = 200.0;
/// Grid cells per core radius along `z`.
pub const CELLS_PER_RC_Z: f64 = 40.0;
/// Radial extent of the table, core radii.
pub const EXTENT_RC_R: f64 = 8.0;
/// Vertical extent of the table, core radii (at least [`MIN_EXTENT_Z_M`]).
pub const EXTENT_RC_Z: f64 = 6.0;
/// Below this many vertical cells above the floor the exact field is used.
pub const FLOOR_EXACT_CELLS: f64 = 2.0;
/// Smallest vertical extent, m.
pub const MIN_EXTENT_Z_M: f64 = 2.0;

/// A bilinear table of a steady axisymmetric field.
#[derive(Debug)]
pub struct TabulatedWind<'a> {
    inner: &'a dyn WindField,
    dr: f64,
    dz: f64,
    nr: usize,
    nz: usize,
    /// `(Vr, Vtheta, Vz)` at node `(i, j)`, index `j * nr + i`.
    nodes: Vec<[f64; 3]>,
}

impl<'a> TabulatedWind<'a> {
    /// Tabulate `inner`; `None` when it is not steady and axisymmetric.
    pub fn new(inner: &'a dyn WindField) -> Option<Self> {
        if !inner.is_axisymmetric_steady() {
            return None;
        }
        let rc = inner.core_radius_m();
        if !(rc.is_finite() && rc > 0.0) {
            return None;
        }
        let dr = rc / CELLS_PER_RC_R;
        let z_max = (EXTENT_RC_Z * rc).max(MIN_EXTENT_Z_M);
        let nz = (z_max / (rc / CELLS_PER_RC_Z)).ceil() as usize + 1;
        let dz = z_max / (nz - 1) as f64;
        let nr = (EXTENT_RC_R * CELLS_PER_RC_R).round() as usize + 1;
        let mut nodes = Vec::with_capacity(nr * nz);
        for j in 0..nz {
            let z = j as f64 * dz;
            for i in 0..nr {
                // At theta = 0, x is radial and y tangential.
                nodes.push(inner.velocity(Vec3::new(i as f64 * dr, 0.0, z), 0.0).into());
            }
        }
        Some(TabulatedWind {
            inner,
            dr,
            dz,
            nr,
            nz,
            nodes,
        })
    }

    /// Memory held by the table, bytes.
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<[f64; 3]>()
    }

    /// Interpolated `(Vr, Vtheta, Vz)` at `(r, z)`, or `None` off the grid.
    #[inline]
    fn cylindrical(&self, r: f64, z: f64) -> Option<[f64; 3]> {
        let x = r / self.dr;
        let y = z / self.dz;
        // Near the floor Eq. 3.4 profiles with small n (0.02 at 4 rc) rise
        // from 0 almost at once: no table resolves that, so ask the exact field.
        if y < FLOOR_EXACT_CELLS {
            return None;
        }
        // Both are >= 0 (NaN fails the test below), so truncation is floor
        // (and avoids a libm call on baseline x86-64).
        if x.is_nan() || y.is_nan() || x < 0.0 {
            return None;
        }
        let (i, j) = (x as usize, y as usize);
        if i + 1 >= self.nr || j + 1 >= self.nz {
            return None;
        }
        let (tx, ty) = (x - i as f64, y - j as f64);
        let k = j * self.nr + i;
        let (a, b) = (self.nodes.get(k)?, self.nodes.get(k + 1)?);
        let (c, d) = (
            self.nodes.get(k + self.nr)?,
            self.nodes.get(k + self.nr + 1)?,
        );
        let lerp = |m: usize| {
            let lo = a[m] + (b[m] - a[m]) * tx;
            let hi = c[m] + (d[m] - c[m]) * tx;
            lo + (hi - lo) * ty
        };
        Some([lerp(0), lerp(1), lerp(2)])
    }
}

impl WindField for TabulatedWind<'_> {
    #[inline]
    fn velocity(&self, p: Vec3, t: f64) -> Vec3 {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        match self.cylindrical(r, p[2]) {
            Some([vr, vt, vz]) if r > 0.0 => {
                let (c, s) = (p[0] / r, p[1] / r);
                Vec3::new(vr * c - vt * s, vr * s + vt * c, vz)
            }
            Some([_, _, vz]) => Vec3::new(0.0, 0.0, vz),
            None => self.inner.velocity(p, t),
        }
    }
    forward_wind_field!(inner: pressure, pressure_gradient, core_radius_m, pressure_is_radial);
    fn describe(&self) -> Vec<String> {
        let mut lines = self.inner.describe();
        lines.push(format!(
            "velocity tabulated for speed: bilinear on dr = {:.2} mm, dz = {:.2} mm out to r = {:.2} m, z = {:.2} m (exact field beyond and below z = {:.1} mm)",
            self.dr * 1e3,
            self.dz * 1e3,
            self.dr * (self.nr - 1) as f64,
            self.dz * (self.nz - 1) as f64,
            self.dz * FLOOR_EXACT_CELLS * 1e3
        ));
        lines
    }
    fn is_axisymmetric_steady(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::VortexConfig;

    #[test]
    fn table_follows_the_thesis_vortex_closely() {
        let field = VortexConfig::thesis_vane5().build().unwrap();
        let tab = TabulatedWind::new(field.as_ref()).unwrap();
        let mut rng = crate::rng::Rng::seed_from(3);
        let mut worst: f64 = 0.0;
        for _ in 0..20_000 {
            let p = [
                (rng.uniform() - 0.5) * 4.0,
                (rng.uniform() - 0.5) * 4.0,
                rng.uniform() * 1.5,
            ];
            let a = field.velocity(p.into(), 0.0);
            let b = tab.velocity(p.into(), 0.0);
            for k in 0..3 {
                worst = worst.max((a[k] - b[k]).abs());
            }
        }
        // 0.2 % of Vmax = 9.7 m/s.
        assert!(worst < 0.02, "worst {worst} m/s");
        // Off the grid: the exact field.
        let far = [9.0, 0.5, 0.3];
        assert_eq!(
            tab.velocity(far.into(), 0.0),
            field.velocity(far.into(), 0.0)
        );
    }
}
