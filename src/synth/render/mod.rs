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
//! [`PinholeCamera::project`](super::camera::PinholeCamera::project)
//! (distortion included): a dot's outline is [`OUTLINE_POINTS`] points of its
//! circle on the grid plane, the sphere's is its limb circle (where the tangent cone from the camera centre touches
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
//! explicit list of dots, and composites of two, are [`dots`]. A second,
//! independent render path for checking the object centroid (point
//! supersampling, shading, gamma, motion and optical blur) is [`disk`].
//!
//! The parts: [`spec`] (the settings, their defaults and checks, the scaled
//! camera), [`outline`] (projected outline polygons), `shade` (illumination
//! and painting shared by frames and dot pictures), [`frame`] (camera frames
//! with the object and the sync light) and [`grid`] (the calibration
//! picture); [`raster`] is the pixel-level machinery under them.

use crate::value_text::show_value;
pub mod disk;
pub mod dots;
pub mod frame;
pub mod grid;
pub mod outline;
pub mod raster;
mod shade;
pub mod spec;
pub mod write;

use thiserror::Error;

pub use dots::{composite_darker, render_dots};
pub use frame::{render_frame, FrameRenderer, RenderedObject};
pub use grid::{render_grid, RenderedDot};
pub use outline::{dot_outline, sphere_outline, OUTLINE_POINTS};
pub use spec::{
    check_render_size, default_sync_roi, scaled_camera, RenderSpec, BACKGROUND_LEVEL,
    DEFAULT_DOT_DIAMETER_M, DEFAULT_OBJECT_DIAMETER_M, DEFAULT_TEXTURE_GRAY, DOT_LEVEL,
    FULL_RES_SYNC_ROI, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE_PX, OBJECT_LEVEL, SYNC_LEVEL,
};
pub use write::{write_rendered, FrameFormat, RenderSummary};

/// A render that cannot be made or written.
#[derive(Debug, Error)]
pub enum RenderError {
    /// A setting out of range.
    #[error("{what} = {} is out of range: {why}", show_value(*value))]
    Range {
        /// Which setting.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The range.
        why: &'static str,
    },
    /// A rendered image larger than the limits.
    #[error("a rendered image of {width} x {height} px is too large: the limit is {max_side} px a side and {max_pixels} px in all; lower --width, --height or --scale")]
    TooLarge {
        /// Rendered width, px.
        width: f64,
        /// Rendered height, px.
        height: f64,
        /// [`MAX_IMAGE_SIDE_PX`].
        max_side: u32,
        /// [`MAX_IMAGE_PIXELS`].
        max_pixels: u64,
    },
    /// A file or folder could not be prepared or committed.
    #[error(transparent)]
    Output(#[from] crate::io::OutputError),
    /// A write failed.
    #[error("writing {path}")]
    Write {
        /// File.
        path: std::path::PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// An image could not be encoded.
    #[error("encoding {path}")]
    Encode {
        /// File.
        path: std::path::PathBuf,
        /// Cause.
        source: image::ImageError,
    },
}

/// A render or scene writer wraps an output fault transparently (so the
/// chain shows only the fault's own cause): its verdict is the fault's.
impl crate::error::InputFault for RenderError {
    fn is_input_fault(&self) -> bool {
        use crate::synth::render::RenderError;
        match self {
            RenderError::Range { .. } | RenderError::TooLarge { .. } => true,
            RenderError::Output(e) => e.is_usage(),
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests;
