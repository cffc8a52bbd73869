//! Synthetic stereo scenes with known truth (`debristrack synth`).
//!
//! Two pinhole cameras with radial distortion ([`camera`]) stand where the
//! rig puts them and look at the vortex. A dot grid at the study's 0.127 m
//! spacing covers the background plane `y = l` above the floor; each camera's grid file
//! lists the dots it sees. An object follows a known path ([`path`]); each
//! camera's pixel log holds its projection in every frame where it is in the
//! image, optionally with Gaussian pixel noise and random dropped frames, all
//! from one seed. Camera 2's frame numbers are offset by the sync frames
//! (docs/design.md §3), so `track` must pair them as a lab would.
//!
//! Cameras that are not genlocked: with [`SceneSpec::camera2_offset_frames`]
//! `= o`, camera 2 exposes `o` frames *early* (negative: late). Its frame
//! `sync2 + lead + k` shows the path at camera-1 time `(k - o) / fps`, and
//! the sync light switches off at camera-2 fractional frame `sync2 + o`
//! (frame `f` exposes over `[f, f + exposure)` in its camera's frame units).
//! The true fractional sync of camera 2 is therefore `sync2 + o`; truth rows
//! stay at camera-1 frames and times, so scoring is unchanged.
//!
//! This is the test bed of the stereo pipeline: every accuracy figure of the
//! project is measured on scenes made here. Writing the files is
//! [`write::write_scene`].

pub mod camera;
pub mod centroid_check;
pub mod checks;
pub mod coverage;
pub mod lens_check;
pub mod path;
pub mod render;
pub mod score;
pub mod sync_bound;
pub mod write;

use crate::gridmap::grid_csv::check_grid_dots;
use crate::gridmap::GridDot;
use crate::pixel_log::check_pixel_log;
use crate::pixel_log::PixelObs;
use crate::rig::Rig;
use crate::rng::Rng;
use crate::Vec3;
use camera::PinholeCamera;
use checks::check_scene_frames;
pub use checks::{
    check_spec, scene_frame, SynthError, MAX_DISTORTION, MAX_NOISE_PX, MAX_SCENE_FRAMES,
};
use path::PathSpec;

/// The study's grid spacing, m (0.127 m = 5 in).
pub const THESIS_GRID_SPACING_M: f64 = 0.127;
/// Half-width, in lattice steps, of the candidate grid laid on the plane.
const GRID_HALF_STEPS: i32 = 60;
/// Stream selector mixed into the seed for grid-dot noise.
const GRID_STREAM: u64 = 0x6772_6964_6e6f_6973;
/// Dots and objects this close to the image edge, px, count as unseen.
pub const IMAGE_MARGIN_PX: f64 = 4.0;

/// Everything a synthetic scene is made from.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSpec {
    /// The rig.
    pub rig: Rig,
    /// The object's path.
    pub path: PathSpec,
    /// Focal length, px.
    pub f_px: f64,
    /// Image width, px.
    pub width_px: u32,
    /// Image height, px.
    pub height_px: u32,
    /// Radial distortion k1 (normalised coordinates).
    pub k1: f64,
    /// Radial distortion k2.
    pub k2: f64,
    /// Centre of both cameras' radial distortion, normalised image
    /// coordinates (`[0, 0]`: the principal point; see [`camera`]).
    pub decentre: [f64; 2],
    /// Grid spacing, m.
    pub grid_spacing_m: f64,
    /// Where both cameras look, vortex frame, m.
    pub aim_vortex_m: Vec3,
    /// Standard deviation of the Gaussian noise on object pixels, px.
    pub noise_px: f64,
    /// Standard deviation of the noise on grid-dot pixels, px.
    pub grid_noise_px: f64,
    /// Chance that a camera misses a frame.
    pub dropout: f64,
    /// Seed of every random draw.
    pub seed: u64,
    /// Camera-1 frame where the sync light goes off.
    pub sync1: i64,
    /// Camera-2 frame where the sync light goes off.
    pub sync2: i64,
    /// Frames between the sync and the start of the path.
    pub lead_frames: i64,
    /// How many frames camera 2 exposes before camera 1 at the same frame
    /// count since the sync (negative: after), in `[-1, 1]`; 0 = genlocked.
    pub camera2_offset_frames: f64,
    /// Height of the grid's lower edge above the floor, vortex frame, m: no
    /// dots below it (0: the grid stands on the floor). Raising it makes a
    /// fall's last frames map below the lowest dot row.
    pub grid_bottom_m: f64,
}

/// Largest |camera-2 offset| a scene accepts, frames.
pub const MAX_CAMERA2_OFFSET_FRAMES: f64 = 1.0;

impl Default for SceneSpec {
    fn default() -> Self {
        SceneSpec {
            rig: Rig::thesis(),
            path: PathSpec::hanging_default(),
            f_px: 1700.0,
            width_px: 1920,
            height_px: 1080,
            k1: -0.08,
            k2: 0.0,
            decentre: [0.0, 0.0],
            grid_spacing_m: THESIS_GRID_SPACING_M,
            aim_vortex_m: Vec3::new(0.0, 0.0, 0.5),
            noise_px: 0.0,
            grid_noise_px: 0.0,
            dropout: 0.0,
            seed: 1,
            sync1: 17,
            sync2: 42,
            lead_frames: 10,
            camera2_offset_frames: 0.0,
            grid_bottom_m: 0.0,
        }
    }
}

/// One true position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthRow {
    /// Time since the path started, s.
    pub time_s: f64,
    /// Camera-1 frame.
    pub frame: i64,
    /// Position, vortex frame, m.
    pub position_m: Vec3,
}

/// A generated scene.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The cameras.
    pub cameras: [PinholeCamera; 2],
    /// Each camera's grid dots.
    pub grids: [Vec<GridDot>; 2],
    /// Each camera's pixel log.
    pub logs: [Vec<PixelObs>; 2],
    /// The true path, one row per camera-1 frame.
    pub truth: Vec<TruthRow>,
}

/// Build the two cameras of a spec.
pub fn make_cameras(spec: &SceneSpec) -> Result<[PinholeCamera; 2], SynthError> {
    let aim = spec.rig.vortex_to_rig(spec.aim_vortex_m);
    let cam = |i: u8, c: Vec3| {
        PinholeCamera::look_at(
            c,
            aim,
            spec.f_px,
            spec.width_px,
            spec.height_px,
            spec.k1,
            spec.k2,
        )
        .map(|c| PinholeCamera {
            decentre: spec.decentre,
            ..c
        })
        .ok_or(SynthError::Aim(i))
    };
    Ok([
        cam(1, spec.rig.camera1_rig_m)?,
        cam(2, spec.rig.camera2_rig_m)?,
    ])
}

fn make_grid(spec: &SceneSpec, cam: &PinholeCamera, rng: &mut Rng) -> Vec<GridDot> {
    let s = spec.grid_spacing_m;
    let mut dots = Vec::new();
    for j in -GRID_HALF_STEPS..=GRID_HALF_STEPS {
        for i in -GRID_HALF_STEPS..=GRID_HALF_STEPS {
            let (d, h) = (f64::from(i) * s, f64::from(j) * s);
            let p = spec.rig.grid_point_rig(d, h);
            // The grid stands on the floor (or from grid_bottom_m up): no
            // dots below it.
            if spec.rig.rig_to_vortex(p)[2] < spec.grid_bottom_m {
                continue;
            }
            let Some(px) = cam.project(p) else {
                continue;
            };
            if cam.in_image(px, IMAGE_MARGIN_PX) {
                dots.push(GridDot {
                    d_m: d,
                    h_m: h,
                    u_px: px[0] + spec.grid_noise_px * rng.normal(),
                    v_px: px[1] + spec.grid_noise_px * rng.normal(),
                });
            }
        }
    }
    dots
}

/// The camera-1 time, s, at which camera 2's `k`-th frame since the path's
/// start is exposed (`k / fps` when the cameras are genlocked).
pub fn camera2_time_s(spec: &SceneSpec, k: i64) -> f64 {
    (k as f64 - spec.camera2_offset_frames) / spec.rig.frame_rate_hz
}

/// Camera 2's true fractional sync frame: `sync2 + camera2_offset_frames`.
pub fn true_sync2(spec: &SceneSpec) -> f64 {
    spec.sync2 as f64 + spec.camera2_offset_frames
}

/// Generate the scene of `spec`.
pub fn generate_scene(spec: &SceneSpec) -> Result<Scene, SynthError> {
    check_spec(spec)?;
    let frames = check_scene_frames(spec)?;
    let cameras = make_cameras(spec)?;
    // Separate streams, so the object's noise does not depend on how many
    // dots the grid has (a distorted and an undistorted scene with one seed
    // get the same object noise).
    let mut grid_rng = Rng::seed_from(spec.seed ^ GRID_STREAM);
    let mut rng = Rng::seed_from(spec.seed);
    let grids = [
        make_grid(spec, &cameras[0], &mut grid_rng),
        make_grid(spec, &cameras[1], &mut grid_rng),
    ];
    for (c, g) in grids.iter().enumerate() {
        check_grid_dots(g).map_err(|source| SynthError::GridDots {
            camera: c + 1,
            grid_bottom_m: spec.grid_bottom_m,
            source,
        })?;
    }
    let fps = spec.rig.frame_rate_hz;
    let mut logs: [Vec<PixelObs>; 2] = [Vec::new(), Vec::new()];
    let mut truth = Vec::new();
    for k in 0..=frames {
        let t = k as f64 / fps;
        let p = spec.path.position(t);
        let frame_of = |sync: i64, what| {
            scene_frame(sync, spec.lead_frames, k).ok_or(SynthError::FrameNumber {
                what,
                value: sync,
                frames: spec.lead_frames.saturating_add(k),
            })
        };
        let frame1 = frame_of(spec.sync1, "sync1")?;
        truth.push(TruthRow {
            time_s: t,
            frame: frame1,
            position_m: p,
        });
        let p_rigs = [
            spec.rig.vortex_to_rig(p),
            spec.rig
                .vortex_to_rig(spec.path.position(camera2_time_s(spec, k))),
        ];
        for (c, cam) in cameras.iter().enumerate() {
            let noise = [rng.normal(), rng.normal()];
            let dropped = rng.uniform() < spec.dropout;
            let Some(px) = cam.project(p_rigs[c]) else {
                continue;
            };
            if dropped || !cam.in_image(px, IMAGE_MARGIN_PX) {
                continue;
            }
            let frame = if c == 0 {
                frame1
            } else {
                frame_of(spec.sync2, "sync2")?
            };
            logs[c].push(PixelObs {
                frame,
                u_px: px[0] + spec.noise_px * noise[0],
                v_px: px[1] + spec.noise_px * noise[1],
                line: 0,
                // The noise added is known exactly: the log states it.
                sigma_px: (spec.noise_px > 0.0).then_some(spec.noise_px),
            });
        }
    }
    if logs.iter().any(|l| l.is_empty()) {
        return Err(SynthError::NeverSeen);
    }
    for (c, l) in logs.iter().enumerate() {
        check_pixel_log(l).map_err(|source| SynthError::Log {
            camera: c + 1,
            source,
        })?;
    }
    Ok(Scene {
        cameras,
        grids,
        logs,
        truth,
    })
}

#[cfg(test)]
mod offset_tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn camera2_offset_moves_only_camera2_to_earlier_instants() {
        let base = SceneSpec {
            path: PathSpec::spiral_default(),
            noise_px: 0.2,
            ..SceneSpec::default()
        };
        let early = SceneSpec {
            camera2_offset_frames: 0.37,
            ..base.clone()
        };
        let (a, b) = (
            generate_scene(&base).unwrap(),
            generate_scene(&early).unwrap(),
        );
        // Camera 1, truth and the noise draws are unchanged.
        assert_eq!(a.logs[0], b.logs[0]);
        assert_eq!(a.truth, b.truth);
        assert_eq!(a.logs[1].len(), b.logs[1].len());
        let fps = base.rig.frame_rate_hz;
        for (o, k) in b.logs[1].iter().zip(0i64..) {
            assert_eq!(o.frame, base.sync2 + base.lead_frames + k);
            let p = base.path.position((k as f64 - 0.37) / fps);
            let px = b.cameras[1].project(base.rig.vortex_to_rig(p)).unwrap();
            let noise = [o.u_px - px[0], o.v_px - px[1]];
            let noise0 = [
                a.logs[1][k as usize].u_px
                    - a.cameras[1]
                        .project(base.rig.vortex_to_rig(a.truth[k as usize].position_m))
                        .unwrap()[0],
                a.logs[1][k as usize].v_px
                    - a.cameras[1]
                        .project(base.rig.vortex_to_rig(a.truth[k as usize].position_m))
                        .unwrap()[1],
            ];
            assert_relative_eq!(noise[0], noise0[0], epsilon = 1e-9);
            assert_relative_eq!(noise[1], noise0[1], epsilon = 1e-9);
        }
        assert_relative_eq!(true_sync2(&early), 42.37, epsilon = 1e-12);
        let bad = SceneSpec {
            camera2_offset_frames: 1.5,
            ..base
        };
        assert!(generate_scene(&bad).is_err());
    }
}
