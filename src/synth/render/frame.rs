//! Camera frames ([`FrameRenderer`], [`render_frame`]): the grid removed (as
//! in the lab, study §2.1.2), a plain, slightly textured background, the
//! object (a sphere) and the sync light, then blur and noise.
//!
//! No thesis equation. Where the object is in each frame, and whether the
//! sync light is on, are the caller's ([`super::write`]).

use super::super::camera::PinholeCamera;
use super::outline::sphere_outline;
use super::raster::{self, blur_rect, gaussian_kernel, inside_image, NoiseTable, Plane, Rect};
use super::shade::{full_rect, illumination, paint, NOISE_TABLE_STREAM};
use super::spec::scaled_camera;
use super::{RenderError, RenderSpec};
use crate::rng::Rng;
use crate::Vec3;
use image::GrayImage;
use std::f64::consts::PI;

/// Number of sinusoidal waves in the background texture.
const TEXTURE_WAVES: usize = 6;
/// Shortest and longest texture wavelength at 1920 px width, px.
const TEXTURE_WAVELENGTH_PX: [f64; 2] = [60.0, 480.0];
/// Image width the texture wavelengths refer to, px.
const TEXTURE_REFERENCE_WIDTH_PX: f64 = 1920.0;
/// Stream selector mixed into the seed for the background texture.
const TEXTURE_STREAM: u64 = 0x7465_7874_7572_6521;

/// A rendered object and its truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderedObject {
    /// Area centroid of the projected silhouette, rendered px.
    pub centroid_px: [f64; 2],
    /// Projection of the sphere's centre, rendered px.
    pub centre_px: [f64; 2],
    /// Silhouette area, px^2.
    pub area_px: f64,
    /// True when the whole silhouette is inside the image.
    pub complete: bool,
}

/// The frames' background reflectance: the background level plus a few
/// low-frequency waves of total amplitude at most `spec.texture_gray`.
fn texture(w: usize, h: usize, spec: &RenderSpec, seed: u64) -> Plane {
    let mut p = Plane::filled(w, h, f32::from(spec.background));
    if spec.texture_gray <= 0.0 {
        return p;
    }
    let mut rng = Rng::seed_from(seed ^ TEXTURE_STREAM);
    let px_scale = w as f64 / TEXTURE_REFERENCE_WIDTH_PX;
    let waves: Vec<[f64; 3]> = (0..TEXTURE_WAVES)
        .map(|_| {
            let th = 2.0 * PI * rng.uniform();
            let [l0, l1] = TEXTURE_WAVELENGTH_PX;
            let lambda = (l0 + (l1 - l0) * rng.uniform()) * px_scale;
            let k = 2.0 * PI / lambda;
            [k * th.cos(), k * th.sin(), 2.0 * PI * rng.uniform()]
        })
        .collect();
    let amp = spec.texture_gray / TEXTURE_WAVES as f64;
    for j in 0..h {
        for i in 0..w {
            let (x, y) = (i as f64 + 0.5, j as f64 + 0.5);
            let s: f64 = waves
                .iter()
                .map(|k| (k[0] * x + k[1] * y + k[2]).sin())
                .sum();
            p.data[j * w + i] += (amp * s) as f32;
        }
    }
    p
}

/// Paint the sync light (emissive, unshaded) for the share `on_share` of the
/// exposure it was on: each pixel becomes the mix `on_share` of `level` and
/// `1 - on_share` of the background (1 = fully on, painted as `level`).
/// Returns its pixel rectangle clipped to the image.
fn paint_sync(lit: &mut Plane, roi: [u32; 4], level: f32, on_share: f32) -> Option<Rect> {
    let (w, h) = (lit.width, lit.height);
    let r = Rect {
        x0: (roi[0] as usize).min(w),
        y0: (roi[1] as usize).min(h),
        x1: (roi[0] as usize).saturating_add(roi[2] as usize).min(w),
        y1: (roi[1] as usize).saturating_add(roi[3] as usize).min(h),
    };
    if r.is_empty() {
        return None;
    }
    for j in r.y0..r.y1 {
        let row = &mut lit.data[j * w + r.x0..j * w + r.x1];
        if on_share >= 1.0 {
            row.fill(level);
        } else {
            row.iter_mut()
                .for_each(|p| *p = on_share * level + (1.0 - on_share) * *p);
        }
    }
    Some(r)
}

/// Renders one camera's frames from a background made once.
#[derive(Debug, Clone)]
pub struct FrameRenderer {
    cam: PinholeCamera,
    spec: RenderSpec,
    refl: Plane,
    illum: Plane,
    lit: Plane,
    blurred: Option<Plane>,
    kernel: Vec<f32>,
    noise: Option<NoiseTable>,
}

impl FrameRenderer {
    /// A renderer for the full-resolution camera `cam` (scaled by
    /// `spec.scale`), its background texture drawn from `background_seed`.
    pub fn new(
        cam: &PinholeCamera,
        spec: &RenderSpec,
        background_seed: u64,
    ) -> Result<FrameRenderer, RenderError> {
        spec.validate()?;
        let cam = scaled_camera(cam, spec.scale)?;
        let (w, h) = (cam.width_px as usize, cam.height_px as usize);
        let refl = texture(w, h, spec, background_seed);
        let illum = illumination(w, h, spec.uneven_light);
        let lit = Plane {
            width: w,
            height: h,
            data: refl
                .data
                .iter()
                .zip(&illum.data)
                .map(|(r, l)| r * l)
                .collect(),
        };
        let kernel = gaussian_kernel(spec.blur_sigma_px);
        let blurred = (kernel.len() > 1).then(|| {
            let mut b = lit.clone();
            blur_rect(&lit, &mut b, full_rect(w, h), &kernel);
            b
        });
        Ok(FrameRenderer {
            cam,
            spec: spec.clone(),
            refl,
            illum,
            lit,
            blurred,
            kernel,
            noise: (spec.noise_sigma > 0.0)
                .then(|| NoiseTable::new(spec.seed ^ NOISE_TABLE_STREAM)),
        })
    }

    /// The (scaled) camera the frames are rendered with.
    pub fn camera(&self) -> &PinholeCamera {
        &self.cam
    }

    /// A frame: the object at `object_rig_m` (rig frame, m; `None` = absent),
    /// the sync light on or off, noise drawn from `frame_seed`. Returns the
    /// image and, when the object was drawn (some of it in the image), its
    /// truth.
    pub fn render(
        &self,
        object_rig_m: Option<Vec3>,
        light_on: bool,
        frame_seed: u64,
    ) -> (GrayImage, Option<RenderedObject>) {
        self.render_light(object_rig_m, f64::from(u8::from(light_on)), frame_seed)
    }

    /// As [`FrameRenderer::render`], with the sync light on for the share
    /// `light_on_share` (clamped to `[0, 1]`) of the exposure: the frame in
    /// which the light switches off is partly bright.
    pub fn render_light(
        &self,
        object_rig_m: Option<Vec3>,
        light_on_share: f64,
        frame_seed: u64,
    ) -> (GrayImage, Option<RenderedObject>) {
        let (w, h) = (self.lit.width, self.lit.height);
        let mut lit = self.lit.clone();
        let mut touched = Vec::new();
        let mut truth = None;
        if let Some(p) = object_rig_m {
            if let Some(poly) = sphere_outline(&self.cam, p, self.spec.object_diameter_m) {
                if let (Some((area, centroid)), Some(centre)) =
                    (raster::polygon_area_centroid(&poly), self.cam.project(p))
                {
                    if let Some(r) = paint(
                        &mut lit,
                        Some(&self.refl),
                        &self.illum,
                        &poly,
                        f32::from(self.spec.object_level),
                        f32::from(self.spec.background),
                    ) {
                        touched.push(r);
                        truth = Some(RenderedObject {
                            centroid_px: centroid,
                            centre_px: centre,
                            area_px: area,
                            complete: inside_image(&poly, w, h),
                        });
                    }
                }
            }
        }
        let share = light_on_share.clamp(0.0, 1.0) as f32;
        if share > 0.0 {
            touched.extend(paint_sync(
                &mut lit,
                self.spec.sync_roi,
                f32::from(self.spec.sync_level),
                share,
            ));
        }
        let mut out = match &self.blurred {
            Some(b) => {
                let mut out = b.clone();
                let r = self.kernel.len() / 2;
                for t in touched {
                    blur_rect(&lit, &mut out, t.grown(r, w, h), &self.kernel);
                }
                out
            }
            None => lit,
        };
        if let Some(table) = &self.noise {
            out.add_noise(
                self.spec.noise_sigma,
                table,
                &mut Rng::seed_from(frame_seed),
            );
        }
        (out.to_gray(), truth)
    }
}

/// One frame (see [`FrameRenderer::render`]); the background is made from
/// `spec.seed`. For many frames of one camera make a [`FrameRenderer`] once.
pub fn render_frame(
    cam: &PinholeCamera,
    object_rig_m: Option<Vec3>,
    light_on: bool,
    spec: &RenderSpec,
    frame_seed: u64,
) -> Result<(GrayImage, Option<RenderedObject>), RenderError> {
    Ok(FrameRenderer::new(cam, spec, spec.seed)?.render(object_rig_m, light_on, frame_seed))
}
