//! Dot pictures from an explicit list of dots: the painter behind
//! [`super::render_grid`], open to callers that need a lattice the scene
//! would not lay out (part of a lattice, holes, an extra dot, a camera
//! rolled or turned against the board), and the "darker wins" composite of
//! two such pictures (two photos of a board superimposed).
//!
//! No thesis equation: the study photographed a real board. Everything about
//! the drawing (exact area coverage, illumination, blur, noise, truth as the
//! outline's area centroid) is as in [`super`]; which dots to draw, and
//! where the camera stands, is the caller's.

use image::{GrayImage, Luma};

use super::super::camera::PinholeCamera;
use super::raster::{self, blur_rect, gaussian_kernel, inside_image, NoiseTable, Plane};
use super::shade::{full_rect, illumination, paint, NOISE_TABLE_STREAM};
use super::{dot_outline, scaled_camera, RenderError, RenderSpec, RenderedDot};
use crate::rng::Rng;
use crate::Vec3;

/// The picture of the dots at grid coordinates `dots_m` (`[d, h]`, m) on the
/// plane `y = grid_distance_m` (rig frame), seen by the full-resolution
/// camera `cam` scaled by `spec.scale`, on an even board, shaded, blurred and
/// noisy as `spec` says (noise from `noise_seed`). Dots that do not project
/// or miss the image are left out. Returns the image and the drawn dots, in
/// the order given.
pub fn render_dots(
    cam: &PinholeCamera,
    grid_distance_m: f64,
    dots_m: &[[f64; 2]],
    spec: &RenderSpec,
    noise_seed: u64,
) -> Result<(GrayImage, Vec<RenderedDot>), RenderError> {
    spec.validate()?;
    let cam = scaled_camera(cam, spec.scale)?;
    let (w, h) = (cam.width_px as usize, cam.height_px as usize);
    let illum = illumination(w, h, spec.uneven_light);
    let bg = f32::from(spec.background);
    let mut lit = Plane {
        width: w,
        height: h,
        data: illum.data.iter().map(|l| bg * l).collect(),
    };
    let mut drawn = Vec::new();
    for &[d, hh] in dots_m {
        let Some(c) = cam.project(Vec3::new(d, grid_distance_m, hh)) else {
            continue;
        };
        let Some(poly) = dot_outline(&cam, grid_distance_m, d, hh, spec.dot_diameter_m) else {
            continue;
        };
        let Some((area, centroid)) = raster::polygon_area_centroid(&poly) else {
            continue;
        };
        if paint(&mut lit, None, &illum, &poly, f32::from(spec.dot_level), bg).is_some() {
            drawn.push(RenderedDot {
                d_m: d,
                h_m: hh,
                centroid_px: centroid,
                centre_px: c,
                area_px: area,
                complete: inside_image(&poly, w, h),
            });
        }
    }
    let kernel = gaussian_kernel(spec.blur_sigma_px);
    let mut out = if kernel.len() > 1 {
        let mut b = lit.clone();
        blur_rect(&lit, &mut b, full_rect(w, h), &kernel);
        b
    } else {
        lit
    };
    if spec.noise_sigma > 0.0 {
        let table = NoiseTable::new(spec.seed ^ NOISE_TABLE_STREAM);
        out.add_noise(spec.noise_sigma, &table, &mut Rng::seed_from(noise_seed));
    }
    Ok((out.to_gray(), drawn))
}

/// Two pictures superimposed, the darker pixel winning (two photos of one
/// board, e.g. its two halves). `None` when their sizes differ.
pub fn composite_darker(a: &GrayImage, b: &GrayImage) -> Option<GrayImage> {
    (a.dimensions() == b.dimensions()).then(|| {
        GrayImage::from_fn(a.width(), a.height(), |x, y| {
            Luma([a.get_pixel(x, y)[0].min(b.get_pixel(x, y)[0])])
        })
    })
}
