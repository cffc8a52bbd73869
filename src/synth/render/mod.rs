//! Rendered camera images of a synthetic scene (`debristrack synth --render`).
//!
//! What each synthetic camera would film, as 8-bit grayscale images:
//!
//! * a **grid picture** per camera ([`render_grid`]): a light board
//!   ([`BACKGROUND_LEVEL`]) with dark dots ([`DOT_LEVEL`]) of a physical
//!   diameter on the grid plane `y = l`;
//! * **frames** ([`FrameRenderer`], [`render_frame`]): the grid removed (as in
//!   the lab, study §2.1.2), a plain, slightly textured background, the
//!   object (a sphere, [`OBJECT_LEVEL`]) and the sync light, a bright
//!   ([`SYNC_LEVEL`]) rectangle that is on before the camera's sync frame and
//!   off from it on.
//!
//! Every shape is drawn as its true projection through
//! [`PinholeCamera::project`] (distortion included): a dot's outline is
//! [`OUTLINE_POINTS`] points of its circle on the grid plane, the sphere's is
//! its limb circle (where the tangent cone from the camera centre touches
//! it). Each outline polygon is rasterised with exact area coverage (the
//! polygon clipped to every pixel square), so an edge pixel's gray level is
//! the covered share mixed between the two levels. Truth is the polygon's
//! **area centroid** (what an intensity-weighted centroid measures), reported
//! beside the projected centre; they differ slightly under perspective and
//! distortion.
//!
//! Then, in order: an illumination field multiplies the image
//! ([`RenderSpec::uneven_light`]), the sync light is painted on (it emits, so
//! it is not shaded), a Gaussian blur, Gaussian noise, and rounding to 8 bits.
//!
//! Pixel convention (the crate's): pixel `(i, j)` covers `[i, i + 1] x
//! [j, j + 1]`, centre `(i + 0.5, j + 0.5)`. At [`RenderSpec::scale`] `s` the
//! image is `round(s W) x round(s H)` and the camera's focal length and
//! principal point are scaled by `s` ([`scaled_camera`]), so rendered
//! coordinates are `s` times the full-resolution ones.
//!
//! Writing a scene's images is [`write::write_rendered`]; pictures of an
//! explicit list of dots, and composites of two, are [`dots`].

pub mod dots;
pub mod raster;
pub mod write;

use super::camera::PinholeCamera;
use super::SceneSpec;
use crate::rng::Rng;
use crate::{normalize_finite, Vec3};
use image::GrayImage;
use raster::{
    blur_rect, for_each_coverage, gaussian_kernel, inside_image, NoiseTable, Plane, Rect,
};
use std::f64::consts::PI;
use thiserror::Error;

pub use dots::{composite_darker, render_dots};
pub use write::{write_rendered, FrameFormat, RenderSummary};

/// Default dot diameter on the grid board, m.
pub const DEFAULT_DOT_DIAMETER_M: f64 = 0.025;
/// Default object (sphere) diameter, m (1 in).
pub const DEFAULT_OBJECT_DIAMETER_M: f64 = 0.0254;
/// Gray level of the board and of the frames' background (before texture and
/// illumination).
pub const BACKGROUND_LEVEL: u8 = 215;
/// Gray level of a grid dot.
pub const DOT_LEVEL: u8 = 40;
/// Gray level of the object.
pub const OBJECT_LEVEL: u8 = 20;
/// Gray level of the sync light when on.
pub const SYNC_LEVEL: u8 = 250;
/// Default amplitude of the frames' background texture, gray levels (the
/// texture stays within plus or minus this).
pub const DEFAULT_TEXTURE_GRAY: f64 = 3.0;
/// Sync-light rectangle `[x, y, w, h]` at full resolution, px.
pub const FULL_RES_SYNC_ROI: [u32; 4] = [16, 16, 24, 24];
/// Smallest side of the sync-light rectangle after scaling, px.
const MIN_SYNC_SIDE_PX: u32 = 4;
/// Points on each projected outline.
pub const OUTLINE_POINTS: usize = 128;
/// Number of sinusoidal waves in the background texture.
const TEXTURE_WAVES: usize = 6;
/// Shortest and longest texture wavelength at 1920 px width, px.
const TEXTURE_WAVELENGTH_PX: [f64; 2] = [60.0, 480.0];
/// Image width the texture wavelengths refer to, px.
const TEXTURE_REFERENCE_WIDTH_PX: f64 = 1920.0;
/// Largest accepted blur, px.
const MAX_BLUR_SIGMA_PX: f64 = 50.0;
/// Largest accepted render scale.
const MAX_SCALE: f64 = 4.0;
/// Smallest rendered image side, px.
const MIN_IMAGE_SIDE_PX: u32 = 16;
/// Stream selector mixed into the seed for the background texture.
const TEXTURE_STREAM: u64 = 0x7465_7874_7572_6521;
/// Stream selector mixed into the seed for the noise table.
const NOISE_TABLE_STREAM: u64 = 0x6e6f_6973_6574_6162;

/// How to render.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSpec {
    /// Diameter of a grid dot on the board, m.
    pub dot_diameter_m: f64,
    /// Diameter of the object (a sphere), m.
    pub object_diameter_m: f64,
    /// Background gray level.
    pub background: u8,
    /// Dot gray level.
    pub dot_level: u8,
    /// Object gray level.
    pub object_level: u8,
    /// Sync light gray level when on.
    pub sync_level: u8,
    /// Amplitude of the frames' background texture, gray levels (0 = flat).
    pub texture_gray: f64,
    /// Standard deviation of the Gaussian pixel noise, gray levels.
    pub noise_sigma: f64,
    /// Standard deviation of the Gaussian blur, rendered px (0 = none).
    pub blur_sigma_px: f64,
    /// Depth of the illumination fall-off, in `[0, 1)`: the image is
    /// multiplied by `1 - uneven_light (0.5 u/W + 0.5 rho^2)`, with `u/W` the
    /// column share (a left-to-right gradient) and `rho` the distance from
    /// the image centre over the half-diagonal (a vignette). 0 = even.
    pub uneven_light: f64,
    /// Render scale: the image is `round(scale W) x round(scale H)` px.
    pub scale: f64,
    /// Sync light `[x, y, w, h]`, rendered px.
    pub sync_roi: [u32; 4],
    /// Seed of the texture and noise.
    pub seed: u64,
}

impl Default for RenderSpec {
    fn default() -> Self {
        RenderSpec {
            dot_diameter_m: DEFAULT_DOT_DIAMETER_M,
            object_diameter_m: DEFAULT_OBJECT_DIAMETER_M,
            background: BACKGROUND_LEVEL,
            dot_level: DOT_LEVEL,
            object_level: OBJECT_LEVEL,
            sync_level: SYNC_LEVEL,
            texture_gray: DEFAULT_TEXTURE_GRAY,
            noise_sigma: 0.0,
            blur_sigma_px: 0.0,
            uneven_light: 0.0,
            scale: 1.0,
            sync_roi: FULL_RES_SYNC_ROI,
            seed: 1,
        }
    }
}

/// The sync-light rectangle for a render scale: [`FULL_RES_SYNC_ROI`] scaled,
/// sides at least 4 px.
pub fn default_sync_roi(scale: f64) -> [u32; 4] {
    let s = |v: u32, min: u32| ((f64::from(v) * scale).round().max(0.0) as u32).max(min);
    let [x, y, w, h] = FULL_RES_SYNC_ROI;
    [
        s(x, 0),
        s(y, 0),
        s(w, MIN_SYNC_SIDE_PX),
        s(h, MIN_SYNC_SIDE_PX),
    ]
}

/// A render that cannot be made or written.
#[derive(Debug, Error)]
pub enum RenderError {
    /// A setting out of range.
    #[error("{what} = {value} is out of range: {why}")]
    Range {
        /// Which setting.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The range.
        why: &'static str,
    },
    /// A folder could not be made.
    #[error("cannot create folder {path}: {source}")]
    Folder {
        /// Folder.
        path: std::path::PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// A file could not be prepared or committed.
    #[error(transparent)]
    Output(#[from] crate::io::OutputError),
    /// A write failed.
    #[error("writing {path}: {source}")]
    Write {
        /// File.
        path: std::path::PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// An image could not be encoded.
    #[error("encoding {path}: {source}")]
    Encode {
        /// File.
        path: std::path::PathBuf,
        /// Cause.
        source: image::ImageError,
    },
}

fn check(what: &'static str, value: f64, ok: bool, why: &'static str) -> Result<(), RenderError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(RenderError::Range { what, value, why })
    }
}

impl RenderSpec {
    /// Check every setting.
    pub fn validate(&self) -> Result<(), RenderError> {
        check(
            "dot_diameter_m",
            self.dot_diameter_m,
            self.dot_diameter_m > 0.0,
            "must be > 0",
        )?;
        check(
            "object_diameter_m",
            self.object_diameter_m,
            self.object_diameter_m > 0.0,
            "must be > 0",
        )?;
        check(
            "texture_gray",
            self.texture_gray,
            self.texture_gray >= 0.0,
            "must be >= 0",
        )?;
        check(
            "noise_sigma",
            self.noise_sigma,
            self.noise_sigma >= 0.0,
            "must be >= 0",
        )?;
        check(
            "blur_sigma_px",
            self.blur_sigma_px,
            (0.0..=MAX_BLUR_SIGMA_PX).contains(&self.blur_sigma_px),
            "must be in [0, 50] px",
        )?;
        check(
            "uneven_light",
            self.uneven_light,
            (0.0..1.0).contains(&self.uneven_light),
            "must be in [0, 1)",
        )?;
        check(
            "scale",
            self.scale,
            self.scale > 0.0 && self.scale <= MAX_SCALE,
            "must be in (0, 4]",
        )?;
        for (what, v) in [
            ("sync_roi width", self.sync_roi[2]),
            ("sync_roi height", self.sync_roi[3]),
        ] {
            check(what, f64::from(v), v > 0, "must be > 0 px")?;
        }
        Ok(())
    }
}

/// The camera of a render at `scale`: image size rounded, focal length and
/// principal point scaled, distortion unchanged (it acts on normalised
/// coordinates). Errors when the image gets smaller than 16 px.
pub fn scaled_camera(cam: &PinholeCamera, scale: f64) -> Result<PinholeCamera, RenderError> {
    check(
        "scale",
        scale,
        scale > 0.0 && scale <= MAX_SCALE,
        "must be in (0, 4]",
    )?;
    let side = |v: u32| (f64::from(v) * scale).round() as u32;
    let (w, h) = (side(cam.width_px), side(cam.height_px));
    check(
        "scale",
        scale,
        w >= MIN_IMAGE_SIDE_PX && h >= MIN_IMAGE_SIDE_PX,
        "makes the image smaller than 16 px",
    )?;
    Ok(PinholeCamera {
        f_px: cam.f_px * scale,
        cx_px: cam.cx_px * scale,
        cy_px: cam.cy_px * scale,
        width_px: w,
        height_px: h,
        ..cam.clone()
    })
}

/// Projected outline of a circle of `radius_m` centred at `centre` in the
/// plane spanned by the unit vectors `e1`, `e2`; `None` when a point does not
/// project.
fn circle_outline(
    cam: &PinholeCamera,
    centre: Vec3,
    e1: Vec3,
    e2: Vec3,
    radius_m: f64,
) -> Option<Vec<[f64; 2]>> {
    (0..OUTLINE_POINTS)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / OUTLINE_POINTS as f64;
            let p = centre + (e1 * (radius_m * t.cos()) + e2 * (radius_m * t.sin()));
            cam.project(p)
        })
        .collect()
}

/// Projected outline of a grid dot of diameter `diameter_m` at grid
/// coordinates `(d, h)` on the plane `y = l` (rig frame), or `None` when any
/// of it does not project.
pub fn dot_outline(
    cam: &PinholeCamera,
    grid_distance_m: f64,
    d_m: f64,
    h_m: f64,
    diameter_m: f64,
) -> Option<Vec<[f64; 2]>> {
    circle_outline(
        cam,
        Vec3::new(d_m, grid_distance_m, h_m),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 1.0),
        0.5 * diameter_m,
    )
}

/// Projected silhouette of a sphere of diameter `diameter_m` centred at
/// `centre_rig_m`: the image of its limb circle, where the tangent cone from
/// the camera centre `C` touches it. With `d = |P - C|` and `R` the radius
/// the limb circle is centred at `P - R^2/d w` (`w` the unit view direction)
/// with radius `R sqrt(1 - R^2/d^2)`, perpendicular to `w`. `None` when the
/// camera is inside the sphere or a point does not project.
pub fn sphere_outline(
    cam: &PinholeCamera,
    centre_rig_m: Vec3,
    diameter_m: f64,
) -> Option<Vec<[f64; 2]>> {
    let r = 0.5 * diameter_m;
    let v = centre_rig_m - cam.centre_m;
    let d = v.norm();
    if d.is_nan() || d <= r {
        return None;
    }
    let w = normalize_finite(v)?;
    // Any axis not along w seeds the perpendicular pair.
    let seed = if w[2].abs() < 0.9 {
        Vec3::z()
    } else {
        Vec3::x()
    };
    let e1 = normalize_finite(w.cross(&seed))?;
    let e2 = w.cross(&e1);
    let q = centre_rig_m - w * (r * r / d);
    let rho = r * (1.0 - (r * r) / (d * d)).sqrt();
    circle_outline(cam, q, e1, e2, rho)
}

/// A rendered grid dot and its truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderedDot {
    /// Grid coordinate along `x`, m.
    pub d_m: f64,
    /// Grid coordinate along `z`, m.
    pub h_m: f64,
    /// Area centroid of the projected dot, rendered px.
    pub centroid_px: [f64; 2],
    /// Projection of the dot's centre, rendered px.
    pub centre_px: [f64; 2],
    /// Projected area, px^2.
    pub area_px: f64,
    /// True when the whole dot is inside the image.
    pub complete: bool,
}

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

/// The illumination factor of every pixel (see [`RenderSpec::uneven_light`]).
fn illumination(w: usize, h: usize, uneven: f64) -> Plane {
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

/// Paint a polygon of reflectance `level` into `lit` (the shaded image), over
/// background reflectance `refl` and illumination `illum`. Returns the touched
/// pixel rectangle.
fn paint(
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

/// Paint the sync light (emissive, unshaded); returns its pixel rectangle
/// clipped to the image.
fn paint_sync(lit: &mut Plane, roi: [u32; 4], level: f32) -> Option<Rect> {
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
        lit.data[j * w + r.x0..j * w + r.x1].fill(level);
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
        if light_on {
            touched.extend(paint_sync(
                &mut lit,
                self.spec.sync_roi,
                f32::from(self.spec.sync_level),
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

fn full_rect(w: usize, h: usize) -> Rect {
    Rect {
        x0: 0,
        y0: 0,
        x1: w,
        y1: h,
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

/// The grid picture of the full-resolution camera `cam` (scaled by
/// `spec.scale`): every dot of the scene's lattice above the floor whose
/// outline projects and touches the image, on an even board (no texture),
/// shaded, blurred and noisy as `spec` says (noise from `noise_seed`).
/// Returns the image and the drawn dots, row by row.
pub fn render_grid(
    scene_spec: &SceneSpec,
    cam: &PinholeCamera,
    spec: &RenderSpec,
    noise_seed: u64,
) -> Result<(GrayImage, Vec<RenderedDot>), RenderError> {
    spec.validate()?;
    check(
        "dot_diameter_m",
        spec.dot_diameter_m,
        spec.dot_diameter_m < scene_spec.grid_spacing_m,
        "must be smaller than the grid spacing",
    )?;
    let scaled = scaled_camera(cam, spec.scale)?;
    let (w, h) = (scaled.width_px as f64, scaled.height_px as f64);
    let s = scene_spec.grid_spacing_m;
    let n = super::GRID_HALF_STEPS;
    let mut candidates = Vec::new();
    for j in -n..=n {
        for i in -n..=n {
            let (d, hh) = (f64::from(i) * s, f64::from(j) * s);
            let p = scene_spec.rig.grid_point_rig(d, hh);
            if scene_spec.rig.rig_to_vortex(p)[2] < 0.0 {
                continue;
            }
            // Cheap cull on the centre before the outline.
            let Some(c) = scaled.project(p) else {
                continue;
            };
            let reach = scaled.f_px * spec.dot_diameter_m
                / (p - scaled.centre_m).dot(&scaled.axes[2]).max(1e-9);
            if c[0] < -reach || c[1] < -reach || c[0] > w + reach || c[1] > h + reach {
                continue;
            }
            candidates.push([d, hh]);
        }
    }
    dots::render_dots(
        cam,
        scene_spec.rig.grid_distance_m,
        &candidates,
        spec,
        noise_seed,
    )
}

#[cfg(test)]
mod tests;
