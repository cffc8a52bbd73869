//! Test-only pinhole camera with radial distortion, and a tiny RNG, for
//! synthetic grids with known truth.

use super::GridDot;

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
    /// World-to-camera rotation, row-major, applied to `(x, -z, y)`.
    pub r: [f64; 9],
}

impl Camera {
    /// The study-like camera: f = 1700 px, 1920 x 1080, 4.2 m away, rotated
    /// by a few degrees about each axis.
    pub fn new(k1: f64) -> Self {
        let (yaw, pitch, roll) = (0.04_f64, -0.03_f64, 0.02_f64);
        let rz = [
            roll.cos(),
            -roll.sin(),
            0.0,
            roll.sin(),
            roll.cos(),
            0.0,
            0.0,
            0.0,
            1.0,
        ];
        let ry = [
            yaw.cos(),
            0.0,
            yaw.sin(),
            0.0,
            1.0,
            0.0,
            -yaw.sin(),
            0.0,
            yaw.cos(),
        ];
        let rx = [
            1.0,
            0.0,
            0.0,
            0.0,
            pitch.cos(),
            -pitch.sin(),
            0.0,
            pitch.sin(),
            pitch.cos(),
        ];
        Camera {
            f: 1700.0,
            cx: 960.0,
            cy: 540.0,
            k1,
            depth: 4.2,
            r: mul(&rz, &mul(&ry, &rx)),
        }
    }

    /// Pixel of grid point `(d, h)`, `None` behind the camera.
    pub fn project(&self, d: f64, h: f64) -> Option<[f64; 2]> {
        let v = [d, -h, self.depth];
        let r = &self.r;
        let c = [
            r[0] * v[0] + r[1] * v[1] + r[2] * v[2],
            r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
            r[6] * v[0] + r[7] * v[1] + r[8] * v[2],
        ];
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

fn mul(a: &[f64; 9], b: &[f64; 9]) -> [f64; 9] {
    let mut c = [0.0; 9];
    for r in 0..3 {
        for k in 0..3 {
            c[3 * r + k] = (0..3).map(|m| a[3 * r + m] * b[3 * m + k]).sum();
        }
    }
    c
}

/// SplitMix64.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}
