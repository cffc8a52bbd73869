//! Shading shared by frames and dot pictures: the illumination field
//! ([`super::RenderSpec::uneven_light`]), painting a polygon's reflectance
//! into the shaded image with exact area coverage, the whole-image pixel
//! rectangle, and the noise table's stream selector.
//!
//! No thesis equation. Which polygons to paint, and the blur and noise after,
//! are the caller's ([`super::frame`], [`super::dots`]).

use super::raster::{self, for_each_coverage, Plane, Rect};

/// Stream selector mixed into the seed for the noise table.
pub(super) const NOISE_TABLE_STREAM: u64 = 0x6e6f_6973_6574_6162;

/// The illumination factor of every pixel (see
/// [`RenderSpec::uneven_light`](super::RenderSpec::uneven_light)).
pub(super) fn illumination(w: usize, h: usize, uneven: f64) -> Plane {
    let mut p = Plane::filled(w, h, 1.0);
    if uneven <= 0.0 {
        return p;
    }
    let (hw, hh) = (w as f64 / 2.0, h as f64 / 2.0);
    let diag2 = hw * hw + hh * hh;
    for j in 0..h {
        for i in 0..w {
            let (x, y) = (i as f64 + 0.5, j as f64 + 0.5);
            let rho2 = ((x - hw).powi(2) + (y - hh).powi(2)) / diag2;
            let g = 0.5 * x / w as f64 + 0.5 * rho2;
            p.data[j * w + i] = (1.0 - uneven * g) as f32;
        }
    }
    p
}

/// Paint a polygon of reflectance `level` into `lit` (the shaded image), over
/// background reflectance `refl` and illumination `illum`. Returns the touched
/// pixel rectangle.
pub(super) fn paint(
    lit: &mut Plane,
    refl: Option<&Plane>,
    illum: &Plane,
    poly: &[[f64; 2]],
    level: f32,
    background: f32,
) -> Option<Rect> {
    let (w, h) = (lit.width, lit.height);
    let rect = raster::pixel_rect(poly, w, h)?;
    for_each_coverage(poly, w, h, |i, j, c| {
        let k = j * w + i;
        let b = refl.map_or(background, |r| r.data[k]);
        lit.data[k] += (c as f32) * (level - b) * illum.data[k];
    });
    Some(rect)
}

/// The pixel rectangle of the whole `w x h` image.
pub(super) fn full_rect(w: usize, h: usize) -> Rect {
    Rect {
        x0: 0,
        y0: 0,
        x1: w,
        y1: h,
    }
}
