//! The pixel-to-grid map's Jacobian and its model uncertainty, for
//! propagating pixel uncertainty (docs/design.md §4).
//!
//! [`GridMapper::map_with_jacobian`] differentiates whichever map the mode
//! uses (local cell map, lens model, global homography, or the hybrid blend)
//! by central differences of [`JACOBIAN_STEP_PX`]; every map is continuous,
//! so a step across a cell edge is still a fair derivative.
//! [`GridMapper::model_variance_m2`] adds the lens model's own residual for
//! pixels the lens model mapped outside the grid. Left to callers: the pixel
//! covariance, and what to do with the grid covariance.

use super::{GridError, GridMapper, GridPoint, MapMode};
use nalgebra::Matrix2;

/// Central-difference step of the map's Jacobian, px.
pub const JACOBIAN_STEP_PX: f64 = 1e-3;

impl GridMapper {
    /// [`GridMapper::map`] and `d(d, h) / d(u, v)`, m/px.
    pub fn map_with_jacobian(
        &self,
        mode: MapMode,
        u_px: f64,
        v_px: f64,
    ) -> Result<(GridPoint, Matrix2<f64>), GridError> {
        let p = self.map(mode, u_px, v_px)?;
        let e = JACOBIAN_STEP_PX;
        let diff = |du: f64, dv: f64| -> Result<[f64; 2], GridError> {
            let a = self.map(mode, u_px + du, v_px + dv)?;
            let b = self.map(mode, u_px - du, v_px - dv)?;
            Ok([(a.d_m - b.d_m) / (2.0 * e), (a.h_m - b.h_m) / (2.0 * e)])
        };
        let cu = diff(e, 0.0)?;
        let cv = diff(0.0, e)?;
        Ok((p, Matrix2::new(cu[0], cv[0], cu[1], cv[1])))
    }

    /// Variance per grid axis, m^2, that the map itself adds at `p`: half the
    /// square of the lens model's RMS residual at the dots when the lens
    /// model mapped a pixel outside the grid, else 0.
    pub fn model_variance_m2(&self, mode: MapMode, p: &GridPoint) -> f64 {
        match (mode, &self.lens) {
            (MapMode::Hybrid | MapMode::Lens, Ok(l)) if p.outside_grid || mode == MapMode::Lens => {
                0.5 * (l.dot_rms_mm * 1e-3).powi(2)
            }
            _ => 0.0,
        }
    }
}
