//! The stated centroid uncertainty against the actual centroid error, on
//! frames rendered with known truth and pixel noise (printed by
//! `debristrack bench detect`; the test below holds the model to it).
//!
//! No thesis equation. The frames are camera 1's view of a synthetic
//! scene's first positions, the sync light off; the background is the
//! per-pixel median of up to [`DEFAULT_BACKGROUND_SAMPLES`] of them,
//! as `detect-object` makes it. The truth is the silhouette's exact area
//! centroid (the renderer's). What noise levels to try is the caller's.
//!
//! [`check_centroid_on_disks`] does the same on the independent disk
//! renders of [`super::render::disk`] (supersampled, shaded, gamma, motion
//! and optical blur; truth the mean disk centre over the exposure), for the
//! centroid's accuracy at a given object size.

use rayon::prelude::*;

use super::render::disk::DiskSpec;
use super::render::write::frame_seed;
use super::render::{FrameRenderer, RenderError, RenderSpec};
use super::{Scene, SceneSpec};
use crate::detect::frames::{
    detect_object, median_of_images, sample_indices, FramesError, ObjectOptions,
    DEFAULT_BACKGROUND_SAMPLES, PIXEL_CENTRE_OFFSET,
};

/// What [`check_centroid_sigma`] measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SigmaCheck {
    /// Frames with the whole object in view and detected.
    pub frames: usize,
    /// RMS centroid error per axis against the truth,
    /// `sqrt(mean((du² + dv²) / 2))`, px.
    pub rms_error_px: f64,
    /// Mean stated [`crate::detect::frames::ObjectHit::sigma_px`], px.
    pub mean_sigma_px: f64,
    /// `rms_error_px / mean_sigma_px` (1 when the statement is right).
    pub ratio: f64,
    /// Mean estimated noise of `frame − background`, gray levels.
    pub mean_noise_gray: f64,
}

/// Why [`check_centroid_sigma`] measured nothing.
#[derive(Debug, thiserror::Error)]
pub enum SigmaCheckError {
    /// The frames cannot be rendered.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The background cannot be made.
    #[error(transparent)]
    Frames(#[from] FramesError),
    /// No frame gave a complete, detected object.
    #[error("no rendered frame shows the whole object where the detector finds it")]
    NoFrames,
}

impl crate::error::InputFault for SigmaCheckError {
    fn is_input_fault(&self) -> bool {
        match self {
            SigmaCheckError::Render(e) => e.is_input_fault(),
            SigmaCheckError::Frames(e) => e.is_input_fault(),
            SigmaCheckError::NoFrames => false,
        }
    }
}

/// Renders camera 1's frames of the first `frames` truth rows of `scene`
/// (made from `scene_spec`) with `render`, detects the object in each with
/// `opts` and compares centroid and stated sigma with the truth.
///
/// # Errors
/// [`SigmaCheckError`].
pub fn check_centroid_sigma(
    scene_spec: &SceneSpec,
    scene: &Scene,
    render: &RenderSpec,
    opts: &ObjectOptions,
    frames: usize,
) -> Result<SigmaCheck, SigmaCheckError> {
    let renderer = FrameRenderer::new(&scene.cameras[0], render, render.seed)?;
    let rendered: Vec<_> = scene
        .truth
        .iter()
        .take(frames)
        .enumerate()
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|(i, t)| {
            let p = scene_spec.rig.vortex_to_rig(t.position_m);
            renderer.render(Some(p), false, frame_seed(render.seed, 0, i as i64))
        })
        .collect();
    let picks: Vec<_> = sample_indices(rendered.len(), DEFAULT_BACKGROUND_SAMPLES)
        .into_iter()
        .map(|i| rendered[i].0.clone())
        .collect();
    let background = median_of_images(&picks)?;
    let found: Vec<([f64; 2], f64, f64)> = rendered
        .par_iter()
        .filter_map(|(img, truth)| {
            let t = truth.filter(|t| t.complete)?;
            let hit = detect_object(img, &background, opts).ok()?;
            let d = [0, 1].map(|k| hit.centroid[k] + PIXEL_CENTRE_OFFSET - t.centroid_px[k]);
            Some((d, hit.sigma_px, hit.noise_gray))
        })
        .collect();
    if found.is_empty() {
        return Err(SigmaCheckError::NoFrames);
    }
    let n = found.len() as f64;
    let rms_error_px = (found
        .iter()
        .map(|(d, _, _)| 0.5 * (d[0] * d[0] + d[1] * d[1]))
        .sum::<f64>()
        / n)
        .sqrt();
    let mean_sigma_px = found.iter().map(|f| f.1).sum::<f64>() / n;
    Ok(SigmaCheck {
        frames: found.len(),
        rms_error_px,
        mean_sigma_px,
        ratio: rms_error_px / mean_sigma_px,
        mean_noise_gray: found.iter().map(|f| f.2).sum::<f64>() / n,
    })
}

/// What [`check_centroid_on_disks`] measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiskCheck {
    /// Frames rendered.
    pub frames: usize,
    /// Frames in which the object was found.
    pub found: usize,
    /// RMS centroid error per axis against the truth, px.
    pub rms_error_px: f64,
    /// RMS stated image-noise sigma, px.
    pub rms_sigma_px: f64,
}

/// Seed stream of the disk frames' noise.
const DISK_NOISE_STREAM: u64 = 0x5eed_d15c;

/// Renders the `spec.frames` frames of `spec`, makes the median background
/// of up to [`DEFAULT_BACKGROUND_SAMPLES`] of them, detects the object in
/// each with `opts` and compares the centroid with the truth.
///
/// # Errors
/// [`SigmaCheckError::Frames`] when no background can be made,
/// [`SigmaCheckError::NoFrames`] when no frame gave the object.
pub fn check_centroid_on_disks(
    spec: &DiskSpec,
    opts: &ObjectOptions,
) -> Result<DiskCheck, SigmaCheckError> {
    let rendered: Vec<_> = (0..spec.frames)
        .into_par_iter()
        .map(|f| spec.render_frame(f, spec.seed ^ DISK_NOISE_STREAM ^ (f as u64) << 20))
        .collect();
    let picks: Vec<_> = sample_indices(rendered.len(), DEFAULT_BACKGROUND_SAMPLES)
        .into_iter()
        .map(|i| rendered[i].clone())
        .collect();
    let background = median_of_images(&picks)?;
    let found: Vec<(f64, f64)> = rendered
        .par_iter()
        .enumerate()
        .filter_map(|(f, img)| {
            let hit = detect_object(img, &background, opts).ok()?;
            let t = spec.truth(f);
            let d = [0, 1].map(|k| hit.centroid[k] + PIXEL_CENTRE_OFFSET - t[k]);
            Some((
                0.5 * (d[0] * d[0] + d[1] * d[1]),
                hit.sigma_px * hit.sigma_px,
            ))
        })
        .collect();
    if found.is_empty() {
        return Err(SigmaCheckError::NoFrames);
    }
    let n = found.len() as f64;
    Ok(DiskCheck {
        frames: spec.frames,
        found: found.len(),
        rms_error_px: (found.iter().map(|f| f.0).sum::<f64>() / n).sqrt(),
        rms_sigma_px: (found.iter().map(|f| f.1).sum::<f64>() / n).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::generate_scene;

    /// On 40 seeded noisy frames (half resolution) the stated sigma matches
    /// the actual centroid scatter within a factor of two and grows with the
    /// noise.
    #[test]
    fn stated_sigma_matches_the_centroid_scatter() {
        let spec = SceneSpec::default();
        let scene = generate_scene(&spec).unwrap();
        let mut last = 0.0;
        for noise in [2.0, 5.0, 10.0] {
            let render = RenderSpec {
                noise_sigma: noise,
                scale: 0.5,
                seed: 11,
                ..RenderSpec::default()
            };
            let c = check_centroid_sigma(&spec, &scene, &render, &ObjectOptions::default(), 40)
                .unwrap();
            eprintln!(
                "noise {noise}: {} frames, noise est {:.2}, RMS error {:.4} px, mean sigma {:.4} px, ratio {:.2}",
                c.frames, c.mean_noise_gray, c.rms_error_px, c.mean_sigma_px, c.ratio
            );
            assert!(c.frames >= 30, "{c:?}");
            assert!((0.5..=2.0).contains(&c.ratio), "noise {noise}: {c:?}");
            assert!(c.mean_sigma_px > last, "noise {noise}: {c:?}");
            last = c.mean_sigma_px;
        }
    }

    /// On the independent disk renders (8 and 30 px, blurred, shaded,
    /// gamma, motion blur, noise 1; the bundled kind blurred and smeared
    /// over a whole frame) the object is found in every frame and the
    /// centroid is within its bound of the truth. A constant weight over the
    /// blob's interior (the old weighting) gave 0.016 px at 30 px and
    /// 0.031 px on the smeared bundled kind.
    #[test]
    fn centroid_holds_on_independent_disk_renders() {
        let bundled = DiskSpec {
            background: 215.0,
            object_level: 20.0,
            shading_gray: 0.0,
            gamma: 1.0,
            exposure: 1.0,
            ..DiskSpec::typical(7.2, 0.8, 0.0, 40)
        };
        let cases = [
            (DiskSpec::typical(8.0, 1.0, 1.0, 24), 0.03),
            (DiskSpec::typical(30.0, 1.0, 1.0, 24), 0.01),
            (bundled, 0.015),
        ];
        for (spec, bound) in cases {
            let c = check_centroid_on_disks(&spec, &ObjectOptions::default()).unwrap();
            eprintln!("{} px: {c:?}", spec.diameter_px);
            assert_eq!(c.found, c.frames, "{c:?}");
            assert!(c.rms_error_px < bound, "{} px: {c:?}", spec.diameter_px);
        }
    }
}
