//! A pinhole lens model of one camera, fitted to its grid dots (a planar,
//! single-view calibration in the manner of Zhang 2000; not in the study,
//! docs/design.md §4).
//!
//! The camera's projection centre `C` is known from the rig file, and the
//! grid is the plane `y = l`, so grid point `(d, h)` is the rig point
//! `X = (d, l, h)`. The model is
//!
//! * `q = R (X - C)`, `x = q0 / q2`, `y = q1 / q2` (camera axes right, down,
//!   forward, the rows of `R`);
//! * radial and tangential distortion (the OpenCV/Brown model):
//!   `x' = x (1 + k1 r^2 + k2 r^4) + 2 p1 x y + p2 (r^2 + 2 x^2)`,
//!   `y' = y (1 + k1 r^2 + k2 r^4) + p1 (r^2 + 2 y^2) + 2 p2 x y`;
//! * pixel `(cx + f x', cy + f y')`.
//!
//! [`LensModel::map_pixel`] inverts it for one pixel by Newton's method on
//! the grid coordinates, started from a caller's guess, and returns the
//! Jacobian `d(d, h) / d(u, v)` with the point. Fitting is `fit`
//! (closed-form start from the global homography, then Levenberg-Marquardt).
//!
//! Left to callers: which pixels to map with it (the hybrid map in
//! [`super::GridMapper`]), and whether its residual at the dots is small
//! enough to trust.

mod fit;
pub mod resection;
#[cfg(test)]
mod tests;

pub use fit::{fit_lens, LensError, LensFit, MIN_LENS_DOTS};
pub use resection::{resect_camera, Resection};

use crate::{Mat3, Vec3};
use nalgebra::Matrix2;

/// Newton steps [`LensModel::map_pixel`] takes at most.
pub const MAX_NEWTON_STEPS: usize = 12;
/// Newton stops once a step moves the grid point less than this, m.
pub const NEWTON_TOL_M: f64 = 1e-10;
/// Smallest forward depth `q2` of a grid point, m; nearer (or behind) the
/// camera the model gives no pixel.
pub const MIN_DEPTH_M: f64 = 1e-6;

/// A fitted camera: pinhole with known centre, plus distortion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LensModel {
    /// Projection centre, rig frame, m (from the rig file).
    pub centre_m: Vec3,
    /// The grid plane's `y`, rig frame, m.
    pub grid_distance_m: f64,
    /// World-to-camera rotation (rows: right, down, forward).
    pub rotation: Mat3,
    /// Focal length, px.
    pub f_px: f64,
    /// Principal point column, px.
    pub cx_px: f64,
    /// Principal point row, px.
    pub cy_px: f64,
    /// Radial distortion, `r^2` term.
    pub k1: f64,
    /// Radial distortion, `r^4` term.
    pub k2: f64,
    /// Tangential distortion `p1`.
    pub p1: f64,
    /// Tangential distortion `p2`.
    pub p2: f64,
}

/// A pixel mapped through the lens model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LensHit {
    /// Grid coordinates `(d, h)`, m.
    pub dh: [f64; 2],
    /// `d(d, h) / d(u, v)`, m/px, row-major `[[dd/du, dd/dv], [dh/du, dh/dv]]`.
    pub jacobian: [[f64; 2]; 2],
}

impl LensModel {
    /// Pixel and `d(u, v) / d(d, h)` of grid point `(d, h)`; `None` behind
    /// (or within [`MIN_DEPTH_M`] of) the camera.
    #[inline]
    pub fn project(&self, dh: [f64; 2]) -> Option<([f64; 2], Matrix2<f64>)> {
        let x = Vec3::new(dh[0], self.grid_distance_m, dh[1]) - self.centre_m;
        let q = self.rotation * x;
        if q[2].is_nan() || q[2] <= MIN_DEPTH_M {
            return None;
        }
        // dq/dd and dq/dh are R's first and third columns.
        let (qd, qh) = (self.rotation.column(0), self.rotation.column(2));
        let (xn, yn) = (q[0] / q[2], q[1] / q[2]);
        let dn = |dq: &nalgebra::VectorView3<f64>| {
            [(dq[0] - xn * dq[2]) / q[2], (dq[1] - yn * dq[2]) / q[2]]
        };
        let (nd, nh) = (dn(&qd), dn(&qh));
        let (px, dist) = self.distort(xn, yn);
        // Chain: pixel <- distorted <- normalised <- grid.
        let col = |n: [f64; 2]| {
            [
                self.f_px * (dist[0][0] * n[0] + dist[0][1] * n[1]),
                self.f_px * (dist[1][0] * n[0] + dist[1][1] * n[1]),
            ]
        };
        let (cd, ch) = (col(nd), col(nh));
        Some((px, Matrix2::new(cd[0], ch[0], cd[1], ch[1])))
    }

    /// Pixel of normalised point `(x, y)` and `d(x', y') / d(x, y)`.
    #[inline]
    fn distort(&self, x: f64, y: f64) -> ([f64; 2], [[f64; 2]; 2]) {
        let (k1, k2, p1, p2) = (self.k1, self.k2, self.p1, self.p2);
        let r2 = x * x + y * y;
        let rad = 1.0 + k1 * r2 + k2 * r2 * r2;
        let drad = k1 + 2.0 * k2 * r2; // d rad / d r2
        let xd = x * rad + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
        let yd = y * rad + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
        let j = [
            [
                rad + 2.0 * x * x * drad + 2.0 * p1 * y + 6.0 * p2 * x,
                2.0 * x * y * drad + 2.0 * p1 * x + 2.0 * p2 * y,
            ],
            [
                2.0 * x * y * drad + 2.0 * p1 * x + 2.0 * p2 * y,
                rad + 2.0 * y * y * drad + 6.0 * p1 * y + 2.0 * p2 * x,
            ],
        ];
        (
            [self.cx_px + self.f_px * xd, self.cy_px + self.f_px * yd],
            j,
        )
    }

    /// Grid coordinates of pixel `(u, v)`: Newton's method on
    /// `project(d, h) = (u, v)` from `guess` (e.g. the global homography's
    /// point). `None` when it leaves the camera's front or does not converge.
    #[inline]
    pub fn map_pixel(&self, u_px: f64, v_px: f64, guess: [f64; 2]) -> Option<LensHit> {
        let mut g = guess;
        for _ in 0..MAX_NEWTON_STEPS {
            let (p, j) = self.project(g)?;
            let inv = j.try_inverse()?;
            let r = nalgebra::Vector2::new(u_px - p[0], v_px - p[1]);
            let step = inv * r;
            g = [g[0] + step[0], g[1] + step[1]];
            if !(g[0].is_finite() && g[1].is_finite()) {
                return None;
            }
            if step.norm() < NEWTON_TOL_M {
                return Some(LensHit {
                    dh: g,
                    jacobian: [[inv[(0, 0)], inv[(0, 1)]], [inv[(1, 0)], inv[(1, 1)]]],
                });
            }
        }
        None
    }
}
