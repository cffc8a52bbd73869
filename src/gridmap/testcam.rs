//! Test-only pinhole camera with radial distortion, for synthetic grids
//! with known truth (its rotation is nalgebra's; the tests draw from
//! [`crate::rng::Rng`]).

use super::GridDot;
use nalgebra::{Rotation3, Vector3};

/// Image width, px.
pub const WIDTH: f64 = 1920.0;
/// Image height, px.
pub const HEIGHT: f64 = 1080.0;
/// Grid spacing, m.
pub const SPACING: f64 = 0.127;

/// Pinhole camera at the origin looking along +y at the grid plane
/// `y = depth`, slightly rotated, with radial distortion `k1` on normalised
/// coordinates. Grid `(d, h)` is the plane point `(d, depth, h)`.
#[derive(Debug, Clone, Copy)]
pub struct Camera {
    pub f: f64,
    pub cx: f64,
    pub cy: f64,
    pub k1: f64,
    pub depth: f64,
    /// World-to-camera rotation, applied to `(x, -z, y)`.
    pub r: Rotation3<f64>,
}

impl Camera {
    /// The study-like camera: f = 1700 px, 1920 x 1080, 4.2 m away, rotated
    /// by a few degrees about each axis (`Rz(roll) Ry(yaw) Rx(pitch)`).
    pub fn new(k1: f64) -> Self {
        let (yaw, pitch, roll) = (0.04_f64, -0.03_f64, 0.02_f64);
        Camera {
            f: 1700.0,
            cx: 960.0,
            cy: 540.0,
            k1,
            depth: 4.2,
            r: Rotation3::from_euler_angles(pitch, yaw, roll),
        }
    }

    /// Pixel of grid point `(d, h)`, `None` behind the camera.
    pub fn project(&self, d: f64, h: f64) -> Option<[f64; 2]> {
        let c = self.r * Vector3::new(d, -h, self.depth);
        if c[2] <= 0.0 {
            return None;
        }
        let (x, y) = (c[0] / c[2], c[1] / c[2]);
        let k = 1.0 + self.k1 * (x * x + y * y);
        Some([self.cx + self.f * x * k, self.cy + self.f * y * k])
    }

    /// True when the pixel is inside the image.
    pub fn in_image(p: [f64; 2]) -> bool {
        (0.0..=WIDTH).contains(&p[0]) && (0.0..=HEIGHT).contains(&p[1])
    }

    /// All lattice dots (spacing [`SPACING`], lattice through the origin,
    /// grid offset `(0.5, 1.0)`) whose pixel is inside the image.
    pub fn dots(&self) -> Vec<GridDot> {
        let mut out = Vec::new();
        for j in -25..=25 {
            for i in -30..=30 {
                let (d, h) = (i as f64 * SPACING, j as f64 * SPACING);
                if let Some(p) = self.project(d, h) {
                    if Self::in_image(p) {
                        out.push(GridDot {
                            d_m: d + 0.5,
                            h_m: h + 1.0,
                            u_px: p[0],
                            v_px: p[1],
                        });
                    }
                }
            }
        }
        out
    }

    /// Pixel of a grid-coordinate point (with the [`Camera::dots`] offset).
    pub fn pixel_of(&self, d_m: f64, h_m: f64) -> Option<[f64; 2]> {
        self.project(d_m - 0.5, h_m - 1.0)
    }
}
