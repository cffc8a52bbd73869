//! The calibration picture ([`render_grid`]): every dot of the scene's
//! lattice above the floor that projects into the image, drawn by
//! [`super::dots::render_dots`], with its truth ([`RenderedDot`]).
//!
//! No thesis equation: the study photographed a real board. Which camera and
//! scene to picture is the caller's ([`super::write`]).

use super::super::camera::PinholeCamera;
use super::super::SceneSpec;
use super::spec::{check, scaled_camera};
use super::{dots, RenderError, RenderSpec};
use image::GrayImage;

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
    let n = super::super::GRID_HALF_STEPS;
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
