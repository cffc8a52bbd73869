//! Writing a scene's rendered images: `grid1.png`, `grid2.png`,
//! `frames1/frame_NNNNN.png`, `frames2/...`, the truth of what was drawn
//! (`render_grid1.csv`, `render_grid2.csv`, `render_truth1.csv`,
//! `render_truth2.csv`) and `render.toml`. Every file is written atomically
//! (temporary sibling, then rename).

use super::{render_grid, FrameRenderer, RenderError, RenderSpec, RenderedDot, RenderedObject};
use crate::io::Output;
use crate::synth::{camera2_time_s, scene_frame, true_sync2, Scene, SceneSpec};
use image::codecs::jpeg::JpegEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, GrayImage, ImageEncoder};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Frames rendered before each camera's sync frame (the light is on in them).
pub const PRE_SYNC_FRAMES: i64 = 5;
/// JPEG quality of jpg frames.
pub const JPEG_QUALITY: u8 = 95;
/// Stream selector mixed into the seed for per-frame noise.
const FRAME_NOISE_STREAM: u64 = 0x6672_616d_656e_6f69;
/// Stream selector mixed into the seed for the grid pictures' noise.
const GRID_NOISE_STREAM: u64 = 0x6772_6964_7069_6373;
/// Multiplier that spreads camera and frame numbers over the seed.
const SEED_SPREAD: u64 = 0x9E37_79B9_7F4A_7C15;

/// The file format of the frames (grid pictures are always PNG).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FrameFormat {
    /// Lossless PNG.
    #[default]
    Png,
    /// JPEG at quality 95.
    Jpg,
}

impl FrameFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            FrameFormat::Png => "png",
            FrameFormat::Jpg => "jpg",
        }
    }
}

/// What [`write_rendered`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSummary {
    /// Rendered image size `[width, height]`, px.
    pub image_px: [u32; 2],
    /// First and last frame number written, per camera.
    pub frame_range: [[i64; 2]; 2],
    /// Frames written per camera.
    pub frames: [usize; 2],
    /// Frames with the object drawn, per camera.
    pub object_frames: [usize; 2],
    /// Dots drawn in each grid picture.
    pub dots: [usize; 2],
}

/// The seed of camera `c`'s (0 or 1) frame `frame`.
pub fn frame_seed(seed: u64, camera: usize, frame: i64) -> u64 {
    seed ^ FRAME_NOISE_STREAM
        ^ (camera as u64 + 1)
            .wrapping_mul(SEED_SPREAD)
            .rotate_left(17)
        ^ (frame as u64).wrapping_mul(SEED_SPREAD)
}

/// The name of frame `frame` in a camera's frames folder.
pub fn frame_name(frame: i64, format: FrameFormat) -> String {
    format!("frame_{frame:05}.{}", format.extension())
}

fn encode(img: &GrayImage, format: FrameFormat, path: &Path) -> Result<Vec<u8>, RenderError> {
    let mut buf = Vec::new();
    let res = match format {
        FrameFormat::Png => {
            PngEncoder::new_with_quality(&mut buf, CompressionType::Fast, FilterType::Sub)
                .write_image(
                    img.as_raw(),
                    img.width(),
                    img.height(),
                    ExtendedColorType::L8,
                )
        }
        FrameFormat::Jpg => JpegEncoder::new_with_quality(&mut buf, JPEG_QUALITY).write_image(
            img.as_raw(),
            img.width(),
            img.height(),
            ExtendedColorType::L8,
        ),
    };
    res.map_err(|source| RenderError::Encode {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(buf)
}

fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), RenderError> {
    let mut out = Output::create(Some(path))?;
    out.writer()
        .write_all(bytes)
        .map_err(|source| RenderError::Write {
            path: path.to_path_buf(),
            source,
        })?;
    out.finish()?;
    Ok(())
}

fn write_image(path: &Path, img: &GrayImage, format: FrameFormat) -> Result<(), RenderError> {
    write_bytes(path, &encode(img, format, path)?)
}

fn make_dir(path: &Path) -> Result<(), RenderError> {
    Ok(crate::io::create_dirs(path)?)
}

fn dots_csv(dots: &[RenderedDot]) -> String {
    let mut s = String::from(
        "d_m,h_m,centroid_u_px,centroid_v_px,centre_u_px,centre_v_px,area_px,complete\n",
    );
    for d in dots {
        s.push_str(&format!(
            "{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.4},{}\n",
            d.d_m,
            d.h_m,
            d.centroid_px[0],
            d.centroid_px[1],
            d.centre_px[0],
            d.centre_px[1],
            d.area_px,
            d.complete
        ));
    }
    s
}

fn truth_csv(rows: &[(i64, Option<RenderedObject>)]) -> String {
    let mut s = String::from(
        "frame,centroid_u_px,centroid_v_px,centre_u_px,centre_v_px,area_px,complete\n",
    );
    for (f, o) in rows {
        if let Some(o) = o {
            s.push_str(&format!(
                "{},{:.6},{:.6},{:.6},{:.6},{:.4},{}\n",
                f,
                o.centroid_px[0],
                o.centroid_px[1],
                o.centre_px[0],
                o.centre_px[1],
                o.area_px,
                o.complete
            ));
        }
    }
    s
}

/// The `render.toml` lines of a partly lit switch-off frame (none for a
/// genlocked, whole-frame exposure, so such renders are written as before).
fn partial_light_toml(scene_spec: &SceneSpec, spec: &RenderSpec) -> String {
    if scene_spec.camera2_offset_frames == 0.0 && spec.exposure == 1.0 {
        return String::new();
    }
    format!(
        "# Frame f exposes over [f, f + exposure); the light switches off at fractional\n\
         # frame sync1 (camera 1) and sync2_true (camera 2), so the frame it switches off\n\
         # in is partly lit.\n\
         exposure = {}\nsync2_true = {}\n",
        spec.exposure,
        true_sync2(scene_spec)
    )
}

fn render_toml(
    scene_spec: &SceneSpec,
    spec: &RenderSpec,
    format: FrameFormat,
    sum: &RenderSummary,
) -> String {
    let r = spec.sync_roi;
    format!(
        "# Rendered images of the synthetic scene (debristrack {version}).\n\
         # Pixel (i, j) covers [i, i+1] x [j, j+1]; coordinates are of the rendered\n\
         # image ({w} x {h} px = scale x the scene's cameras).\n\
         # The sync light is on (sync_level) in frames < sync, off (background) from sync on.\n\
         scale = {scale}\n\
         image_px = [{w}, {h}]\n\
         focal_px = {f}\n\
         frames_format = \"{fmt}\"\n\
         frame_files = [\"frames1/frame_NNNNN.{fmt}\", \"frames2/frame_NNNNN.{fmt}\"]\n\
         grid_files = [\"grid1.png\", \"grid2.png\"]\n\
         truth_files = [\"render_truth1.csv\", \"render_truth2.csv\"]\n\
         grid_truth_files = [\"render_grid1.csv\", \"render_grid2.csv\"]\n\
         frame_range1 = [{a0}, {a1}]\nframe_range2 = [{b0}, {b1}]\n\
         sync1 = {s1}\nsync2 = {s2}\n\
         sync_roi1 = [{rx}, {ry}, {rw}, {rh}]   # x, y, w, h\n\
         sync_roi2 = [{rx}, {ry}, {rw}, {rh}]\n\
         dot_diameter_m = {dd}\n\
         object_diameter_m = {od}\n\
         background_level = {bg}\ndot_level = {dl}\nobject_level = {ol}\nsync_level = {sl}\n\
         texture_gray = {tex}\n\
         noise_sigma = {ns}\nblur_sigma_px = {bl}\nuneven_light = {ul}\n\
         seed = {seed}\n\
         grid_dots = [{g1}, {g2}]\n\
         object_frames = [{o1}, {o2}]\n{partial}",
        version = env!("CARGO_PKG_VERSION"),
        scale = spec.scale,
        w = sum.image_px[0],
        h = sum.image_px[1],
        f = scene_spec.f_px * spec.scale,
        fmt = format.extension(),
        a0 = sum.frame_range[0][0],
        a1 = sum.frame_range[0][1],
        b0 = sum.frame_range[1][0],
        b1 = sum.frame_range[1][1],
        s1 = scene_spec.sync1,
        s2 = scene_spec.sync2,
        rx = r[0],
        ry = r[1],
        rw = r[2],
        rh = r[3],
        dd = spec.dot_diameter_m,
        od = spec.object_diameter_m,
        bg = spec.background,
        dl = spec.dot_level,
        ol = spec.object_level,
        sl = spec.sync_level,
        tex = spec.texture_gray,
        ns = spec.noise_sigma,
        bl = spec.blur_sigma_px,
        ul = spec.uneven_light,
        seed = spec.seed,
        g1 = sum.dots[0],
        g2 = sum.dots[1],
        o1 = sum.object_frames[0],
        o2 = sum.object_frames[1],
        partial = partial_light_toml(scene_spec, spec),
    )
}

/// The share of frame `f`'s exposure `[f, f + exposure)` before the light
/// switches off at fractional frame `switch_off`: 1 before, 0 after, partial
/// in the frame during which it switches off.
pub fn light_on_share(switch_off: f64, f: i64, exposure: f64) -> f64 {
    ((switch_off - f as f64) / exposure).clamp(0.0, 1.0)
}

/// Render and write the images of `scene` (made from `scene_spec`) into
/// `dir` (created if needed): both grid pictures and, per camera, every frame
/// from [`PRE_SYNC_FRAMES`] before its sync frame (not below 0) to the end of
/// the path. Frames are rendered in parallel.
pub fn write_rendered(
    dir: &Path,
    scene_spec: &SceneSpec,
    scene: &Scene,
    spec: &RenderSpec,
    format: FrameFormat,
) -> Result<RenderSummary, RenderError> {
    spec.validate()?;
    make_dir(dir)?;
    let n_path = scene.truth.len() as i64;
    let mut sum = RenderSummary {
        image_px: [0, 0],
        frame_range: [[0, 0]; 2],
        frames: [0, 0],
        object_frames: [0, 0],
        dots: [0, 0],
    };
    for (c, cam) in scene.cameras.iter().enumerate() {
        let (img, dots) = render_grid(
            scene_spec,
            cam,
            spec,
            spec.seed ^ GRID_NOISE_STREAM ^ (c as u64 + 1).wrapping_mul(SEED_SPREAD),
        )?;
        sum.image_px = [img.width(), img.height()];
        sum.dots[c] = dots.len();
        write_image(
            &dir.join(format!("grid{}.png", c + 1)),
            &img,
            FrameFormat::Png,
        )?;
        write_bytes(
            &dir.join(format!("render_grid{}.csv", c + 1)),
            dots_csv(&dots).as_bytes(),
        )?;

        let sync = if c == 0 {
            scene_spec.sync1
        } else {
            scene_spec.sync2
        };
        // Where in the camera's frames the light switches off, fractional.
        let switch_off = if c == 0 {
            scene_spec.sync1 as f64
        } else {
            true_sync2(scene_spec)
        };
        let frame_range = || RenderError::Range {
            what: "sync frame",
            value: sync as f64,
            why: "the scene's frames from it pass the largest frame number",
        };
        let start = scene_frame(sync, scene_spec.lead_frames, 0).ok_or_else(frame_range)?;
        let first = sync.saturating_sub(PRE_SYNC_FRAMES).max(0);
        let last = scene_frame(start, n_path, -1)
            .ok_or_else(frame_range)?
            .max(first);
        let folder: PathBuf = dir.join(format!("frames{}", c + 1));
        make_dir(&folder)?;
        let renderer = FrameRenderer::new(cam, spec, spec.seed.wrapping_add(c as u64))?;
        let rows = (first..=last)
            .into_par_iter()
            .map(|f| {
                let k = f.checked_sub(start).unwrap_or(-1);
                let object = usize::try_from(k)
                    .ok()
                    .and_then(|i| scene.truth.get(i))
                    .map(|t| match c {
                        0 => t.position_m,
                        _ => scene_spec.path.position(camera2_time_s(scene_spec, k)),
                    })
                    .map(|p| scene_spec.rig.vortex_to_rig(p));
                let light = light_on_share(switch_off, f, spec.exposure);
                let (img, truth) =
                    renderer.render_light(object, light, frame_seed(spec.seed, c, f));
                write_image(&folder.join(frame_name(f, format)), &img, format)?;
                Ok((f, truth))
            })
            .collect::<Result<Vec<_>, RenderError>>()?;
        sum.frame_range[c] = [first, last];
        sum.frames[c] = rows.len();
        sum.object_frames[c] = rows.iter().filter(|r| r.1.is_some()).count();
        write_bytes(
            &dir.join(format!("render_truth{}.csv", c + 1)),
            truth_csv(&rows).as_bytes(),
        )?;
    }
    write_bytes(
        &dir.join("render.toml"),
        render_toml(scene_spec, spec, format, &sum).as_bytes(),
    )?;
    Ok(sum)
}
