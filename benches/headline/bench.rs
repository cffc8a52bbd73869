//! `debristrack bench`: the headline performance figures, measured here.

use super::exit::Result;
use clap::{Subcommand, ValueEnum};
use debristrack::gridmap::{GridMapper, MapMode};
use debristrack::pixel_log::PixelLogReader;
use debristrack::synth::score::sample_pixel_pairs;
use debristrack::synth::{generate_scene, SceneSpec};
use debristrack::track::{build_track, TrackConfig};
use debristrack::triangulate::{triangulate, GridHit, Method};
use std::hint::black_box;
use std::io::Write;
use std::time::Instant;

/// What to measure.
#[derive(Debug, Subcommand)]
pub enum Which {
    /// Pixel mapping + triangulation throughput (one core) and track memory.
    Stereo(StereoArgs),
    /// One Test-1 sphere flight (rk4, dt 0.0035 s) and a turbulent ensemble of it.
    Sim(super::bench_sim::SimArgs),
    /// Decode vs decode + object detection on rendered 1920x1080 frames, and
    /// the stated centroid sigma_px against the actual error per noise level.
    Detect(DetectArgs),
    /// A 4-parameter vortex fit to two flights with leave-one-out.
    Fit(super::bench_fit::FitBenchArgs),
    /// Known-truth check of the posterior predictive bands (coverage over
    /// synthetic truths) and the calibration's speed figures.
    Predict(super::bench_predict::PredictBenchArgs),
    /// `process EXPERIMENT.toml` beside the separate commands it replaces.
    Process(super::bench_process::ProcessBenchArgs),
    /// Object logs from frames encoded to H.264 and MJPEG video, against the frames'.
    Video(super::bench_video::VideoBenchArgs),
    /// Sub-frame sync: 3D error with whole-frame, true fractional and
    /// refined syncs, and detect-sync's fractional frame.
    Sync(super::bench_sync::SyncBenchArgs),
    /// 3D error of each map mode below the grid and through a decentred lens.
    Lens(super::bench_lens::LensArgs),
}

/// Pixel noise of the benchmark's rendered frames, gray levels.
const BENCH_FRAME_NOISE: f64 = 2.0;

/// Pixel noise levels, gray levels, at which `bench detect` compares the
/// stated centroid sigma with the actual error (0: the weighting's own bias
/// alone, which sigma_px does not cover).
const SIGMA_CHECK_NOISE: [f64; 4] = [0.0, 2.0, 5.0, 10.0];

/// Seed of the frames of the sigma check.
const SIGMA_CHECK_SEED: u64 = 21;

/// Options of `bench detect`.
#[derive(Debug, clap::Args)]
pub struct DetectArgs {
    /// Frames to render and time.
    #[arg(long, default_value_t = 60)]
    pub frames: usize,
}

fn detect(a: &DetectArgs) -> Result<()> {
    use debristrack::detect::frames::{list_frames, median_background, ObjectOptions};
    use debristrack::synth::render::{write_rendered, FrameFormat, RenderSpec};
    let spec = SceneSpec::default();
    let mut scene = generate_scene(&spec)?;
    scene.truth.truncate(a.frames.max(2));
    let dir = tempfile::tempdir()?;
    let t0 = Instant::now();
    // Camera frames carry sensor noise; noise-free synthetic frames would
    // compress (and decode) unrealistically fast.
    let render = RenderSpec {
        noise_sigma: BENCH_FRAME_NOISE,
        ..RenderSpec::default()
    };
    write_rendered(dir.path(), &spec, &scene, &render, FrameFormat::Png)?;
    let render_s = t0.elapsed().as_secs_f64();
    let frames = list_frames(&dir.path().join("frames1"))?;
    let background = median_background(&frames, 15)?;
    let opts = ObjectOptions::default();
    let _warm = super::bench_detect::bench_detect(&frames, &background, &opts)?;
    let r = super::bench_detect::bench_detect(&frames, &background, &opts)?;
    outln!(
        "detect: {} rendered 1920x1080 PNG frames with {BENCH_FRAME_NOISE} gray levels of noise (rendered in {:.1} s), one thread",
        r.frames, render_s
    )?;
    outln!("  decode alone: {:.1} frames/s", r.decode_fps)?;
    outln!(
        "  decode + detect: {:.1} frames/s; ratio (decode + detect) / decode = {:.2} (target <= 1.3)",
        r.decode_detect_fps, r.ratio
    )?;
    outln!("  detection alone: {:.0} frames/s", r.detect_fps)?;
    // Memory: a folder run over the frames, then over four times as many.
    let rss = || peak_rss_mb().map_or("n/a".to_string(), |m| format!("{m:.1} MB"));
    let one =
        debristrack::detect::frames::detect_objects(&frames, &background, &opts, false, &|_| {})?;
    let after_one = rss();
    let many: Vec<_> = (0..4).flat_map(|_| frames.iter().cloned()).collect();
    let four =
        debristrack::detect::frames::detect_objects(&many, &background, &opts, false, &|_| {})?;
    outln!(
        "  parallel folder run: {} frames -> peak RSS {after_one}; {} frames -> peak RSS {} (flat: frames are decoded one at a time)",
        one.hits.len() + one.skipped.len(),
        four.hits.len() + four.skipped.len(),
        rss()
    )?;
    print_sigma_check(&spec, &scene, a.frames.max(2))?;
    super::bench_detect::print_centroid_sizes()
}

/// The stated centroid sigma against the actual error at each of
/// [`SIGMA_CHECK_NOISE`], on camera 1's rendered 1920x1080 frames.
fn print_sigma_check(
    spec: &SceneSpec,
    scene: &debristrack::synth::Scene,
    frames: usize,
) -> Result<()> {
    use debristrack::detect::frames::ObjectOptions;
    use debristrack::synth::centroid_check::check_centroid_sigma;
    use debristrack::synth::render::RenderSpec;
    outln!("  centroid sigma_px against the truth (camera 1, {frames} frames, seed {SIGMA_CHECK_SEED}):")?;
    outln!("    noise_gray  frames  noise_est_gray  rms_error_px  mean_sigma_px  rms/sigma")?;
    for noise in SIGMA_CHECK_NOISE {
        let render = RenderSpec {
            noise_sigma: noise,
            seed: SIGMA_CHECK_SEED,
            ..RenderSpec::default()
        };
        let c = check_centroid_sigma(spec, scene, &render, &ObjectOptions::default(), frames)?;
        outln!(
            "    {noise:>10.1}  {:>6}  {:>14.2}  {:>12.4}  {:>13.4}  {:>9.2}",
            c.frames,
            c.mean_noise_gray,
            c.rms_error_px,
            c.mean_sigma_px,
            c.ratio
        )?;
    }
    Ok(())
}

/// Triangulation method to time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Midpoint.
    Midpoint,
    /// Closed form.
    Thesis,
}

/// Options of `bench stereo`.
#[derive(Debug, clap::Args)]
pub struct StereoArgs {
    /// Point pairs per timing pass.
    #[arg(long, default_value_t = 1_000_000)]
    pub points: usize,
    /// Timing passes (the best is reported).
    #[arg(long, default_value_t = 5)]
    pub passes: usize,
    /// Frames of the large streamed track for the memory figure.
    #[arg(long, default_value_t = 1_000_000)]
    pub frames: usize,
    /// Method.
    #[arg(long, value_enum, default_value_t = MethodArg::Midpoint)]
    pub method: MethodArg,
}

/// Print the headline figures of one part of the tool.
///
/// `bench stereo` times pixel->grid mapping of both cameras plus
/// triangulation on one thread over points spread through the volume both
/// synthetic cameras see (k1 = -0.08, 1920x1080, f = 1700 px), and reports
/// the peak resident memory of `track` over a short and a long streamed log.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    which: Which,
}

/// Peak resident set size of this process, MB (Linux; None elsewhere).
pub fn peak_rss_mb() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

fn write_log(path: &std::path::Path, frames: usize, px: &[[f64; 2]]) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(w, "frame,u_px,v_px")?;
    for f in 0..frames {
        let p = px[f % px.len()];
        writeln!(w, "{},{:.4},{:.4}", f, p[0], p[1])?;
    }
    w.flush()
}

fn stereo(a: &StereoArgs) -> Result<()> {
    let spec = SceneSpec::default();
    let scene = generate_scene(&spec)?;
    let rig = &spec.rig;
    let grids = [
        GridMapper::build_for_camera(&scene.grids[0], rig.camera1_rig_m, rig.grid_distance_m)?,
        GridMapper::build_for_camera(&scene.grids[1], rig.camera2_rig_m, rig.grid_distance_m)?,
    ];
    let pairs = sample_pixel_pairs(&scene.cameras, &spec.rig, a.points.max(1), 99);
    let method = match a.method {
        MethodArg::Midpoint => Method::Midpoint,
        MethodArg::Thesis => Method::Thesis,
    };
    let mut best = f64::INFINITY;
    for _ in 0..a.passes.max(1) {
        let t0 = Instant::now();
        let mut acc = 0.0;
        for (p1, p2) in &pairs {
            let g1 = grids[0].map(MapMode::Hybrid, p1[0], p1[1])?;
            let g2 = grids[1].map(MapMode::Hybrid, p2[0], p2[1])?;
            let t = triangulate(
                &spec.rig,
                method,
                GridHit {
                    d_m: g1.d_m,
                    h_m: g1.h_m,
                },
                GridHit {
                    d_m: g2.d_m,
                    h_m: g2.h_m,
                },
            )?;
            acc += t.point_rig_m[2];
        }
        black_box(acc);
        best = best.min(t0.elapsed().as_secs_f64());
    }
    let rate = pairs.len() as f64 / best;
    outln!(
        "stereo: method {}, hybrid mapping, {} point pairs per pass, best of {} passes, one thread",
        method.name(),
        pairs.len(),
        a.passes.max(1)
    )?;
    outln!("  mapping (2 cameras) + triangulation: {:.2} million points/s ({:.0} ns/point; target >= 2 million/s)", rate / 1e6, 1e9 / rate)?;
    let rate = time_with_uncertainty(&spec, &grids, &pairs, method, a.passes.max(1))?;
    outln!("  the same with 3D uncertainties (hybrid map, map Jacobians, triangulation covariance): {:.2} million points/s ({:.0} ns/point; target >= 0.5 million/s)", rate / 1e6, 1e9 / rate)?;
    let c = debristrack::synth::coverage::measure_coverage(&spec, 200, 0.5, 3)?;
    outln!(
        "  coverage, {} points with 0.5 px noise: {:.1} % inside their 95 % ellipsoid (target 90-99 %); scatter / stated sigma x, y, z = {:.2}, {:.2}, {:.2} (target within 20 %)",
        c.points,
        c.inside_95 * 100.0,
        c.scatter_over_sigma[0],
        c.scatter_over_sigma[1],
        c.scatter_over_sigma[2]
    )?;

    // Memory: stream a short and a long log through `track`.
    let dir = tempfile::tempdir()?;
    let px1: Vec<[f64; 2]> = pairs.iter().take(1000).map(|p| p.0).collect();
    let px2: Vec<[f64; 2]> = pairs.iter().take(1000).map(|p| p.1).collect();
    let cfg = TrackConfig {
        sync1: 0.0,
        sync2: 0.0,
        stride: 1,
        method,
        map_mode: MapMode::Local,
        pixel_sigma_px: None,
        sync_sigma_frames: None,
    };
    let rig = spec.rig.clone();
    for frames in [10_000usize, a.frames.max(10_000)] {
        let (l1, l2) = (dir.path().join("l1.csv"), dir.path().join("l2.csv"));
        write_log(&l1, frames, &px1)?;
        write_log(&l2, frames, &px2)?;
        let mut sink = std::io::sink();
        let t0 = Instant::now();
        let s = build_track(
            &rig,
            [&grids[0], &grids[1]],
            PixelLogReader::open(&l1)?,
            PixelLogReader::open(&l2)?,
            &cfg,
            &mut |row| debristrack::track::write_track_row(&mut sink, row),
        )?;
        let secs = t0.elapsed().as_secs_f64();
        outln!(
            "  track of {} frames (read, pair, map, triangulate, difference, format): {:.2} s, {:.0} frames/s; peak RSS so far {}",
            s.rows,
            secs,
            s.rows as f64 / secs,
            peak_rss_mb().map_or("n/a".to_string(), |m| format!("{m:.1} MB"))
        )?;
    }
    outln!("  (peak RSS is flat in the number of frames when the two track lines show the same figure)")?;
    Ok(())
}

/// Best throughput, points/s, of mapping with Jacobians, triangulating and
/// propagating a 0.5 px pixel sigma to a 3D covariance.
fn time_with_uncertainty(
    spec: &SceneSpec,
    grids: &[GridMapper; 2],
    pairs: &[([f64; 2], [f64; 2])],
    method: Method,
    passes: usize,
) -> Result<f64> {
    use debristrack::triangulate::uncertainty::{grid_covariance_m2, point_covariance_m2};
    let px = nalgebra::Matrix2::identity() * 0.25;
    let mode = MapMode::Hybrid;
    let mut best = f64::INFINITY;
    for _ in 0..passes {
        let t0 = Instant::now();
        let mut acc = 0.0;
        for (p1, p2) in pairs {
            let (g1, j1) = grids[0].map_with_jacobian(mode, p1[0], p1[1])?;
            let (g2, j2) = grids[1].map_with_jacobian(mode, p2[0], p2[1])?;
            let hits = [g1, g2].map(|g| GridHit {
                d_m: g.d_m,
                h_m: g.h_m,
            });
            let t = triangulate(&spec.rig, method, hits[0], hits[1])?;
            let covs = [
                grid_covariance_m2(&j1, &px, grids[0].model_variance_m2(mode, &g1)),
                grid_covariance_m2(&j2, &px, grids[1].model_variance_m2(mode, &g2)),
            ];
            let c = point_covariance_m2(&spec.rig, method, hits, covs)?;
            acc += t.point_rig_m[2] + c[(2, 2)];
        }
        black_box(acc);
        best = best.min(t0.elapsed().as_secs_f64());
    }
    Ok(pairs.len() as f64 / best)
}

/// Run `bench`.
pub fn run(a: Args) -> Result<()> {
    match a.which {
        Which::Stereo(s) => stereo(&s),
        Which::Sim(s) => super::bench_sim::run(&s),
        Which::Detect(d) => detect(&d),
        Which::Fit(f) => super::bench_fit::run(&f),
        Which::Predict(p) => super::bench_predict::run(&p),
        Which::Process(p) => super::bench_process::run(&p),
        Which::Video(v) => super::bench_video::run(&v),
        Which::Sync(s) => super::bench_sync::run(&s),
        Which::Lens(l) => super::bench_lens::run(&l),
    }
}
