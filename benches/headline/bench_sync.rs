//! `debristrack bench sync`: sub-frame camera synchronisation on synthetic
//! flights (docs/design.md §13). Camera 2 exposes a fraction of a frame
//! early; the 3D error is measured with the whole-frame syncs, on the same
//! scene genlocked, with the true fractional sync, and with `--refine-sync`
//! from the whole-frame syncs; `detect-sync` reads rendered frames whose
//! switch-off frame is partly lit. Errors are pooled over seeded scenes.

use super::exit::Result;
use debristrack::detect::frames::{
    brightness_trace, find_switch_off, fractional_switch_off, list_frames, FractionalSync, Roi,
};
use debristrack::gridmap::MapMode;
use debristrack::synth::path::PathSpec;
use debristrack::synth::render::{default_sync_roi, write_rendered, FrameFormat, RenderSpec};
use debristrack::synth::score::{
    read_framed_positions, read_truth, score, score_sigmas, SigmaSums,
};
use debristrack::synth::sync_bound::{bound_unbiased_offset, MAX_BOUND_DEGREE};
use debristrack::synth::write::write_scene;
use debristrack::synth::{generate_scene, true_sync2, SceneSpec};
use debristrack::track::job::{TrackJob, TrackSettings};
use debristrack::track::refine_sync::refine_sync2;
use debristrack::track::TrackConfig;
use std::path::Path;

/// The flight of `bench sync`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SyncPath {
    /// The spiral fall (12 frames in view).
    Spiral,
    /// The hung object's circles (3 revolutions, 108 frames).
    Hanging,
}

/// Options of `bench sync`.
#[derive(Debug, clap::Args)]
pub struct SyncBenchArgs {
    /// The flight.
    #[arg(long, value_enum, default_value_t = SyncPath::Spiral)]
    pub path: SyncPath,
    /// Seeded scenes to pool the errors over (seeds 1..=N).
    #[arg(long, default_value_t = 20)]
    pub seeds: u64,
    /// Frames by which camera 2 exposes early.
    #[arg(
        long,
        value_name = "FRAMES",
        default_value_t = 0.37,
        allow_negative_numbers = true
    )]
    pub offset_frames: f64,
    /// Gaussian noise on the object's pixels, px.
    #[arg(long, value_name = "PX", default_value_t = 0.2)]
    pub noise_px: f64,
    /// Start height of the spiral fall (default the study's Test-1-like
    /// 0.2795 m, 12 frames in view; a higher start is a longer flight),
    /// e.g. 600mm; a bare number is in metres.
    #[arg(long, value_name = "LENGTH", value_parser = debristrack::units::parse_length_m)]
    pub h0: Option<f64>,
    /// Exposure of the rendered frames, share of a frame, in (0, 1].
    #[arg(long, value_name = "FRACTION_OF_FRAME", default_value_t = 1.0)]
    pub exposure: f64,
}

/// Scale of the frames rendered for `detect-sync` (only the light matters).
const RENDER_SCALE: f64 = 0.25;
/// Gray-level noise of those frames.
const RENDER_NOISE: f64 = 1.0;

/// Sum of squared 3D errors, mm^2, and rows, pooled over scenes.
#[derive(Debug, Clone, Copy, Default)]
struct Pooled {
    sum2: f64,
    rows: usize,
}

impl Pooled {
    fn add(&mut self, rms_mm: f64, rows: usize) {
        self.sum2 += rms_mm * rms_mm * rows as f64;
        self.rows += rows;
    }

    fn rms_mm(&self) -> f64 {
        (self.sum2 / self.rows.max(1) as f64).sqrt()
    }
}

/// The figures of [`measure_sync`].
#[derive(Debug, Clone, Default)]
pub struct SyncFigures {
    /// Scenes.
    pub scenes: usize,
    /// RMS 3D error, mm: whole-frame syncs, genlocked scene, true
    /// fractional sync, refined sync, and sync2 off the truth by the joint
    /// fit's bound either way.
    pub rms_mm: [f64; 5],
    /// The joint fit's bound per scene (`synth::sync_bound`), frames, with
    /// its degree, and the idealised joint fit's error on the noisy logs.
    pub joint_bounds: Vec<f64>,
    /// Degree of each of those.
    pub joint_degrees: Vec<usize>,
    /// The joint fit's error on each scene's noisy logs, frames.
    pub joint_errors: Vec<f64>,
    /// Scenes no polynomial up to the largest degree holds.
    pub joint_unheld: usize,
    /// Refined minus true sync2 per scene, frames.
    pub refine_errors: Vec<f64>,
    /// Uncertainty the refinement stated per scene, frames.
    pub refine_sigmas: Vec<f64>,
    /// The information bound of its rows per scene, frames.
    pub refine_bounds: Vec<f64>,
    /// The uncertainty it states with the pixel noise estimated from the
    /// logs' scatter (no `--pixel-sigma`), per scene, frames.
    pub refine_sigmas_estimated: Vec<f64>,
    /// `detect-sync` minus the true switch-off, per scene and camera with a
    /// partly lit frame, frames.
    pub detect_errors: Vec<f64>,
    /// The uncertainty `detect-sync` stated for each of those, frames.
    pub detect_sigmas: Vec<f64>,
    /// Readings with no partly lit frame (between exposures, exposure < 1).
    pub between_exposures: usize,
    /// The refined tracks' stated sigmas (pixel sigma = the noise) against
    /// truth, pooled: without the sync term, with it.
    pub sigma_sums: [SigmaSums; 2],
}

/// One track of a scene, and what it gave.
struct Tracked {
    rms_mm: f64,
    rows: usize,
    /// Refined sync2, its sigma, the information bound and the sigma
    /// with the pixel noise estimated, frames.
    refined: Option<[f64; 4]>,
    /// Stated sigmas against truth, with and without the sync term
    /// (refined tracks with a pixel sigma only).
    sigmas: Option<[SigmaSums; 2]>,
}

/// Track the scene in `dir` with the given syncs; with `pixel_sigma` the
/// refined track is scored for its stated sigmas too, with the refined
/// sync's uncertainty and without it.
fn track_error(dir: &Path, sync: [f64; 2], refine: bool, pixel_sigma: f64) -> Result<Tracked> {
    let out = dir.join(format!("track-{}.csv", u8::from(refine)));
    let settings = TrackSettings {
        refine_sync: refine,
        map_mode: MapMode::Local,
        pixel_sigma_px: refine.then_some(pixel_sigma),
        ..TrackSettings::scene(dir, sync, &out)
    };
    let mut run = TrackJob::load(&settings)?;
    let truth = read_truth(&dir.join("truth.csv"))?;
    let mut tracked = Tracked {
        rms_mm: 0.0,
        rows: 0,
        refined: None,
        sigmas: None,
    };
    if refine {
        let estimated = refine_estimating_noise(&run)?;
        let r = run.apply_refined_sync()?;
        tracked.refined = Some([r.sync2, r.sigma_frames, r.bound_frames, estimated]);
        let mut sums = [SigmaSums::default(); 2];
        for (k, sync_sigma) in [0.0, r.sigma_frames].into_iter().enumerate() {
            run.config.sync_sigma_frames = Some(sync_sigma);
            run.execute()?;
            sums[k] = score_sigmas(&out, &truth)?;
        }
        tracked.sigmas = Some(sums);
    } else {
        run.execute()?;
    }
    let s = score(&read_framed_positions(&out)?, &truth);
    tracked.rms_mm = s.rms_mm;
    tracked.rows = s.matched;
    Ok(tracked)
}

/// The refined sync's sigma of `run` with the pixel noise estimated from
/// the logs' scatter: no `--pixel-sigma`, and the logs' `sigma_px` column
/// (the scene's true noise) left out.
fn refine_estimating_noise(run: &TrackJob) -> Result<f64> {
    let mut logs = run.read_logs()?.clone();
    for o in logs.iter_mut().flatten() {
        o.sigma_px = None;
    }
    let config = TrackConfig {
        pixel_sigma_px: None,
        ..run.config
    };
    let r = refine_sync2(
        &run.rig,
        [&run.grids[0], &run.grids[1]],
        [&logs[0], &logs[1]],
        [&run.logs[0], &run.logs[1]],
        &config,
    )?;
    Ok(r.sigma_frames)
}

/// The fractional switch-off `detect-sync` reads in `frames`.
fn detect_sync(frames: &Path, roi: [u32; 4], exposure: f64) -> Result<FractionalSync> {
    let roi = Roi {
        x: roi[0],
        y: roi[1],
        w: roi[2],
        h: roi[3],
    };
    let trace = brightness_trace(&list_frames(frames)?, roi)?;
    let sync = find_switch_off(&trace)?;
    Ok(fractional_switch_off(&trace, &sync, exposure, roi.area())?)
}

/// The default spiral fall started at height `h0`, m.
fn spiral_from(h0: f64) -> PathSpec {
    let mut path = PathSpec::spiral_default();
    if let PathSpec::Spiral { h0_m, .. } = &mut path {
        *h0_m = h0;
    }
    path
}

/// Measure the figures of the module on `a.seeds` flights.
pub fn measure_sync(a: &SyncBenchArgs) -> Result<SyncFigures> {
    let mut pooled = [Pooled::default(); 5];
    let mut fig = SyncFigures::default();
    let root = tempfile::tempdir()?;
    for seed in 1..=a.seeds.max(1) {
        let spec = SceneSpec {
            path: match a.path {
                SyncPath::Spiral => a.h0.map_or_else(PathSpec::spiral_default, spiral_from),
                SyncPath::Hanging => PathSpec::hanging_default(),
            },
            noise_px: a.noise_px,
            seed,
            camera2_offset_frames: a.offset_frames,
            ..SceneSpec::default()
        };
        let genlocked = SceneSpec {
            camera2_offset_frames: 0.0,
            ..spec.clone()
        };
        let whole = [spec.sync1 as f64, spec.sync2 as f64];
        for (k, s) in [&spec, &genlocked].into_iter().enumerate() {
            let dir = root.path().join(format!("{seed}-{k}"));
            let scene = generate_scene(s)?;
            write_scene(&dir, s, &scene)?;
            let noise = a.noise_px;
            if k == 1 {
                let t = track_error(&dir, whole, false, noise)?;
                pooled[1].add(t.rms_mm, t.rows);
                continue;
            }
            let t = track_error(&dir, whole, false, noise)?;
            pooled[0].add(t.rms_mm, t.rows);
            let t = track_error(&dir, [whole[0], true_sync2(s)], false, noise)?;
            pooled[2].add(t.rms_mm, t.rows);
            let t = track_error(&dir, whole, true, noise)?;
            pooled[3].add(t.rms_mm, t.rows);
            match bound_unbiased_offset(s, &scene, noise) {
                Some(b) => {
                    for sign in [1.0, -1.0] {
                        let off = true_sync2(s) + sign * b.bound_frames;
                        let t = track_error(&dir, [whole[0], off], false, noise)?;
                        pooled[4].add(t.rms_mm, t.rows);
                    }
                    fig.joint_bounds.push(b.bound_frames);
                    fig.joint_degrees.push(b.degree);
                    fig.joint_errors.push(b.error_frames);
                }
                None => fig.joint_unheld += 1,
            }
            if let Some([s2, sigma, bound, estimated]) = t.refined {
                fig.refine_sigmas_estimated.push(estimated);
                fig.refine_errors.push(s2 - true_sync2(s));
                fig.refine_sigmas.push(sigma);
                fig.refine_bounds.push(bound);
            }
            if let Some(sums) = t.sigmas {
                fig.sigma_sums[0].add(&sums[0]);
                fig.sigma_sums[1].add(&sums[1]);
            }
        }
        let render = RenderSpec {
            scale: RENDER_SCALE,
            sync_roi: default_sync_roi(RENDER_SCALE),
            noise_sigma: RENDER_NOISE,
            exposure: a.exposure,
            seed,
            ..RenderSpec::default()
        };
        let dir = root.path().join(format!("{seed}-render"));
        let mut scene = generate_scene(&spec)?;
        // Only the light is read: a short path renders fewer frames.
        scene.truth.truncate(1);
        write_rendered(&dir, &spec, &scene, &render, FrameFormat::Png)?;
        for (c, truth) in [spec.sync1 as f64, true_sync2(&spec)]
            .into_iter()
            .enumerate()
        {
            let got = detect_sync(
                &dir.join(format!("frames{}", c + 1)),
                render.sync_roi,
                a.exposure,
            )?;
            if got.between_exposures {
                fig.between_exposures += 1;
            } else {
                fig.detect_errors.push(got.frame - truth);
                fig.detect_sigmas.push(got.sigma_frames);
            }
        }
        fig.scenes += 1;
    }
    fig.rms_mm = pooled.map(|p| p.rms_mm());
    Ok(fig)
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Run `bench sync`.
pub fn run(a: &SyncBenchArgs) -> Result<()> {
    if !(a.exposure > 0.0 && a.exposure <= 1.0) {
        return Err(super::exit::usage(format!(
            "--exposure {} is out of range: it is the exposure's share of a frame, in (0, 1]",
            a.exposure
        )));
    }
    if a.h0.is_some() && a.path == SyncPath::Hanging {
        return Err(super::exit::usage(
            "--h0 is the spiral's start height: it does not go with --path hanging",
        ));
    }
    let f = measure_sync(a)?;
    let [whole, genlocked, fractional, refined, at_bound] = f.rms_mm;
    outln!(
        "sync: {} flight{}, k1 -0.08, {} px noise, camera 2 {} frame early, {} seeded scenes; 3D RMS error pooled over them",
        match a.path {
            SyncPath::Spiral => "spiral",
            SyncPath::Hanging => "hanging",
        },
        a.h0.map_or(String::new(), |h| format!(" from h0 {h} m")),
        a.noise_px,
        a.offset_frames,
        f.scenes
    )?;
    outln!("  whole-frame syncs (17, 42): {whole:.2} mm")?;
    outln!("  same scenes genlocked (no offset): {genlocked:.2} mm")?;
    outln!(
        "  true fractional sync2: {fractional:.2} mm = {:.2}x genlocked (acceptance <= 1.2x)",
        fractional / genlocked
    )?;
    outln!(
        "  --refine-sync from the whole-frame syncs: {refined:.2} mm = {:.2}x genlocked (acceptance <= 1.2x); refined sync2 error RMS {:.4} frame, max {:.4}; stated sigma RMS {:.4} frame (with the pixel noise estimated from the logs: {:.4}); information bound of its rows RMS {:.4} frame",
        refined / genlocked,
        rms(&f.refine_errors),
        max_abs(&f.refine_errors),
        rms(&f.refine_sigmas),
        rms(&f.refine_sigmas_estimated),
        rms(&f.refine_bounds)
    )?;
    if f.joint_bounds.is_empty() {
        outln!(
            "  joint-fit bound (synth::sync_bound): no polynomial path of degree <= {MAX_BOUND_DEGREE} holds this flight in {} scenes; not computed",
            f.joint_unheld
        )?;
    } else {
        let (lo, hi) = f
            .joint_degrees
            .iter()
            .fold((usize::MAX, 0), |(l, h), d| (l.min(*d), h.max(*d)));
        outln!(
            "  joint-fit bound (synth::sync_bound; idealised: the true cameras, the path a polynomial in time of the lowest degree that holds it, {lo}-{hi}, all four pixel coordinates of every frame): RMS {:.4} frame over {} scenes; that joint fit's own sync2 error on the logs RMS {:.4} frame; a sync2 off the truth by the bound either way: {at_bound:.2} mm = {:.2}x genlocked (no unbiased estimator from these pixels is expected to do better){}",
            rms(&f.joint_bounds),
            f.joint_bounds.len(),
            rms(&f.joint_errors),
            at_bound / genlocked,
            if f.joint_unheld > 0 {
                format!("; {} scenes not held by a polynomial, left out", f.joint_unheld)
            } else {
                String::new()
            }
        )?;
    }
    let [without, with] = f.sigma_sums.map(|s| s.scatter_over_sigma());
    outln!(
        "  3D sigmas of the refined tracks (pixel sigma {} px), RMS error / RMS stated sigma x, y, z over {} rows: pixel term only {:.2}, {:.2}, {:.2}; with the refined sync's uncertainty {:.2}, {:.2}, {:.2} (1 = sigmas right)",
        a.noise_px,
        f.sigma_sums[1].rows,
        without[0],
        without[1],
        without[2],
        with[0],
        with[1],
        with[2]
    )?;
    outln!(
        "  detect-sync on rendered frames (partly lit switch-off frame, exposure {}): error max {:.4} frame, RMS {:.4} over {} readings (acceptance <= 0.05); stated sigma RMS {:.4} frame; {} readings between exposures left out",
        a.exposure,
        max_abs(&f.detect_errors),
        rms(&f.detect_errors),
        f.detect_errors.len(),
        rms(&f.detect_sigmas),
        f.between_exposures
    )?;
    Ok(())
}
