//! The hybrid map outside the grid cells (docs/design.md §4).
//!
//! Inside a complete cell the local map is used unchanged. Outside, the
//! camera's fitted lens model ([`super::lens`]) maps the pixel, and the local
//! map's disagreement with it at the nearest point `q` of the nearest cell is
//! added back with a weight that falls smoothly from 1 at the grid's edge to 0
//! at [`BLEND_CELLS`] cells out: with `delta` the distance outside in cells
//! and `w = smoothstep(delta / BLEND_CELLS)`,
//! `map = lens(p) + (1 - w) (local(lens^-1(q)) - q)`. At the edge this is the
//! local map itself, so nothing jumps there; beyond the blend it is the lens
//! model alone. Without a lens model the global homography is used, as the
//! local map does.
//!
//! Left to callers: warning when the lens model is not trusted
//! ([`GridMapper::lens_trusted`]).

use super::{GridMapper, MapMode};

/// Width of the band outside the grid cells over which the local map's
/// offset from the lens model fades out, in cells.
pub const BLEND_CELLS: f64 = 1.0;

/// The lens model is not trusted when its RMS residual at the dots exceeds
/// this multiple of the local map's leave-one-out RMS (and
/// [`LENS_TRUST_FLOOR_MM`]).
pub const UNTRUSTED_LENS_RATIO: f64 = 3.0;

/// Lens residuals at the dots up to this RMS, mm, are always trusted (a
/// noise-free local map's leave-one-out figure can be far smaller).
pub const LENS_TRUST_FLOOR_MM: f64 = 0.05;

/// `3 t^2 - 2 t^3` on `[0, 1]`, 0 below, 1 above.
#[inline]
fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl GridMapper {
    /// Grid point and distance outside (cells) of a pixel `p` in no cell,
    /// given its global-homography point `g`.
    pub(super) fn map_outside(&self, mode: MapMode, p: [f64; 2], g: [f64; 2]) -> ([f64; 2], f64) {
        let lens = match (mode, &self.lens) {
            (MapMode::Hybrid | MapMode::Lens, Ok(l)) => l.model.map_pixel(p[0], p[1], g),
            _ => None,
        };
        let Some(hit) = lens else {
            return (g, self.distance_outside(g));
        };
        let Some((delta, cell, q)) = self.cells.nearest(hit.dh) else {
            return (hit.dh, 0.0);
        };
        if mode == MapMode::Lens || delta >= BLEND_CELLS {
            return (hit.dh, delta);
        }
        let keep = 1.0 - smoothstep(delta / BLEND_CELLS);
        let offset = self
            .lens
            .as_ref()
            .ok()
            .and_then(|l| l.model.project(q))
            .and_then(|(pq, _)| self.cells.eval(cell, pq))
            .map_or([0.0, 0.0], |lq| [lq[0] - q[0], lq[1] - q[1]]);
        (
            [hit.dh[0] + keep * offset[0], hit.dh[1] + keep * offset[1]],
            delta,
        )
    }

    /// Distance, in cells, from grid point `g` to the nearest complete cell.
    pub(super) fn distance_outside(&self, g: [f64; 2]) -> f64 {
        self.cells.nearest(g).map_or(0.0, |n| n.0)
    }

    /// Whether the lens model's residual at the dots is within
    /// [`UNTRUSTED_LENS_RATIO`] of the local map's leave-one-out residual
    /// (false without a lens model).
    pub fn lens_trusted(&self) -> bool {
        self.lens.as_ref().is_ok_and(|l| {
            l.dot_rms_mm <= (UNTRUSTED_LENS_RATIO * self.report.loo_rms_mm).max(LENS_TRUST_FLOOR_MM)
        })
    }
}
