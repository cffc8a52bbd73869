//! The render settings ([`RenderSpec`]): their defaults, their checks, the
//! default sync-light rectangle for a scale, and the camera of a render at a
//! scale ([`scaled_camera`]).
//!
//! No thesis equation: the levels and sizes are the study's lab set-up
//! (a light board with dark dots, a 1 in sphere, a bright sync light).
//! Drawing with the settings is the caller's ([`super::frame`],
//! [`super::grid`], [`super::dots`]).

use super::super::camera::PinholeCamera;
use super::RenderError;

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
/// Largest accepted blur, px.
const MAX_BLUR_SIGMA_PX: f64 = 50.0;
/// Largest accepted render scale.
const MAX_SCALE: f64 = 4.0;
/// Smallest rendered image side, px.
const MIN_IMAGE_SIDE_PX: u32 = 16;
/// Largest image side, px, of a scene camera or a rendered image (16384:
/// above any lab camera; a frame buffer of this side is still allocatable).
pub const MAX_IMAGE_SIDE_PX: u32 = 16_384;
/// Largest rendered image, in pixels (40 Mpx, 4x4 the study's 1920x1080
/// cameras, i.e. `MAX_SCALE` at full resolution, plus margin): a render
/// keeps a few `f32` planes of this size, so at most a few hundred MB.
pub const MAX_IMAGE_PIXELS: u64 = 40_000_000;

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
    /// Share of the frame interval each exposure lasts, in `(0, 1]`
    /// (1 = the whole frame); frame `f` exposes over `[f, f + exposure)`.
    pub exposure: f64,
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
            exposure: 1.0,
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

/// `Ok` when `value` is finite and `ok`, else a [`RenderError::Range`].
pub(super) fn check(
    what: &'static str,
    value: f64,
    ok: bool,
    why: &'static str,
) -> Result<(), RenderError> {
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
            (crate::object::MIN_SIZE_M..=crate::object::MAX_SIZE_M)
                .contains(&self.object_diameter_m),
            "must be an object's size, 1 mm to 1 m",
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
        check(
            "exposure",
            self.exposure,
            self.exposure > 0.0 && self.exposure <= 1.0,
            "must be in (0, 1] of a frame",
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

/// The rendered image size `[width, height]`, px, of a `width` x `height`
/// camera at `scale`, checked against [`MAX_IMAGE_SIDE_PX`] and
/// [`MAX_IMAGE_PIXELS`] before anything is allocated.
pub fn check_render_size(width: u32, height: u32, scale: f64) -> Result<[u32; 2], RenderError> {
    let side = |v: u32| (f64::from(v) * scale).round();
    let (w, h) = (side(width), side(height));
    let max_side = f64::from(MAX_IMAGE_SIDE_PX);
    let ok =
        scale.is_finite() && w <= max_side && h <= max_side && w * h <= MAX_IMAGE_PIXELS as f64;
    if !ok {
        return Err(RenderError::TooLarge {
            width: w,
            height: h,
            max_side: MAX_IMAGE_SIDE_PX,
            max_pixels: MAX_IMAGE_PIXELS,
        });
    }
    // In range of u32: both are at most MAX_IMAGE_SIDE_PX and not negative.
    Ok([w.max(0.0) as u32, h.max(0.0) as u32])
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
    let [w, h] = check_render_size(cam.width_px, cam.height_px, scale)?;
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
