//! A second, independent render path for checking the object centroid: a
//! sphere seen as a shaded disk moving along a smooth 2D path, drawn by
//! point supersampling instead of the exact area coverage of
//! [`super::raster`], with the effects a real camera adds and the main
//! renderer leaves out or does differently.
//!
//! What a frame ([`DiskSpec::render_frame`]) contains, in order:
//!
//! * a background of `background` gray levels with a smooth texture (four
//!   plane waves of 24-90 px wavelength, within ± `texture_gray`);
//! * the disk (diameter `diameter_px`) at [`DiskSpec::centre_at`], shaded
//!   as a front-lit Lambertian sphere: `object_level + shading_gray × n_z`
//!   (brighter in the middle, symmetric about the centre), its edge
//!   sampled by [`SUPERSAMPLE`]² points per pixel;
//! * mixing in linear light: gray levels are decoded with `gamma` before
//!   coverage, motion and blur mix them, and encoded again after;
//! * motion blur: the frame averages [`MOTION_SAMPLES`] positions spread
//!   over the exposure `[f, f + exposure)` (none for `exposure` 0);
//! * a Gaussian optical blur (`blur_sigma_px`), then Gaussian pixel noise
//!   (`noise_sigma`) and rounding to 8 bits.
//!
//! Truth ([`DiskSpec::truth`]) is the mean of the disk centres over the
//! exposure, which is the area centroid of the time-averaged silhouette and
//! the projected centre at mid-exposure for the slow, smooth path. Pixel
//! convention: pixel `(i, j)` covers `[i, i + 1] x [j, j + 1]`. No thesis
//! equation; which settings to check is the caller's.

use crate::rng::Rng;
use image::GrayImage;

/// Point samples per pixel side on the disk's edge.
pub const SUPERSAMPLE: usize = 8;
/// Disk positions averaged over an exposure (motion blur).
pub const MOTION_SAMPLES: usize = 8;
/// Plane waves of the background texture.
const TEXTURE_WAVES: usize = 4;
/// Shortest and longest wavelength of the texture, px.
const TEXTURE_WAVELENGTH_PX: [f64; 2] = [24.0, 90.0];
/// Kernel half width of the blur, in standard deviations.
const BLUR_HALF_WIDTH_SIGMAS: f64 = 3.0;
/// Share of the image's half size the path swings over, per axis.
const PATH_SWING: [f64; 2] = [0.55, 0.5];
/// Largest gray level.
const MAX_GRAY: f64 = 255.0;

/// Settings of the disk render (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct DiskSpec {
    /// Image size `[width, height]`, px.
    pub image_px: [u32; 2],
    /// Disk diameter, px.
    pub diameter_px: f64,
    /// Background gray level.
    pub background: f64,
    /// Gray level of the disk's rim.
    pub object_level: f64,
    /// Extra gray levels at the disk's middle (front-lit shading).
    pub shading_gray: f64,
    /// Display gamma: linear light is `(g / 255)^gamma` (1 = linear).
    pub gamma: f64,
    /// Gaussian blur, px.
    pub blur_sigma_px: f64,
    /// Exposure, share of a frame (0 = instantaneous).
    pub exposure: f64,
    /// Texture amplitude, gray levels.
    pub texture_gray: f64,
    /// Gaussian pixel noise, gray levels.
    pub noise_sigma: f64,
    /// Frames of the path (its period is set by it).
    pub frames: usize,
    /// Seed of texture and noise.
    pub seed: u64,
}

impl DiskSpec {
    /// A render of `frames` frames of a `diameter_px` disk with the
    /// given blur and noise, at the other settings' typical values: image
    /// 8 diameters wide (at least 240 px), gamma 2.2, shading 20 gray
    /// levels, half-frame exposure, texture 3.
    pub fn typical(diameter_px: f64, blur_sigma_px: f64, noise_sigma: f64, frames: usize) -> Self {
        let w = (8.0 * diameter_px).max(240.0).round() as u32;
        DiskSpec {
            image_px: [w, w * 3 / 4],
            diameter_px,
            background: 200.0,
            object_level: 30.0,
            shading_gray: 20.0,
            gamma: 2.2,
            blur_sigma_px,
            exposure: 0.5,
            texture_gray: 3.0,
            noise_sigma,
            frames,
            seed: 1,
        }
    }

    /// Disk centre at time `t` (frames), px: a smooth figure over the
    /// image, one period over `frames`.
    pub fn centre_at(&self, t: f64) -> [f64; 2] {
        let [w, h] = self.image_px.map(f64::from);
        let room = [w, h].map(|s| 0.5 * s - 0.5 * self.diameter_px - 4.0);
        let phase = std::f64::consts::TAU * t / self.frames.max(1) as f64;
        [
            0.5 * w + PATH_SWING[0] * room[0] * (phase + 0.4).sin(),
            0.5 * h + PATH_SWING[1] * room[1] * (2.0 * phase + 1.1).sin(),
        ]
    }

    fn motion_times(&self, frame: usize) -> impl Iterator<Item = f64> + '_ {
        let n = if self.exposure > 0.0 {
            MOTION_SAMPLES
        } else {
            1
        };
        (0..n).map(move |k| frame as f64 + self.exposure * (k as f64 + 0.5) / n as f64)
    }

    /// The truth of frame `frame`: the mean disk centre over its exposure.
    pub fn truth(&self, frame: usize) -> [f64; 2] {
        let (mut s, mut n) = ([0.0; 2], 0.0);
        for t in self.motion_times(frame) {
            let c = self.centre_at(t);
            s = [s[0] + c[0], s[1] + c[1]];
            n += 1.0;
        }
        s.map(|v| v / n)
    }

    fn to_linear(&self, g: f64) -> f64 {
        MAX_GRAY * (g / MAX_GRAY).clamp(0.0, 1.0).powf(self.gamma)
    }

    /// The textured background, gray levels, row by row.
    fn background_plane(&self) -> Vec<f64> {
        let [w, h] = self.image_px.map(|v| v as usize);
        let mut rng = Rng::seed_from(self.seed);
        let waves: Vec<[f64; 3]> = (0..TEXTURE_WAVES)
            .map(|_| {
                let [lo, hi] = TEXTURE_WAVELENGTH_PX;
                let k = std::f64::consts::TAU / (lo + (hi - lo) * rng.uniform());
                let dir = std::f64::consts::TAU * rng.uniform();
                [
                    k * dir.cos(),
                    k * dir.sin(),
                    std::f64::consts::TAU * rng.uniform(),
                ]
            })
            .collect();
        let amp = self.texture_gray / TEXTURE_WAVES as f64;
        (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f64 + 0.5, (i / w) as f64 + 0.5);
                let t: f64 = waves
                    .iter()
                    .map(|[a, b, p]| (a * x + b * y + p).sin())
                    .sum();
                self.background + amp * t
            })
            .collect()
    }

    /// Frame `frame` (module docs), noise drawn from `seed`.
    pub fn render_frame(&self, frame: usize, seed: u64) -> GrayImage {
        let [w, h] = self.image_px.map(|v| v as usize);
        let bg: Vec<f64> = self
            .background_plane()
            .into_iter()
            .map(|g| self.to_linear(g))
            .collect();
        let times: Vec<f64> = self.motion_times(frame).collect();
        let mut acc = vec![0.0; w * h];
        let r = 0.5 * self.diameter_px;
        for &t in &times {
            let mut lin = bg.clone();
            let [cx, cy] = self.centre_at(t);
            let x0 = (cx - r - 1.0).floor().max(0.0) as usize;
            let y0 = (cy - r - 1.0).floor().max(0.0) as usize;
            let x1 = ((cx + r + 2.0).ceil() as usize).min(w);
            let y1 = ((cy + r + 2.0).ceil() as usize).min(h);
            for y in y0..y1 {
                for x in x0..x1 {
                    let mut sum = 0.0;
                    for sy in 0..SUPERSAMPLE {
                        for sx in 0..SUPERSAMPLE {
                            let px = x as f64 + (sx as f64 + 0.5) / SUPERSAMPLE as f64;
                            let py = y as f64 + (sy as f64 + 0.5) / SUPERSAMPLE as f64;
                            let q = ((px - cx).powi(2) + (py - cy).powi(2)) / (r * r);
                            sum += if q <= 1.0 {
                                let nz = (1.0 - q).max(0.0).sqrt();
                                self.to_linear(self.object_level + self.shading_gray * nz)
                            } else {
                                bg[y * w + x]
                            };
                        }
                    }
                    lin[y * w + x] = sum / (SUPERSAMPLE * SUPERSAMPLE) as f64;
                }
            }
            for (a, v) in acc.iter_mut().zip(&lin) {
                *a += v / times.len() as f64;
            }
        }
        let blurred = blur_plane(&acc, w, h, self.blur_sigma_px);
        let mut rng = Rng::seed_from(seed);
        let bytes: Vec<u8> = blurred
            .iter()
            .map(|&v| {
                let g = MAX_GRAY * (v / MAX_GRAY).clamp(0.0, 1.0).powf(1.0 / self.gamma);
                let n = if self.noise_sigma > 0.0 {
                    self.noise_sigma * rng.normal()
                } else {
                    0.0
                };
                (g + n).round().clamp(0.0, MAX_GRAY) as u8
            })
            .collect();
        // The buffer is w x h by construction.
        GrayImage::from_raw(w as u32, h as u32, bytes).unwrap_or_default()
    }
}

/// Separable Gaussian blur of a `w x h` plane, edges clamped.
fn blur_plane(src: &[f64], w: usize, h: usize, sigma: f64) -> Vec<f64> {
    if sigma <= 0.0 {
        return src.to_vec();
    }
    let r = (BLUR_HALF_WIDTH_SIGMAS * sigma).ceil() as isize;
    let k: Vec<f64> = (-r..=r)
        .map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp())
        .collect();
    let norm: f64 = k.iter().sum();
    let pass = |data: &[f64], horizontal: bool| -> Vec<f64> {
        let mut out = vec![0.0; w * h];
        for y in 0..h {
            for x in 0..w {
                let mut s = 0.0;
                for (j, kv) in k.iter().enumerate() {
                    let d = j as isize - r;
                    let (xx, yy) = if horizontal {
                        ((x as isize + d).clamp(0, w as isize - 1) as usize, y)
                    } else {
                        (x, (y as isize + d).clamp(0, h as isize - 1) as usize)
                    };
                    s += kv * data[yy * w + xx];
                }
                out[y * w + x] = s / norm;
            }
        }
        out
    };
    pass(&pass(src, true), false)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A sharp, flat, linear disk darkens the image by its area times the
    /// contrast, and its truth is on the path.
    #[test]
    fn flat_disk_darkens_by_its_area() {
        let spec = DiskSpec {
            shading_gray: 0.0,
            gamma: 1.0,
            exposure: 0.0,
            texture_gray: 0.0,
            ..DiskSpec::typical(20.0, 0.0, 0.0, 40)
        };
        let img = spec.render_frame(3, 1);
        let dark: f64 = img
            .as_raw()
            .iter()
            .map(|&g| spec.background - f64::from(g))
            .sum();
        let area = std::f64::consts::PI * 100.0;
        assert_relative_eq!(
            dark / (spec.background - spec.object_level),
            area,
            max_relative = 0.01
        );
        assert_eq!(spec.truth(3), spec.centre_at(3.0));
    }

    /// The blur keeps the plane's sum; motion moves the truth along the path.
    #[test]
    fn blur_keeps_the_sum_and_motion_averages_the_path() {
        let mut p = vec![0.0; 30 * 20];
        p[10 * 30 + 15] = 1.0;
        let b = blur_plane(&p, 30, 20, 1.5);
        assert_relative_eq!(b.iter().sum::<f64>(), 1.0, epsilon = 1e-9);
        assert!(b[10 * 30 + 15] < 0.1);
        let spec = DiskSpec::typical(12.0, 1.0, 0.0, 40);
        let t = spec.truth(5);
        let mid = spec.centre_at(5.25);
        assert!((t[0] - mid[0]).abs() < 0.05 && (t[1] - mid[1]).abs() < 0.05);
        assert!(t != spec.centre_at(5.0));
    }
}
